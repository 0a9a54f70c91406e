//! # mstmm-topology
//!
//! Turns a model (beams, springs, point elements; [`Model`], read from JSON) into the tree that
//! MSTMM transfers along: beams are split at attachment points into beam pieces joined by
//! massless dummy bodies, springs become components, beam ends become boundaries. The
//! [`analyse`] step finds the connected parts, chooses a root per part, opens every
//! independent loop by a virtual cut between a dummy body and a spring (`E − V + parts` loops),
//! orients every component from the tips to the root and orders every body's inputs
//! (dominant first).
//!
//! ```
//! use mstmm_topology::{analyse, AnalysisOptions, Model};
//!
//! let json = r#"{
//!   "beams": [
//!     {"name": "upper", "start": "free", "end": "free",
//!      "segments": [{"length": 1.0, "EI": 166.67, "mass_per_length": 0.78}]},
//!     {"name": "lower", "start": "pinned", "end": "pinned",
//!      "segments": [{"length": 1.0, "EI": 166.67, "mass_per_length": 0.78, "axial_force": 666.68}]}
//!   ],
//!   "springs": [
//!     {"name": "k1", "stiffness": 16667.0, "a": {"beam": "upper", "x": 0.2}, "b": {"beam": "lower", "x": 0.2}},
//!     {"name": "k2", "stiffness": 16667.0, "a": {"beam": "upper", "x": 0.5}, "b": {"beam": "lower", "x": 0.5}},
//!     {"name": "k3", "stiffness": 16667.0, "a": {"beam": "upper", "x": 0.8}, "b": {"beam": "lower", "x": 0.8}}
//!   ]
//! }"#;
//! let analysis = analyse(Model::from_json(json)?, &AnalysisOptions::default())?;
//! assert_eq!(analysis.loops(), 2);       // three springs between two beams
//! assert_eq!(analysis.boundaries(), 8);  // 4 beam ends + 2 per cut
//! assert_eq!(analysis.unknowns(), 12);   // the seed's 12×12 reduced matrix
//! # Ok::<(), mstmm_topology::TopologyError>(())
//! ```

mod analysis;
mod dump;
mod error;
pub mod model;
mod seed;

pub use analysis::{
    analyse, fmt_x, Analysis, AnalysisOptions, Boundary, BoundaryKind, Component, ComponentKey, ComponentKind, Cut,
    Downstream, Follower, InputOrder, Numbering, Part, PortRef, Upstream,
};
pub use dump::{PartSummary, TopologySummary};
pub use error::TopologyError;
pub use model::{
    AxialModel, BeamEnd, BodyPointSpec, BoundaryCondition, CutRef, DamperSpec, EndRef, Model, RigidBody, RigidBodySpec,
    SpringAttachment, SpringEnd, Station, StationSpec, ValidModel,
};
pub use seed::seed_booster_options;
