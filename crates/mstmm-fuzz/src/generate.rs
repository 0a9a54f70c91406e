//! Seeded generators of structurally valid models: every number is in range (positive
//! lengths, `EI` and stiffnesses, non-negative masses, attachments on their beams, distinct
//! spring ends, unique names, thrust only on beams with mass), but the values span many
//! decades, and loads run past buckling and flutter, so that a solver may legitimately refuse.

pub use mstmm_testkit::models::condition;
use mstmm_testkit::models::{model_of, random_root};
use mstmm_testkit::random::log_uniform;
use mstmm_topology::model::{Attachment, BeamSpec, MassSpec, RotationalSpringSpec, SegmentSpec, SpringSpec};
use mstmm_topology::{
    Analysis, AnalysisOptions, BeamEnd, ComponentKind, CutRef, EndRef, InputOrder, Model, SpringEnd, ValidModel,
};
use std::f64::consts::PI;

/// A random structurally valid model: 1 to 4 beams of 1 to 6 segments (lengths over five
/// decades within a beam, `EI` over 12 decades between beams, sometimes a massless segment),
/// axial forces and thrust up to past the Euler load, 0 to 6 springs between beams (stiffness
/// `10⁻⁶` to `10¹²` times `EI/L³`, attached at beam ends, segment boundaries, points used
/// before or anywhere), ground springs, masses with rotary inertia, rotational springs, and
/// sometimes a root override in the file.
pub fn structurally_valid(rng: &mut fastrand::Rng) -> Model {
    let n_beams = rng.usize(1..=4);
    let mut beams = Vec::new();
    let mut scales = Vec::new();
    for b in 0..n_beams {
        let l0 = log_uniform(rng, 0.1, 100.0);
        let ei0 = log_uniform(rng, 1e-2, 1e10);
        let m0 = log_uniform(rng, 1e-2, 1e4);
        let n_seg = rng.usize(1..=6);
        let thrust_mode = rng.usize(0..5);
        let mut segments = Vec::new();
        for _ in 0..n_seg {
            let length = if rng.usize(0..8) == 0 {
                l0 * log_uniform(rng, 1e-3, 1.0)
            } else {
                l0 * (0.2 + 0.8 * rng.f64())
            };
            let massless = thrust_mode != 4 && rng.usize(0..20) == 0;
            segments.push(SegmentSpec {
                length,
                ei: ei0 * log_uniform(rng, 0.1, 10.0),
                mass_per_length: if massless {
                    0.0
                } else {
                    m0 * log_uniform(rng, 0.1, 10.0)
                },
                axial_force: None,
                shear_stiffness: None,
                rotary_inertia: None,
            });
        }
        let length: f64 = segments.iter().map(|s| s.length).sum();
        let ei_min = segments.iter().map(|s| s.ei).fold(f64::INFINITY, f64::min);
        let euler = PI * PI * ei_min / (length * length);
        let mut thrust = None;
        match thrust_mode {
            0 | 1 => {}
            2 => {
                let s = euler * (3.0 * rng.f64() - 1.5);
                segments.iter_mut().for_each(|seg| seg.axial_force = Some(s));
            }
            3 => segments
                .iter_mut()
                .for_each(|seg| seg.axial_force = Some(euler * (3.0 * rng.f64() - 1.5))),
            _ => thrust = Some(euler * (3.0 * rng.f64() - 1.0)),
        }
        scales.push((length, ei0, segments.iter().map(|s| s.length).collect::<Vec<_>>()));
        beams.push(BeamSpec {
            name: format!("b{b}"),
            start: condition(rng),
            end: condition(rng),
            segments,
            thrust,
            axial_model: None,
        });
    }
    let mut used: Vec<(usize, f64)> = Vec::new();
    let mut point = |rng: &mut fastrand::Rng| -> (usize, f64) {
        if !used.is_empty() && rng.usize(0..4) == 0 {
            return used[rng.usize(0..used.len())];
        }
        let b = rng.usize(0..n_beams);
        let (len, _, segs) = &scales[b];
        let x = match rng.usize(0..8) {
            0 => 0.0,
            1 => *len,
            2 => segs[..rng.usize(0..segs.len())].iter().sum(),
            _ => len * rng.f64(),
        };
        used.push((b, x));
        (b, x)
    };
    let attach = |(b, x): (usize, f64)| Attachment {
        beam: format!("b{b}"),
        x,
    };
    let mut springs = Vec::new();
    for i in 0..rng.usize(0..=6) {
        let (pa, pb) = (point(rng), point(rng));
        if pa.0 == pb.0 && (pa.1 - pb.1).abs() <= 1e-6 * scales[pa.0].0 {
            continue;
        }
        let (l, ei, _) = &scales[pa.0];
        springs.push(SpringSpec {
            loss_factor: None,
            name: if rng.bool() { Some(format!("k{i}")) } else { None },
            stiffness: log_uniform(rng, 1e-6, 1e12) * ei / l.powi(3),
            a: attach(pa).into(),
            b: Some(attach(pb).into()),
        });
    }
    for i in 0..rng.usize(0..=3) {
        let p = point(rng);
        let (l, ei, _) = &scales[p.0];
        springs.push(SpringSpec {
            loss_factor: None,
            name: Some(format!("g{i}")),
            stiffness: log_uniform(rng, 1e-6, 1e12) * ei / l.powi(3),
            a: attach(p).into(),
            b: None,
        });
    }
    let mut masses = Vec::new();
    for i in 0..rng.usize(0..=3) {
        let (b, x) = point(rng);
        let beam_mass: f64 = beams[b].segments.iter().map(|s| s.length * s.mass_per_length).sum();
        let mass = log_uniform(rng, 1e-4, 1e2) * beam_mass.max(1e-3);
        masses.push(MassSpec {
            name: if rng.bool() { Some(format!("m{i}")) } else { None },
            beam: format!("b{b}"),
            x,
            mass,
            rotary_inertia: if rng.bool() {
                mass * scales[b].0.powi(2) * log_uniform(rng, 1e-4, 1.0)
            } else {
                0.0
            },
        });
    }
    let mut rotational_springs = Vec::new();
    for i in 0..rng.usize(0..=2) {
        let (b, x) = point(rng);
        let (l, ei, _) = &scales[b];
        rotational_springs.push(RotationalSpringSpec {
            name: if rng.bool() { Some(format!("r{i}")) } else { None },
            beam: format!("b{b}"),
            x,
            stiffness: log_uniform(rng, 1e-6, 1e12) * ei / l,
        });
    }
    let analysis = (rng.usize(0..8) == 0).then(|| random_root(rng, n_beams));
    model_of("generated", beams, springs, masses, rotational_springs, analysis)
}

/// Other analysis options for an analysed model, each valid by construction: a random root,
/// the default cuts with random ends flipped (the same loops opened at the other end of
/// their spring), and a random permutation of one body's inputs (possibly making a spring
/// the dominant input).
pub fn perturbed_options(rng: &mut fastrand::Rng, analysis: &Analysis) -> AnalysisOptions {
    let model = &analysis.model;
    let mut options = AnalysisOptions::default();
    if rng.bool() {
        options.root = Some(EndRef {
            beam: model.beams[rng.usize(0..model.beams.len())].name.clone(),
            end: if rng.bool() { BeamEnd::Start } else { BeamEnd::End },
        });
    }
    let cuts: Vec<CutRef> = analysis
        .parts
        .iter()
        .flat_map(|p| p.cuts.iter())
        .map(|c| CutRef {
            spring: model.springs[c.spring].name.clone(),
            end: match (c.end, rng.bool()) {
                (SpringEnd::A, true) => SpringEnd::B,
                (SpringEnd::B, true) => SpringEnd::A,
                (e, false) => e,
            },
        })
        .collect();
    if !cuts.is_empty() && rng.bool() {
        options.cuts = Some(cuts);
    }
    let bodies: Vec<(usize, f64, Vec<mstmm_topology::PortRef>)> = analysis
        .parts
        .iter()
        .flat_map(|p| p.components.iter())
        .filter_map(|c| match &c.kind {
            ComponentKind::Body {
                beam, x, input_ports, ..
            } => Some((*beam, *x, input_ports.clone())),
            _ => None,
        })
        .collect();
    if !bodies.is_empty() && rng.bool() && options.root.is_none() && options.cuts.is_none() {
        let (beam, x, mut order) = bodies[rng.usize(0..bodies.len())].clone();
        rng.shuffle(&mut order);
        options.input_orders.push(InputOrder {
            beam: model.beams[beam].name.clone(),
            x,
            order,
        });
    }
    options
}

/// A search limit from the model's own scales: 10⁴ × the largest `22.4·√(EI/(m̄L⁴))` over
/// its beams (mean `m̄`).
pub fn search_limit(m: &ValidModel) -> f64 {
    let mut scale = 1.0_f64;
    for b in &m.beams {
        let mass: f64 = b.segments.iter().map(|s| s.mass_per_length() * s.length()).sum();
        let ei = b.segments.iter().map(|s| s.ei()).fold(0.0, f64::max);
        if mass > 0.0 {
            scale = scale.max(22.4 * (ei / (mass / b.length * b.length.powi(4))).sqrt());
        }
    }
    1e4 * scale
}
