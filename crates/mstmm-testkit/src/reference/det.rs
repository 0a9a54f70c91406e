//! The numeric half of the reference: the matrix assembled at `ω` into its band storage, the
//! power-of-two row and column scaling, the determinant by banded LU with partial pivoting,
//! and the Illinois iteration on its sign. (The layout of nodes, unknowns and rows is built
//! once, in the parent module.)

use super::*;

impl Reference {
    /// Assembles the (unscaled) matrix at `ω` into the band storage.
    fn assemble(&mut self, omega: f64) {
        self.band.iter_mut().for_each(|v| *v = Dd::ZERO);
        let w2 = Dd::new(omega) * Dd::new(omega);
        let groups = std::mem::take(&mut self.groups);
        let jumps = std::mem::take(&mut self.jumps);
        for (row, g) in &groups {
            match g {
                Group::Start { col, zero } => {
                    let mut r = *row;
                    for e in 0..4 {
                        if zero[e] {
                            self.put(r, col + e, Dd::ONE);
                            r += 1;
                        }
                    }
                }
                Group::Transfer {
                    from,
                    to,
                    node,
                    ei,
                    mass,
                    axial,
                    length,
                    v_state,
                } => {
                    let u = expm_beam(*ei, *mass, *axial, *length, w2, *v_state);
                    let follower = Dd::new(jumps[*node].follower);
                    let (f, c) = jumps[*node].coefficients(w2);
                    let springs = &jumps[*node].springs;
                    for q in 0..4 {
                        let r = row + q;
                        for e in 0..4 {
                            let mut v = u[q][e];
                            if e == 0 {
                                v += u[q][3] * f;
                            }
                            if e == 1 {
                                v += u[q][2] * c + u[q][3] * follower;
                            }
                            self.put(r, from + e, v);
                        }
                        self.put(r, to + q, -Dd::ONE);
                        for (other, k) in springs {
                            self.put(r, *other, u[q][3].mul_f64(*k));
                        }
                    }
                }
                Group::End { col, node, zero } => {
                    let (f, c) = jumps[*node].coefficients(w2);
                    let springs = &jumps[*node].springs;
                    let mut r = *row;
                    for e in 0..4 {
                        if !zero[e] {
                            continue;
                        }
                        self.put(r, col + e, Dd::ONE);
                        if e == 2 {
                            self.put(r, col + 1, c);
                        }
                        if e == 3 {
                            self.put(r, *col, f);
                            for (other, k) in springs {
                                self.put(r, *other, Dd::new(*k));
                            }
                        }
                        r += 1;
                    }
                }
            }
        }
        self.groups = groups;
        self.jumps = jumps;
    }

    fn band_range(&self, r: usize) -> std::ops::Range<usize> {
        r.saturating_sub(self.kl)..(r + self.kl + self.ku + 1).min(self.n)
    }

    /// Chooses the power-of-two row and column scales from the matrix at `omega` (rows first,
    /// then columns of the row-scaled matrix). They stay fixed until the next call, so that
    /// the determinant is a smooth function of `ω` between calls.
    pub fn rescale(&mut self, omega: f64) {
        self.assemble(omega);
        for r in 0..self.n {
            let m = self
                .band_range(r)
                .map(|c| self.band[self.idx(r, c)].hi.abs())
                .fold(0.0, f64::max);
            self.row_scale[r] = if m > 0.0 { -exponent(m) } else { 0 };
        }
        let mut cmax = vec![0.0_f64; self.n];
        for r in 0..self.n {
            for c in self.band_range(r) {
                let v = self.band[self.idx(r, c)].hi.abs() * crate::dd::pow2(self.row_scale[r].clamp(-1000, 1000));
                cmax[c] = cmax[c].max(v);
            }
        }
        for c in 0..self.n {
            self.col_scale[c] = if cmax[c] > 0.0 { -exponent(cmax[c]) } else { 0 };
        }
    }

    /// The determinant of the scaled system at `ω` (rad/s): banded LU with partial pivoting in
    /// double-double.
    pub fn det(&mut self, omega: f64) -> DdDet {
        self.evaluations += 1;
        self.assemble(omega);
        for r in 0..self.n {
            for c in self.band_range(r) {
                let i = self.idx(r, c);
                self.band[i] = self.band[i].mul_pow2(self.row_scale[r] + self.col_scale[c]);
            }
        }
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let w = 2 * kl + ku + 1;
        let mut sign = 1.0;
        let mut mant = Dd::ONE;
        let mut exp: i64 = 0;
        for k in 0..n {
            let last_row = (k + kl + 1).min(n);
            let last_col = (k + kl + ku + 1).min(n);
            let mut p = k;
            let mut best = self.band[self.idx(k, k)].abs();
            for r in k + 1..last_row {
                let v = self.band[self.idx(r, k)].abs();
                if v.hi > best.hi || (v.hi == best.hi && v.lo > best.lo) {
                    best = v;
                    p = r;
                }
            }
            if best.is_zero() {
                return DdDet {
                    sign: 0.0,
                    mantissa: Dd::ZERO,
                    exponent: 0,
                };
            }
            if p != k {
                sign = -sign;
                for c in k..last_col {
                    let (a, b) = (self.idx(k, c), self.idx(p, c));
                    self.band.swap(a, b);
                }
            }
            let pivot = self.band[self.idx(k, k)];
            if pivot.hi < 0.0 {
                sign = -sign;
            }
            mant *= pivot.abs();
            let e = exponent(mant.hi);
            mant = mant.mul_pow2(-e);
            exp += e as i64;
            let inv = Dd::ONE / pivot;
            let base_k = k * w + kl - k;
            for r in k + 1..last_row {
                let base_r = r * w + kl - r;
                let l = self.band[base_r + k] * inv;
                if l.is_zero() {
                    continue;
                }
                for c in k + 1..last_col {
                    let t = self.band[base_k + c];
                    if !t.is_zero() {
                        self.band[base_r + c] -= l * t;
                    }
                }
            }
        }
        let shift: i64 = self.row_scale.iter().map(|&s| s as i64).sum::<i64>()
            + self.col_scale.iter().map(|&s| s as i64).sum::<i64>();
        DdDet {
            sign,
            mantissa: mant,
            exponent: exp - shift,
        }
    }

    /// The root in `[a, b]` (a sign change of the determinant, checked), refined by the
    /// Illinois variant of regula falsi with bisection safeguards until the bracket is a few
    /// ulps wide. Returns `None` when the determinant has the same sign at both ends.
    pub fn root_in(&mut self, a: f64, b: f64) -> Option<f64> {
        self.rescale(0.5 * (a + b));
        let (mut a, mut b) = (a, b);
        let (mut fa, mut fb) = (self.det(a), self.det(b));
        if fa.sign == 0.0 {
            return Some(a);
        }
        if fb.sign == 0.0 {
            return Some(b);
        }
        if fa.sign == fb.sign {
            return None;
        }
        let (mut wa, mut wb) = (1.0_f64, 1.0_f64);
        let mut side = 0;
        for iter in 0..400 {
            let mid = 0.5 * (a + b);
            if mid <= a || mid >= b {
                break;
            }
            let shift = fa.exponent.max(fb.exponent);
            let (va, vb) = (wa * fa.scaled(shift), wb * fb.scaled(shift));
            let mut c = if iter % 8 == 7 || va == vb {
                0.5 * (a + b)
            } else {
                a + (b - a) * (va / (va - vb))
            };
            // A secant step below one ulp lands on an end: step one ulp inside instead, which
            // decides between the end and its neighbour.
            if c <= a {
                c = next_toward(a, b);
            } else if c >= b {
                c = next_toward(b, a);
            }
            if !(c > a && c < b) {
                c = 0.5 * (a + b);
            }
            let fc = self.det(c);
            if std::env::var("DD_TRACE").is_ok() {
                eprintln!(
                    "{iter}: a {a:e} b {b:e} c {c:e} va {va:e} vb {vb:e} fc {:e}",
                    fc.scaled(shift)
                );
            }
            if fc.sign == 0.0 {
                return Some(c);
            }
            if fc.sign == fb.sign {
                b = c;
                fb = fc;
                wb = 1.0;
                if side == 1 {
                    wa *= 0.5;
                }
                side = 1;
            } else {
                a = c;
                fa = fc;
                wa = 1.0;
                if side == -1 {
                    wb *= 0.5;
                }
                side = -1;
            }
        }
        // Adjacent floats: the one with the smaller |Δ|.
        let shift = fa.exponent.max(fb.exponent);
        Some(if fa.scaled(shift).abs() <= fb.scaled(shift).abs() {
            a
        } else {
            b
        })
    }
}

/// The float next to `x` in the direction of `y`.
fn next_toward(x: f64, y: f64) -> f64 {
    if x == y || !x.is_finite() {
        return x;
    }
    let bits = x.to_bits();
    let up = y > x;
    let next = if x == 0.0 {
        if up {
            1
        } else {
            1 | (1 << 63)
        }
    } else if (x > 0.0) == up {
        bits + 1
    } else {
        bits - 1
    };
    f64::from_bits(next)
}
