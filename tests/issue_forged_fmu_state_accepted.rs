//! Regression (found by `cargo fuzz run fmu_state`, tests/fuzz): `fmi2DeSerializeFMUstate`
//! checks the frame (CRC-32, magic, format version, GUID) but not what the frame holds. The
//! checksum catches damage in storage; it does not stop a master or a tool that writes a
//! state with a correct frame, and anything postcard can read behind it is accepted.
//! `fmi2SetFMUstate` then installs a model this FMU could never have been in:
//!
//! * call-sequence state `Fatal` or `StepInProgress`: nothing but `fmi2FreeInstance` is
//!   answered any more (not even `fmi2SetFMUstate` or `fmi2Reset`);
//! * `StepComplete` without a generator: outputs and `fmi2DoStep` fail as an internal error;
//! * a NaN output: `fmi2GetReal` returns it with `fmi2OK`;
//! * a phase index beyond the plan: the next `fmi2DoStep` panics (index out of bounds in
//!   `Schedule::contact_normal`), caught by the boundary, instance in `Error`.
//!
//! Fixed: `Model::check_restored` (`src/fmi/model.rs`) and `Generator::check_restored`
//! (`src/generator/state.rs`) check the decoded model before `fmi2DeSerializeFMUstate` hands
//! it out: a call-sequence state the FMU enters by itself, a generator exactly when the
//! state needs one, every real finite (naming the field), parameters and plan valid, every
//! phase index and window size consistent, and one trial cycle on a copy that steps to
//! finite outputs without an error or a panic.
//!
//! The tests edit real states at positions checked against the instance's own values (the
//! header layout is the one `src/fmi/snapshot.rs` documents), so a layout change fails
//! here loudly rather than passing silently.

mod fmu_support;
use fmu_support::{vr, Fmu, Slave, ERROR, OK};

const DT: f64 = 0.005;
/// `State` discriminants (declaration order in `src/fmi/state.rs`).
const INSTANTIATED: u8 = 0;
const STEP_COMPLETE: u8 = 2;
const STEP_IN_PROGRESS: u8 = 3;
const FATAL: u8 = 8;

fn walked_slave(name: &str, cycles: usize) -> Slave {
    let mut s = Slave::new(Fmu::get(), name, false);
    s.init(0.0);
    for _ in 0..cycles {
        s.feed_back_wrench();
        assert_eq!(s.step(DT), OK);
    }
    s
}

/// The serialized current state of `s`.
fn state_bytes(s: &Slave) -> Vec<u8> {
    let mut st = std::ptr::null_mut();
    assert_eq!(s.get_state(&mut st), OK);
    let b = s.serialize(st);
    assert_eq!(s.free_state(&mut st), OK);
    b
}

/// Recompute the frame (payload length and CRC-32), as a writer of states does.
fn reframe(b: &mut [u8]) {
    let n = (b.len() - 8) as u32;
    b[4..8].copy_from_slice(&n.to_le_bytes());
    let crc = crc32fast::hash(&b[4..]);
    b[..4].copy_from_slice(&crc.to_le_bytes());
}

/// Offset of the model's first field, its call-sequence state: after the 8-byte frame, the
/// magic (8), the format version (one varint byte) and the GUID (length byte + text).
fn model_offset(b: &[u8], guid: &str) -> usize {
    assert_eq!(&b[8..16], b"MCCoMFMU");
    assert_eq!(usize::from(b[17]), guid.len());
    assert_eq!(&b[18..18 + guid.len()], guid.as_bytes());
    18 + guid.len()
}

/// Deserialize `b`; when accepted, set it, step from `t` (the state's time) and describe
/// what the instance does then.
fn accepted_consequence(s: &mut Slave, b: &[u8], t: f64) -> Option<String> {
    let (status, mut st) = s.deserialize(b);
    if status != OK {
        assert!(st.is_null());
        return None;
    }
    let set = s.set_state(st);
    let step = s.do_step_at(t, DT);
    let reset = s.reset();
    let _ = s.free_state(&mut st);
    Some(format!(
        "accepted; fmi2SetFMUstate -> {set}, fmi2DoStep -> {step}, fmi2Reset -> {reset}; log: {:?}",
        s.take_errors()
            .iter()
            .map(|e| e.message.clone())
            .collect::<Vec<_>>()
    ))
}

#[test]
fn a_state_in_a_state_the_fmu_never_enters_by_itself_is_refused() {
    let mut s = walked_slave("never-entered", 300);
    let guid = s.fmu.md.guid.clone();
    let good = state_bytes(&s);
    let at = model_offset(&good, &guid);
    assert_eq!(good[at], STEP_COMPLETE, "layout: the model starts with its state");
    for (code, name) in [(FATAL, "Fatal"), (STEP_IN_PROGRESS, "StepInProgress")] {
        let mut b = good.clone();
        b[at] = code;
        reframe(&mut b);
        let t = s.time;
        if let Some(what) = accepted_consequence(&mut s, &b, t) {
            panic!("a state in call-sequence state {name} was {what}");
        }
        let msg = s.take_error().expect("the refusal is logged");
        assert!(msg.contains("fmi2DeSerializeFMUstate"), "{msg}");
    }
    // The instance runs on from where it was.
    assert_eq!(s.step(DT), OK, "{:?}", s.logs());
}

#[test]
fn a_step_complete_state_without_a_generator_is_refused() {
    let fresh = Slave::new(Fmu::get(), "fresh", false);
    let guid = fresh.fmu.md.guid.clone();
    let mut b = state_bytes(&fresh);
    let at = model_offset(&b, &guid);
    assert_eq!(b[at], INSTANTIATED);
    b[at] = STEP_COMPLETE;
    reframe(&mut b);
    let mut s = walked_slave("no-generator", 10);
    if let Some(what) = accepted_consequence(&mut s, &b, 0.0) {
        panic!("a StepComplete state without a generator was {what}");
    }
}

#[test]
fn a_state_with_a_nan_output_is_refused() {
    let mut s = walked_slave("nan", 300);
    let mut b = state_bytes(&s);
    // The model ends with the generator's output (its last value: rightHand.moment.z), then
    // stale (1 byte), lastSuccessfulTime (8), terminated (1).
    let z = b.len() - 10 - 8;
    let moment_z = s.real("rightHand.moment.z");
    assert_eq!(
        b[z..z + 8],
        moment_z.to_le_bytes(),
        "layout: output at the end of the model"
    );
    b[z..z + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    reframe(&mut b);
    let (status, mut st) = s.deserialize(&b);
    if status == OK {
        assert_eq!(s.set_state(st), OK);
        let (g, v) = s.get_reals(&[vr("rightHand.moment.z")]);
        let _ = s.free_state(&mut st);
        panic!(
            "a state with a NaN output was accepted; fmi2GetReal -> {g} with rightHand.moment.z = {}",
            v[0]
        );
    }
    assert_eq!(status, ERROR);
    assert_eq!(s.step(DT), OK, "{:?}", s.logs());
}

/// Position of the generator's phase index: the varints `cycle, hint_front, hint_now,
/// current` (`Wire` in `src/generator/state.rs`), where `cycle` and `current` are known.
fn phase_index_at(b: &[u8], cycle: u64, phase: u8) -> usize {
    let mut varint = Vec::new();
    let mut c = cycle;
    loop {
        let byte = (c & 0x7f) as u8;
        c >>= 7;
        if c == 0 {
            varint.push(byte);
            break;
        }
        varint.push(byte | 0x80);
    }
    let n = varint.len();
    let hits: Vec<usize> = (0..b.len() - n - 3)
        .filter(|&i| {
            b[i..i + n] == varint[..] && b[i + n] < 0x80 && b[i + n + 1] < 0x80 && b[i + n + 2] == phase
        })
        .map(|i| i + n + 2)
        .collect();
    assert_eq!(
        hits.len(),
        1,
        "layout: one (cycle, hints, phase) sequence, found {hits:?}"
    );
    hits[0]
}

#[test]
fn a_state_with_a_phase_beyond_the_plan_is_refused() {
    let mut s = walked_slave("phase", 300);
    let mut b = state_bytes(&s);
    let phase = s.get_int("phase").1;
    assert!(phase > 0 && phase < 0x80, "phase {phase}");
    let at = phase_index_at(&b, 300, phase as u8);
    // The default plan has 41 phases; 127 is far beyond them and keeps the varint one byte.
    b[at] = 127;
    reframe(&mut b);
    let t = s.time;
    if let Some(what) = accepted_consequence(&mut s, &b, t) {
        panic!("a state in phase 127 of a 41-phase plan was {what}");
    }
    assert_eq!(s.step(DT), OK, "{:?}", s.logs());
}
