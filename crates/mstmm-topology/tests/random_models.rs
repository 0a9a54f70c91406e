//! Seeded random models (fastrand): beams with random segments and end conditions, springs
//! between random points (also on the same beam, at beam ends and at shared points), ground
//! springs and lumped masses. Checks, against counts made here independently of the analyser:
//! the parts (union-find over beams), the loops `springs − (beams − parts)` (= `E − V + parts`
//! of the component graph), one cut per loop, and that every part has as many equations
//! (4 root rows + the bodies' geometric and supplementary rows) as unknowns. Also checks the
//! tree invariants, and that other roots and other valid cuts give the same counts.

mod common;

use common::{check_tree, equations};
use mstmm_topology::{analyse, AnalysisOptions, BeamEnd, CutRef, EndRef, Model, SpringEnd};
use serde_json::{json, Value};

struct Random {
    json: Value,
    beams: usize,
    /// `(beam a, beam b)` of every spring between beams.
    springs: Vec<(usize, usize)>,
}

fn random_model(rng: &mut fastrand::Rng) -> Random {
    let n_beams = rng.usize(1..=5);
    let conditions = ["free", "pinned", "clamped", "sliding"];
    let mut lengths = Vec::new();
    let mut beams = Vec::new();
    for b in 0..n_beams {
        let n_seg = rng.usize(1..=3);
        let segs: Vec<Value> = (0..n_seg)
            .map(|_| {
                json!({"length": 0.5 + 2.0 * rng.f64(), "EI": 1.0e3 * (1.0 + rng.f64()),
                       "mass_per_length": 1.0 + rng.f64()})
            })
            .collect();
        let len: f64 = segs.iter().map(|s| s["length"].as_f64().unwrap()).sum();
        lengths.push(len);
        let mut beam = json!({"name": format!("b{b}"), "start": conditions[rng.usize(0..4)],
                              "end": conditions[rng.usize(0..4)], "segments": segs});
        if rng.bool() {
            beam["thrust"] = json!(100.0 * rng.f64());
        }
        beams.push(beam);
    }
    // Attachment points: mostly fresh, sometimes a beam end or a point used before.
    let mut used: Vec<(usize, f64)> = Vec::new();
    let mut point = |rng: &mut fastrand::Rng| -> (usize, f64) {
        if !used.is_empty() && rng.u8(0..4) == 0 {
            return used[rng.usize(0..used.len())];
        }
        let b = rng.usize(0..n_beams);
        let x = match rng.u8(0..8) {
            0 => 0.0,
            1 => lengths[b],
            _ => lengths[b] * rng.f64(),
        };
        used.push((b, x));
        (b, x)
    };
    let mut springs = Vec::new();
    let mut spring_json = Vec::new();
    for s in 0..rng.usize(0..=8) {
        let (ba, xa) = point(rng);
        let (bb, xb) = loop {
            let (bb, xb) = point(rng);
            if bb != ba || (xa - xb).abs() > 1e-3 * lengths[ba] {
                break (bb, xb);
            }
        };
        springs.push((ba, bb));
        spring_json.push(json!({"name": format!("k{s}"), "stiffness": 1.0 + rng.f64(),
                                "a": {"beam": format!("b{ba}"), "x": xa},
                                "b": {"beam": format!("b{bb}"), "x": xb}}));
    }
    for g in 0..rng.usize(0..=2) {
        let (b, x) = point(rng);
        spring_json.push(json!({"name": format!("g{g}"), "stiffness": 1.0 + rng.f64(),
                                "a": {"beam": format!("b{b}"), "x": x}}));
    }
    let masses: Vec<Value> = (0..rng.usize(0..=2))
        .map(|_| {
            let (b, x) = point(rng);
            json!({"beam": format!("b{b}"), "x": x, "mass": rng.f64()})
        })
        .collect();
    Random {
        json: json!({"name": "random", "beams": beams, "springs": spring_json, "masses": masses}),
        beams: n_beams,
        springs,
    }
}

/// Parts of the beam graph by a plain union-find (independent of the analyser's).
fn beam_parts(n: usize, springs: &[(usize, usize)]) -> Vec<usize> {
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], i: usize) -> usize {
        let mut r = i;
        while p[r] != r {
            r = p[r];
        }
        p[i] = r;
        r
    }
    for &(a, b) in springs {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        parent[ra] = rb;
    }
    (0..n).map(|i| find(&mut parent, i)).collect()
}

#[test]
fn loops_cuts_and_equation_counts_on_random_models() {
    let mut rng = fastrand::Rng::with_seed(0x5eed_b007);
    let mut total_loops = 0;
    let mut multi_part = 0;
    for case in 0..300 {
        let r = random_model(&mut rng);
        let text = r.json.to_string();
        let model = Model::from_json(&text).unwrap_or_else(|e| panic!("case {case}: {e}\n{text}"));
        let a = analyse(model.clone(), &AnalysisOptions::default()).unwrap_or_else(|e| panic!("case {case}: {e}"));
        check_tree(&a);

        let reps = beam_parts(r.beams, &r.springs);
        let mut distinct = reps.clone();
        distinct.sort_unstable();
        distinct.dedup();
        let parts = distinct.len();
        assert_eq!(a.parts.len(), parts, "case {case}: parts");
        let loops = r.springs.len() + parts - r.beams;
        assert_eq!(a.loops(), loops, "case {case}: loops = springs − (beams − parts)");
        for p in &a.parts {
            let rep = reps[p.beams[0]];
            let beams: Vec<usize> = (0..r.beams).filter(|&b| reps[b] == rep).collect();
            assert_eq!(p.beams, beams, "case {case}: beams of a part");
            let springs = r.springs.iter().filter(|s| reps[s.0] == rep).count();
            assert_eq!(p.loops, springs + 1 - beams.len(), "case {case}: loops of a part");
            assert_eq!(p.cuts.len(), p.loops);
            assert_eq!(equations(p), p.unknowns(), "case {case}: square reduced matrix");
            // Beam ends: 2 unknowns each (every condition fixes two entries); cuts: 2 each.
            assert_eq!(p.unknowns(), 4 * beams.len() + 2 * p.cuts.len());
        }
        total_loops += a.loops();
        multi_part += usize::from(parts > 1);

        // Another root (a random beam end) gives the same counts.
        let b = rng.usize(0..r.beams);
        let end = if rng.bool() { BeamEnd::Start } else { BeamEnd::End };
        let rooted = AnalysisOptions {
            root: Some(EndRef {
                beam: format!("b{b}"),
                end,
            }),
            ..Default::default()
        };
        let ar = analyse(model.clone(), &rooted).unwrap_or_else(|e| panic!("case {case}, root b{b}: {e}"));
        check_tree(&ar);
        assert_eq!(
            (ar.loops(), ar.boundaries(), ar.unknowns()),
            (a.loops(), a.boundaries(), a.unknowns())
        );
        let part = ar.parts.iter().find(|p| p.beams.contains(&b)).unwrap();
        assert!(
            matches!(part.root().kind, mstmm_topology::BoundaryKind::BeamEnd { beam, end: e, .. } if beam == b && e == end)
        );

        // Cutting the same springs at their other end is just as valid.
        let other: Vec<CutRef> = a
            .parts
            .iter()
            .flat_map(|p| &p.cuts)
            .map(|c| CutRef {
                spring: a.model.springs[c.spring].name.clone(),
                end: if c.end == SpringEnd::A {
                    SpringEnd::B
                } else {
                    SpringEnd::A
                },
            })
            .collect();
        let flipped = AnalysisOptions {
            cuts: Some(other),
            ..Default::default()
        };
        let af = analyse(model, &flipped).unwrap_or_else(|e| panic!("case {case}, flipped cuts: {e}"));
        check_tree(&af);
        assert_eq!(
            (af.loops(), af.boundaries(), af.unknowns()),
            (a.loops(), a.boundaries(), a.unknowns())
        );
    }
    // The sample exercises loops and several parts.
    assert!(total_loops > 100, "{total_loops}");
    assert!(multi_part > 50, "{multi_part}");
}
