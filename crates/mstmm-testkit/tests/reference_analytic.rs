//! The double-double reference (`mstmm_testkit::reference`) against closed-form spectra, up to
//! high modes where the transfer products of a whole beam would hold `cosh(βL) ≈ 10⁴⁰`: a
//! pinned–pinned beam under tension split into unequal segments (modes 1 to 40 of
//! `ω_n = (nπ/L)²√(EI/m̄)√(1 + S L²/(n²π²EI))`), a uniform free–free beam (modes 1 to 30 of
//! `cos λL · cosh λL = 1`), the in-phase modes of two identical pinned–pinned beams joined by
//! springs at equal `x` (the springs carry no force: the single-beam frequencies), and the
//! antisymmetric modes of a pinned–pinned beam with a lumped mass and a ground spring at its
//! centre (a node of those modes). Every root must agree with the formula to a few ulps
//! (`4e-15` relative: the formulas themselves are evaluated in `f64`).

use mstmm_testkit::reference::Reference;
use mstmm_testkit::spectra::free_free_lambda;
use mstmm_topology::Model;
use std::f64::consts::PI;

#[track_caller]
fn check(r: &mut Reference, exact: f64, what: &str) {
    let w = r
        .root_in(exact * (1.0 - 1e-9), exact * (1.0 + 1e-9))
        .unwrap_or_else(|| panic!("{what}: no sign change around {exact}"));
    let rel = (w / exact - 1.0).abs();
    assert!(rel <= 4e-15, "{what}: reference {w} vs exact {exact} ({rel:e})");
}

#[test]
fn pinned_pinned_under_tension_forty_modes() {
    let (ei, m, s) = (2.0e6_f64, 30.0, 5.0e5);
    let json = format!(
        r#"{{"beams": [{{"name": "b", "start": "pinned", "end": "pinned", "segments": [
            {{"length": 0.75, "EI": {ei}, "mass_per_length": {m}, "axial_force": {s}}},
            {{"length": 3.5, "EI": {ei}, "mass_per_length": {m}, "axial_force": {s}}},
            {{"length": 1.75, "EI": {ei}, "mass_per_length": {m}, "axial_force": {s}}}]}}]}}"#
    );
    let model = Model::from_json(&json).unwrap();
    let l = 6.0;
    let omega = |n: f64| (n * PI / l).powi(2) * (ei / m).sqrt() * (1.0 + s * l * l / (n * n * PI * PI * ei)).sqrt();
    let mut r = Reference::new(&model, 1.05 * omega(40.0));
    for n in 1..=40 {
        check(&mut r, omega(n as f64), &format!("pinned-pinned mode {n}"));
    }
    println!(
        "size {}, bandwidths {:?}, {} evaluations",
        r.size(),
        r.bandwidths(),
        r.evaluations
    );
}

#[test]
fn free_free_thirty_modes() {
    let (l, ei, m) = (12.0, 3.0e7_f64, 150.0);
    let json = format!(
        r#"{{"beams": [{{"name": "b", "start": "free", "end": "free",
            "segments": [{{"length": {l}, "EI": {ei}, "mass_per_length": {m}}}]}}]}}"#
    );
    let model = Model::from_json(&json).unwrap();
    let omega = |n: usize| (free_free_lambda(n) / l).powi(2) * (ei / m).sqrt();
    assert!((free_free_lambda(1) - 4.730040744862704).abs() < 1e-14);
    let mut r = Reference::new(&model, 1.05 * omega(30));
    for n in 1..=30 {
        check(&mut r, omega(n), &format!("free-free mode {n}"));
    }
}

#[test]
fn coupled_identical_beams_in_phase() {
    let (l, ei, m) = (5.0, 1.0e6_f64, 20.0);
    let beam = |name: &str| {
        format!(
            r#"{{"name": "{name}", "start": "pinned", "end": "pinned",
                "segments": [{{"length": {l}, "EI": {ei}, "mass_per_length": {m}}}]}}"#
        )
    };
    let json = format!(
        r#"{{"beams": [{}, {}], "springs": [
            {{"stiffness": 3.0e6, "a": {{"beam": "p", "x": 1.3}}, "b": {{"beam": "q", "x": 1.3}}}},
            {{"stiffness": 7.0e5, "a": {{"beam": "p", "x": 3.7}}, "b": {{"beam": "q", "x": 3.7}}}}]}}"#,
        beam("p"),
        beam("q")
    );
    let model = Model::from_json(&json).unwrap();
    let omega = |n: f64| (n * PI / l).powi(2) * (ei / m).sqrt();
    let mut r = Reference::new(&model, 1.05 * omega(25.0));
    for n in 1..=25 {
        check(&mut r, omega(n as f64), &format!("in-phase mode {n}"));
    }
}

#[test]
fn antisymmetric_modes_ignore_a_centre_mass() {
    let (l, ei, m) = (4.0, 5.0e5_f64, 12.0);
    let json = format!(
        r#"{{"beams": [{{"name": "b", "start": "pinned", "end": "pinned",
            "segments": [{{"length": {l}, "EI": {ei}, "mass_per_length": {m}}}]}}],
            "springs": [{{"stiffness": 4.0e6, "a": {{"beam": "b", "x": 2.0}}}}],
            "masses": [{{"beam": "b", "x": 2.0, "mass": 35.0}}]}}"#
    );
    let model = Model::from_json(&json).unwrap();
    let omega = |n: f64| (n * PI / l).powi(2) * (ei / m).sqrt();
    let mut r = Reference::new(&model, 1.05 * omega(40.0));
    for k in 1..=20 {
        check(&mut r, omega(2.0 * k as f64), &format!("antisymmetric mode {}", 2 * k));
    }
}
