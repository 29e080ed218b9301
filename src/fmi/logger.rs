//! Logging through the master's `fmi2CallbackLogger` only (format `"%s"`, the message as the
//! one variadic argument). Nothing is ever printed to stdout/stderr.
//!
//! Log categories (declared in `modelDescription.xml`, switched by `fmi2SetDebugLogging`):
//! `logStatusError` (errors: always passed to the logger, whatever the switches say, so a
//! master never misses why a call failed), `logStatusWarning`, `logEvents` (initialization,
//! phase changes, replanning, resets) and `logAll` (everything, including a trace of every
//! FMI call). `fmi2Instantiate(loggingOn = true)` enables all
//! categories, `false` none.

use fmi_sys::fmi2;
use std::ffi::{c_char, CStr, CString};

/// Status of an FMI call; ordered by severity (`max` combines).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    /// All well.
    Ok,
    /// Something is questionable; results are usable.
    Warning,
    /// The step was not (completely) done.
    Discard,
    /// The call failed.
    Error,
    /// The instance is unusable.
    Fatal,
}

impl Status {
    /// The C value.
    pub const fn raw(self) -> fmi2::fmi2Status {
        match self {
            Status::Ok => fmi2::fmi2Status_fmi2OK,
            Status::Warning => fmi2::fmi2Status_fmi2Warning,
            Status::Discard => fmi2::fmi2Status_fmi2Discard,
            Status::Error => fmi2::fmi2Status_fmi2Error,
            Status::Fatal => fmi2::fmi2Status_fmi2Fatal,
        }
    }
}

/// Longest message passed to the master's logger \[bytes\].
pub const MAX_MESSAGE: usize = 4096;
pub use crate::generator::{echo, MAX_ECHO};

/// The longest prefix of `s` of at most `n` bytes that ends on a character boundary.
fn prefix(s: &str, n: usize) -> &str {
    let mut end = n.min(s.len());
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    &s[..end]
}

/// A log category.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Category {
    /// Errors.
    StatusError,
    /// Warnings.
    StatusWarning,
    /// Events: initialization, phase changes, replanning, resets.
    Events,
    /// Everything (call trace).
    All,
}

impl Category {
    /// All categories, in declaration order.
    pub const ALL: [Category; 4] = [
        Category::StatusError,
        Category::StatusWarning,
        Category::Events,
        Category::All,
    ];

    /// The category name.
    pub const fn name(self) -> &'static str {
        match self {
            Category::StatusError => "logStatusError",
            Category::StatusWarning => "logStatusWarning",
            Category::Events => "logEvents",
            Category::All => "logAll",
        }
    }

    /// Description for the modelDescription.
    pub const fn description(self) -> &'static str {
        match self {
            Category::StatusError => "Errors (always passed to the logger).",
            Category::StatusWarning => "Warnings.",
            Category::Events => "Initialization, phase changes, replanning, resets.",
            Category::All => "Everything, including a trace of every FMI call.",
        }
    }

    const fn c_name(self) -> &'static CStr {
        match self {
            Category::StatusError => c"logStatusError",
            Category::StatusWarning => c"logStatusWarning",
            Category::Events => c"logEvents",
            Category::All => c"logAll",
        }
    }

    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// The master's logger plus the category switches of one instance.
pub struct Logger {
    callback: fmi2::fmi2CallbackLogger,
    env: fmi2::fmi2ComponentEnvironment,
    name: CString,
    enabled: u8,
}

// SAFETY: the callback and environment pointer belong to the master, which by the FMI
// standard calls an instance from one thread at a time; the logger is only used from
// inside such calls.
unsafe impl Send for Logger {}

impl std::fmt::Debug for Logger {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Logger")
            .field("name", &self.name)
            .field("enabled", &self.enabled)
            .finish()
    }
}

fn to_cstring(s: &str) -> CString {
    // Interior NULs cannot pass through C; replace them.
    CString::new(s.replace('\0', "\u{FFFD}")).unwrap_or_default()
}

impl Logger {
    /// A logger calling `callback` (may be `None`: then nothing is logged).
    pub fn new(
        callback: fmi2::fmi2CallbackLogger,
        env: fmi2::fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Logger {
        Logger {
            callback,
            env,
            name: to_cstring(instance_name),
            enabled: if logging_on { 0xff } else { 0 },
        }
    }

    /// A logger that discards everything.
    pub fn silent() -> Logger {
        Logger::new(None, std::ptr::null_mut(), "", false)
    }

    /// Whether messages of `category` reach the master (errors always do).
    pub fn enabled(&self, category: Category) -> bool {
        category == Category::StatusError || self.enabled & (category.bit() | Category::All.bit()) != 0
    }

    /// `fmi2SetDebugLogging`: `on = false` switches every category off; `on = true` with no
    /// categories switches all on, else only the listed ones. Unknown names are refused and
    /// nothing changes.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&CStr]) -> Result<(), String> {
        let mut bits = 0u8;
        for c in categories {
            match Category::ALL.iter().find(|k| k.c_name() == *c) {
                Some(k) => bits |= k.bit(),
                None => {
                    return Err(format!(
                        "fmi2SetDebugLogging: unknown log category `{}` (known: logStatusError, logStatusWarning, logEvents, logAll)",
                        c.to_string_lossy()
                    ))
                }
            }
        }
        self.enabled = match (on, categories.is_empty()) {
            (false, _) => 0,
            (true, true) => 0xff,
            (true, false) => bits,
        };
        Ok(())
    }

    /// Send `message` with `status` under `category` if that category is enabled (at most
    /// [`MAX_MESSAGE`] bytes: a longer one is cut, saying how long it was).
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.enabled(category) {
            return;
        }
        let cut;
        let message = if message.len() > MAX_MESSAGE {
            cut = format!("{}… ({} bytes)", prefix(message, MAX_MESSAGE), message.len());
            cut.as_str()
        } else {
            message
        };
        if let Some(cb) = self.callback {
            let msg = to_cstring(message);
            let fmt: *const c_char = c"%s".as_ptr();
            // SAFETY: the master gave this callback for this purpose; all strings are valid
            // NUL-terminated C strings that outlive the call; "%s" consumes the one vararg.
            unsafe {
                cb(
                    self.env,
                    self.name.as_ptr(),
                    status.raw(),
                    category.c_name().as_ptr(),
                    fmt,
                    msg.as_ptr(),
                )
            };
        }
    }

    /// Log an error (always delivered).
    pub fn error(&self, message: &str) {
        self.log(Status::Error, Category::StatusError, message);
    }

    /// Log a warning.
    pub fn warning(&self, message: &str) {
        self.log(Status::Warning, Category::StatusWarning, message);
    }

    /// Log a warning built only when the category is enabled (no work, no allocation
    /// otherwise: warnings may come from a control cycle).
    pub fn warning_with(&self, message: impl FnOnce() -> String) {
        if self.enabled(Category::StatusWarning) {
            self.log(Status::Warning, Category::StatusWarning, &message());
        }
    }

    /// Log an event; `message` is only built when the category is enabled.
    pub fn event(&self, message: impl FnOnce() -> String) {
        if self.enabled(Category::Events) {
            self.log(Status::Ok, Category::Events, &message());
        }
    }

    /// Log a call trace line; only built when `logAll` is enabled.
    pub fn trace(&self, message: impl FnOnce() -> String) {
        if self.enabled(Category::All) {
            self.log(Status::Ok, Category::All, &message());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn debug_logging_switches() {
        let mut l = Logger::silent();
        assert!(l.enabled(Category::StatusError));
        assert!(!l.enabled(Category::Events));
        l.set_debug_logging(true, &[]).unwrap();
        assert!(l.enabled(Category::Events) && l.enabled(Category::StatusWarning));
        l.set_debug_logging(true, &[c"logEvents"]).unwrap();
        assert!(l.enabled(Category::Events) && !l.enabled(Category::StatusWarning));
        let e = l.set_debug_logging(true, &[c"logNope"]).unwrap_err();
        assert!(e.contains("logNope"));
        assert!(l.enabled(Category::Events), "refused call changes nothing");
        l.set_debug_logging(true, &[c"logAll"]).unwrap();
        assert!(l.enabled(Category::StatusWarning));
        l.set_debug_logging(false, &[]).unwrap();
        assert!(!l.enabled(Category::All) && l.enabled(Category::StatusError));
    }

    #[test]
    fn severity_orders() {
        assert!(Status::Ok < Status::Warning && Status::Warning < Status::Discard);
        assert!(Status::Discard < Status::Error && Status::Error < Status::Fatal);
        assert_eq!(Status::Warning.max(Status::Ok), Status::Warning);
    }
}
