//! Every error path of the solver: bad options, a search limit below the asked modes, a
//! non-finite Δ far beyond the useful range, an unresolvable contour, the root finder's own
//! errors, topology and compile errors passed through, and — from the physics — the two
//! situations the completeness check must refuse: a follower-loaded (Beck) column past its
//! flutter load (complex frequencies: the count exceeds the real roots) and a pinned–pinned
//! column past its Euler load (a root at ω² < 0).

use mstmm_elements::Complex;
use mstmm_solver::{brent_root, SearchOptions, SolveError, Solver, Stability, Target};
use mstmm_topology::{AnalysisOptions, Model, TopologyError};

/// A unit beam with a constant axial force under the seed's convention (which makes a
/// compressive force at a free end a follower load: Beck's column below).
fn beam(start: &str, end: &str, s: f64) -> Solver {
    beam_under("seed", start, end, s)
}

fn beam_under(axial_model: &str, start: &str, end: &str, s: f64) -> Solver {
    let json = format!(
        r#"{{"axial_model": "{axial_model}", "beams": [{{"name": "b", "start": "{start}", "end": "{end}",
            "segments": [{{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0, "axial_force": {s}}}]}}]}}"#
    );
    Solver::new(Model::from_json(&json).unwrap(), &AnalysisOptions::default()).unwrap()
}

#[test]
fn invalid_options() {
    let mut s = beam("free", "free", 0.0);
    assert!(matches!(
        s.solve(Target::Lowest(0)),
        Err(SolveError::InvalidOption { option: "modes", .. })
    ));
    for w in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            s.solve(Target::UpTo(w)),
            Err(SolveError::InvalidOption {
                option: "omega_max",
                ..
            })
        ));
    }
    let bad = SearchOptions {
        omega_limit: Some(-3.0),
    };
    assert!(matches!(
        s.solve_with(Target::Lowest(3), &bad),
        Err(SolveError::InvalidOption {
            option: "omega_limit",
            ..
        })
    ));
    let sp = s.solve(Target::Lowest(3)).unwrap();
    assert!(matches!(
        s.mode_shape(&sp.modes[2], 1),
        Err(SolveError::InvalidOption { option: "points", .. })
    ));
    let mut other = sp.modes[2];
    other.part = 7;
    let e = s.mode_shape(&other, 10).unwrap_err();
    assert!(e.to_string().contains("no part 7"), "{e}");
}

#[test]
fn too_few_roots_below_the_limit() {
    let mut s = beam("pinned", "pinned", 0.0);
    // ω₁ = π² ≈ 9.87, ω₂ ≈ 39.5: three modes are not below 50 rad/s.
    let e = s
        .solve_with(
            Target::Lowest(3),
            &SearchOptions {
                omega_limit: Some(50.0),
            },
        )
        .unwrap_err();
    match e {
        SolveError::TooFewRoots { wanted: 3, found, .. } => assert!(found < 3),
        other => panic!("unexpected {other:?}"),
    }
}

/// A search far beyond the useful range is refused before it starts, with Weyl's estimate as
/// the reason. (It once ran into `NotFinite`: the stacked matrix splits the beam into at most
/// `MAX_SUB_PIECES` sub-pieces; at ω = 4e10 rad/s, the first point of a scan up to 1e13, each
/// spans βl ≈ √ω/160 > 710 and cosh overflows. Overflow needs βL above 710 times the
/// sub-pieces, hence more than 500 roots below: the limit comes first. `NotFinite` remains for
/// absurd magnitudes, `absurd_magnitudes_are_refused_promptly`.) A pinned–pinned beam of
/// `EI = m = L = 1` has `ω_n = (nπ)²`: about `√ω/π` roots below `ω`, 1.0e6 below 1e13.
#[test]
fn a_search_far_beyond_the_useful_range_is_refused_with_weyls_estimate() {
    let mut s = beam("pinned", "pinned", 0.0);
    let e = s.solve(Target::UpTo(1e13)).unwrap_err();
    match e {
        SolveError::TooManyRoots {
            part: 1,
            expected,
            omega,
        } => {
            let exact = 1e13_f64.sqrt() / std::f64::consts::PI;
            assert!((expected - exact).abs() <= 1e-9 * exact, "{expected} against {exact}");
            assert_eq!(omega, 1e13);
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(e.to_string().contains("Weyl"));
    // Just inside the limit: ω_500 = (500π)² ≈ 2.47e6 rad/s; up to 2.4e6 every root is found.
    let w = 2.4e6;
    let sp = s.solve(Target::UpTo(w)).unwrap();
    let exact = (1..)
        .take_while(|&n| (n as f64 * std::f64::consts::PI).powi(2) <= w)
        .count();
    assert_eq!(sp.modes.len(), exact);
    for (k, m) in sp.modes.iter().enumerate() {
        let reference = ((k + 1) as f64 * std::f64::consts::PI).powi(2);
        assert!(
            (m.omega - reference).abs() <= 1e-9 * reference,
            "mode {}: {} against {reference}",
            k + 1,
            m.omega
        );
    }
}

#[test]
fn unresolved_contour() {
    let mut s = beam("pinned", "pinned", 0.0);
    let e = s.parts[0].count_boxes(&[1e30, 2e30], 1e29).unwrap_err();
    assert!(matches!(e, SolveError::ContourUnresolved { part: 1, .. }), "{e:?}");
    // A sane box counts exactly: ω ∈ (0, 50) holds ω₁ = π² and ω₂ = 4π².
    let c = s.parts[0].count_boxes(&[-10.0, 2500.0], 100.0).unwrap();
    assert!((c[0] - 2.0).abs() < 1e-6, "{c:?}");
    let _ = Complex::new(0.0, 0.0);
}

#[test]
fn root_finder_errors() {
    let e = brent_root(|x| x * x + 1.0, -1.0, 1.0, 2.0, 2.0, 1e-12).unwrap_err();
    assert!(matches!(e, SolveError::NoSignChange { .. }));
    assert!(e.to_string().contains("no sign change"));
    let e = brent_root(|_| f64::NAN, -1.0, 1.0, -1.0, 1.0, 0.0).unwrap_err();
    assert!(matches!(e, SolveError::NoConvergence { .. }), "{e:?}");
    let (r, _) = brent_root(|x| x * x - 2.0, 0.0, 2.0, -2.0, 2.0, 1e-15).unwrap();
    assert!((r - 2f64.sqrt()).abs() < 1e-14);
}

#[test]
fn topology_and_compile_errors_pass_through() {
    let model = Model::from_json(
        r#"{"beams": [{"name": "b", "start": "free", "end": "free",
            "segments": [{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0}]}]}"#,
    )
    .unwrap();
    let options = AnalysisOptions {
        root: Some(mstmm_topology::EndRef {
            beam: "nope".into(),
            end: mstmm_topology::BeamEnd::Start,
        }),
        ..Default::default()
    };
    let e = Solver::new(model, &options).unwrap_err();
    assert!(matches!(e, SolveError::Topology(TopologyError::UnknownBeam { .. })));
    assert!(e.to_string().contains("nope"));
}

/// Beck's column: clamped–free with a compressive axial force that the seed's convention
/// (Q = EI·Y''' = 0 at the free end) turns into a follower load. Its flutter load is
/// P = 20.05·EI/L² (Beck 1952): below it the frequencies are real, above it the first two
/// coalesce into a complex conjugate pair, reported as flutter; the spectrum is complete.
#[test]
fn beck_column_below_and_above_flutter() {
    let mut below = beam("clamped", "free", -20.0);
    let sp = below.solve(Target::Lowest(3)).unwrap();
    assert_eq!(sp.checks[0].counted, 3);
    assert!(
        sp.modes.iter().all(|m| m.stability == Stability::Stable),
        "{:?}",
        sp.modes
    );
    // The first two frequencies approach each other as P grows (at P = 0: 3.516, 22.03).
    assert!(sp.modes[1].omega / sp.modes[0].omega < 1.2, "{:?}", sp.modes);
    let mut above = beam("clamped", "free", -20.1);
    let sp = above.solve(Target::Lowest(3)).unwrap();
    assert_eq!(sp.checks[0].counted as usize, sp.checks[0].found);
    let (a, b) = (&sp.modes[0], &sp.modes[1]);
    assert_eq!(
        (a.stability, b.stability),
        (Stability::Flutter, Stability::Flutter),
        "{:?}",
        sp.modes
    );
    assert!(a.omega_sq_im != 0.0 && (a.omega_sq_im + b.omega_sq_im).abs() <= 1e-9 * a.omega_sq_im.abs());
    assert!((a.omega_sq_re - b.omega_sq_re).abs() <= 1e-9 * a.omega_sq_re.abs());
    assert_eq!(sp.modes[2].stability, Stability::Stable);
}

/// A pinned–pinned column at 1.5 × its Euler load π²EI/L²: ω₁² = (π/L)⁴·EI/m̄·(1 − 1.5) < 0, a
/// divergence, reported with the closed-form value.
#[test]
fn pinned_column_past_its_euler_load() {
    let mut s = beam("pinned", "pinned", -1.5 * std::f64::consts::PI.powi(2));
    let sp = s.solve(Target::Lowest(3)).unwrap();
    let exact = -0.5 * std::f64::consts::PI.powi(4);
    assert_eq!(sp.modes[0].stability, Stability::Divergence);
    assert!(
        (sp.modes[0].omega_sq_re - exact).abs() < 1e-10 * exact.abs(),
        "{:?}",
        sp.modes[0]
    );
    // The shape of an unstable mode is refused with a clear error, not computed wrongly.
    let e = s.mode_shape(&sp.modes[0], 11).unwrap_err();
    assert!(e.to_string().contains("unstable (divergence"), "{e}");
}

/// The same column under the dead and the inertial model (an explicit `axial_force` is a dead
/// load in both): no flutter, but Euler buckling at `π²/4·EI/L² = 2.47`. Just past it
/// (`P = 3`) the solver refuses it as a static instability (a root at `ω² < 0`), not with the
/// complex-roots hint; below buckling it solves. (Far past it, at `P = 15`, the current
/// solver's counting box, `Re ω² ≥ −ω₁²/4`, does not reach the root and the spectrum is
/// returned without it: a known limit of the solver, see `fe_oracle.rs`.)
#[test]
fn clamped_free_column_under_a_dead_load_buckles_instead() {
    for axial_model in ["dead", "inertial"] {
        // Refused (this solver), or reported as a root at ω² < 0: a mode at ω = 0 that is not a
        // rigid-body mode (a solver that reports such roots); never the complex-roots hint.
        match beam_under(axial_model, "clamped", "free", -3.0).solve(Target::Lowest(3)) {
            Err(e) => {
                assert!(matches!(e, SolveError::Incomplete { .. }), "{axial_model}: {e}");
                assert!(e.to_string().contains("ω² < 0"), "{axial_model}: {e}");
            }
            Ok(sp) => assert!(
                sp.modes[0].omega == 0.0 && !sp.modes[0].rigid_body,
                "{axial_model}: {:?}",
                sp.modes
            ),
        }
        let sp = beam_under(axial_model, "clamped", "free", -2.0)
            .solve(Target::Lowest(2))
            .unwrap();
        assert!(
            sp.modes[0].omega > 0.0 && sp.modes[0].omega < 3.516,
            "{axial_model}: {:?}",
            sp.modes
        );
    }
}

/// Absurd magnitudes end promptly with an error (issue 18, class 2): an axial force of ±1e300
/// or a tension of 1e15 N on the seed's two-beam model, a thrust of 1e300 N on the booster.
/// Their transfer matrices overflow already at ω = 0 (`l·√(|S|/EI)` in the thousands and far
/// beyond); the SVD of `Ū(0)` once iterated forever on the non-finite matrix.
#[test]
fn absurd_magnitudes_are_refused_promptly() {
    let two_beam = include_str!("../../../examples/models/two_beam_three_springs.json");
    let booster = include_str!("../../../examples/models/triple_beam_booster.json");
    let mut cases = Vec::new();
    for s in [1e300, -1e300, 1e15] {
        let mut v: serde_json::Value = serde_json::from_str(two_beam).unwrap();
        v["beams"][0]["segments"][0]["axial_force"] = serde_json::json!(s);
        cases.push((format!("two-beam model, axial force {s:e}"), v.to_string()));
    }
    let mut v: serde_json::Value = serde_json::from_str(booster).unwrap();
    v["beams"][0]["thrust"] = serde_json::json!(1e300);
    cases.push(("booster, thrust 1e300".to_string(), v.to_string()));
    for (label, json) in cases {
        let t = std::time::Instant::now();
        let mut solver = Solver::new(Model::from_json(&json).unwrap(), &AnalysisOptions::default()).unwrap();
        let r = solver.solve(Target::Lowest(5));
        assert!(matches!(r, Err(SolveError::NotFinite { .. })), "{label}: {r:?}");
        println!("{label}: {} ({:.3} s)", r.unwrap_err(), t.elapsed().as_secs_f64());
    }
}
