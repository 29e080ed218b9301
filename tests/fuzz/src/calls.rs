//! Target `fmi_calls`: instantiate (with real callbacks, or one of the refused variants),
//! then a byte-driven sequence of FMI calls with arbitrary arguments, then free.
//!
//! Invariants (each a panic outside any FMI call, i.e. a libFuzzer crash):
//! * every status is a valid `fmi2Status`; every message passes [`check_entry`] (UTF-8,
//!   `"%s"`, capped, no caught panic);
//! * a call that returns `fmi2Error` changes nothing a master can read (state, parameters,
//!   inputs, outputs);
//! * `fmi2OK` from `fmi2DoStep`, `fmi2SetFMUstate` or a getter never comes with a non-finite
//!   output; `fmi2Discard` leaves the instance in `StepFailed`;
//! * the instance and every FMU state can be freed at the end.
//!
//! One `fmi2DoStep` runs at most [`MAX_CYCLES_PER_CALL`] control cycles here (larger
//! accepted steps are skipped and counted: issue 11 §2 bounds them in the product).

use crate::findings::{self, violated, Finding, Taint};
use crate::host::{check_status, resources_uri, Slave, Vrs, CATEGORIES};
use crate::input::Input;
use crate::plans;
use fmi_sys::fmi2::*;
use multicontact_com::fmi::functions as f;
use multicontact_com::fmi::instance::Instance;
use multicontact_com::fmi::model::FmuState;
use multicontact_com::fmi::model_description::guid_of_built_in;
use multicontact_com::fmi::state::State;
use multicontact_com::fmi::variables::{Binding, Causality, Table};
use multicontact_com::generator::plan::DEFAULT_PLAN_TOML;
use std::ffi::{CStr, CString};
use std::ptr::null_mut;
use std::sync::atomic::AtomicU64;

/// Most calls per input.
pub const MAX_OPS: usize = 48;
/// Most control cycles one `fmi2DoStep` of the fuzzer may run.
pub const MAX_CYCLES_PER_CALL: f64 = 2000.0;
/// Most `cycles × max(F, 64)` per `fmi2DoStep` (the cost of a cycle grows with the preview
/// window F).
pub const MAX_WORK_PER_CALL: f64 = 2000.0 * 640.0;
const SLOTS: usize = 4;

/// Accepted steps that would have run longer than [`MAX_CYCLES_PER_CALL`] (not run).
pub static LONG_STEPS_SKIPPED: AtomicU64 = AtomicU64::new(0);
/// FMI calls made by the programs (not counting the harness's own checks), by status.
pub static CALLS: [AtomicU64; 5] = [const { AtomicU64::new(0) }; 5];
/// `fmi2DoStep` calls that returned fmi2OK.
pub static STEPS_OK: AtomicU64 = AtomicU64::new(0);

fn report() -> String {
    let c: Vec<u64> = CALLS.iter().map(findings::get).collect();
    format!(
        "fmi_calls: {} FMI calls (OK {}, Warning {}, Discard {}, Error {}, Fatal {}), {} fmi2DoStep OK, {} accepted steps over {MAX_CYCLES_PER_CALL} cycles not run",
        c.iter().sum::<u64>(),
        c[0],
        c[1],
        c[2],
        c[3],
        c[4],
        findings::get(&STEPS_OK),
        findings::get(&LONG_STEPS_SKIPPED)
    )
}

fn path_of_default_plan() -> String {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../resources/default_plan.toml");
    p.canonicalize().unwrap_or(p).display().to_string()
}

/// Memory that is neither an instance nor an FMU state (zeroed, larger than either).
fn foreign() -> *mut u8 {
    thread_local! {
        static BUF: std::cell::RefCell<Vec<u64>> = std::cell::RefCell::new(vec![
            0;
            std::mem::size_of::<Instance>().max(std::mem::size_of::<FmuState>()) / 8 + 64
        ]);
    }
    BUF.with(|b| b.borrow_mut().as_mut_ptr().cast())
}

/// With `MCC_FUZZ_TRACE=1`, print every call (to read a reproducer).
fn trace(line: impl FnOnce() -> String) {
    static ON: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    if *ON.get_or_init(|| std::env::var("MCC_FUZZ_TRACE").is_ok_and(|v| v == "1")) {
        eprintln!("fuzz: {}", line());
    }
}

fn names(vr: &[u32]) -> Vec<String> {
    vr.iter()
        .map(|r| {
            Table::get()
                .by_vr(*r)
                .map_or_else(|| format!("vr {r}"), |v| v.name.clone())
        })
        .collect()
}

/// States after which only `fmi2FreeInstance` is answered.
fn stuck(st: State) -> bool {
    matches!(st, State::Fatal | State::StepInProgress)
}

struct Run {
    s: Slave,
    states: [fmi2FMUstate; SLOTS],
    /// What each state holds that a known finding needs (forged bytes, unphysical values).
    taint: [Taint; SLOTS],
    /// Serialized states and their taint.
    blobs: Vec<(Vec<u8>, Taint)>,
    /// C strings handed to the FMU in the current call.
    keep: Vec<CString>,
}

fn pick_vr(inp: &mut Input<'_>, usual: &[u32]) -> u32 {
    let all = &Vrs::get().all;
    match inp.byte() % 16 {
        0 => inp.u32(),
        1 | 2 => all[inp.below(all.len())],
        _ if usual.is_empty() => all[inp.below(all.len())],
        _ => usual[inp.below(usual.len())],
    }
}

fn pick_vrs(inp: &mut Input<'_>, usual: &[u32]) -> Vec<u32> {
    let n = match inp.byte() % 8 {
        0 => 0,
        1..=5 => 1,
        6 => 2,
        _ => 1 + inp.below(8),
    };
    (0..n).map(|_| pick_vr(inp, usual)).collect()
}

fn pick_int(inp: &mut Input<'_>) -> i32 {
    const INTS: [i32; 10] = [0, 1, -1, 2, 3, 1000, 1001, i32::MAX, i32::MIN, 100_000];
    match inp.byte() % 4 {
        0 => inp.u32() as i32,
        _ => INTS[inp.below(INTS.len())],
    }
}

fn is_output(vr: u32) -> bool {
    Table::get().by_vr(vr).is_some_and(|v| {
        v.causality == Causality::Output
            && !matches!(v.binding, Binding::ComputeTime | Binding::ComputeTimeMax)
    })
}

impl Run {
    fn c(&self) -> fmi2Component {
        self.s.c
    }

    fn cstr(&mut self, s: String) -> *const std::ffi::c_char {
        let c = CString::new(s.replace('\0', "")).expect("no NUL");
        let p = c.as_ptr();
        self.keep.push(c);
        p
    }

    /// A value for `plan` (see the module doc of `plan_source`).
    fn plan_value(&mut self, inp: &mut Input<'_>) -> String {
        match inp.byte() % 18 {
            0 => String::new(),
            k @ 1..=4 => plans::SEED_PLANS[usize::from(k) - 1].to_string(),
            5 => DEFAULT_PLAN_TOML.to_string(),
            6 => path_of_default_plan(),
            7 => "default_plan.toml".to_string(),
            8 => format!("file://{}", path_of_default_plan()),
            9 => "/nonexistent/plan.toml".to_string(),
            10 => "p".repeat(1024 * (1 + usize::from(inp.byte()))),
            11 => format!("{} = 1\n", "k".repeat(256 * (1 + usize::from(inp.byte())))),
            12 => {
                let n = inp.below(512);
                let mut t = String::from_utf8_lossy(inp.take(n)).into_owned();
                t.push('\n');
                t
            }
            13 | 14 => plans::edited(inp),
            15 => "initial_com_height = 0.8".to_string(),
            16 => "/".to_string(),
            _ => "/dev/null".to_string(),
        }
    }

    fn op(&mut self, inp: &mut Input<'_>) {
        let vrs = Vrs::get();
        let c = self.c();
        let before = self.s.fingerprint();
        self.keep.clear();
        let (name, status): (&str, fmi2Status) = match inp.byte() % 32 {
            0 => {
                let (td, tol) = (inp.bool(), inp.real());
                let start = if inp.byte() < 200 { 0.0 } else { inp.real() };
                let (sd, stop) = (inp.bool(), inp.real());
                // SAFETY: live instance.
                let st = unsafe { f::fmi2SetupExperiment(c, td.into(), tol, start, sd.into(), stop) };
                ("fmi2SetupExperiment", st)
            }
            // SAFETY (all arms below): `c` is live; every array argument has `n` elements or
            // is NULL with n = 0 or n > MAX_NVR (refused before use).
            1 => ("fmi2EnterInitializationMode", unsafe {
                f::fmi2EnterInitializationMode(c)
            }),
            2 | 3 => ("fmi2ExitInitializationMode", unsafe {
                f::fmi2ExitInitializationMode(c)
            }),
            4..=9 => return self.do_step(inp, before),
            10 | 11 => {
                let vr = pick_vrs(inp, &vrs.real_settable);
                let v: Vec<f64> = vr.iter().map(|_| inp.real()).collect();
                trace(|| format!("fmi2SetReal {:?} = {v:?}", names(&vr)));
                let st = unsafe { f::fmi2SetReal(c, vr.as_ptr(), vr.len(), v.as_ptr()) };
                if st == fmi2Status_fmi2OK && v.iter().copied().any(findings::is_unphysical) {
                    findings::set_unphysical(true);
                }
                ("fmi2SetReal", st)
            }
            12 => {
                let vr = pick_vrs(inp, &vrs.reals);
                let mut v = vec![0.0; vr.len()];
                let st = unsafe { f::fmi2GetReal(c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
                self.s.done("fmi2GetReal", st);
                let state = self.s.state();
                if st == fmi2Status_fmi2OK && state != State::Error {
                    for (r, x) in vr.iter().zip(&v) {
                        assert!(
                            !is_output(*r) || x.is_finite(),
                            "fmi2GetReal OK in state {state} with output vr {r} = {x}"
                        );
                    }
                }
                ("fmi2GetReal", st)
            }
            13 => {
                let vr = pick_vrs(inp, &vrs.int_settable);
                let v: Vec<i32> = vr.iter().map(|_| pick_int(inp)).collect();
                ("fmi2SetInteger", unsafe {
                    f::fmi2SetInteger(c, vr.as_ptr(), vr.len(), v.as_ptr())
                })
            }
            14 => {
                let vr = pick_vrs(inp, &vrs.bool_settable);
                let v: Vec<i32> = vr.iter().map(|_| [0, 1, 2, -1, 255][inp.below(5)]).collect();
                ("fmi2SetBoolean", unsafe {
                    f::fmi2SetBoolean(c, vr.as_ptr(), vr.len(), v.as_ptr())
                })
            }
            15 => match inp.byte() % 3 {
                0 => {
                    let vr = pick_vrs(inp, &vrs.integers);
                    let mut v = vec![0; vr.len()];
                    ("fmi2GetInteger", unsafe {
                        f::fmi2GetInteger(c, vr.as_ptr(), vr.len(), v.as_mut_ptr())
                    })
                }
                1 => {
                    let vr = pick_vrs(inp, &vrs.booleans);
                    let mut v = vec![0; vr.len()];
                    ("fmi2GetBoolean", unsafe {
                        f::fmi2GetBoolean(c, vr.as_ptr(), vr.len(), v.as_mut_ptr())
                    })
                }
                _ => {
                    let vr = pick_vrs(inp, &vrs.strings);
                    let mut v: Vec<fmi2String> = vec![std::ptr::null(); vr.len()];
                    let st = unsafe { f::fmi2GetString(c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
                    if st == fmi2Status_fmi2OK {
                        for p in &v {
                            assert!(!p.is_null(), "fmi2GetString OK with a NULL string");
                            // SAFETY: valid until the next call on the instance.
                            let b = unsafe { CStr::from_ptr(*p) }.to_bytes();
                            assert!(std::str::from_utf8(b).is_ok(), "fmi2GetString: not UTF-8");
                        }
                    }
                    ("fmi2GetString", st)
                }
            },
            16 | 17 => {
                let n = 1 + usize::from(inp.one_in(8));
                let mut vr = vec![vrs.strings[0]; n];
                if inp.one_in(16) {
                    vr[0] = pick_vr(inp, &vrs.all);
                }
                let mut v = Vec::with_capacity(n);
                for _ in 0..n {
                    if inp.one_in(32) {
                        v.push(std::ptr::null());
                    } else {
                        let s = self.plan_value(inp);
                        v.push(self.cstr(s));
                    }
                }
                ("fmi2SetString", unsafe {
                    f::fmi2SetString(c, vr.as_ptr(), n, v.as_ptr())
                })
            }
            18 => {
                let k = inp.below(SLOTS);
                let st = unsafe { f::fmi2GetFMUstate(c, &mut self.states[k]) };
                if st == fmi2Status_fmi2OK {
                    assert!(!self.states[k].is_null(), "fmi2GetFMUstate OK without a state");
                    self.taint[k] = findings::taint();
                }
                ("fmi2GetFMUstate", st)
            }
            19 | 20 => {
                let (p, taint) = match inp.byte() % 16 {
                    0 => (null_mut(), Taint::default()),
                    1 => (foreign().cast(), Taint::default()),
                    _ => {
                        let k = inp.below(SLOTS);
                        (self.states[k], self.taint[k])
                    }
                };
                let st = unsafe { f::fmi2SetFMUstate(c, p) };
                self.s.done("fmi2SetFMUstate", st);
                if st == fmi2Status_fmi2OK {
                    findings::set_taint(taint);
                    let state = self.s.state();
                    if stuck(state) {
                        violated(
                            Finding::StuckAfterSetState,
                            &format!("fmi2SetFMUstate entered state {state}: nothing but fmi2FreeInstance is answered"),
                        );
                    } else if state == State::StepComplete {
                        self.s.assert_outputs_finite("fmi2SetFMUstate");
                    }
                }
                ("fmi2SetFMUstate", st)
            }
            21 => {
                let k = inp.below(SLOTS);
                let st = if inp.one_in(16) {
                    unsafe { f::fmi2FreeFMUstate(c, null_mut()) }
                } else {
                    let st = unsafe { f::fmi2FreeFMUstate(c, &mut self.states[k]) };
                    if st == fmi2Status_fmi2OK {
                        assert!(
                            self.states[k].is_null(),
                            "fmi2FreeFMUstate OK left the pointer set"
                        );
                    }
                    st
                };
                ("fmi2FreeFMUstate", st)
            }
            22 => return self.serialize(inp, before),
            23 => return self.deserialize(inp, before),
            24 => {
                let kind = if inp.one_in(8) {
                    inp.u32()
                } else {
                    u32::from(inp.byte() % 5)
                };
                let null = inp.one_in(16);
                let st = unsafe {
                    match inp.byte() % 5 {
                        0 => {
                            let mut v = 0;
                            f::fmi2GetStatus(c, kind, if null { null_mut() } else { &mut v })
                        }
                        1 => {
                            let mut v = 0.0;
                            let st = f::fmi2GetRealStatus(c, kind, if null { null_mut() } else { &mut v });
                            assert!(
                                st != fmi2Status_fmi2OK || v.is_finite(),
                                "fmi2GetRealStatus = {v}"
                            );
                            st
                        }
                        2 => {
                            let mut v = 0;
                            f::fmi2GetIntegerStatus(c, kind, if null { null_mut() } else { &mut v })
                        }
                        3 => {
                            let mut v = 0;
                            f::fmi2GetBooleanStatus(c, kind, if null { null_mut() } else { &mut v })
                        }
                        _ => {
                            let mut v = std::ptr::null();
                            f::fmi2GetStringStatus(c, kind, if null { null_mut() } else { &mut v })
                        }
                    }
                };
                ("fmi2GetStatus", st)
            }
            25 => {
                let on = inp.bool();
                let n = inp.below(4);
                let mut cats = Vec::with_capacity(n);
                for _ in 0..n {
                    match inp.byte() % 8 {
                        0 => cats.push(std::ptr::null()),
                        1 => {
                            let p = self.cstr("logNope".to_string());
                            cats.push(p)
                        }
                        k => {
                            let p = self.cstr(CATEGORIES[usize::from(k) % 4].to_string());
                            cats.push(p)
                        }
                    }
                }
                ("fmi2SetDebugLogging", unsafe {
                    f::fmi2SetDebugLogging(c, on.into(), n, cats.as_ptr())
                })
            }
            26 => {
                let st = unsafe { f::fmi2Reset(c) };
                if st == fmi2Status_fmi2OK {
                    // Every value is back at its start value.
                    findings::set_taint(Taint::default());
                }
                ("fmi2Reset", st)
            }
            27 => ("fmi2Terminate", unsafe { f::fmi2Terminate(c) }),
            28 | 29 => return self.feed_back(inp),
            30 => {
                let st = unsafe {
                    match inp.byte() % 12 {
                        0 => f::fmi2CancelStep(c),
                        1 => f::fmi2EnterEventMode(c),
                        2 => f::fmi2NewDiscreteStates(c, null_mut()),
                        3 => f::fmi2EnterContinuousTimeMode(c),
                        4 => f::fmi2CompletedIntegratorStep(c, 0, null_mut(), null_mut()),
                        5 => f::fmi2SetTime(c, inp.real()),
                        6 => f::fmi2SetContinuousStates(c, std::ptr::null(), 3),
                        7 => f::fmi2GetDerivatives(c, null_mut(), 3),
                        8 => f::fmi2GetEventIndicators(c, null_mut(), 1),
                        9 => f::fmi2GetNominalsOfContinuousStates(c, null_mut(), 2),
                        10 => f::fmi2SetRealInputDerivatives(
                            c,
                            std::ptr::null(),
                            1,
                            std::ptr::null(),
                            std::ptr::null(),
                        ),
                        _ => f::fmi2GetDirectionalDerivative(
                            c,
                            std::ptr::null(),
                            1,
                            std::ptr::null(),
                            1,
                            std::ptr::null(),
                            null_mut(),
                        ),
                    }
                };
                assert_ne!(st, fmi2Status_fmi2OK, "an unsupported function returned fmi2OK");
                ("unsupported", st)
            }
            _ => {
                // Calls on no instance, a foreign pointer, and argument counts above MAX_NVR.
                let st = unsafe {
                    match inp.byte() % 4 {
                        0 => f::fmi2DoStep(null_mut(), 0.0, 0.005, 1),
                        1 => f::fmi2DoStep(foreign().cast(), 0.0, 0.005, 1),
                        2 => f::fmi2GetReal(c, std::ptr::null(), usize::MAX, null_mut()),
                        _ => f::fmi2SetReal(c, std::ptr::null(), (1 << 16) + 1, std::ptr::null()),
                    }
                };
                assert_eq!(
                    st, fmi2Status_fmi2Error,
                    "a call with a bad pointer was not refused"
                );
                ("bad pointers", st)
            }
        };
        self.after(name, status, before);
    }

    /// The checks after every call: status, log, refused → unchanged.
    fn after(&mut self, name: &str, status: fmi2Status, before: (State, Vec<u64>)) {
        trace(|| format!("{name} -> {status} (state {})", self.s.state()));
        if let Some(c) = CALLS.get(status as usize) {
            findings::count(c);
        }
        self.s.done(name, status);
        if status == fmi2Status_fmi2Error {
            let now = self.s.fingerprint();
            if now != before {
                let diff = before.1.iter().zip(&now.1).position(|(a, b)| a != b);
                panic!(
                    "{name} returned fmi2Error but changed the instance: state {} -> {}, first changed value #{diff:?}",
                    before.0, now.0
                );
            }
        }
    }

    fn do_step(&mut self, inp: &mut Input<'_>, before: (State, Vec<u64>)) {
        let vrs = Vrs::get();
        let stepping = self.s.state() == State::StepComplete;
        let now = if stepping {
            self.s.last_successful_time().unwrap_or(0.0)
        } else {
            0.0
        };
        let (dt, preview) = if stepping {
            let (_, v) = self.s.get_reals(&[vrs.dt, vrs.preview_time]);
            (v[0], v[1])
        } else {
            (0.005, 1.6)
        };
        let t = match inp.byte() % 8 {
            0..=4 => now,
            5 => now + inp.real() * 1e-6,
            6 => inp.real(),
            _ => now - dt,
        };
        // Mostly a few cycles (the feasible-ZMP QP can take 0.3 ms a cycle), sometimes 400.
        let b = inp.byte();
        let k = 1.0
            + if b < 224 {
                f64::from(b % 16)
            } else {
                f64::from(b - 224) * 13.0
            };
        let h = match inp.byte() % 8 {
            0..=5 => k * dt,
            6 => inp.real(),
            _ => k * dt * 0.37,
        };
        let cycles = h / dt;
        let accepted_size = h.is_finite() && h > 0.0 && cycles < 4294967296.0;
        if accepted_size {
            let work = cycles * (preview / dt).max(64.0);
            if cycles > MAX_CYCLES_PER_CALL || work > MAX_WORK_PER_CALL {
                findings::count(&LONG_STEPS_SKIPPED);
                return;
            }
        }
        let st = self.s.do_step(t, h);
        trace(|| format!("fmi2DoStep(t = {t}, h = {h}) -> {st}"));
        if st == fmi2Status_fmi2OK {
            findings::count(&STEPS_OK);
            self.s.assert_outputs_finite("fmi2DoStep");
        } else if st == fmi2Status_fmi2Discard {
            assert_eq!(
                self.s.state(),
                State::StepFailed,
                "fmi2DoStep returned fmi2Discard"
            );
        }
        self.after("fmi2DoStep", st, before);
    }

    /// An ideal plant: the measured wrench of every limb is its reference wrench times a
    /// factor (0, ½, 1, 2, −1 or a fuzzed real).
    fn feed_back(&mut self, inp: &mut Input<'_>) {
        if self.s.state() != State::StepComplete {
            return;
        }
        let vrs = Vrs::get();
        let (ins, outs): (Vec<u32>, Vec<u32>) = vrs.wrench_pairs.iter().copied().unzip();
        let (s, v) = self.s.get_reals(&outs);
        assert_eq!(s, fmi2Status_fmi2OK);
        let k = [0.0, 0.5, 1.0, 1.0, 1.0, 2.0, -1.0, f64::NAN][inp.below(8)];
        let k = if k.is_nan() { inp.real() } else { k };
        let v: Vec<f64> = v.iter().map(|x| x * k).collect();
        let before = self.s.fingerprint();
        let st = self.s.set_reals(&ins, &v);
        if st == fmi2Status_fmi2OK && v.iter().copied().any(findings::is_unphysical) {
            findings::set_unphysical(true);
        }
        self.after("fmi2SetReal", st, before);
    }

    fn serialize(&mut self, inp: &mut Input<'_>, before: (State, Vec<u64>)) {
        let c = self.c();
        let k = inp.below(SLOTS);
        let (p, taint) = (self.states[k], self.taint[k]);
        let mut size = 0usize;
        // SAFETY: live instance; out-pointer valid or NULL.
        let null_size = inp.one_in(16);
        let st =
            unsafe { f::fmi2SerializedFMUstateSize(c, p, if null_size { null_mut() } else { &mut size }) };
        self.after("fmi2SerializedFMUstateSize", st, before);
        if st != fmi2Status_fmi2OK || null_size {
            return;
        }
        assert!(size >= 8, "serialized size {size}");
        let len = match inp.byte() % 8 {
            0 => size - 1,
            1 => size + 17,
            2 => 0,
            _ => size,
        };
        let mut buf = vec![0u8; len];
        let before = self.s.fingerprint();
        // SAFETY: a buffer of `len` bytes.
        let st = unsafe { f::fmi2SerializeFMUstate(c, p, buf.as_mut_ptr().cast(), len) };
        if len < size {
            assert_eq!(st, fmi2Status_fmi2Error, "serialized into {len} of {size} bytes");
        } else if st == fmi2Status_fmi2OK {
            if self.blobs.len() >= SLOTS {
                self.blobs.remove(0);
            }
            self.blobs.push((buf, taint));
        }
        self.after("fmi2SerializeFMUstate", st, before);
    }

    fn deserialize(&mut self, inp: &mut Input<'_>, before: (State, Vec<u64>)) {
        let c = self.c();
        let (mut b, mut taint) = match self.blobs.len() {
            0 => (Vec::new(), Taint::default()),
            n => self.blobs[inp.below(n)].clone(),
        };
        let mode = inp.byte() % 8;
        match mode {
            0..=2 => {}
            3 if !b.is_empty() => {
                let at = inp.below(b.len().min(1 << 16));
                b[at] ^= inp.byte() | 1;
            }
            4 => b.truncate(inp.below(b.len().max(1))),
            5 if !b.is_empty() => {
                let at = inp.below(b.len().min(1 << 16));
                b[at] ^= inp.byte() | 1;
                crate::state::reframe(&mut b);
            }
            6 => b.extend_from_slice(inp.take(16)),
            _ => {
                let n = inp.below(256);
                b = inp.take(n).to_vec();
            }
        }
        taint.forged |= mode == 5;
        let k = inp.below(SLOTS);
        let old = self.states[k];
        // SAFETY: a buffer of `b.len()` bytes; the slot is NULL or a state of this FMU.
        let st = unsafe { f::fmi2DeSerializeFMUstate(c, b.as_ptr().cast(), b.len(), &mut self.states[k]) };
        if st == fmi2Status_fmi2OK {
            self.taint[k] = taint;
        } else {
            assert_eq!(
                self.states[k], old,
                "a refused fmi2DeSerializeFMUstate changed the slot"
            );
        }
        self.after("fmi2DeSerializeFMUstate", st, before);
    }

    fn finish(mut self) {
        let c = self.c();
        if stuck(self.s.state()) {
            // A known finding: nothing but fmi2FreeInstance is answered.
            for p in &mut self.states {
                // SAFETY: states of this FMU that it no longer frees.
                unsafe { crate::host::drop_stuck_state(p) };
            }
            findings::set_taint(Taint::default());
            return;
        }
        for k in 0..SLOTS {
            if !self.states[k].is_null() {
                // SAFETY: a state of this instance.
                let st = unsafe { f::fmi2FreeFMUstate(c, &mut self.states[k]) };
                check_status("fmi2FreeFMUstate", st);
                assert_eq!(
                    st,
                    fmi2Status_fmi2OK,
                    "fmi2FreeFMUstate refused in state {}",
                    self.s.state()
                );
            }
        }
        self.s.drain();
        findings::set_taint(Taint::default());
        // Dropping the slave frees the instance and checks its last messages.
    }
}

/// The instantiation an input asks for (byte 0).
fn instantiate(inp: &mut Input<'_>) -> Option<Slave> {
    let b = inp.byte();
    let logging = b & 0x10 != 0;
    let name = CString::new("fuzz").expect("name");
    let guid = CString::new(guid_of_built_in()).expect("guid");
    let res = CString::new(resources_uri()).expect("uri");
    let co = fmi2Type_fmi2CoSimulation;
    let made = match b % 16 {
        0..=9 => Slave::instantiate(Some(&name), co, Some(&guid), Some(&res), logging),
        10 => {
            let other = CString::new("{00000000-0000-0000-0000-000000000000}").expect("guid");
            Slave::instantiate(Some(&name), co, Some(&other), Some(&res), logging)
        }
        11 => Slave::instantiate(
            Some(&name),
            fmi2Type_fmi2ModelExchange,
            Some(&guid),
            Some(&res),
            logging,
        ),
        12 => {
            let t = inp.u32();
            let made = Slave::instantiate(Some(&name), t, Some(&guid), Some(&res), logging);
            if let Err(log) = &made {
                // fmi2Type is a C int: a master's -1 must read as -1.
                let said = format!("fmuType = {} ", t as i32);
                if !log
                    .iter()
                    .any(|e| String::from_utf8_lossy(&e.message).contains(&said))
                {
                    violated(
                        Finding::UnsignedFmuType,
                        &format!("fmi2Instantiate(fmuType = {}): {log:?}", t as i32),
                    );
                }
            }
            made
        }
        13 => Slave::instantiate(None, co, Some(&guid), Some(&res), logging),
        14 => {
            let uri = match inp.byte() % 6 {
                0 => None,
                1 => Some("http://example.org/r".to_string()),
                2 => Some("file://otherhost/x".to_string()),
                3 => Some("file:///bad%zz".to_string()),
                4 => Some(format!(
                    "file:///{}",
                    "r".repeat(64 * (1 + usize::from(inp.byte())))
                )),
                _ => Some(String::from_utf8_lossy(inp.take(32)).replace('\0', "")),
            };
            let uri = uri.map(|u| CString::new(u).expect("uri"));
            Slave::instantiate(Some(&name), co, Some(&guid), uri.as_deref(), logging)
        }
        _ => {
            // NULL callback functions: refused without a logger.
            // SAFETY: valid strings; NULL functions are checked.
            let c = unsafe {
                f::fmi2Instantiate(
                    name.as_ptr(),
                    co,
                    guid.as_ptr(),
                    res.as_ptr(),
                    std::ptr::null(),
                    0,
                    0,
                )
            };
            assert!(c.is_null(), "fmi2Instantiate without callbacks made an instance");
            return None;
        }
    };
    match made {
        Ok(s) => Some(s),
        Err(log) => {
            assert!(b % 16 >= 10, "a correct fmi2Instantiate was refused: {log:?}");
            assert!(
                log.iter().any(|e| e.status == fmi2Status_fmi2Error),
                "a refused fmi2Instantiate logged no error"
            );
            None
        }
    }
}

/// The fuzz target.
pub fn run(data: &[u8]) {
    findings::report_at_exit(report);
    let mut inp = Input::new(data);
    let Some(s) = instantiate(&mut inp) else { return };
    findings::set_taint(Taint::default());
    let mut run = Run {
        s,
        states: [null_mut(); SLOTS],
        taint: [Taint::default(); SLOTS],
        blobs: Vec::new(),
        keep: Vec::new(),
    };
    for _ in 0..MAX_OPS {
        if inp.is_empty() || stuck(run.s.state()) {
            break;
        }
        run.op(&mut inp);
    }
    run.finish();
}
