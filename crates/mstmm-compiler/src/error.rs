//! Errors of the equation compiler.

use thiserror::Error;

/// The overall transfer equation could not be compiled.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum CompileError {
    /// A dummy body's blocks do not give as many relations as its ports need.
    #[error("component {component}: {equations} equation(s) for {relations} port relation(s)")]
    BodyBalance {
        /// Label of the body.
        component: String,
        /// Transfer, geometric and supplementary rows the body gives.
        equations: usize,
        /// Relations its ports need (entries minus physical unknowns of the junction).
        relations: usize,
    },
    /// After boundary conditions the reduced matrix is not square.
    #[error("part {part} (root {root}): {equations} equation(s) for {unknowns} unknown(s) after boundary conditions")]
    NotSquare {
        /// 1-based part.
        part: usize,
        /// Root boundary label.
        root: String,
        /// Rows.
        equations: usize,
        /// Unknowns.
        unknowns: usize,
    },
}
