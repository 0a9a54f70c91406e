//! The seed's numbering of the booster (its Fig. 6): components 1–19, root `Z_{1,0}`, cuts
//! between body 9 and spring 3 and between body 2 and spring 13, and the seed's input orders.

use crate::analysis::{AnalysisOptions, ComponentKey, InputOrder, Numbering, PortRef};
use crate::error::TopologyError;
use crate::model::{BeamEnd, CutRef, EndRef, SpringEnd, ValidModel, POSITION_TOLERANCE};
use std::collections::HashMap;

fn fail(reason: impl Into<String>) -> TopologyError {
    TopologyError::NotSeedBooster { reason: reason.into() }
}

/// Options that reproduce the seed's numbering of a core (first beam) with two boosters
/// (second beam: booster A, third: booster B), each joined to the core by two springs at core
/// positions `x₁ < x₂`:
///
/// | seed | component | seed | component |
/// |---|---|---|---|
/// | 1, 4, 7 | core rear, middle, front piece | 2, 5 | core bodies at x₁, x₂ |
/// | 3, 6 | springs core x₁–A, core x₂–A | 13, 14 | springs core x₁–B, core x₂–B |
/// | 8, 10, 12 | A rear, middle, front piece | 9, 11 | A bodies at x₁, x₂ |
/// | 15, 17, 19 | B rear, middle, front piece | 16, 18 | B bodies at x₁, x₂ |
///
/// Root `Z_{1,0}` (core rear end); cuts between body 9 and spring 3 and between body 2 and
/// spring 13; input orders: body 2 [spring 3, beam 4, cut `Z_{2,0}`], body 5 [spring 6,
/// beam 7, spring 14], body 9 [beam 8, cut `Z_{9,0}`], body 11 [beam 12, beam 10], body 16
/// [beam 15, spring 13], body 18 [beam 19, beam 17].
///
/// # Errors
/// [`TopologyError::NotSeedBooster`] if the model does not have this structure.
pub fn seed_booster_options(model: &ValidModel) -> Result<AnalysisOptions, TopologyError> {
    if model.beams.len() != 3 {
        return Err(fail(format!(
            "needs 3 beams (core, booster A, booster B), found {}",
            model.beams.len()
        )));
    }
    if model.springs.len() != 4 || !model.points.is_empty() {
        return Err(fail("needs exactly 4 springs between beams and no point elements"));
    }
    // For each booster: its two springs as (spring index, core end, core x, booster x).
    let mut per_booster: [Vec<(usize, SpringEnd, f64, f64)>; 2] = [Vec::new(), Vec::new()];
    for (i, s) in model.springs.iter().enumerate() {
        let (core_end, core, other) = if s.a.beam == 0 {
            (SpringEnd::A, s.a, s.b)
        } else if s.b.beam == 0 {
            (SpringEnd::B, s.b, s.a)
        } else {
            return Err(fail(format!(
                "spring `{}` does not attach to the core (first beam)",
                s.name
            )));
        };
        if other.beam == 0 {
            return Err(fail(format!("spring `{}` joins the core to itself", s.name)));
        }
        per_booster[other.beam - 1].push((i, core_end, core.x, other.x));
    }
    let tol = POSITION_TOLERANCE * model.beams[0].length;
    let mut xs = Vec::new();
    for (k, list) in per_booster.iter_mut().enumerate() {
        if list.len() != 2 {
            return Err(fail(format!("booster `{}` needs two springs", model.beams[k + 1].name)));
        }
        list.sort_by(|a, b| a.2.total_cmp(&b.2));
        let len = model.beams[k + 1].length;
        let inner = |x: f64| x > POSITION_TOLERANCE * len && x < len * (1.0 - POSITION_TOLERANCE);
        if !(list[0].3 < list[1].3 && inner(list[0].3) && inner(list[1].3)) {
            return Err(fail(format!(
                "booster `{}`: the springs must attach at two distinct inner points, rear one to core x₁",
                model.beams[k + 1].name
            )));
        }
        xs.push((list[0].2, list[1].2));
    }
    let (x1, x2) = xs[0];
    let core_len = model.beams[0].length;
    if (xs[1].0 - x1).abs() > tol || (xs[1].1 - x2).abs() > tol || x2 - x1 <= tol || x1 <= tol || x2 >= core_len - tol {
        return Err(fail(
            "both boosters must attach to the core at the same two inner points x₁ < x₂",
        ));
    }
    let [a, b] = &per_booster;
    let name = |i: usize| model.springs[i].name.clone();
    let other_end = |e: SpringEnd| if e == SpringEnd::A { SpringEnd::B } else { SpringEnd::A };
    let mut labels = HashMap::new();
    for (k, n) in [(0, 1), (1, 4), (2, 7)] {
        labels.insert(ComponentKey::Piece { beam: 0, index: k }, n.to_string());
    }
    for (k, n) in [(0, 2), (1, 5)] {
        labels.insert(ComponentKey::Body { beam: 0, index: k }, n.to_string());
    }
    for (beam, pieces, bodies) in [(1, [8, 10, 12], [9, 11]), (2, [15, 17, 19], [16, 18])] {
        for (k, n) in pieces.into_iter().enumerate() {
            labels.insert(ComponentKey::Piece { beam, index: k }, n.to_string());
        }
        for (k, n) in bodies.into_iter().enumerate() {
            labels.insert(ComponentKey::Body { beam, index: k }, n.to_string());
        }
    }
    for (s, n) in [(a[0].0, 3), (a[1].0, 6), (b[0].0, 13), (b[1].0, 14)] {
        labels.insert(ComponentKey::Spring(s), n.to_string());
    }
    let order = |beam: usize, x: f64, order: Vec<PortRef>| InputOrder {
        beam: model.beams[beam].name.clone(),
        x,
        order,
    };
    let spring = |i: usize| PortRef::Spring(name(i));
    Ok(AnalysisOptions {
        root: Some(EndRef {
            beam: model.beams[0].name.clone(),
            end: BeamEnd::Start,
        }),
        cuts: Some(vec![
            CutRef {
                spring: name(a[0].0),
                end: other_end(a[0].1),
            },
            CutRef {
                spring: name(b[0].0),
                end: b[0].1,
            },
        ]),
        input_orders: vec![
            order(0, x1, vec![spring(a[0].0), PortRef::After, spring(b[0].0)]),
            order(0, x2, vec![spring(a[1].0), PortRef::After, spring(b[1].0)]),
            order(1, a[0].3, vec![PortRef::Before, spring(a[0].0)]),
            order(1, a[1].3, vec![PortRef::After, PortRef::Before]),
            order(2, b[0].3, vec![PortRef::Before, spring(b[0].0)]),
            order(2, b[1].3, vec![PortRef::After, PortRef::Before]),
        ],
        numbering: Numbering::Labels(labels),
    })
}
