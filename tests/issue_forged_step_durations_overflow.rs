//! Regression (found by `cargo fuzz run fmu_state`, tests/fuzz, after the steering merge):
//! decoding an FMU state sizes the storage of generated phases from the state's own
//! parameters (`footsteps::horizon_phases`) before `check_restored` validates them. Step
//! durations of 1e-300 s made the step count saturate at `usize::MAX`, and `2 * steps`
//! overflowed: `fmi2DeSerializeFMUstate` ended in a caught panic ("attempt to multiply with
//! overflow") and the instance in state Error.
//!
//! Fixed: `horizon_phases` saturates (unit test `horizon_phases_saturates`: the overflow
//! panics only where overflow checks are on, as in the fuzz build; the release FMU wrapped),
//! and a decoded generator whose parameters are invalid reserves no generated-phase storage
//! (it is refused by `check_restored` right after). This test pins the refusal.

mod fmu_support;
use fmu_support::{assert_state_refused, forged_state, walked_10};

#[test]
fn a_state_with_step_durations_of_1e_300_s_is_refused_without_a_panic() {
    let mut s = walked_10("step-durations");
    let p = "generator.params.footsteps";
    let edits: Vec<(String, f64)> = [
        "single_support",
        "double_support",
        "trot_two_limb",
        "trot_four_limb",
    ]
    .iter()
    .map(|f| (format!("{p}.{f}"), 1e-300))
    .collect();
    let edits: Vec<(&str, f64)> = edits.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    let b = forged_state(&s, &edits);
    let msg = assert_state_refused(&mut s, &b, &["refused", "footsteps.single_support", "[0.2, 3] s"]);
    assert!(!msg.contains("panic"), "{msg}");
}
