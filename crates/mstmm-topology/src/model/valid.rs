//! Validation of a model file into a [`ValidModel`]: names, positions, segments with their
//! axial force resolved (thrust or given), springs and point elements.

use super::{Attachment, AxialModel, BeamSpec, BoundaryCondition, Model, SegmentSpec, SpringAttachment};
use crate::error::TopologyError;
use mstmm_elements::{thrust_axial_forces, BeamSegment, Damping, PointElement, TranslationalSpring};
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
    /// Arm of end `a`, m: 0 at a beam point; at a rigid body's point, that point's axial
    /// position relative to the body's mount point (the point moves by `Y + arm·Θ` of `a`).
    pub arm_a: f64,
    /// Arm of end `b`, m.
    pub arm_b: f64,
}

impl Spring {
    /// The arm at `end`.
    pub fn arm(&self, end: super::SpringEnd) -> f64 {
        match end {
            super::SpringEnd::A => self.arm_a,
            super::SpringEnd::B => self.arm_b,
        }
    }
}

/// A validated rigid body: its inertia is the point element of the same name at `mount`
/// (a [`PointElement::LumpedMass`] with the centre of mass at `offset`).
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBody {
    /// Name.
    pub name: String,
    /// The beam point it is mounted at.
    pub mount: Point,
    /// Mass, kg.
    pub mass: f64,
    /// Rotary inertia about the centre of mass, kg·m².
    pub inertia: f64,
    /// Axial position of the centre of mass relative to the mount point, m (`−mount_offset`).
    pub centre_offset: f64,
    /// Its points: name and arm (axial position relative to the mount point, m).
    pub points: Vec<(String, f64)>,
    /// Index of its inertia in [`ValidModel::points`].
    pub item: usize,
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
    /// Point elements (ground springs first, in file order, then dampers to ground, then masses, then rotational
    /// springs, then the inertia of each rigid body).
    pub points: Vec<PointItem>,
    /// Rigid bodies, in file order.
    pub rigid_bodies: Vec<RigidBody>,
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
        let mut rigid_bodies: Vec<RigidBody> = Vec::new();
        for rb in &spec.rigid_bodies {
            claim(&rb.name, "rigid body")?;
            let bad = |field: String, requirement: &'static str, value: f64| TopologyError::InvalidBody {
                body: rb.name.clone(),
                field,
                requirement,
                value,
            };
            let mount = find(&format!("rigid body `{}`, mount", rb.name), &rb.mount)?;
            for (field, value) in [("mass", rb.mass), ("inertia", rb.inertia)] {
                if !(value.is_finite() && value >= 0.0) {
                    return Err(bad(field.into(), "finite and >= 0", value));
                }
            }
            if !rb.mount_offset.is_finite() {
                return Err(bad("mount_offset".into(), "finite", rb.mount_offset));
            }
            let mut body_points: Vec<(String, f64)> = Vec::new();
            for (k, p) in rb.points.iter().enumerate() {
                check_name(&p.name, "rigid body point", false)?;
                if body_points.iter().any(|(n, _)| *n == p.name) {
                    return Err(TopologyError::DuplicateBodyPoint {
                        body: rb.name.clone(),
                        point: p.name.clone(),
                    });
                }
                if !p.offset.is_finite() {
                    return Err(bad(format!("points[{k}].offset"), "finite", p.offset));
                }
                body_points.push((p.name.clone(), p.offset - rb.mount_offset));
            }
            rigid_bodies.push(RigidBody {
                name: rb.name.clone(),
                mount,
                mass: rb.mass,
                inertia: rb.inertia,
                centre_offset: -rb.mount_offset,
                points: body_points,
                item: 0,
            });
        }
        // A spring end: a beam point with arm 0, or a body point at its arm from the mount.
        // A beam point is reported against the spring (as before bodies existed), anything
        // about a body or the shape of the attachment against the spring's end.
        let end =
            |spring: &str, label: &str, a: &SpringAttachment| -> Result<(Point, f64, Option<usize>), TopologyError> {
                let item = format!("{spring}, end `{label}`");
                let invalid = |reason: &str| TopologyError::InvalidAttachment {
                    item: item.clone(),
                    reason: reason.to_string(),
                };
                const EITHER: &str =
                    "give either `beam` and `x` (a beam point) or `body` and `point` (a rigid body's point)";
                let on_beam = a.beam.is_some() || a.x.is_some();
                let on_body = a.body.is_some() || a.point.is_some();
                match (on_beam, on_body) {
                    (true, true) => Err(invalid(&format!("{EITHER}, got both"))),
                    (false, false) => Err(invalid(&format!("{EITHER}, got neither"))),
                    (true, false) => match (&a.beam, a.x) {
                        (Some(beam), Some(x)) => Ok((find(spring, &Attachment { beam: beam.clone(), x })?, 0.0, None)),
                        (Some(_), None) => Err(invalid("`beam` without `x`")),
                        (None, _) => Err(invalid("`x` without `beam`")),
                    },
                    (false, true) => {
                        let (Some(body), Some(point)) = (&a.body, &a.point) else {
                            return Err(invalid(if a.body.is_some() {
                                "`body` without `point`"
                            } else {
                                "`point` without `body`"
                            }));
                        };
                        let k = rigid_bodies.iter().position(|r| r.name == *body).ok_or_else(|| {
                            TopologyError::UnknownBody {
                                item: item.clone(),
                                body: body.clone(),
                            }
                        })?;
                        let rb = &rigid_bodies[k];
                        let arm = rb
                            .points
                            .iter()
                            .find(|(n, _)| n == point)
                            .map(|(_, arm)| *arm)
                            .ok_or_else(|| TopologyError::UnknownBodyPoint {
                                item: item.clone(),
                                body: body.clone(),
                                point: point.clone(),
                            })?;
                        Ok((rb.mount, arm, Some(k)))
                    }
                }
            };
        // Two ends of a spring or damper must be distinct points, not one body and its mount.
        let distinct = |name: &str, (a, body_a): (Point, Option<usize>), (b, body_b): (Point, Option<usize>)| {
            if a.beam == b.beam && (a.x - b.x).abs() <= POSITION_TOLERANCE * beams[a.beam].length {
                return Err(match body_a.or(body_b) {
                    Some(k) => TopologyError::SpringWithinBody {
                        spring: name.to_string(),
                        body: rigid_bodies[k].name.clone(),
                    },
                    None => TopologyError::SpringToSamePoint {
                        spring: name.to_string(),
                    },
                });
            }
            Ok(())
        };
        let mut springs = Vec::new();
        let mut points = Vec::new();
        let loss = |eta: Option<f64>| Damping::new(eta.unwrap_or(0.0), 0.0);
        for (i, s) in spec.springs.iter().enumerate() {
            let name = s.name.clone().unwrap_or_else(|| format!("spring{}", i + 1));
            claim(&name, "spring")?;
            let item = format!("spring `{name}`");
            let (a, arm_a, body_a) = end(&item, "a", &s.a)?;
            match &s.b {
                Some(b) => {
                    let (b, arm_b, body_b) = end(&item, "b", b)?;
                    distinct(&name, (a, body_a), (b, body_b))?;
                    let element = TranslationalSpring::new(s.stiffness)
                        .and_then(|e| e.with_damping(loss(s.loss_factor)?))
                        .map_err(element_error(&item))?;
                    springs.push(Spring {
                        name,
                        element,
                        a,
                        b,
                        arm_a,
                        arm_b,
                    });
                }
                None => {
                    let element = loss(s.loss_factor)
                        .and_then(|d| {
                            if d.is_none() {
                                PointElement::ground_spring_with_arm(s.stiffness, arm_a)
                            } else {
                                PointElement::ground_spring(s.stiffness)?;
                                PointElement::damped_ground_spring(s.stiffness, d, arm_a)
                            }
                        })
                        .map_err(element_error(&item))?;
                    points.push(PointItem { name, at: a, element });
                }
            }
        }
        // Dampers: a dashpot alone, a spring of zero stiffness with damping (between two beam
        // points: a connection like a spring; to ground: a point element).
        for (i, d) in spec.dampers.iter().enumerate() {
            let name = d.name.clone().unwrap_or_else(|| format!("damper{}", i + 1));
            claim(&name, "damper")?;
            let item = format!("damper `{name}`");
            let (a, arm_a, body_a) = end(&item, "a", &d.a)?;
            match &d.b {
                Some(b) => {
                    let (b, arm_b, body_b) = end(&item, "b", b)?;
                    distinct(&name, (a, body_a), (b, body_b))?;
                    let element = TranslationalSpring::dashpot(d.coefficient).map_err(element_error(&item))?;
                    springs.push(Spring {
                        name,
                        element,
                        a,
                        b,
                        arm_a,
                        arm_b,
                    });
                }
                None => {
                    let element = TranslationalSpring::dashpot(d.coefficient)
                        .and_then(|e| PointElement::damped_ground_spring(0.0, e.damping(), arm_a))
                        .map_err(element_error(&item))?;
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
        for rb in rigid_bodies.iter_mut() {
            let element = PointElement::offset_mass(rb.mass, rb.inertia, rb.centre_offset)
                .map_err(element_error(&format!("rigid body `{}`", rb.name)))?;
            rb.item = points.len();
            points.push(PointItem {
                name: rb.name.clone(),
                at: rb.mount,
                element,
            });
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
            rigid_bodies,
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
    /// Whether the model dissipates: a damper, or a spring with a loss factor.
    pub fn is_damped(&self) -> bool {
        self.springs.iter().any(|s| s.element.is_damped()) || self.points.iter().any(|p| p.element.is_damped())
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
