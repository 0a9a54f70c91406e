//! The characteristic function: an equilibrated (scaled) determinant of `Ū_all` that stays
//! finite and keeps its sign (real `ω²`) or phase (complex `ω²`) over the whole range.

use mstmm_elements::Scalar;
use nalgebra::DMatrix;

/// `Δ` as `phase · exp(log_abs)`, after dividing every column and then every row of `Ū` by
/// its 2-norm. The scaling factors are positive and continuous in `ω`, so the roots and the
/// sign of `Δ` are unchanged, and by Hadamard's inequality `|Δ_scaled| ≤ 1`: no overflow at
/// any frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaledDet<T> {
    /// `±1` for real `ω²`, a unit complex number for complex `ω²`; `0` if exactly singular.
    pub phase: T,
    /// `ln |Δ_scaled|` (`−∞` if exactly singular).
    pub log_abs: f64,
}

impl<T: Scalar> ScaledDet<T> {
    /// The value `phase · exp(log_abs)`, in `[−1, 1]` for real `ω²`.
    pub fn value(&self) -> T {
        self.phase * T::from_real(self.log_abs.exp())
    }
}

/// Workspace for [`DetWorkspace::scaled_det`]; holds the copy the LU factorisation overwrites.
#[derive(Debug, Clone)]
pub struct DetWorkspace<T: Scalar> {
    work: DMatrix<T>,
    row_norms: Vec<f64>,
    cols: Vec<usize>,
}

impl<T: Scalar> DetWorkspace<T> {
    /// A workspace for `n × n` matrices.
    pub fn new(n: usize) -> Self {
        Self {
            work: DMatrix::zeros(n, n),
            row_norms: vec![0.0; n],
            cols: Vec::with_capacity(n),
        }
    }

    /// Equilibrates `u` into the workspace and returns it (for singular-value checks).
    pub fn equilibrate(&mut self, u: &DMatrix<T>) -> &DMatrix<T> {
        let n = u.nrows();
        self.work.copy_from(u);
        if n == 0 {
            // `chunks_exact_mut(0)` would panic; the empty matrix needs no scaling.
            return &self.work;
        }
        // Column-major storage: columns are contiguous. Scale the columns, accumulate the row
        // norms in the same pass, then scale the rows: one square root per column and per row.
        let data = self.work.as_mut_slice();
        self.row_norms.iter_mut().for_each(|r| *r = 0.0);
        for col in data.chunks_exact_mut(n) {
            let sq: f64 = col.iter().map(|v| v.modulus_squared()).sum();
            if sq > 0.0 {
                let inv = 1.0 / sq.sqrt();
                for (v, r) in col.iter_mut().zip(self.row_norms.iter_mut()) {
                    *v = v.scale(inv);
                    *r += v.modulus_squared();
                }
            }
        }
        for r in self.row_norms.iter_mut() {
            *r = if *r > 0.0 { 1.0 / r.sqrt() } else { 1.0 };
        }
        for col in data.chunks_exact_mut(n) {
            for (v, r) in col.iter_mut().zip(&self.row_norms) {
                *v = v.scale(*r);
            }
        }
        &self.work
    }

    /// The scaled determinant of the square matrix `u` (`phase = 1`, `log_abs = 0` for the
    /// empty matrix).
    ///
    /// LU with partial pivoting that works only on nonzeros: at every step the columns where
    /// the pivot row is nonzero are listed once, and only rows with a nonzero in the pivot
    /// column are updated, on those columns only. The stacked matrix is block-sparse and
    /// upper block-triangular but for its last rows, so this costs about `O(n²)` instead of
    /// `O(n³)`; on a dense matrix it is the ordinary algorithm.
    pub fn scaled_det(&mut self, u: &DMatrix<T>) -> ScaledDet<T> {
        self.equilibrate(u);
        let a = &mut self.work;
        let n = a.nrows();
        let mut phase = T::one();
        let mut log_abs = 0.0;
        let cols = &mut self.cols;
        for k in 0..n {
            // Partial pivoting.
            let mut p = k;
            let mut best = a[(k, k)].modulus();
            for i in k + 1..n {
                let m = a[(i, k)].modulus();
                if m > best {
                    best = m;
                    p = i;
                }
            }
            if best == 0.0 {
                return ScaledDet {
                    phase: T::zero(),
                    log_abs: f64::NEG_INFINITY,
                };
            }
            if p != k {
                a.swap_rows(p, k);
                phase = -phase;
            }
            let pivot = a[(k, k)];
            log_abs += best.ln();
            phase *= pivot.unscale(best);
            cols.clear();
            cols.extend((k + 1..n).filter(|&j| a[(k, j)].modulus() != 0.0));
            for i in k + 1..n {
                let f = a[(i, k)] / pivot;
                if f.modulus() != 0.0 {
                    for &j in cols.iter() {
                        let v = a[(k, j)];
                        a[(i, j)] -= f * v;
                    }
                }
            }
        }
        ScaledDet { phase, log_abs }
    }
}
