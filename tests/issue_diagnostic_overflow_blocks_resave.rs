//! Regression (found by `cargo fuzz run fmu_state`, tests/fuzz, once its corpus held states
//! of the current format): a forged state with a valid frame passed every check of
//! `Model::check_restored` and stepped to finite outputs, but one cycle later the QP
//! diagnostic `last_qp.objective` (‖C λ − d‖², a sum of squares) had overflowed to +inf.
//! The instance ran on, yet its own state could no longer be saved: `fmi2DeSerializeFMUstate`
//! of the bytes `fmi2SerializeFMUstate` had just written was refused ("field
//! `generator.distributor.last_qp.objective` is not finite").
//!
//! Fixed: the objective is saturated at `f64::MAX` (it is a diagnostic, no decision reads
//! it), and the trial cycle of `check_restored` checks the whole stepped generator finite,
//! not only its output.
//!
//! The input is the fuzzer's (`tests/regressions/fmu_state_objective_overflow.bin`), with
//! the FMU's GUID and a recomputed frame (`fmu_support::fuzzed_state`).

mod fmu_support;
use fmu_support::{fuzzed_state, Fmu, Slave, OK};

const DT: f64 = 0.005;

#[test]
fn a_state_the_fmu_accepted_and_stepped_saves_and_loads_again() {
    let mut s = Slave::new(Fmu::get(), "resave", false);
    s.init(0.0);
    let guid = s.fmu.md.guid.clone();
    let (status, mut st) = s.deserialize(&fuzzed_state("fmu_state_objective_overflow.bin", &guid));
    assert_eq!(status, OK, "the fuzzer's state is accepted: {:?}", s.logs());
    assert_eq!(s.set_state(st), OK, "{:?}", s.logs());
    assert_eq!(s.free_state(&mut st), OK);
    let t = s.last_successful_time().expect("the restored time");
    assert_eq!(s.do_step_at(t, DT), OK, "{:?}", s.logs());

    let mut now = std::ptr::null_mut();
    assert_eq!(s.get_state(&mut now), OK);
    let bytes = s.serialize(now);
    assert_eq!(s.free_state(&mut now), OK);
    let (back, mut again) = s.deserialize(&bytes);
    assert_eq!(back, OK, "its own state refused: {:?}", s.take_error());
    assert_eq!(s.set_state(again), OK);
    assert_eq!(s.free_state(&mut again), OK);
    assert_eq!(s.do_step_at(t + DT, DT), OK, "{:?}", s.logs());
}
