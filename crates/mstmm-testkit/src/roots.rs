//! Reference root iterations on real functions: grid sign changes refined by bisection, and
//! the Illinois variant of regula falsi.

/// The first `count` sign changes of `f` in `(lo, hi)` on a grid of `steps`, refined by
/// bisection to adjacent floats.
pub fn sign_changes(f: &mut dyn FnMut(f64) -> f64, lo: f64, hi: f64, steps: usize, count: usize) -> Vec<f64> {
    let mut out = Vec::new();
    let mut a = lo;
    let mut fa = f(a);
    for i in 1..=steps {
        let b = lo + (hi - lo) * i as f64 / steps as f64;
        let fb = f(b);
        if fa.signum() != fb.signum() {
            out.push(bisect(f, a, b, fa));
            if out.len() == count {
                break;
            }
        }
        a = b;
        fa = fb;
    }
    out
}

/// The sign change of `f` in `[a, b]` (`fa = f(a)`, `f(b)` of the other sign) refined by
/// bisection to adjacent floats (at most 80 halvings): their midpoint.
pub fn bisect(f: &mut dyn FnMut(f64) -> f64, a: f64, b: f64, fa: f64) -> f64 {
    let (mut x0, mut x1, mut f0) = (a, b, fa);
    for _ in 0..80 {
        let m = 0.5 * (x0 + x1);
        if m <= x0 || m >= x1 {
            break;
        }
        let fm = f(m);
        if fm.signum() == f0.signum() {
            x0 = m;
            f0 = fm;
        } else {
            x1 = m;
        }
    }
    0.5 * (x0 + x1)
}

/// Illinois regula falsi on the values of `f` in `[a, b]`, to adjacent floats or 60
/// evaluations; `None` without a sign change. On a noisy function it converges to one of the
/// sign changes in the bracket.
pub fn illinois(mut f: impl FnMut(f64) -> f64, a: f64, b: f64) -> Option<f64> {
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (f(a), f(b));
    if fa == 0.0 || fb == 0.0 || fa.signum() == fb.signum() {
        return None;
    }
    let mut side = 0;
    for i in 0..60 {
        let mut c = if i % 6 == 5 {
            0.5 * (a + b)
        } else {
            a - fa * (b - a) / (fb - fa)
        };
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        if c <= a || c >= b {
            break;
        }
        let fc = f(c);
        if fc == 0.0 {
            return Some(c);
        }
        if fc.signum() == fb.signum() {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    Some(0.5 * (a + b))
}
