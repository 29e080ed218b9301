//! Regression (issue 11 §2): `fmi2DoStep` with h = 1e6 s ran ≈ 9 minutes (up to 2³² control
//! cycles were accepted). One call now does a bounded amount of work: at most one hour of
//! simulated time and at most 720 000 control cycles, refused above with the limit named,
//! and the instance runs on.

mod fmu_support;
use fmu_support::{Fmu, Slave, ERROR, OK};

#[test]
fn a_huge_communication_step_is_refused_and_the_instance_runs_on() {
    let mut s = Slave::new(Fmu::get(), "huge", false);
    assert_eq!(s.set_bool("contactSensing", false), OK);
    s.init(0.0);
    assert_eq!(s.do_step_at(0.0, 1e6), ERROR);
    let msg = s.take_error().expect("the refusal is logged");
    assert!(msg.contains("at most 3600.0 s"), "{msg}");
    // Just above the limit, too.
    assert_eq!(s.do_step_at(0.0, 3600.001), ERROR);
    // Nothing ran: the instance is where it was and steps on normally.
    assert_eq!(s.real("com.x"), 0.0);
    assert_eq!(s.do_step_at(0.0, 2.0), OK);
    assert!(s.real("com.x").is_finite());
}

#[test]
fn the_cycle_count_of_one_step_is_bounded_whatever_dt() {
    // dt = 1 ms: one hour would be 3.6 million cycles, beyond the 720 000 a call may run.
    let mut s = Slave::new(Fmu::get(), "fine", false);
    assert_eq!(s.set_real("dt", 0.001), OK);
    assert_eq!(s.set_real("previewTime", 1.6), OK);
    assert_eq!(s.set_bool("contactSensing", false), OK);
    s.init(0.0);
    assert_eq!(s.do_step_at(0.0, 3600.0), ERROR);
    let msg = s.take_error().expect("the refusal is logged");
    assert!(
        msg.contains("3600000 control cycles") && msg.contains("more than 720000"),
        "{msg}"
    );
    assert_eq!(s.do_step_at(0.0, 0.5), OK);
}
