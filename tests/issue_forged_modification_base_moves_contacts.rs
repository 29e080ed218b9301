//! Regression (found by `cargo fuzz run fmu_state`, tests/fuzz): the generator applies the
//! online modification input as a difference to the last one it applied, which it keeps in
//! its state. `check_restored` validated the plan, the parameters and every index, but not
//! that difference base: a forged state whose last landing offset was ≈ 4.5e86 m was
//! accepted, and its first cycle moved the next landing of the left foot by −4.5e86 m in x
//! and z. The outputs stayed finite (the moved contact lay beyond the preview window), but
//! the plan in force was no longer one the FMU accepts: the state it then saved was refused
//! on loading ("position [-4.4679836456918276e86, 0.1, -4.4679836456918276e86] is outside
//! the world box").
//!
//! Fixed: `Generator::check_restored` (`src/generator/state.rs`) requires the last
//! modification to be a value the online input check accepts, with the landing offset
//! inside its clamp range (the value stored is always the clamped one).

mod fmu_support;
use fmu_support::{fuzzed_state, Fmu, Slave, ERROR, OK};

const DT: f64 = 0.005;

#[test]
fn a_state_with_an_out_of_range_last_modification_is_refused() {
    let mut s = Slave::new(Fmu::get(), "modification-base", false);
    s.init(0.0);
    for _ in 0..10 {
        s.feed_back_wrench();
        assert_eq!(s.step(DT), OK);
    }
    let before = s.snapshot();
    let guid = s.fmu.md.guid.clone();
    let (status, st) = s.deserialize(&fuzzed_state("fmu_state_forged_modification_base.bin", &guid));
    assert_eq!(status, ERROR, "the forged state was accepted");
    assert!(st.is_null());
    let msg = s.take_error().expect("the refusal is logged");
    assert!(
        msg.contains("the last modification") && msg.contains("landing offset"),
        "the message names the field: {msg}"
    );
    // The instance runs on from where it was.
    assert_eq!(s.snapshot(), before);
    s.feed_back_wrench();
    assert_eq!(s.step(DT), OK, "{:?}", s.logs());
}
