//! Errors of model reading and topology analysis.

use mstmm_elements::ElementError;
use thiserror::Error;

/// A model could not be read or analysed. Every variant names the offending item.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TopologyError {
    /// Malformed JSON, an unknown field or a wrong type.
    #[error("model file, line {line}, column {column}: {message}")]
    Json {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message (names an unknown field).
        message: String,
    },
    /// A JSON value of the wrong shape where the model has an object: a model file, a beam, a
    /// segment, a spring, an attachment … are objects (serde would read an array as the
    /// fields in order).
    #[error("model file, at `{path}`: expected a JSON object, found {found}")]
    NotAnObject {
        /// Where, as `beams[0].segments[1]` (`(top level)` for the file itself).
        path: String,
        /// What was found (`an array`, `a string`, …).
        found: &'static str,
    },
    /// An item name that no output can hold: empty, or with a control character.
    #[error("{kind} name {name:?}: {reason}")]
    InvalidName {
        /// The kind of item (`beam`, `spring`, `mass`, `rotational spring`, `station`, `model`).
        kind: &'static str,
        /// The name as given.
        name: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The model has no beam.
    #[error("the model has no beams")]
    NoBeams,
    /// Two items share a name.
    #[error("duplicate name `{name}`: used by a {first} and a {second}")]
    DuplicateName {
        /// The name.
        name: String,
        /// Kind of the first item.
        first: &'static str,
        /// Kind of the second item.
        second: &'static str,
    },
    /// An `axial_model` that is not `inertial`, `seed` or `dead`.
    #[error("{item}: `axial_model` must be `inertial`, `seed` or `dead`, got `{value}`")]
    InvalidAxialModel {
        /// `model` (the top level) or the beam, e.g. "beam `core`".
        item: String,
        /// The value given.
        value: String,
    },
    /// A beam has no segment.
    #[error("beam `{beam}` has no segments")]
    EmptySegments {
        /// Beam name.
        beam: String,
    },
    /// A beam gives both a thrust and a segment axial force.
    #[error("beam `{beam}`: `thrust` and `axial_force` (segment {segment}) are both given")]
    ThrustAndAxialForce {
        /// Beam name.
        beam: String,
        /// 1-based segment.
        segment: usize,
    },
    /// An item names a beam that does not exist.
    #[error("{item}: unknown beam `{beam}`")]
    UnknownBeam {
        /// The item, e.g. "spring `k1`".
        item: String,
        /// The beam name given.
        beam: String,
    },
    /// An item names a spring that does not exist.
    #[error("{item}: unknown spring `{spring}` (only springs between two beams can be cut)")]
    UnknownSpring {
        /// The item.
        item: String,
        /// The spring name given.
        spring: String,
    },
    /// An attachment lies outside its beam.
    #[error("{item}: x = {} is outside beam `{beam}` (length {})", mstmm_elements::compact(*x), mstmm_elements::compact(*length))]
    OutsideBeam {
        /// The item.
        item: String,
        /// Beam name.
        beam: String,
        /// The position given.
        x: f64,
        /// The beam's length.
        length: f64,
    },
    /// An item names a rigid body that does not exist.
    #[error("{item}: unknown rigid body `{body}`")]
    UnknownBody {
        /// The item, e.g. "spring `k1`, end `a`".
        item: String,
        /// The body name given.
        body: String,
    },
    /// An item names a point that its rigid body does not have.
    #[error("{item}: rigid body `{body}` has no point `{point}`")]
    UnknownBodyPoint {
        /// The item.
        item: String,
        /// The body.
        body: String,
        /// The point name given.
        point: String,
    },
    /// Two points of one rigid body share a name.
    #[error("rigid body `{body}`: duplicate point name `{point}`")]
    DuplicateBodyPoint {
        /// The body.
        body: String,
        /// The name.
        point: String,
    },
    /// A spring end that is neither a beam point (`beam`, `x`) nor a body point (`body`,
    /// `point`), or both.
    #[error("{item}: {reason}")]
    InvalidAttachment {
        /// The item, e.g. "spring `k1`, end `b`".
        item: String,
        /// What is wrong.
        reason: String,
    },
    /// A number of a rigid body that is not physical.
    #[error("rigid body `{body}`: `{field}` must be {requirement}, got {}", mstmm_elements::compact(*value))]
    InvalidBody {
        /// The body.
        body: String,
        /// The field (`mass`, `inertia`, `mount_offset`, `points[k].offset`).
        field: String,
        /// What it must be.
        requirement: &'static str,
        /// The value given.
        value: f64,
    },
    /// A spring whose two ends move with one rigid body (two of its points, or a point and the
    /// beam point it is mounted at).
    #[error("spring `{spring}` joins rigid body `{body}` to itself or to its own mount point")]
    SpringWithinBody {
        /// Spring name.
        spring: String,
        /// The body.
        body: String,
    },
    /// A spring connects a point to itself.
    #[error("spring `{spring}` connects a point to itself")]
    SpringToSamePoint {
        /// Spring name.
        spring: String,
    },
    /// An element parameter is invalid.
    #[error("{item}: {source}")]
    Element {
        /// The item, e.g. "beam `core`, segment 2".
        item: String,
        /// The element error naming the parameter.
        source: ElementError,
    },
    /// The requested cuts do not open every loop exactly once.
    #[error("cuts: {reason}")]
    InvalidCuts {
        /// What is wrong.
        reason: String,
    },
    /// An input order override does not match the body's inputs.
    #[error("input order at {body}: {reason}")]
    InvalidInputOrder {
        /// The body label.
        body: String,
        /// What is wrong.
        reason: String,
    },
    /// The seed numbering needs the booster's structure.
    #[error("seed numbering: {reason}")]
    NotSeedBooster {
        /// What does not match.
        reason: String,
    },
}
