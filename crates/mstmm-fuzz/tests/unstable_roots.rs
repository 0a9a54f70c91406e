//! Unstable roots are reported, not refused (issue 11), against closed forms and the FE oracle.
//! Written against the API being added: `Mode::stability: Stability` (`Stable`, `Divergence`,
//! `Flutter`, exported from mstmm_solver), `Mode::omega_sq_re`, `Mode::omega_sq_im` (λ = ω²
//! itself). Only `matches!` is used on `Stability` (no `PartialEq`/`Debug` needed) and `Mode`
//! is only borrowed (no `Copy` needed).
//!
//! - **Pinned–pinned column past its Euler load** (L = 1, EI = 166.67, m̄ = 0.78, axial force
//!   `S = −k·π²EI/L²`, k = 2, 3, 10, 99.9; at exactly 100 the solve is refused, see the test).
//!   With `Y = sin(nπx/L)` in `EI·Y'''' − S·Y'' = m̄λY`:
//!   `λ_n = (nπ/L)⁴·(EI/m̄)·(1 − k/n²)` exactly. Divergent (λ < 0) for `n² < k`; `n² = k`
//!   (k = 100, n = 10) would give λ = 0 exactly (not in the list). Note that
//!   `λ_n = b·n²(n² − k)` has double roots where `n² + m² = k`: (1, 3) at k = 10 (and (6, 8) at
//!   k = 100), so that spectrum holds a repeated divergent root, and for k = 10 and 99.9 the most
//!   negative root is not n = 1. `Lowest(K)` asks for every root with `n² ≤ k` plus three; in
//!   every case here all non-positive roots are nearer zero than the first positive one, so
//!   whether "lowest" orders by λ or by |λ| they are the K asked. Reported λ sorted by real
//!   part must match the sorted closed forms: n = 1 to 1e-10 of |λ₁|, every other to
//!   1e-10·b·(n⁴ + k·n²) (the two terms of `λ_n` cancel for n² near k), imaginary parts to the
//!   same, `Divergence` for λ < 0 and `Stable` for λ > 0, and every completeness check clean.
//! - **The seed's two-beam model** (examples/models/two_beam_three_springs.json) with the
//!   lower beam's axial force set to `−k·π²EI/L²` (its own Euler load, k = 2, 3, 10, 100): the
//!   divergent roots reported with `Divergence`, and every root against the FE oracle. The
//!   problem is self-adjoint (no axial force at a free end), so FE's eigenvalues are real: FE
//!   returns `λ < 0` in `FeSpectrum::non_real` (fine mesh only, not extrapolated), so the test
//!   takes every eigenvalue of two meshes (`Modes::All`, 16 and 32 elements per piece), sorts
//!   each by real part, extrapolates `λ_R = (16·λ_{h/2} − λ_h)/15` itself and uses
//!   `|λ_R − λ_{h/2}|` plus the fine mesh's rounding level as the FE error; agreement is the
//!   robustness rule in λ, `|λ − λ_R| ≤ 3·(e + e_fe) + 1e-9·|λ|`, with the solver's error of
//!   λ taken as `2·√|λ|·Mode::error` (its error of ω, or of √|λ| for a divergent root).
//!   Measured while writing (FE only): 1, 1, 3 and 9 divergent roots at k = 2, 3, 10, 100, FE
//!   errors 1e-9 to 2e-5 relative; at k = 100 one root near λ = 20 whose sign FE cannot tell
//!   (its estimate is 74 × |λ|), left out of the stability checks.
//! - **Beck's column**: clamped–free under a compressive axial force P. In the seed's
//!   convention `Q = EI·Y'''` is zero at a free end, so the compressive force there is a
//!   follower load (docs/theory.md §6, "Keeping Q continuous …"; crates/mstmm-solver/tests/
//!   errors.rs). The axial force is given as `axial_force: −P` on one segment, not as `thrust`:
//!   Eq. 6 gives a one-segment beam under thrust T the axial force −T/2 (half the mass is in
//!   front of its centre), so thrust P is Beck's column at P/2. With EI = L = m̄ = 1: below
//!   `P = 20.05` (Beck 1952; 20.05·EI/L²) the two lowest λ are real and approach each other as
//!   P grows; above it they are a complex-conjugate pair with `Flutter` (equal real parts,
//!   opposite imaginary parts), checked against the FE oracle's complex eigenvalues at P = 25;
//!   bisection on P by the reported stability brackets the flutter load to 0.5 % and the
//!   bracket holds 20.05095 (`BECK`). Free start/clamped end is the case; clamped start/free end (the
//!   mirror image, errors.rs's layout) must give the same pair.

mod common;

use common::model;
use mstmm_fem::{frequencies, Complex, FeOptions, Mesh, Modes};
use mstmm_solver::{Mode, Solver, Spectrum, Stability, Target};
use mstmm_testkit::fe::fe_model;
use mstmm_topology::{AnalysisOptions, ValidModel};
use std::f64::consts::PI;

const EI: f64 = 166.67;
/// Beck's flutter load in EI/L²: 20.05 (Beck 1952); 20.050950 from the clamped–free
/// characteristic determinant `EI·w'''' + P·w'' = λ·w`, `w = w' = 0`, `w'' = w''' = 0`, by
/// bisection on P of where its two lowest real roots λ vanish (mpmath, 30 digits, while writing
/// this test).
const BECK: f64 = 20.05095;
const MBAR: f64 = 0.78;

fn stability_name(s: &Stability) -> &'static str {
    if matches!(s, Stability::Stable) {
        "stable"
    } else if matches!(s, Stability::Divergence) {
        "divergence"
    } else {
        "flutter"
    }
}

/// Solves `Lowest(n)`, with every completeness check clean.
#[track_caller]
fn solve(label: &str, m: &ValidModel, n: usize) -> Spectrum {
    let mut s = Solver::new(m.clone(), &AnalysisOptions::default()).unwrap_or_else(|e| panic!("{label}: {e}"));
    let sp = s
        .solve(Target::Lowest(n))
        .unwrap_or_else(|e| panic!("{label}: refused: {e}"));
    assert_eq!(sp.modes.len(), n, "{label}: number of modes");
    for c in &sp.checks {
        assert_eq!(c.counted as usize, c.found, "{label}: completeness check {c:?}");
    }
    sp
}

/// The modes sorted by the real part of λ.
fn by_lambda(sp: &Spectrum) -> Vec<&Mode> {
    let mut v: Vec<&Mode> = sp.modes.iter().collect();
    v.sort_by(|a, b| {
        a.omega_sq_re
            .total_cmp(&b.omega_sq_re)
            .then(a.omega_sq_im.total_cmp(&b.omega_sq_im))
    });
    v
}

fn column(s: f64) -> String {
    format!(
        r#"{{"beams": [{{"name": "column", "start": "pinned", "end": "pinned",
            "segments": [{{"length": 1.0, "EI": {EI}, "mass_per_length": {MBAR}, "axial_force": {s}}}]}}]}}"#
    )
}

#[test]
fn pinned_column_past_its_euler_load() {
    let b = PI.powi(4) * EI / MBAR;
    // At exactly k = 100 the n = 10 root sits at λ = 0 (a neutral buckling mode, not a
    // rigid-body one), and λ_6 = λ_8 = −2304·b is a double root; 99.9 moves both apart.
    for k in [2.0_f64, 3.0, 10.0, 99.9, 100.0] {
        let label = format!("pinned–pinned column at {k}× its Euler load");
        let m = model(&column(-k * PI * PI * EI));
        // Every n with n² ≤ k, then three more.
        let n_nonpositive = (1..).take_while(|&n: &usize| (n * n) as f64 <= k).count();
        let count = n_nonpositive + 3;
        let mut expected: Vec<(f64, usize)> = (1..=count)
            .map(|n| {
                let nf = n as f64;
                (b * nf.powi(4) * (1.0 - k / (nf * nf)), n)
            })
            .collect();
        expected.sort_by(|x, y| x.0.total_cmp(&y.0));
        let sp = solve(&label, &m, count);
        let got = by_lambda(&sp);
        for (mode, &(lambda, n)) in got.iter().zip(&expected) {
            let nf = n as f64;
            let tol = if n == 1 {
                1e-10 * lambda.abs()
            } else {
                1e-10 * b * (nf.powi(4) + k * nf * nf)
            };
            assert!(
                (mode.omega_sq_re - lambda).abs() <= tol && mode.omega_sq_im.abs() <= tol,
                "{label}: λ_{n} = {lambda} (closed form) vs {} + {}i (relative {:.1e})",
                mode.omega_sq_re,
                mode.omega_sq_im,
                (mode.omega_sq_re - lambda).abs() / lambda.abs().max(b)
            );
            let zero = (nf * nf - k).abs() < 0.5;
            if zero && k == 100.0 {
                // The neutral mode at λ = 0 is not a rigid-body motion (a pinned column has none).
                assert!(
                    !mode.rigid_body,
                    "{label}: the neutral mode at λ = 0 reported as rigid-body"
                );
            }
            if !zero {
                let want = if lambda < 0.0 { "divergence" } else { "stable" };
                assert_eq!(stability_name(&mode.stability), want, "{label}: λ_{n} = {lambda}");
                assert!(
                    !mode.rigid_body,
                    "{label}: λ_{n} = {lambda} reported as a rigid-body mode"
                );
            }
        }
        if k == 2.0 {
            // The issue's case: λ₁ = −(π/L)⁴·EI/m̄.
            assert!(
                (got[0].omega_sq_re + b).abs() <= 1e-10 * b,
                "{label}: λ₁ = {}",
                got[0].omega_sq_re
            );
        }
        println!(
            "{label}: λ/b = {:?}",
            got.iter().map(|m| m.omega_sq_re / b).collect::<Vec<_>>()
        );
    }
}

/// The FE oracle's eigenvalues λ of `m`, sorted by real part, Richardson-extrapolated from
/// `PerPiece(16)` and `PerPiece(32)` (every eigenvalue of both meshes: real ones from
/// `omegas`, the others from `non_real`), each with its error estimate.
fn fe_lambdas(label: &str, m: &ValidModel) -> Vec<(Complex<f64>, f64)> {
    let fe = fe_model(m);
    let all = |per: usize| {
        let s = frequencies(
            &fe,
            &FeOptions {
                mesh: Mesh::PerPiece(per),
                modes: Modes::All,
            },
        )
        .unwrap_or_else(|e| panic!("{label}: FE: {e}"));
        let mut l: Vec<Complex<f64>> = s
            .omegas
            .iter()
            .map(|w| Complex::new(w * w, 0.0))
            .chain(s.non_real.iter().copied())
            .collect();
        l.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        (l, s.lambda_rounding)
    };
    let (coarse, _) = all(16);
    let (fine, rounding) = all(32);
    coarse
        .iter()
        .zip(&fine)
        .map(|(c, f)| {
            let r = (f * 16.0 - c) / 15.0;
            (r, (r - f).norm() + rounding)
        })
        .collect()
}

#[test]
fn two_beams_with_the_lower_beam_past_its_euler_load() {
    let text = include_str!("../../../examples/models/two_beam_three_springs.json");
    for k in [2.0_f64, 3.0, 10.0, 100.0] {
        let label = format!("two beams, the lower at {k}× its Euler load");
        let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
        let lower = v["beams"]
            .as_array_mut()
            .unwrap()
            .iter_mut()
            .find(|b| b["name"] == "lower")
            .expect("the lower beam");
        assert_eq!(lower["start"], "pinned");
        assert_eq!(lower["end"], "pinned");
        let segs = lower["segments"].as_array_mut().unwrap();
        assert_eq!(segs.len(), 1);
        let (l, ei) = (segs[0]["length"].as_f64().unwrap(), segs[0]["EI"].as_f64().unwrap());
        segs[0]["axial_force"] = serde_json::json!(-k * PI * PI * ei / (l * l));
        let m = model(&v.to_string());
        let fe = fe_lambdas(&label, &m);
        // A root whose sign FE cannot tell (|Re λ| within three FE estimates: at k = 100 the
        // lower beam's n = 10 is at λ = 0 alone, and about 20 with the springs) is left out of
        // the stability checks.
        let negative = fe.iter().filter(|(z, e)| z.re < -3.0 * e).count();
        // (Counted from the bottom of the spectrum: the top of a mesh's spectrum is not
        // converged and its estimates are large.)
        let uncertain = fe.iter().take_while(|(z, e)| z.re <= 3.0 * e).count() - negative;
        assert!(negative >= 1, "{label}: FE finds no divergence");
        let count = negative + uncertain + 3;
        assert!(
            fe.iter()
                .take(count)
                .all(|(z, e)| z.im.abs() <= 3.0 * e + 1e-9 * z.norm()),
            "{label}: FE has complex eigenvalues"
        );
        let sp = solve(&label, &m, count);
        let got = by_lambda(&sp);
        let divergent = got
            .iter()
            .filter(|m| matches!(m.stability, Stability::Divergence))
            .count();
        assert!(
            divergent >= negative && divergent <= negative + uncertain,
            "{label}: {divergent} divergent roots reported, FE has {negative} (and {uncertain} of unknown sign)"
        );
        for (i, (mode, (z, e))) in got.iter().zip(&fe).enumerate() {
            let lambda = Complex::new(mode.omega_sq_re, mode.omega_sq_im);
            let e_tmm = 2.0 * lambda.norm().sqrt() * mode.error;
            assert!(
                (lambda - z).norm() <= 3.0 * (e + e_tmm) + 1e-9 * z.norm(),
                "{label}: root {}: λ = {lambda} ± {e_tmm:e} vs FE {z} ± {e:e}",
                i + 1
            );
            if z.re.abs() > 3.0 * e {
                let want = if z.re < 0.0 { "divergence" } else { "stable" };
                assert_eq!(
                    stability_name(&mode.stability),
                    want,
                    "{label}: root {}: λ = {lambda}",
                    i + 1
                );
            }
        }
        println!(
            "{label}: {negative} divergent; λ = {:?}",
            got.iter().map(|m| m.omega_sq_re).collect::<Vec<_>>()
        );
    }
}

/// Beck's column (EI = L = m̄ = 1) under the compressive follower force `p`: a constant axial
/// force under the seed's convention, whose `Q = EI·Y'''` state makes the load at the free end
/// follow the tangent (under the inertial and dead models an explicit `axial_force` is dead).
fn beck(p: f64, free_start: bool) -> ValidModel {
    let (start, end) = if free_start {
        ("free", "clamped")
    } else {
        ("clamped", "free")
    };
    model(&format!(
        r#"{{"axial_model": "seed", "beams": [{{"name": "column", "start": "{start}", "end": "{end}",
            "segments": [{{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0, "axial_force": {}}}]}}]}}"#,
        -p
    ))
}

/// Whether the lowest pair of Beck's column flutters at `p`: the two lowest roots (by real
/// part of λ) both `Flutter` and conjugate, or both real and stable.
fn flutters(p: f64) -> bool {
    let label = format!("Beck's column at P = {p}");
    let sp = solve(&label, &beck(p, true), 3);
    let got = by_lambda(&sp);
    let (a, b) = (got[0], got[1]);
    let fa = matches!(a.stability, Stability::Flutter);
    let fb = matches!(b.stability, Stability::Flutter);
    assert_eq!(fa, fb, "{label}: one of the lowest pair flutters, the other not");
    let scale = a.omega_sq_re.abs().max(1.0);
    if fa {
        assert!(
            a.omega_sq_im != 0.0 && a.omega_sq_im.abs() > 1e-8 * scale,
            "{label}: flutter with Im λ = {}",
            a.omega_sq_im
        );
        assert!(
            (a.omega_sq_re - b.omega_sq_re).abs() <= 1e-10 * scale
                && (a.omega_sq_im + b.omega_sq_im).abs() <= 1e-10 * scale,
            "{label}: not a conjugate pair: {} {:+}i, {} {:+}i",
            a.omega_sq_re,
            a.omega_sq_im,
            b.omega_sq_re,
            b.omega_sq_im
        );
    } else {
        for m in [a, b] {
            assert_eq!(stability_name(&m.stability), "stable", "{label}");
            assert!(m.omega_sq_im == 0.0 || m.omega_sq_im.abs() <= 1e-10 * scale, "{label}");
            assert!(m.omega_sq_re > 0.0, "{label}: λ = {}", m.omega_sq_re);
        }
    }
    fa
}

#[test]
fn beck_column_flutters_at_twenty_point_zero_five() {
    // Below: real, stable, the first two approaching each other (at P = 0: λ = 12.36, 485.5).
    let mut gap = f64::INFINITY;
    for p in [0.0, 5.0, 10.0, 15.0, 19.0, 20.0] {
        assert!(!flutters(p), "Beck's column flutters at P = {p} < 20.05");
        let sp = solve("Beck", &beck(p, true), 3);
        let got = by_lambda(&sp);
        let g = got[1].omega_sq_re - got[0].omega_sq_re;
        assert!(g > 0.0 && g < gap, "P = {p}: gap {g} not below the previous {gap}");
        gap = g;
    }
    // Above: a conjugate pair with `Flutter`.
    for p in [20.1, 21.0, 25.0, 30.0] {
        assert!(flutters(p), "Beck's column does not flutter at P = {p} > 20.05");
    }
    // The pair at P = 25 against the FE oracle's complex eigenvalues (which it reports, not
    // drops), and the mirror image of the column.
    let p = 25.0;
    let m = beck(p, true);
    let sp = solve("Beck at 25", &m, 3);
    let got = by_lambda(&sp);
    let fe = fe_lambdas("Beck at 25", &m);
    // A conjugate pair in either order: real parts and |imaginary parts| compared.
    for (mode, (z, e)) in got.iter().take(2).zip(&fe) {
        let d = Complex::new(mode.omega_sq_re - z.re, mode.omega_sq_im.abs() - z.im.abs());
        assert!(
            d.norm() <= 3.0 * e + 1e-8 * z.norm(),
            "Beck at 25: λ = {} {:+}i vs FE {z} ± {e:e}",
            mode.omega_sq_re,
            mode.omega_sq_im
        );
    }
    let mirror = solve("Beck at 25, clamped start", &beck(p, false), 3);
    for (a, b) in got.iter().zip(by_lambda(&mirror)) {
        assert!(
            (a.omega_sq_re - b.omega_sq_re).abs() <= 1e-9 * a.omega_sq_re.abs()
                && (a.omega_sq_im.abs() - b.omega_sq_im.abs()).abs() <= 1e-9 * a.omega_sq_re.abs(),
            "Beck at 25: free start {} {:+}i vs clamped start {} {:+}i",
            a.omega_sq_re,
            a.omega_sq_im,
            b.omega_sq_re,
            b.omega_sq_im
        );
    }
    // Bisection on P by the reported stability, to 0.5 %.
    let (mut lo, mut hi) = (15.0, 25.0);
    while hi - lo > 0.005 * lo {
        let mid = 0.5 * (lo + hi);
        if flutters(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    println!("Beck's column: flutter load in [{lo}, {hi}]·EI/L²");
    assert!(
        lo <= BECK && BECK <= hi,
        "flutter load bracketed in [{lo}, {hi}], not at {BECK}"
    );
}
