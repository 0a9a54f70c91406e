//! Every `ElementError` variant is produced, by every parameter of every constructor that can
//! produce it (NaN, ±∞, `≤ 0`, `< 0` as applicable), and its `Display` text names the element,
//! the parameter and the offending value. Valid boundary values (zero mass, zero rotary
//! inertia, compressive force, `K = +∞` for a link) are accepted.

use mstmm_elements::{thrust_axial_forces, BeamSegment, DummyBody, ElementError, Port, Side};
use mstmm_elements::{PointElement, TranslationalSpring};
use std::collections::BTreeSet;

/// The variant's name; exhaustive, so a new variant must be covered here (and below).
fn variant(e: &ElementError) -> &'static str {
    match e {
        ElementError::NonFinite { .. } => "NonFinite",
        ElementError::NonPositive { .. } => "NonPositive",
        ElementError::Negative { .. } => "Negative",
        ElementError::BodyWithoutInputs => "BodyWithoutInputs",
        ElementError::DuplicateBeamSide { .. } => "DuplicateBeamSide",
        ElementError::MissingKinematicEntry { .. } => "MissingKinematicEntry",
        ElementError::ArmMismatch => "ArmMismatch",
        ElementError::ArmWithoutRotation { .. } => "ArmWithoutRotation",
        ElementError::ShearBuckling { .. } => "ShearBuckling",
    }
}

const ALL_VARIANTS: [&str; 9] = [
    "ArmMismatch",
    "ArmWithoutRotation",
    "ShearBuckling",
    "NonFinite",
    "NonPositive",
    "Negative",
    "BodyWithoutInputs",
    "DuplicateBeamSide",
    "MissingKinematicEntry",
];

const NON_FINITE: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

/// Checks a parameter error: the variant, the element and parameter names, the value (NaN
/// compares by `is_nan`) and that the message contains all three.
#[track_caller]
fn check_parameter_error(
    result: Result<impl std::fmt::Debug, ElementError>,
    want_variant: &str,
    want_element: &str,
    want_parameter: &str,
    want_value: f64,
    seen: &mut BTreeSet<&'static str>,
) {
    let err = result.expect_err("an invalid parameter must be rejected");
    seen.insert(variant(&err));
    assert_eq!(variant(&err), want_variant, "{err:?}");
    let (element, parameter, value) = match &err {
        ElementError::NonFinite {
            element,
            parameter,
            value,
        }
        | ElementError::NonPositive {
            element,
            parameter,
            value,
        }
        | ElementError::Negative {
            element,
            parameter,
            value,
        } => (*element, *parameter, *value),
        other => panic!("not a parameter error: {other:?}"),
    };
    assert_eq!(element, want_element);
    assert_eq!(parameter, want_parameter);
    assert!(
        value == want_value || (value.is_nan() && want_value.is_nan()),
        "value {value} vs {want_value}"
    );
    let text = err.to_string();
    assert!(text.contains(want_element), "`{text}` does not name the element");
    assert!(
        text.contains(&format!("`{want_parameter}`")),
        "`{text}` does not name the parameter"
    );
    // (Both zeros print as `0`, a message never shows `-0`; magnitudes outside [1e-5, 1e15)
    // in exponent form, not hundreds of digits: issue 18.)
    let a = want_value.abs();
    let shown = if want_value == 0.0 {
        "0".to_string()
    } else if a.is_finite() && !(1e-5..1e15).contains(&a) {
        format!("{want_value:e}")
    } else {
        format!("{want_value}")
    };
    assert!(
        text.contains(&format!("got {shown}")),
        "`{text}` does not show the value"
    );
}

/// Non-finite → `NonFinite`, then each of `bad` → `variant`, for one parameter.
#[track_caller]
fn check_parameter<T: std::fmt::Debug>(
    build: impl Fn(f64) -> Result<T, ElementError>,
    element: &str,
    parameter: &str,
    bad: &[f64],
    variant_for_bad: &str,
    seen: &mut BTreeSet<&'static str>,
) {
    for v in NON_FINITE {
        check_parameter_error(build(v), "NonFinite", element, parameter, v, seen);
    }
    for &v in bad {
        check_parameter_error(build(v), variant_for_bad, element, parameter, v, seen);
    }
}

#[test]
fn every_variant_is_produced_with_a_message_naming_parameter_and_value() {
    let mut seen = BTreeSet::new();
    let beam = "beam segment";

    let (lumped, ok) = ("lumped mass", BeamSegment::new(1.0, 1.0, 1.0, 0.0).unwrap());
    type Build<'a> = &'a dyn Fn(f64) -> Result<(), ElementError>;
    // Per parameter: how it is built from the value, the element and parameter named, the
    // values besides the non-finite ones that are refused, and how.
    #[rustfmt::skip]
    let parameters: [(Build, &str, &str, &[f64], &str); 18] = [
        // BeamSegment::new(length, EI, mass_per_length, axial_force), and its `with_` copies.
        (&|v| BeamSegment::new(v, 1.0, 1.0, 0.0).map(drop), beam, "length", &[0.0, -0.0, -2.5], "NonPositive"),
        (&|v| BeamSegment::new(1.0, v, 1.0, 0.0).map(drop), beam, "EI", &[0.0, -1e6], "NonPositive"),
        (&|v| BeamSegment::new(1.0, 1.0, v, 0.0).map(drop), beam, "mass_per_length", &[-1e-300, -3.0], "Negative"),
        (&|v| BeamSegment::new(1.0, 1.0, 1.0, v).map(drop), beam, "axial_force", &[], "NonFinite"),
        (&|v| ok.with_length(v).map(drop), beam, "length", &[0.0, -1.0], "NonPositive"),
        (&|v| ok.with_axial_force(v).map(drop), beam, "axial_force", &[], "NonFinite"),
        // with_timoshenko(shear_stiffness, rotary_inertia).
        (&|v| ok.with_timoshenko(Some(v), 0.0).map(drop), beam, "shear_stiffness", &[0.0, -1.0], "NonPositive"),
        (&|v| ok.with_timoshenko(None, v).map(drop), beam, "rotary_inertia", &[-1e-9], "Negative"),
        // Point elements.
        (&|v| PointElement::ground_spring(v).map(drop), "ground spring", "stiffness", &[0.0, -1.0], "NonPositive"),
        (&|v| PointElement::rotational_ground_spring(v).map(drop), "rotational spring", "stiffness", &[0.0, -1.0], "NonPositive"),
        (&|v| PointElement::lumped_mass(v, 0.0).map(drop), lumped, "mass", &[-1.0], "Negative"),
        (&|v| PointElement::lumped_mass(1.0, v).map(drop), lumped, "rotary_inertia", &[-1.0], "Negative"),
        // Rigid bodies: the centre-of-mass offset and a ground spring's arm (any finite value).
        (&|v| PointElement::offset_mass(1.0, 1.0, v).map(drop), lumped, "offset", &[], "NonFinite"),
        (&|v| PointElement::offset_mass(v, 1.0, 0.5).map(drop), lumped, "mass", &[-1.0], "Negative"),
        (&|v| PointElement::ground_spring_with_arm(1.0, v).map(drop), "ground spring", "arm", &[], "NonFinite"),
        // Thrust (Eq. 6): the thrust, each segment's length and mass (a massless beam below).
        (&|v| thrust_axial_forces(&[(1.0, 1.0)], v).map(drop), "thrust", "thrust", &[], "NonFinite"),
        (&|v| thrust_axial_forces(&[(1.0, 1.0), (v, 1.0)], 10.0).map(drop), beam, "length", &[0.0, -1.0], "NonPositive"),
        (&|v| thrust_axial_forces(&[(1.0, 1.0), (1.0, v)], 10.0).map(drop), beam, "mass_per_length", &[-1.0], "Negative"),
    ];
    for (build, element, parameter, bad, variant_for_bad) in parameters {
        check_parameter(build, element, parameter, bad, variant_for_bad, &mut seen);
    }
    assert!(
        BeamSegment::new(1.0, 1.0, 0.0, -5.0).is_ok(),
        "massless, compressed segment is valid"
    );
    assert!(PointElement::lumped_mass(0.0, 0.0).is_ok());

    // Shear buckling: a Timoshenko segment whose compression reaches κGA, built either way.
    let compressed = BeamSegment::new(1.0, 1.0, 1.0, -250.0).unwrap();
    let shear_soft = ok.with_timoshenko(Some(100.0), 0.5).unwrap();
    for (result, g, s) in [
        (compressed.with_timoshenko(Some(250.0), 0.0), 250.0, -250.0),
        (shear_soft.with_axial_force(-100.5), 100.0, -100.5),
    ] {
        let err = result.unwrap_err();
        assert_eq!(
            err,
            ElementError::ShearBuckling {
                shear_stiffness: g,
                axial_force: s
            }
        );
        let text = err.to_string();
        assert!(
            text.contains("shear_stiffness") && text.contains(&format!("{}", -s)),
            "{text}"
        );
        seen.insert(variant(&err));
    }
    assert!(compressed.with_timoshenko(Some(250.1), 0.0).is_ok());
    assert!(shear_soft.with_axial_force(-99.9).is_ok());

    // TranslationalSpring::new(K): +∞ is a rigid link, −∞ and NaN are not finite.
    for (v, want) in [
        (f64::NAN, "NonFinite"),
        (f64::NEG_INFINITY, "NonFinite"),
        (0.0, "NonPositive"),
        (-10.0, "NonPositive"),
    ] {
        check_parameter_error(TranslationalSpring::new(v), want, "spring", "stiffness", v, &mut seen);
    }
    assert!(TranslationalSpring::new(f64::INFINITY).is_ok());

    // A massless beam under thrust.
    check_parameter_error(
        thrust_axial_forces(&[(1.0, 0.0), (2.0, 0.0)], 10.0),
        "NonPositive",
        "thrust",
        "beam mass",
        0.0,
        &mut seen,
    );

    // Dummy bodies.
    let err = DummyBody::new(Port::Spring, vec![]).unwrap_err();
    assert_eq!(err, ElementError::BodyWithoutInputs);
    assert!(err.to_string().contains("at least one input"), "{err}");
    seen.insert(variant(&err));
    for (output, inputs, side) in [
        (Port::Beam(Side::After), vec![Port::Beam(Side::After)], Side::After),
        (
            Port::Beam(Side::Before),
            vec![Port::Spring, Port::Beam(Side::Before)],
            Side::Before,
        ),
        (
            Port::Spring,
            vec![Port::Beam(Side::After), Port::Beam(Side::After)],
            Side::After,
        ),
        (
            Port::Spring,
            vec![Port::Beam(Side::Before), Port::Spring, Port::Beam(Side::Before)],
            Side::Before,
        ),
    ] {
        let err = DummyBody::new(output, inputs.clone()).unwrap_err();
        assert_eq!(err, ElementError::DuplicateBeamSide { side }, "{output:?} ← {inputs:?}");
        assert!(err.to_string().contains(&format!("{side} side")), "{err}");
        seen.insert(variant(&err));
    }
    for output in [Port::Beam(Side::After), Port::Beam(Side::Before)] {
        let err = DummyBody::new(output, vec![Port::Spring, Port::Spring]).unwrap_err();
        assert_eq!(err, ElementError::MissingKinematicEntry { entry: "Θ" });
        assert!(err.to_string().contains("`Θ`"), "{err}");
        seen.insert(variant(&err));
    }

    // Arms: one per input, finite, zero on beam ports; a Y row between two spring inputs at
    // different arms with Θ only at a third input.
    let (after, before) = (Port::Beam(Side::After), Port::Beam(Side::Before));
    for (out_arm, inputs, arms) in [
        (0.0, vec![before, Port::Spring], vec![0.0]),
        (0.0, vec![before, Port::Spring], vec![0.0, f64::NAN]),
        (0.0, vec![before, Port::Spring], vec![1.0, 0.0]),
        (f64::INFINITY, vec![before, Port::Spring], vec![0.0, 0.0]),
    ] {
        let err = DummyBody::with_arms(after, out_arm, inputs, arms).unwrap_err();
        assert_eq!(err, ElementError::ArmMismatch);
        assert!(err.to_string().contains("arm"), "{err}");
        seen.insert(variant(&err));
    }
    let err = DummyBody::with_arms(
        after,
        0.0,
        vec![Port::Spring, Port::Spring, before],
        vec![0.5, 1.5, 0.0],
    )
    .unwrap_err();
    assert_eq!(err, ElementError::ArmWithoutRotation { reference: 0, input: 1 });
    assert!(err.to_string().contains("I1 and I2"), "{err}");
    seen.insert(variant(&err));
    // The same springs at one arm need no Θ in their row.
    assert!(DummyBody::with_arms(
        after,
        0.0,
        vec![Port::Spring, Port::Spring, before],
        vec![0.5, 0.5, 0.0]
    )
    .is_ok());
    // An output spring at an arm with only springs as inputs has no Θ for its Y.
    let err = DummyBody::with_arms(Port::Spring, 1.0, vec![Port::Spring], vec![0.0]).unwrap_err();
    assert_eq!(err, ElementError::MissingKinematicEntry { entry: "Θ" });

    let want: BTreeSet<&str> = ALL_VARIANTS.into_iter().collect();
    assert_eq!(seen, want, "every variant produced");
}
