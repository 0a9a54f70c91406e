//! The dummy body (massless rigid junction of zero size) against the physics it stands for.
//!
//! For random port configurations (output `Beam(Before)`, `Beam(After)` or `Spring`; inputs:
//! the other beam side(s) and 0–4 springs in random order, so the dominant input `I₁` is
//! random) random *compatible* physical states are built: the body's displacement `Y`,
//! rotation `Θ`, moment `M`, the shear on one side and random spring forces. Every port's state
//! follows from the physics: a beam port is `[Y, Θ, M, Q_side]` with
//! `Q_after − Q_before = Σ (forces of the springs on the beam)`, a spring input port `[Y, q]`
//! exerts `+q` on the body, the spring output port `[Y, q_O]` exerts `−q_O` (a missing beam
//! side carries no `M`, `Q`). Then:
//!
//! - `Σ_k U_{j,Ik}·Z_{Ik}` reproduces the output port's state,
//! - every geometric equation `−H_{j,Ia}·Z_{Ia} + H_{j,Ir}·Z_{Ir}` and every supplementary
//!   equation `Σ sign·E_{j,Ik}·Z_{Ik}` vanishes,
//!
//! exactly: the blocks are 0/±1 matrices and the states are integers, so `f64` arithmetic is
//! exact. The equations are also complete: their rank over the stacked port states leaves
//! exactly the physical degrees of freedom, and incompatible perturbations (a different `Y` or
//! `Θ` at one input, a moment jump) make some equation non-zero.
//!
//! Finally the seed's bodies 2/5 (`[Spring, Beam(After), Spring] → Beam(Before)`: `Y_O` from
//! the dominant spring, `Θ_O` from the beam), 9/16 (`[Beam(Before), Spring] → Beam(After)`) and
//! 11/18 (`[Beam(After), Beam(Before)] → Spring`: 2 GE rows `Y`, `Θ` and 1 SE row for `M`) are
//! checked block by block.

use mstmm_elements::state::{M, Q, SPRING_Q, THETA, Y};
use mstmm_elements::{Block, DummyBody, ElementError, Port, Side};
use nalgebra::{DMatrix, Vector4};

/// A random port configuration.
fn random_config(rng: &mut fastrand::Rng) -> (Port, Vec<Port>) {
    let output = match rng.usize(0..3) {
        0 => Port::Beam(Side::Before),
        1 => Port::Beam(Side::After),
        _ => Port::Spring,
    };
    let mut inputs = match output {
        Port::Beam(Side::Before) => vec![Port::Beam(Side::After)],
        Port::Beam(Side::After) => vec![Port::Beam(Side::Before)],
        Port::Spring => match rng.usize(0..4) {
            0 => vec![Port::Beam(Side::Before), Port::Beam(Side::After)],
            1 => vec![Port::Beam(Side::Before)],
            2 => vec![Port::Beam(Side::After)],
            _ => vec![],
        },
    };
    let springs = if inputs.is_empty() {
        rng.usize(1..=4)
    } else {
        rng.usize(0..=4)
    };
    inputs.extend((0..springs).map(|_| Port::Spring));
    rng.shuffle(&mut inputs);
    (output, inputs)
}

/// A random integer-valued number, so that sums of a few of them are exact.
fn int(rng: &mut fastrand::Rng) -> f64 {
    rng.i32(-1000..=1000) as f64
}

/// Compatible states of every port, padded to 4 entries (`[Y, q, 0, 0]` for springs), and the
/// number of physical degrees of freedom that were drawn.
struct Physical {
    inputs: Vec<Vector4<f64>>,
    output: Vector4<f64>,
    dof: usize,
}

fn physical_states(rng: &mut fastrand::Rng, output: Port, inputs: &[Port]) -> Physical {
    let ports: Vec<Port> = inputs.iter().copied().chain(std::iter::once(output)).collect();
    let has = |side| ports.contains(&Port::Beam(side));
    let (before, after) = (has(Side::Before), has(Side::After));
    let y = int(rng);
    let theta = int(rng);
    let mut dof = 1 + usize::from(before || after);
    // M is continuous; a free beam end (one side missing) carries none.
    let m = if before && after {
        dof += 1;
        int(rng)
    } else {
        0.0
    };
    // Forces the spring inputs exert on the body.
    let q_in: Vec<f64> = inputs
        .iter()
        .map(|p| if *p == Port::Spring { int(rng) } else { 0.0 })
        .collect();
    dof += inputs.iter().filter(|p| **p == Port::Spring).count();
    let sum_in: f64 = q_in.iter().sum();
    let (q_before, q_after, q_out) = match output {
        Port::Beam(Side::After) => {
            dof += 1;
            let qb = int(rng);
            (qb, qb + sum_in, 0.0)
        }
        Port::Beam(Side::Before) => {
            dof += 1;
            let qa = int(rng);
            (qa - sum_in, qa, 0.0)
        }
        Port::Spring => {
            let qb = if before { int(rng) } else { 0.0 };
            let qa = if after { int(rng) } else { 0.0 };
            dof += usize::from(before) + usize::from(after);
            // Q_after − Q_before = Σ q_in − q_O.
            (qb, qa, sum_in - (qa - qb))
        }
    };
    let state = |p: Port, q_spring: f64| match p {
        Port::Beam(Side::Before) => Vector4::new(y, theta, m, q_before),
        Port::Beam(Side::After) => Vector4::new(y, theta, m, q_after),
        Port::Spring => Vector4::new(y, q_spring, 0.0, 0.0),
    };
    Physical {
        inputs: inputs.iter().zip(&q_in).map(|(p, q)| state(*p, *q)).collect(),
        output: state(output, q_out),
        dof,
    }
}

/// `block · z`, with `z` padded to 4 entries.
fn apply(block: &Block, z: &Vector4<f64>) -> Vector4<f64> {
    block.data * z
}

/// The block is `rows × cols` with zeros outside.
#[track_caller]
fn assert_shape(block: &Block, rows: usize, cols: usize) {
    assert_eq!((block.rows, block.cols), (rows, cols), "block shape");
    for i in 0..4 {
        for j in 0..4 {
            if i >= rows || j >= cols {
                assert_eq!(block.get(i, j), 0.0, "entry ({i}, {j}) outside the block");
            }
        }
    }
}

/// All transfer, geometric and supplementary residuals, one per equation row.
fn residuals(body: &DummyBody, inputs: &[Vector4<f64>], output: &Vector4<f64>) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let dim_o = body.output().dim();
    let mut sum = Vector4::zeros();
    for (k, z) in inputs.iter().enumerate() {
        sum += apply(body.transfer_block(k), z);
    }
    let transfer: Vec<f64> = (0..dim_o).map(|i| sum[i] - output[i]).collect();
    let mut ge = Vec::new();
    for g in body.geometric_equations() {
        let r = -apply(&g.h_reference, &inputs[g.reference]) + apply(&g.h_input, &inputs[g.input]);
        ge.extend((0..g.entries.len()).map(|i| r[i]));
    }
    let mut se = Vec::new();
    for s in body.supplementary_equations() {
        let mut r = Vector4::zeros();
        for (k, sign, e) in &s.terms {
            r += apply(e, &inputs[*k]) * *sign;
        }
        se.push(r[0]);
    }
    (transfer, ge, se)
}

/// The equations as one matrix over the stacked port states `[Z_I1, …, Z_IL, Z_O]`.
fn equation_matrix(body: &DummyBody) -> DMatrix<f64> {
    let inputs = body.inputs();
    let mut offsets = vec![0];
    for p in inputs.iter().chain(std::iter::once(&body.output())) {
        offsets.push(offsets.last().unwrap() + p.dim());
    }
    let cols = *offsets.last().unwrap();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let place = |row: &mut Vec<f64>, k: usize, block: &Block, i: usize, sign: f64| {
        for j in 0..block.cols {
            row[offsets[k] + j] += sign * block.get(i, j);
        }
    };
    let dim_o = body.output().dim();
    for i in 0..dim_o {
        let mut row = vec![0.0; cols];
        for k in 0..inputs.len() {
            place(&mut row, k, body.transfer_block(k), i, 1.0);
        }
        row[offsets[inputs.len()] + i] -= 1.0;
        rows.push(row);
    }
    for g in body.geometric_equations() {
        for i in 0..g.entries.len() {
            let mut row = vec![0.0; cols];
            place(&mut row, g.reference, &g.h_reference, i, -1.0);
            place(&mut row, g.input, &g.h_input, i, 1.0);
            rows.push(row);
        }
    }
    for s in body.supplementary_equations() {
        let mut row = vec![0.0; cols];
        for (k, sign, e) in &s.terms {
            place(&mut row, *k, e, 0, *sign);
        }
        rows.push(row);
    }
    DMatrix::from_fn(rows.len(), cols, |i, j| rows[i][j])
}

#[test]
fn compatible_states_satisfy_every_equation_exactly() {
    let mut rng = fastrand::Rng::with_seed(0xb0d1_0001);
    let mut seen = std::collections::BTreeSet::new();
    for _ in 0..600 {
        let (output, inputs) = random_config(&mut rng);
        let body = DummyBody::new(output, inputs.clone()).expect("valid configuration");
        assert_eq!(body.output(), output);
        assert_eq!(body.inputs(), &inputs[..]);
        seen.insert((format!("{output:?}"), format!("{:?}", inputs[0])));

        for (k, p) in inputs.iter().enumerate() {
            assert_shape(body.transfer_block(k), output.dim(), p.dim());
        }
        let ge = body.geometric_equations();
        for g in &ge {
            assert!(g.reference < g.input, "the reference precedes the further input");
            assert_shape(&g.h_reference, g.entries.len(), inputs[g.reference].dim());
            assert_shape(&g.h_input, g.entries.len(), inputs[g.input].dim());
        }
        let se = body.supplementary_equations();
        for s in &se {
            for (k, _, e) in &s.terms {
                assert_shape(e, 1, inputs[*k].dim());
            }
        }

        // Row counts: one Y row per further input, one Θ row per further beam input, and the
        // moment balance when the output (a spring) cannot carry M.
        let beams_in = inputs.iter().filter(|p| matches!(p, Port::Beam(_))).count();
        let ge_rows: usize = ge.iter().map(|g| g.entries.len()).sum();
        assert_eq!(ge_rows, inputs.len() - 1 + beams_in.saturating_sub(1));
        assert_eq!(se.len(), usize::from(output == Port::Spring && beams_in > 0));

        for _ in 0..5 {
            let phys = physical_states(&mut rng, output, &inputs);
            let (transfer, ge_r, se_r) = residuals(&body, &phys.inputs, &phys.output);
            assert!(
                transfer.iter().all(|r| *r == 0.0),
                "Σ U Z − Z_O = {transfer:?} for {output:?} ← {inputs:?}"
            );
            assert!(
                ge_r.iter().all(|r| *r == 0.0),
                "GE residual {ge_r:?} for {output:?} ← {inputs:?}"
            );
            assert!(
                se_r.iter().all(|r| *r == 0.0),
                "SE residual {se_r:?} for {output:?} ← {inputs:?}"
            );

            // Complete: the equations leave exactly the physical degrees of freedom.
            let eqs = equation_matrix(&body);
            let rank = eqs.rank(1e-9);
            assert_eq!(
                eqs.ncols() - rank,
                phys.dof,
                "null space vs physical DOF for {output:?} ← {inputs:?}"
            );
        }
    }
    // Every output kind was met with every kind of dominant input it can have.
    assert_eq!(seen.len(), 2 * 2 + 3, "{seen:?}");
}

#[test]
fn incompatible_states_violate_some_equation() {
    let mut rng = fastrand::Rng::with_seed(0xb0d1_0002);
    let mut checked = [0usize; 3];
    for _ in 0..600 {
        let (output, inputs) = random_config(&mut rng);
        let body = DummyBody::new(output, inputs.clone()).unwrap();
        let phys = physical_states(&mut rng, output, &inputs);
        let any_nonzero = |v: &[f64]| v.iter().any(|r| *r != 0.0);

        // A different Y at one input.
        if inputs.len() > 1 {
            let r = rng.usize(0..inputs.len());
            let mut z = phys.inputs.clone();
            z[r][Y] += 1.0;
            let (_, ge, _) = residuals(&body, &z, &phys.output);
            assert!(
                any_nonzero(&ge),
                "Y of input {r} moved, GE {ge:?}: {output:?} ← {inputs:?}"
            );
            checked[0] += 1;
        }
        // A different Θ at the second beam input.
        let beams: Vec<usize> = (0..inputs.len())
            .filter(|&k| matches!(inputs[k], Port::Beam(_)))
            .collect();
        if beams.len() == 2 {
            let mut z = phys.inputs.clone();
            z[beams[1]][THETA] += 1.0;
            let (_, ge, _) = residuals(&body, &z, &phys.output);
            assert!(any_nonzero(&ge), "Θ moved, GE {ge:?}: {output:?} ← {inputs:?}");
            checked[1] += 1;
        }
        // A moment jump (or a moment at a free end) under a spring output.
        if output == Port::Spring && !beams.is_empty() {
            let mut z = phys.inputs.clone();
            z[beams[0]][M] += 1.0;
            let (_, _, se) = residuals(&body, &z, &phys.output);
            assert!(any_nonzero(&se), "M moved, SE {se:?}: {output:?} ← {inputs:?}");
            checked[2] += 1;
        }
    }
    assert!(checked.iter().all(|&n| n > 30), "{checked:?}");
}

/// A block from its rows.
fn block(rows: &[&[f64]]) -> Block {
    let mut b = Block::zeros(rows.len(), rows[0].len());
    for (i, row) in rows.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            b.data[(i, j)] = *v;
        }
    }
    b
}

#[test]
fn seed_body_2_three_inputs_spring_dominant() {
    // Bodies 2 and 5: I₁ spring (3 resp. 6), I₂ beam (4 resp. 7) on the after side, I₃ spring
    // (13 resp. 14), output the beam before (1 resp. 4).
    let body = DummyBody::new(
        Port::Beam(Side::Before),
        vec![Port::Spring, Port::Beam(Side::After), Port::Spring],
    )
    .unwrap();
    // Y_O from the dominant spring, Θ_O (and M_O) from the beam, Q_before = Q_after − q₁ − q₃.
    let u1 = block(&[&[1.0, 0.0], &[0.0, 0.0], &[0.0, 0.0], &[0.0, -1.0]]);
    let u2 = block(&[
        &[0.0, 0.0, 0.0, 0.0],
        &[0.0, 1.0, 0.0, 0.0],
        &[0.0, 0.0, 1.0, 0.0],
        &[0.0, 0.0, 0.0, 1.0],
    ]);
    let u3 = block(&[&[0.0, 0.0], &[0.0, 0.0], &[0.0, 0.0], &[0.0, -1.0]]);
    assert_eq!(body.transfer_block(0), &u1);
    assert_eq!(body.transfer_block(1), &u2);
    assert_eq!(body.transfer_block(2), &u3);
    assert_eq!(body.transfer_block(0).get(Y, Y), 1.0);
    assert_eq!(body.transfer_block(1).get(THETA, THETA), 1.0);
    assert_eq!(body.transfer_block(0).get(Q, SPRING_Q), -1.0);
    // Two GEs with one Y row each (the seed's Eqs. 8a and 8b): −H_{2,I1}Z + H_{2,I2}Z = 0 and
    // −H_{2,I1}Z + H_{2,I3}Z = 0.
    let ge = body.geometric_equations();
    assert_eq!(ge.len(), 2);
    assert_eq!((ge[0].reference, ge[0].input, ge[0].entries.clone()), (0, 1, vec!["Y"]));
    assert_eq!((ge[1].reference, ge[1].input, ge[1].entries.clone()), (0, 2, vec!["Y"]));
    assert_eq!(ge[0].h_reference, block(&[&[1.0, 0.0]]));
    assert_eq!(ge[0].h_input, block(&[&[1.0, 0.0, 0.0, 0.0]]));
    assert_eq!(ge[1].h_reference, block(&[&[1.0, 0.0]]));
    assert_eq!(ge[1].h_input, block(&[&[1.0, 0.0]]));
    assert!(body.supplementary_equations().is_empty());
}

#[test]
fn seed_body_9_beam_and_spring_to_beam() {
    // Bodies 9 and 16: I₁ beam before (8 resp. 15), I₂ the spring side of the cut (Z_{9,0})
    // resp. spring 13, output the beam after (10 resp. 17).
    let body = DummyBody::new(Port::Beam(Side::After), vec![Port::Beam(Side::Before), Port::Spring]).unwrap();
    let identity = block(&[
        &[1.0, 0.0, 0.0, 0.0],
        &[0.0, 1.0, 0.0, 0.0],
        &[0.0, 0.0, 1.0, 0.0],
        &[0.0, 0.0, 0.0, 1.0],
    ]);
    assert_eq!(body.transfer_block(0), &identity);
    // Q_after = Q_before + q.
    assert_eq!(
        body.transfer_block(1),
        &block(&[&[0.0, 0.0], &[0.0, 0.0], &[0.0, 0.0], &[0.0, 1.0]])
    );
    let ge = body.geometric_equations();
    assert_eq!(ge.len(), 1);
    assert_eq!((ge[0].reference, ge[0].input, ge[0].entries.clone()), (0, 1, vec!["Y"]));
    assert_eq!(ge[0].h_reference, block(&[&[1.0, 0.0, 0.0, 0.0]]));
    assert_eq!(ge[0].h_input, block(&[&[1.0, 0.0]]));
    assert!(body.supplementary_equations().is_empty());
}

#[test]
fn seed_body_11_two_beams_to_spring() {
    // Bodies 11 and 18: I₁ beam after (12 resp. 19), I₂ beam before (10 resp. 17), output the
    // spring 6 resp. 14.
    let body = DummyBody::new(Port::Spring, vec![Port::Beam(Side::After), Port::Beam(Side::Before)]).unwrap();
    // Y from I₁; q_O = Q_before − Q_after.
    assert_eq!(
        body.transfer_block(0),
        &block(&[&[1.0, 0.0, 0.0, 0.0], &[0.0, 0.0, 0.0, -1.0]])
    );
    assert_eq!(
        body.transfer_block(1),
        &block(&[&[0.0, 0.0, 0.0, 0.0], &[0.0, 0.0, 0.0, 1.0]])
    );
    // Two GE rows (Y, Θ) between the beams ...
    let ge = body.geometric_equations();
    assert_eq!(ge.len(), 1);
    assert_eq!(
        (ge[0].reference, ge[0].input, ge[0].entries.clone()),
        (0, 1, vec!["Y", "Θ"])
    );
    let h = block(&[&[1.0, 0.0, 0.0, 0.0], &[0.0, 1.0, 0.0, 0.0]]);
    assert_eq!(ge[0].h_reference, h);
    assert_eq!(ge[0].h_input, h);
    // ... and one SE row, the moment balance −E_{11,I1}Z_{I1} + E_{11,I2}Z_{I2} = 0.
    let se = body.supplementary_equations();
    assert_eq!(se.len(), 1);
    assert_eq!(se[0].entry, "M");
    let e = block(&[&[0.0, 0.0, 1.0, 0.0]]);
    assert_eq!(se[0].terms, vec![(0, -1.0, e), (1, 1.0, e)]);
}

/// Spring ports at arms (a rigid body's points, `docs/theory.md` §4.1): with every arm zero
/// `with_arms` is `new` exactly; with arms, the states of a rigid body mounted at the beam point
/// (spring ends moving by `Y + a·Θ`, the spring forces `f` on the body giving
/// `Q_after − Q_before = Σ f`, `M_after − M_before = −Σ a·f`, a missing beam side at
/// `M = Q = 0`) satisfy every equation exactly (small integers: exact arithmetic), and the
/// equations leave exactly those states.
#[test]
fn spring_ports_at_arms_hold_the_rigid_body_states_exactly() {
    let mut rng = fastrand::Rng::with_seed(0xb0d1_00a1);
    let mut refused = 0;
    let mut checked = 0;
    for _ in 0..600 {
        let (output, inputs) = random_config(&mut rng);
        let plain = DummyBody::new(output, inputs.clone()).unwrap();
        let zero = DummyBody::with_arms(output, 0.0, inputs.clone(), vec![0.0; inputs.len()]).unwrap();
        assert_eq!(plain, zero, "zero arms are the plain body");
        if !inputs.iter().chain([&output]).any(|p| matches!(p, Port::Beam(_))) {
            // A junction of springs only: no beam, no rotation for an arm to act on.
            continue;
        }
        let arm = |rng: &mut fastrand::Rng, p: &Port| {
            if *p == Port::Spring {
                rng.i32(-3..=3) as f64
            } else {
                0.0
            }
        };
        let out_arm = arm(&mut rng, &output);
        let arms: Vec<f64> = inputs.iter().map(|p| arm(&mut rng, p)).collect();
        let body = match DummyBody::with_arms(output, out_arm, inputs.clone(), arms.clone()) {
            Ok(b) => b,
            Err(ElementError::ArmWithoutRotation { .. }) => {
                // Only a spring dominant input with a further spring at another arm.
                assert_eq!(inputs[0], Port::Spring);
                refused += 1;
                continue;
            }
            Err(e) => panic!("{e}: {output:?} ← {inputs:?}"),
        };
        let ports: Vec<(Port, f64)> = inputs
            .iter()
            .copied()
            .zip(arms.iter().copied())
            .chain([(output, out_arm)])
            .collect();
        let has = |side: Side| ports.iter().any(|(p, _)| *p == Port::Beam(side));
        let n_springs = ports.iter().filter(|(p, _)| *p == Port::Spring).count();
        let dof = 2 + n_springs + if has(Side::Before) && has(Side::After) { 2 } else { 0 };
        for _ in 0..5 {
            let int = |rng: &mut fastrand::Rng| rng.i32(-9..=9) as f64;
            let (y, theta) = (int(&mut rng), int(&mut rng));
            // The forces on the body at each spring port (the output's is −q_O).
            let forces: Vec<f64> = ports.iter().map(|_| int(&mut rng)).collect();
            let sum_f: f64 = forces
                .iter()
                .zip(&ports)
                .filter(|(_, (p, _))| *p == Port::Spring)
                .map(|(f, _)| f)
                .sum();
            let sum_af: f64 = forces
                .iter()
                .zip(&ports)
                .filter(|(_, (p, _))| *p == Port::Spring)
                .map(|(f, (_, a))| f * a)
                .sum();
            let (mut mb, mut qb) = (int(&mut rng), int(&mut rng));
            if !has(Side::After) {
                // M_after = Q_after = 0.
                (mb, qb) = (sum_af, -sum_f);
            } else if !has(Side::Before) {
                (mb, qb) = (0.0, 0.0);
            }
            let (ma, qa) = (mb - sum_af, qb + sum_f);
            let state = |k: usize| -> Vector4<f64> {
                let (p, a) = ports[k];
                match p {
                    Port::Beam(Side::Before) => Vector4::new(y, theta, mb, qb),
                    Port::Beam(Side::After) => Vector4::new(y, theta, ma, qa),
                    // An input spring's state carries its force on the body, the output's the
                    // opposite of it.
                    Port::Spring if k < inputs.len() => Vector4::new(y + a * theta, forces[k], 0.0, 0.0),
                    Port::Spring => Vector4::new(y + a * theta, -forces[k], 0.0, 0.0),
                }
            };
            let zi: Vec<Vector4<f64>> = (0..inputs.len()).map(state).collect();
            let zo = state(inputs.len());
            let (t, g, s) = residuals(&body, &zi, &zo);
            assert!(
                t.iter().chain(&g).chain(&s).all(|r| *r == 0.0),
                "{output:?} at {out_arm} ← {inputs:?} at {arms:?}: T {t:?}, G {g:?}, S {s:?}"
            );
            let eqs = equation_matrix(&body);
            assert_eq!(eqs.ncols() - eqs.rank(1e-9), dof, "{output:?} ← {inputs:?} at {arms:?}");
            checked += 1;
        }
    }
    println!("{checked} states checked, {refused} bodies refused (spring dominant, springs at two arms)");
    assert!(checked > 1500, "{checked}");
}
