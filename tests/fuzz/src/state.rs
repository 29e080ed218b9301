//! Target `fmu_state`: `fmi2DeSerializeFMUstate` on arbitrary bytes, seeded with real
//! serialized states of a default-plan run; an accepted state is set and stepped, a refused
//! one must leave the instance running bit-identically.
//!
//! Input: byte 0 is a set of flags, the rest the serialized state. Flag bit 0 clear: the
//! frame (payload length and CRC-32, `snapshot.rs`) is recomputed over the bytes, so the
//! mutations reach the decoder behind the checksum (a master can always write a valid
//! frame); set: the bytes are passed as they are. Bits 1-3: cycles to step after setting an
//! accepted state (1-8). Bit 4: `fmi2Reset` the restored instance at the end.

use crate::findings::{violated, Finding};
use crate::host::{check_status, Slave, Vrs};
use fmi_sys::fmi2::*;
use multicontact_com::fmi::functions as f;
use multicontact_com::fmi::instance::Instance;
use multicontact_com::fmi::state::State;
use std::ptr::null_mut;
use std::sync::atomic::AtomicU64;

/// Control period of the default parameters \[s\].
pub const DT: f64 = 0.005;

/// Recompute the frame of a serialized state (length = everything after the 8-byte frame,
/// CRC-32 over length and payload); shorter buffers are left alone.
pub fn reframe(b: &mut [u8]) {
    if b.len() < 8 {
        return;
    }
    let n = (b.len() - 8) as u32;
    b[4..8].copy_from_slice(&n.to_le_bytes());
    let crc = crc32fast::hash(&b[4..]);
    b[..4].copy_from_slice(&crc.to_le_bytes());
}

/// Feed every limb's reference wrench back as its measured wrench (an ideal plant).
pub fn feed_back(s: &Slave) -> fmi2Status {
    let (ins, outs): (Vec<u32>, Vec<u32>) = Vrs::get().wrench_pairs.iter().copied().unzip();
    let (st, v) = s.get_reals(&outs);
    if st != fmi2Status_fmi2OK {
        return st;
    }
    s.set_reals(&ins, &v)
}

/// An instance walked `cycles` cycles of the default plan with an ideal plant, with the
/// preview time `preview` \[s\] (`None`: the default 1.6 s).
pub fn walked(name: &str, cycles: usize, preview: Option<f64>) -> Slave {
    let s = Slave::new(name, true);
    if let Some(p) = preview {
        assert_eq!(s.set_reals(&[Vrs::get().preview_time], &[p]), fmi2Status_fmi2OK);
    }
    s.init(0.0);
    for k in 0..cycles {
        assert_eq!(feed_back(&s), fmi2Status_fmi2OK);
        assert_eq!(s.do_step(k as f64 * DT, DT), fmi2Status_fmi2OK, "{:?}", s.drain());
    }
    s
}

/// `fmi2GetFMUstate` + serialize: the bytes of the instance's current state.
pub fn serialized(s: &Slave) -> Vec<u8> {
    let mut st: fmi2FMUstate = null_mut();
    // SAFETY: live instance and valid pointers throughout.
    unsafe {
        assert_eq!(f::fmi2GetFMUstate(s.c, &mut st), fmi2Status_fmi2OK);
        let mut n = 0;
        assert_eq!(f::fmi2SerializedFMUstateSize(s.c, st, &mut n), fmi2Status_fmi2OK);
        let mut b = vec![0u8; n];
        assert_eq!(
            f::fmi2SerializeFMUstate(s.c, st, b.as_mut_ptr().cast(), n),
            fmi2Status_fmi2OK
        );
        assert_eq!(f::fmi2FreeFMUstate(s.c, &mut st), fmi2Status_fmi2OK);
        s.drain();
        b
    }
}

struct Fixture {
    s: Slave,
    /// The state every input starts from (1.5 s into the default walk).
    good: fmi2FMUstate,
    t: f64,
    /// The fingerprint one cycle after `good`.
    reference: (State, Vec<u64>),
}

/// States after which only `fmi2FreeInstance` is answered.
fn stuck(st: State) -> bool {
    matches!(st, State::Fatal | State::StepInProgress)
}

impl Fixture {
    fn new() -> Fixture {
        let s = walked("fmu_state", 300, None);
        let mut good = null_mut();
        // SAFETY: live instance.
        assert_eq!(unsafe { f::fmi2GetFMUstate(s.c, &mut good) }, fmi2Status_fmi2OK);
        let t = s.last_successful_time().expect("time");
        assert_eq!(s.do_step(t, DT), fmi2Status_fmi2OK);
        let reference = s.fingerprint();
        Fixture {
            s,
            good,
            t,
            reference,
        }
    }

    /// Run one input; `false` when the instance can no longer be used (a known finding).
    fn run(&self, data: &[u8]) -> bool {
        let s = &self.s;
        let c = s.c;
        // SAFETY (every call): `c` is live, `good` a state of it, buffers have their lengths.
        assert_eq!(unsafe { f::fmi2SetFMUstate(c, self.good) }, fmi2Status_fmi2OK);
        s.drain();
        let Some((&flags, body)) = data.split_first() else {
            return true;
        };
        let mut bytes = body.to_vec();
        let reframed = flags & 1 == 0;
        if reframed {
            reframe(&mut bytes);
        }
        let mut st: fmi2FMUstate = null_mut();
        let status = unsafe { f::fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut st) };
        s.done("fmi2DeSerializeFMUstate", status);
        if status != fmi2Status_fmi2OK {
            assert!(st.is_null(), "a refused state was handed out");
            assert_eq!(s.state(), State::StepComplete);
            assert_eq!(
                s.do_step(self.t, DT),
                fmi2Status_fmi2OK,
                "the instance does not step on"
            );
            assert!(
                s.fingerprint() == self.reference,
                "a refused state changed the run"
            );
            crate::findings::count(&REFUSED);
            return true;
        }
        assert!(!st.is_null(), "fmi2DeSerializeFMUstate OK without a state");
        let set = unsafe { f::fmi2SetFMUstate(c, st) };
        s.done("fmi2SetFMUstate", set);
        let mut usable = true;
        if set == fmi2Status_fmi2OK {
            crate::findings::count(&SET);
            crate::findings::set_forged(reframed);
            let state = s.state();
            if stuck(state) {
                violated(
                    Finding::StuckAfterSetState,
                    &format!("fmi2SetFMUstate of a deserialized state entered state {state}: nothing but fmi2FreeInstance is answered"),
                );
                usable = false;
            } else {
                self.step_restored(flags);
                // The restored state serializes again into a state the FMU accepts.
                if !stuck(s.state()) {
                    let again = serialized(s);
                    let mut st2: fmi2FMUstate = null_mut();
                    let back = unsafe {
                        f::fmi2DeSerializeFMUstate(c, again.as_ptr().cast(), again.len(), &mut st2)
                    };
                    check_status("fmi2DeSerializeFMUstate", back);
                    let log: Vec<String> =
                        s.drain().iter().map(|e| String::from_utf8_lossy(&e.message).into_owned()).collect();
                    assert_eq!(back, fmi2Status_fmi2OK, "re-serialized state refused: {log:?}");
                    assert_eq!(unsafe { f::fmi2FreeFMUstate(c, &mut st2) }, fmi2Status_fmi2OK);
                }
                if flags & 16 != 0 && !stuck(s.state()) {
                    assert_eq!(
                        unsafe { f::fmi2Reset(c) },
                        fmi2Status_fmi2OK,
                        "fmi2Reset after a restored state"
                    );
                    s.drain();
                }
                usable = !stuck(s.state());
            }
            crate::findings::set_forged(false);
        }
        if usable {
            assert_eq!(unsafe { f::fmi2FreeFMUstate(c, &mut st) }, fmi2Status_fmi2OK);
        } else {
            // SAFETY: a state of this FMU that it no longer frees.
            unsafe { crate::host::drop_stuck_state(&mut st) };
        }
        s.drain();
        usable
    }

    /// Step an accepted, restored state: no crash, and fmi2OK only with finite outputs.
    fn step_restored(&self, flags: u8) {
        let s = &self.s;
        let state = s.state();
        let stepping = matches!(state, State::StepComplete | State::StepFailed | State::Terminated);
        // SAFETY: `c` is a live instance of this process.
        let has_generator = unsafe { &*s.c.cast::<Instance>() }.model().generator().is_some();
        if stepping && !has_generator {
            violated(
                Finding::StateWithoutGenerator,
                &format!("fmi2SetFMUstate accepted state {state} without a generator"),
            );
            return;
        }
        if stepping {
            s.assert_outputs_finite("fmi2SetFMUstate of a deserialized state");
        }
        let _ = s.fingerprint();
        if state != State::StepComplete {
            return;
        }
        let Some(mut t) = s.last_successful_time() else {
            return;
        };
        let (_, p) = s.get_reals(&[Vrs::get().dt, Vrs::get().preview_time]);
        let (dt, preview) = (p[0], p[1]);
        // Bounded work: a forged state may carry any dt and preview window.
        if !(dt > 1e-4 && preview / dt < 20_000.0) {
            return;
        }
        for _ in 0..1 + ((flags >> 1) & 7) {
            if feed_back(s) != fmi2Status_fmi2OK {
                return;
            }
            if s.do_step(t, dt) != fmi2Status_fmi2OK {
                return;
            }
            s.assert_outputs_finite("fmi2DoStep of a deserialized state");
            t += dt;
        }
    }
}

impl Drop for Fixture {
    fn drop(&mut self) {
        // SAFETY: `good` is a state of the live instance, freed directly once it is stuck.
        if unsafe { f::fmi2FreeFMUstate(self.s.c, &mut self.good) } != fmi2Status_fmi2OK {
            unsafe { crate::host::drop_stuck_state(&mut self.good) };
        }
        let _ = self.s.log_entries();
    }
}

thread_local! {
    static FIXTURE: std::cell::RefCell<Option<Fixture>> = const { std::cell::RefCell::new(None) };
}

/// Inputs whose state was refused / accepted and set.
pub static REFUSED: AtomicU64 = AtomicU64::new(0);
/// Accepted and set.
pub static SET: AtomicU64 = AtomicU64::new(0);

fn report() -> String {
    format!(
        "fmu_state: {} states refused (the instance stepped on bit-identically), {} accepted and set",
        crate::findings::get(&REFUSED),
        crate::findings::get(&SET)
    )
}

/// The fuzz target.
pub fn run(data: &[u8]) {
    crate::findings::report_at_exit(report);
    FIXTURE.with(|fx| {
        let mut fx = fx.borrow_mut();
        let usable = fx.get_or_insert_with(Fixture::new).run(data);
        if !usable {
            // A known finding left the instance answering nothing: start a new one.
            *fx = None;
        }
    });
}
