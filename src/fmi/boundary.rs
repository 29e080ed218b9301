//! The panic boundary of the exported functions: [`guarded`] (behind `fmi_boundary!`) checks
//! the instance pointer and the call sequence, runs the call inside `catch_unwind`, and
//! turns a panic into a logged error; [`CallGuard`] and the quiet panic hook keep panics
//! inside FMI calls off stderr.

use super::instance::Instance;
use super::logger::Status;
use super::state::Call;
use fmi_sys::fmi2::fmi2Component;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Run `f` on the instance behind `c` inside a panic boundary (see `fmi_boundary!`), after
/// the call-sequence check of `call` ([`Instance::enter`]): `f` runs only where `call` is
/// legal.
///
/// # Safety
/// `c` must be NULL or a pointer returned by `fmi2Instantiate` and not yet freed.
pub unsafe fn guarded(c: fmi2Component, call: Call, f: impl FnOnce(&mut Instance) -> Status) -> Status {
    let _guard = CallGuard::new();
    // SAFETY: per the contract, `c` is NULL or a live `Instance` created by `fmi2Instantiate`.
    let Some(inst) = (unsafe { (c as *mut Instance).as_mut() }) else {
        return Status::Error;
    };
    if !inst.is_valid() {
        return Status::Error;
    }
    match catch_unwind(AssertUnwindSafe(|| match inst.enter(call) {
        Ok(()) => f(&mut *inst),
        Err(s) => s,
    })) {
        Ok(s) => s,
        Err(payload) => {
            let _ = catch_unwind(AssertUnwindSafe(|| inst.on_panic(call, &*payload)));
            Status::Error
        }
    }
}

std::thread_local! {
    static IN_FMI_CALL: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
}

/// Marks the current thread as inside an FMI call while alive (panics there stay quiet).
pub struct CallGuard(());

impl CallGuard {
    /// Enter an FMI call.
    pub fn new() -> CallGuard {
        IN_FMI_CALL.with(|c| c.set(c.get() + 1));
        CallGuard(())
    }
}

impl Default for CallGuard {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for CallGuard {
    fn drop(&mut self) {
        IN_FMI_CALL.with(|c| c.set(c.get().saturating_sub(1)));
    }
}

/// Keep panics inside FMI calls off stderr (they are logged through the master's logger
/// instead); panics elsewhere go to the previous hook.
pub fn install_quiet_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if IN_FMI_CALL.with(|c| c.get()) == 0 {
                previous(info);
            }
        }));
    });
}
