//! Invalid input gives a typed error naming the offending item, never a panic.

mod common;

use common::one_beam;
use mstmm_fem::{
    assemble, damped_frequencies, damped_frequencies_with_error, frequencies, frequencies_with_error, DofKind, FeBeam,
    FeBoundary, FeDampedOptions, FeError, FeModel, FeOptions, FeSegment, Item, Mesh, Modes, DAMPED_MAX_DOFS,
};

fn beam() -> FeBeam {
    FeBeam::uniform("main", FeBoundary::Free, FeBoundary::Free, 2.0, 10.0, 1.0, 0.0)
}

fn model_with(f: impl FnOnce(&mut FeModel)) -> FeModel {
    let mut m = FeModel::new();
    m.add_beam(beam());
    m.add_beam(FeBeam::uniform(
        "second",
        FeBoundary::Pinned,
        FeBoundary::Pinned,
        1.0,
        5.0,
        1.0,
        0.0,
    ));
    f(&mut m);
    m
}

#[track_caller]
fn err(model: &FeModel) -> FeError {
    frequencies(model, &FeOptions::default()).expect_err("must be rejected")
}

#[test]
fn empty_model_and_beams() {
    assert_eq!(err(&FeModel::new()), FeError::NoBeams);
    let m = model_with(|m| m.beams[1].segments.clear());
    assert_eq!(
        err(&m),
        FeError::NoSegments {
            beam: 1,
            name: "second".into()
        }
    );
}

#[test]
fn bad_segment_parameters_name_beam_segment_and_field() {
    type Setter = fn(&mut FeSegment);
    let cases: [(&str, Setter); 11] = [
        ("shear_stiffness", |s| s.shear_stiffness = 0.0),
        ("shear_stiffness", |s| s.shear_stiffness = f64::NAN),
        // Compression reaching κGA: shear buckling.
        ("shear_stiffness", |s| {
            *s = FeSegment {
                axial_force: -10.0,
                ..s.with_timoshenko(10.0, 0.0)
            }
        }),
        ("rotary_inertia", |s| s.rotary_inertia = -1.0),
        ("rotary_inertia", |s| s.rotary_inertia = f64::INFINITY),
        ("length", |s| s.length = 0.0),
        ("length", |s| s.length = f64::NAN),
        ("ei", |s| s.ei = -1.0),
        ("ei", |s| s.ei = f64::INFINITY),
        ("mass_per_length", |s| s.mass_per_length = -0.5),
        ("axial_force", |s| s.axial_force = f64::NAN),
    ];
    for (field, set) in cases {
        let m = model_with(|m| {
            m.beams[1].segments.push(FeSegment::new(0.5, 5.0, 1.0, 0.0));
            set(&mut m.beams[1].segments[1]);
        });
        match err(&m) {
            FeError::InvalidSegment {
                beam: 1,
                name,
                segment: 1,
                parameter,
                ..
            } => {
                assert_eq!(name, "second");
                assert_eq!(parameter, field);
            }
            other => panic!("{field}: unexpected {other:?}"),
        }
    }
}

#[test]
fn bad_attachments_name_the_item() {
    let m = model_with(|m| {
        m.add_spring((0, 1.0), (1, 1.5), 10.0);
    });
    assert!(matches!(err(&m), FeError::PointOutsideBeam { item: Item::Spring(0), beam: 1, x, .. } if x == 1.5));
    let m = model_with(|m| {
        m.add_ground_spring((0, 1.0), 1.0);
        m.add_ground_spring((7, 1.0), 1.0);
    });
    assert_eq!(
        err(&m),
        FeError::UnknownBeam {
            item: Item::GroundSpring(1),
            beam: 7,
            beams: 2
        }
    );
    let m = model_with(|m| {
        m.add_rotational_ground_spring((0, f64::NAN), 1.0);
    });
    assert!(matches!(
        err(&m),
        FeError::PointOutsideBeam {
            item: Item::RotationalGroundSpring(0),
            ..
        }
    ));
    let m = model_with(|m| {
        m.add_spring((0, 1.0), (1, 0.5), -3.0);
    });
    assert_eq!(
        err(&m),
        FeError::InvalidParameter {
            item: Item::Spring(0),
            parameter: "stiffness",
            value: -3.0
        }
    );
    let m = model_with(|m| {
        m.add_mass((0, 2.0), 1.0, f64::NAN);
    });
    assert!(matches!(
        err(&m),
        FeError::InvalidParameter {
            item: Item::Mass(0),
            parameter: "rotary_inertia",
            ..
        }
    ));
    // A point a rounding error beyond the end is accepted (clamped).
    let m = model_with(|m| {
        m.add_spring((0, 2.0 + 1e-13), (1, -1e-14), 10.0);
    });
    assert!(frequencies(&m, &FeOptions::default()).is_ok());
}

#[test]
fn bad_options() {
    let m = model_with(|_| {});
    for mesh in [
        Mesh::PerPiece(0),
        Mesh::MaxElementLength(0.0),
        Mesh::MaxElementLength(f64::NAN),
    ] {
        let e = frequencies(
            &m,
            &FeOptions {
                mesh,
                modes: Modes::Lowest(3),
            },
        )
        .expect_err("invalid mesh");
        assert!(matches!(e, FeError::InvalidMesh { .. }), "{e:?}");
    }
    let e = frequencies(
        &m,
        &FeOptions {
            mesh: Mesh::MaxElementLength(1e-9),
            modes: Modes::Lowest(3),
        },
    );
    assert!(matches!(e, Err(FeError::TooManyDofs { .. })), "{e:?}");
    let e = frequencies_with_error(
        &m,
        &FeOptions {
            mesh: Mesh::PerPiece(4),
            modes: Modes::Lowest(0),
        },
    );
    assert_eq!(e, Err(FeError::NoModesRequested));
}

#[test]
fn fully_constrained_and_massless() {
    let m = one_beam("cc", FeBoundary::Clamped, FeBoundary::Clamped, [1.0, 1.0, 1.0, 0.0]);
    let e = frequencies(
        &m,
        &FeOptions {
            mesh: Mesh::PerPiece(1),
            modes: Modes::All,
        },
    );
    assert_eq!(e, Err(FeError::NoDegreesOfFreedom));
    // A massless middle segment: the inner nodes have no mass.
    let mut m = FeModel::new();
    m.add_beam(FeBeam::new(
        "light",
        FeBoundary::Free,
        FeBoundary::Free,
        vec![
            FeSegment::new(1.0, 1.0, 1.0, 0.0),
            FeSegment::new(1.0, 1.0, 0.0, 0.0),
            FeSegment::new(1.0, 1.0, 1.0, 0.0),
        ],
    ));
    match frequencies(&m, &FeOptions::lowest(3, 4)) {
        Err(FeError::SingularMass { beam: 0, name, x, .. }) => {
            assert_eq!(name, "light");
            assert!(x > 1.0 && x < 2.0, "x = {x}");
        }
        other => panic!("unexpected {other:?}"),
    }
    // With one element the massless segment's nodes are shared with massive ones: fine.
    assert!(frequencies(&m, &FeOptions::lowest(3, 1)).is_ok());
}

#[test]
fn dof_lookup() {
    let m = model_with(|m| {
        m.add_spring((0, 0.5), (1, 0.25), 1.0);
    });
    let sys = assemble(&m, Mesh::PerPiece(2)).expect("assembles");
    assert!(sys.dof_index(0, 0.5, DofKind::Deflection).is_some());
    assert!(sys.dof_index(1, 0.0, DofKind::Deflection).is_none(), "pinned end");
    assert!(sys.dof_index(1, 0.0, DofKind::Rotation).is_some());
    assert!(sys.dof_index(0, 0.3, DofKind::Deflection).is_none(), "no node there");
    assert!(sys.dof_index(5, 0.0, DofKind::Deflection).is_none(), "no such beam");
    assert_eq!(sys.nodes(1).len(), 2 * 2 + 1);
}

#[test]
fn bad_follower_thrust_names_the_beam() {
    let m = model_with(|m| m.beams[1].follower_thrust = f64::NAN);
    let e = err(&m);
    assert!(
        matches!(e, FeError::InvalidFollower { beam: 1, ref name, .. } if name == "second"),
        "{e:?}"
    );
    assert!(e.to_string().contains("`follower_thrust` must be finite"), "{e}");
}

/// The rigid-body extensions: a spring end's arm, a ground spring's arm and a mass's
/// centre-of-mass offset must be finite, and the error names the item and the field.
#[test]
fn bad_arms_and_offsets_name_the_item() {
    type Add = fn(&mut FeModel);
    let cases: [(Add, Item, &str); 4] = [
        (
            |m| {
                m.add_spring_with_arms((0, 1.0), f64::NAN, (1, 0.5), 0.0, 1.0);
            },
            Item::Spring(0),
            "arm_a",
        ),
        (
            |m| {
                m.add_spring_with_arms((0, 1.0), 0.0, (1, 0.5), f64::INFINITY, 1.0);
            },
            Item::Spring(0),
            "arm_b",
        ),
        (
            |m| {
                m.add_ground_spring_with_arm((0, 1.0), f64::NEG_INFINITY, 1.0);
            },
            Item::GroundSpring(0),
            "arm",
        ),
        (
            |m| {
                m.add_offset_mass((0, 1.0), f64::NAN, 1.0, 0.0);
            },
            Item::Mass(0),
            "offset",
        ),
    ];
    for (add, item, field) in cases {
        let m = model_with(add);
        assert!(
            matches!(err(&m), FeError::InvalidParameter { item: i, parameter, .. } if i == item && parameter == field),
            "{field}: {:?}",
            err(&m)
        );
    }
}

/// Dashpots and loss factors: a negative or non-finite coefficient or loss factor, a non-finite
/// arm, a point outside its beam or on an unknown beam give an error naming the item and the
/// field, from the undamped and the damped solvers alike.
#[test]
fn bad_dampers_and_loss_factors_name_the_item() {
    type Add = fn(&mut FeModel);
    let cases: [(Add, Item, &str); 9] = [
        (
            |m| {
                m.add_spring_with_loss((0, 1.0), 0.0, (1, 0.5), 0.0, 1.0, -0.1);
            },
            Item::Spring(0),
            "loss_factor",
        ),
        (
            |m| {
                m.add_ground_spring_with_loss((0, 1.0), 0.0, 1.0, f64::NAN);
            },
            Item::GroundSpring(0),
            "loss_factor",
        ),
        (
            |m| {
                m.add_ground_spring((0, 1.0), 1.0);
                m.ground_springs[0] = m.ground_springs[0].with_loss_factor(f64::INFINITY);
            },
            Item::GroundSpring(0),
            "loss_factor",
        ),
        (
            |m| {
                m.add_dashpot((0, 1.0), (1, 0.5), -1.0);
            },
            Item::Dashpot(0),
            "coefficient",
        ),
        (
            |m| {
                m.add_dashpot((0, 1.0), (1, 0.5), 1.0);
                m.add_dashpot_with_arms((0, 1.0), f64::NAN, (1, 0.5), 0.0, 1.0);
            },
            Item::Dashpot(1),
            "arm_a",
        ),
        (
            |m| {
                m.add_dashpot_with_arms((0, 1.0), 0.0, (1, 0.5), f64::NEG_INFINITY, 1.0);
            },
            Item::Dashpot(0),
            "arm_b",
        ),
        (
            |m| {
                m.add_ground_dashpot((0, 1.0), f64::INFINITY);
            },
            Item::GroundDashpot(0),
            "coefficient",
        ),
        (
            |m| {
                m.add_ground_dashpot((0, 1.0), -0.5);
            },
            Item::GroundDashpot(0),
            "coefficient",
        ),
        (
            |m| {
                m.add_ground_dashpot_with_arm((0, 1.0), f64::NAN, 0.5);
            },
            Item::GroundDashpot(0),
            "arm",
        ),
    ];
    for (add, item, field) in cases {
        let m = model_with(add);
        for e in [err(&m), damped_err(&m)] {
            assert!(
                matches!(e, FeError::InvalidParameter { item: i, parameter, .. } if i == item && parameter == field),
                "{field}: {e:?}"
            );
            assert!(e.to_string().contains(&item.to_string()), "{e}");
        }
    }
    assert_eq!(Item::Dashpot(3).to_string(), "dashpot 3");
    assert_eq!(Item::GroundDashpot(0).to_string(), "ground dashpot 0");
    // Points: outside the beam, unknown beam.
    let m = model_with(|m| {
        m.add_dashpot((0, 1.0), (1, 1.5), 1.0);
    });
    assert!(matches!(
        damped_err(&m),
        FeError::PointOutsideBeam {
            item: Item::Dashpot(0),
            beam: 1,
            ..
        }
    ));
    let m = model_with(|m| {
        m.add_ground_dashpot((7, 0.5), 1.0);
    });
    assert!(matches!(
        damped_err(&m),
        FeError::UnknownBeam {
            item: Item::GroundDashpot(0),
            beam: 7,
            beams: 2
        }
    ));
}

#[track_caller]
fn damped_err(model: &FeModel) -> FeError {
    damped_frequencies(model, &FeDampedOptions::default()).expect_err("must be rejected")
}

/// The damped solvers' own refusals: no root asked for, a mesh beyond the dense limit, a
/// singular mass matrix naming the beam, an invalid mesh.
#[test]
fn damped_solver_refusals() {
    let mut m = model_with(|m| {
        m.add_ground_dashpot((0, 1.0), 1.0);
    });
    let zero = FeDampedOptions {
        mesh: Mesh::PerPiece(4),
        count: 0,
    };
    assert_eq!(damped_frequencies(&m, &zero), Err(FeError::NoModesRequested));
    assert_eq!(
        damped_frequencies_with_error(&m, &zero).unwrap_err(),
        FeError::NoModesRequested
    );
    let huge = FeDampedOptions {
        mesh: Mesh::PerPiece(400),
        count: 3,
    };
    assert!(matches!(
        damped_frequencies(&m, &huge),
        Err(FeError::TooManyDofs {
            limit: DAMPED_MAX_DOFS,
            ..
        })
    ));
    let bad_mesh = FeDampedOptions {
        mesh: Mesh::PerPiece(0),
        count: 3,
    };
    assert!(matches!(
        damped_frequencies(&m, &bad_mesh),
        Err(FeError::InvalidMesh { .. })
    ));
    m.beams[1].segments[0].mass_per_length = 0.0;
    assert!(matches!(
        damped_frequencies(&m, &FeDampedOptions::lowest(3, 4)),
        Err(FeError::SingularMass { beam: 1, ref name, .. }) if name == "second"
    ));
}
