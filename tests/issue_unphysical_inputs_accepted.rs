//! Regression (issue 11 §1; found by `cargo fuzz run fmi_calls`, tests/fuzz): inputs and
//! parameters have no physical range yet, and some accepted values make fmi2DoStep return
//! fmi2OK with NaN outputs:
//!
//! * `modification.nextLandingOffset.y = -1e308` (reproducer
//!   `00 01 02 ab 24 ab ab 28 08 08 f8`: initialize, set it, one step of 1.245 s): `com.y`
//!   NaN;
//! * `gravity = 2.2250738585072014e-308` (the smallest normal f64) with a plan standing on
//!   four limbs (reproducer `00 01 2b 2b 2b 01 12 10 1c 02 02 04 02 29`): `comAcc.x` NaN
//!   from the first step.
//!
//! An accepted value must keep every output finite (refused naming the variable and its
//! range, or clamped and logged, as the issue says).
//!
//! Fixed (issue 11 §1): every parameter and input has a range checked in the core.

mod fmu_support;
use fmu_support::{Fmu, Slave, OK};

#[test]
fn a_huge_landing_offset_never_gives_nan_with_ok() {
    let mut s = Slave::new(Fmu::get(), "offset", false);
    s.init(0.0);
    let set = s.set_real("modification.nextLandingOffset.y", -1e308);
    for k in 0..249 {
        if s.step(0.005) != OK {
            return; // refused: the documented alternative
        }
        for name in ["com.x", "com.y", "com.z", "zmp.x", "zmp.y"] {
            let v = s.real(name);
            assert!(
                v.is_finite(),
                "set -> {set}; cycle {k}: fmi2DoStep OK with {name} = {v}"
            );
        }
    }
}

#[test]
fn a_vanishing_gravity_is_refused_or_stays_finite() {
    // Standing on four limbs (the first phase of the fuzzer's trot seed plan).
    let plan = "initial_com_height = 0.6
[[phase]]
duration = 0.5
[phase.contacts.left_foot]
position = [0.3, 0.15, 0.0]
ratio = 0.25
[phase.contacts.right_foot]
position = [0.3, -0.15, 0.0]
ratio = 0.25
[phase.contacts.left_hand]
position = [-0.3, 0.15, 0.0]
ratio = 0.25
[phase.contacts.right_hand]
position = [-0.3, -0.15, 0.0]
ratio = 0.25
";
    let mut s = Slave::new(Fmu::get(), "gravity", false);
    assert_eq!(s.set_real("gravity", f64::MIN_POSITIVE), OK);
    assert_eq!(s.set_string("plan", plan), OK);
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    if s.exit_init() != OK {
        return; // refused at initialization: the documented alternative
    }
    for k in 0..20 {
        if s.step(0.005) != OK {
            return;
        }
        for name in ["com.x", "com.y", "comAcc.x", "comAcc.y", "zmp.x"] {
            let v = s.real(name);
            assert!(v.is_finite(), "cycle {k}: fmi2DoStep OK with {name} = {v}");
        }
    }
}
