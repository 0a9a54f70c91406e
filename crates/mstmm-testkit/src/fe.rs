//! The FE oracle's model of a validated MSTMM model, built from the same physical data only
//! (beams with their end conditions, resolved axial forces and axial-load model, springs,
//! point elements, dampers and loss factors), and the one agreement rule of the tests that compare against it.

use mstmm_elements::PointElement;
use mstmm_fem::{FeAxialModel, FeBeam, FeBoundary, FeModel, FePoint, FeSegment};
use mstmm_topology::{AxialModel, BoundaryCondition, ValidModel};

/// The FE model of `m`.
pub fn fe_model(m: &ValidModel) -> FeModel {
    let bc = |c: BoundaryCondition| match c {
        BoundaryCondition::Free => FeBoundary::Free,
        BoundaryCondition::Pinned => FeBoundary::Pinned,
        BoundaryCondition::Clamped => FeBoundary::Clamped,
        BoundaryCondition::Sliding => FeBoundary::Sliding,
    };
    let mut fe = FeModel::new();
    for b in &m.beams {
        let segs = b
            .segments
            .iter()
            .map(|s| {
                FeSegment::new(s.length(), s.ei(), s.mass_per_length(), s.axial_force())
                    .with_timoshenko(s.shear_stiffness().unwrap_or(f64::INFINITY), s.rotary_inertia())
            })
            .collect();
        // The axial-load model passes through: the FE keeps the matching boundary terms.
        let axial = match b.axial_model {
            AxialModel::Seed => FeAxialModel::Seed,
            AxialModel::Dead => FeAxialModel::Dead,
            AxialModel::Inertial => FeAxialModel::Inertial,
        };
        fe.add_beam(
            FeBeam::new(b.name.clone(), bc(b.start), bc(b.end), segs)
                .with_axial_model(axial, b.follower_thrust().unwrap_or(0.0)),
        );
    }
    for s in &m.springs {
        let (a, b) = (FePoint::new(s.a.beam, s.a.x), FePoint::new(s.b.beam, s.b.x));
        let d = s.element.damping();
        if s.element.stiffness() > 0.0 {
            fe.add_spring_with_loss(a, s.arm_a, b, s.arm_b, s.element.stiffness(), d.loss_factor);
        }
        if d.coefficient > 0.0 {
            fe.add_dashpot_with_arms(a, s.arm_a, b, s.arm_b, d.coefficient);
        }
    }
    for p in &m.points {
        let at = FePoint::new(p.at.beam, p.at.x);
        match p.element {
            PointElement::GroundSpring { stiffness, arm } => {
                fe.add_ground_spring_with_arm(at, arm, stiffness);
            }
            PointElement::DampedGroundSpring {
                stiffness,
                damping,
                arm,
            } => {
                if stiffness > 0.0 {
                    fe.add_ground_spring_with_loss(at, arm, stiffness, damping.loss_factor);
                }
                if damping.coefficient > 0.0 {
                    fe.add_ground_dashpot_with_arm(at, arm, damping.coefficient);
                }
            }
            PointElement::RotationalGroundSpring { stiffness } => {
                fe.add_rotational_ground_spring(at, stiffness);
            }
            PointElement::LumpedMass {
                mass,
                rotary_inertia,
                offset,
            } => {
                fe.add_offset_mass(at, offset, mass, rotary_inertia);
            }
        }
    }
    fe
}

/// The largest allowance of [`within`], relative to the reference frequency: whatever the two
/// error estimates say, two frequencies further apart than this do not agree.
pub const CAP: f64 = 1e-4;

/// The allowance of the agreement rule for `omega_ref` with the error estimates `error_tmm`
/// and `error_ref`: `3·(e_ref + e_tmm) + 1e-9·ω`, capped at [`CAP`]`·ω` — an estimate that
/// grows (a code that reports a large error) cannot widen it past the cap.
pub fn allowance(error_tmm: f64, error_ref: f64, omega_ref: f64) -> f64 {
    let w = omega_ref.abs();
    (3.0 * (error_ref + error_tmm) + 1e-9 * w).min(CAP * w)
}

/// The agreement rule: `|ω_tmm − ω_ref| ≤ `[`allowance`]`(e_tmm, e_ref, ω_ref)`, with the two
/// methods' own error estimates and the absolute cap [`CAP`].
///
/// ```
/// use mstmm_testkit::fe::within;
/// assert!(within(100.0 + 1e-8, 1e-9, 100.0, 1e-9));
/// // Large error estimates do not widen the allowance past 1e-4 relative.
/// assert!(!within(100.0 + 2e-2, 1.0, 100.0, 1.0));
/// ```
pub fn within(omega_tmm: f64, error_tmm: f64, omega_ref: f64, error_ref: f64) -> bool {
    (omega_tmm - omega_ref).abs() <= allowance(error_tmm, error_ref, omega_ref)
}
