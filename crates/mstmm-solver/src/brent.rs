//! Bracketing and refinement written for this crate: Brent's root finder (inverse quadratic
//! interpolation, secant and bisection) and Brent's minimiser (golden section and parabolic
//! steps). Both take the function values they already know, so no point is evaluated twice.

use crate::error::SolveError;

/// Brent's method for a root of `f` in `[a, b]` with `f(a)·f(b) ≤ 0`, given `fa = f(a)` and
/// `fb = f(b)`. Stops when the bracket is below `tol` (absolute). Returns the root and the
/// number of evaluations.
///
/// # Errors
/// [`SolveError::NoSignChange`] if `fa·fb > 0`; [`SolveError::NoConvergence`] after 200
/// iterations or when `f` returns a non-finite value.
pub fn brent_root(
    f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    tol: f64,
) -> Result<(f64, usize), SolveError> {
    brent_bracket(f, a, b, fa, fb, tol).map(|br| (br.root, br.evaluations))
}

/// The end of [`brent_bracket`]: the root (the best iterate) and the other end of the last
/// bracket, with their values (`f(root)·f(other) ≤ 0`). The bracket is as narrow as asked
/// unless `f(root)` is exactly zero (then `other` can be far; both are the root where an end
/// given was a zero).
#[derive(Debug, Clone, Copy)]
pub struct Bracket {
    /// The best iterate.
    pub root: f64,
    /// `f(root)`.
    pub f_root: f64,
    /// The other end of the last bracket.
    pub other: f64,
    /// `f(other)`.
    pub f_other: f64,
    /// Evaluations of `f`.
    pub evaluations: usize,
}

/// [`brent_root`] returning its last bracket ([`Bracket`]), for a refinement that goes on
/// from it (the secant steps and the error estimate of a simple root).
///
/// # Errors
/// As [`brent_root`].
pub fn brent_bracket(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    tol: f64,
) -> Result<Bracket, SolveError> {
    let exact = |x: f64| Bracket {
        root: x,
        f_root: 0.0,
        other: x,
        f_other: 0.0,
        evaluations: 0,
    };
    if fa == 0.0 {
        return Ok(exact(a));
    }
    if fb == 0.0 {
        return Ok(exact(b));
    }
    if fa.signum() == fb.signum() {
        return Err(SolveError::NoSignChange { a, fa, b, fb });
    }
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for evals in 0..200usize {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return Ok(Bracket {
                root: b,
                f_root: fb,
                other: c,
                f_other: fc,
                evaluations: evals,
            });
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            let min1 = 3.0 * xm * q - (tol1 * q).abs();
            let min2 = (e * q).abs();
            if 2.0 * p < min1.min(min2) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
        if !fb.is_finite() {
            return Err(SolveError::NoConvergence {
                what: "Brent root refinement (non-finite value)",
                at: b,
            });
        }
    }
    Err(SolveError::NoConvergence {
        what: "Brent root refinement",
        at: b,
    })
}

/// Brent's minimiser of `f` on `[a, b]` to absolute tolerance `tol`. Returns `(x, f(x),
/// evaluations)`.
pub fn brent_min(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, tol: f64) -> (f64, f64, usize) {
    const CGOLD: f64 = 0.381_966_011_250_105_1;
    let (mut a, mut b) = (a.min(b), a.max(b));
    let mut x = a + CGOLD * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = f(x);
    let (mut fw, mut fv) = (fx, fx);
    let mut evals = 1;
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    for _ in 0..200 {
        let xm = 0.5 * (a + b);
        let tol1 = tol + 1e-12 * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let etemp = e;
            if p.abs() < (0.5 * q * etemp).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 { x + d } else { x + tol1.copysign(d) };
        let fu = f(u);
        evals += 1;
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if fu <= fv || v == x || v == w {
                v = u;
                fv = fu;
            }
        }
    }
    (x, fx, evals)
}

#[cfg(test)]
mod tests {
    use super::{brent_bracket, brent_root};

    /// Seeded random cubics `(x − r)(x² + p·x + q)` with one root `r` in `[0, 1]` and no other
    /// real root there: the last bracket holds `r` with a sign change, is no wider than the
    /// tolerance asks, and its values are the function's.
    #[test]
    fn the_last_bracket_holds_the_root_and_is_as_narrow_as_asked() {
        let mut rng = fastrand::Rng::with_seed(3);
        for _ in 0..500 {
            let r = 0.05 + 0.9 * rng.f64();
            let p = 4.0 * rng.f64() - 2.0;
            // Complex roots of the quadratic: q > p²/4.
            let q = 0.25 * p * p + 0.1 + rng.f64();
            let f = |x: f64| (x - r) * (x * x + p * x + q);
            let tol = 10f64.powf(-3.0 - 9.0 * rng.f64());
            let br = brent_bracket(f, 0.0, 1.0, f(0.0), f(1.0), tol).unwrap();
            let (lo, hi) = (br.root.min(br.other), br.root.max(br.other));
            assert!(lo <= r + 1e-15 && r <= hi + 1e-15, "{r} outside [{lo}, {hi}]");
            // (Narrow unless the root's value is exactly zero.)
            assert!(
                br.f_root == 0.0 || hi - lo <= tol + 4.0 * f64::EPSILON,
                "width {} for tol {tol}, f(root) = {}",
                hi - lo,
                br.f_root
            );
            assert!(br.f_root * br.f_other <= 0.0);
            assert_eq!(br.f_root, f(br.root));
            assert_eq!(br.f_other, f(br.other));
            // The root is the one `brent_root` returns, with the same evaluations.
            let (root, evaluations) = brent_root(f, 0.0, 1.0, f(0.0), f(1.0), tol).unwrap();
            assert_eq!((root, evaluations), (br.root, br.evaluations));
        }
    }

    /// An end that is a root is returned at once, as both ends of the bracket.
    #[test]
    fn an_exact_zero_at_an_end_is_the_root() {
        let br = brent_bracket(|x| x - 1.0, 1.0, 2.0, 0.0, 1.0, 1e-12).unwrap();
        assert_eq!((br.root, br.other, br.evaluations), (1.0, 1.0, 0));
    }
}
