//! Double-double arithmetic: an unevaluated sum `hi + lo` of two `f64` with
//! `|lo| ≤ ulp(hi)/2`, about 106 significant bits (Dekker 1971, Knuth's two-sum; the
//! algorithms of Hida, Li and Bailey's QD library). Only what the reference needs: `+ − × ÷`,
//! comparisons by magnitude and exact scaling by powers of two. No transcendental function is
//! provided or needed.

use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A double-double number `hi + lo`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dd {
    /// Leading part (the value rounded to `f64`).
    pub hi: f64,
    /// Trailing part.
    pub lo: f64,
}

/// `a + b = s + e` exactly (Knuth).
#[inline]
pub fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `a + b = s + e` exactly, for `|a| ≥ |b|` (Dekker).
#[inline]
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// `a·b = p + e` exactly (fused multiply-add).
#[inline]
pub fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// `2^e` as an `f64` for `−1022 ≤ e ≤ 1023` (exact).
#[inline]
pub fn pow2(e: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&e));
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// The binary exponent of a finite non-zero `x`: `2^e ≤ |x| < 2^(e+1)`.
#[inline]
pub fn exponent(x: f64) -> i32 {
    let bits = ((x.to_bits() >> 52) & 0x7ff) as i32;
    if bits == 0 {
        // Subnormal: scale up first.
        exponent(x * pow2(600)) - 600
    } else {
        bits - 1023
    }
}

impl Dd {
    /// Zero.
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };
    /// One.
    pub const ONE: Dd = Dd { hi: 1.0, lo: 0.0 };

    /// The exact value of an `f64`.
    #[inline]
    pub fn new(x: f64) -> Self {
        Dd { hi: x, lo: 0.0 }
    }

    /// Rounded to `f64`.
    #[inline]
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    /// `|self|`.
    #[inline]
    pub fn abs(self) -> Self {
        if self.hi < 0.0 || (self.hi == 0.0 && self.lo < 0.0) {
            -self
        } else {
            self
        }
    }

    /// Whether the value is zero.
    #[inline]
    pub fn is_zero(self) -> bool {
        self.hi == 0.0
    }

    /// `+1`, `−1` or `0`.
    #[inline]
    pub fn signum(self) -> f64 {
        if self.hi > 0.0 {
            1.0
        } else if self.hi < 0.0 {
            -1.0
        } else {
            0.0
        }
    }

    /// `self · 2^e`, exact (no over- or underflow assumed).
    #[inline]
    pub fn mul_pow2(self, e: i32) -> Self {
        let mut out = self;
        let mut e = e;
        while e != 0 {
            let step = e.clamp(-1000, 1000);
            let f = pow2(step);
            out = Dd {
                hi: out.hi * f,
                lo: out.lo * f,
            };
            e -= step;
        }
        out
    }

    /// Multiplication by an `f64`.
    #[inline]
    pub fn mul_f64(self, b: f64) -> Self {
        let (p, e) = two_prod(self.hi, b);
        let (hi, lo) = quick_two_sum(p, e + self.lo * b);
        Dd { hi, lo }
    }

    /// Division by an `f64`.
    #[inline]
    pub fn div_f64(self, d: f64) -> Self {
        let q1 = self.hi / d;
        let (p, e) = two_prod(q1, d);
        let (s, f) = two_sum(self.hi, -p);
        let q2 = (s + (f - e + self.lo)) / d;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo }
    }

    /// The square root (Newton step from the `f64` root; used only for the sub-piece
    /// design, never in the determinant).
    pub fn sqrt(self) -> Self {
        if self.hi <= 0.0 {
            return Dd::ZERO;
        }
        let x = self.hi.sqrt();
        let xx = Dd::new(x) * Dd::new(x);
        let corr = (self - xx).hi / (2.0 * x);
        let (hi, lo) = quick_two_sum(x, corr);
        Dd { hi, lo }
    }
}

impl From<f64> for Dd {
    fn from(x: f64) -> Self {
        Dd::new(x)
    }
}

impl Neg for Dd {
    type Output = Dd;
    #[inline]
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Add for Dd {
    type Output = Dd;
    #[inline]
    fn add(self, y: Dd) -> Dd {
        // The accurate ("IEEE") addition of the QD library.
        let (s, e) = two_sum(self.hi, y.hi);
        let (t, f) = two_sum(self.lo, y.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        Dd { hi, lo }
    }
}

impl Sub for Dd {
    type Output = Dd;
    #[inline]
    fn sub(self, y: Dd) -> Dd {
        self + (-y)
    }
}

impl Mul for Dd {
    type Output = Dd;
    #[inline]
    fn mul(self, y: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, y.hi);
        let (hi, lo) = quick_two_sum(p, e + (self.hi * y.lo + self.lo * y.hi));
        Dd { hi, lo }
    }
}

impl Div for Dd {
    type Output = Dd;
    #[inline]
    fn div(self, y: Dd) -> Dd {
        let q1 = self.hi / y.hi;
        let r = self - y.mul_f64(q1);
        let q2 = r.hi / y.hi;
        let r = r - y.mul_f64(q2);
        let q3 = r.hi / y.hi;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo } + Dd::new(q3)
    }
}

impl AddAssign for Dd {
    #[inline]
    fn add_assign(&mut self, y: Dd) {
        *self = *self + y;
    }
}

impl SubAssign for Dd {
    #[inline]
    fn sub_assign(&mut self, y: Dd) {
        *self = *self - y;
    }
}

impl MulAssign for Dd {
    #[inline]
    fn mul_assign(&mut self, y: Dd) {
        *self = *self * y;
    }
}

/// `exp(a)` of a real 4×4 matrix, evaluated in double-double and rounded to `f64`: the Taylor
/// series of `exp(a/2ˢ)` with `‖a/2ˢ‖₁ ≤ 1/4` (30 terms, truncation below 10⁻⁴⁰), then `s`
/// squarings. The scaling by a power of two is exact. The arbiter when two double-precision
/// transfer matrices (closed form, Padé) disagree.
///
/// ```
/// use mstmm_testkit::dd::expm;
/// let a = nalgebra::Matrix4::from_fn(|i, j| if j == i + 1 { 1.0 } else { 0.0 });
/// // A nilpotent shift: exp(a) = I + a + a²/2 + a³/6 exactly.
/// let e = expm(&a);
/// assert_eq!(e[(0, 3)], 1.0 / 6.0);
/// assert_eq!(e[(0, 2)], 0.5);
/// ```
pub fn expm(a: &nalgebra::Matrix4<f64>) -> nalgebra::Matrix4<f64> {
    type DdMat = [[Dd; 4]; 4];
    fn mat_mul(a: &DdMat, b: &DdMat) -> DdMat {
        let mut c = [[Dd::ZERO; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                let mut s = Dd::ZERO;
                for k in 0..4 {
                    s += a[i][k] * b[k][j];
                }
                c[i][j] = s;
            }
        }
        c
    }
    let norm = (0..4).map(|j| a.column(j).abs().sum()).fold(0.0, f64::max);
    let mut s = 0;
    while norm * 0.5f64.powi(s) > 0.25 {
        s += 1;
    }
    let scale = 0.5f64.powi(s);
    let x: DdMat = std::array::from_fn(|i| std::array::from_fn(|j| Dd::new(a[(i, j)] * scale)));
    let mut sum: DdMat = std::array::from_fn(|i| std::array::from_fn(|j| if i == j { Dd::ONE } else { Dd::ZERO }));
    let mut term = sum;
    for n in 1..=30 {
        term = mat_mul(&term, &x);
        for i in 0..4 {
            for j in 0..4 {
                term[i][j] = term[i][j].div_f64(n as f64);
                sum[i][j] += term[i][j];
            }
        }
    }
    for _ in 0..s {
        sum = mat_mul(&sum, &sum);
    }
    nalgebra::Matrix4::from_fn(|i, j| sum[i][j].to_f64())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_third_times_three_is_one_to_32_digits() {
        let third = Dd::ONE / Dd::new(3.0);
        let back = third * Dd::new(3.0) - Dd::ONE;
        assert!(back.abs().hi < 1e-31, "{back:?}");
        // 1/3 has lo ≠ 0: more than f64 precision.
        assert!(third.lo != 0.0);
    }

    #[test]
    fn cancellation_keeps_the_low_part() {
        // (1 + 2⁻⁶⁰) − 1 = 2⁻⁶⁰ exactly.
        let x = Dd::ONE + Dd::new(pow2(-60));
        assert_eq!((x - Dd::ONE).to_f64(), pow2(-60));
        let s = Dd::new(2.0).sqrt();
        assert!((s * s - Dd::new(2.0)).abs().hi < 1e-31);
    }

    #[test]
    fn exponent_and_scaling() {
        assert_eq!(exponent(1.0), 0);
        assert_eq!(exponent(0.75), -1);
        assert_eq!(exponent(3.0e-320), exponent(3.0e-320 * pow2(600)) - 600);
        assert_eq!(Dd::new(3.0).mul_pow2(-900).mul_pow2(1900).mul_pow2(-1000), Dd::new(3.0));
    }
}
