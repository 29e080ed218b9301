//! Regression (issue 11 §1; found by `cargo fuzz run fmi_calls`, tests/fuzz, reproducer
//! `[0x00, 0x01, 0x02, 0xab, 0x24, 0xab, 0xab, 0x28, 0x08, 0x08, 0xf8]`: initialize, set
//! `modification.nextLandingOffset.y = -1e308`, one fmi2DoStep of 1.245 s): the input is
//! accepted and the step returns fmi2OK with `com.y` = NaN. Inputs and parameters have no
//! physical range yet; an accepted value must keep every output finite (refused naming the
//! variable and its range, or clamped and logged, as the issue says).
//!
//! Fix (product, issue 11 §1): ranges for every parameter and input, checked in the core.

mod fmu_support;
use fmu_support::{Fmu, Slave, OK};

#[test]
#[ignore = "open: issue 11 §1, inputs have no physical range"]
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
