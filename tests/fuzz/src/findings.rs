//! Broken invariants and the known open ones.
//!
//! A broken invariant is a panic (a libFuzzer crash), unless it is a [`KNOWN`] finding: a
//! product bug already reported, with its regression test `tests/issue_*.rs` marked
//! `#[ignore]` until the fix lands. A known finding is printed once per process and the
//! input goes on, so that the bounded CI run keeps looking for new bugs. With
//! `MCC_FUZZ_STRICT=1` every finding is a crash (or only the listed kinds:
//! `MCC_FUZZ_STRICT=CaughtPanic,NonFiniteAfterOk`). When a fix lands, its entry here goes
//! (and the `#[ignore]` of its test): from then on the fuzzer guards it too.

use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

/// Kinds of broken invariants that can be tolerated while known.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Finding {
    /// The FMU caught a panic (logged as an internal error).
    CaughtPanic,
    /// fmi2OK with a non-finite output.
    NonFiniteAfterOk,
    /// A message longer than [`crate::host::MAX_MESSAGE_BYTES`].
    LongMessage,
    /// After `fmi2SetFMUstate` the instance is in a state it can never leave (only
    /// `fmi2FreeInstance` is answered).
    StuckAfterSetState,
    /// A forged state's call-sequence state has no generator behind it (outputs refused).
    StateWithoutGenerator,
    /// A number in a message printed with more than [`MAX_DIGITS`] digits in a row (a real
    /// not in shortest round-trip form).
    LongNumber,
    /// `fmuType` printed as an unsigned number.
    UnsignedFmuType,
}

/// Most consecutive digits of a number in a message (u64::MAX has 20).
pub const MAX_DIGITS: usize = 24;

/// When a known finding is tolerated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum When {
    /// Always.
    Any,
    /// After `fmi2SetFMUstate` of a deserialized state whose bytes were mutated behind a
    /// recomputed frame ([`forged`]).
    Forged,
    /// After `fmi2SetReal` accepted a parameter or input of magnitude above
    /// [`UNPHYSICAL`] or below [`UNPHYSICAL_SMALL`] ([`unphysical`]).
    Unphysical,
}

/// Magnitude above which no parameter or input of this FMU is physical (forces of a
/// 65 kg robot are below 10⁴ N, lengths below 10³ m, times below 3600 s).
pub const UNPHYSICAL: f64 = 1e4;
/// Magnitude below which no non-zero parameter or input is physical (a gravity, mass or
/// speed of 10⁻⁶ SI units).
pub const UNPHYSICAL_SMALL: f64 = 1e-6;

/// Whether `x` is outside every physical range of this FMU's parameters and inputs
/// (finite values only: NaN and infinities are refused by the core).
pub fn is_unphysical(x: f64) -> bool {
    x.is_finite() && (x.abs() > UNPHYSICAL || (x != 0.0 && x.abs() < UNPHYSICAL_SMALL))
}

/// A reported, not yet fixed finding.
pub struct Known {
    /// What broke.
    pub finding: Finding,
    /// When it is tolerated.
    pub when: When,
    /// Its regression test.
    pub test: &'static str,
    /// One line on the bug.
    pub what: &'static str,
}

/// The open findings (see the fuzzing report in `tests/fuzz/README.md`). None: the eight
/// of the first runs (forged FMU states, unphysical inputs, long messages and numbers,
/// `fmuType` unsigned) are fixed, their regression tests run in `cargo test`.
pub const KNOWN: &[Known] = &[];

/// What the running instance has been given that a known finding needs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Taint {
    /// It runs a state whose bytes were mutated behind a recomputed frame.
    pub forged: bool,
    /// It accepted a value of a magnitude no parameter or input has ([`is_unphysical`]).
    pub unphysical: bool,
}

thread_local! {
    static TAINT: Cell<Taint> = const { Cell::new(Taint { forged: false, unphysical: false }) };
}

/// The running instance's taint.
pub fn taint() -> Taint {
    TAINT.with(Cell::get)
}

/// Set the running instance's taint (a restored FMU state brings its own).
pub fn set_taint(t: Taint) {
    TAINT.with(|c| c.set(t));
}

/// Whether the instance runs a forged state.
pub fn forged() -> bool {
    taint().forged
}

/// Mark whether the instance runs a forged state.
pub fn set_forged(on: bool) {
    set_taint(Taint {
        forged: on,
        ..taint()
    });
}

/// Whether the instance accepted an unphysical value.
pub fn unphysical() -> bool {
    taint().unphysical
}

/// Mark whether the instance accepted an unphysical value.
pub fn set_unphysical(on: bool) {
    set_taint(Taint {
        unphysical: on,
        ..taint()
    });
}

fn applies(w: When) -> bool {
    match w {
        When::Any => true,
        When::Forged => forged(),
        When::Unphysical => unphysical(),
    }
}

/// Whether `finding` is a crash even when known: `MCC_FUZZ_STRICT=1` (all), or a
/// comma-separated list of [`Finding`] names (`MCC_FUZZ_STRICT=CaughtPanic,LongMessage`).
pub fn strict(finding: Finding) -> bool {
    static S: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    let s = S.get_or_init(|| std::env::var("MCC_FUZZ_STRICT").unwrap_or_default());
    s == "1" || s.split(',').any(|w| w.trim() == format!("{finding:?}"))
}

static SEEN: [AtomicU64; 8] = [const { AtomicU64::new(0) }; 8];

/// How often each [`KNOWN`] entry was met in this process.
pub fn counts() -> Vec<(&'static str, u64)> {
    KNOWN
        .iter()
        .enumerate()
        .map(|(i, k)| (k.test, SEEN[i].load(Ordering::Relaxed)))
        .collect()
}

/// A broken invariant: a panic, unless it is known and not `strict`.
pub fn violated(finding: Finding, message: &str) {
    if !strict(finding) {
        let hit = KNOWN.iter().position(|k| k.finding == finding && applies(k.when));
        if let Some(i) = hit {
            if SEEN[i].fetch_add(1, Ordering::Relaxed) == 0 {
                let head: String = message.chars().take(400).collect();
                eprintln!(
                    "fuzz: known finding ({}; set MCC_FUZZ_STRICT=1 to stop on it): {}\n      first case: {head}",
                    KNOWN[i].test, KNOWN[i].what
                );
            }
            return;
        }
    }
    panic!("{message}");
}

/// Print `report()` when the process exits (libFuzzer ends with `exit`), once per process.
pub fn report_at_exit(report: fn() -> String) {
    static REPORT: std::sync::OnceLock<fn() -> String> = std::sync::OnceLock::new();
    extern "C" fn print() {
        if let Some(r) = REPORT.get() {
            eprintln!("fuzz: {}", r());
        }
    }
    unsafe extern "C" {
        fn atexit(f: extern "C" fn()) -> std::ffi::c_int;
    }
    if REPORT.set(report).is_ok() {
        // SAFETY: registers a plain function without arguments.
        unsafe { atexit(print) };
    }
}

/// A counter for [`report_at_exit`].
pub fn count(c: &AtomicU64) {
    c.fetch_add(1, Ordering::Relaxed);
}

/// A counter's value.
pub fn get(c: &AtomicU64) -> u64 {
    c.load(Ordering::Relaxed)
}
