//! Extreme but valid models: each is either solved correctly or refused with a clear error.
//! "Correctly" is checked against independent sources only: closed-form spectra (free–free
//! `cos λL cosh λL = 1`, pinned–pinned under axial force, rigid bodies on soft springs), the FE
//! oracle within both error estimates (`|ω_tmm − ω_fe| ≤ 3·(e_fe + e_tmm) + 1e-9·ω`), and the
//! double-double reference (its determinant changes sign within each mode's tolerance).
//! Cases: stiffness ratios `K·L³/EI` from 1e-6 to 1e12 between springs and beams (two beams on
//! three springs, loops cut; a beam on two ground springs); compression up to 0.9999 of the
//! Euler load, and just past it; several springs, a mass and a rotational spring at one point;
//! attachments at beam ends; a beam held only by springs; segments from 1e-3 m to 1e2 m in one
//! beam; 1,000 equal segments on one beam; the lowest 50 modes of the seed's two-beam model; a
//! taut beam; a booster far past buckling (refused); and wide ranges ([`wide_ranges`]: up to
//! 10⁶ rad/s, hundreds of modes, searches past the solver's limit). Each test prints its run time. Failures
//! found were kept as `#[ignore = "bug: …"]` tests asserting the correct behaviour; all of them
//! are fixed now (their documentation says what was wrong).

#[path = "../common/mod.rs"]
mod common;
mod wide_ranges;

use common::{
    agrees_with_fe, assert_within, checked, model, reference_sign_changes, roots_of_reference, solve, solved,
};
use mstmm_fem::Mesh;
use mstmm_solver::{SearchOptions, SolveError, Solver, Stability, Target};
use mstmm_testkit::spectra::free_free_lambda;
use mstmm_topology::AnalysisOptions;
use std::f64::consts::PI;

fn two_beams(k: f64) -> String {
    format!(
        r#"{{"beams": [
          {{"name": "upper", "start": "free", "end": "free",
            "segments": [{{"length": 1.0, "EI": 166.67, "mass_per_length": 0.78}}]}},
          {{"name": "lower", "start": "pinned", "end": "pinned",
            "segments": [{{"length": 1.0, "EI": 166.67, "mass_per_length": 0.78, "axial_force": 666.68}}]}}],
          "springs": [
          {{"stiffness": {k}, "a": {{"beam": "upper", "x": 0.2}}, "b": {{"beam": "lower", "x": 0.2}}}},
          {{"stiffness": {k}, "a": {{"beam": "upper", "x": 0.5}}, "b": {{"beam": "lower", "x": 0.5}}}},
          {{"stiffness": {k}, "a": {{"beam": "upper", "x": 0.8}}, "b": {{"beam": "lower", "x": 0.8}}}}]}}"#
    )
}

/// The seed's two-beam system (two loops, cut) with `K·L³/EI` from 1e-3 to 1e12: the FE oracle
/// and the reference agree. At 1e-6 the upper beam is a rigid body on three soft springs over a
/// beam 10⁶ times stiffer: bounce `√(3K/m)` and rocking `√(ΣK d²/J)`, `J = m̄L³/12`, to
/// `O(K L³/EI)`; the FE cannot tell its two meshes' zero modes apart there, so the reference
/// checks the flexible modes.
#[test]
fn spring_to_beam_stiffness_ratios_two_beams() {
    let ei = 166.67;
    for ratio in [1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9, 1e12] {
        let m = model(&two_beams(ratio * ei));
        let label = format!("two beams, K L³/EI = {ratio:e}");
        let (sp, t) = solved(&label, &m, 6);
        roots_of_reference(&label, &m, &sp);
        if ratio >= 1e-3 {
            let w = agrees_with_fe(&label, &m, &sp, Mesh::PerPiece(16));
            println!("{label}: solved in {t:.3} s, worst relative difference to FE {w:.1e}");
        } else {
            let k = ratio * ei;
            let (mass, j) = (0.78, 0.78 / 12.0);
            let rocking = (k * (0.3f64.powi(2) * 2.0) / j).sqrt();
            let bounce = (3.0 * k / mass).sqrt();
            for (got, exact) in [(sp.modes[0].omega, rocking), (sp.modes[1].omega, bounce)] {
                assert!((got / exact - 1.0).abs() < 1e-5, "{label}: {got} vs rigid-body {exact}");
            }
            println!("{label}: solved in {t:.3} s, rigid-body modes on the soft springs within 1e-5");
        }
    }
}

fn beam_on_ground_springs(ratio: f64) -> String {
    let (l, ei) = (4.0_f64, 1.0e5);
    let k = ratio * ei / l.powi(3);
    format!(
        r#"{{"beams": [{{"name": "b", "start": "free", "end": "free",
            "segments": [{{"length": {l}, "EI": {ei}, "mass_per_length": 10.0}}]}}],
            "springs": [{{"stiffness": {k}, "a": {{"beam": "b", "x": 1.0}}}},
                        {{"stiffness": {k}, "a": {{"beam": "b", "x": 3.0}}}}]}}"#
    )
}

/// A free–free beam on two ground springs, `K·L³/EI` from 1 to 1e6: solved, FE and reference
/// agree (at 1e6 the solver's own error estimate grows to ~4e-8 relative, and covers it).
#[test]
fn spring_to_beam_stiffness_ratios_ground_springs() {
    for ratio in [1.0, 1e3, 1e6] {
        let m = model(&beam_on_ground_springs(ratio));
        let label = format!("ground springs, K L³/EI = {ratio:e}");
        checked(&label, &m, 5, Mesh::PerPiece(16));
    }
}

/// A beam on two soft ground springs (`K·L³/EI` = 1e-3, 1e-6) and on two stiff ones (1e9,
/// 1e12: the beam is nearly pinned at both points). Formerly refused: the two lowest modes of
/// the soft case (bounce `√(2K/(m̄L))` and rocking `√(24K/(m̄L³))`, 0.2795 and 0.2421 rad/s at
/// 1e-3) lay below the first scan and the refinement's uniform grid (the box reaching ω = 0 is
/// now refined on a geometric grid); the stiff case's condensed Δ was rounding noise (two
/// springs of κ = 1e9 in one transfer product: the growth estimate now counts `ln(1 + κ)` per
/// point element and switches to the stacked matrix). Soft: the rigid-body closed forms to
/// `10·K L³/EI` (their first-order correction); stiff: the FE oracle (PerPiece(16)).
#[test]
fn soft_and_stiff_ground_springs_are_solved() {
    for ratio in [1e-3, 1e-6, 1e9, 1e12] {
        let m = model(&beam_on_ground_springs(ratio));
        let label = format!("ground springs, K L³/EI = {ratio:e}");
        let (sp, _) = solved(&label, &m, 5);
        if ratio < 1.0 {
            let k = ratio * 1.0e5 / 64.0;
            let (rocking, bounce) = ((24.0 * k / 640.0_f64).sqrt(), (2.0 * k / 40.0_f64).sqrt());
            assert!(
                (sp.modes[0].omega / rocking - 1.0).abs() < 10.0 * ratio,
                "{label}: {:?}",
                sp.modes[0]
            );
            assert!(
                (sp.modes[1].omega / bounce - 1.0).abs() < 10.0 * ratio,
                "{label}: {:?}",
                sp.modes[1]
            );
        } else {
            agrees_with_fe(&label, &m, &sp, Mesh::PerPiece(16));
        }
    }
}

fn pinned_column(ratio_of_euler: f64) -> (String, f64) {
    let (l, ei, m) = (2.0_f64, 5.0e4, 8.0);
    let s = -ratio_of_euler * PI * PI * ei / (l * l);
    (
        format!(
            r#"{{"beams": [{{"name": "b", "start": "pinned", "end": "pinned", "segments": [
                {{"length": 0.5, "EI": {ei}, "mass_per_length": {m}, "axial_force": {s}}},
                {{"length": 1.5, "EI": {ei}, "mass_per_length": {m}, "axial_force": {s}}}]}}]}}"#
        ),
        s,
    )
}

/// A pinned–pinned column (two segments) at 0.9 to 0.9999 of its Euler load `π²EI/L²`:
/// `ω_n = (nπ/L)²√(EI/m̄)√(1 + S L²/(n²π²EI))`; its first frequency falls to 1 % of the
/// unloaded one. Past the load (1.001, 2, 3, 10, 100 times) `ω₁² < 0`: the root is reported as a
/// divergence, `ω_n² = (nπ/L)⁴(EI/m̄)(1 − k/n²)` to 1e-10 for every reported root, and the
/// spectrum is complete (the counted region reaches the provable floor of `Re ω²`).
#[test]
fn compression_close_to_buckling() {
    let (l, ei, m) = (2.0_f64, 5.0e4_f64, 8.0_f64);
    for r in [0.9, 0.95, 0.99, 0.999, 0.9999] {
        let (json, s) = pinned_column(r);
        let label = format!("{r} of the Euler load");
        let (sp, t) = solved(&label, &model(&json), 4);
        for (k, mode) in sp.modes.iter().enumerate() {
            let n = (k + 1) as f64;
            let exact = (n * PI / l).powi(2) * (ei / m).sqrt() * (1.0 + s * l * l / (n * n * PI * PI * ei)).sqrt();
            assert_within(&label, mode, exact, 1e-12);
        }
        println!(
            "{r} of the Euler load: solved in {t:.4} s, ω₁ = {:.6e}",
            sp.modes[0].omega
        );
    }
    for k in [1.001, 2.0, 3.0, 10.0, 100.0] {
        let (json, _) = pinned_column(k);
        let sp = match solve(&model(&json), 4).0 {
            Ok(sp) => sp,
            other => panic!("{k} × the Euler load: {other:?}"),
        };
        assert!(sp.checks.iter().all(|c| c.counted as usize == c.found));
        // The lowest four of ω_n² = (nπ/L)⁴(EI/m̄)(1 − k/n²), n = 1, 2, ...
        let mut exact: Vec<f64> = (1..=12)
            .map(|n| (n as f64 * PI / l).powi(4) * ei / m * (1.0 - k / (n * n) as f64))
            .collect();
        exact.sort_by(f64::total_cmp);
        for (mode, e) in sp.modes.iter().zip(&exact) {
            // 1e-10 relative, plus 1e-12 of the unloaded ω₁² (the root near 0 at 1.001).
            let tol = 1e-10 * e.abs() + 1e-12 * (PI / l).powi(4) * ei / m;
            assert!(
                (mode.omega_sq_re - e).abs() <= tol,
                "{k} × Euler: ω² = {} vs {e}",
                mode.omega_sq_re
            );
            let stable = *e >= 0.0;
            assert_eq!(mode.stability == Stability::Stable, stable, "{k} × Euler: {mode:?}");
            assert_eq!(mode.omega_sq_im, 0.0);
        }
        println!(
            "{k} × the Euler load: ω₁² = {:.10e} (exact {:.10e})",
            sp.modes[0].omega_sq_re, exact[0]
        );
    }
}

/// Six springs, a ground spring, two masses and a rotational spring on two points, three
/// beams (loops through the shared points).
#[test]
fn coincident_attachment_points() {
    let m = model(
        r#"{"beams": [
        {"name": "p", "start": "free", "end": "free", "segments": [{"length": 3.0, "EI": 2.0e4, "mass_per_length": 5.0}]},
        {"name": "q", "start": "pinned", "end": "free", "segments": [
            {"length": 2.0, "EI": 1.0e4, "mass_per_length": 4.0}, {"length": 1.0, "EI": 5.0e3, "mass_per_length": 2.0}]},
        {"name": "r", "start": "clamped", "end": "free", "segments": [{"length": 2.5, "EI": 3.0e4, "mass_per_length": 6.0}]}],
      "springs": [
        {"stiffness": 2.0e4, "a": {"beam": "p", "x": 1.2}, "b": {"beam": "q", "x": 2.0}},
        {"stiffness": 5.0e4, "a": {"beam": "p", "x": 1.2}, "b": {"beam": "r", "x": 1.0}},
        {"stiffness": 8.0e3, "a": {"beam": "p", "x": 1.2}, "b": {"beam": "q", "x": 2.0}},
        {"stiffness": 3.0e4, "a": {"beam": "p", "x": 1.2}},
        {"stiffness": 1.0e4, "a": {"beam": "q", "x": 2.0}, "b": {"beam": "r", "x": 1.0}},
        {"stiffness": 4.0e4, "a": {"beam": "p", "x": 2.7}, "b": {"beam": "r", "x": 1.0}}],
      "masses": [{"beam": "p", "x": 1.2, "mass": 3.0, "rotary_inertia": 0.2}, {"beam": "q", "x": 2.0, "mass": 1.5}],
      "rotational_springs": [{"beam": "p", "x": 1.2, "stiffness": 500.0}]}"#,
    );
    checked("coincident points", &m, 8, Mesh::PerPiece(16));
}

/// Springs between beam ends (also from one end of a beam to its other end), a ground spring,
/// masses and rotational springs at ends, with free, pinned and sliding ends.
#[test]
fn attachments_at_beam_ends() {
    let m = model(
        r#"{"beams": [
        {"name": "p", "start": "free", "end": "free", "segments": [{"length": 3.0, "EI": 2.0e4, "mass_per_length": 5.0}]},
        {"name": "q", "start": "free", "end": "pinned", "segments": [{"length": 2.0, "EI": 1.0e4, "mass_per_length": 4.0}]},
        {"name": "r", "start": "sliding", "end": "free", "segments": [{"length": 2.5, "EI": 3.0e4, "mass_per_length": 6.0}]}],
      "springs": [
        {"stiffness": 2.0e4, "a": {"beam": "p", "x": 0.0}, "b": {"beam": "q", "x": 0.0}},
        {"stiffness": 5.0e4, "a": {"beam": "p", "x": 3.0}, "b": {"beam": "r", "x": 2.5}},
        {"stiffness": 8.0e3, "a": {"beam": "q", "x": 2.0}, "b": {"beam": "r", "x": 0.0}},
        {"stiffness": 3.0e4, "a": {"beam": "p", "x": 3.0}},
        {"stiffness": 1.0e4, "a": {"beam": "p", "x": 0.0}, "b": {"beam": "p", "x": 3.0}}],
      "masses": [{"beam": "p", "x": 0.0, "mass": 3.0, "rotary_inertia": 0.2}, {"beam": "r", "x": 2.5, "mass": 1.5}],
      "rotational_springs": [{"beam": "q", "x": 2.0, "stiffness": 500.0}, {"beam": "r", "x": 0.0, "stiffness": 800.0}]}"#,
    );
    checked("attachments at beam ends", &m, 8, Mesh::PerPiece(16));
}

/// A free–free beam held only by springs to ground: on two springs (no rigid-body mode), and
/// on one (one rigid-body mode: rotation about the spring).
#[test]
fn beam_held_only_by_springs() {
    let two = model(
        r#"{"beams": [{"name": "p", "start": "free", "end": "free", "segments": [
            {"length": 3.0, "EI": 2.0e4, "mass_per_length": 5.0}, {"length": 1.0, "EI": 1.0e4, "mass_per_length": 3.0}]}],
          "springs": [{"stiffness": 2.0e4, "a": {"beam": "p", "x": 0.5}}, {"stiffness": 3.0e4, "a": {"beam": "p", "x": 3.5}}]}"#,
    );
    let sp = checked("beam on two ground springs", &two, 6, Mesh::PerPiece(16));
    assert!(sp.modes.iter().all(|m| !m.rigid_body));
    let one = model(
        r#"{"beams": [{"name": "p", "start": "free", "end": "free",
            "segments": [{"length": 3.0, "EI": 2.0e4, "mass_per_length": 5.0}]}],
          "springs": [{"stiffness": 2.0e4, "a": {"beam": "p", "x": 1.0}}]}"#,
    );
    let sp = checked("beam on one ground spring", &one, 6, Mesh::PerPiece(16));
    assert_eq!(sp.modes.iter().filter(|m| m.rigid_body).count(), 1);
}

/// Segments from 1 mm to 100 m in one beam. With uniform properties the beam is a uniform
/// free–free (or pinned–pinned) beam of the total length: closed form. With different
/// properties per segment (the 1 mm segments softer or stiffer): the reference, which also
/// counts the roots below the sixth mode by its sign changes. (The FE oracle gives no estimate
/// here: with 1 mm elements its subspace iteration does not converge, and on `PerPiece` meshes
/// its two meshes disagree on the zero modes.)
#[test]
fn segments_of_very_different_lengths() {
    let lengths = [100.0, 1e-3, 5.0, 1e-3, 0.5, 1e-3, 20.0];
    let total: f64 = lengths.iter().sum();
    let (ei, mbar) = (2.0e9_f64, 500.0);
    for (start, end) in [("free", "free"), ("pinned", "pinned")] {
        let segs: Vec<String> = lengths
            .iter()
            .map(|l| format!(r#"{{"length": {l}, "EI": {ei}, "mass_per_length": {mbar}}}"#))
            .collect();
        let json = format!(
            r#"{{"beams": [{{"name": "b", "start": "{start}", "end": "{end}", "segments": [{}]}}]}}"#,
            segs.join(",")
        );
        let label = format!("{start}-{end}, segments 1e-3 to 1e2 m");
        let (sp, t) = solved(&label, &model(&json), 8);
        let flexible: Vec<_> = sp.modes.iter().filter(|m| !m.rigid_body).collect();
        for (n, mode) in flexible.iter().enumerate() {
            let lambda = if start == "free" {
                free_free_lambda(n + 1)
            } else {
                (n + 1) as f64 * PI
            };
            let exact = (lambda / total).powi(2) * (ei / mbar).sqrt();
            assert_within(&label, mode, exact, 1e-10);
        }
        println!("{label}: solved in {t:.3} s, equal to the uniform beam of {total} m");
    }
    let props = [
        (2.0e9, 500.0),
        (5.0e8, 100.0),
        (1.0e9, 300.0),
        (8.0e9, 900.0),
        (1.5e9, 400.0),
        (4.0e9, 700.0),
        (1.5e9, 400.0),
    ];
    let segs: Vec<String> = lengths
        .iter()
        .zip(props)
        .map(|(l, (e, m))| format!(r#"{{"length": {l}, "EI": {e}, "mass_per_length": {m}}}"#))
        .collect();
    let json = format!(
        r#"{{"beams": [{{"name": "b", "start": "clamped", "end": "free", "segments": [{}]}}]}}"#,
        segs.join(",")
    );
    let m = model(&json);
    let (sp, t) = solved("non-uniform, 1e-3 to 1e2 m", &m, 6);
    roots_of_reference("non-uniform, 1e-3 to 1e2 m", &m, &sp);
    let top = sp.modes[5].omega;
    assert_eq!(
        reference_sign_changes(&m, top * (1.0 + 1e-6), 3000),
        6,
        "non-uniform: reference count"
    );
    println!("non-uniform segments 1e-3 to 1e2 m: solved in {t:.3} s, every mode a root of the reference, none missed");
}

fn equal_segments(n: usize, start: &str, end: &str) -> String {
    let seg = format!(
        r#"{{"length": {}, "EI": 3.0e4, "mass_per_length": 5.0}}"#,
        2.0 / n as f64
    );
    format!(
        r#"{{"beams": [{{"name": "b", "start": "{start}", "end": "{end}", "segments": [{}]}}]}}"#,
        vec![seg; n].join(",")
    )
}

#[track_caller]
fn assert_free_free(label: &str, json: &str, flexible: usize) -> f64 {
    let (sp, t) = solved(label, &model(json), flexible + 2);
    assert!(sp.modes[0].rigid_body && sp.modes[1].rigid_body, "{label}");
    for (n, mode) in sp.modes[2..].iter().enumerate() {
        // The 2 m beam is split into equal pieces 2/n long (rounded); ω from λL.
        let exact = (free_free_lambda(n + 1) / 2.0).powi(2) * (3.0e4_f64 / 5.0).sqrt();
        assert_within(label, mode, exact, 1e-9);
    }
    t
}

/// A uniform free–free beam split into 1,000 equal segments: the closed form (four flexible
/// modes, the last two above the hybrid's switch to the stacked matrix).
#[test]
fn thousand_equal_segments_free_free() {
    let t = assert_free_free("1000 segments", &equal_segments(1000, "free", "free"), 4);
    println!("free-free beam of 1000 equal segments, lowest 6: {t:.2} s");
}

/// 1,000 equal segments, pinned–pinned, lowest two (`λL = π, 2π`: below the hybrid's switch to
/// the stacked matrix the condensed `Ū_all` is used).
#[test]
fn thousand_equal_segments_pinned_pinned() {
    let (sp, t) = solved(
        "1000 segments pinned",
        &model(&equal_segments(1000, "pinned", "pinned")),
        2,
    );
    for (n, mode) in sp.modes.iter().enumerate() {
        let exact = ((n + 1) as f64 * PI / 2.0).powi(2) * (3.0e4_f64 / 5.0).sqrt();
        assert_within("1000 segments pinned", mode, exact, 1e-9);
    }
    println!("pinned-pinned beam of 1000 equal segments, lowest 2: {t:.2} s");
}

/// Bug: a free–free beam carrying 300 lumped masses of 0 kg (physically the bare beam; each is
/// a point component of the tree, so the stacked matrix has 2,404 unknowns) returns `Ok` with
/// a wrong third flexible frequency: λL = 10.9653 instead of 10.9956 (0.55 % in ω), the
/// completeness check passing and an error estimate of 1e-13. Above the hybrid's switch the
/// stacked matrix is used, and its equilibrated determinant `|Δ_scaled| = e^{log_abs}`
/// underflows (`log_abs` ≈ −0.8 per unknown, −2070 here): `Δ_scaled` was ±0.0 at
/// non-roots, and the scan takes a grid point where `f == 0.0` for a root (its first point past
/// the switch). The counting box around it holds exactly one true root, so nothing notices.
/// (Before commit 9b125a1 a beam of 1,000 equal segments showed the same; grouping short
/// segments into sub-pieces hid it there, but not for point components.)
/// Regression: fixed by scanning on the sign (phase) and the logarithm of `Δ_scaled` and by
/// rescaling it by its bracket's larger end before Brent's method.
#[test]
fn massless_points_leave_the_spectrum_unchanged() {
    let masses: Vec<String> = (0..300)
        .map(|i| {
            format!(
                r#"{{"beam": "b", "x": {}, "mass": 0.0}}"#,
                2.0 * (i as f64 + 0.5) / 300.0
            )
        })
        .collect();
    let json = format!(
        r#"{{"beams": [{{"name": "b", "start": "free", "end": "free",
            "segments": [{{"length": 2.0, "EI": 3.0e4, "mass_per_length": 5.0}}]}}], "masses": [{}]}}"#,
        masses.join(",")
    );
    assert_free_free("300 massless points", &json, 3);
}

/// A pinned–pinned beam under strong tension, `S L²/EI = 4·10⁶` (a taut, string-like beam:
/// `ω_n ≈ (nπ/L)√(S/m̄)`, here 0.0918·n rad/s for L = 1000 m), against the closed form
/// `ω_n = (nπ/L)²√(EI/m̄)√(1 + S L²/(n²π²EI))`. Formerly refused ("counts 0 root(s) in
/// ω ∈ [0, 1.8e-5] but the search found 1"): the frequency scale of the first scan ignored the
/// axial force, so the search started 300 times below the first mode and accepted a spurious
/// root there. The scale now includes the string term `(π/L)√(S/m̄)`. (Solved in ~3 s: the
/// boundary layers `e^{L√(S/EI)} = e^{2000}` need a 640-unknown stacked matrix.)
#[test]
fn taut_beam() {
    let (l, ei, m, s) = (1000.0_f64, 166.67_f64, 0.78_f64, 666.68_f64);
    let json = format!(
        r#"{{"beams": [{{"name": "b", "start": "pinned", "end": "pinned",
            "segments": [{{"length": {l}, "EI": {ei}, "mass_per_length": {m}, "axial_force": {s}}}]}}]}}"#
    );
    let (sp, _) = solved("taut beam", &model(&json), 4);
    for (k, mode) in sp.modes.iter().enumerate() {
        let n = (k + 1) as f64;
        let exact = (n * PI / l).powi(2) * (ei / m).sqrt() * (1.0 + s * l * l / (n * n * PI * PI * ei)).sqrt();
        assert_within("taut beam", mode, exact, 1e-9);
    }
}

/// The booster with one booster's first segment 8,000 km long (absurd but valid; far past its
/// buckling load under the thrust) is refused (`RegionTooLarge`: the region that provably holds
/// its roots is 10⁹ times its searched range; or `Incomplete`, `ContourUnresolved` where Δ has
/// no precision left). It used
/// to take 70 to 80 s of refinement scans and contour tracking before refusing (the fuzz
/// harness, 20 s per case, met it); the first box's strictly negative part is now counted once
/// and the stacked determinant is sparse: about 1 s. The time bound is a hang guard only.
#[test]
fn far_past_buckling_is_refused() {
    let text = include_str!("../../../../examples/models/triple_beam_booster.json");
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["beams"][2]["segments"][0]["length"] = serde_json::json!(8.0e6);
    let m = model(&v.to_string());
    let (r, t) = solve(&m, 3);
    match &r {
        // Refused: no precision left in Δ (the count or the phase tracking fails).
        Err(
            SolveError::Incomplete { .. } | SolveError::ContourUnresolved { .. } | SolveError::RegionTooLarge { .. },
        ) => {}
        other => panic!("{other:?}"),
    }
    println!("8,000 km segment: refused in {t:.2} s: {}", r.unwrap_err());
    assert!(t < 120.0, "hang guard: refused only after {t:.1} s");
}

/// The seed's two-beam model (examples/models/two_beam_three_springs.json): its lowest 50
/// modes, up to ~8.7e4 rad/s, with the completeness check, against the FE oracle (0.01 m
/// elements and their halves) and the reference.
#[test]
fn lowest_fifty_modes_two_beam_model() {
    let m = model(include_str!("../../../../examples/models/two_beam_three_springs.json"));
    checked("two-beam model, lowest 50", &m, 50, Mesh::MaxElementLength(0.01));
}

/// A free–free beam with a lumped mass at mid-span, mass ratios `M/(m̄L)` from 1e-3 to 1e6 (and
/// a rotary inertia `J = M·(L/10)²`). Up to 1e3 against the FE oracle; at 1e6 (where the FE
/// oracle's subspace iteration no longer converges) against the limit: the mass hardly moves or
/// turns, so after the two rigid-body modes come pairs (symmetric and antisymmetric) at the
/// frequencies of two cantilevers of length `L/2`, `ω = (2λ_k/L)²√(EI/m̄)`, `λ₁ = 1.8751…`,
/// `λ₂ = 4.6941…`, within 1e-4 (the correction is of order `m̄L/M`), and at the double-double
/// reference's roots. A heavy mass puts `M·ω²·Y` into `Q`; the growth estimate counts it, so
/// the condensed `Δ` is not used where that swamps it.
#[test]
fn heavy_and_light_point_masses() {
    let (l, ei, m) = (3.0_f64, 2.0e5_f64, 12.0_f64);
    for ratio in [1e-3, 1.0, 1e3, 1e6] {
        let mass = ratio * m * l;
        let j = mass * (l / 10.0).powi(2);
        let json = format!(
            r#"{{"beams": [{{"name": "b", "start": "free", "end": "free",
                "segments": [{{"length": {l}, "EI": {ei}, "mass_per_length": {m}}}]}}],
                "masses": [{{"beam": "b", "x": {}, "mass": {mass}, "rotary_inertia": {j}}}]}}"#,
            l / 2.0
        );
        let label = format!("point mass, M/(m L) = {ratio:e}");
        let mdl = model(&json);
        let (sp, t) = solved(&label, &mdl, 6);
        roots_of_reference(&label, &mdl, &sp);
        if ratio < 1e6 {
            let w = agrees_with_fe(&label, &mdl, &sp, Mesh::PerPiece(16));
            println!("{label}: solved in {t:.3} s, worst relative difference to FE {w:.1e}");
        } else {
            assert!(
                sp.modes[0].rigid_body && sp.modes[1].rigid_body,
                "{label}: {:?}",
                sp.modes
            );
            for (k, lambda) in [1.875104068711961_f64, 4.694091132974175].iter().enumerate() {
                let cantilever = (2.0 * lambda / l).powi(2) * (ei / m).sqrt();
                for mode in &sp.modes[2 + 2 * k..4 + 2 * k] {
                    assert!(
                        (mode.omega / cantilever - 1.0).abs() < 1e-4,
                        "{label}: mode {} at {} vs the cantilever limit {cantilever}",
                        mode.index,
                        mode.omega
                    );
                }
            }
            println!("{label}: solved in {t:.3} s, pairs at the cantilever limit within 1e-4");
        }
    }
}

/// Found by the cargo-fuzz target `solve_generated` (seed bytes `2c 2a ab`): four beams with
/// springs of 6e-10 and 2.3e16 N/m and EI from 3 to 4e10, whose first mode is 4.5e-7 rad/s, and
/// axial forces of ±2.5e9 N jumping between segments 2 mm to 0.7 m long (under the seed's
/// convention, follower forces of that size). Its vertical counting sides once took 400,000
/// complex Δ evaluations. The region that provably holds every root (Re ω² ≥ −1.4e11, |Im ω²|
/// ≤ 2.1e11 rad²/s², from the axial loads) is 10¹⁰ times the searched range: it is refused at
/// once as too large to count (`RegionTooLarge`), not certified on a box that does not cover it.
#[test]
fn fuzz_found_thin_counting_box() {
    // Found under the seed's convention (the default before the axial model existed).
    let json = r#"{"name": "generated", "axial_model": "seed", "beams": [{"name": "b0", "start": "pinned", "end": "free", "segments": [{"length": 0.02734921467760249, "EI": 4167786247.6414332, "mass_per_length": 0.11604731072306909}, {"length": 4.051428256744714, "EI": 535694644.577426, "mass_per_length": 2.275397791534886}]}, {"name": "b1", "start": "sliding", "end": "sliding", "segments": [{"length": 11.520547056384565, "EI": 5.774686752486104, "mass_per_length": 0.018495707772386426}, {"length": 11.154352483178943, "EI": 3.1404195346565147, "mass_per_length": 0.114109887899622}]}, {"name": "b2", "start": "free", "end": "sliding", "segments": [{"length": 0.6129878769501839, "EI": 14119465145.864943, "mass_per_length": 155.9819667499917, "axial_force": 617925573.8591899}, {"length": 0.26488633353330016, "EI": 1108198007.8301506, "mass_per_length": 1669.1544247207062, "axial_force": 2592364037.7588325}, {"length": 0.0017560360739272494, "EI": 12260281524.09406, "mass_per_length": 1217.4613823349746, "axial_force": 2438149323.8821816}, {"length": 0.7120238123070272, "EI": 39149826862.06098, "mass_per_length": 195.36507875699496, "axial_force": -1528317866.6134048}, {"length": 0.49312475394446076, "EI": 1097527024.999736, "mass_per_length": 1172.9837681453266, "axial_force": 561961890.7763605}, {"length": 0.41001562633381805, "EI": 6582132425.065396, "mass_per_length": 2031.0268473241067, "axial_force": 1532250134.1940506}]}, {"name": "b3", "start": "free", "end": "clamped", "segments": [{"length": 0.7233322359918155, "EI": 2281628.7296096454, "mass_per_length": 135.5164824016198}, {"length": 0.1707349226027556, "EI": 1290536.7278541417, "mass_per_length": 2041.8717220154938}, {"length": 0.7083684553926076, "EI": 11118255.84596841, "mass_per_length": 662.8596031509077}, {"length": 0.15928395628457226, "EI": 239918.78305609687, "mass_per_length": 1924.6691687406155}, {"length": 0.3057357419570376, "EI": 11833596.090483025, "mass_per_length": 51.8397562258253}], "thrust": 30063.729768133886}], "springs": [{"stiffness": 6.35855225289579e-10, "a": {"beam": "b1", "x": 1.1913951226822348}, "b": {"beam": "b2", "x": 2.0977956597365854}}, {"name": "k1", "stiffness": 2.3469554531313468e+16, "a": {"beam": "b0", "x": 1.7069502313883225}, "b": {"beam": "b1", "x": 21.10963133993001}}, {"name": "g0", "stiffness": 0.00328749186720159, "a": {"beam": "b1", "x": 22.67489953956351}}], "masses": [{"beam": "b0", "x": 2.9289753298256507, "mass": 0.23027301247507537, "rotary_inertia": 0.0045474387069035374}, {"beam": "b0", "x": 2.0899072218052166, "mass": 15.598297462854207, "rotary_inertia": 0.13510745552024545}, {"name": "m2", "beam": "b2", "x": 2.4947944391427175, "mass": 698.3111575317067, "rotary_inertia": 0.0}]}"#;
    let mut solver = Solver::new(model(json), &AnalysisOptions::default()).unwrap();
    let r = solver.solve(Target::Lowest(4));
    assert!(matches!(r, Err(SolveError::RegionTooLarge { .. })), "{r:?}");
    let evaluations = solver.parts[0].real_evaluations + solver.parts[0].complex_evaluations;
    println!(
        "fuzz-found model: refused after {evaluations} Δ evaluations: {}",
        r.unwrap_err()
    );
    assert!(evaluations < 5_000, "{evaluations} Δ evaluations");
}

/// Found by the cargo-fuzz target `solve_generated` (seed bytes `56 0a`): a massless beam (with
/// a compressive axial force, three springs along it and one to ground) has no natural frequency at all — its Δ does not
/// depend on ω — and asking for three is refused with `TooFewRoots` at the search limit. The
/// search used to treat every point of the flat |Δ| as a dip and zoom into each: 325,465 real Δ
/// evaluations (1.8 s release, 18 s under the fuzzer) before refusing; now 846. Bounded here by
/// the deterministic evaluation count (not a time).
#[test]
fn massless_structure_is_refused_without_zooming() {
    let json = r#"{"name": "generated", "beams": [{"name": "b0", "start": "pinned", "end": "sliding", "segments": [{"length": 0.17568394946341115, "EI": 22891.24033591351, "mass_per_length": 0.0, "axial_force": -8729643.80472202}]}], "springs": [{"stiffness": 51729933743242.21, "a": {"beam": "b0", "x": 0.015582199902706293}, "b": {"beam": "b0", "x": 0.15964633506669654}}, {"stiffness": 20337229449.053497, "a": {"beam": "b0", "x": 0.033985728202168095}, "b": {"beam": "b0", "x": 0.02966363993664734}}, {"stiffness": 24544652.614427775, "a": {"beam": "b0", "x": 0.0942841717418702}, "b": {"beam": "b0", "x": 0.11445885732729635}}, {"name": "g0", "stiffness": 7786748008.927226, "a": {"beam": "b0", "x": 0.09078720905097001}}]}"#;
    let mut solver = Solver::new(model(json), &AnalysisOptions::default()).unwrap();
    let r = solver.solve_with(Target::Lowest(3), &SearchOptions { omega_limit: Some(1e4) });
    assert!(matches!(r, Err(SolveError::TooFewRoots { found: 0, .. })), "{r:?}");
    let evaluations = solver.parts[0].real_evaluations;
    println!("massless structure: refused after {evaluations} real Δ evaluations");
    assert!(evaluations < 10_000, "{evaluations} real Δ evaluations");
}

/// Found by the cargo-fuzz target `solve_generated` (seed bytes `66 01`): three beams, one of them
/// pinned–sliding, 13 m long with EI ≈ 1 N·m², pushed by a thrust of 0.049 N — above its Euler
/// load `π²EI/(4L²) ≈ 0.015 N` — so a root lies just below ω² = 0, next to stiff beams of
/// EI ≈ 1e9. The count sees two zeros in Re ω² ∈ [−1.2e-3, 4e-5]; the contour eigenvalues there
/// have no clear rank (the singular values of its moments fall off smoothly), so the divergence
/// is not resolved and the solve is refused (`Incomplete`) — or, should the contour resolve it,
/// reported. Either way within a bounded number of evaluations: a refinement round that finds
/// nothing ends the search (it once ran six rounds, 35,014 real Δ evaluations).
#[test]
fn thrust_past_buckling_is_refused_from_the_first_count() {
    let json = r#"{"name": "generated", "beams": [{"name": "b0", "start": "free", "end": "clamped", "segments": [{"length": 0.33556013302897947, "EI": 1175.1234964225296, "mass_per_length": 13.718809150376737}, {"length": 20.460923503363116, "EI": 2038.2324459959377, "mass_per_length": 27.14265913226401}, {"length": 5.199465293972903, "EI": 194.49894270348656, "mass_per_length": 112.99703305223096}, {"length": 14.21852178643469, "EI": 2213.4231474579947, "mass_per_length": 56.10626376291298}, {"length": 20.05383198122866, "EI": 495.9454228697136, "mass_per_length": 12.758106305021597}]}, {"name": "b1", "start": "pinned", "end": "sliding", "segments": [{"length": 0.02788204443188054, "EI": 0.5940072364308374, "mass_per_length": 2032.574162146879}, {"length": 2.231405543869564, "EI": 1.8507228090831893, "mass_per_length": 4515.301605039945}, {"length": 0.010688768875305288, "EI": 1.6758971203755495, "mass_per_length": 42311.64144405684}, {"length": 5.460663082729648, "EI": 0.8705458002491531, "mass_per_length": 960.746525217138}, {"length": 2.867668772420669, "EI": 1.9486990363895529, "mass_per_length": 17785.579492183926}, {"length": 2.366134612933923, "EI": 12.628904603851792, "mass_per_length": 1817.4826819513555}], "thrust": 0.04870188646554962}, {"name": "b2", "start": "free", "end": "clamped", "segments": [{"length": 0.08410477819514908, "EI": 86278587.88688688, "mass_per_length": 18977.657014162643}, {"length": 0.09101074443507376, "EI": 16688286.346367978, "mass_per_length": 1451.2013938410123}, {"length": 0.09340521405995571, "EI": 1471353886.5416958, "mass_per_length": 823.6756135761266}, {"length": 0.04888921529692575, "EI": 49735533.86122391, "mass_per_length": 25066.373343637908}]}, {"name": "b3", "start": "sliding", "end": "clamped", "segments": [{"length": 0.10642432729173991, "EI": 68701367.61417879, "mass_per_length": 4.70858422638381}]}], "springs": [{"name": "k0", "stiffness": 29916339283.791958, "a": {"beam": "b2", "x": 0.295947004641692}, "b": {"beam": "b0", "x": 40.21447071679969}}, {"stiffness": 353343185.61400336, "a": {"beam": "b0", "x": 40.21447071679969}, "b": {"beam": "b3", "x": 0.01688324998141157}}, {"name": "k2", "stiffness": 5918893.517110338, "a": {"beam": "b0", "x": 40.21447071679969}, "b": {"beam": "b3", "x": -0.0}}, {"stiffness": 36999.768688337535, "a": {"beam": "b1", "x": 0.0}, "b": {"beam": "b2", "x": 0.3174099519871043}}, {"name": "k4", "stiffness": 1837646.6533209127, "a": {"beam": "b3", "x": 0.01688324998141157}, "b": {"beam": "b0", "x": 45.619878221431044}}, {"name": "k5", "stiffness": 45519108.97610157, "a": {"beam": "b2", "x": 0.03241870324099616}, "b": {"beam": "b0", "x": 31.15167702398612}}, {"name": "g0", "stiffness": 1.5044003938989263e+18, "a": {"beam": "b2", "x": 0.29986635710661164}}, {"name": "g1", "stiffness": 6234421849.714182, "a": {"beam": "b2", "x": 0.17511552263022284}}], "rotational_springs": [{"beam": "b2", "x": 0.05078842737528272, "stiffness": 100964709837.39746}]}"#;
    let mut solver = Solver::new(model(json), &AnalysisOptions::default()).unwrap();
    let r = solver.solve(Target::Lowest(3));
    // Either solved with its divergence reported, or refused (the root just below ω² = 0 is
    // within 1e-5 rad²/s² of the rigid-body roots: closer than the contour resolves).
    match &r {
        Ok(sp) => assert!(sp.modes.iter().any(|m| m.stability == Stability::Divergence), "{sp:?}"),
        Err(SolveError::Incomplete { .. }) => {}
        other => panic!("{other:?}"),
    }
    let evaluations = solver.parts[0].real_evaluations;
    println!("thrust past buckling: {evaluations} real Δ evaluations: {r:?}");
    assert!(evaluations < 5_000, "{evaluations} real Δ evaluations");
}
