//! # mstmm-fuzz
//!
//! Fuzzing for the robustness suite of MSTMM (`tests/` of this crate, and the cargo-fuzz
//! targets of `fuzz/`): hostile and extreme inputs. The references these tests compare
//! against (the FE bridge, the double-double reference) are in `mstmm-testkit`.
//!
//! - [`mutate`]: mutated model files (from the example models and the documented snippets) and
//!   random text, for the model reader.
//! - [`generate`]: seeded structurally valid models whose numbers span many decades, and other
//!   valid analysis options for them.
//! - [`watchdog`]: a bounded fuzz loop that catches panics and reports hangs.
//!
//! ```
//! use mstmm_fuzz::generate::structurally_valid;
//!
//! // Seeded: the same seed gives the same model.
//! let a = structurally_valid(&mut fastrand::Rng::with_seed(3));
//! let b = structurally_valid(&mut fastrand::Rng::with_seed(3));
//! assert_eq!(serde_json::to_string(&a).unwrap(), serde_json::to_string(&b).unwrap());
//! ```

pub mod generate;
pub mod mutate;
pub mod watchdog;
