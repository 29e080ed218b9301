//! Regression (issue 11): a finite negative normal force refused the whole control cycle
//! (`StepError::NegativeNormal`, `fmi2DoStep` → fmi2Error), but real plants produce one: a
//! swing toe scraping the side of a raised block reports −20 to −34 N along the planned
//! contact normal (friction). Refusing broke the co-simulation. Now only NaN/inf wrenches are
//! errors; a pulling force means "not in contact" for the detection and is reported.

mod common;
use common::*;
use multicontact_com::generator::limb::Limb;
use multicontact_com::{Generator, Params, Plan, StepInput};

#[test]
fn a_pulling_swing_toe_is_not_a_contact_and_the_walk_goes_on() {
    let plan = Plan::from_toml_str(&biped_toml(0.8, 0.2, 4, 0.2)).unwrap();
    let mut g = Generator::new(Params::default(), plan).unwrap();
    let (mut pulled, mut detected_while_pulling) = (0, 0);
    while g.time() < 4.0 {
        let mut input = scripted_input(&g, |_, _, t_in| t_in >= 0.8);
        // The swinging foot of the first single support scrapes a block (−34 N) in the first
        // 0.6 s of its 0.8 s swing, then lands on time.
        let j = g.output().phase;
        let t_in = g.time() - g.timeline().start(j);
        let scraping = j == 1 && t_in < 0.6;
        if scraping {
            input.wrench[Limb::RightFoot.index()].force.z = -34.0;
        }
        let o = *g.step(&input).expect("a finite pulling force is not an error");
        if scraping {
            assert_eq!(o.limbs[Limb::RightFoot.index()].normal_force, -34.0);
            pulled += 1;
            detected_while_pulling += o.limbs[Limb::RightFoot.index()].contact_detected as usize;
        }
    }
    assert!(pulled >= 110, "the pulling lasted {pulled} cycles");
    assert_eq!(
        detected_while_pulling, 0,
        "a pulling limb must never count as in contact"
    );
    // The landing after it is detected and the walk reaches its later phases.
    assert!(g.output().phase >= 5, "phase {}", g.output().phase);
    assert_eq!(g.output().missed_contacts, 0);
}

#[test]
fn non_finite_wrenches_are_still_refused() {
    let mut g = Generator::new(Params::default(), Plan::default_plan()).unwrap();
    let mut bad = StepInput {
        contact_sensing: true,
        ..StepInput::default()
    };
    bad.wrench[1].force.z = f64::NEG_INFINITY;
    let before = *g.output();
    assert!(g.step(&bad).is_err());
    assert_eq!(*g.output(), before);
}
