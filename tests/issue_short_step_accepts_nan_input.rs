//! Regression (found while moving the input checks into the core, issue 9): a
//! `fmi2DoStep` too short to run a control cycle (h < dt) accepted a NaN input with fmi2OK,
//! because the core checks inputs only when a cycle runs. The input is now checked before
//! the first cycle, whatever the step size.

mod fmu_support;
use fmu_support::{Fmu, Slave, ERROR, OK};

#[test]
fn a_nan_input_is_refused_even_by_a_step_without_cycles() {
    let mut s = Slave::new(Fmu::get(), "short", false);
    s.init(0.0);
    assert_eq!(s.set_real("rightFoot.measured.force.z", f64::NAN), OK);
    // 1 ms < dt = 5 ms: no control cycle falls into this step.
    assert_eq!(s.do_step_at(0.0, 0.001), ERROR);
    let msg = s.take_error().expect("the refusal is logged");
    assert!(
        msg.contains("rightFoot.measured.force.z") && msg.contains("not finite"),
        "{msg}"
    );
    assert_eq!(s.set_real("rightFoot.measured.force.z", 0.0), OK);
    assert_eq!(s.do_step_at(0.0, 0.001), OK);
}
