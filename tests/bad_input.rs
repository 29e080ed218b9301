//! Bad input is rejected with an error naming the cause; the state is neither advanced nor
//! corrupted (a later good step gives exactly what it would have given).

use multicontact_com::generator::params::{ParamError, Params};
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Generator, GeneratorError, StepError, StepInput};

fn walking() -> Generator {
    let mut g = Generator::new(Params::default(), Plan::default_plan()).unwrap();
    for _ in 0..400 {
        g.step(&StepInput::default()).unwrap();
    }
    g
}

/// `bad` is refused with an error for which `check` holds, and leaves `g` as it was.
fn refused(bad: StepInput, check: impl Fn(&StepError) -> bool) {
    let mut g = walking();
    let reference = g.clone();
    let before = *g.output();
    let err = g.step(&bad).unwrap_err();
    assert!(check(&err), "unexpected error: {err}");
    assert_eq!(g.time(), reference.time());
    assert_eq!(*g.output(), before);
    // The next good step is bit-identical to one from the untouched copy.
    let mut r = reference;
    let good = StepInput::default();
    for _ in 0..50 {
        assert_eq!(*g.step(&good).unwrap(), *r.step(&good).unwrap());
    }
}

#[test]
fn nan_force_names_the_limb() {
    let mut bad = StepInput::default();
    bad.wrench[3].force.y = f64::NAN;
    refused(bad, |e| {
        let s = e.to_string();
        matches!(
            e,
            StepError::NonFinite {
                limb: "right_hand",
                component: "force.y",
                ..
            }
        ) && s.contains("right_hand")
    });
}

#[test]
fn infinite_moment_names_the_limb() {
    let mut bad = StepInput::default();
    bad.wrench[0].moment.z = f64::NEG_INFINITY;
    refused(bad, |e| {
        matches!(
            e,
            StepError::NonFinite {
                limb: "left_foot",
                component: "moment.z",
                ..
            }
        )
    });
}

#[test]
fn small_negative_noise_within_the_threshold_is_accepted() {
    let mut g = walking();
    let mut input = StepInput {
        contact_sensing: true,
        ..StepInput::default()
    };
    input.wrench[1].force.z = -0.5 * g.params().contact_threshold;
    assert!(g.step(&input).is_ok());
}

#[test]
fn non_finite_modification_names_the_field() {
    let mut bad = StepInput::default();
    bad.modification.com_height_offset = f64::INFINITY;
    refused(bad, |e| {
        matches!(
            e,
            StepError::NonFiniteModification {
                field: "com_height_offset",
                ..
            }
        )
    });
}

#[test]
fn invalid_parameters_name_the_field() {
    let cases: [(Params, &str); 6] = [
        (
            Params {
                mass: 0.0,
                ..Params::default()
            },
            "mass",
        ),
        (
            Params {
                dt: -0.005,
                ..Params::default()
            },
            "dt",
        ),
        (
            Params {
                gravity: f64::NAN,
                ..Params::default()
            },
            "gravity",
        ),
        (
            Params {
                short_term_poles: [0.015, 1.2, 0.985],
                ..Params::default()
            },
            "short_term_poles[1]",
        ),
        (
            Params {
                friction: 0.0,
                ..Params::default()
            },
            "friction",
        ),
        (
            Params {
                timing_margin: -0.1,
                ..Params::default()
            },
            "timing_margin",
        ),
    ];
    for (p, field) in cases {
        match Generator::new(p, Plan::default_plan()) {
            Err(GeneratorError::Param(ParamError::OutOfRange { field: f, .. })) => assert_eq!(f, field),
            other => panic!("{field}: expected a parameter error, got {other:?}"),
        }
    }
}

#[test]
fn changing_a_fixed_parameter_during_the_run_is_refused() {
    let mut g = walking();
    let err = g
        .set_params(Params {
            mass: 70.0,
            ..Params::default()
        })
        .unwrap_err();
    assert!(matches!(err, ParamError::Fixed { field: "mass", .. }), "{err}");
    assert_eq!(g.params().mass, 65.0);
    // Tunable ones are accepted.
    g.set_params(Params {
        short_term_poles: [0.02, 0.98, 0.98],
        ..Params::default()
    })
    .unwrap();
    g.step(&StepInput::default()).unwrap();
}

#[test]
fn invalid_replan_keeps_the_old_plan_running() {
    let mut g = walking();
    let reference = g.clone();
    let text = "initial_com_height = 0.8\n[[phase]]\nduration = 1.0\n[phase.contacts.left_foot]\nposition = [0, 0.1, 0]\nratio = 0.7\n";
    let bad = Plan::from_toml_str(text);
    assert!(bad.is_err(), "ratio 0.7 alone must be rejected");
    // A plan that validates but is dynamically impossible (CoM height 0.01 m).
    let low = Plan::from_toml_str("initial_com_height = 0.01\n[[phase]]\nduration = 1.0\n[phase.contacts.left_foot]\nposition = [0, 0.1, 0]\nratio = 1\n").unwrap();
    let err = g.replan(low).unwrap_err();
    assert!(matches!(err, GeneratorError::Dynamics { phase: 0, .. }), "{err}");
    let mut r = reference;
    for _ in 0..50 {
        assert_eq!(
            *g.step(&StepInput::default()).unwrap(),
            *r.step(&StepInput::default()).unwrap()
        );
    }
}
