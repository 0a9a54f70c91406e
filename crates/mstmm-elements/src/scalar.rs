//! The scalar field of a frequency evaluation: real `ω²` for the root search, complex `ω²` for
//! the argument-principle root count. Both share one closed form of the beam matrix.

use nalgebra::{Complex, ComplexField};

/// A scalar in which `ω²` and the transfer matrices are evaluated (`f64` or `Complex<f64>`).
///
/// Besides the field operations it provides the entire functions of `w = μ l²` the closed form
/// of the beam transfer matrix needs, written so that no cancellation occurs for small `|w|`.
pub trait Scalar: ComplexField<RealField = f64> + Copy {
    /// `cosh(√w) − 1`, entire in `w` (for `w < 0` this is `cos(√−w) − 1`).
    fn cosh_sqrt_m1(w: Self) -> Self;
    /// `sinh(√w)/√w − 1`, entire in `w` (for `w < 0` this is `sin(√−w)/√−w − 1`).
    fn shc_sqrt_m1(w: Self) -> Self;
    /// `sinh(√w)/√w`.
    fn shc_sqrt(w: Self) -> Self {
        Self::shc_sqrt_m1(w) + Self::one()
    }
    /// `cosh(√w)`.
    fn cosh_sqrt(w: Self) -> Self {
        Self::cosh_sqrt_m1(w) + Self::one()
    }
    /// Whether the field is the real line (`f64`).
    const REAL: bool;
    /// The value as a complex number.
    fn to_complex(self) -> Complex<f64>;
    /// A complex number in this field: for `f64` its real part.
    fn from_complex(z: Complex<f64>) -> Self;
}

/// `|w|` below which the power series are used.
const SERIES_LIMIT: f64 = 1.0;
/// Terms kept in the series; `1/(2·16)!` is far below one ulp for `|w| ≤ 1`.
const SERIES_TERMS: usize = 16;

/// `Σ_{n≥1} wⁿ/(2n+offset)!` for `offset` 0 (cosh − 1) or 1 (sinh x/x − 1).
fn series_m1<T: ComplexField<RealField = f64> + Copy>(w: T, offset: usize) -> T {
    let mut term = T::one();
    let mut sum = T::zero();
    for n in 1..=SERIES_TERMS {
        let a = (2 * n + offset - 1) as f64;
        let b = (2 * n + offset) as f64;
        term = term * w / T::from_real(a * b);
        sum += term;
    }
    sum
}

impl Scalar for f64 {
    const REAL: bool = true;
    fn to_complex(self) -> Complex<f64> {
        Complex::new(self, 0.0)
    }
    fn from_complex(z: Complex<f64>) -> f64 {
        z.re
    }

    fn cosh_sqrt_m1(w: f64) -> f64 {
        if w.abs() < SERIES_LIMIT {
            series_m1(w, 0)
        } else if w > 0.0 {
            w.sqrt().cosh() - 1.0
        } else {
            // cos x − 1 = −2 sin²(x/2), no cancellation.
            let h = 0.5 * (-w).sqrt();
            -2.0 * h.sin() * h.sin()
        }
    }

    fn shc_sqrt_m1(w: f64) -> f64 {
        if w.abs() < SERIES_LIMIT {
            series_m1(w, 1)
        } else if w > 0.0 {
            let x = w.sqrt();
            x.sinh() / x - 1.0
        } else {
            let x = (-w).sqrt();
            x.sin() / x - 1.0
        }
    }
}

impl Scalar for Complex<f64> {
    const REAL: bool = false;
    fn to_complex(self) -> Complex<f64> {
        self
    }
    fn from_complex(z: Complex<f64>) -> Self {
        z
    }

    fn cosh_sqrt_m1(w: Self) -> Self {
        if w.norm() < SERIES_LIMIT {
            series_m1(w, 0)
        } else {
            let h = w.sqrt() * 0.5;
            let s = h.sinh();
            s * s * 2.0
        }
    }

    fn shc_sqrt_m1(w: Self) -> Self {
        if w.norm() < SERIES_LIMIT {
            series_m1(w, 1)
        } else {
            let x = w.sqrt();
            x.sinh() / x - Complex::new(1.0, 0.0)
        }
    }
}
