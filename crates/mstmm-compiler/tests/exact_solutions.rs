//! `U_all` annihilates the boundary state vectors of known exact solutions, and the reduced
//! matrix is singular there.
//!
//! - ω = 0, the booster (seed numbering and default choices) and the three-booster core with
//!   their thrust removed: the rigid-body motions `Y = a + b·x`, `Θ = b`, `M = Q = 0` on every
//!   beam with the same `a, b` (all beams share the axial coordinate and every spring joins
//!   equal `x`, so no spring is stretched and every spring force is zero; the cut boundaries
//!   are `[Y, 0]` on both sides). Also with the thrust kept: in the seed's convention
//!   (`Q = EI·Y'''` continuous) `Q' = m̄ω²Y + (S/EI)·M = 0` when `ω = 0` and `M = 0`, so the
//!   rigid motions stay exact (THEORY-NOTES).
//! - A single pinned–pinned beam under axial force `S` of either sign at
//!   `ω_n = (nπ/L)²·√(EI/m̄)·√(1 + S L²/(n²π²EI))`, mode `Y = sin(nπx/L)`; and a free–free
//!   uniform beam at `λL = 4.730040745` (refined here by Newton on `cos λL·cosh λL = 1`), mode
//!   `cosh λx + cos λx − σ(sinh λx + sin λx)`. Each beam has several segments, a spring from the
//!   beam to itself between two points of equal `Y` (a loop, opened by a cut: its force is zero),
//!   and point elements where the mode does not load them (a ground spring and a lumped mass
//!   without rotary inertia where `Y = 0`, a rotational spring where `Θ = 0`); with the root at
//!   either end, so that the pieces are transferred against and along their axis.
//!   `Y, Θ, M, Q` at the ends come from the analytic mode shape.
//!
//! The residual criterion is `‖U_all·Z_all‖ ≤ 1e-12·‖U_all‖·‖Z_all‖` (Frobenius) at the Full
//! stage, and likewise after the cut relations and the boundary conditions with the state
//! reduced accordingly (which also checks that it obeys them exactly); singularity is `σ_min/σ_max ≤ 1e-10` of the reduced matrix after equilibrating its
//! rows and columns (diagonal scalings do not change singularity), and each check is shown to be
//! discriminating by a value well above the tolerance 5 % off the natural frequency (10 % in
//! `ω²`; ≥ 1e-8 for the residual, ≥ 1e-9 for singularity, the larger of the values 5 % above
//! and below).

mod common;

use common::*;
use mstmm_compiler::{compile, CompiledPart, Stage};
use mstmm_testkit::roots::bisect;
use mstmm_topology::{Analysis, BeamEnd, BoundaryKind, ComponentKind, SpringEnd};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// `Z_all` in the Full column order from a state function `state(beam, x) → [Y, Θ, M, Q]`.
/// At a cut the spring side is `[Y_I, Q]` with `Y_I` the displacement of the spring's input end
/// (the cut end, at the body) and `Q = K·(Y_I − Y_O)` the spring's force (Hooke's law for the
/// element `Y_O = Y_I − Q/K`, seed Eq. 5); the body side is `C·[Y_I, Q] = [Y_I, −Q]`
/// (seed Eq. 11).
fn z_all(a: &Analysis, part: &mstmm_topology::Part, state: &dyn Fn(usize, f64) -> [f64; 4]) -> DVector<f64> {
    let mut z = Vec::new();
    for b in z_order(part) {
        match part.boundaries[b].kind {
            BoundaryKind::BeamEnd { beam, end, .. } => {
                let x = match end {
                    BeamEnd::Start => 0.0,
                    BeamEnd::End => a.model.beams[beam].length,
                };
                z.extend(state(beam, x));
            }
            BoundaryKind::CutBody { cut } | BoundaryKind::CutSpring { cut } => {
                let c = &part.cuts[cut];
                let ComponentKind::Body { beam, x, .. } = part.components[c.body].kind else {
                    panic!("a cut's body is a body");
                };
                let spring = &a.model.springs[c.spring];
                let (at, other) = match c.end {
                    SpringEnd::A => (spring.a, spring.b),
                    SpringEnd::B => (spring.b, spring.a),
                };
                assert!(
                    at.beam == beam && (at.x - x).abs() < 1e-12,
                    "the cut end is at the body"
                );
                let y_in = state(at.beam, at.x)[0];
                let q = spring.element.stiffness() * (y_in - state(other.beam, other.x)[0]);
                let body_side = matches!(part.boundaries[b].kind, BoundaryKind::CutBody { .. });
                z.extend([y_in, if body_side { -q } else { q }]);
            }
        }
    }
    DVector::from_vec(z)
}

/// `‖U·Z‖ / (‖U‖·‖Z‖)`, the worst over the three stages: at the Full stage with `Z_all`, after
/// the cut relations and boundary conditions with the state reduced by the column maps written
/// in `common` (the state must satisfy `Z_body = C·Z_spring` and the boundary conditions
/// exactly, which is checked too).
fn residual(p: &CompiledPart, omega_sq: f64, z: &DVector<f64>) -> f64 {
    let mut eval = p.evaluator::<f64>();
    let fold = fold_cuts(&p.part);
    let drop = drop_known(&p.part);
    // Z_full = P·Z_after exactly, and PᵀP is diagonal (±1 entries in distinct rows).
    let ptp = fold.transpose() * &fold;
    let z_after = DVector::from_fn(fold.ncols(), |j, _| (fold.column(j).dot(z)) / ptp[(j, j)]);
    assert!(
        (&fold * &z_after - z).norm() <= 1e-14 * z.norm(),
        "the state obeys the cut relations"
    );
    let z_red = drop.transpose() * &z_after;
    assert!(
        (&drop * &z_red - &z_after).norm() <= 1e-12 * z.norm(),
        "the state obeys the boundary conditions"
    );
    let mut worst: f64 = 0.0;
    for (stage, v) in [(Stage::Full, z), (Stage::AfterCuts, &z_after), (Stage::Reduced, &z_red)] {
        let u = eval.evaluate(omega_sq, stage).clone();
        assert_eq!(u.ncols(), v.len());
        worst = worst.max((&u * v).norm() / (u.norm() * v.norm()));
    }
    worst
}

// ---------------------------------------------------------------------------------------------
// (a) Rigid-body motions at ω = 0.

#[track_caller]
fn rigid_motions_annihilated(a: &Analysis, what: &str) {
    let c = compile(a).unwrap();
    assert_eq!(c.parts.len(), 1);
    let p = &c.parts[0];
    for (y0, slope) in [(1.0, 0.0), (0.0, 1.0), (0.37, -0.021)] {
        let z = z_all(a, &p.part, &|_, x| [y0 + slope * x, slope, 0.0, 0.0]);
        let r = residual(p, 0.0, &z);
        assert!(r <= 1e-12, "{what}: rigid motion a = {y0}, b = {slope}: residual {r:e}");
    }
    // Not every vector is annihilated: rigid motions with another slope on the boosters stretch
    // the springs, which then cannot carry zero force.
    let z = z_all(a, &p.part, &|beam, x| {
        let b = if beam == 0 { 0.01 } else { 0.02 };
        [1.0 + b * x, b, 0.0, 0.0]
    });
    let r = residual(p, 0.0, &z);
    assert!(r > 1e-6, "{what}: a non-solution gives {r:e}");
    // Two rigid-body modes: the reduced matrix is singular at ω = 0.
    let s = singularity(p, 0.0);
    assert!(s <= 1e-10, "{what}: σ_min/σ_max = {s:e} at ω = 0");
}

#[test]
fn booster_without_thrust_rigid_motions_at_zero_frequency() {
    let model = without_thrust(&example("triple_beam_booster"));
    assert!(model
        .beams
        .iter()
        .all(|b| b.segments.iter().all(|s| s.axial_force() == 0.0)));
    rigid_motions_annihilated(&seed_numbered(model.clone()), "booster, seed numbering");
    rigid_motions_annihilated(&analyse_default(model), "booster, default choices");
}

#[test]
fn three_boosters_without_thrust_rigid_motions_at_zero_frequency() {
    rigid_motions_annihilated(&analyse_default(without_thrust(&three_boosters())), "three boosters");
}

#[test]
fn rigid_motions_stay_exact_under_thrust_in_the_seed_convention() {
    let model = example("triple_beam_booster");
    assert!(
        model.beams[0].segments[0].axial_force() < 0.0,
        "the thrust compresses the core"
    );
    rigid_motions_annihilated(&seed_numbered(model), "booster with thrust");
}

// ---------------------------------------------------------------------------------------------
// (b), (c) Analytic natural frequencies of a single beam.

/// A uniform beam `EI`, `m̄`, `S` of length `len` in three segments, with a spring from the beam
/// to itself between `loop_x` and point elements at the given positions; root at `root_end`.
fn single_beam(
    start_end: &str,
    len: f64,
    ei: f64,
    m: f64,
    s: f64,
    loop_x: (f64, f64),
    y_node: f64,
    theta_node: f64,
    root_end: &str,
) -> String {
    let seg = |f: f64| {
        format!(
            r#"{{"length": {}, "EI": {ei}, "mass_per_length": {m}, "axial_force": {s}}}"#,
            f * len
        )
    };
    format!(
        r#"{{"beams": [{{"name": "beam", "start": "{start_end}", "end": "{start_end}",
              "segments": [{}, {}, {}]}}],
            "springs": [
              {{"name": "loop", "stiffness": 1.0e3, "a": {{"beam": "beam", "x": {}}}, "b": {{"beam": "beam", "x": {}}}}},
              {{"name": "ground", "stiffness": 2.0e3, "a": {{"beam": "beam", "x": {y_node}}}}}],
            "masses": [{{"name": "mass", "beam": "beam", "x": {y_node}, "mass": 3.0}}],
            "rotational_springs": [{{"name": "rot", "beam": "beam", "x": {theta_node}, "stiffness": 40.0}}],
            "analysis": {{"root": {{"beam": "beam", "end": "{root_end}"}}}}}}"#,
        seg(0.3),
        seg(0.45),
        seg(0.25),
        loop_x.0,
        loop_x.1
    )
}

#[track_caller]
fn mode_annihilated(json: &str, omega_sq: f64, mode: &dyn Fn(f64) -> [f64; 4], what: &str) {
    let a = analyse_default(from_json(json));
    assert_eq!((a.parts.len(), a.loops()), (1, 1), "{what}: one loop");
    let c = compile(&a).unwrap();
    let p = &c.parts[0];
    assert!(
        p.part.bodies.len() == 2 && p.part.components.len() >= 7,
        "{what}: bodies and point elements"
    );
    let z = z_all(&a, &p.part, &|_, x| mode(x));
    let r = residual(p, omega_sq, &z);
    let off = residual(p, omega_sq * 1.1025, &z);
    // The composite beam (springs, masses) has further natural frequencies, one of which may lie
    // near one of the two offsets: the larger of the two values shows the discrimination.
    let s = singularity(p, omega_sq);
    let s_off = singularity(p, omega_sq * 1.1025).max(singularity(p, omega_sq * 0.9025));
    eprintln!("{what}: residual {r:.1e} (off {off:.1e}), σ ratio {s:.1e} (off {s_off:.1e})");
    assert!(r <= 1e-12, "{what}: residual {r:e}");
    assert!(off > 1e-8, "{what}: 5 % off the frequency the residual is {off:e}");
    assert!(s <= 1e-10, "{what}: σ_min/σ_max = {s:e}");
    // At the natural frequency the ratio is at round-off level (nalgebra deflates it to 0); off it,
    // the smallest value (1.5e-9) belongs to the most ill-conditioned case, n = 3 under 1.5× the
    // Euler tension, whose entries grow like e^{β₁L} ≈ 1e5.
    assert!(s_off > 1e-9, "{what}: 5 % off the frequency σ_min/σ_max ≤ {s_off:e}");
}

#[test]
fn pinned_pinned_beam_under_axial_force() {
    let (len, ei, m) = (2.0, 50.0, 2.0);
    for n in 1..=3 {
        let k = n as f64 * PI / len;
        let euler = (n as f64 * PI).powi(2) * ei / (len * len); // n²π²EI/L²
        for s in [0.0, 0.6 * euler, -0.6 * euler, 1.5 * euler] {
            let omega = k * k * (ei / m).sqrt() * (1.0 + s * len * len / ((n as f64 * PI).powi(2) * ei)).sqrt();
            // Y(x₁) = Y(L/n − x₁); Y = 0 at L/n (n ≥ 2) or at the end x = L (n = 1);
            // Θ = 0 at L/(2n).
            let x1 = 0.3 * len / n as f64;
            let y_node = if n == 1 { len } else { len / n as f64 };
            // The state's fourth entry: Q = EI·Y''' (seed), V = Q − S·Θ (inertial, dead).
            for (axial_model, v_state) in [("seed", false), ("inertial", true)] {
                let mode = |x: f64| {
                    let (sn, cs) = (k * x).sin_cos();
                    let q = -ei * k.powi(3) * cs;
                    [sn, k * cs, -ei * k * k * sn, if v_state { q - s * k * cs } else { q }]
                };
                for root in ["start", "end"] {
                    let json = single_beam(
                        "pinned",
                        len,
                        ei,
                        m,
                        s,
                        (x1, len / n as f64 - x1),
                        y_node,
                        len / (2.0 * n as f64),
                        root,
                    )
                    .replacen("{", &format!(r#"{{"axial_model": "{axial_model}", "#), 1);
                    mode_annihilated(
                        &json,
                        omega * omega,
                        &mode,
                        &format!("pinned–pinned n = {n}, S = {s}, root at the {root}, axial model {axial_model}"),
                    );
                }
            }
        }
    }
}

#[test]
fn free_free_uniform_beam_first_mode() {
    // λL from cos x·cosh x = 1 by Newton, starting at the tabulated 4.730040745.
    let mut x: f64 = 4.730040745;
    for _ in 0..6 {
        let f = x.cos() * x.cosh() - 1.0;
        let df = -x.sin() * x.cosh() + x.cos() * x.sinh();
        x -= f / df;
    }
    assert!((x - 4.730040745).abs() < 1e-9, "λL = {x}");
    let (len, ei, m) = (3.0, 120.0, 4.0);
    let lam = x / len;
    let sigma = ((x).cosh() - x.cos()) / (x.sinh() - x.sin());
    let mode = |t: f64| {
        let (ch, sh, c, s) = ((lam * t).cosh(), (lam * t).sinh(), (lam * t).cos(), (lam * t).sin());
        [
            ch + c - sigma * (sh + s),
            lam * (sh - s - sigma * (ch + c)),
            ei * lam.powi(2) * (ch - c - sigma * (sh - s)),
            ei * lam.powi(3) * (sh + s - sigma * (ch - c)),
        ]
    };
    // Free ends: M = Q = 0 at both ends of the analytic shape.
    for t in [0.0, len] {
        let z = mode(t);
        assert!(z[2].abs() < 1e-9 * ei * lam * lam && z[3].abs() < 1e-9 * ei * lam.powi(3));
    }
    // The node of Y near 0.2242 L, by Newton on the analytic shape.
    let mut node = 0.2242 * len;
    for _ in 0..20 {
        let z = mode(node);
        node -= z[0] / z[1];
    }
    assert!(mode(node)[0].abs() < 1e-13 && (node / len - 0.2242).abs() < 1e-3);
    let omega_sq = lam.powi(4) * ei / m;
    for root in ["start", "end"] {
        let json = single_beam("free", len, ei, m, 0.0, (0.1 * len, 0.9 * len), node, 0.5 * len, root);
        mode_annihilated(&json, omega_sq, &mode, &format!("free–free, root at the {root}"));
    }
}

// ---------------------------------------------------------------------------------------------
// (d) A mode that loads the cut spring.

/// The basis `cos βt, sin βt, cosh βt, sinh βt` at `t`: row `d` holds the `d`-th derivatives
/// (`d = 0..3`).
fn basis(beta: f64, t: f64) -> [[f64; 4]; 4] {
    let (s, c) = (beta * t).sin_cos();
    let (sh, ch) = ((beta * t).sinh(), (beta * t).cosh());
    let b = [1.0, beta, beta * beta, beta.powi(3)];
    [
        [c * b[0], s * b[0], ch * b[0], sh * b[0]],
        [-s * b[1], c * b[1], sh * b[1], ch * b[1]],
        [-c * b[2], -s * b[2], ch * b[2], sh * b[2]],
        [s * b[3], -c * b[3], sh * b[3], ch * b[3]],
    ]
}

/// The exact problem of a uniform pinned–pinned beam (`EI·Y'''' = m̄ω²Y` between the points)
/// with springs `k_g` to ground at `xs`: on each piece between them
/// `Y = c₁cos βt + c₂sin βt + c₃cosh βt + c₄sinh βt` (`t` from the piece's start,
/// `β⁴ = m̄ω²/EI`); the rows are `Y = Y'' = 0` at both ends and, at each point, continuity of
/// `Y, Y', Y''` and the jump `EI·(Y'''⁺ − Y'''⁻) = F = −k_g·Y` (docs/theory.md §1.1). Returns
/// the matrix of the coefficients and the piece boundaries.
fn ground_spring_beam(len: f64, ei: f64, m: f64, kg: f64, xs: &[f64], omega: f64) -> (DMatrix<f64>, Vec<f64>) {
    let beta = (m * omega * omega / ei).sqrt().sqrt();
    let mut cuts = vec![0.0];
    cuts.extend_from_slice(xs);
    cuts.push(len);
    let n = cuts.len() - 1;
    let mut a = DMatrix::zeros(4 * n, 4 * n);
    let mut row = 0;
    let put = |a: &mut DMatrix<f64>, row: usize, piece: usize, coef: f64, r: [f64; 4]| {
        for j in 0..4 {
            a[(row, 4 * piece + j)] += coef * r[j];
        }
    };
    for d in [0, 2] {
        put(&mut a, row, 0, 1.0, basis(beta, 0.0)[d]);
        row += 1;
        put(&mut a, row, n - 1, 1.0, basis(beta, len - cuts[n - 1])[d]);
        row += 1;
    }
    for i in 0..n - 1 {
        let end = basis(beta, cuts[i + 1] - cuts[i]);
        let start = basis(beta, 0.0);
        for d in 0..3 {
            put(&mut a, row, i, 1.0, end[d]);
            put(&mut a, row, i + 1, -1.0, start[d]);
            row += 1;
        }
        put(&mut a, row, i + 1, ei, start[3]);
        put(&mut a, row, i, -ei, end[3]);
        put(&mut a, row, i, kg, end[0]);
        row += 1;
    }
    assert_eq!(row, 4 * n);
    (a, cuts)
}

#[test]
fn anti_phase_mode_of_two_beams_loads_the_cut_spring() {
    // Two identical pinned–pinned beams joined by springs K at x₁ and x₂ (one loop, one cut).
    // In the anti-phase mode Y_lower = −Y_upper each spring is stretched by 2·Y_upper and acts
    // on each beam as a spring of 2K to ground: the single-beam problem above.
    let (len, ei, m, k) = (1.0, 100.0, 1.0, 500.0);
    let xs = [0.3, 0.65];
    let mut det = |omega: f64| ground_spring_beam(len, ei, m, 2.0 * k, &xs, omega).0.determinant();
    // The first two roots: scan for sign changes, then bisect.
    let mut roots = Vec::new();
    let (mut lo, mut f_lo) = (1.0, det(1.0));
    while roots.len() < 2 {
        let hi = lo * 1.01;
        let f_hi = det(hi);
        if f_lo.signum() != f_hi.signum() {
            roots.push(bisect(&mut det, lo, hi, f_lo));
        }
        (lo, f_lo) = (hi, f_hi);
    }
    // The springs stiffen the anti-phase modes above the beam's own (π/L)²·√(EI/m̄).
    assert!(roots[0] > PI * PI * (ei / m).sqrt(), "{roots:?}");
    for (r, &omega) in roots.iter().enumerate() {
        let (a, cuts) = ground_spring_beam(len, ei, m, 2.0 * k, &xs, omega);
        let svd = a.svd(false, true);
        let i = (0..svd.singular_values.len())
            .min_by(|&p, &q| svd.singular_values[p].total_cmp(&svd.singular_values[q]))
            .unwrap();
        let c = svd.v_t.as_ref().unwrap().row(i).transpose();
        let beta = (m * omega * omega / ei).sqrt().sqrt();
        // [Y, Θ, M, Q] of the upper beam.
        let upper = |x: f64| -> [f64; 4] {
            let p = (0..cuts.len() - 1).find(|&p| x <= cuts[p + 1] + 1e-15).unwrap();
            let f = basis(beta, x - cuts[p]);
            let v = |d: usize| (0..4).map(|j| f[d][j] * c[4 * p + j]).sum::<f64>();
            [v(0), v(1), ei * v(2), ei * v(3)]
        };
        for (root, cut_end) in [("start", "b"), ("end", "a")] {
            let json = format!(
                r#"{{"beams": [
                  {{"name": "upper", "start": "pinned", "end": "pinned",
                    "segments": [{{"length": {len}, "EI": {ei}, "mass_per_length": {m}}}]}},
                  {{"name": "lower", "start": "pinned", "end": "pinned",
                    "segments": [{{"length": 0.5, "EI": {ei}, "mass_per_length": {m}}},
                                 {{"length": 0.5, "EI": {ei}, "mass_per_length": {m}}}]}}],
                "springs": [
                  {{"name": "k1", "stiffness": {k}, "a": {{"beam": "upper", "x": {}}}, "b": {{"beam": "lower", "x": {}}}}},
                  {{"name": "k2", "stiffness": {k}, "a": {{"beam": "upper", "x": {}}}, "b": {{"beam": "lower", "x": {}}}}}],
                "analysis": {{"root": {{"beam": "lower", "end": "{root}"}},
                              "cuts": [{{"spring": "k2", "end": "{cut_end}"}}]}}}}"#,
                xs[0], xs[0], xs[1], xs[1]
            );
            let what = format!("anti-phase mode {}, root lower.{root}, cut k2.{cut_end}", r + 1);
            let model = analyse_default(from_json(&json));
            let compiled = compile(&model).unwrap();
            let p = &compiled.parts[0];
            assert_eq!(p.part.cuts.len(), 1);
            let state = |beam: usize, x: f64| {
                let z = upper(x);
                if beam == 0 {
                    z
                } else {
                    z.map(|v| -v)
                }
            };
            let z = z_all(&model, &p.part, &state);
            // The cut spring carries its share: |Q| = K·2·|Y_upper(x₂)|, not small.
            let cut = &p.part.cuts[0];
            let off = full_offsets(&p.part);
            let q = z[off[cut.spring_boundary] + 1];
            assert!((q.abs() - 2.0 * k * upper(xs[1])[0].abs()).abs() <= 1e-12 * q.abs());
            assert!(q.abs() > 1e-3 * z.amax(), "{what}: the cut spring is loaded ({q:e})");
            let res = residual(p, omega * omega, &z);
            assert!(res <= 1e-12, "{what}: residual {res:e}");
            // With C = I in place of diag(1, −1) the state would not be annihilated.
            let mut wrong = z.clone();
            wrong[off[cut.body_boundary] + 1] = -wrong[off[cut.body_boundary] + 1];
            let mut eval = p.evaluator::<f64>();
            let u = eval.evaluate(omega * omega, Stage::Full).clone();
            let wrong_res = (&u * &wrong).norm() / (u.norm() * wrong.norm());
            assert!(wrong_res > 1e-8, "{what}: C = I would give {wrong_res:e}");
            let s = singularity(p, omega * omega);
            assert!(s <= 1e-10, "{what}: σ_min/σ_max = {s:e}");
            eprintln!("{what}: ω = {omega:.9}, residual {res:.1e}, with C = I {wrong_res:.1e}, σ ratio {s:.1e}");
        }
    }
}
