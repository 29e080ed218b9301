//! The callbacks given to every instance: a logger that keeps the messages of its instance
//! (its `componentEnvironment`), and `calloc` / `free`.

use fmi_sys::fmi2::*;
use std::ffi::{c_char, c_void, CStr};
use std::sync::Mutex;

/// One message received by the logger callback.
#[derive(Clone, Debug, PartialEq)]
pub struct LogEntry {
    /// Instance name passed by the FMU.
    pub instance: String,
    /// Status.
    pub status: fmi2Status,
    /// Category.
    pub category: String,
    /// The message: the format with its first conversion filled in when that is `%s`,
    /// otherwise the format as given.
    pub message: String,
    /// Whether the FMU used exactly the `"%s"` format.
    pub format_ok: bool,
}

/// The messages of one instance.
pub(crate) struct Capture {
    entries: Mutex<Vec<LogEntry>>,
    /// Messages of a lower status are dropped.
    keep_from: fmi2Status,
    /// Called with every kept message as it arrives.
    echo: Option<fn(&LogEntry)>,
}

impl Capture {
    pub(crate) fn new(keep_from: fmi2Status, echo: Option<fn(&LogEntry)>) -> Capture {
        Capture {
            entries: Mutex::new(Vec::new()),
            keep_from,
            echo,
        }
    }

    pub(crate) fn entries(&self) -> std::sync::MutexGuard<'_, Vec<LogEntry>> {
        // A panicking echo must not make the log unreadable.
        self.entries.lock().unwrap_or_else(|e| e.into_inner())
    }
}

fn c_text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: non-null, NUL-terminated by the FMI contract.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// The `fmi2CallbackLogger`. The FMI logger is variadic (printf-like); stable Rust cannot
/// define a variadic function, so this one takes the five fixed parameters and the first
/// variadic one: on the x86-64 System V and AArch64 Linux calling conventions a variadic
/// pointer is passed exactly like a sixth fixed one, so the usual call
/// `logger(env, instance, status, category, "%s", text)` is read correctly. `arg0` is only
/// read when the first conversion of the message is `%s`; other conversions are shown
/// unformatted. (fmi-sys's formatting trampoline is not used: it dereferences a NULL
/// category, which pythonfmu passes with its fatal errors.)
unsafe extern "C" fn capture_logger(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
    arg0: *const c_char,
) {
    // SAFETY: `env` is the `Capture` of the instance (see `Instance::instantiate`), which
    // outlives it; a foreign environment pointer is never passed by a conforming FMU.
    let Some(capture) = (unsafe { env.cast::<Capture>().as_ref() }) else {
        return;
    };
    if status < capture.keep_from {
        return;
    }
    let format = c_text(message);
    let first_conversion = format
        .match_indices('%')
        .map(|(i, _)| &format[i..])
        .find(|r| !r.starts_with("%%"));
    let text = match first_conversion {
        Some(r) if r.starts_with("%s") => format.replacen("%s", &c_text(arg0), 1),
        _ => format.clone(),
    };
    let entry = LogEntry {
        instance: c_text(instance),
        status,
        category: c_text(category),
        message: text,
        format_ok: format == "%s",
    };
    if let Some(echo) = capture.echo {
        echo(&entry);
    }
    capture.entries().push(entry);
}

type FixedLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);
type VariadicLogger =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

unsafe extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

unsafe extern "C" fn fmu_calloc(n: usize, size: usize) -> *mut c_void {
    // SAFETY: libc's calloc.
    unsafe { calloc(n, size) }
}

unsafe extern "C" fn fmu_free(p: *mut c_void) {
    // SAFETY: `p` came from `fmu_calloc` (the FMI contract).
    unsafe { free(p) }
}

/// The callback table of an instance whose messages go to `capture`.
pub(crate) fn callbacks(capture: &Capture) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        // SAFETY: see `capture_logger`: ABI-compatible with the variadic type for what it reads.
        logger: Some(unsafe { std::mem::transmute::<FixedLogger, VariadicLogger>(capture_logger) }),
        allocateMemory: Some(fmu_calloc),
        freeMemory: Some(fmu_free),
        stepFinished: None,
        componentEnvironment: (capture as *const Capture).cast_mut().cast::<c_void>(),
    }
}

/// `"; FMU log: a | b"` for the messages of status Discard or worse, or
/// `" (the FMU logged no message)"`: the tail of an error message.
pub fn error_suffix(entries: &[LogEntry]) -> String {
    let texts: Vec<&str> = entries
        .iter()
        .filter(|x| x.status >= fmi2Status_fmi2Discard)
        .map(|x| x.message.as_str())
        .collect();
    if texts.is_empty() {
        " (the FMU logged no message)".to_string()
    } else {
        format!("; FMU log: {}", texts.join(" | "))
    }
}
