//! The massless dummy body: a rigid junction of zero size at a beam point, with any number of
//! input ports and one output port (the seed's Appendix Eqs. 14–19; derived in
//! `docs/theory.md`, since the appendix is not part of the specification).
//!
//! # Physics
//! The body sits at `x₀` on one beam. Its ports are the beam piece before it (`x < x₀`), the
//! piece after it (`x > x₀`), and springs. Compatibility: every port has the body's `Y`, every
//! beam port its `Θ`. Equilibrium, with `q_s` the force spring `s` exerts on the body
//! (`+Q` of a spring whose output end is the body, `−Q` of one whose input end is the body):
//! `Q_after − Q_before = Σ q_s` and `M_after = M_before`.
//!
//! # Blocks
//! - `U_{j,Ik}` (transfer): `Z_O = Σ_k U_{j,Ik} Z_{Ik}`. `Y_O` comes from the dominant input
//!   `I₁`; `Θ_O` from the first input that carries a rotation (a beam port — when `I₁` is a
//!   spring, as in the seed's body 2, `Θ` comes from the beam input); `M_O` from the opposite
//!   beam port; `Q_O` from the balance above.
//! - `H_{j,Ik}` (geometric): for each kinematic entry, each further input that carries it
//!   equals the first input that carries it: `−H_{j,Ia} Z_{Ia} + H_{j,Ir} Z_{Ir} = 0`.
//! - `E_{j,Ik}` (supplementary): when the output is a spring it cannot carry a moment, so
//!   `M_before = M_after` must be stated separately: `−E_{j,Ia} Z_{Ia} + E_{j,Ib} Z_{Ib} = 0`.
//!
//! # Spring ports at arms
//! [`DummyBody::with_arms`]: a spring port may sit at a point of a rigid body mounted at the
//! beam point, at an axial arm `a`: its `Y` is `Y + a·Θ` and its force adds the couple `a·q`
//! (`M_after − M_before = −Σ a·q`); the blocks gain the arm terms (`docs/theory.md` §4.1).

use crate::error::ElementError;
use crate::state::{M, Q, SPRING_Q, THETA, Y};
use nalgebra::Matrix4;
use std::fmt;

/// Side of a beam port relative to the body on that beam.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    /// The beam piece at `x < x₀` (towards the beam's start).
    Before,
    /// The beam piece at `x > x₀` (towards the beam's end).
    After,
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Side::Before => "before",
            Side::After => "after",
        })
    }
}

/// The kind of state a port carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Port {
    /// A beam piece (4-state `[Y, Θ, M, Q]`) on the given side of the body.
    Beam(Side),
    /// A spring end (2-state `[Y, Q]`).
    Spring,
}

impl Port {
    /// Number of state entries: 4 for a beam port, 2 for a spring port.
    pub fn dim(&self) -> usize {
        match self {
            Port::Beam(_) => 4,
            Port::Spring => 2,
        }
    }
    /// Index of `Θ` in this port's state, if it carries one.
    fn theta(&self) -> Option<usize> {
        match self {
            Port::Beam(_) => Some(THETA),
            Port::Spring => None,
        }
    }
}

/// A constant block of `rows × cols` stored in the top-left corner of a 4×4 matrix (the rest
/// is zero), so that products of blocks of mixed sizes need no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Block {
    /// Number of rows in use.
    pub rows: usize,
    /// Number of columns in use.
    pub cols: usize,
    /// The entries, zero outside `rows × cols`.
    pub data: Matrix4<f64>,
}

impl Block {
    /// A zero block of the given size.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            data: Matrix4::zeros(),
        }
    }
    /// Entry `(i, j)`.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.data[(i, j)]
    }
}

/// One geometric equation group (rows of `G`): `−H_{j,Ia} Z_{Ia} + H_{j,Ir} Z_{Ir} = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometricEquation {
    /// Index `a` of the reference input (the first input that carries the entries).
    pub reference: usize,
    /// Index `r` of the further input.
    pub input: usize,
    /// Entry names of the rows (`"Y"`, `"Θ"`).
    pub entries: Vec<&'static str>,
    /// `H_{j,Ia}`: selects the entries from the reference input's state.
    pub h_reference: Block,
    /// `H_{j,Ir}`: selects the entries from the further input's state.
    pub h_input: Block,
}

/// One supplementary equation (a row of `S`): `Σ sign_k E_{j,Ik} Z_{Ik} = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct SupplementaryEquation {
    /// Entry balanced (`"M"`).
    pub entry: &'static str,
    /// `(input index, sign, E_{j,Ik})`.
    pub terms: Vec<(usize, f64, Block)>,
}

/// A massless rigid junction with its output port and ordered input ports (dominant first).
///
/// A spring port may sit at an **arm** `a` (m, along the beam's `+x`) from the beam point: the
/// spring end is then a point of a rigid body mounted at the beam point, with `Y_s = Y + a·Θ`,
/// and its force `q` on the body acts on the beam as the force `q` and the couple `a·q`
/// (`docs/theory.md` §4.1). Beam ports have no arm. With every arm zero the blocks are those
/// of the plain junction exactly.
#[derive(Debug, Clone, PartialEq)]
pub struct DummyBody {
    output: Port,
    inputs: Vec<Port>,
    output_arm: f64,
    arms: Vec<f64>,
    blocks: Vec<Block>,
}

impl DummyBody {
    /// A body with `output` and `inputs` (the first is the dominant input `I₁`).
    ///
    /// # Errors
    /// [`ElementError::BodyWithoutInputs`], [`ElementError::DuplicateBeamSide`] if two ports
    /// are the same beam side, [`ElementError::MissingKinematicEntry`] if the output is a beam
    /// and no input carries a rotation.
    pub fn new(output: Port, inputs: Vec<Port>) -> Result<Self, ElementError> {
        let arms = vec![0.0; inputs.len()];
        Self::with_arms(output, 0.0, inputs, arms)
    }

    /// A body whose spring ports sit at arms: `output_arm` for the output port and `arms[k]`
    /// for input `k` (m along the beam's `+x` from the beam point; 0 for a beam port).
    ///
    /// The blocks generalise those of [`new`](Self::new) (which is `with_arms` with every arm
    /// zero, bit for bit): `Y` of a spring port is `Y + a·Θ`, a spring force `q` at arm `a`
    /// adds the couple `a·q` to the moment balance.
    ///
    /// # Errors
    /// Those of [`new`](Self::new); [`ElementError::ArmMismatch`] if `arms` does not have one
    /// entry per input, an arm is not finite or a beam port has a non-zero arm;
    /// [`ElementError::MissingKinematicEntry`] if a non-zero arm needs `Θ` and no input
    /// carries it; [`ElementError::ArmWithoutRotation`] for a `Y` row between two spring inputs
    /// of different arms when neither carries `Θ` (the dominant input is a spring and the row
    /// needs `Θ` of a third input).
    pub fn with_arms(output: Port, output_arm: f64, inputs: Vec<Port>, arms: Vec<f64>) -> Result<Self, ElementError> {
        if inputs.is_empty() {
            return Err(ElementError::BodyWithoutInputs);
        }
        if arms.len() != inputs.len()
            || std::iter::once((&output, &output_arm))
                .chain(inputs.iter().zip(&arms))
                .any(|(p, a)| !a.is_finite() || (matches!(p, Port::Beam(_)) && *a != 0.0))
        {
            return Err(ElementError::ArmMismatch);
        }
        let mut seen = Vec::new();
        for p in std::iter::once(&output).chain(&inputs) {
            if let Port::Beam(side) = p {
                if seen.contains(side) {
                    return Err(ElementError::DuplicateBeamSide { side: *side });
                }
                seen.push(*side);
            }
        }
        let theta_input = inputs.iter().position(|p| p.theta().is_some());
        let mut blocks: Vec<Block> = inputs.iter().map(|p| Block::zeros(output.dim(), p.dim())).collect();
        // Y_O from the dominant input: Y_O = Y_I1 + (a_O − a_1)·Θ.
        blocks[0].data[(Y, Y)] = 1.0;
        let lever = output_arm - arms[0];
        if lever != 0.0 {
            let t = theta_input.ok_or(ElementError::MissingKinematicEntry { entry: "Θ" })?;
            blocks[t].data[(Y, THETA)] += lever;
        }
        match output {
            Port::Beam(out_side) => {
                let k = theta_input.ok_or(ElementError::MissingKinematicEntry { entry: "Θ" })?;
                blocks[k].data[(THETA, THETA)] = 1.0;
                // Q_O = Q_before + Σq (output after) or Q_after − Σq (output before); the
                // couples a·q enter M_O with the opposite sign (M_after = M_before − Σ a·q).
                let spring_sign = if out_side == Side::After { 1.0 } else { -1.0 };
                for ((p, b), &a) in inputs.iter().zip(blocks.iter_mut()).zip(&arms) {
                    match p {
                        Port::Beam(_) => {
                            b.data[(M, M)] = 1.0;
                            b.data[(Q, Q)] = 1.0;
                        }
                        Port::Spring => {
                            b.data[(Q, SPRING_Q)] = spring_sign;
                            if a != 0.0 {
                                b.data[(M, SPRING_Q)] = -spring_sign * a;
                            }
                        }
                    }
                }
            }
            Port::Spring => {
                // q_O = Q_before − Q_after + Σ q_inputs.
                for (p, b) in inputs.iter().zip(blocks.iter_mut()) {
                    b.data[(SPRING_Q, p.dim() - 1)] = match p {
                        Port::Beam(Side::Before) | Port::Spring => 1.0,
                        Port::Beam(Side::After) => -1.0,
                    };
                }
            }
        }
        let body = Self {
            output,
            inputs,
            output_arm,
            arms,
            blocks,
        };
        // A Y row between two springs of different arms would need Θ of a third input.
        body.geometric_equations_checked()?;
        Ok(body)
    }

    /// The output port.
    pub fn output(&self) -> Port {
        self.output
    }
    /// The input ports, dominant first.
    pub fn inputs(&self) -> &[Port] {
        &self.inputs
    }
    /// `U_{j,Ik}`: the transfer block of input `k` (0-based), `dim(O) × dim(Ik)`.
    pub fn transfer_block(&self, k: usize) -> &Block {
        &self.blocks[k]
    }

    /// The arm of input `k` (0 for a beam port).
    pub fn arm(&self, k: usize) -> f64 {
        self.arms[k]
    }
    /// The arm of the output port (0 for a beam port).
    pub fn output_arm(&self) -> f64 {
        self.output_arm
    }
    /// Whether any port sits at a non-zero arm.
    pub fn has_arms(&self) -> bool {
        self.output_arm != 0.0 || self.arms.iter().any(|&a| a != 0.0)
    }

    /// The geometric equations, grouped by (reference input, further input), ordered by the
    /// further input, then the reference. A `Y` row of a spring at arm `a` states the beam
    /// point's `Y_s − a·Θ`: `Y_r − a_r·Θ = Y_a − a_a·Θ`, with `Θ` of whichever of the two
    /// inputs is a beam port.
    pub fn geometric_equations(&self) -> Vec<GeometricEquation> {
        self.geometric_equations_checked()
            .expect("checked when the body was built")
    }

    fn geometric_equations_checked(&self) -> Result<Vec<GeometricEquation>, ElementError> {
        let mut rows: Vec<(usize, usize, &'static str, usize, usize)> = Vec::new();
        let y_first = 0;
        for (r, _) in self.inputs.iter().enumerate().skip(1) {
            rows.push((r, y_first, "Y", Y, Y));
        }
        let theta_carriers: Vec<usize> = (0..self.inputs.len())
            .filter(|&k| self.inputs[k].theta().is_some())
            .collect();
        if let Some((&first, rest)) = theta_carriers.split_first() {
            for &r in rest {
                rows.push((r, first, "Θ", THETA, THETA));
            }
        }
        rows.sort_by_key(|&(r, a, _, i, _)| (r, a, i));
        let mut out: Vec<GeometricEquation> = Vec::new();
        for (r, a, name, ia, ir) in rows {
            if !matches!(out.last(), Some(g) if g.input == r && g.reference == a) {
                out.push(GeometricEquation {
                    reference: a,
                    input: r,
                    entries: Vec::new(),
                    h_reference: Block::zeros(0, self.inputs[a].dim()),
                    h_input: Block::zeros(0, self.inputs[r].dim()),
                });
            }
            let g = out.last_mut().expect("just pushed");
            let row = g.entries.len();
            g.entries.push(name);
            g.h_reference.data[(row, ia)] = 1.0;
            g.h_reference.rows += 1;
            g.h_input.data[(row, ir)] = 1.0;
            g.h_input.rows += 1;
            // −(Y_a + (a_r − a_a)·Θ) + Y_r = 0 with Θ of the reference, or
            // −Y_a + Y_r + (a_a − a_r)·Θ = 0 with Θ of the further input.
            let lever = self.arms[r] - self.arms[a];
            if name == "Y" && lever != 0.0 {
                if self.inputs[a].theta().is_some() {
                    g.h_reference.data[(row, THETA)] = lever;
                } else if self.inputs[r].theta().is_some() {
                    g.h_input.data[(row, THETA)] = -lever;
                } else {
                    return Err(ElementError::ArmWithoutRotation { reference: a, input: r });
                }
            }
        }
        Ok(out)
    }

    /// The supplementary equations: the moment balance `M_before = M_after` when the output is
    /// a spring (which carries no moment); `M = 0` if only one beam port is an input.
    pub fn supplementary_equations(&self) -> Vec<SupplementaryEquation> {
        if self.output != Port::Spring {
            return Vec::new();
        }
        let beams: Vec<usize> = (0..self.inputs.len())
            .filter(|&k| matches!(self.inputs[k], Port::Beam(_)))
            .collect();
        if beams.is_empty() {
            return Vec::new();
        }
        let mut e = Block::zeros(1, 4);
        e.data[(0, M)] = 1.0;
        let mut terms = if beams.len() == 1 {
            vec![(beams[0], 1.0, e)]
        } else {
            vec![(beams[0], -1.0, e), (beams[1], 1.0, e)]
        };
        if self.has_arms() {
            // The moment balance about the beam point, with the couples of the spring forces:
            // R = M_after − M_before + Σ_in (a_s − a_O)·q_s − a_O·(Q_before − Q_after) = 0
            // (the output spring's force q_O = Q_before − Q_after + Σ q_s eliminated), scaled
            // by `s` so that the beam terms keep their signs and `M` entries above.
            let m_coef = |k: usize| {
                if self.inputs[k] == Port::Beam(Side::After) {
                    1.0
                } else {
                    -1.0
                }
            };
            let s = terms[0].1 / m_coef(beams[0]);
            let a_o = self.output_arm;
            for (k, sign, block) in terms.iter_mut() {
                if a_o != 0.0 {
                    // Q_before enters R with −a_O, Q_after with +a_O.
                    block.data[(0, Q)] = s * m_coef(*k) * a_o / *sign;
                }
            }
            for k in 0..self.inputs.len() {
                let lever = self.arms[k] - a_o;
                if self.inputs[k] == Port::Spring && lever != 0.0 {
                    let mut e = Block::zeros(1, 2);
                    e.data[(0, SPRING_Q)] = s * lever;
                    terms.push((k, 1.0, e));
                }
            }
            terms.sort_by_key(|t| t.0);
        }
        vec![SupplementaryEquation { entry: "M", terms }]
    }
}
