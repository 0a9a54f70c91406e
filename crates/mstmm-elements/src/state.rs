//! State-vector layouts.
//!
//! A beam point carries `Z = [Y, Θ, M, Q]ᵀ` (the seed's Eq. 2: `Θ = Y'`, `M = EI·Y''`,
//! `Q = EI·Y'''`), a spring end carries `z = [Y, Q]ᵀ` (Eq. 5). The two are distinct types so
//! that a 2-state and a 4-state vector cannot be mixed up: their transfer matrices are
//! `Matrix4` and `Matrix2`, and nalgebra rejects a product of mismatched sizes at compile time.

use nalgebra::{Vector2, Vector4};

/// Index of `Y` in a beam state and in a spring state.
pub const Y: usize = 0;
/// Index of `Θ` in a beam state.
pub const THETA: usize = 1;
/// Index of `M` in a beam state.
pub const M: usize = 2;
/// Index of `Q` in a beam state.
pub const Q: usize = 3;
/// Index of `Q` in a spring state.
pub const SPRING_Q: usize = 1;

/// The state of a beam point, `[Y, Θ, M, Q]` in the global frame of its beam.
///
/// `M` and `Q` are the internal moment and shear of the section, positive-face convention:
/// they are the same numbers whichever way a transfer runs through the point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamState<T: nalgebra::Scalar = f64>(pub Vector4<T>);

/// The state of a spring end, `[Y, Q]`: displacement of the end and the spring force `Q`,
/// which is the force the spring exerts on the part attached at its *output* end (it exerts
/// `−Q` on the part at its input end).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringState<T: nalgebra::Scalar = f64>(pub Vector2<T>);

impl<T: nalgebra::Scalar + Copy> BeamState<T> {
    /// Builds a state from its four entries.
    pub fn new(y: T, theta: T, m: T, q: T) -> Self {
        Self(Vector4::new(y, theta, m, q))
    }
    /// Transverse displacement `Y`.
    pub fn y(&self) -> T {
        self.0[Y]
    }
    /// Rotation `Θ = Y'`.
    pub fn theta(&self) -> T {
        self.0[THETA]
    }
    /// Bending moment `M = EI·Y''`.
    pub fn m(&self) -> T {
        self.0[M]
    }
    /// Shear force `Q = EI·Y'''`.
    pub fn q(&self) -> T {
        self.0[Q]
    }
}

impl<T: nalgebra::Scalar + Copy> SpringState<T> {
    /// Builds a state from its two entries.
    pub fn new(y: T, q: T) -> Self {
        Self(Vector2::new(y, q))
    }
    /// Displacement `Y` of the spring end.
    pub fn y(&self) -> T {
        self.0[Y]
    }
    /// Spring force `Q`.
    pub fn q(&self) -> T {
        self.0[SPRING_Q]
    }
}

/// Which way a transfer runs along a beam.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Direction {
    /// From smaller to larger `x` (the beam's own axis).
    Along,
    /// From larger to smaller `x` (against the beam's axis; the seed's local frame `x̄ = −x`).
    Against,
}

impl Direction {
    /// `+1.0` along the axis, `−1.0` against it.
    pub fn sign(self) -> f64 {
        match self {
            Direction::Along => 1.0,
            Direction::Against => -1.0,
        }
    }
}
