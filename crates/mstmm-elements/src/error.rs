//! Typed errors for invalid element parameters.

use thiserror::Error;

/// `x` for a message: as written for ordinary magnitudes (`0.25`, `166.67`, `2.55e6` stays
/// `2550000`), in exponent form outside `[1e-5, 1e15)` (`1e308`, not 309 digits), and `0` for
/// both zeros (no `-0`).
pub fn compact(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if a.is_finite() && !(1e-5..1e15).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// An element could not be built because one of its parameters is invalid.
///
/// Every variant names the element kind, the parameter and the offending value, so that a
/// caller can point the user at the exact field of a model file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ElementError {
    /// A parameter is NaN or infinite where a finite number is required.
    #[error("{element}: parameter `{parameter}` must be finite, got {}", compact(*value))]
    NonFinite {
        /// Element kind, e.g. `"beam segment"`.
        element: &'static str,
        /// Parameter name as it appears in the model format, e.g. `"EI"`.
        parameter: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A parameter must be strictly positive (length, bending stiffness, spring stiffness).
    #[error("{element}: parameter `{parameter}` must be > 0, got {}", compact(*value))]
    NonPositive {
        /// Element kind.
        element: &'static str,
        /// Parameter name.
        parameter: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A parameter must be non-negative (mass, rotary inertia).
    #[error("{element}: parameter `{parameter}` must be >= 0, got {}", compact(*value))]
    Negative {
        /// Element kind.
        element: &'static str,
        /// Parameter name.
        parameter: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A Timoshenko segment's compression reaches its shear stiffness (`κGA + S ≤ 0`): the
    /// segment would buckle in shear, and its transfer matrix is undefined.
    #[error(
        "beam segment: compression {} reaches the shear stiffness `shear_stiffness` {} (shear buckling: kGA + S must be > 0)",
        compact(-*axial_force),
        compact(*shear_stiffness)
    )]
    ShearBuckling {
        /// `κGA`, N.
        shear_stiffness: f64,
        /// The axial force `S`, N (tension positive).
        axial_force: f64,
    },
    /// A dummy body was given no input port.
    #[error("dummy body: at least one input is required")]
    BodyWithoutInputs,
    /// Two ports of one dummy body claim the same side of the beam it sits on.
    #[error("dummy body: two ports on the {side} side of the beam")]
    DuplicateBeamSide {
        /// The side claimed twice.
        side: crate::Side,
    },
    /// The output needs a kinematic entry that no input carries.
    #[error("dummy body: output entry `{entry}` is carried by no input (extra unknown)")]
    MissingKinematicEntry {
        /// `"Y"` or `"Θ"`.
        entry: &'static str,
    },
    /// The arms of a body's ports do not match its ports: not one per input, not finite, or a
    /// non-zero arm on a beam port.
    #[error("dummy body: one finite arm per port is required, zero on beam ports")]
    ArmMismatch,
    /// A `Y` row between two spring inputs at different arms needs `Θ`, which neither carries.
    #[error(
        "dummy body: the `Y` row between spring inputs I{} and I{} at different arms needs `Θ` of a third input; make a beam side the dominant input",
        reference + 1,
        input + 1
    )]
    ArmWithoutRotation {
        /// 0-based reference input.
        reference: usize,
        /// 0-based further input.
        input: usize,
    },
}

pub(crate) fn finite(element: &'static str, parameter: &'static str, value: f64) -> Result<f64, ElementError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ElementError::NonFinite {
            element,
            parameter,
            value,
        })
    }
}

pub(crate) fn positive(element: &'static str, parameter: &'static str, value: f64) -> Result<f64, ElementError> {
    let value = finite(element, parameter, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ElementError::NonPositive {
            element,
            parameter,
            value,
        })
    }
}

pub(crate) fn non_negative(element: &'static str, parameter: &'static str, value: f64) -> Result<f64, ElementError> {
    let value = finite(element, parameter, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(ElementError::Negative {
            element,
            parameter,
            value,
        })
    }
}
