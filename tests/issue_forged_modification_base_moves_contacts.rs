//! Regression (found by `cargo fuzz run fmu_state`, tests/fuzz): the generator applies the
//! online modification input as a difference to the last one it applied, which it keeps in
//! its state. `check_restored` validated the plan, the parameters and every index, but not
//! that difference base: a forged state whose last landing offset was ≈ 4.4e86 m was
//! accepted, and its first cycle moved the next landing of the left foot by −4.4e86 m in x
//! and z. The outputs stayed finite (the moved contact lay beyond the preview window), but
//! the plan in force was no longer one the FMU accepts: the state it then saved was refused
//! on loading ("position [-4.4679836456918276e86, 0.1, -4.4679836456918276e86] is outside
//! the world box").
//!
//! Fixed: `Generator::check_restored` (`src/generator/state.rs`) requires the last
//! modification to be a value the online input check accepts, with the landing offset
//! inside its clamp range (the value stored is always the clamped one).

mod fmu_support;
use fmu_support::{assert_state_refused, forged_state, walked_10};

#[test]
fn a_state_with_an_out_of_range_last_modification_is_refused() {
    let mut s = walked_10("modification-base");
    let path = "generator.last_mod.next_landing_offset";
    let b = forged_state(
        &s,
        &[
            (&format!("{path}[0]"), 4.351578318585633e86),
            (&format!("{path}[2]"), 4.4679836456918276e86),
        ],
    );
    assert_state_refused(&mut s, &b, &["the last modification", "landing offset"]);
    // Just outside the clamp range (0.3 m vertically) is refused too: a stored value is
    // always a clamped one.
    let b = forged_state(&s, &[(&format!("{path}[2]"), 0.3000001)]);
    assert_state_refused(&mut s, &b, &["the last modification", "clamp range"]);
}
