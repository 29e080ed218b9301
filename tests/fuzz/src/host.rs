//! A master around the FMU's C API as linked into the fuzz binary
//! (`multicontact_com::fmi::functions`): instantiation with a capturing logger, and the
//! invariants every call and every message must keep. A violated invariant panics outside
//! any FMI call, which libFuzzer reports as a crash.

use crate::findings::{violated, Finding, MAX_DIGITS};
use fmi_sys::fmi2::*;
use multicontact_com::fmi::functions as f;
use multicontact_com::fmi::instance::Instance;
use multicontact_com::fmi::model_description::guid_of_built_in;
use multicontact_com::fmi::state::State;
use multicontact_com::fmi::variables::{Binding, Causality, Table, VarType};
use std::cell::RefCell;
use std::ffi::{c_char, CStr, CString};

/// Longest message accepted from the FMU's logger \[bytes\]. Issue 11 §3 caps echoed values
/// at about 200 characters; a message is a sentence naming a call, a variable, a state and
/// a range, plus at most a few such values.
pub const MAX_MESSAGE_BYTES: usize = 4096;

/// The log categories of the modelDescription.
pub const CATEGORIES: [&str; 4] = ["logStatusError", "logStatusWarning", "logEvents", "logAll"];

/// One message of the FMU's logger.
#[derive(Clone, Debug)]
pub struct Entry {
    /// Instance name the FMU passed.
    pub instance: Vec<u8>,
    /// Status argument.
    pub status: fmi2Status,
    /// Category argument (None for NULL).
    pub category: Option<Vec<u8>>,
    /// Whether the format was exactly `"%s"`.
    pub format_ok: bool,
    /// The message bytes (the `%s` argument).
    pub message: Vec<u8>,
}

/// What the logger received; the instance's `componentEnvironment`.
#[derive(Default)]
pub struct Log {
    entries: RefCell<Vec<Entry>>,
}

fn bytes_of(p: *const c_char) -> Option<Vec<u8>> {
    // SAFETY: non-NULL strings from the FMU are NUL-terminated (FMI contract).
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_bytes().to_vec())
}

/// The `fmi2CallbackLogger`, taking the first variadic argument as a sixth fixed one (the
/// x86-64 System V and AArch64 conventions pass it the same way; the FMU always logs with
/// the format `"%s"`, which [`check_entry`] checks).
unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
    arg0: *const c_char,
) {
    // SAFETY: `env` is the `Log` given at instantiation, which outlives the instance.
    let Some(log) = (unsafe { env.cast::<Log>().as_ref() }) else {
        return;
    };
    let format = bytes_of(message).unwrap_or_default();
    let format_ok = format == b"%s";
    let message = if format_ok {
        bytes_of(arg0).unwrap_or_default()
    } else {
        format
    };
    log.entries.borrow_mut().push(Entry {
        instance: bytes_of(instance).unwrap_or_default(),
        status,
        category: bytes_of(category),
        format_ok,
        message,
    });
}

type FixedLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);

/// The callback table of an instance logging into `log`.
pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    // SAFETY: the two signatures agree in the fixed arguments; see `logger`.
    let variadic = unsafe {
        std::mem::transmute::<
            FixedLogger,
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                ...
            ),
        >(logger)
    };
    fmi2CallbackFunctions {
        logger: Some(variadic),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: (log as *const Log).cast_mut().cast(),
    }
}

/// Statistics over a process (reported by the targets at exit with `-print_final_stats`).
#[derive(Default, Debug, Clone, Copy)]
pub struct Stats {
    /// Longest message seen \[bytes\].
    pub longest_message: usize,
}

thread_local! {
    static STATS: RefCell<Stats> = RefCell::new(Stats::default());
}

/// The statistics so far.
pub fn stats() -> Stats {
    STATS.with(|s| *s.borrow())
}

thread_local! {
    /// Where the last panic happened, with a backtrace (the FMU's boundary catches panics
    /// inside FMI calls and reports only the payload).
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Record the location and backtrace of every panic before the hooks installed so far
/// (the FMU's quiet hook, libFuzzer's abort) see it. Installed after the first instance,
/// whose creation installs the FMU's hook.
fn install_location_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let bt = std::backtrace::Backtrace::force_capture();
            let at = info.location().map(|l| l.to_string()).unwrap_or_default();
            LAST_PANIC.with(|p| *p.borrow_mut() = Some(format!("panic at {at}\n{bt}")));
            previous(info);
        }));
    });
}

/// Numbers in the FMU's own words (outside the back-quoted values it echoes) have at most
/// [`MAX_DIGITS`] digits in a row.
pub fn check_numbers(text: &str) {
    let own = text.split('`').step_by(2).collect::<Vec<_>>().join(" ");
    let run = own
        .split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0);
    if run > MAX_DIGITS {
        let head: String = text.chars().take(200).collect();
        violated(Finding::LongNumber, &format!("a {run}-digit number in: {head}…"));
    }
}

/// Whether a message is the panic boundary's report (`fmi2Xxx: internal error (caught
/// panic: …`). Only the start is looked at: the rest may quote any value a master passed.
pub fn is_caught_panic(text: &str) -> bool {
    text.split_once(": ").is_some_and(|(call, rest)| {
        call.starts_with("fmi2")
            && call.chars().all(|c| c.is_ascii_alphanumeric())
            && rest.starts_with("internal error (caught panic")
    })
}

/// Check one message: a valid status and category, the `"%s"` format, UTF-8, capped in
/// length, and no caught panic (an internal error is a bug, not an answer).
pub fn check_entry(e: &Entry, instance_name: &[u8]) {
    let text = String::from_utf8_lossy(&e.message);
    let head: String = text.chars().take(300).collect();
    assert!(
        (fmi2Status_fmi2OK..=fmi2Status_fmi2Fatal).contains(&e.status),
        "logged status {} is no fmi2Status: {head}",
        e.status
    );
    let cat = e.category.as_deref().unwrap_or(b"<NULL>");
    assert!(
        CATEGORIES.iter().any(|c| c.as_bytes() == cat),
        "unknown log category `{}`: {head}",
        String::from_utf8_lossy(cat)
    );
    assert!(e.format_ok, "message not logged with the format \"%s\": {head}");
    assert_eq!(
        e.instance, instance_name,
        "logged under another instance name: {head}"
    );
    assert!(
        std::str::from_utf8(&e.message).is_ok(),
        "message is not UTF-8: {head}"
    );
    if is_caught_panic(&text) {
        let at = LAST_PANIC.with(|p| p.take()).unwrap_or_default();
        violated(
            Finding::CaughtPanic,
            &format!("the FMU caught a panic: {text}\n{at}"),
        );
    }
    STATS.with(|s| {
        let mut s = s.borrow_mut();
        s.longest_message = s.longest_message.max(e.message.len());
    });
    check_numbers(&text);
    if e.message.len() > MAX_MESSAGE_BYTES {
        violated(
            Finding::LongMessage,
            &format!(
                "message of {} bytes (cap {MAX_MESSAGE_BYTES}): {head} …",
                e.message.len()
            ),
        );
    }
}

/// A status returned by the C API must be one of the five the FMU may return
/// (`fmi2Pending` never: steps are synchronous).
pub fn check_status(call: &str, s: fmi2Status) -> fmi2Status {
    assert!(
        (fmi2Status_fmi2OK..=fmi2Status_fmi2Fatal).contains(&s),
        "{call} returned {s}, not an fmi2Status this FMU may return"
    );
    s
}

/// Value references of the table, by type and causality.
pub struct Vrs {
    /// Every value reference (any type).
    pub all: Vec<u32>,
    /// Real variables.
    pub reals: Vec<u32>,
    /// Real outputs except `computeTime` and `computeTimeMax`.
    pub real_outputs: Vec<u32>,
    /// Real parameters and inputs.
    pub real_settable: Vec<u32>,
    /// Integer variables.
    pub integers: Vec<u32>,
    /// Boolean variables.
    pub booleans: Vec<u32>,
    /// String variables.
    pub strings: Vec<u32>,
    /// Non-output Integer and Boolean variables.
    pub int_settable: Vec<u32>,
    /// Non-output Boolean variables.
    pub bool_settable: Vec<u32>,
    /// `(measured input, reference output)` pairs of every limb wrench component.
    pub wrench_pairs: Vec<(u32, u32)>,
    /// `dt` and `previewTime`.
    pub dt: u32,
    /// `previewTime`.
    pub preview_time: u32,
    /// Integer and Boolean outputs.
    pub discrete_outputs: (Vec<u32>, Vec<u32>),
}

impl Vrs {
    /// From the FMU's variable table.
    pub fn get() -> &'static Vrs {
        static V: std::sync::OnceLock<Vrs> = std::sync::OnceLock::new();
        V.get_or_init(|| {
            let t = Table::get();
            let vars = t.variables();
            let pick = |p: &dyn Fn(&multicontact_com::fmi::variables::Variable) -> bool| {
                vars.iter().filter(|v| p(v)).map(|v| v.vr).collect::<Vec<_>>()
            };
            let mut wrench_pairs = Vec::new();
            for v in vars.iter().filter(|v| v.name.contains(".measured.")) {
                let out = v.name.replace(".measured", "");
                if let Some(o) = t.by_name(&out) {
                    wrench_pairs.push((v.vr, o.vr));
                }
            }
            Vrs {
                all: pick(&|_| true),
                reals: pick(&|v| v.ty == VarType::Real),
                real_outputs: pick(&|v| {
                    v.ty == VarType::Real
                        && v.causality == Causality::Output
                        && !matches!(v.binding, Binding::ComputeTime | Binding::ComputeTimeMax)
                }),
                real_settable: pick(&|v| v.ty == VarType::Real && v.causality != Causality::Output),
                integers: pick(&|v| v.ty == VarType::Integer),
                booleans: pick(&|v| v.ty == VarType::Boolean),
                strings: pick(&|v| v.ty == VarType::String),
                int_settable: pick(&|v| v.ty == VarType::Integer && v.causality != Causality::Output),
                bool_settable: pick(&|v| v.ty == VarType::Boolean && v.causality != Causality::Output),
                wrench_pairs,
                dt: t.by_name("dt").expect("dt").vr,
                preview_time: t.by_name("previewTime").expect("previewTime").vr,
                discrete_outputs: (
                    pick(&|v| v.ty == VarType::Integer && v.causality == Causality::Output),
                    pick(&|v| v.ty == VarType::Boolean && v.causality == Causality::Output),
                ),
            }
        })
    }
}

/// The `file:` URI of the repository's `resources/` (the FMU's resources directory).
pub fn resources_uri() -> String {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../resources");
    let dir = dir.canonicalize().unwrap_or(dir);
    format!("file://{}", dir.display())
}

/// Free an FMU state the FMU no longer frees (`fmi2FreeFMUstate` is refused once an
/// instance is stuck in `Fatal`/`StepInProgress`, a known finding): without this the state
/// leaks and LeakSanitizer reports it on every such input.
///
/// # Safety
/// `p` is NULL or a state handed out by this FMU (a `Box<FmuState>` behind the pointer,
/// `state_slot` in `src/fmi/functions.rs`) and not freed.
pub unsafe fn drop_stuck_state(p: &mut fmi2FMUstate) {
    if !p.is_null() {
        // SAFETY: see above.
        drop(unsafe { Box::from_raw(p.cast::<multicontact_com::fmi::model::FmuState>()) });
        *p = std::ptr::null_mut();
    }
}

/// A live instance and its log. Dropping it frees the instance.
pub struct Slave {
    /// The instance (never NULL).
    pub c: fmi2Component,
    /// Its log (boxed: the FMU keeps the pointer).
    pub log: Box<Log>,
    /// Its name.
    pub name: CString,
}

impl Slave {
    /// `fmi2Instantiate` as a master does it; `Err` carries the log of a refusal.
    pub fn instantiate(
        name: Option<&CStr>,
        fmu_type: fmi2Type,
        guid: Option<&CStr>,
        resources: Option<&CStr>,
        logging_on: bool,
    ) -> Result<Slave, Vec<Entry>> {
        let log = Box::<Log>::default();
        let cb = callbacks(&log);
        let p = |s: Option<&CStr>| s.map_or(std::ptr::null(), CStr::as_ptr);
        // SAFETY: valid strings or NULL, and a callback table that outlives the call.
        let c = unsafe {
            f::fmi2Instantiate(
                p(name),
                fmu_type,
                p(guid),
                p(resources),
                &cb,
                0,
                fmi2Boolean::from(logging_on),
            )
        };
        let entries = log.entries.take();
        let instance_name = name.map_or(&b"?"[..], CStr::to_bytes);
        for e in &entries {
            check_entry(e, instance_name);
        }
        if c.is_null() {
            return Err(entries);
        }
        install_location_hook();
        Ok(Slave {
            c,
            log,
            name: name.expect("instantiated without a name").to_owned(),
        })
    }

    /// An instance of the FMU with its own GUID and resources, logging on or off.
    pub fn new(name: &str, logging_on: bool) -> Slave {
        let name = CString::new(name).expect("name");
        let guid = CString::new(guid_of_built_in()).expect("guid");
        let res = CString::new(resources_uri()).expect("uri");
        Slave::instantiate(
            Some(&name),
            fmi2Type_fmi2CoSimulation,
            Some(&guid),
            Some(&res),
            logging_on,
        )
        .unwrap_or_else(|log| panic!("fmi2Instantiate refused: {log:?}"))
    }

    /// Check and forget what was logged since the last call.
    pub fn drain(&self) -> Vec<Entry> {
        let entries = self.log.entries.take();
        for e in &entries {
            check_entry(e, self.name.to_bytes());
        }
        entries
    }

    /// Forget what was logged, unchecked.
    pub fn log_entries(&self) -> Vec<Entry> {
        self.log.entries.take()
    }

    /// The call-sequence state (read from the instance behind the pointer).
    pub fn state(&self) -> State {
        // SAFETY: `c` is a live instance made by `fmi2Instantiate` in this process.
        unsafe { &*self.c.cast::<Instance>() }.state()
    }

    /// Check a returned status and the log of the call.
    pub fn done(&self, call: &str, s: fmi2Status) -> fmi2Status {
        check_status(call, s);
        self.drain();
        s
    }

    /// `fmi2SetupExperiment` + enter/exit initialization; panics unless all OK.
    pub fn init(&self, start: f64) {
        // SAFETY: live instance.
        unsafe {
            assert_eq!(
                f::fmi2SetupExperiment(self.c, 0, 0.0, start, 0, 0.0),
                fmi2Status_fmi2OK
            );
            assert_eq!(f::fmi2EnterInitializationMode(self.c), fmi2Status_fmi2OK);
            let s = f::fmi2ExitInitializationMode(self.c);
            assert_eq!(s, fmi2Status_fmi2OK, "{:?}", self.drain());
        }
        self.drain();
    }

    /// Reals by value reference (status and values).
    pub fn get_reals(&self, vr: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![0.0; vr.len()];
        // SAFETY: arrays of `vr.len()` elements.
        let s = unsafe { f::fmi2GetReal(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (self.done("fmi2GetReal", s), v)
    }

    /// Set reals by value reference.
    pub fn set_reals(&self, vr: &[u32], v: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), v.len());
        // SAFETY: arrays of `vr.len()` elements.
        let s = unsafe { f::fmi2SetReal(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) };
        self.done("fmi2SetReal", s)
    }

    /// Integers by value reference.
    pub fn get_ints(&self, vr: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut v = vec![0; vr.len()];
        // SAFETY: arrays of `vr.len()` elements.
        let s = unsafe { f::fmi2GetInteger(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (self.done("fmi2GetInteger", s), v)
    }

    /// Booleans by value reference.
    pub fn get_bools(&self, vr: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut v = vec![0; vr.len()];
        // SAFETY: arrays of `vr.len()` elements.
        let s = unsafe { f::fmi2GetBoolean(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (self.done("fmi2GetBoolean", s), v)
    }

    /// `fmi2DoStep(t, h)`.
    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        let s = unsafe { f::fmi2DoStep(self.c, t, h, 1) };
        self.done("fmi2DoStep", s)
    }

    /// `fmi2LastSuccessfulTime`, where the state allows asking.
    pub fn last_successful_time(&self) -> Option<f64> {
        let mut t = f64::NAN;
        // SAFETY: live instance, valid out-pointer.
        let s = unsafe { f::fmi2GetRealStatus(self.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) };
        (self.done("fmi2GetRealStatus", s) == fmi2Status_fmi2OK).then_some(t)
    }

    /// Every Real output (but `computeTime` and `computeTimeMax`) is finite; panics naming the first that is not.
    pub fn assert_outputs_finite(&self, after: &str) {
        assert!(
            self.outputs_finite_if_readable(after),
            "fmi2GetReal of the outputs after {after}"
        );
    }

    /// Like [`Slave::assert_outputs_finite`] but `false` when the outputs cannot be read.
    pub fn outputs_finite_if_readable(&self, after: &str) -> bool {
        let vrs = Vrs::get();
        let (s, v) = self.get_reals(&vrs.real_outputs);
        if s != fmi2Status_fmi2OK {
            return false;
        }
        if let Some(k) = v.iter().position(|x| !x.is_finite()) {
            let name = &Table::get().by_vr(vrs.real_outputs[k]).expect("vr").name;
            violated(
                Finding::NonFiniteAfterOk,
                &format!("{after} returned fmi2OK but output `{name}` = {}", v[k]),
            );
        }
        true
    }

    /// Every readable value as bits (parameters, inputs, outputs but `computeTime` and `computeTimeMax`), for
    /// "a refused call changes nothing"; empty where the state allows no getter.
    pub fn fingerprint(&self) -> (State, Vec<u64>) {
        let st = self.state();
        let vrs = Vrs::get();
        let with_outputs = matches!(
            st,
            State::StepComplete | State::StepFailed | State::Terminated | State::Error
        );
        let mut out = Vec::new();
        if with_outputs || st == State::InitializationMode {
            let keep = |vr: &[u32]| -> Vec<u32> {
                vr.iter()
                    .copied()
                    .filter(|r| {
                        let v = Table::get().by_vr(*r).expect("vr");
                        !matches!(v.binding, Binding::ComputeTime | Binding::ComputeTimeMax)
                            && (with_outputs || v.causality != Causality::Output)
                    })
                    .collect()
            };
            let (s1, r) = self.get_reals(&keep(&vrs.reals));
            let (s2, i) = self.get_ints(&keep(&vrs.integers));
            let (s3, b) = self.get_bools(&keep(&vrs.booleans));
            // A forged FMU state may claim a state without the generator behind it: the
            // getters then refuse the outputs, which is part of the fingerprint.
            out.extend([s1, s2, s3].map(u64::from));
            out.extend(r.iter().map(|x| x.to_bits()));
            out.extend(i.iter().map(|&x| x as u32 as u64));
            out.extend(b.iter().map(|&x| x as u32 as u64));
        }
        (st, out)
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        // SAFETY: `c` is live and never used again.
        unsafe { f::fmi2FreeInstance(self.c) };
        let entries = self.log.entries.take();
        if !std::thread::panicking() {
            for e in &entries {
                check_entry(e, self.name.to_bytes());
            }
        }
    }
}
