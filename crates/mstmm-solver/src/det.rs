//! The characteristic function: an equilibrated (scaled) determinant of `Ū_all` that stays
//! finite and keeps its sign (real `ω²`) or phase (complex `ω²`) over the whole range.

use mstmm_elements::Scalar;
use nalgebra::DMatrix;

/// `Δ` as `phase · exp(log_abs)`, after dividing every row and then every column of `Ū` by
/// its 2-norm. The scaling factors are positive and continuous in `ω`, so the roots and the
/// sign of `Δ` are unchanged, and by Hadamard's inequality (the columns have unit norm)
/// `|Δ_scaled| ≤ 1`: no overflow at any frequency.
///
/// The order matters for the partial-pivoting LU that follows: with columns first and rows
/// last, the sign of the booster's stacked `Δ` is noise within ~1e-8 relative of its 40th and
/// 50th roots; rows first, then columns, it is clean to 1e-13 (measured by
/// `crates/mstmm-fuzz/tests/high_modes.rs`, `stacked_noise_comes_from_the_equilibration_order`).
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

impl ScaledDet<f64> {
    /// The value rescaled by `e^{−log_reference}`, `phase · exp(log_abs − log_reference)`: the
    /// values a bracketing compares do not underflow when rescaled by the larger end's
    /// `log_abs`.
    pub(crate) fn relative_to(&self, log_reference: f64) -> f64 {
        self.phase * (self.log_abs - log_reference).exp()
    }
}

/// Workspace for [`DetWorkspace::scaled_det`]; holds the copy the LU factorisation overwrites.
#[derive(Debug, Clone)]
pub struct DetWorkspace<T: Scalar> {
    work: DMatrix<T>,
    row_norms: Vec<f64>,
    cols: Vec<usize>,
    /// `ln` of the product of the scale factors of the last equilibration (kept only when
    /// `track_scale`).
    log_scale: f64,
    /// Whether to keep `log_scale` (it costs a logarithm per row and column).
    track_scale: bool,
}

impl<T: Scalar> DetWorkspace<T> {
    /// A workspace for `n × n` matrices.
    pub fn new(n: usize) -> Self {
        Self {
            work: DMatrix::zeros(n, n),
            row_norms: vec![0.0; n],
            cols: Vec::with_capacity(n),
            log_scale: 0.0,
            track_scale: false,
        }
    }

    /// Keep the scale of every equilibration ([`log_scale`](Self::log_scale)).
    pub fn track_scale(&mut self, on: bool) {
        self.track_scale = on;
    }

    /// `ln` of the product of the row and column scale factors of the last equilibration:
    /// `ln|det u| = log_abs − log_scale` (the unscaled determinant, analytic in `ω` where the
    /// scaled one is not).
    pub fn log_scale(&self) -> f64 {
        self.log_scale
    }

    /// Equilibrates `u` into the workspace and returns it (for singular-value checks).
    pub fn equilibrate(&mut self, u: &DMatrix<T>) -> &DMatrix<T> {
        let n = u.nrows();
        self.work.copy_from(u);
        if n == 0 {
            // `chunks_exact(0)` would panic; the empty matrix needs no scaling.
            return &self.work;
        }
        // Rows first, then columns (see [`ScaledDet`] for why this order). Column-major
        // storage: accumulate the row norms in one pass, then scale each row and each column in
        // a second pass over the contiguous columns.
        let data = self.work.as_mut_slice();
        self.row_norms.iter_mut().for_each(|r| *r = 0.0);
        for col in data.chunks_exact(n) {
            for (v, r) in col.iter().zip(self.row_norms.iter_mut()) {
                *r += v.modulus_squared();
            }
        }
        let mut log_scale = 0.0;
        for r in self.row_norms.iter_mut() {
            *r = if *r > 0.0 { 1.0 / r.sqrt() } else { 1.0 };
            if self.track_scale {
                log_scale += r.ln();
            }
        }
        for col in data.chunks_exact_mut(n) {
            let mut sq = 0.0;
            for (v, r) in col.iter_mut().zip(&self.row_norms) {
                *v = v.scale(*r);
                sq += v.modulus_squared();
            }
            if sq > 0.0 {
                let inv = 1.0 / sq.sqrt();
                if self.track_scale {
                    log_scale += inv.ln();
                }
                col.iter_mut().for_each(|v| *v = v.scale(inv));
            }
        }
        self.log_scale = log_scale;
        &self.work
    }

    /// The scaled determinant of the square matrix `u` (`phase = 1`, `log_abs = 0` for the
    /// empty matrix).
    ///
    /// LU with partial pivoting that works only on nonzeros: at every step the columns where
    /// the pivot row is nonzero are listed once, and only rows with a nonzero in the pivot
    /// column are updated, on those columns only; on a dense matrix it is the ordinary
    /// algorithm. The solver uses it for the small condensed `Ū_all`; the large, sparse stacked
    /// matrix goes to [`SparseDetWorkspace`], whose cost is about linear in its size.
    pub fn scaled_det(&mut self, u: &DMatrix<T>) -> ScaledDet<T> {
        self.equilibrate(u);
        let a = &mut self.work;
        let n = a.nrows();
        let mut phase = T::one();
        let mut log_abs = 0.0;
        let cols = &mut self.cols;
        for k in 0..n {
            // Partial pivoting, on the squared moduli (no `hypot` per candidate); where they
            // underflow, on the moduli themselves.
            let mut p = k;
            let mut best_sq = a[(k, k)].modulus_squared();
            for i in k + 1..n {
                let m = a[(i, k)].modulus_squared();
                if m > best_sq {
                    best_sq = m;
                    p = i;
                }
            }
            let mut best = a[(p, k)].modulus();
            if best_sq.is_nan() || best_sq < f64::MIN_POSITIVE {
                p = k;
                best = a[(k, k)].modulus();
                for i in k + 1..n {
                    let m = a[(i, k)].modulus();
                    if m > best {
                        best = m;
                        p = i;
                    }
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
            cols.extend((k + 1..n).filter(|&j| a[(k, j)] != T::zero()));
            for i in k + 1..n {
                let f = a[(i, k)] / pivot;
                if f != T::zero() {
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

/// "No row" in the bucket lists of [`SparseDetWorkspace`].
const NONE: usize = usize::MAX;

/// Workspace for [`SparseDetWorkspace::scaled_det`]: the scaled determinant of a sparse matrix
/// given as `(row, column, value)` contributions, the same quantity as
/// [`DetWorkspace::scaled_det`] of the summed dense matrix at a cost about linear in the number
/// of nonzeros when the factors stay sparse (as they do for the stacked matrix).
///
/// All buffers are kept between calls: in steady state a call allocates nothing (but when a
/// row's fill-in outgrows every buffer seen before).
#[derive(Debug, Clone)]
pub struct SparseDetWorkspace<T: Scalar> {
    /// Per row: `(column, value)` sorted by column, no exact zeros.
    rows: Vec<Vec<(usize, T)>>,
    /// The output of a row update, swapped with the row.
    scratch: Vec<(usize, T)>,
    /// Triplet indices sorted (stably) by column.
    order: Vec<usize>,
    /// Counting-sort offsets per column (`n + 1`).
    col_start: Vec<usize>,
    /// Column scale factors (`1/‖column‖`, or 1 for a zero column).
    col_scale: Vec<f64>,
    /// `ln` of the product of the scale factors of the last equilibration (kept only when
    /// `track_scale`).
    log_scale: f64,
    /// Whether to keep `log_scale`.
    track_scale: bool,
    /// Per column: first row of its bucket (rows whose leading nonzero is there), or [`NONE`].
    head: Vec<usize>,
    /// Per row: the next row in its bucket, or [`NONE`].
    next: Vec<usize>,
    /// Per row: its current position (the dense algorithm's row index after the swaps).
    pos_of: Vec<usize>,
    /// Per position: the row there.
    row_at: Vec<usize>,
    /// The rows of the current bucket.
    cand: Vec<usize>,
    /// Per row: its right-hand sides (for [`solve`](Self::solve); empty otherwise).
    rhs: Vec<Vec<T>>,
    /// Per elimination step: the pivot row (for [`solve`](Self::solve)).
    pivots: Vec<usize>,
    /// Per column of the input: its position in the factorised matrix (empty: the identity;
    /// see [`set_column_order`](Self::set_column_order)).
    col_perm: Vec<usize>,
    /// The sign of that permutation.
    perm_sign: f64,
    /// The positions `order` was sorted for, with the size and whether permuted.
    sorted_for: Vec<(usize, usize)>,
    sorted_n: usize,
    sorted_perm: bool,
}

impl<T: Scalar> SparseDetWorkspace<T> {
    /// Keep the scale of every equilibration ([`log_scale`](Self::log_scale)).
    pub fn track_scale(&mut self, on: bool) {
        self.track_scale = on;
    }

    /// `ln` of the product of the row and column scale factors of the last equilibration (with
    /// [`track_scale`](Self::track_scale)): `ln|det| = log_abs − log_scale`.
    pub fn log_scale(&self) -> f64 {
        self.log_scale
    }

    /// Factorise with the columns in the order `order` (`order[k]`: the input column taken
    /// `k`-th, a permutation of `0..n`, for example [`column_order`](crate::column_order)), or in their own order
    /// (`None`, the default). The determinant is the same up to rounding: `det(A·P)` is
    /// multiplied by the permutation's sign. A good order makes the factors sparser (fewer
    /// rows per elimination step, less fill). It applies to matrices of exactly `order.len()`
    /// columns; others are factorised in their own order.
    pub fn set_column_order(&mut self, order: Option<&[usize]>) {
        self.sorted_for.clear();
        self.col_perm.clear();
        self.perm_sign = 1.0;
        if let Some(order) = order {
            let n = order.len();
            self.col_perm.resize(n, usize::MAX);
            for (k, &c) in order.iter().enumerate() {
                assert!(
                    c < n && self.col_perm[c] == usize::MAX,
                    "column order is not a permutation"
                );
                self.col_perm[c] = k;
            }
            // The sign from the cycles: a cycle of length ℓ is ℓ − 1 transpositions.
            let mut seen = vec![false; n];
            for start in 0..n {
                let mut len = 0;
                let mut c = start;
                while !seen[c] {
                    seen[c] = true;
                    c = self.col_perm[c];
                    len += 1;
                }
                if len > 0 && len % 2 == 0 {
                    self.perm_sign = -self.perm_sign;
                }
            }
        }
    }

    /// A workspace sized for `n × n` matrices (any other size also works; the buffers grow).
    pub fn new(n: usize) -> Self {
        let mut ws = Self {
            rows: Vec::new(),
            scratch: Vec::new(),
            order: Vec::new(),
            col_start: Vec::new(),
            col_scale: Vec::new(),
            log_scale: 0.0,
            track_scale: false,
            head: Vec::new(),
            next: Vec::new(),
            pos_of: Vec::new(),
            row_at: Vec::new(),
            cand: Vec::new(),
            rhs: Vec::new(),
            pivots: Vec::new(),
            col_perm: Vec::new(),
            perm_sign: 1.0,
            sorted_for: Vec::new(),
            sorted_n: 0,
            sorted_perm: false,
        };
        ws.reserve(n);
        ws
    }

    /// Grows the per-row and per-column buffers to at least `n`.
    fn reserve(&mut self, n: usize) {
        if self.rows.len() < n {
            self.rows.resize_with(n, Vec::new);
            self.col_start.resize(n + 1, 0);
            self.col_scale.resize(n, 0.0);
            self.head.resize(n, NONE);
            self.next.resize(n, NONE);
            self.pos_of.resize(n, 0);
            self.row_at.resize(n, 0);
            self.rhs.resize_with(n, Vec::new);
        }
    }

    /// The scaled determinant of the `n × n` matrix `A` whose entry `(i, j)` is the sum of the
    /// values of the triplets `(i, j, v)` (duplicates are summed in list order; positions not
    /// listed are zero; exact zeros are allowed): the same quantity as
    /// [`DetWorkspace::scaled_det`] of the dense `A`.
    ///
    /// Equilibrated as there (every row divided by its 2-norm, then every column by the 2-norm
    /// of the row-scaled column; zero rows and columns left alone), then factorised by LU with
    /// partial pivoting on sparse rows: the rows are kept sorted by column without exact zeros
    /// and bucketed by their leading column, so the pivot candidates of step `k` are exactly
    /// the rows of bucket `k`; the pivot is the one of largest modulus (ties: the one the dense
    /// algorithm takes, its rows being tracked through the swaps), the others are updated by a
    /// sparse merge with the pivot row and moved to the bucket of their new leading column.
    /// The arithmetic is that of the dense code on the nonzeros, so the results agree to
    /// rounding (in practice bit for bit). The cost is linear in the nonzeros of the factors.
    /// An empty bucket or a row that becomes zero means `A` is exactly singular: `phase = 0`,
    /// `log_abs = −∞`. For `n = 0`, `phase = 1`, `log_abs = 0` (the empty determinant).
    ///
    /// # Panics
    /// If a triplet's row or column is `≥ n`.
    pub fn scaled_det(&mut self, n: usize, triplets: &[(usize, usize, T)]) -> ScaledDet<T> {
        self.load(n, triplets, None);
        let mut d = self.eliminate(n, false);
        if self.permuted(n) {
            d.phase = d.phase.scale(self.perm_sign);
        }
        d
    }

    /// Whether the columns of an `n`-column matrix are factorised in the set order.
    fn permuted(&self, n: usize) -> bool {
        !self.col_perm.is_empty() && self.col_perm.len() == n
    }

    /// The solution `X` of `A·X = B` for the matrix `A` of [`scaled_det`](Self::scaled_det)'s
    /// triplets and a dense `B` (`n × ℓ`), by the same equilibrated sparse LU (the right-hand
    /// sides ride along each row update) and a back substitution on the pivot rows; `None` if
    /// `A` is exactly singular or `B` has not `n` rows.
    ///
    /// # Panics
    /// If a triplet's row or column is `≥ n`.
    pub fn solve(&mut self, n: usize, triplets: &[(usize, usize, T)], b: &DMatrix<T>) -> Option<DMatrix<T>> {
        if b.nrows() != n {
            return None;
        }
        self.load(n, triplets, Some(b));
        let d = self.eliminate(n, true);
        if d.log_abs == f64::NEG_INFINITY {
            return None;
        }
        let l = b.ncols();
        // Back substitution: step k's pivot row holds (k, u_kk), (j > k, u_kj) and its rhs.
        let mut x = DMatrix::<T>::zeros(n, l);
        for k in (0..n).rev() {
            let p = self.pivots[k];
            let row = &self.rows[p];
            let pivot = row[0].1;
            for c in 0..l {
                let mut acc = self.rhs[p][c];
                for &(j, u) in &row[1..] {
                    acc -= u * x[(j, c)];
                }
                x[(k, c)] = acc / pivot;
            }
        }
        // Undo the column scaling: A·D·y = b gives x = D·y.
        for k in 0..n {
            let s = self.col_scale[k];
            for c in 0..l {
                x[(k, c)] = x[(k, c)].scale(s);
            }
        }
        if self.permuted(n) {
            // Row k of the permuted solution is the unknown of input column order[k].
            let mut out = DMatrix::<T>::zeros(n, l);
            for (col, &k) in self.col_perm.iter().enumerate() {
                for c in 0..l {
                    out[(col, c)] = x[(k, c)];
                }
            }
            return Some(out);
        }
        Some(x)
    }

    /// Loads the rows of the triplets (sorted by column, duplicates summed), equilibrated (rows,
    /// then columns; the right-hand sides `b`, if any, scaled with their rows).
    fn load(&mut self, n: usize, triplets: &[(usize, usize, T)], b: Option<&DMatrix<T>>) {
        for &(r, c, _) in triplets {
            assert!(r < n && c < n, "triplet ({r}, {c}) outside the {n}×{n} matrix");
        }
        if n == 0 {
            return;
        }
        self.reserve(n);
        // Rows sorted by column, duplicates summed in list order: a stable counting sort by
        // column, then distributed to the rows.
        let perm: Option<&[usize]> = if self.permuted(n) { Some(&self.col_perm) } else { None };
        let col = |c: usize| perm.map_or(c, |p| p[c]);
        // The sort depends on the positions alone: kept while they repeat (an evaluator lists
        // the same positions at every frequency).
        let same = self.sorted_for.len() == triplets.len()
            && self.sorted_n == n
            && self.sorted_perm == perm.is_some()
            && self
                .sorted_for
                .iter()
                .zip(triplets)
                .all(|(p, t)| p.0 == t.0 && p.1 == t.1);
        if !same {
            let starts = &mut self.col_start[..=n];
            starts.fill(0);
            for &(_, c, _) in triplets {
                starts[col(c) + 1] += 1;
            }
            for c in 0..n {
                starts[c + 1] += starts[c];
            }
            self.order.resize(triplets.len(), 0);
            for (t, &(_, c, _)) in triplets.iter().enumerate() {
                self.order[starts[col(c)]] = t;
                starts[col(c)] += 1;
            }
            self.sorted_for.clear();
            self.sorted_for.extend(triplets.iter().map(|t| (t.0, t.1)));
            self.sorted_n = n;
            self.sorted_perm = perm.is_some();
        }
        let rows = &mut self.rows[..n];
        rows.iter_mut().for_each(Vec::clear);
        for &t in &self.order {
            let (r, c, v) = triplets[t];
            let c = col(c);
            let row = &mut rows[r];
            match row.last_mut() {
                Some((lc, lv)) if *lc == c => *lv += v,
                _ => row.push((c, v)),
            }
        }
        // Equilibration, rows first, then columns, in the dense code's order of summation (each
        // row along its columns, each column down the rows), so the scaled entries are the same.
        let mut log_scale = 0.0;
        for (r, row) in rows.iter_mut().enumerate() {
            let sq: f64 = row.iter().map(|(_, v)| v.modulus_squared()).sum();
            let s = if sq > 0.0 { 1.0 / sq.sqrt() } else { 1.0 };
            if self.track_scale {
                log_scale += s.ln();
            }
            for (_, v) in row.iter_mut() {
                *v = v.scale(s);
            }
            let rhs = &mut self.rhs[r];
            rhs.clear();
            if let Some(b) = b {
                rhs.extend(b.row(r).iter().map(|v| v.scale(s)));
            }
        }
        let col_scale = &mut self.col_scale[..n];
        col_scale.fill(0.0);
        for row in rows.iter() {
            for &(c, v) in row {
                col_scale[c] += v.modulus_squared();
            }
        }
        for s in col_scale.iter_mut() {
            *s = if *s > 0.0 { 1.0 / s.sqrt() } else { 1.0 };
            if self.track_scale {
                log_scale += s.ln();
            }
        }
        self.log_scale = log_scale;
        for row in rows.iter_mut() {
            for (c, v) in row.iter_mut() {
                *v = v.scale(col_scale[*c]);
            }
            row.retain(|e| e.1 != T::zero());
        }
    }

    /// LU with partial pivoting on the loaded rows (see [`scaled_det`](Self::scaled_det)); with
    /// `with_rhs` the right-hand sides are updated with their rows and the pivot rows kept.
    fn eliminate(&mut self, n: usize, with_rhs: bool) -> ScaledDet<T> {
        let singular = ScaledDet {
            phase: T::zero(),
            log_abs: f64::NEG_INFINITY,
        };
        if n == 0 {
            return ScaledDet {
                phase: T::one(),
                log_abs: 0.0,
            };
        }
        let rows = &mut self.rows[..n];
        self.pivots.clear();
        // Buckets by leading column; positions as in the dense algorithm.
        let (head, next) = (&mut self.head[..n], &mut self.next[..n]);
        head.fill(NONE);
        for (r, row) in rows.iter().enumerate() {
            let Some(&(c, _)) = row.first() else {
                return singular;
            };
            next[r] = head[c];
            head[c] = r;
        }
        let (pos_of, row_at) = (&mut self.pos_of[..n], &mut self.row_at[..n]);
        for r in 0..n {
            pos_of[r] = r;
            row_at[r] = r;
        }
        let mut phase = T::one();
        let mut log_abs = 0.0;
        let cand = &mut self.cand;
        let scratch = &mut self.scratch;
        for k in 0..n {
            cand.clear();
            let mut r = head[k];
            while r != NONE {
                cand.push(r);
                r = next[r];
            }
            let Some(&first) = cand.first() else {
                return singular;
            };
            // The largest modulus (compared squared, no `hypot` per candidate; by the moduli
            // themselves where the squares underflow); among equals the lowest position, as
            // the dense code.
            let (mut p, mut best_sq) = (first, rows[first][0].1.modulus_squared());
            for &r in &cand[1..] {
                let m = rows[r][0].1.modulus_squared();
                if m > best_sq || (m == best_sq && pos_of[r] < pos_of[p]) {
                    p = r;
                    best_sq = m;
                }
            }
            let mut best = rows[p][0].1.modulus();
            if best_sq.is_nan() || best_sq < f64::MIN_POSITIVE {
                (p, best) = (first, rows[first][0].1.modulus());
                for &r in &cand[1..] {
                    let m = rows[r][0].1.modulus();
                    if m > best || (m == best && pos_of[r] < pos_of[p]) {
                        p = r;
                        best = m;
                    }
                }
            }
            let pp = pos_of[p];
            if pp != k {
                let q = row_at[k];
                row_at[pp] = q;
                pos_of[q] = pp;
                row_at[k] = p;
                pos_of[p] = k;
                phase = -phase;
            }
            let prow = std::mem::take(&mut rows[p]);
            let pivot = prow[0].1;
            if with_rhs {
                self.pivots.push(p);
            }
            log_abs += best.ln();
            phase *= pivot.unscale(best);
            let tail = &prow[1..];
            for &i in cand.iter() {
                if i == p {
                    continue;
                }
                let row = &mut rows[i];
                let f = row[0].1 / pivot;
                if with_rhs && f != T::zero() {
                    let (ri, rp) = if i < p {
                        let (lo, hi) = self.rhs.split_at_mut(p);
                        (&mut lo[i], &hi[0])
                    } else {
                        let (lo, hi) = self.rhs.split_at_mut(i);
                        (&mut hi[0], &lo[p])
                    };
                    for (x, y) in ri.iter_mut().zip(rp.iter()) {
                        *x -= f * *y;
                    }
                }
                if f != T::zero() {
                    // row[1..] − f·tail, exact zeros dropped.
                    scratch.clear();
                    let (a, b) = (&row[1..], tail);
                    let (mut x, mut y) = (0, 0);
                    while x < a.len() && y < b.len() {
                        let (ca, va) = a[x];
                        let (cb, vb) = b[y];
                        if ca < cb {
                            scratch.push((ca, va));
                            x += 1;
                        } else {
                            let v = if ca == cb {
                                x += 1;
                                va - f * vb
                            } else {
                                T::zero() - f * vb
                            };
                            y += 1;
                            if v != T::zero() {
                                scratch.push((cb, v));
                            }
                        }
                    }
                    scratch.extend_from_slice(&a[x..]);
                    for &(cb, vb) in &b[y..] {
                        let v = T::zero() - f * vb;
                        if v != T::zero() {
                            scratch.push((cb, v));
                        }
                    }
                    std::mem::swap(row, scratch);
                } else {
                    // The multiplier underflows: the dense code leaves the row as it is, and
                    // never reads column k again.
                    row.remove(0);
                }
                let Some(&(c, _)) = row.first() else {
                    rows[p] = prow;
                    return singular;
                };
                next[i] = head[c];
                head[c] = i;
            }
            rows[p] = prow;
        }
        ScaledDet { phase, log_abs }
    }
}

/// Most alternating column/row scaling passes of [`balance`].
const MAX_BALANCING_PASSES: usize = 50;

/// Passes of [`balance`]'s scaling enough for a residual's scale (not for a null space's
/// dimension): [`balanced_residual`]. (The stacked matrix of the booster at a root does not
/// reach [`balance`]'s 1 % within its 50 passes either.)
pub(crate) const RESIDUAL_BALANCING_PASSES: usize = 10;

/// Divides the columns and then the rows of `a` by their 2-norms, alternately, until every
/// factor of a pass is within 1 % of one (at most 50 passes), and returns the accumulated
/// column factors `d` (`a_out = R·a_in·D⁻¹`, so a null vector `y` of `a_out` gives `x = D⁻¹·y`
/// of `a_in`). Zero rows and columns are left alone.
///
/// Used before a singular-value decomposition (null-space dimensions, null vectors): the single
/// pass of [`DetWorkspace::equilibrate`] leaves the stacked matrix of the booster with 6 to 16
/// singular values between `10⁻¹¹` and `10⁻⁹` of the largest that are units only (it mixes
/// displacements with forces of beams of `EI ~ 10⁹`), which a relative threshold would count as
/// a null space; balanced, the smallest away from a root is `~10⁻³`. The passes run over the
/// nonzeros only (a few per row of the stacked matrix).
pub(crate) fn balance(a: &mut DMatrix<f64>) -> Vec<f64> {
    let (rows, cols) = a.shape();
    // The passes touch only the nonzeros (the stacked matrix has a few per row): its
    // positions, in the column-major order of the storage.
    let mut at: Vec<(usize, usize)> = Vec::new();
    for c in 0..cols {
        for r in 0..rows {
            if a[(r, c)] != 0.0 {
                at.push((r, c));
            }
        }
    }
    let mut v: Vec<f64> = at.iter().map(|&(r, c)| a[(r, c)]).collect();
    let col_scale = balance_passes(rows, cols, &at, &mut v, MAX_BALANCING_PASSES);
    for (&(r, c), x) in at.iter().zip(&v) {
        a[(r, c)] = *x;
    }
    col_scale
}

/// The passes of [`balance`] over the nonzeros `v` at the positions `at` of a `rows × cols`
/// matrix, at most `max_passes`, until every factor of a pass is within 1 % of one; returns
/// the accumulated column factors.
fn balance_passes(rows: usize, cols: usize, at: &[(usize, usize)], v: &mut [f64], max_passes: usize) -> Vec<f64> {
    let mut col_scale = vec![1.0; cols];
    let mut col_norms = vec![0.0_f64; cols];
    let mut row_norms = vec![0.0_f64; rows];
    for _ in 0..max_passes {
        divide_by_norms(at, v, &mut col_norms, |&(_, c)| c);
        divide_by_norms(at, v, &mut row_norms, |&(r, _)| r);
        let mut worst = 0.0_f64;
        for (d, &n) in col_scale.iter_mut().zip(&col_norms) {
            if n > 0.0 {
                *d *= n;
                worst = worst.max(n.ln().abs());
            }
        }
        for &n in &row_norms {
            if n > 0.0 {
                worst = worst.max(n.ln().abs());
            }
        }
        if worst < 0.01 {
            break;
        }
    }
    col_scale
}

/// One pass of [`balance`] over the nonzeros `v` at the positions `at`: the 2-norm of each
/// column (or row: `line` picks which) into `norms`, and every value divided by its line's
/// norm where that is not zero.
fn divide_by_norms(at: &[(usize, usize)], v: &mut [f64], norms: &mut [f64], line: impl Fn(&(usize, usize)) -> usize) {
    norms.iter_mut().for_each(|s| *s = 0.0);
    for (p, x) in at.iter().zip(v.iter()) {
        norms[line(p)] += x * x;
    }
    norms.iter_mut().for_each(|s| *s = s.sqrt());
    for (p, x) in at.iter().zip(v.iter_mut()) {
        let n = norms[line(p)];
        if n > 0.0 {
            *x /= n;
        }
    }
}

/// The relative residual `‖Ū·y‖ / (‖Ū‖·‖y‖)` of `x` in the matrix `n × n` given by its
/// `triplets` (repeated positions summed), as [`balance`] followed by the residual would measure
/// it in the equilibrated matrix `Ū = R·A·D⁻¹` with `y = D·x`, but over the nonzeros only and
/// with [`RESIDUAL_BALANCING_PASSES`] passes; `‖Ū‖` is [`largest_singular_value_bound`]'s,
/// at most `σ_max(Ū)`, so that the residual is not understated.
pub(crate) fn balanced_residual(n: usize, triplets: &[(usize, usize, f64)], x: &[f64]) -> f64 {
    let mut entries: Vec<(usize, usize, f64)> = triplets.to_vec();
    entries.sort_by_key(|&(r, c, _)| (c, r));
    let mut at: Vec<(usize, usize)> = Vec::with_capacity(entries.len());
    let mut v: Vec<f64> = Vec::with_capacity(entries.len());
    for (r, c, x) in entries {
        if at.last() == Some(&(r, c)) {
            *v.last_mut().expect("a value per position") += x;
        } else {
            at.push((r, c));
            v.push(x);
        }
    }
    let col_scale = balance_passes(n, n, &at, &mut v, RESIDUAL_BALANCING_PASSES);
    let y: Vec<f64> = x.iter().zip(&col_scale).map(|(a, d)| a * d).collect();
    let mut r = vec![0.0; n];
    for (&(i, j), a) in at.iter().zip(&v) {
        r[i] += a * y[j];
    }
    let norm = |u: &[f64]| u.iter().map(|t| t * t).sum::<f64>().sqrt();
    let balanced: Vec<(usize, usize, f64)> = at.iter().zip(&v).map(|(&(i, j), &a)| (i, j, a)).collect();
    let sigma = largest_singular_value_bound(n, n, &balanced);
    norm(&r) / (sigma.max(1e-300) * norm(&y).max(1e-300))
}

/// A lower bound of the largest singular value of the `rows × cols` matrix of the distinct
/// `entries`, close to it: power iteration on `AᵀA` from the unit vector of the largest
/// column (so never below that column's norm) until the estimate moves by less than 1 % (at
/// most 12 steps). Each estimate `‖A·x‖` with `‖x‖ = 1` is at most `σ_max`, so a residual
/// divided by it is not understated.
pub(crate) fn largest_singular_value_bound(rows: usize, cols: usize, entries: &[(usize, usize, f64)]) -> f64 {
    let mut col_sq = vec![0.0_f64; cols];
    for &(_, c, v) in entries {
        col_sq[c] += v * v;
    }
    let Some(start) = (0..cols).max_by(|&i, &j| col_sq[i].total_cmp(&col_sq[j])) else {
        return 0.0;
    };
    let mut x = vec![0.0; cols];
    x[start] = 1.0;
    let mut y = vec![0.0; rows];
    let mut best = 0.0_f64;
    for _ in 0..12 {
        y.iter_mut().for_each(|v| *v = 0.0);
        for &(r, c, v) in entries {
            y[r] += v * x[c];
        }
        let sigma = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(sigma.is_finite() && sigma > 0.0) {
            return best;
        }
        let settled = (sigma - best).abs() <= 1e-2 * sigma;
        best = best.max(sigma);
        if settled {
            break;
        }
        // x ← Aᵀy / ‖Aᵀy‖.
        x.iter_mut().for_each(|v| *v = 0.0);
        for &(r, c, v) in entries {
            x[c] += v * y[r];
        }
        let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return best;
        }
        x.iter_mut().for_each(|v| *v /= norm);
    }
    best
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use nalgebra::DVector;

    /// A seeded random sparse `n × n` matrix with a few entries per row over many magnitudes
    /// (the stacked matrix mixes displacements with forces of `EI ~ 10⁹`), as triplets.
    pub(crate) fn random_sparse(rng: &mut fastrand::Rng, n: usize) -> Vec<(usize, usize, f64)> {
        let mut t = Vec::new();
        for r in 0..n {
            for k in 0..3 {
                let c = if k == 0 { r } else { rng.usize(0..n) };
                let magnitude = 10f64.powi(rng.i32(-6..=9));
                t.push((r, c, (rng.f64() - 0.5) * magnitude));
            }
        }
        t
    }

    fn dense(n: usize, t: &[(usize, usize, f64)]) -> DMatrix<f64> {
        let mut a = DMatrix::zeros(n, n);
        for &(r, c, v) in t {
            a[(r, c)] += v;
        }
        a
    }

    #[test]
    fn singular_value_bound_is_below_and_near_the_largest() {
        let mut rng = fastrand::Rng::with_seed(7);
        for case in 0..40 {
            let n = rng.usize(2..40);
            let t = random_sparse(&mut rng, n);
            let a = dense(n, &t);
            let distinct: Vec<(usize, usize, f64)> = (0..n)
                .flat_map(|c| (0..n).map(move |r| (r, c)))
                .filter(|&(r, c)| a[(r, c)] != 0.0)
                .map(|(r, c)| (r, c, a[(r, c)]))
                .collect();
            let bound = largest_singular_value_bound(n, n, &distinct);
            let smax = a.singular_values().max();
            let largest_column = a.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
            assert!(bound <= smax * (1.0 + 1e-12), "case {case}: {bound} > σ_max {smax}");
            assert!(
                bound >= largest_column * (1.0 - 1e-12),
                "case {case}: {bound} < {largest_column}"
            );
            // Not a proof, a check that the steps help: within a factor two of σ_max.
            assert!(bound >= 0.5 * smax, "case {case}: {bound} against σ_max {smax}");
        }
    }

    /// The residual of a null vector is at rounding whatever the scaling of rows and columns;
    /// that of a random vector is far from it; and it agrees with the dense residual of
    /// [`balance`] and the SVD within the factor that the fewer passes and the bound allow.
    #[test]
    fn balanced_residual_of_null_and_random_vectors() {
        let mut rng = fastrand::Rng::with_seed(11);
        for case in 0..30 {
            let n = rng.usize(3..30);
            let mut t = random_sparse(&mut rng, n);
            // Make column 0 the negative sum of column 1 scaled: a known null vector.
            let (s0, s1) = (10f64.powi(rng.i32(-4..=4)), 10f64.powi(rng.i32(-4..=4)));
            t.retain(|&(_, c, _)| c != 0);
            let col1: Vec<(usize, f64)> = t.iter().filter(|e| e.1 == 1).map(|e| (e.0, e.2)).collect();
            for (r, v) in col1 {
                t.push((r, 0, -v * s1 / s0));
            }
            let mut x = vec![0.0; n];
            x[0] = s0;
            x[1] = s1;
            let null = balanced_residual(n, &t, &x);
            assert!(null < 1e-14, "case {case}: null vector residual {null}");
            let y: Vec<f64> = (0..n).map(|_| rng.f64() - 0.5).collect();
            let random = balanced_residual(n, &t, &y);
            let mut a = dense(n, &t);
            let d = balance(&mut a);
            let yd = DVector::from_iterator(n, (0..n).map(|j| y[j] * d[j]));
            let reference = (&a * &yd).norm() / (a.singular_values().max() * yd.norm());
            assert!(
                random > 0.05 * reference && random < 20.0 * reference,
                "case {case}: {random} against {reference}"
            );
        }
    }
}
