//! # mstmm-testkit
//!
//! Test support shared by the MSTMM crates (a dev-dependency only): what the tests and
//! benches of several crates need once.
//!
//! - [`fe`]: the FE oracle's ([`mstmm_fem`]) model of a validated model, and the one agreement
//!   rule `|ω − ω_ref| ≤ min(3·(e + e_ref) + 1e-9·ω, 1e-4·ω)` with an absolute cap.
//! - [`dd`]: double-double arithmetic and a double-double 4×4 matrix exponential.
//! - [`reference`](mod@reference): the natural frequencies of a model from its boundary-value
//!   problem assembled and factorised in double-double, roots by an Illinois iteration.
//! - [`roots`]: grid sign changes refined by bisection, and an Illinois iteration.
//! - [`spectra`]: closed-form frequency equations of uniform beams (Euler–Bernoulli, and the
//!   pinned–pinned Timoshenko beam's two branches) and Beal's beam.
//! - [`fixtures`]: small hand-written models the tests of several crates share.
//! - [`mass`]: segment mass tables and the trapezoid mass product of sampled mode shapes.
//! - [`models`]: one random-model generator, seeded ([`models::random_model`]) and as a
//!   proptest strategy whose failures shrink ([`models::model_strategy`]).
//! - [`random`]: log-uniform and uniform samples for seeded tests.
//! - [`bench`](mod@bench): median wall times for the bench binaries.
//!
//! ```
//! use mstmm_testkit::{fe::fe_model, spectra};
//! use mstmm_fem::{frequencies_with_error, FeOptions};
//! use mstmm_topology::Model;
//!
//! // A free–free beam through the FE bridge: two rigid-body modes, then (λL)² √(EI/m̄L⁴).
//! let model = Model::from_json(r#"{"beams": [{"name": "b", "start": "free", "end": "free",
//!     "segments": [{"length": 2.0, "EI": 3.0e4, "mass_per_length": 5.0}]}]}"#).unwrap();
//! let est = frequencies_with_error(&fe_model(&model), &FeOptions::lowest(3, 16)).unwrap();
//! let exact = spectra::omega(spectra::free_free_lambda(1), 2.0, 3.0e4, 5.0);
//! assert_eq!(est.zero_modes, 2);
//! let fe = est.modes[2];
//! assert!(mstmm_testkit::fe::within(fe.omega, fe.error, exact, 0.0));
//! ```

pub mod bench;
pub mod boosters;
pub mod dd;
pub mod fe;
pub mod fixtures;
pub mod mass;
pub mod models;
pub mod random;
pub mod reference;
pub mod roots;
pub mod spectra;
