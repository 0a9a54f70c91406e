//! Double-double arithmetic (a pair of `f64`, about 106 significant bits) and a reference
//! matrix exponential computed with it, to arbitrate between two double-precision results.

/// `hi + lo` with `|lo| ≤ ulp(hi)/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dd {
    hi: f64,
    lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

impl Dd {
    const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };
    const ONE: Dd = Dd { hi: 1.0, lo: 0.0 };

    fn from_f64(x: f64) -> Self {
        Dd { hi: x, lo: 0.0 }
    }

    fn add(self, y: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, y.hi);
        let (t, f) = two_sum(self.lo, y.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        Dd { hi, lo }
    }

    fn mul(self, y: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, y.hi);
        let (hi, lo) = quick_two_sum(p, e + (self.hi * y.lo + self.lo * y.hi));
        Dd { hi, lo }
    }

    /// Division by an `f64` (here a small integer).
    fn div_f64(self, d: f64) -> Dd {
        let q1 = self.hi / d;
        let (p, e) = two_prod(q1, d);
        let (s, f) = two_sum(self.hi, -p);
        let q2 = (s + (f - e + self.lo)) / d;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo }
    }

    fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
}

type DdMat = [[Dd; 4]; 4];

fn mat_mul(a: &DdMat, b: &DdMat) -> DdMat {
    let mut c = [[Dd::ZERO; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            let mut s = Dd::ZERO;
            for k in 0..4 {
                s = s.add(a[i][k].mul(b[k][j]));
            }
            c[i][j] = s;
        }
    }
    c
}

/// `exp(a)` of a real 4×4 matrix, evaluated in double-double and rounded to `f64`: the Taylor
/// series of `exp(a/2ˢ)` with `‖a/2ˢ‖₁ ≤ 1/4` (30 terms, truncation below 10⁻⁴⁰), then `s`
/// squarings. The scaling by a power of two is exact. Used as the arbiter when the closed form
/// and the Padé approximant disagree.
pub fn expm(a: &nalgebra::Matrix4<f64>) -> nalgebra::Matrix4<f64> {
    let norm = (0..4).map(|j| a.column(j).abs().sum()).fold(0.0, f64::max);
    let mut s = 0;
    while norm * 0.5f64.powi(s) > 0.25 {
        s += 1;
    }
    let scale = 0.5f64.powi(s);
    let x: DdMat = std::array::from_fn(|i| std::array::from_fn(|j| Dd::from_f64(a[(i, j)] * scale)));
    let mut sum: DdMat = std::array::from_fn(|i| std::array::from_fn(|j| if i == j { Dd::ONE } else { Dd::ZERO }));
    let mut term = sum;
    for n in 1..=30 {
        term = mat_mul(&term, &x);
        for i in 0..4 {
            for j in 0..4 {
                term[i][j] = term[i][j].div_f64(n as f64);
                sum[i][j] = sum[i][j].add(term[i][j]);
            }
        }
    }
    for _ in 0..s {
        sum = mat_mul(&sum, &sum);
    }
    nalgebra::Matrix4::from_fn(|i, j| sum[i][j].to_f64())
}
