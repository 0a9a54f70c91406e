//! Rigid bodies with offsets (`"rigid_bodies"` in the model file, `docs/theory.md` §4.1):
//!
//! - a rigid body on two ground springs against the closed-form 2-DOF `det(K − ω²M) = 0`
//!   (one fixed case and 20 seeded random ones);
//! - a cantilever carrying a tip body whose centre of mass lies beyond the tip, against the
//!   closed-form frequency equation (derived below from Newton–Euler for the body) and against
//!   the FE oracle;
//! - the booster with an engine body at the core's start, against the FE oracle under each
//!   axial model;
//! - springs at body points with non-zero arms in a closed loop (a cut on such a spring end,
//!   and a body whose output is such a spring), against the FE oracle;
//! - 30 seeded random two-beam models with one or two bodies against the FE oracle, and 24
//!   with Timoshenko segments too;
//! - invariants: zero offsets and arms give exactly the plain elements' spectrum; the
//!   generalised stiffness equals `ω²·m_gen` with bodies; the rigid-body sum rules count the
//!   body's mass and inertia at its centre of mass.
//!
//! Every expected number comes from an independent source (a closed form written here, or the
//! FE oracle of `crates/mstmm-fem`), never from the code under test.

use mstmm_fem::{frequencies_with_error, FeOptions};
use mstmm_solver::modal::{self, Reference};
use mstmm_solver::{Solver, Target};
use mstmm_testkit::fe::{fe_model, within};
use mstmm_topology::{AnalysisOptions, EndRef, Model, ValidModel};
use serde_json::{json, Value};

fn model(v: &Value) -> ValidModel {
    Model::from_json(&v.to_string()).unwrap_or_else(|e| panic!("{e}\n{v}"))
}

fn omegas(model: &ValidModel, options: &AnalysisOptions, n: usize) -> Vec<f64> {
    let mut solver = Solver::new(model.clone(), options).unwrap();
    let sp = solver.solve(Target::Lowest(n)).unwrap();
    for c in &sp.checks {
        assert_eq!(c.counted as usize, c.found, "completeness");
    }
    sp.modes.iter().map(|m| m.omega).collect()
}

/// MSTMM against the FE oracle on the lowest `n` modes with the test kit's agreement rule;
/// returns the worst relative difference. `Err` with the FE's negative eigenvalue when the
/// solver refuses the model as statically unstable (`ω² < 0`) and the FE agrees.
fn against_fe(model: &ValidModel, options: &AnalysisOptions, n: usize, label: &str) -> Result<f64, f64> {
    against_fe_or_unstable(model, options, n, label, false)
}

/// [`against_fe`]; with `unstable_allowed`, any refusal of the solver is accepted when the FE
/// finds a divergence (`λ < 0`) too (see the booster test for why).
fn against_fe_or_unstable(
    model: &ValidModel,
    options: &AnalysisOptions,
    n: usize,
    label: &str,
    unstable_allowed: bool,
) -> Result<f64, f64> {
    let fe = frequencies_with_error(&fe_model(model), &FeOptions::lowest(n + 2, 12))
        .unwrap_or_else(|e| panic!("{label}: FE oracle: {e}"));
    let mut solver = Solver::new(model.clone(), options).unwrap();
    // A divergence is reported as a mode at ω = 0 that is not a rigid-body mode, or refused.
    let result = match solver.solve(Target::Lowest(n)) {
        Ok(sp) if unstable_allowed && sp.modes.iter().any(|m| m.omega == 0.0 && !m.rigid_body) => {
            Err("a divergence mode (ω² < 0) in the spectrum".to_string())
        }
        Ok(sp) => Ok(sp),
        Err(e) => Err(e.to_string()),
    };
    let sp = match result {
        Ok(sp) => sp,
        Err(e) if unstable_allowed || e.contains("ω² < 0") => {
            let negative = fe
                .non_real
                .iter()
                .filter(|l| l.re < 0.0 && l.im.abs() <= 1e-6 * l.norm())
                .map(|l| l.re)
                .fold(f64::INFINITY, f64::min);
            assert!(negative < 0.0, "{label}: refused ({e}) but the FE is stable");
            println!("{label}: the solver refuses: {e}");
            return Err(negative);
        }
        Err(e) => panic!("{label}: {e}"),
    };
    for c in &sp.checks {
        assert_eq!(c.counted as usize, c.found, "{label}: completeness");
    }
    assert_eq!(sp.modes.len(), n, "{label}");
    let mut worst = 0.0_f64;
    for (k, (t, f)) in sp.modes.iter().zip(&fe.modes).enumerate() {
        if t.rigid_body && f.omega == 0.0 {
            continue;
        }
        assert!(
            within(t.omega, t.error, f.omega, f.error),
            "{label}: mode {}: MSTMM {} ± {} vs FE {} ± {}",
            k + 1,
            t.omega,
            t.error,
            f.omega,
            f.error
        );
        worst = worst.max((t.omega - f.omega).abs() / f.omega);
    }
    Ok(worst)
}

// ---------------------------------------------------------------------------------------------
// 1. A rigid body on two ground springs.

/// The body (mass `m`, inertia `j` about its centre of mass) on ground springs `k1`, `k2` at
/// offsets `a1`, `a2` from the centre of mass, mounted at offset `e` (from the centre of mass)
/// at the start of a host beam of length 1 cm that is massless and stiff.
fn body_on_springs(m: f64, j: f64, e: f64, (k1, a1): (f64, f64), (k2, a2): (f64, f64)) -> Value {
    json!({
        "beams": [{"name": "host", "start": "free", "end": "free",
                   "segments": [{"length": 0.01, "EI": 1.0e6, "mass_per_length": 0.0}]}],
        "rigid_bodies": [{"name": "body", "mass": m, "inertia": j,
                          "mount": {"beam": "host", "x": 0.0}, "mount_offset": e,
                          "points": [{"name": "p1", "offset": a1}, {"name": "p2", "offset": a2}]}],
        "springs": [{"name": "k1", "stiffness": k1, "a": {"body": "body", "point": "p1"}},
                    {"name": "k2", "stiffness": k2, "a": {"body": "body", "point": "p2"}}]
    })
}

/// The closed form in the centre-of-mass coordinates `(y_c, θ)`: `M = diag(m, J)`,
/// `K = [[k1 + k2, k1·a1 + k2·a2], [k1·a1 + k2·a2, k1·a1² + k2·a2²]]`; `det(K − λM) = 0` is
/// `mJ·λ² − (m·K22 + J·K11)·λ + det K = 0` with `det K = k1·k2·(a1 − a2)²`. Both roots
/// without cancellation (the small one from the product of the roots).
fn two_dof(m: f64, j: f64, (k1, a1): (f64, f64), (k2, a2): (f64, f64)) -> [f64; 2] {
    let k11 = k1 + k2;
    let k22 = k1 * a1 * a1 + k2 * a2 * a2;
    let k12 = k1 * a1 + k2 * a2;
    let det = k1 * k2 * (a1 - a2) * (a1 - a2);
    let b = m * k22 + j * k11;
    // b² − 4mJ·det K = (m·K22 − J·K11)² + 4mJ·K12² ≥ 0, without cancellation.
    let disc = ((m * k22 - j * k11).powi(2) + 4.0 * m * j * k12 * k12).sqrt();
    let hi = (b + disc) / (2.0 * m * j);
    let lo = det / (m * j * hi);
    [lo.sqrt(), hi.sqrt()]
}

/// The host beam is massless and free at its far end: nothing acts on it there and it carries
/// no inertia, so `M = Q = 0` along it for every motion and its flexibility does not enter
/// the frequencies at all (the bound on the beam-flexibility error is 0; only rounding is
/// left). The 1e-9 relative tolerance is the precision asked of the root search.
#[test]
fn rigid_body_on_two_springs_matches_the_two_dof_closed_form() {
    let check = |m: f64, j: f64, e: f64, s1: (f64, f64), s2: (f64, f64), label: &str| -> f64 {
        let w = omegas(
            &model(&body_on_springs(m, j, e, s1, s2)),
            &AnalysisOptions::default(),
            2,
        );
        let want = two_dof(m, j, s1, s2);
        let mut worst = 0.0_f64;
        for (got, want) in w.iter().zip(want) {
            let rel = (got - want).abs() / want;
            assert!(rel < 1e-9, "{label}: {got} vs closed form {want} ({rel:e})");
            worst = worst.max(rel);
        }
        worst
    };
    // A fixed case: 2 t, 800 kg·m², mounted 0.4 m in front of its centre of mass.
    let worst = check(2000.0, 800.0, 0.4, (1.0e6, -1.2), (3.0e6, 0.9), "fixed");
    println!("fixed case: worst relative difference {worst:e}");
    let mut rng = fastrand::Rng::with_seed(0x16b0_0001);
    let log_uniform = |rng: &mut fastrand::Rng, lo: f64, hi: f64| (lo.ln() + rng.f64() * (hi / lo).ln()).exp();
    let mut worst = 0.0_f64;
    for case in 0..20 {
        let m = log_uniform(&mut rng, 1.0, 1.0e4);
        let j = log_uniform(&mut rng, 0.1, 1.0e4);
        let e = -2.0 + 4.0 * rng.f64();
        let s1 = (log_uniform(&mut rng, 1.0e3, 1.0e7), -3.0 + 2.9 * rng.f64());
        let s2 = (log_uniform(&mut rng, 1.0e3, 1.0e7), 0.1 + 2.9 * rng.f64());
        worst = worst.max(check(m, j, e, s1, s2, &format!("random case {case}")));
    }
    println!("20 random cases: worst relative difference {worst:e}");
}

// ---------------------------------------------------------------------------------------------
// 2. A cantilever with an offset tip body.

/// Clamped at `x = 0`, the body mounted at the free end `x = L` with its centre of mass `c`
/// beyond the tip (`mount_offset = −c`) and a point `p` further out (unused by springs).
fn tip_body(l: f64, ei: f64, mbar: f64, m: f64, j: f64, c: f64) -> Value {
    json!({
        "beams": [{"name": "beam", "start": "clamped", "end": "free",
                   "segments": [{"length": l, "EI": ei, "mass_per_length": mbar}]}],
        "rigid_bodies": [{"name": "tip", "mass": m, "inertia": j,
                          "mount": {"beam": "beam", "x": l}, "mount_offset": -c}]
    })
}

/// The frequency equation of the clamped beam with the offset tip body. With
/// `Y = A(ch − cos) + B(sh − sin)` (clamped at 0, `ch = cosh βx`, …, `β⁴ = m̄ω²/EI`), the body
/// (centre of mass at `L + c`, displacement `y_c = Y + c·Θ`) is loaded by the section at
/// `L`: the material at smaller `x` exerts the force `Q = EI·Y'''` and the moment `−M`,
/// `M = EI·Y''`. Newton–Euler for the body: `−mω²·y_c = Q(L)` and, about its centre of mass
/// (the force acts at `−c` from it), `−Jω²·Θ = −M(L) − c·Q(L)`. The two conditions
/// `EI·Y''' + mω²(Y + cY') = 0`, `EI·Y'' − cmω²·Y − (J + mc²)ω²·Y' = 0` at `x = L` are linear
/// in `(A, B)`; the frequency equation is their determinant, divided by `cosh²βL`.
fn tip_body_det(beta: f64, l: f64, ei: f64, mbar: f64, m: f64, j: f64, c: f64) -> f64 {
    let w2 = ei * beta.powi(4) / mbar;
    let (x, n) = (beta * l, (beta * l).cosh());
    let (ch, sh, co, si) = (1.0, x.sinh() / n, x.cos() / n, x.sin() / n);
    // Columns A, B of Y, Y', Y'', Y''' at L.
    let y = [ch - co, sh - si];
    let y1 = [beta * (sh + si), beta * (ch - co)];
    let y2 = [beta * beta * (ch + co), beta * beta * (sh + si)];
    let y3 = [beta.powi(3) * (sh - si), beta.powi(3) * (ch + co)];
    let row_q = |k: usize| ei * y3[k] + m * w2 * (y[k] + c * y1[k]);
    let row_m = |k: usize| ei * y2[k] - c * m * w2 * y[k] - (j + m * c * c) * w2 * y1[k];
    row_q(0) * row_m(1) - row_q(1) * row_m(0)
}

/// The lowest `n` roots `ω` of [`tip_body_det`], by a scan in `βL` and bisection.
fn tip_body_roots(n: usize, l: f64, ei: f64, mbar: f64, m: f64, j: f64, c: f64) -> Vec<f64> {
    let f = |bl: f64| tip_body_det(bl / l, l, ei, mbar, m, j, c);
    let mut roots = Vec::new();
    let (mut a, mut fa) = (1e-3, f(1e-3));
    while roots.len() < n {
        let b = a + 1e-3;
        let fb = f(b);
        if fa.signum() != fb.signum() {
            let (mut lo, mut hi, mut flo) = (a, b, fa);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                let fm = f(mid);
                if fm.signum() == flo.signum() {
                    lo = mid;
                    flo = fm;
                } else {
                    hi = mid;
                }
            }
            let beta = 0.5 * (lo + hi) / l;
            roots.push(beta * beta * (ei / mbar).sqrt());
        }
        (a, fa) = (b, fb);
    }
    roots
}

#[test]
fn cantilever_with_an_offset_tip_body_matches_its_frequency_equation_and_the_fe() {
    let (l, ei, mbar) = (2.0, 1.0e4, 10.0);
    for (m, j, c) in [(8.0, 0.5, 0.3), (20.0, 0.0, 0.6), (5.0, 2.0, 0.0), (12.0, 1.0, -0.4)] {
        let label = format!("tip body m = {m}, J = {j}, c = {c}");
        let v = tip_body(l, ei, mbar, m, j, c);
        let mdl = model(&v);
        let want = tip_body_roots(5, l, ei, mbar, m, j, c);
        let got = omegas(&mdl, &AnalysisOptions::default(), 5);
        let mut worst = 0.0_f64;
        for (g, w) in got.iter().zip(&want) {
            let rel = (g - w).abs() / w;
            assert!(rel < 1e-9, "{label}: {g} vs the frequency equation {w} ({rel:e})");
            worst = worst.max(rel);
        }
        let fe = against_fe(&mdl, &AnalysisOptions::default(), 5, &label).unwrap();
        println!("{label}: lowest 5 {want:?}; vs closed form {worst:e}, vs FE {fe:e}");
    }
}

// ---------------------------------------------------------------------------------------------
// 3. The booster with an engine body at the core's start.

fn booster_json() -> Value {
    let path = format!(
        "{}/../../examples/models/triple_beam_booster.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The booster with a 4 t engine (inertia 3000 kg·m² about its centre of mass) mounted at the
/// core's start, its centre of mass 1.5 m behind it (`mount_offset = +1.5`: the mount is
/// 1.5 m in front of the centre of mass, so the centre of mass is at `x = −1.5`).
fn booster_with_engine(axial: &str) -> Value {
    let mut v = booster_json();
    v["axial_model"] = json!(axial);
    v["rigid_bodies"] = json!([{"name": "engine", "mass": 4000.0, "inertia": 3000.0,
        "mount": {"beam": "core", "x": 0.0}, "mount_offset": 1.5}]);
    v
}

/// Under the seed's model the free vehicle agrees with the FE mode by mode. Under the inertial
/// and the dead model the free vehicle with the engine diverges (the FE: `λ = −0.126` rad²/s²
/// inertial; the thrust distribution of Eq. 6 counts the beams' mass only, so the engine's
/// inertia is not balanced by the dead axial loads), and the solver reports the divergence too
/// (under the inertial model it had refused it, the contour near `ω² = 0` failing, also with a
/// plain lumped mass: `fe_oracle::divergence_next_to_the_rigid_root_agrees_with_fe`). With the
/// boosters' rear ends clamped every model is stable and agrees mode by mode.
#[test]
fn booster_with_an_engine_body_agrees_with_fe_under_every_axial_model() {
    for axial in ["seed", "inertial", "dead"] {
        for start in ["free", "boosters clamped"] {
            let mut v = booster_with_engine(axial);
            if start != "free" {
                // Stable under every model: the boosters' rear ends clamped (the engine stays
                // free to move with the core).
                v["beams"][1]["start"] = json!("clamped");
                v["beams"][2]["start"] = json!("clamped");
            }
            let label = format!("booster + engine ({axial}, {start})");
            let unstable_allowed = start == "free" && axial != "seed";
            match against_fe_or_unstable(&model(&v), &AnalysisOptions::default(), 12, &label, unstable_allowed) {
                Ok(w) => println!("{label}, lowest 12: worst relative difference vs FE {w:e}"),
                Err(l) => {
                    assert!(unstable_allowed, "{label}");
                    println!("{label}: statically unstable; FE λ = {l:e} rad²/s²");
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 4. Springs at body points with arms in a closed loop.

/// Two free–free beams; a rigid body on `upper` at `x = 1.2` (centre of mass 0.3 m behind the
/// mount) with points at arms; spring `k1` from the body's point `p1` to `lower`, spring `k2`
/// from `lower` to the body's point `p2` (it closes the loop: cut by default at its end `b`,
/// the body point), spring `k3` between the beams, and a ground spring at a body point.
fn loop_model() -> Value {
    json!({
        "beams": [
            {"name": "upper", "start": "free", "end": "free",
             "segments": [{"length": 3.0, "EI": 2.0e5, "mass_per_length": 4.0}]},
            {"name": "lower", "start": "pinned", "end": "free",
             "segments": [{"length": 2.5, "EI": 1.0e5, "mass_per_length": 3.0}]}
        ],
        "rigid_bodies": [{"name": "frame", "mass": 6.0, "inertia": 0.8,
            "mount": {"beam": "upper", "x": 1.2}, "mount_offset": 0.3,
            "points": [{"name": "p1", "offset": -0.9}, {"name": "p2", "offset": 1.1}, {"name": "p3", "offset": 0.5}]}],
        "springs": [
            {"name": "k1", "stiffness": 4.0e4, "a": {"body": "frame", "point": "p1"}, "b": {"beam": "lower", "x": 0.4}},
            {"name": "k2", "stiffness": 2.5e4, "a": {"beam": "lower", "x": 2.1}, "b": {"body": "frame", "point": "p2"}},
            {"name": "k3", "stiffness": 1.0e4, "a": {"beam": "upper", "x": 2.9}, "b": {"beam": "lower", "x": 2.5}},
            {"name": "g", "stiffness": 3.0e3, "a": {"body": "frame", "point": "p3"}}
        ]
    })
}

#[test]
fn springs_at_body_points_in_a_loop_agree_with_fe() {
    let mdl = model(&loop_model());
    // Default: root upper.start, the loop cut at k2's end b (the body point, arm 0.8): the
    // cut boundary is a spring input of the body at that arm.
    let default = AnalysisOptions::default();
    let a = mstmm_topology::analyse(mdl.clone(), &default).unwrap();
    assert!(a.parts[0].cuts.iter().any(|c| a.model.springs[c.spring].name == "k2"));
    let w = against_fe(&mdl, &default, 10, "loop, default root").unwrap();
    println!("loop (cut at a body point): worst relative difference vs FE {w:e}");
    // Rooted on `lower`: the body's output is then a spring at a body point (the moment
    // balance with the arms is a supplementary equation).
    let lower_root = AnalysisOptions {
        root: Some(EndRef {
            beam: "lower".into(),
            end: mstmm_topology::BeamEnd::Start,
        }),
        ..AnalysisOptions::default()
    };
    let w = against_fe(&mdl, &lower_root, 10, "loop, root lower.start").unwrap();
    println!("loop (root on lower): worst relative difference vs FE {w:e}");
    // Cut at k1's end a instead (also a body point, arm −1.2).
    let cut_k1 = AnalysisOptions {
        cuts: Some(vec![
            mstmm_topology::CutRef {
                spring: "k1".into(),
                end: mstmm_topology::SpringEnd::A,
            },
            mstmm_topology::CutRef {
                spring: "k3".into(),
                end: mstmm_topology::SpringEnd::B,
            },
        ]),
        ..AnalysisOptions::default()
    };
    let w = against_fe(&mdl, &cut_k1, 10, "loop, cut k1.a").unwrap();
    println!("loop (cut at k1.a): worst relative difference vs FE {w:e}");
}

// ---------------------------------------------------------------------------------------------
// 5. Invariants.

/// A body with its centre of mass at the mount and springs at points of offset 0 is a lumped
/// mass with rotary inertia and springs at the beam point: the same spectrum, bit for bit.
#[test]
fn zero_offsets_give_exactly_the_plain_elements() {
    let plain = json!({
        "beams": [{"name": "b", "start": "free", "end": "free",
                   "segments": [{"length": 3.0, "EI": 2.0e5, "mass_per_length": 4.0}]},
                  {"name": "c", "start": "pinned", "end": "free",
                   "segments": [{"length": 2.0, "EI": 1.0e5, "mass_per_length": 3.0}]}],
        "masses": [{"name": "m", "beam": "b", "x": 1.0, "mass": 5.0, "rotary_inertia": 0.7}],
        "springs": [{"name": "k", "stiffness": 3.0e4, "a": {"beam": "b", "x": 1.0}, "b": {"beam": "c", "x": 1.5}},
                    {"name": "g", "stiffness": 2.0e3, "a": {"beam": "b", "x": 1.0}}]
    });
    let body = json!({
        "beams": plain["beams"].clone(),
        "rigid_bodies": [{"name": "m", "mass": 5.0, "inertia": 0.7, "mount": {"beam": "b", "x": 1.0},
                          "mount_offset": 0.25, "points": [{"name": "here", "offset": 0.25}]}],
        "springs": [{"name": "k", "stiffness": 3.0e4, "a": {"body": "m", "point": "here"}, "b": {"beam": "c", "x": 1.5}},
                    {"name": "g", "stiffness": 2.0e3, "a": {"body": "m", "point": "here"}}]
    });
    // (The centre of mass is 0.25 m behind the mount in `body`; move it to the mount.)
    let mut body = body;
    body["rigid_bodies"][0]["mount_offset"] = json!(0.0);
    body["rigid_bodies"][0]["points"][0]["offset"] = json!(0.0);
    let (a, b) = (model(&plain), model(&body));
    let (wa, wb) = (
        omegas(&a, &AnalysisOptions::default(), 8),
        omegas(&b, &AnalysisOptions::default(), 8),
    );
    assert_eq!(wa, wb);
}

/// `K_gen = ω²·m_gen` (the weak form tested with the mode itself) with offset bodies and
/// springs at arms: the cantilever's tip body, the loop, and the free booster with its engine
/// (seed model, thrust: the follower terms enter).
#[test]
fn generalised_stiffness_is_omega_squared_with_bodies() {
    let cases = [
        ("tip body", model(&tip_body(2.0, 1.0e4, 10.0, 8.0, 0.5, 0.3))),
        ("loop", model(&loop_model())),
        ("booster + engine (seed)", model(&booster_with_engine("seed"))),
        ("booster + engine (inertial, boosters clamped)", {
            let mut v = booster_with_engine("inertial");
            v["beams"][1]["start"] = json!("clamped");
            v["beams"][2]["start"] = json!("clamped");
            model(&v)
        }),
    ];
    for (label, mdl) in cases {
        let mut solver = Solver::new(mdl, &AnalysisOptions::default()).unwrap();
        let sp = solver.solve(Target::Lowest(10)).unwrap();
        let ma = modal::analyse_modes(&mut solver, &sp.modes, &Reference::CentreOfMass, 200).unwrap();
        let mut worst = 0.0_f64;
        for (p, m) in ma.modes.iter().zip(&sp.modes) {
            let Some(p) = p else { continue };
            assert!(
                (p.generalized_mass - 1.0).abs() < 1e-9,
                "{label}: {}",
                p.generalized_mass
            );
            let w2 = m.omega * m.omega;
            if m.omega > 0.0 {
                worst = worst.max((p.generalized_stiffness - w2 * p.generalized_mass).abs() / w2);
            }
        }
        println!("{label}: |K_gen − ω²·m_gen|/ω² ≤ {worst:.2e}");
        assert!(worst < 1e-8, "{label}: {worst:e}");
    }
}

/// The free booster with the engine: total mass, centre of mass and inertia about it count
/// the engine at its centre of mass (computed here from the segments and the body), and the
/// two rigid-body modes carry all of the translation and rotation effective mass.
#[test]
fn rigid_body_sums_count_the_body_at_its_centre_of_mass() {
    let v = booster_with_engine("seed");
    let mdl = model(&v);
    // Independent sums: beams laid side by side at a common x (the springs join equal x).
    let (mut mass, mut first, mut pieces) = (0.0, 0.0, Vec::new());
    for b in v["beams"].as_array().unwrap() {
        let mut x = 0.0;
        for s in b["segments"].as_array().unwrap() {
            let (l, mb) = (s["length"].as_f64().unwrap(), s["mass_per_length"].as_f64().unwrap());
            mass += mb * l;
            first += mb * l * (x + l / 2.0);
            pieces.push((x, x + l, mb));
            x += l;
        }
    }
    let (me, je, xe) = (4000.0, 3000.0, -1.5);
    mass += me;
    first += me * xe;
    let centre = first / mass;
    let mut inertia = je + me * (xe - centre).powi(2);
    for (a, b, mb) in pieces {
        inertia += mb * ((b - centre).powi(3) - (a - centre).powi(3)) / 3.0;
    }
    let mut solver = Solver::new(mdl, &AnalysisOptions::default()).unwrap();
    let sp = solver.solve(Target::Lowest(6)).unwrap();
    let ma = modal::analyse_modes(&mut solver, &sp.modes, &Reference::CentreOfMass, 200).unwrap();
    let g = &ma.geometry;
    assert!((g.total_mass - mass).abs() < 1e-12 * mass, "{} vs {mass}", g.total_mass);
    assert!(
        (g.centre_of_mass - centre).abs() < 1e-12 * 40.0,
        "{} vs {centre}",
        g.centre_of_mass
    );
    assert!(
        (g.inertia - inertia).abs() < 1e-10 * inertia,
        "{} vs {inertia}",
        g.inertia
    );
    let (mut t, mut r) = (0.0, 0.0);
    for (p, m) in ma.modes.iter().zip(&sp.modes) {
        if m.rigid_body {
            let p = p.as_ref().unwrap();
            t += p.effective_mass.translation;
            r += p.effective_mass.rotation;
        }
    }
    println!("booster + engine: mass {mass}, centre {centre}, inertia {inertia:e}; rigid effective {t}, {r:e}");
    assert!((t - mass).abs() < 1e-8 * mass, "translation {t} vs {mass}");
    assert!((r - inertia).abs() < 1e-8 * inertia, "rotation {r} vs {inertia}");
}

// ---------------------------------------------------------------------------------------------
// 6. Seeded random models with rigid bodies against the FE oracle.

/// Two beams (random end conditions, one or two segments), one or two rigid bodies on them
/// (random mass, inertia, centre-of-mass offset, two or three points), springs from body
/// points to beam points, to the other body and to ground, and springs between the beams:
/// loops, cuts at body points and bodies whose output is a spring at an arm all occur. The
/// lowest 6 frequencies against the FE oracle with the agreement rule.
#[test]
fn random_models_with_rigid_bodies_agree_with_fe() {
    let compared = random_body_models(0x16b0_0002, 30, None);
    assert!(compared >= 25, "{compared}");
}

/// The same models with Timoshenko segments (shear stiffness `f·EI/r²`, rotary inertia
/// `m̄·r²`, the radius of gyration `r` a tenth to a thirtieth of the beam, drawn from a second
/// generator so that the models' own draws are those above): every element built for issue 16
/// in one model, against the FE oracle's Timoshenko element and offset masses.
#[test]
fn random_models_with_rigid_bodies_and_timoshenko_segments_agree_with_fe() {
    let mut shear = fastrand::Rng::with_seed(0x16b0_0003);
    let compared = random_body_models(0x16b0_0002, 24, Some(&mut shear));
    assert!(compared >= 20, "{compared}");
}

/// `cases` seeded random models with rigid bodies against the FE oracle (with Timoshenko
/// segments drawn from `shear` where given); returns how many were compared.
fn random_body_models(seed: u64, cases: usize, mut shear: Option<&mut fastrand::Rng>) -> usize {
    let mut rng = fastrand::Rng::with_seed(seed);
    let u = |rng: &mut fastrand::Rng, lo: f64, hi: f64| lo + (hi - lo) * rng.f64();
    let log_u = |rng: &mut fastrand::Rng, lo: f64, hi: f64| (lo.ln() + rng.f64() * (hi / lo).ln()).exp();
    let (mut worst, mut compared) = (0.0_f64, 0);
    for case in 0..cases {
        let ends = ["free", "pinned", "clamped", "sliding"];
        let mut beams = Vec::new();
        let mut lengths = Vec::new();
        for b in 0..2 {
            let l = u(&mut rng, 1.0, 4.0);
            let n = rng.usize(1..=2);
            let mut segs: Vec<Value> = (0..n)
                .map(|_| {
                    json!({"length": l / n as f64, "EI": log_u(&mut rng, 1e4, 1e6),
                           "mass_per_length": u(&mut rng, 1.0, 10.0)})
                })
                .collect();
            if let Some(g) = shear.as_deref_mut() {
                for sg in &mut segs {
                    let r = l / u(g, 10.0, 30.0);
                    let (ei, m) = (sg["EI"].as_f64().unwrap(), sg["mass_per_length"].as_f64().unwrap());
                    sg["shear_stiffness"] = json!(u(g, 0.2, 0.5) * ei / (r * r));
                    sg["rotary_inertia"] = json!(m * r * r);
                }
            }
            beams.push(json!({"name": format!("b{b}"), "start": ends[rng.usize(0..4)],
                              "end": ends[rng.usize(0..4)], "segments": segs}));
            lengths.push(l);
        }
        let n_bodies = rng.usize(1..=2);
        let mut bodies = Vec::new();
        let mut body_points: Vec<(String, Vec<String>)> = Vec::new();
        for k in 0..n_bodies {
            let beam = rng.usize(0..2);
            let x = if rng.bool() {
                u(&mut rng, 0.2, 0.8) * lengths[beam]
            } else {
                [0.0, lengths[beam]][rng.usize(0..2)]
            };
            let np = rng.usize(2..=3);
            let names: Vec<String> = (0..np).map(|p| format!("p{p}")).collect();
            let points: Vec<Value> = names
                .iter()
                .map(|n| json!({"name": n, "offset": u(&mut rng, -1.0, 1.0)}))
                .collect();
            bodies.push(json!({"name": format!("body{k}"), "mass": log_u(&mut rng, 0.5, 30.0),
                               "inertia": if rng.bool() { log_u(&mut rng, 0.01, 3.0) } else { 0.0 },
                               "mount": {"beam": format!("b{beam}"), "x": x},
                               "mount_offset": u(&mut rng, -0.5, 0.5), "points": points}));
            body_points.push((format!("body{k}"), names));
        }
        let mut springs = Vec::new();
        let body_end = |rng: &mut fastrand::Rng, k: usize| {
            let (b, names) = &body_points[k];
            json!({"body": b, "point": names[rng.usize(0..names.len())]})
        };
        for s in 0..rng.usize(2..=4) {
            let k = rng.usize(0..n_bodies);
            let a = body_end(&mut rng, k);
            let stiffness = log_u(&mut rng, 1e3, 1e5);
            let b = match rng.usize(0..4) {
                // To the other body, when there is one.
                0 if n_bodies == 2 => Some(body_end(&mut rng, 1 - k)),
                1 => None,
                _ => {
                    // A beam point away from every mount.
                    let beam = rng.usize(0..2);
                    Some(json!({"beam": format!("b{beam}"), "x": u(&mut rng, 0.05, 0.95) * lengths[beam]}))
                }
            };
            let mut spring = json!({"name": format!("k{s}"), "stiffness": stiffness, "a": a});
            if let Some(b) = b {
                spring["b"] = b;
            }
            springs.push(spring);
        }
        springs.push(json!({"name": "link", "stiffness": log_u(&mut rng, 1e3, 1e5),
                            "a": {"beam": "b0", "x": u(&mut rng, 0.1, 0.9) * lengths[0]},
                            "b": {"beam": "b1", "x": u(&mut rng, 0.1, 0.9) * lengths[1]}}));
        let v = json!({"name": format!("random rigid bodies {case}"), "beams": beams,
                       "rigid_bodies": bodies, "springs": springs});
        let mdl = match Model::from_json(&v.to_string()) {
            Ok(m) => m,
            // A spring drawn between a body and its own mount point: refused, not counted.
            Err(
                mstmm_topology::TopologyError::SpringWithinBody { .. }
                | mstmm_topology::TopologyError::SpringToSamePoint { .. },
            ) => continue,
            Err(e) => panic!("case {case}: {e}\n{v}"),
        };
        if frequencies_with_error(&fe_model(&mdl), &FeOptions::lowest(8, 12)).is_err() {
            println!("case {case}: no FE estimate; not counted");
            continue;
        }
        let w = against_fe(&mdl, &AnalysisOptions::default(), 6, &format!("case {case}: {v}")).unwrap();
        worst = worst.max(w);
        compared += 1;
    }
    let with = if shear.is_some() {
        " and Timoshenko segments"
    } else {
        ""
    };
    println!("{compared} random models with rigid bodies{with}: worst relative difference vs FE {worst:e}");
    compared
}
