//! Sparse storage, reverse Cuthill–McKee ordering and banded factorisations.
//!
//! The assembled matrices are sparse (a few entries per row); after a bandwidth-reducing
//! ordering `K − σM` is factored by a banded LU with partial pivoting (LAPACK `gbtrf`
//! layout, `O(n·kl·(kl+ku))`) and `M` by a banded Cholesky factorisation.

use std::collections::VecDeque;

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

    /// The same matrix with rows and columns renumbered: entry `(i, j)` moves to
    /// `(new[i], new[j])`.
    pub fn permuted(&self, new: &[usize]) -> Csr {
        let mut t = Vec::with_capacity(self.val.len());
        for i in 0..self.n {
            for (j, v) in self.row(i) {
                t.push((new[i], new[j], v));
            }
        }
        Csr::from_triplets(self.n, t)
    }

    /// The transpose.
    pub fn transpose(&self) -> Csr {
        let mut t = Vec::with_capacity(self.val.len());
        for i in 0..self.n {
            t.extend(self.row(i).map(|(j, v)| (j, i, v)));
        }
        Csr::from_triplets(self.n, t)
    }

    /// Lower and upper bandwidths.
    pub fn bandwidths(&self) -> (usize, usize) {
        let (mut kl, mut ku) = (0, 0);
        for i in 0..self.n {
            for (j, _) in self.row(i) {
                if j < i {
                    kl = kl.max(i - j);
                } else {
                    ku = ku.max(j - i);
                }
            }
        }
        (kl, ku)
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
}

/// Reverse Cuthill–McKee ordering of the (symmetrised) pattern of `a`: returns `new[old]`.
pub(crate) fn rcm(a: &Csr) -> Vec<usize> {
    let n = a.n;
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        for (j, _) in a.row(i) {
            if i != j {
                adj[i].push(j);
                adj[j].push(i);
            }
        }
    }
    for l in adj.iter_mut() {
        l.sort_unstable();
        l.dedup();
    }
    let deg: Vec<usize> = adj.iter().map(Vec::len).collect();
    let mut visited = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let bfs = |start: usize, visited: &mut Vec<bool>, out: &mut Vec<usize>| -> usize {
        // Returns the index in `out` where the last level starts.
        let mut queue = VecDeque::new();
        queue.push_back((start, 0usize));
        visited[start] = true;
        let mut last_level = 0;
        let mut last_level_start = out.len();
        while let Some((v, lev)) = queue.pop_front() {
            if lev != last_level {
                last_level = lev;
                last_level_start = out.len();
            }
            out.push(v);
            let mut nb: Vec<usize> = adj[v].iter().copied().filter(|&w| !visited[w]).collect();
            nb.sort_by_key(|&w| (deg[w], w));
            for w in nb {
                visited[w] = true;
                queue.push_back((w, lev + 1));
            }
        }
        last_level_start
    };
    for s in 0..n {
        if visited[s] {
            continue;
        }
        // Pseudo-peripheral start: BFS from the minimum-degree vertex of the component, then
        // restart from a minimum-degree vertex of the last level.
        let mut comp = Vec::new();
        let mut tmp_visited = visited.clone();
        bfs(s, &mut tmp_visited, &mut comp);
        let start0 = comp.iter().copied().min_by_key(|&v| (deg[v], v)).unwrap_or(s);
        let mut probe = Vec::new();
        let mut probe_visited = visited.clone();
        let last = bfs(start0, &mut probe_visited, &mut probe);
        let start = probe[last..]
            .iter()
            .copied()
            .min_by_key(|&v| (deg[v], v))
            .unwrap_or(start0);
        bfs(start, &mut visited, &mut order);
    }
    order.reverse();
    let mut new = vec![0usize; n];
    for (k, &old) in order.iter().enumerate() {
        new[old] = k;
    }
    new
}

/// Banded LU factorisation with partial pivoting, `P A = L U`.
///
/// Row `i` of the working array holds columns `i − kl ..= i + kl + ku`.
#[derive(Debug, Clone)]
pub(crate) struct BandLu {
    n: usize,
    kl: usize,
    ku: usize,
    w: usize,
    a: Vec<f64>,
    lmul: Vec<f64>,
    piv: Vec<usize>,
    /// Symmetric diagonal scaling `D`: `D A D` is factored (`D_ii = |A_ii|^{-1/2}`). Without
    /// it a mesh with very short elements (where `EI/h³` and `EI/h` entries meet entries of
    /// longer elements) loses most of its digits in the pivoting.
    scale: Vec<f64>,
    /// Smallest and largest |pivot| (of the scaled matrix).
    pub pivot_range: (f64, f64),
}

impl BandLu {
    /// Factors `a`; returns `None` when a pivot column is exactly zero.
    pub fn new(a: &Csr) -> Option<BandLu> {
        let n = a.n;
        let (kl, ku) = a.bandwidths();
        let w = 2 * kl + ku + 1;
        let mut s = vec![0.0; n * w];
        let idx = |i: usize, j: usize| i * w + (j + kl - i);
        let mut diag = vec![0.0f64; n];
        for i in 0..n {
            for (j, v) in a.row(i) {
                if j == i {
                    diag[i] += v;
                }
            }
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
        for i in 0..n {
            for (j, v) in a.row(i) {
                s[idx(i, j)] += scale[i] * v * scale[j];
            }
        }
        let mut lmul = vec![0.0; n * kl.max(1)];
        let mut piv = vec![0usize; n];
        let (mut pmin, mut pmax) = (f64::INFINITY, 0.0f64);
        for i in 0..n {
            let rmax = (i + kl).min(n - 1);
            let mut p = i;
            let mut best = s[idx(i, i)].abs();
            for r in i + 1..=rmax {
                let v = s[idx(r, i)].abs();
                if v > best {
                    best = v;
                    p = r;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return None;
            }
            piv[i] = p;
            let cend = (i + kl + ku).min(n - 1);
            if p != i {
                for c in i..=cend {
                    s.swap(idx(i, c), idx(p, c));
                }
            }
            let d = s[idx(i, i)];
            pmin = pmin.min(d.abs());
            pmax = pmax.max(d.abs());
            for r in i + 1..=rmax {
                let m = s[idx(r, i)] / d;
                lmul[i * kl + (r - i - 1)] = m;
                s[idx(r, i)] = 0.0;
                if m != 0.0 {
                    for c in i + 1..=cend {
                        let u = s[idx(i, c)];
                        s[idx(r, c)] -= m * u;
                    }
                }
            }
        }
        Some(BandLu {
            n,
            kl,
            ku,
            w,
            a: s,
            lmul,
            piv,
            scale,
            pivot_range: (pmin, pmax),
        })
    }

    /// Solves `A x = b` in place.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let (n, kl, ku, w) = (self.n, self.kl, self.ku, self.w);
        for (v, d) in b.iter_mut().zip(&self.scale) {
            *v *= d;
        }
        for i in 0..n {
            let p = self.piv[i];
            if p != i {
                b.swap(i, p);
            }
            let bi = b[i];
            if bi != 0.0 {
                let rmax = (i + kl).min(n - 1);
                for r in i + 1..=rmax {
                    b[r] -= self.lmul[i * kl + (r - i - 1)] * bi;
                }
            }
        }
        for i in (0..n).rev() {
            let cend = (i + kl + ku).min(n - 1);
            let row = &self.a[i * w..(i + 1) * w];
            let mut sum = b[i];
            for c in i + 1..=cend {
                sum -= row[c + kl - i] * b[c];
            }
            b[i] = sum / row[kl];
        }
        for (v, d) in b.iter_mut().zip(&self.scale) {
            *v *= d;
        }
    }
}

/// Banded Cholesky factorisation `A = L Lᵀ` of a symmetric positive definite matrix.
#[derive(Debug, Clone)]
pub(crate) struct BandCholesky {
    n: usize,
    kb: usize,
    /// Row `i` holds `L[i, i−kb ..= i]`.
    l: Vec<f64>,
}

impl BandCholesky {
    /// Factors the symmetric matrix `a` (its lower triangle is used). On breakdown returns the
    /// index of the row whose pivot is not safely positive.
    pub fn new(a: &Csr) -> Result<BandCholesky, usize> {
        let n = a.n;
        let (kb, _) = a.bandwidths();
        let w = kb + 1;
        let mut l = vec![0.0; n * w];
        let mut diag = vec![0.0; n];
        for i in 0..n {
            for (j, v) in a.row(i) {
                if j <= i {
                    l[i * w + (j + kb - i)] += v;
                }
                if j == i {
                    diag[i] += v;
                }
            }
        }
        for i in 0..n {
            let j0 = i.saturating_sub(kb);
            for j in j0..=i {
                let mut s = l[i * w + (j + kb - i)];
                let k0 = j0.max(j.saturating_sub(kb));
                for k in k0..j {
                    s -= l[i * w + (k + kb - i)] * l[j * w + (k + kb - j)];
                }
                if j == i {
                    if !(diag[i] > 0.0 && s > 1e-12 * diag[i] && s.is_finite()) {
                        return Err(i);
                    }
                    l[i * w + kb] = s.sqrt();
                } else {
                    l[i * w + (j + kb - i)] = s / l[j * w + kb];
                }
            }
        }
        Ok(BandCholesky { n, kb, l })
    }

    /// Solves `A x = b` in place.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let (n, kb) = (self.n, self.kb);
        let w = kb + 1;
        for i in 0..n {
            let mut s = b[i];
            for k in i.saturating_sub(kb)..i {
                s -= self.l[i * w + (k + kb - i)] * b[k];
            }
            b[i] = s / self.l[i * w + kb];
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for r in i + 1..(i + kb + 1).min(n) {
                s -= self.l[r * w + (i + kb - r)] * b[r];
            }
            b[i] = s / self.l[i * w + kb];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random_band(n: usize, seed: u64, spd: bool) -> Csr {
        let mut state = seed;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % 10_000) as f64 / 5_000.0 - 1.0
        };
        let mut t = Vec::new();
        for i in 0..n {
            for j in i.saturating_sub(3)..(i + 4).min(n) {
                let v = next();
                t.push((i, j, v));
                if spd {
                    t.push((j, i, v));
                }
            }
            t.push((i, i, if spd { 20.0 } else { 0.1 }));
        }
        // A far coupling, like a spring between two beams.
        t.push((0, n - 1, 0.5));
        t.push((n - 1, 0, 0.5));
        Csr::from_triplets(n, t)
    }

    #[test]
    fn band_lu_solves_after_rcm() {
        let a = random_band(40, 7, false);
        let new = rcm(&a);
        let ap = a.permuted(&new);
        let (kl, ku) = ap.bandwidths();
        assert!(kl <= 8 && ku <= 8, "rcm bandwidths {kl} {ku}");
        let lu = BandLu::new(&ap).expect("nonsingular");
        let x: Vec<f64> = (0..40).map(|i| (i as f64).sin()).collect();
        let mut b = vec![0.0; 40];
        ap.mul_vec(&x, &mut b);
        lu.solve_in_place(&mut b);
        let err = x.iter().zip(&b).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
        assert!(err < 1e-10, "{err}");
    }

    #[test]
    fn band_cholesky_solves() {
        let a = random_band(30, 11, true);
        let ap = a.permuted(&rcm(&a));
        let ch = BandCholesky::new(&ap).expect("spd");
        let x: Vec<f64> = (0..30).map(|i| (i as f64).cos()).collect();
        let mut b = vec![0.0; 30];
        ap.mul_vec(&x, &mut b);
        ch.solve_in_place(&mut b);
        let err = x.iter().zip(&b).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
        assert!(err < 1e-12, "{err}");
    }
}
