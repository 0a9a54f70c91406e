//! Random models for the tests that compare MSTMM with a reference: one generator, as a
//! seeded plain function ([`random_model`]) for tests that need fixed seeds, and as a proptest
//! strategy ([`model_strategy`]) whose failing models shrink (fewer beams, segments, springs;
//! values towards the lower ends of their ranges).
//!
//! The models: 1–3 beams of 1–4 segments (length 0.5–3 m, `EI` 10³–10⁵ N·m², `m̄` 1–21 kg/m),
//! any end conditions, axial loads well below buckling and flutter
//! (`|S| ≤ 0.3·π²·EI_min/L²`, [`Loads`]), 0–4 springs between beam points (also on one beam;
//! points at the ends, or anywhere), 0–2 ground springs, 0–2 lumped masses with or without
//! rotary inertia, 0–1 rotational ground springs ([`Options::rotational_springs`]) and
//! stations ([`Options::stations`]).

use std::f64::consts::PI;

use mstmm_topology::model::{
    AnalysisSpec, Attachment, BeamSpec, MassSpec, Model, RotationalSpringSpec, SegmentSpec, SpringSpec, StationSpec,
};
use mstmm_topology::{BeamEnd, BoundaryCondition, EndRef};
use proptest::prelude::*;

/// The axial loads a beam may carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Loads {
    /// None, a uniform `S ∈ [−S_max, S_max]` on every segment, or a thrust `T ∈ [0, S_max]`
    /// (one third each).
    NoneUniformOrThrust,
    /// None or a uniform `S ∈ [−S_max, S_max]` on every segment (one half each).
    NoneOrUniform,
}

/// What the generated models hold besides beams, springs and masses.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The axial loads.
    pub loads: Loads,
    /// Whether the models have 0–1 rotational ground springs.
    pub rotational_springs: bool,
    /// How many stations (named output points) each model has.
    pub stations: usize,
    /// The model's `axial_model`.
    pub axial_model: String,
}

impl Options {
    /// Loads of every kind, rotational springs, no station, under `axial_model`.
    pub fn oracle(axial_model: &str) -> Self {
        Options {
            loads: Loads::NoneUniformOrThrust,
            rotational_springs: true,
            stations: 0,
            axial_model: axial_model.into(),
        }
    }

    /// The dead model with no load or a uniform one (self-adjoint), two stations, no
    /// rotational spring: what the modal quantities are checked on.
    pub fn modal() -> Self {
        Options {
            loads: Loads::NoneOrUniform,
            rotational_springs: false,
            stations: 2,
            axial_model: "dead".into(),
        }
    }
}

const BCS: [BoundaryCondition; 4] = [
    BoundaryCondition::Free,
    BoundaryCondition::Pinned,
    BoundaryCondition::Clamped,
    BoundaryCondition::Sliding,
];

/// One of the four end conditions, uniformly.
pub fn condition(rng: &mut fastrand::Rng) -> BoundaryCondition {
    BCS[rng.usize(0..4)]
}

/// The text of the booster model, `examples/models/triple_beam_booster.json`.
pub const BOOSTER_JSON: &str = include_str!("../../../examples/models/triple_beam_booster.json");

/// A point on beam `b` of length `len`: kind 0 the start, 1 the end, else `len·frac`.
fn attachment(b: usize, len: f64, kind: usize, frac: f64) -> Attachment {
    Attachment {
        beam: format!("beam{b}"),
        x: match kind {
            0 => 0.0,
            1 => len,
            _ => len * frac,
        },
    }
}

/// The beam's largest axial load magnitude `S_max = 0.3·π²·EI_min/L²`.
fn s_max(segments: &[SegmentSpec]) -> f64 {
    let length: f64 = segments.iter().map(|s| s.length).sum();
    let ei_min = segments.iter().map(|s| s.ei).fold(f64::INFINITY, f64::min);
    0.3 * PI.powi(2) * ei_min / (length * length)
}

fn assemble(
    options: &Options,
    beams: Vec<BeamSpec>,
    springs: Vec<SpringSpec>,
    masses: Vec<MassSpec>,
    rotational_springs: Vec<RotationalSpringSpec>,
    stations: Vec<StationSpec>,
) -> Model {
    Model {
        axial_model: Some(options.axial_model.clone()),
        stations,
        ..model_of("random", beams, springs, masses, rotational_springs, None)
    }
}

/// A model named `name` of these items, with the analysis options of the file; no axial model
/// and no stations given.
pub fn model_of(
    name: &str,
    beams: Vec<BeamSpec>,
    springs: Vec<SpringSpec>,
    masses: Vec<MassSpec>,
    rotational_springs: Vec<RotationalSpringSpec>,
    analysis: Option<AnalysisSpec>,
) -> Model {
    Model {
        dampers: Vec::new(),
        name: name.into(),
        beams,
        springs,
        masses,
        rotational_springs,
        analysis,
        axial_model: None,
        stations: Vec::new(),
        rigid_bodies: Vec::new(),
    }
}

/// A root override in the file: a random end of a random one of `n_beams` beams named `b0`,
/// `b1`, … (the beam drawn first, then the end); the default cuts.
pub fn random_root(rng: &mut fastrand::Rng, n_beams: usize) -> AnalysisSpec {
    AnalysisSpec {
        root: Some(EndRef {
            beam: format!("b{}", rng.usize(0..n_beams)),
            end: if rng.bool() { BeamEnd::Start } else { BeamEnd::End },
        }),
        cuts: None,
    }
}

/// A seeded random model (the module documentation says which).
///
/// ```
/// use mstmm_testkit::models::{random_model, Options};
/// let mut rng = fastrand::Rng::with_seed(1);
/// let model = random_model(&mut rng, &Options::oracle("seed"));
/// assert!((1..=3).contains(&model.beams.len()));
/// ```
pub fn random_model(rng: &mut fastrand::Rng, options: &Options) -> Model {
    let n_beams = 1 + rng.usize(0..3);
    let mut beams = Vec::new();
    for b in 0..n_beams {
        let mut segments: Vec<SegmentSpec> = (0..1 + rng.usize(0..4))
            .map(|_| SegmentSpec {
                length: 0.5 + 2.5 * rng.f64(),
                ei: 10f64.powf(3.0 + 2.0 * rng.f64()),
                mass_per_length: 1.0 + 20.0 * rng.f64(),
                axial_force: None,
                shear_stiffness: None,
                rotary_inertia: None,
            })
            .collect();
        let mut thrust = None;
        match options.loads {
            Loads::NoneUniformOrThrust => {
                let s_max = s_max(&segments);
                match rng.usize(0..3) {
                    0 => {}
                    1 => {
                        let s = s_max * (2.0 * rng.f64() - 1.0);
                        segments.iter_mut().for_each(|seg| seg.axial_force = Some(s));
                    }
                    _ => thrust = Some(s_max * rng.f64()),
                }
            }
            Loads::NoneOrUniform => {
                if rng.bool() {
                    // (S_max in the operation order of the modal tests' seeded models.)
                    let length: f64 = segments.iter().map(|s| s.length).sum();
                    let ei_min = segments.iter().map(|s| s.ei).fold(f64::INFINITY, f64::min);
                    let s = 0.3 * PI * PI * ei_min / (length * length) * (2.0 * rng.f64() - 1.0);
                    segments.iter_mut().for_each(|seg| seg.axial_force = Some(s));
                }
            }
        }
        beams.push(BeamSpec {
            name: format!("beam{b}"),
            start: condition(rng),
            end: condition(rng),
            segments,
            thrust,
            axial_model: None,
        });
    }
    let lengths: Vec<f64> = beams
        .iter()
        .map(|b| b.segments.iter().map(|s| s.length).sum())
        .collect();
    let point = |rng: &mut fastrand::Rng, b: usize| {
        let kind = rng.usize(0..6);
        let frac = if kind >= 2 { rng.f64() } else { 0.0 };
        attachment(b, lengths[b], kind, frac)
    };
    let mut springs = Vec::new();
    for i in 0..rng.usize(0..5) {
        let (a, b) = (rng.usize(0..n_beams), rng.usize(0..n_beams));
        let (pa, pb) = (point(rng, a), point(rng, b));
        if a == b && (pa.x - pb.x).abs() < 1e-3 * lengths[a] {
            continue;
        }
        springs.push(SpringSpec {
            loss_factor: None,
            name: Some(format!("k{i}")),
            stiffness: 10f64.powf(2.0 + 3.0 * rng.f64()),
            a: pa.into(),
            b: Some(pb.into()),
        });
    }
    for i in 0..rng.usize(0..3) {
        let b = rng.usize(0..n_beams);
        springs.push(SpringSpec {
            loss_factor: None,
            name: Some(format!("g{i}")),
            stiffness: 10f64.powf(2.0 + 3.0 * rng.f64()),
            a: point(rng, b).into(),
            b: None,
        });
    }
    // A point anywhere: the beam drawn first, then the point on it.
    let anywhere = |rng: &mut fastrand::Rng| {
        let b = rng.usize(0..n_beams);
        point(rng, b)
    };
    let masses = (0..rng.usize(0..3))
        .map(|i| {
            let Attachment { beam, x } = anywhere(rng);
            let mass = 5.0 + 20.0 * rng.f64();
            let rotary_inertia = if rng.bool() { 2.0 * rng.f64() } else { 0.0 };
            let name = Some(format!("m{i}"));
            MassSpec {
                name,
                beam,
                x,
                mass,
                rotary_inertia,
            }
        })
        .collect();
    let rotational = if options.rotational_springs {
        (0..rng.usize(0..2))
            .map(|i| {
                let Attachment { beam, x } = anywhere(rng);
                let stiffness = 10f64.powf(2.0 + 2.0 * rng.f64());
                let name = Some(format!("r{i}"));
                RotationalSpringSpec {
                    name,
                    beam,
                    x,
                    stiffness,
                }
            })
            .collect()
    } else {
        Vec::new()
    };
    let stations = (0..options.stations)
        .map(|i| {
            let Attachment { beam, x } = anywhere(rng);
            StationSpec {
                name: format!("s{i}"),
                beam,
                x,
            }
        })
        .collect();
    assemble(options, beams, springs, masses, rotational, stations)
}

/// A point as the strategy draws it: beam (modulo the beam count), kind (0 start, 1 end, else
/// anywhere) and fraction of the length.
type PointDraw = (usize, usize, f64);

fn point_draw() -> impl Strategy<Value = PointDraw> {
    (0..3usize, 0..6usize, 0.0..1.0f64)
}

/// The generator of [`random_model`] as a proptest strategy: the same ranges, drawn so that
/// a failing model shrinks.
///
/// ```
/// use mstmm_testkit::models::{model_strategy, Options};
/// use proptest::strategy::{Strategy, ValueTree};
/// use proptest::test_runner::TestRunner;
/// let mut runner = TestRunner::deterministic();
/// let model = model_strategy(Options::oracle("seed")).new_tree(&mut runner).unwrap().current();
/// assert!((1..=3).contains(&model.beams.len()));
/// ```
pub fn model_strategy(options: Options) -> impl Strategy<Value = Model> {
    let segment = (0.5..3.0f64, 3.0..5.0f64, 1.0..21.0f64).prop_map(|(length, e, m)| SegmentSpec {
        length,
        ei: 10f64.powf(e),
        mass_per_length: m,
        axial_force: None,
        shear_stiffness: None,
        rotary_inertia: None,
    });
    let load_kinds = match options.loads {
        Loads::NoneUniformOrThrust => 3,
        Loads::NoneOrUniform => 2,
    };
    let beam = (
        prop::collection::vec(segment, 1..=4),
        0..load_kinds,
        -1.0..1.0f64,
        0..4usize,
        0..4usize,
    );
    let springs = prop::collection::vec((point_draw(), point_draw(), 2.0..5.0f64), 0..5);
    let ground = prop::collection::vec((point_draw(), 2.0..5.0f64), 0..3);
    let masses = prop::collection::vec((point_draw(), 5.0..25.0f64, prop::option::of(0.0..2.0f64)), 0..3);
    let rotational = prop::collection::vec(
        (point_draw(), 2.0..4.0f64),
        0..if options.rotational_springs { 2 } else { 1 },
    );
    let stations = prop::collection::vec(point_draw(), options.stations..=options.stations);
    (
        prop::collection::vec(beam, 1..=3),
        springs,
        ground,
        masses,
        rotational,
        stations,
    )
        .prop_map(move |(beams, springs, ground, masses, rotational, stations)| {
            let beams: Vec<BeamSpec> = beams
                .into_iter()
                .enumerate()
                .map(|(b, (mut segments, kind, u, start, end))| {
                    let s_max = s_max(&segments);
                    let mut thrust = None;
                    match kind {
                        0 => {}
                        1 => segments.iter_mut().for_each(|seg| seg.axial_force = Some(s_max * u)),
                        _ => thrust = Some(s_max * u.abs()),
                    }
                    BeamSpec {
                        name: format!("beam{b}"),
                        start: BCS[start],
                        end: BCS[end],
                        segments,
                        thrust,
                        axial_model: None,
                    }
                })
                .collect();
            let lengths: Vec<f64> = beams
                .iter()
                .map(|b| b.segments.iter().map(|s| s.length).sum())
                .collect();
            let n = beams.len();
            let at = |(b, kind, frac): PointDraw| attachment(b % n, lengths[b % n], kind, frac);
            let mut all = Vec::new();
            for (i, (pa, pb, k)) in springs.into_iter().enumerate() {
                let (a, b) = (at(pa), at(pb));
                if a.beam == b.beam && (a.x - b.x).abs() < 1e-3 * lengths[pa.0 % n] {
                    continue;
                }
                all.push(SpringSpec {
                    loss_factor: None,
                    name: Some(format!("k{i}")),
                    stiffness: 10f64.powf(k),
                    a: a.into(),
                    b: Some(b.into()),
                });
            }
            for (i, (p, k)) in ground.into_iter().enumerate() {
                all.push(SpringSpec {
                    loss_factor: None,
                    name: Some(format!("g{i}")),
                    stiffness: 10f64.powf(k),
                    a: at(p).into(),
                    b: None,
                });
            }
            let masses = masses
                .into_iter()
                .enumerate()
                .map(|(i, (p, mass, j))| {
                    let p = at(p);
                    MassSpec {
                        name: Some(format!("m{i}")),
                        beam: p.beam,
                        x: p.x,
                        mass,
                        rotary_inertia: j.unwrap_or(0.0),
                    }
                })
                .collect();
            let rotational = rotational
                .into_iter()
                .enumerate()
                .map(|(i, (p, k))| {
                    let p = at(p);
                    RotationalSpringSpec {
                        name: Some(format!("r{i}")),
                        beam: p.beam,
                        x: p.x,
                        stiffness: 10f64.powf(k),
                    }
                })
                .collect();
            let stations = stations
                .into_iter()
                .enumerate()
                .map(|(i, p)| {
                    let p = at(p);
                    StationSpec {
                        name: format!("s{i}"),
                        beam: p.beam,
                        x: p.x,
                    }
                })
                .collect();
            assemble(&options, beams, all, masses, rotational, stations)
        })
}

/// A model named `name` of one beam `b` in `pieces` equal segments, with its end conditions,
/// `[length, EI, m̄]` and the axial force of every segment (`None`: not given); no attachments.
pub fn uniform_beam(
    name: &str,
    start: BoundaryCondition,
    end: BoundaryCondition,
    [l, ei, m]: [f64; 3],
    axial_force: Option<f64>,
    pieces: usize,
) -> Model {
    Model {
        dampers: Vec::new(),
        name: name.into(),
        beams: vec![BeamSpec {
            name: "b".into(),
            start,
            end,
            segments: (0..pieces)
                .map(|_| SegmentSpec {
                    length: l / pieces as f64,
                    ei,
                    mass_per_length: m,
                    axial_force,
                    shear_stiffness: None,
                    rotary_inertia: None,
                })
                .collect(),
            thrust: None,
            axial_model: None,
        }],
        springs: vec![],
        masses: vec![],
        rotational_springs: vec![],
        analysis: None,
        axial_model: None,
        stations: Vec::new(),
        rigid_bodies: Vec::new(),
    }
}
