//! Helpers shared by the compiler's integration tests: the example models, seeded random
//! models, an independent (naive) assembly of `U_all` from the symbolic rows, the column maps
//! of the cut relations and boundary conditions written from the seed's Eq. (11) and Table 1,
//! and norm-wise comparisons.

// Each test binary uses a subset of the helpers.
#![allow(dead_code)]

use mstmm_compiler::{BlockRow, PartEquations, RowKind, Selector, Term};
use mstmm_elements::{Block, Direction, Scalar};
use mstmm_topology::model::{Attachment, BeamSpec, MassSpec, RotationalSpringSpec, SegmentSpec, SpringSpec};
use mstmm_topology::{
    analyse, seed_booster_options, Analysis, AnalysisOptions, BoundaryCondition, BoundaryKind, ComponentKind,
    Downstream, Model, Part, Upstream, ValidModel,
};
use nalgebra::DMatrix;

pub use mstmm_testkit::models::{condition, model_of, random_root};
pub use mstmm_testkit::random::{log_uniform, uniform};

/// `examples/models/<name>.json`.
pub fn model_path(name: &str) -> String {
    format!("{}/../../examples/models/{name}.json", env!("CARGO_MANIFEST_DIR"))
}

/// Reads and validates `examples/models/<name>.json`.
#[track_caller]
pub fn example(name: &str) -> ValidModel {
    let path = model_path(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    Model::from_json(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Validates JSON text.
#[track_caller]
pub fn from_json(json: &str) -> ValidModel {
    Model::from_json(json).unwrap_or_else(|e| panic!("model: {e}"))
}

/// Analyses with the default rules.
#[track_caller]
pub fn analyse_default(model: ValidModel) -> Analysis {
    analyse(model, &AnalysisOptions::default()).unwrap_or_else(|e| panic!("analysis: {e}"))
}

/// The booster in the seed's numbering (its Fig. 6).
pub fn booster_seed() -> Analysis {
    seed_numbered(example("triple_beam_booster"))
}

/// `model` analysed with the seed's booster numbering.
#[track_caller]
pub fn seed_numbered(model: ValidModel) -> Analysis {
    let options = seed_booster_options(&model).expect("the booster has the seed's structure");
    analyse(model, &options).expect("seed numbering analyses")
}

/// The model with every thrust (and axial force) removed.
pub fn without_thrust(model: &ValidModel) -> ValidModel {
    let mut spec = model.spec.clone();
    for b in &mut spec.beams {
        b.thrust = None;
        for s in &mut b.segments {
            s.axial_force = None;
        }
    }
    spec.validate().expect("still valid")
}

/// A core with three strap-on boosters (`examples/models/core_three_boosters.json`: the booster
/// model with `booster_c` like `booster_a`, joined to the core by springs at x = 3 and 21).
pub fn three_boosters() -> ValidModel {
    example("core_three_boosters")
}

// ---------------------------------------------------------------------------------------------
// Random models.

/// A seeded random model: 1–4 beams of 1–3 segments with random end conditions and axial
/// forces (none, per segment, or from a thrust), 0–5 springs between random points (also on
/// the same beam, at beam ends and several at one point: positions on a grid of eighths make
/// coincidences frequent), 0–2 ground springs, 0–2 lumped masses, 0–1 rotational spring, and
/// sometimes another root.
pub fn random_model(rng: &mut fastrand::Rng) -> ValidModel {
    let n_beams = rng.usize(1..=4);
    let mut beams = Vec::new();
    let mut lengths = Vec::new();
    for b in 0..n_beams {
        let n_seg = rng.usize(1..=3);
        let mode = rng.u8(0..3);
        let mut segments = Vec::new();
        for _ in 0..n_seg {
            let length = uniform(rng, 0.5, 2.0);
            let ei = log_uniform(rng, 1.0e2, 1.0e5);
            segments.push(SegmentSpec {
                length,
                ei,
                mass_per_length: uniform(rng, 0.5, 20.0),
                axial_force: (mode == 1).then(|| uniform(rng, -3.0, 3.0) * ei / (length * length)),
                shear_stiffness: None,
                rotary_inertia: None,
            });
        }
        let len: f64 = segments.iter().map(|s| s.length).sum();
        let ei0 = segments[0].ei;
        lengths.push(len);
        beams.push(BeamSpec {
            name: format!("b{b}"),
            start: condition(rng),
            end: condition(rng),
            thrust: (mode == 2).then(|| uniform(rng, 0.0, 5.0) * ei0 / (len * len)),
            axial_model: None,
            segments,
        });
    }
    let point = |rng: &mut fastrand::Rng| -> (usize, f64) {
        let b = rng.usize(0..n_beams);
        (b, lengths[b] * rng.usize(0..=8) as f64 / 8.0)
    };
    let at = |(b, x): (usize, f64)| Attachment {
        beam: format!("b{b}"),
        x,
    };
    let mut springs = Vec::new();
    for s in 0..rng.usize(0..=5) {
        let a = point(rng);
        let b = loop {
            let b = point(rng);
            if b.0 != a.0 || (b.1 - a.1).abs() > 1e-6 * lengths[a.0] {
                break b;
            }
        };
        springs.push(SpringSpec {
            loss_factor: None,
            name: Some(format!("k{s}")),
            stiffness: log_uniform(rng, 1.0e1, 1.0e5),
            a: at(a).into(),
            b: Some(at(b).into()),
        });
    }
    for g in 0..rng.usize(0..=2) {
        let p = point(rng);
        springs.push(SpringSpec {
            loss_factor: None,
            name: Some(format!("g{g}")),
            stiffness: log_uniform(rng, 1.0e1, 1.0e5),
            a: at(p).into(),
            b: None,
        });
    }
    let masses = (0..rng.usize(0..=2))
        .map(|m| {
            let (b, x) = point(rng);
            MassSpec {
                name: Some(format!("m{m}")),
                beam: format!("b{b}"),
                x,
                mass: uniform(rng, 0.0, 10.0),
                rotary_inertia: if rng.bool() { uniform(rng, 0.0, 1.0) } else { 0.0 },
            }
        })
        .collect();
    let rotational_springs = (0..rng.usize(0..=1))
        .map(|r| {
            let (b, x) = point(rng);
            RotationalSpringSpec {
                name: Some(format!("r{r}")),
                beam: format!("b{b}"),
                x,
                stiffness: log_uniform(rng, 1.0e1, 1.0e5),
            }
        })
        .collect();
    let analysis = (rng.u8(0..3) == 0).then(|| random_root(rng, n_beams));
    model_of("random", beams, springs, masses, rotational_springs, analysis)
        .validate()
        .expect("random model is valid")
}

// ---------------------------------------------------------------------------------------------
// The column order, cut relations and boundary conditions, written from the seed.

/// Known-zero entries of `[Y, Θ, M, Q]` at a beam end (the seed's Table 1).
pub fn table1(c: BoundaryCondition) -> [bool; 4] {
    match c {
        BoundaryCondition::Free => [false, false, true, true], // M = Q = 0
        BoundaryCondition::Pinned => [true, false, true, false], // Y = M = 0
        BoundaryCondition::Clamped => [true, true, false, false], // Y = Θ = 0
        BoundaryCondition::Sliding => [false, true, false, true], // Θ = Q = 0
    }
}

/// Dimension of a boundary state: 4 at a beam end, 2 (`[Y, Q]`) at a cut.
pub fn dim(part: &Part, b: usize) -> usize {
    match part.boundaries[b].kind {
        BoundaryKind::BeamEnd { .. } => 4,
        _ => 2,
    }
}

/// The block columns of `Z_all`: the tips in order, then the root (the seed's Eq. 10).
pub fn z_order(part: &Part) -> Vec<usize> {
    let mut v: Vec<usize> = (1..part.boundaries.len()).collect();
    v.push(0);
    v
}

/// First scalar column of every boundary in the full `Z_all`.
pub fn full_offsets(part: &Part) -> Vec<usize> {
    let mut off = vec![0; part.boundaries.len()];
    let mut c = 0;
    for b in z_order(part) {
        off[b] = c;
        c += dim(part, b);
    }
    off
}

/// `P` with `Z_full = P·Z_after`: the cut relations `Z_body = C·Z_spring`, `C = diag(1, −1)`
/// (the seed's Eq. 11), drop the body-side columns.
pub fn fold_cuts(part: &Part) -> DMatrix<f64> {
    let full = full_offsets(part);
    let n_full: usize = (0..part.boundaries.len()).map(|b| dim(part, b)).sum();
    let mut after = vec![usize::MAX; part.boundaries.len()];
    let mut c = 0;
    for b in z_order(part) {
        if !matches!(part.boundaries[b].kind, BoundaryKind::CutBody { .. }) {
            after[b] = c;
            c += dim(part, b);
        }
    }
    let mut p = DMatrix::zeros(n_full, c);
    for b in z_order(part) {
        if after[b] != usize::MAX {
            for e in 0..dim(part, b) {
                p[(full[b] + e, after[b] + e)] = 1.0;
            }
        }
    }
    let cmat = [1.0, -1.0];
    for cut in &part.cuts {
        for e in 0..2 {
            p[(full[cut.body_boundary] + e, after[cut.spring_boundary] + e)] = cmat[e];
        }
    }
    p
}

/// `R` with `Z_after = R·Z̄`: drops the entries the boundary conditions make zero (Table 1);
/// both entries of a cut stay unknown.
pub fn drop_known(part: &Part) -> DMatrix<f64> {
    let mut known = Vec::new();
    for b in z_order(part) {
        match part.boundaries[b].kind {
            BoundaryKind::BeamEnd { condition, .. } => known.extend(table1(condition)),
            BoundaryKind::CutSpring { .. } => known.extend([false, false]),
            BoundaryKind::CutBody { .. } => {}
        }
    }
    let unknown: Vec<usize> = (0..known.len()).filter(|&i| !known[i]).collect();
    let mut r = DMatrix::zeros(known.len(), unknown.len());
    for (j, &i) in unknown.iter().enumerate() {
        r[(i, j)] = 1.0;
    }
    r
}

// ---------------------------------------------------------------------------------------------
// Naive evaluation.

fn block<T: Scalar>(b: &Block) -> DMatrix<T> {
    DMatrix::from_fn(b.rows, b.cols, |i, j| T::from_real(b.get(i, j)))
}

/// The element matrix of input `k` of component `c`, from the element library and the
/// topology data only, in its true size (4×4, 2×2, or a body's `dim O × dim Ik`).
pub fn element<T: Scalar>(part: &Part, c: usize, k: usize, omega_sq: T) -> DMatrix<T> {
    match &part.components[c].kind {
        ComponentKind::Piece {
            segments, direction, ..
        } => {
            let mut u = nalgebra::Matrix4::<T>::identity();
            // A follower force at x0 (inertial model with thrust): V jumps by ±T·Θ there.
            let follower = |sign: f64| {
                let mut f = nalgebra::Matrix4::<T>::identity();
                if let Some(fw) = part.follower_at(c) {
                    f[(3, 1)] = T::from_real(sign * fw.thrust);
                }
                f
            };
            match direction {
                // Along x: the follower acts first, then the first segment.
                Direction::Along => {
                    u = follower(1.0);
                    for s in segments {
                        u = s.transfer(omega_sq) * u;
                    }
                }
                // Against x: the last segment acts first, each reversed, the follower last.
                Direction::Against => {
                    for s in segments.iter().rev() {
                        u = s.reverse_transfer(omega_sq) * u;
                    }
                    u = follower(-1.0) * u;
                }
            }
            DMatrix::from_fn(4, 4, |i, j| u[(i, j)])
        }
        ComponentKind::Point { element, direction, .. } => {
            let u = element.transfer(*direction, omega_sq);
            DMatrix::from_fn(4, 4, |i, j| u[(i, j)])
        }
        ComponentKind::Spring { element, .. } => {
            let u = element.transfer::<T>();
            DMatrix::from_fn(2, 2, |i, j| u[(i, j)])
        }
        ComponentKind::Body { body, .. } => block(body.transfer_block(k)),
    }
}

/// The block of one term: `sign · [selector] · Π factors`, multiplied out in true sizes (a
/// size mismatch panics).
pub fn term_block<T: Scalar>(part: &Part, t: &Term, omega_sq: T) -> DMatrix<T> {
    let mut m: Option<DMatrix<T>> = t.selector.as_ref().map(|(_, _, sel)| match sel {
        Selector::H(b) | Selector::E(b) => block(b),
    });
    for f in &t.factors {
        let e = element(part, f.component, f.input, omega_sq);
        m = Some(match m {
            None => e,
            Some(m) => {
                assert_eq!(m.ncols(), e.nrows(), "factor sizes do not chain");
                m * e
            }
        });
    }
    let m = m.unwrap_or_else(|| DMatrix::identity(dim(part, t.boundary), dim(part, t.boundary)));
    assert_eq!(m.ncols(), dim(part, t.boundary), "block width vs boundary state");
    m * T::from_real(t.sign)
}

/// The full `U_all` (Eq. 10), assembled naively: columns in `Z_all` order, `−I` for the root in
/// the transfer rows.
pub fn naive_full<T: Scalar>(part: &Part, eq: &PartEquations, omega_sq: T) -> DMatrix<T> {
    let rows: usize = eq.rows.iter().map(|r| r.entries.len()).sum();
    let off = full_offsets(part);
    let cols: usize = (0..part.boundaries.len()).map(|b| dim(part, b)).sum();
    let mut u = DMatrix::<T>::zeros(rows, cols);
    let mut r0 = 0;
    for row in &eq.rows {
        let h = row.entries.len();
        for t in &row.terms {
            let b = term_block(part, t, omega_sq);
            assert_eq!(b.nrows(), h, "block height vs row height");
            let mut view = u.view_mut((r0, off[t.boundary]), (h, b.ncols()));
            view += b;
        }
        if row.kind == RowKind::Transfer {
            assert_eq!(h, 4);
            for e in 0..4 {
                u[(r0 + e, off[0] + e)] -= T::one();
            }
        }
        r0 += h;
    }
    u
}

/// Row ranges of the block rows.
pub fn row_ranges(eq: &PartEquations) -> Vec<(usize, usize)> {
    let mut v = Vec::new();
    let mut r0 = 0;
    for row in &eq.rows {
        v.push((r0, row.entries.len()));
        r0 += row.entries.len();
    }
    v
}

/// `a · m` for a real matrix `m`.
pub fn times_real<T: Scalar>(a: &DMatrix<T>, m: &DMatrix<f64>) -> DMatrix<T> {
    a * m.map(T::from_real)
}

/// Worst norm-wise relative difference over the block rows (Frobenius norms).
#[track_caller]
pub fn worst_row_error<T: Scalar>(eq: &PartEquations, fast: &DMatrix<T>, naive: &DMatrix<T>) -> f64 {
    assert_eq!(fast.shape(), naive.shape(), "shapes");
    let mut worst: f64 = 0.0;
    for (r0, h) in row_ranges(eq) {
        let a = naive.rows(r0, h);
        let b = fast.rows(r0, h);
        let d = (a - b).norm();
        let n = a.norm();
        let e = if n == 0.0 {
            if d == 0.0 {
                0.0
            } else {
                f64::INFINITY
            }
        } else {
            d / n
        };
        worst = worst.max(e);
    }
    worst
}

// ---------------------------------------------------------------------------------------------
// The tree, walked independently of the compiler.

/// The path of a tip from the root: `(component, input)` pairs, root side first, found by
/// following outputs from the component the tip feeds.
pub fn path_of(part: &Part, tip: usize) -> Vec<(usize, usize)> {
    let mut c = part.boundaries[tip].component;
    let mut k = part.components[c]
        .inputs
        .iter()
        .position(|u| *u == Upstream::Boundary(tip))
        .expect("the tip feeds its component");
    let mut path = vec![(c, k)];
    while let Downstream::Component { id, input } = part.components[c].output {
        c = id;
        k = input;
        path.push((c, k));
    }
    path.reverse();
    path
}

/// Tips reached upstream of input `k` of component `c`.
pub fn tips_under(part: &Part, c: usize, k: usize) -> Vec<usize> {
    match part.components[c].inputs[k] {
        Upstream::Boundary(b) => vec![b],
        Upstream::Component(d) => {
            let mut v = Vec::new();
            for kk in 0..part.components[d].inputs.len() {
                v.extend(tips_under(part, d, kk));
            }
            v.sort_unstable();
            v
        }
    }
}

/// Checks every term's factors against the paths walked here, and every row's set of tips.
#[track_caller]
pub fn check_rows_against_tree(part: &Part, eq: &PartEquations) {
    for row in &eq.rows {
        let mut tips: Vec<usize> = row.terms.iter().map(|t| t.boundary).collect();
        let sorted = {
            let mut s = tips.clone();
            s.sort_unstable();
            s
        };
        assert_eq!(tips, sorted, "terms in column order");
        tips.dedup();
        assert_eq!(tips.len(), row.terms.len(), "one term per tip");
        let expected: Vec<usize> = match row.kind {
            RowKind::Transfer => (1..part.boundaries.len()).collect(),
            _ => {
                let j = row.body.expect("G and S rows belong to a body");
                let ComponentKind::Body { body, .. } = &part.components[j].kind else {
                    panic!("row of a non-body");
                };
                for t in &row.terms {
                    assert_eq!(t.selector.expect("selector").0, j, "selector of the row's body");
                }
                // The inputs, signs and selectors of this body's equation in the element
                // library.
                let parts: Vec<(usize, f64, Selector)> = match row.kind {
                    RowKind::Geometric => {
                        let pair = row.pair.expect("pair");
                        let g = body
                            .geometric_equations()
                            .into_iter()
                            .find(|g| (g.reference, g.input) == pair)
                            .expect("a geometric equation of the body");
                        assert_eq!(g.entries, row.entries);
                        vec![
                            (g.reference, -1.0, Selector::H(g.h_reference)),
                            (g.input, 1.0, Selector::H(g.h_input)),
                        ]
                    }
                    _ => {
                        let se = body.supplementary_equations();
                        assert_eq!(se.len(), 1, "one moment balance");
                        assert_eq!(vec![se[0].entry], row.entries);
                        se[0].terms.iter().map(|&(k, s, e)| (k, s, Selector::E(e))).collect()
                    }
                };
                let mut v: Vec<usize> = Vec::new();
                for &(k, sign, sel) in &parts {
                    let under = tips_under(part, j, k);
                    for t in row.terms.iter().filter(|t| under.contains(&t.boundary)) {
                        assert_eq!(t.selector, Some((j, k, sel)), "selector of a term");
                        assert_eq!(t.sign, sign, "sign of a term");
                    }
                    v.extend(under);
                }
                v.sort_unstable();
                v
            }
        };
        assert_eq!(tips, expected, "tips of a {:?} row", row.kind);
        for t in &row.terms {
            let path = path_of(part, t.boundary);
            let factors: Vec<(usize, usize)> = t.factors.iter().map(|f| (f.component, f.input)).collect();
            match &t.selector {
                None => assert_eq!(factors, path, "T factors are the path from the root"),
                Some((j, k, _)) => {
                    let i = path
                        .iter()
                        .position(|&(c, kk)| c == *j && kk == *k)
                        .expect("the tip lies under the selected input");
                    assert_eq!(
                        factors,
                        path[i + 1..].to_vec(),
                        "G/S factors are the path below the input"
                    );
                }
            }
        }
    }
}

/// Height of a block row as the row's entries say.
pub fn height(row: &BlockRow) -> usize {
    row.entries.len()
}

/// `σ_min/σ_max` of the reduced matrix with equilibrated rows and columns.
pub fn singularity(p: &mstmm_compiler::CompiledPart, omega_sq: f64) -> f64 {
    let mut eval = p.evaluator::<f64>();
    let mut u: DMatrix<f64> = eval.evaluate(omega_sq, mstmm_compiler::Stage::Reduced).clone();
    assert_eq!(u.nrows(), u.ncols(), "the reduced matrix is square");
    // Equilibrate rows and columns (diagonal scalings do not change singularity); a zero row
    // (e.g. a moment balance at ω = 0 of a free–free system, whose unknowns are only Y and Θ)
    // stays zero.
    for _ in 0..3 {
        for mut c in u.column_iter_mut() {
            let n = c.norm();
            if n > 0.0 {
                c /= n;
            }
        }
        for mut r in u.row_iter_mut() {
            let n = r.norm();
            if n > 0.0 {
                r /= n;
            }
        }
    }
    let s = u.singular_values();
    s.min() / s.max()
}
