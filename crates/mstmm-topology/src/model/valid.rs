//! Validation of a model file into a [`ValidModel`]: names, positions, segments with their
//! axial force resolved (thrust or given), springs and point elements.

use super::{Attachment, AxialModel, BeamSpec, BoundaryCondition, Model, SegmentSpec};
use crate::error::TopologyError;
use mstmm_elements::{thrust_axial_forces, BeamSegment, PointElement, TranslationalSpring};
use std::collections::HashMap;
/// A validated beam: element segments with their axial force resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct Beam {
    /// Name.
    pub name: String,
    /// Condition at `x = 0`.
    pub start: BoundaryCondition,
    /// Condition at `x = L`.
    pub end: BoundaryCondition,
    /// Segments from the start, with axial forces (from `thrust` when given) and the state's
    /// fourth entry of the axial model (`Q` for the seed's, `V` otherwise).
    pub segments: Vec<BeamSegment>,
    /// Total length, m.
    pub length: f64,
    /// The axial-load model (the beam's own, else the model's, else inertial).
    pub axial_model: AxialModel,
    /// The thrust at the start as given (N, compressive positive).
    pub thrust: Option<f64>,
}

impl Beam {
    /// The follower point force at the start: the applied thrust under the inertial model
    /// (`None` without thrust, for a zero thrust and under the seed's and the dead model).
    pub fn follower_thrust(&self) -> Option<f64> {
        match (self.axial_model, self.thrust) {
            (AxialModel::Inertial, Some(t)) if t != 0.0 => Some(t),
            _ => None,
        }
    }

    /// Offsets of the segment boundaries `0 = x₀ < x₁ < … < x_n = L`.
    pub fn segment_offsets(&self) -> Vec<f64> {
        let mut x = vec![0.0];
        for s in &self.segments {
            x.push(x.last().copied().unwrap_or(0.0) + s.length());
        }
        x
    }
}

/// A validated point on a beam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Beam index.
    pub beam: usize,
    /// Position, m (clamped into `[0, L]`).
    pub x: f64,
}

/// A validated spring between two beam points.
#[derive(Debug, Clone, PartialEq)]
pub struct Spring {
    /// Name.
    pub name: String,
    /// The element.
    pub element: TranslationalSpring,
    /// End `a`.
    pub a: Point,
    /// End `b`.
    pub b: Point,
}

/// A validated point element (ground spring, rotational ground spring, lumped mass).
#[derive(Debug, Clone, PartialEq)]
pub struct PointItem {
    /// Name.
    pub name: String,
    /// Where it sits.
    pub at: Point,
    /// The element.
    pub element: PointElement,
}

/// A validated station: a named output point.
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// Name.
    pub name: String,
    /// Where it sits.
    pub at: Point,
}

/// A model whose every item has been checked; the input of the topology analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidModel {
    /// The model as read.
    pub spec: Model,
    /// Beams in file order.
    pub beams: Vec<Beam>,
    /// Springs between two beam points, in file order.
    pub springs: Vec<Spring>,
    /// Point elements (ground springs first, in file order, then masses, then rotational
    /// springs).
    pub points: Vec<PointItem>,
    /// Output stations, in file order.
    pub stations: Vec<Station>,
}

/// A name every output can hold: no control character (they break CSV rows, SVG and LaTeX),
/// and not empty unless `may_be_empty` (the model's own name).
fn check_name(name: &str, kind: &'static str, may_be_empty: bool) -> Result<(), TopologyError> {
    let reason = if name.is_empty() && !may_be_empty {
        "is empty"
    } else if name.chars().any(char::is_control) {
        "contains a control character"
    } else {
        return Ok(());
    };
    Err(TopologyError::InvalidName {
        kind,
        name: name.to_string(),
        reason,
    })
}

/// Relative tolerance on attachment positions outside a beam and on coincident points.
pub const POSITION_TOLERANCE: f64 = 1e-9;

impl ValidModel {
    pub(super) fn new(spec: Model) -> Result<Self, TopologyError> {
        if spec.beams.is_empty() {
            return Err(TopologyError::NoBeams);
        }
        let mut names: HashMap<String, &'static str> = HashMap::new();
        check_name(&spec.name, "model", true)?;
        let mut claim = |name: &str, kind: &'static str| -> Result<(), TopologyError> {
            check_name(name, kind, false)?;
            if let Some(first) = names.insert(name.to_string(), kind) {
                return Err(TopologyError::DuplicateName {
                    name: name.to_string(),
                    first,
                    second: kind,
                });
            }
            Ok(())
        };
        let default_model = axial_model("model", spec.axial_model.as_deref(), AxialModel::default())?;
        let mut beams = Vec::new();
        for b in &spec.beams {
            claim(&b.name, "beam")?;
            beams.push(validate_beam(b, default_model)?);
        }
        let find = |item: &str, a: &Attachment| -> Result<Point, TopologyError> {
            let beam = beams
                .iter()
                .position(|b| b.name == a.beam)
                .ok_or_else(|| TopologyError::UnknownBeam {
                    item: item.to_string(),
                    beam: a.beam.clone(),
                })?;
            let len = beams[beam].length;
            if !a.x.is_finite() || a.x < -POSITION_TOLERANCE * len || a.x > len * (1.0 + POSITION_TOLERANCE) {
                return Err(TopologyError::OutsideBeam {
                    item: item.to_string(),
                    beam: a.beam.clone(),
                    x: a.x,
                    length: len,
                });
            }
            Ok(Point {
                beam,
                x: a.x.clamp(0.0, len),
            })
        };
        let element_error = |item: &str| {
            let item = item.to_string();
            move |source| TopologyError::Element {
                item: item.clone(),
                source,
            }
        };
        let mut springs = Vec::new();
        let mut points = Vec::new();
        for (i, s) in spec.springs.iter().enumerate() {
            let name = s.name.clone().unwrap_or_else(|| format!("spring{}", i + 1));
            claim(&name, "spring")?;
            let item = format!("spring `{name}`");
            let a = find(&item, &s.a)?;
            match &s.b {
                Some(b) => {
                    let b = find(&item, b)?;
                    if a.beam == b.beam && (a.x - b.x).abs() <= POSITION_TOLERANCE * beams[a.beam].length {
                        return Err(TopologyError::SpringToSamePoint { spring: name });
                    }
                    let element = TranslationalSpring::new(s.stiffness).map_err(element_error(&item))?;
                    springs.push(Spring { name, element, a, b });
                }
                None => {
                    let element = PointElement::ground_spring(s.stiffness).map_err(element_error(&item))?;
                    points.push(PointItem { name, at: a, element });
                }
            }
        }
        for (i, m) in spec.masses.iter().enumerate() {
            let name = m.name.clone().unwrap_or_else(|| format!("mass{}", i + 1));
            claim(&name, "mass")?;
            let item = format!("mass `{name}`");
            let at = find(
                &item,
                &Attachment {
                    beam: m.beam.clone(),
                    x: m.x,
                },
            )?;
            let element = PointElement::lumped_mass(m.mass, m.rotary_inertia).map_err(element_error(&item))?;
            points.push(PointItem { name, at, element });
        }
        for (i, r) in spec.rotational_springs.iter().enumerate() {
            let name = r.name.clone().unwrap_or_else(|| format!("rotational_spring{}", i + 1));
            claim(&name, "rotational spring")?;
            let item = format!("rotational spring `{name}`");
            let at = find(
                &item,
                &Attachment {
                    beam: r.beam.clone(),
                    x: r.x,
                },
            )?;
            let element = PointElement::rotational_ground_spring(r.stiffness).map_err(element_error(&item))?;
            points.push(PointItem { name, at, element });
        }
        let mut stations = Vec::new();
        for st in &spec.stations {
            claim(&st.name, "station")?;
            let item = format!("station `{}`", st.name);
            let at = find(
                &item,
                &Attachment {
                    beam: st.beam.clone(),
                    x: st.x,
                },
            )?;
            stations.push(Station {
                name: st.name.clone(),
                at,
            });
        }
        Ok(Self {
            spec,
            beams,
            springs,
            points,
            stations,
        })
    }

    /// Index of the beam called `name`.
    pub fn beam_index(&self, name: &str) -> Option<usize> {
        self.beams.iter().position(|b| b.name == name)
    }
    /// Index of the station called `name`.
    pub fn station_index(&self, name: &str) -> Option<usize> {
        self.stations.iter().position(|s| s.name == name)
    }
    /// Index of the spring (between two beams) called `name`.
    pub fn spring_index(&self, name: &str) -> Option<usize> {
        self.springs.iter().position(|s| s.name == name)
    }
}

/// The axial model named by `value` (of `item`), or `default` when none is given.
fn axial_model(item: &str, value: Option<&str>, default: AxialModel) -> Result<AxialModel, TopologyError> {
    match value {
        None => Ok(default),
        Some(v) => AxialModel::parse(v).ok_or_else(|| TopologyError::InvalidAxialModel {
            item: item.to_string(),
            value: v.to_string(),
        }),
    }
}

fn validate_beam(b: &BeamSpec, default_model: AxialModel) -> Result<Beam, TopologyError> {
    let model = axial_model(&format!("beam `{}`", b.name), b.axial_model.as_deref(), default_model)?;
    if b.segments.is_empty() {
        return Err(TopologyError::EmptySegments { beam: b.name.clone() });
    }
    let forces = match b.thrust {
        Some(thrust) => {
            if let Some(k) = b.segments.iter().position(|s| s.axial_force.is_some()) {
                return Err(TopologyError::ThrustAndAxialForce {
                    beam: b.name.clone(),
                    segment: k + 1,
                });
            }
            let ls: Vec<(f64, f64)> = b.segments.iter().map(|s| (s.length, s.mass_per_length)).collect();
            // Validate segments first so that a bad length is reported against its segment.
            for (k, s) in b.segments.iter().enumerate() {
                segment(b, k, s, 0.0)?;
            }
            thrust_axial_forces(&ls, thrust).map_err(|source| TopologyError::Element {
                item: format!("beam `{}`", b.name),
                source,
            })?
        }
        None => b.segments.iter().map(|s| s.axial_force.unwrap_or(0.0)).collect(),
    };
    let mut segments = Vec::new();
    for (k, s) in b.segments.iter().enumerate() {
        segments.push(segment(b, k, s, forces[k])?.with_shear_entry(model.shear_entry()));
    }
    let length = segments.iter().map(|s| s.length()).sum();
    Ok(Beam {
        name: b.name.clone(),
        start: b.start,
        end: b.end,
        segments,
        length,
        axial_model: model,
        thrust: b.thrust,
    })
}

fn segment(b: &BeamSpec, k: usize, s: &SegmentSpec, axial_force: f64) -> Result<BeamSegment, TopologyError> {
    BeamSegment::new(s.length, s.ei, s.mass_per_length, axial_force)
        .and_then(|seg| seg.with_timoshenko(s.shear_stiffness, s.rotary_inertia.unwrap_or(0.0)))
        .map_err(|source| TopologyError::Element {
            item: format!("beam `{}`, segment {}", b.name, k + 1),
            source,
        })
}
