//! Model file format v1 (JSON): the file's types ([`Model`] and its specs) and their reading;
//! the validated model ([`ValidModel`]) is built in `valid.rs`. See `docs/model-format.md`.

use crate::error::TopologyError;
use mstmm_elements::ShearEntry;
use serde::{Deserialize, Serialize};

mod valid;

pub use valid::{Beam, Point, PointItem, RigidBody, Spring, Station, ValidModel, POSITION_TOLERANCE};

/// Boundary condition at a beam end (the seed's Table 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BoundaryCondition {
    /// `M = Q = 0`.
    Free,
    /// `Y = M = 0`.
    Pinned,
    /// `Y = Θ = 0`.
    Clamped,
    /// `Θ = Q = 0`.
    Sliding,
}

impl BoundaryCondition {
    /// Which of `[Y, Θ, M, Q]` are known to be zero.
    pub fn known_zero(self) -> [bool; 4] {
        match self {
            BoundaryCondition::Free => [false, false, true, true],
            BoundaryCondition::Pinned => [true, false, true, false],
            BoundaryCondition::Clamped => [true, true, false, false],
            BoundaryCondition::Sliding => [false, true, false, true],
        }
    }
    /// Lower-case name as in the model format.
    pub fn name(self) -> &'static str {
        match self {
            BoundaryCondition::Free => "free",
            BoundaryCondition::Pinned => "pinned",
            BoundaryCondition::Clamped => "clamped",
            BoundaryCondition::Sliding => "sliding",
        }
    }
}

/// How the axial loads of a beam act on its bending (`docs/theory.md`, Sect. 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum AxialModel {
    /// The physics of an accelerating vehicle: the inertial axial load is a dead load on every
    /// element, so the transverse force `V = EI·Y''' − S·Y'` is continuous at every interface;
    /// the thrust at the beam's start (`thrust: T`) is a follower point force there (the engine
    /// is fixed to the structure), with the applied `T`. Explicit `axial_force`s are dead loads.
    #[default]
    Inertial,
    /// The seed's convention: `Q = EI·Y'''` continuous everywhere (the state of its Eq. 3), so
    /// every step of the axial force acts as a follower point force.
    Seed,
    /// Every load dead, the thrust included (`V` continuous, `V = 0` at a free end): the
    /// convention of FE codes. A free vehicle under thrust then diverges in rotation (a root at
    /// `ω² < 0`).
    Dead,
}

impl AxialModel {
    /// Every model, in the order of the format's documentation.
    pub const ALL: [AxialModel; 3] = [AxialModel::Inertial, AxialModel::Seed, AxialModel::Dead];

    /// The name in the model format: `"inertial"`, `"seed"` or `"dead"`.
    pub fn name(self) -> &'static str {
        match self {
            AxialModel::Inertial => "inertial",
            AxialModel::Seed => "seed",
            AxialModel::Dead => "dead",
        }
    }

    /// The model called `name` (exactly as in the format), if any.
    pub fn parse(name: &str) -> Option<AxialModel> {
        AxialModel::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The fourth entry of the beam states under this model: `Q` for the seed's, `V` otherwise.
    pub fn shear_entry(self) -> ShearEntry {
        match self {
            AxialModel::Seed => ShearEntry::Q,
            AxialModel::Inertial | AxialModel::Dead => ShearEntry::V,
        }
    }
}

/// A model as read from a file: beams and springs (format v1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// Free-text name.
    #[serde(default)]
    pub name: String,
    /// The beams.
    pub beams: Vec<BeamSpec>,
    /// Translational springs between two beam points, or from a beam point to ground.
    #[serde(default)]
    pub springs: Vec<SpringSpec>,
    /// Lumped masses at beam points.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub masses: Vec<MassSpec>,
    /// Rotational springs from a beam point to ground.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rotational_springs: Vec<RotationalSpringSpec>,
    /// Overrides of the analysis defaults (root, cuts).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis: Option<AnalysisSpec>,
    /// The axial-load model of every beam without its own (`"inertial"`, `"seed"` or
    /// `"dead"`; default `"inertial"`, see [`AxialModel`]). Kept as text so that a bad value is
    /// reported against the item that gives it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axial_model: Option<String>,
    /// Named output points (engine gimbal, IMU, payload interface) at which every mode's
    /// `Y, Θ, M, Q` are reported. They do not change the model: no body, no split of a beam.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stations: Vec<StationSpec>,
    /// Rigid bodies with mass and inertia, each mounted rigidly at one beam point, with named
    /// points (at axial offsets) that springs may attach to.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rigid_bodies: Vec<RigidBodySpec>,
    /// Viscous dampers (dashpots) between two points, or from a point to ground.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dampers: Vec<DamperSpec>,
}

/// A viscous damper (dashpot) on the transverse deflection: the force `c·(ẏ_a − ẏ_b)`;
/// without `b` it goes to ground. Its ends attach like a spring's: to beam points (`beam` and
/// `x`) or to points of rigid bodies (`body` and `point`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DamperSpec {
    /// Unique name (default `damper<N>`, 1-based).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Viscous coefficient `c`, N·s/m (> 0).
    pub coefficient: f64,
    /// First end.
    pub a: SpringAttachment,
    /// Second end; absent for a damper to ground.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub b: Option<SpringAttachment>,
}

/// A rigid body mounted rigidly at one beam point (an engine, a payload, an interstage).
///
/// Offsets are axial positions (m, along the mount beam's `+x`) relative to the body's centre
/// of mass: `mount_offset` that of the mount point, each point's `offset` its own. A spring at
/// a point acts at the arm `offset − mount_offset` from the mount.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidBodySpec {
    /// Unique name (shared with every other item of the model).
    pub name: String,
    /// Mass `m`, kg, `≥ 0`.
    pub mass: f64,
    /// Rotary inertia `J` about the centre of mass, kg·m², `≥ 0` (default 0).
    #[serde(default)]
    pub inertia: f64,
    /// The beam point the body is mounted at (a beam end or an interior point).
    pub mount: Attachment,
    /// Axial offset of the mount point from the centre of mass, m (default 0: the centre of
    /// mass is at the mount point).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub mount_offset: f64,
    /// Named points of the body, for springs to attach to.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<BodyPointSpec>,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// A named point of a rigid body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyPointSpec {
    /// Name, unique within its body.
    pub name: String,
    /// Axial offset from the body's centre of mass, m.
    pub offset: f64,
}

/// A named output point on a beam.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StationSpec {
    /// Unique name (shared with every other item of the model).
    pub name: String,
    /// Beam name.
    pub beam: String,
    /// Position, m from the beam's start.
    pub x: f64,
}

/// One beam: its end conditions and property segments from its start.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamSpec {
    /// Unique name.
    pub name: String,
    /// Condition at `x = 0`.
    pub start: BoundaryCondition,
    /// Condition at `x = L`.
    pub end: BoundaryCondition,
    /// Property segments from the start.
    pub segments: Vec<SegmentSpec>,
    /// Thrust (N, compressive) applied at the start; sets every segment's axial force by the
    /// seed's Eq. (6). Not allowed together with a segment's `axial_force`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrust: Option<f64>,
    /// This beam's axial-load model, overriding the model's (see [`AxialModel`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axial_model: Option<String>,
}

/// A segment with constant properties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentSpec {
    /// Length, m.
    pub length: f64,
    /// Bending stiffness, N·m².
    #[serde(rename = "EI")]
    pub ei: f64,
    /// Mass per unit length, kg/m.
    pub mass_per_length: f64,
    /// Axial force, N, tension positive (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axial_force: Option<f64>,
    /// Shear stiffness `κGA`, N: makes the segment a Timoshenko beam that deforms in shear
    /// (absent: no shear deformation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_stiffness: Option<f64>,
    /// Rotary inertia per unit length `ρI`, kg·m (absent: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotary_inertia: Option<f64>,
}

/// A point on a beam.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Attachment {
    /// Beam name.
    pub beam: String,
    /// Distance from the beam's start, m.
    pub x: f64,
}

/// A spring end: a beam point (`beam` and `x`) or a point of a rigid body (`body` and
/// `point`); exactly one of the two pairs.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringAttachment {
    /// Beam name (with `x`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beam: Option<String>,
    /// Distance from the beam's start, m (with `beam`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x: Option<f64>,
    /// Rigid body name (with `point`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<String>,
    /// Name of a point of that body (with `body`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<String>,
}

impl SpringAttachment {
    /// The point `point` of rigid body `body`.
    pub fn body_point(body: impl Into<String>, point: impl Into<String>) -> Self {
        SpringAttachment {
            body: Some(body.into()),
            point: Some(point.into()),
            ..Self::default()
        }
    }
}

impl From<Attachment> for SpringAttachment {
    fn from(a: Attachment) -> Self {
        SpringAttachment {
            beam: Some(a.beam),
            x: Some(a.x),
            ..Self::default()
        }
    }
}

/// A translational spring; without `b` it goes to ground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringSpec {
    /// Unique name (default `spring<N>`, 1-based).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Stiffness `K`, N/m.
    pub stiffness: f64,
    /// Loss factor `η ≥ 0` (hysteretic damping: the stiffness is `K·(1 + iη)` at positive
    /// frequencies; default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loss_factor: Option<f64>,
    /// First end.
    pub a: SpringAttachment,
    /// Second end; absent for a spring to ground.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub b: Option<SpringAttachment>,
}

/// A lumped mass with rotary inertia at a beam point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassSpec {
    /// Unique name (default `mass<N>`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Beam name.
    pub beam: String,
    /// Position, m from the beam's start.
    pub x: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Rotary inertia, kg·m² (default 0).
    #[serde(default)]
    pub rotary_inertia: f64,
}

/// A rotational spring from a beam point to ground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotationalSpringSpec {
    /// Unique name (default `rotational_spring<N>`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Beam name.
    pub beam: String,
    /// Position, m from the beam's start.
    pub x: f64,
    /// Stiffness, N·m/rad.
    pub stiffness: f64,
}

/// Overrides of the analysis defaults in a model file.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisSpec {
    /// Root boundary: a beam end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub root: Option<EndRef>,
    /// Virtual cuts, one per independent loop: each cuts a spring at one of its ends.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cuts: Option<Vec<CutRef>>,
}

/// Which end of a beam.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BeamEnd {
    /// `x = 0`.
    Start,
    /// `x = L`.
    End,
}

/// A beam end named in a model file.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndRef {
    /// Beam name.
    pub beam: String,
    /// Which end.
    pub end: BeamEnd,
}

/// End of a spring.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpringEnd {
    /// The `a` attachment.
    A,
    /// The `b` attachment.
    B,
}

/// A virtual cut: spring `spring` is separated from the dummy body at its end `end`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CutRef {
    /// Spring name.
    pub spring: String,
    /// The end at which the cut is made.
    pub end: SpringEnd,
}

impl Model {
    /// Reads a model from JSON text.
    ///
    /// # Errors
    /// [`TopologyError::Json`] with line and column for malformed JSON, an unknown field or a
    /// wrong type; the validation errors of [`Model::validate`].
    pub fn from_json(text: &str) -> Result<ValidModel, TopologyError> {
        let json = |e: serde_json::Error| TopologyError::Json {
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        };
        // Objects wherever the model has one: serde reads a struct from an array too. The file
        // itself first; the items after serde has named any unknown field or wrong type.
        let value: serde_json::Value = serde_json::from_str(text).map_err(json)?;
        if !value.is_object() {
            objects_only(&value, "(top level)")?;
        }
        one_mount_each(&value)?;
        let model: Model = serde_json::from_str(text).map_err(json)?;
        objects_only(&value, "(top level)")?;
        model.validate()
    }

    /// Checks every item and builds the element data.
    ///
    /// # Errors
    /// A [`TopologyError`] naming the first offending item.
    pub fn validate(self) -> Result<ValidModel, TopologyError> {
        ValidModel::new(self)
    }
}

/// The fields of a model file whose value is an array (of objects); every other value that is
/// not a number, string, boolean or null is an object.
const ARRAY_FIELDS: [&str; 10] = [
    "beams",
    "segments",
    "springs",
    "masses",
    "rotational_springs",
    "cuts",
    "stations",
    "rigid_bodies",
    "points",
    "dampers",
];

/// A rigid body has one mount: a list of mounts (several points, two beams) is refused before
/// serde would read the list as the fields of one.
fn one_mount_each(value: &serde_json::Value) -> Result<(), TopologyError> {
    let Some(bodies) = value.get("rigid_bodies").and_then(|b| b.as_array()) else {
        return Ok(());
    };
    for (i, b) in bodies.iter().enumerate() {
        if b.get("mount").is_some_and(|m| m.is_array()) {
            let name = b
                .get("name")
                .and_then(|n| n.as_str())
                .map_or(format!("rigid_bodies[{i}]"), |n| format!("rigid body `{n}`"));
            return Err(TopologyError::InvalidAttachment {
                item: format!("{name}, mount"),
                reason: "a rigid body is mounted at exactly one beam point, `{\"beam\": …, \"x\": …}`; several mounts (also on two beams) are not supported".into(),
            });
        }
    }
    Ok(())
}

/// Checks that `value` (at `path`) is an object, each of its [`ARRAY_FIELDS`] an array of
/// objects and every other non-scalar field an object, recursively.
fn objects_only(value: &serde_json::Value, path: &str) -> Result<(), TopologyError> {
    use serde_json::Value;
    let kind = |v: &Value| match v {
        Value::Array(_) => "an array",
        Value::String(_) => "a string",
        Value::Number(_) => "a number",
        Value::Bool(_) => "a boolean",
        Value::Null => "null",
        Value::Object(_) => "an object",
    };
    let Value::Object(map) = value else {
        return Err(TopologyError::NotAnObject {
            path: path.to_string(),
            found: kind(value),
        });
    };
    let prefix = if path == "(top level)" {
        String::new()
    } else {
        format!("{path}.")
    };
    for (key, v) in map {
        match v {
            Value::Array(items) if ARRAY_FIELDS.contains(&key.as_str()) => {
                for (i, item) in items.iter().enumerate() {
                    objects_only(item, &format!("{prefix}{key}[{i}]"))?;
                }
            }
            Value::Array(_) | Value::Object(_) => objects_only(v, &format!("{prefix}{key}"))?,
            _ => {}
        }
    }
    Ok(())
}
