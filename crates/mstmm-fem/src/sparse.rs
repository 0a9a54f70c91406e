//! Sparse storage of the assembled matrices, and their factorisations by faer.
//!
//! Assembly writes compressed rows ([`Csr`], duplicates summed in a fixed order). Every
//! factorisation is faer's: the sparse LU (fill-reducing ordering, partial pivoting) of
//! `K − σM` and the sparse Cholesky factorisation `LLᵀ` of `M` or of a symmetric positive
//! definite `K − σM`. The symbolic analysis of a pattern is done once and reused for every
//! shift (`K` and `M` share one pattern, see `assemble_refined`).

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, Lu, SymbolicLlt, SymbolicLu};
use faer::sparse::{SparseColMat, Triplet};
use faer::{MatMut, Side};

/// A square sparse matrix in compressed-row form, duplicates summed.
#[derive(Debug, Clone)]
pub(crate) struct Csr {
    pub n: usize,
    pub row_start: Vec<usize>,
    pub col: Vec<usize>,
    pub val: Vec<f64>,
}

impl Csr {
    /// Builds from `(row, col, value)` triplets; duplicates are summed, in a fixed order.
    pub fn from_triplets(n: usize, mut t: Vec<(usize, usize, f64)>) -> Csr {
        t.sort_by_key(|a| (a.0, a.1));
        let mut row_start = vec![0usize; n + 1];
        let mut col = Vec::with_capacity(t.len());
        let mut val: Vec<f64> = Vec::with_capacity(t.len());
        let mut last: Option<(usize, usize)> = None;
        for (i, j, v) in t {
            if last == Some((i, j)) {
                *val.last_mut().expect("an entry was pushed") += v;
            } else {
                col.push(j);
                val.push(v);
                row_start[i + 1] += 1;
                last = Some((i, j));
            }
        }
        for i in 0..n {
            row_start[i + 1] += row_start[i];
        }
        Csr { n, row_start, col, val }
    }

    /// The entries of row `i` as `(col, value)`.
    pub fn row(&self, i: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let r = self.row_start[i]..self.row_start[i + 1];
        self.col[r.clone()].iter().copied().zip(self.val[r].iter().copied())
    }

    /// `y = A x`.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        for i in 0..self.n {
            y[i] = self.row(i).map(|(j, v)| v * x[j]).sum();
        }
    }

    /// The transpose.
    pub fn transpose(&self) -> Csr {
        let mut t = Vec::with_capacity(self.val.len());
        for i in 0..self.n {
            t.extend(self.row(i).map(|(j, v)| (j, i, v)));
        }
        Csr::from_triplets(self.n, t)
    }

    /// `A + c B` (same size).
    pub fn add_scaled(&self, c: f64, b: &Csr) -> Csr {
        let mut t = Vec::with_capacity(self.val.len() + b.val.len());
        for i in 0..self.n {
            t.extend(self.row(i).map(|(j, v)| (i, j, v)));
            t.extend(b.row(i).map(|(j, v)| (i, j, c * v)));
        }
        Csr::from_triplets(self.n, t)
    }

    /// Dense copy.
    pub fn to_dense(&self) -> nalgebra::DMatrix<f64> {
        let mut d = nalgebra::DMatrix::zeros(self.n, self.n);
        for i in 0..self.n {
            for (j, v) in self.row(i) {
                d[(i, j)] += v;
            }
        }
        d
    }

    /// Whether `A = Aᵀ` exactly. (Entrywise within a tolerance would not do: a follower
    /// force of a few newtons is below `1e-15` of the `EI/h³` entries of a short element, and
    /// dropping half of it moves the lowest modes. The assembly writes mirrored entries of the
    /// symmetric terms bit for bit.)
    pub fn is_symmetric(&self) -> bool {
        let t = self.transpose();
        self.row_start == t.row_start && self.col == t.col && self.val == t.val
    }
}

/// A sparse factorisation of `D A D` that solves `A x = b` in place: `D` is the symmetric
/// diagonal scaling `D_ii = |A_ii|^{-1/2}`. Without it a mesh with very short elements (where
/// `EI/h³` and `EI/h` entries meet entries of longer elements), or one whose lowest mode is
/// ill-conditioned, loses most of its digits in the pivoting.
#[derive(Debug, Clone)]
pub(crate) struct Factor {
    kind: FactorKind,
    scale: Vec<f64>,
}

#[derive(Debug, Clone)]
enum FactorKind {
    /// `LLᵀ` of a symmetric positive definite matrix.
    Cholesky(Llt<usize, f64>),
    /// `PAQ = LU` of a general matrix (boxed: much larger than the `LLᵀ`).
    Lu(Box<Lu<usize, f64>>),
}

impl Factor {
    /// Solves `A x = b` in place (`b` overwritten by `x`).
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let n = b.len();
        b.iter_mut().zip(&self.scale).for_each(|(v, d)| *v *= d);
        let rhs = MatMut::from_column_major_slice_mut(b, n, 1);
        match &self.kind {
            FactorKind::Cholesky(f) => f.solve_in_place(rhs),
            FactorKind::Lu(f) => f.solve_in_place(rhs),
        }
        b.iter_mut().zip(&self.scale).for_each(|(v, d)| *v *= d);
    }
}

/// `D A D` with `D_ii = |A_ii|^{-1/2}` (1 where `A_ii` is zero), and `D`.
fn scaled(a: &Csr) -> (SparseColMat<usize, f64>, Vec<f64>) {
    let mut diag = vec![0.0f64; a.n];
    for (i, d) in diag.iter_mut().enumerate() {
        *d = a.row(i).filter(|&(j, _)| j == i).map(|(_, v)| v).sum();
    }
    let scale: Vec<f64> = diag
        .iter()
        .map(|&d| {
            if d != 0.0 && d.is_finite() {
                1.0 / d.abs().sqrt()
            } else {
                1.0
            }
        })
        .collect();
    let mut t = Vec::with_capacity(a.val.len());
    for i in 0..a.n {
        t.extend(a.row(i).map(|(j, v)| Triplet::new(i, j, scale[i] * v * scale[j])));
    }
    let m = SparseColMat::try_new_from_triplets(a.n, a.n, &t).expect("indices within the matrix");
    (m, scale)
}

/// The symbolic analyses of one pattern, computed on first use and reused for every value.
#[derive(Debug, Default)]
pub(crate) struct Symbolic {
    lu: Option<SymbolicLu<usize>>,
    llt: Option<SymbolicLlt<usize>>,
}

impl Symbolic {
    /// Sparse LU of `a`; `None` when it is structurally singular.
    pub fn lu(&mut self, a: &Csr) -> Option<Factor> {
        let (f, scale) = scaled(a);
        if self.lu.is_none() {
            self.lu = Some(SymbolicLu::try_new(f.symbolic()).ok()?);
        }
        let lu = Lu::try_new_with_symbolic(self.lu.clone()?, f.as_ref()).ok()?;
        Some(Factor {
            kind: FactorKind::Lu(Box::new(lu)),
            scale,
        })
    }

    /// Sparse Cholesky factorisation of the symmetric `a` (lower triangle read); `None` when
    /// `a` is not (numerically) positive definite.
    pub fn cholesky(&mut self, a: &Csr) -> Option<Factor> {
        let (f, scale) = scaled(a);
        if self.llt.is_none() {
            self.llt = Some(SymbolicLlt::try_new(f.symbolic(), Side::Lower).ok()?);
        }
        let llt = Llt::try_new_with_symbolic(self.llt.clone()?, f.as_ref(), Side::Lower).ok()?;
        Some(Factor {
            kind: FactorKind::Cholesky(llt),
            scale,
        })
    }
}

/// Whether `factor` solves `a x = b` for a known `x` (all ones) to 0.1 relative: a
/// factorisation that fails this is of a matrix singular to working precision.
pub(crate) fn solves(a: &Csr, factor: &Factor) -> bool {
    let x = vec![1.0; a.n];
    let mut b = vec![0.0; a.n];
    a.mul_vec(&x, &mut b);
    if b.iter().all(|v| *v == 0.0) {
        return false;
    }
    factor.solve_in_place(&mut b);
    let err = b.iter().map(|v| (v - 1.0).abs()).fold(0.0f64, f64::max);
    err.is_finite() && err <= 0.1
}
