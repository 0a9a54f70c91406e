//! Eigenvalues of a dense real matrix: Householder reduction to Hessenberg form, then the
//! implicit double-shift (Francis) QR iteration with exceptional shifts, eigenvalues only
//! (EISPACK `hqr`). nalgebra's Schur decomposition has no exceptional shifts and was seen to
//! stall on matrices with repeated eigenvalues, hence this implementation.

use nalgebra::{Complex, DMatrix};

/// Eigenvalues of the square matrix `a`; `None` if the QR iteration does not converge.
pub(crate) fn eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    let n = a.nrows();
    if n == 0 {
        return Some(Vec::new());
    }
    // 1-based row-major working copy, (n+1)×(n+1).
    let s = n + 1;
    let mut h = vec![0.0; s * s];
    for i in 0..n {
        for j in 0..n {
            h[(i + 1) * s + j + 1] = a[(i, j)];
        }
    }
    hessenberg(&mut h, n);
    hqr(&mut h, n)
}

/// Householder reduction of the 1-based `n×n` matrix in `h` to upper Hessenberg form.
fn hessenberg(h: &mut [f64], n: usize) {
    let s = n + 1;
    let mut v = vec![0.0; s];
    let mut wrow = vec![0.0; s];
    for k in 1..n.saturating_sub(1) {
        // Column k, rows k+1..=n.
        let alpha_scale: f64 = (k + 1..=n).map(|i| h[i * s + k].abs()).fold(0.0, f64::max);
        if alpha_scale == 0.0 {
            continue;
        }
        let mut norm2 = 0.0;
        for i in k + 1..=n {
            v[i] = h[i * s + k] / alpha_scale;
            norm2 += v[i] * v[i];
        }
        let norm = norm2.sqrt();
        let alpha = if v[k + 1] >= 0.0 { -norm } else { norm };
        v[k + 1] -= alpha;
        let vnorm2: f64 = (k + 1..=n).map(|i| v[i] * v[i]).sum();
        if vnorm2 == 0.0 {
            continue;
        }
        let beta = 2.0 / vnorm2;
        // Left: H ← (I − β v vᵀ) H on rows k+1..n, columns k..n.
        for x in wrow.iter_mut() {
            *x = 0.0;
        }
        for i in k + 1..=n {
            let vi = v[i];
            if vi != 0.0 {
                let row = &h[i * s..(i + 1) * s];
                for j in k..=n {
                    wrow[j] += vi * row[j];
                }
            }
        }
        for i in k + 1..=n {
            let f = beta * v[i];
            if f != 0.0 {
                let row = &mut h[i * s..(i + 1) * s];
                for j in k..=n {
                    row[j] -= f * wrow[j];
                }
            }
        }
        // Right: H ← H (I − β v vᵀ) on all rows, columns k+1..n.
        for i in 1..=n {
            let row = &mut h[i * s..(i + 1) * s];
            let mut d = 0.0;
            for j in k + 1..=n {
                d += row[j] * v[j];
            }
            let f = beta * d;
            if f != 0.0 {
                for j in k + 1..=n {
                    row[j] -= f * v[j];
                }
            }
        }
        h[(k + 1) * s + k] = alpha * alpha_scale;
        for i in k + 2..=n {
            h[i * s + k] = 0.0;
        }
    }
}

fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 {
        a.abs()
    } else {
        -a.abs()
    }
}

/// Eigenvalues of the 1-based upper Hessenberg matrix in `a` (destroyed).
#[allow(clippy::many_single_char_names)]
fn hqr(a: &mut [f64], n: usize) -> Option<Vec<Complex<f64>>> {
    let s_ = n + 1;
    let idx = |i: usize, j: usize| i * s_ + j;
    let mut wr = vec![0.0; n + 1];
    let mut wi = vec![0.0; n + 1];
    let mut anorm = 0.0;
    for i in 1..=n {
        for j in i.saturating_sub(1).max(1)..=n {
            anorm += a[idx(i, j)].abs();
        }
    }
    let mut nn = n;
    let mut t = 0.0;
    let (mut p, mut q, mut r, mut s, mut w, mut x, mut y, mut z);
    while nn >= 1 {
        let mut its = 0;
        loop {
            let mut l = nn;
            while l >= 2 {
                s = a[idx(l - 1, l - 1)].abs() + a[idx(l, l)].abs();
                if s == 0.0 {
                    s = anorm;
                }
                if a[idx(l, l - 1)].abs() + s == s {
                    a[idx(l, l - 1)] = 0.0;
                    break;
                }
                l -= 1;
            }
            x = a[idx(nn, nn)];
            if l == nn {
                wr[nn] = x + t;
                wi[nn] = 0.0;
                nn -= 1;
                break;
            }
            y = a[idx(nn - 1, nn - 1)];
            w = a[idx(nn, nn - 1)] * a[idx(nn - 1, nn)];
            if l == nn - 1 {
                p = 0.5 * (y - x);
                q = p * p + w;
                z = q.abs().sqrt();
                x += t;
                if q >= 0.0 {
                    z = p + sign(z, p);
                    wr[nn - 1] = x + z;
                    wr[nn] = x + z;
                    if z != 0.0 {
                        wr[nn] = x - w / z;
                    }
                    wi[nn - 1] = 0.0;
                    wi[nn] = 0.0;
                } else {
                    wr[nn - 1] = x + p;
                    wr[nn] = x + p;
                    wi[nn - 1] = -z;
                    wi[nn] = z;
                }
                nn -= 2;
                break;
            }
            if its == 600 {
                return None;
            }
            if its % 10 == 0 && its > 0 {
                // Exceptional shift.
                t += x;
                for i in 1..=nn {
                    a[idx(i, i)] -= x;
                }
                s = a[idx(nn, nn - 1)].abs() + a[idx(nn - 1, nn - 2)].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            let mut m = nn - 2;
            loop {
                z = a[idx(m, m)];
                r = x - z;
                s = y - z;
                p = (r * s - w) / a[idx(m + 1, m)] + a[idx(m, m + 1)];
                q = a[idx(m + 1, m + 1)] - z - r - s;
                r = a[idx(m + 2, m + 1)];
                s = p.abs() + q.abs() + r.abs();
                p /= s;
                q /= s;
                r /= s;
                if m == l {
                    break;
                }
                let u = a[idx(m, m - 1)].abs() * (q.abs() + r.abs());
                let v = p.abs() * (a[idx(m - 1, m - 1)].abs() + z.abs() + a[idx(m + 1, m + 1)].abs());
                if u + v == v {
                    break;
                }
                m -= 1;
            }
            for i in m + 2..=nn {
                a[idx(i, i - 2)] = 0.0;
                if i != m + 2 {
                    a[idx(i, i - 3)] = 0.0;
                }
            }
            let mut k = m;
            while k < nn {
                if k != m {
                    p = a[idx(k, k - 1)];
                    q = a[idx(k + 1, k - 1)];
                    r = 0.0;
                    if k != nn - 1 {
                        r = a[idx(k + 2, k - 1)];
                    }
                    x = p.abs() + q.abs() + r.abs();
                    if x != 0.0 {
                        p /= x;
                        q /= x;
                        r /= x;
                    }
                }
                s = sign((p * p + q * q + r * r).sqrt(), p);
                if s != 0.0 {
                    if k == m {
                        if l != m {
                            a[idx(k, k - 1)] = -a[idx(k, k - 1)];
                        }
                    } else {
                        a[idx(k, k - 1)] = -s * x;
                    }
                    p += s;
                    x = p / s;
                    y = q / s;
                    z = r / s;
                    q /= p;
                    r /= p;
                    for j in k..=nn {
                        p = a[idx(k, j)] + q * a[idx(k + 1, j)];
                        if k != nn - 1 {
                            p += r * a[idx(k + 2, j)];
                            a[idx(k + 2, j)] -= p * z;
                        }
                        a[idx(k + 1, j)] -= p * y;
                        a[idx(k, j)] -= p * x;
                    }
                    let mmin = if nn < k + 3 { nn } else { k + 3 };
                    for i in l..=mmin {
                        p = x * a[idx(i, k)] + y * a[idx(i, k + 1)];
                        if k != nn - 1 {
                            p += z * a[idx(i, k + 2)];
                            a[idx(i, k + 2)] -= p * r;
                        }
                        a[idx(i, k + 1)] -= p * q;
                        a[idx(i, k)] -= p;
                    }
                }
                k += 1;
            }
            if !(a[idx(nn, nn)].is_finite()) {
                return None;
            }
        }
    }
    Some((1..=n).map(|i| Complex::new(wr[i], wi[i])).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_of_known_matrices() {
        // Companion-like matrix with eigenvalues 1, 2, 3, ±i.
        // p(x) = (x-1)(x-2)(x-3)(x^2+1) = x^5 - 6x^4 + 12x^3 - 12x^2 + 11x - 6
        let c = [-6.0, 11.0, -12.0, 12.0, -6.0];
        let mut a = DMatrix::zeros(5, 5);
        for i in 1..5 {
            a[(i, i - 1)] = 1.0;
        }
        for i in 0..5 {
            a[(i, 4)] = -c[i];
        }
        let mut e = eigenvalues(&a).expect("converges");
        e.sort_by(|p, q| (p.re, p.im).partial_cmp(&(q.re, q.im)).expect("finite"));
        let want = [
            Complex::new(0.0, -1.0),
            Complex::new(0.0, 1.0),
            Complex::new(1.0, 0.0),
            Complex::new(2.0, 0.0),
            Complex::new(3.0, 0.0),
        ];
        for (g, w) in e.iter().zip(want.iter()) {
            assert!((g - w).norm() < 1e-9, "{g} vs {w}");
        }
        // Repeated eigenvalues (the matrix on which nalgebra's Schur stalls).
        let n = 60;
        let b = DMatrix::<f64>::from_fn(n, n, |i, j| {
            ((i * 7 + j * 13) % 17) as f64 / 17.0 + if i == j { 3.0 } else { 0.0 }
        });
        let e = eigenvalues(&b).expect("converges");
        let tr: f64 = (0..n).map(|i| b[(i, i)]).sum();
        let sum: f64 = e.iter().map(|z| z.re).sum();
        assert!((tr - sum).abs() < 1e-8 * tr.abs(), "{tr} {sum}");
    }
}
