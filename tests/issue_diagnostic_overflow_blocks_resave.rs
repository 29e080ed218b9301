//! Regression (found by `cargo fuzz run fmu_state`, tests/fuzz, once its corpus held states
//! of the current format): a forged state with a valid frame passed every check of
//! `Model::check_restored` and stepped to finite outputs, but its short-term tracking state
//! (y axis) was ≈ −3.1e231 m, and one cycle later the QP diagnostic `last_qp.objective`
//! (‖C λ − d‖², a sum of squares) had overflowed to +inf. The instance ran on, yet its own
//! state could no longer be saved: `fmi2DeSerializeFMUstate` of the bytes
//! `fmi2SerializeFMUstate` had just written was refused ("field
//! `generator.distributor.last_qp.objective` is not finite").
//!
//! Fixed: the objective is saturated at `f64::MAX` (a diagnostic: no decision reads it;
//! unit test `objective_saturates` in `src/generator/distribution/active_set.rs`), the trial
//! cycle of `check_restored` checks the whole stepped generator finite, and a state whose
//! output is outside the physical envelope (`Output::outside_envelope`) is refused.

mod fmu_support;
use fmu_support::{assert_state_refused, forged_state, walked_10};

#[test]
fn a_state_with_a_short_term_state_of_1e231_m_is_refused() {
    let mut s = walked_10("short-term");
    let b = forged_state(
        &s,
        &[
            ("generator.short[1].state[0]", -3.105036184601418e231),
            ("generator.short[1].state[1]", -3.105036184601461e231),
        ],
    );
    assert_state_refused(&mut s, &b, &["not physical", "CoM"]);
}
