//! Helpers shared by the solver's integration tests.

use mstmm_elements::PointElement;
use mstmm_fem::{FeAxialModel, FeBeam, FeBoundary, FeModel, FePoint, FeSegment};
use mstmm_topology::{AxialModel, BoundaryCondition, ValidModel};

/// The FE model of a validated MSTMM model (built from the same physical data only).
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
            .map(|s| FeSegment::new(s.length(), s.ei(), s.mass_per_length(), s.axial_force()))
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
        fe.add_spring(
            FePoint::new(s.a.beam, s.a.x),
            FePoint::new(s.b.beam, s.b.x),
            s.element.stiffness(),
        );
    }
    for p in &m.points {
        let at = FePoint::new(p.at.beam, p.at.x);
        match p.element {
            PointElement::GroundSpring { stiffness } => {
                fe.add_ground_spring(at, stiffness);
            }
            PointElement::RotationalGroundSpring { stiffness } => {
                fe.add_rotational_ground_spring(at, stiffness);
            }
            PointElement::LumpedMass { mass, rotary_inertia } => {
                fe.add_mass(at, mass, rotary_inertia);
            }
        }
    }
    fe
}
