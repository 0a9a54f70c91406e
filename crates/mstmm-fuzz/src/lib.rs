//! # mstmm-fuzz
//!
//! Test support for the robustness suite of MSTMM (`tests/` of this crate): hostile and
//! extreme inputs, and an extended-precision reference for the high modes.
//!
//! - [`mutate`]: mutated model files (from the example models and the documented snippets) and
//!   random text, for the model reader.
//! - [`generate`]: seeded structurally valid models whose numbers span many decades, and other
//!   valid analysis options for them.
//! - [`watchdog`]: a bounded fuzz loop that catches panics and reports hangs.
//! - [`fe`]: the FE oracle's model of a validated model, and the agreement rule.
//! - [`dd`] and [`reference`](mod@reference): double-double arithmetic and the natural
//!   frequencies of a model from its boundary-value problem assembled and factorised in
//!   double-double.
//!
//! ```
//! use mstmm_fuzz::reference::Reference;
//! use mstmm_topology::Model;
//!
//! // Pinned–pinned beam: ω₁ = (π/L)²·√(EI/m̄) = π² for L = EI = m̄ = 1.
//! let model = Model::from_json(r#"{"beams": [{"name": "b", "start": "pinned", "end": "pinned",
//!     "segments": [{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0}]}]}"#).unwrap();
//! let pi2 = std::f64::consts::PI.powi(2);
//! let mut r = Reference::new(&model, 2.0 * pi2);
//! let w = r.root_in(0.9 * pi2, 1.1 * pi2).expect("a sign change");
//! assert!((w / pi2 - 1.0).abs() < 4e-16);
//! ```

pub mod dd;
pub mod fe;
pub mod generate;
pub mod mutate;
pub mod reference;
pub mod watchdog;
