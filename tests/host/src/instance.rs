//! One FMI 2.0 Co-Simulation instance of an [`Fmu`], driven through the C API.
//!
//! Calls return the FMU's `fmi2Status` unchanged (tests assert on them); [`Instance::check`]
//! turns one into an error naming the instance, the call and the FMU's own log.

use crate::fmu::Fmu;
use crate::logger::{self, Capture, LogEntry};
use fmi_sys::fmi2::*;
use std::cell::Cell;
use std::ffi::{CStr, CString};

/// Status names, indexed by `fmi2Status`.
const STATUS: [&str; 6] = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"];

/// The name of a status (`"an illegal status"` outside FMI 2.0's six).
pub fn status_name(status: fmi2Status) -> &'static str {
    STATUS
        .get(status as usize)
        .copied()
        .unwrap_or("an illegal status")
}

/// How to instantiate.
#[derive(Clone, Debug)]
pub struct Options {
    /// The GUID passed (the FMU's own by [`Options::new`]).
    pub guid: String,
    /// The resources URI passed (`None`: a NULL pointer).
    pub resources_uri: Option<String>,
    /// `fmi2CoSimulation` by default.
    pub fmu_type: fmi2Type,
    /// `loggingOn`.
    pub logging_on: bool,
    /// Log messages of a lower status are not kept (`fmi2OK`: all).
    pub keep_from: fmi2Status,
    /// Called with every kept log message as it arrives.
    pub echo: Option<fn(&LogEntry)>,
    /// Call `fmi2Terminate` before `fmi2FreeInstance` when the instance is dropped.
    pub terminate_on_drop: bool,
}

impl Options {
    /// Co-Simulation with the FMU's GUID and resources, logging off, every message kept,
    /// freed without terminate on drop.
    pub fn new(fmu: &Fmu) -> Options {
        Options {
            guid: fmu.md.guid.clone(),
            resources_uri: Some(fmu.resources_uri()),
            fmu_type: fmi2Type_fmi2CoSimulation,
            logging_on: false,
            keep_from: fmi2Status_fmi2OK,
            echo: None,
            terminate_on_drop: false,
        }
    }
}

/// An instance; freed (after `fmi2Terminate` if so configured) when dropped, unless it
/// returned fmi2Fatal (FMI 2.0 then allows no further call, not even fmi2FreeInstance).
pub struct Instance<'a> {
    /// The FMU.
    pub fmu: &'a Fmu,
    /// The instance handle.
    pub c: fmi2Component,
    /// The instance name.
    pub name: String,
    /// Communication time kept by the master ([`Instance::setup_experiment`],
    /// [`Instance::step`]).
    pub time: f64,
    fatal: Cell<bool>,
    terminate_on_drop: bool,
    // Boxed: the FMU keeps pointers to both for the instance's life.
    capture: Box<Capture>,
    callbacks: Box<fmi2CallbackFunctions>,
}

fn c_string(s: &str) -> CString {
    CString::new(s).unwrap_or_else(|_| panic!("{s:?} contains NUL"))
}

impl<'a> Instance<'a> {
    /// `fmi2Instantiate`; `Err` carries what was logged.
    pub fn instantiate(fmu: &'a Fmu, name: &str, o: &Options) -> Result<Instance<'a>, Vec<LogEntry>> {
        let capture = Box::new(Capture::new(o.keep_from, o.echo));
        let callbacks = Box::new(logger::callbacks(&capture));
        let (n, g) = (c_string(name), c_string(&o.guid));
        let r = o.resources_uri.as_deref().map(c_string);
        // SAFETY: valid C strings and callbacks that outlive the instance.
        let c = unsafe {
            fmu.api.fmi2Instantiate(
                n.as_ptr(),
                o.fmu_type,
                g.as_ptr(),
                r.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
                &*callbacks,
                0,
                fmi2Boolean::from(o.logging_on),
            )
        };
        if c.is_null() {
            let logs = capture.entries().clone();
            return Err(logs);
        }
        Ok(Instance {
            fmu,
            c,
            name: name.to_string(),
            time: 0.0,
            fatal: Cell::new(false),
            terminate_on_drop: o.terminate_on_drop,
            capture,
            callbacks,
        })
    }

    fn note(&self, status: fmi2Status) -> fmi2Status {
        if status == fmi2Status_fmi2Fatal {
            self.fatal.set(true);
        }
        status
    }

    fn api(&self) -> &Fmi2Binding {
        &self.fmu.api
    }

    // ---- log ------------------------------------------------------------------------

    /// Everything logged (and kept) so far.
    pub fn logs(&self) -> Vec<LogEntry> {
        self.capture.entries().clone()
    }

    /// Forget the logged messages.
    pub fn clear_logs(&self) {
        self.capture.entries().clear();
    }

    /// The messages of status Discard or worse; clears the log.
    pub fn take_errors(&self) -> Vec<LogEntry> {
        let mut e = self.capture.entries();
        let errors = e
            .iter()
            .filter(|x| x.status >= fmi2Status_fmi2Discard)
            .cloned()
            .collect();
        e.clear();
        errors
    }

    /// `Ok` for OK and Warning; otherwise an error
    /// `"<instance>: <what> returned <Status>; FMU log: …"` (clears the log).
    pub fn check(&self, what: &str, status: fmi2Status) -> Result<(), String> {
        if status <= fmi2Status_fmi2Warning {
            return Ok(());
        }
        Err(format!(
            "{}: {what} returned {}{}",
            self.name,
            status_name(status),
            logger::error_suffix(&self.take_errors())
        ))
    }

    // ---- life cycle -----------------------------------------------------------------

    /// `fmi2SetupExperiment(start, stop)` without tolerance; sets [`Instance::time`].
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> fmi2Status {
        self.time = start;
        let (defined, stop) = (fmi2Boolean::from(stop.is_some()), stop.unwrap_or(0.0));
        // SAFETY: a live instance (all calls below likewise).
        self.note(unsafe {
            self.api()
                .fmi2SetupExperiment(self.c, 0, 0.0, start, defined, stop)
        })
    }

    /// `fmi2SetupExperiment(start)` with a tolerance and no stop time; sets [`Instance::time`].
    pub fn setup_experiment_with_tolerance(&mut self, tolerance: f64, start: f64) -> fmi2Status {
        self.time = start;
        self.note(unsafe {
            self.api()
                .fmi2SetupExperiment(self.c, 1, tolerance, start, 0, 0.0)
        })
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_init(&self) -> fmi2Status {
        self.note(unsafe { self.api().fmi2EnterInitializationMode(self.c) })
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_init(&self) -> fmi2Status {
        self.note(unsafe { self.api().fmi2ExitInitializationMode(self.c) })
    }

    /// `fmi2DoStep(t, h)` with noSetFMUStatePriorToCurrentPoint (does not touch `time`).
    pub fn do_step_at(&self, t: f64, h: f64) -> fmi2Status {
        self.note(unsafe { self.api().fmi2DoStep(self.c, t, h, 1) })
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`: the FMU's own time (`None` unless OK).
    pub fn last_successful_time(&self) -> Option<f64> {
        let mut t = f64::NAN;
        // SAFETY: live instance, valid out-pointer.
        let s = self.note(unsafe {
            self.api()
                .fmi2GetRealStatus(self.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
        });
        (s == fmi2Status_fmi2OK).then_some(t)
    }

    /// `fmi2DoStep(time, h)`; advances [`Instance::time`] on OK.
    pub fn step(&mut self, h: f64) -> fmi2Status {
        let s = self.do_step_at(self.time, h);
        if s == fmi2Status_fmi2OK {
            self.time += h;
        }
        s
    }

    /// `fmi2Terminate`.
    pub fn terminate(&self) -> fmi2Status {
        self.note(unsafe { self.api().fmi2Terminate(self.c) })
    }

    /// `fmi2Reset`.
    pub fn reset(&self) -> fmi2Status {
        self.note(unsafe { self.api().fmi2Reset(self.c) })
    }

    // ---- get / set by value reference -------------------------------------------------

    /// `fmi2GetReal` into `out` (`out.len() == vrs.len()`).
    pub fn get_real_into(&self, vrs: &[u32], out: &mut [f64]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        self.note(unsafe {
            self.api()
                .fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })
    }

    /// `fmi2GetInteger` into `out`.
    pub fn get_integer_into(&self, vrs: &[u32], out: &mut [i32]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        self.note(unsafe {
            self.api()
                .fmi2GetInteger(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })
    }

    /// `fmi2GetBoolean` into `out` (fmi2Boolean values).
    pub fn get_boolean_into(&self, vrs: &[u32], out: &mut [i32]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        self.note(unsafe {
            self.api()
                .fmi2GetBoolean(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })
    }

    /// `fmi2GetReal`.
    pub fn get_reals(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![0.0; vrs.len()];
        (self.get_real_into(vrs, &mut v), v)
    }

    /// `fmi2GetInteger`.
    pub fn get_ints(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut v = vec![0; vrs.len()];
        (self.get_integer_into(vrs, &mut v), v)
    }

    /// `fmi2GetBoolean` (fmi2Boolean values).
    pub fn get_bools(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut v = vec![0; vrs.len()];
        (self.get_boolean_into(vrs, &mut v), v)
    }

    /// `fmi2GetString` of one variable (copied before the next call can invalidate it).
    pub fn get_string(&self, vr: u32) -> (fmi2Status, String) {
        let mut p: fmi2String = std::ptr::null();
        let s = self.note(unsafe { self.api().fmi2GetString(self.c, &vr, 1, &mut p) });
        let text = if p.is_null() {
            String::new()
        } else {
            // SAFETY: a NUL-terminated string owned by the FMU until its next call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        };
        (s, text)
    }

    /// `fmi2SetReal`.
    pub fn set_reals(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        self.note(unsafe {
            self.api()
                .fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2SetInteger`.
    pub fn set_ints(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        self.note(unsafe {
            self.api()
                .fmi2SetInteger(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2SetBoolean` (fmi2Boolean values).
    pub fn set_bools(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        self.note(unsafe {
            self.api()
                .fmi2SetBoolean(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2SetString` of one variable (`value` without NUL).
    pub fn set_string_vr(&self, vr: u32, value: &str) -> fmi2Status {
        let v = c_string(value);
        let p = v.as_ptr();
        self.note(unsafe { self.api().fmi2SetString(self.c, &vr, 1, &p) })
    }

    // ---- get / set by name (panics when the FMU has no such variable) -----------------

    /// One Real by name.
    pub fn get_real(&self, name: &str) -> (fmi2Status, f64) {
        let (s, v) = self.get_reals(&[self.fmu.vr(name)]);
        (s, v[0])
    }

    /// One Integer by name.
    pub fn get_int(&self, name: &str) -> (fmi2Status, i32) {
        let (s, v) = self.get_ints(&[self.fmu.vr(name)]);
        (s, v[0])
    }

    /// One Boolean by name.
    pub fn get_bool(&self, name: &str) -> (fmi2Status, bool) {
        let (s, v) = self.get_bools(&[self.fmu.vr(name)]);
        (s, v[0] != 0)
    }

    /// One String by name.
    pub fn get_str(&self, name: &str) -> (fmi2Status, String) {
        self.get_string(self.fmu.vr(name))
    }

    /// One Real by name.
    pub fn set_real(&self, name: &str, value: f64) -> fmi2Status {
        self.set_reals(&[self.fmu.vr(name)], &[value])
    }

    /// One Integer by name.
    pub fn set_int(&self, name: &str, value: i32) -> fmi2Status {
        self.set_ints(&[self.fmu.vr(name)], &[value])
    }

    /// One Boolean by name.
    pub fn set_bool(&self, name: &str, value: bool) -> fmi2Status {
        self.set_bools(&[self.fmu.vr(name)], &[fmi2Boolean::from(value)])
    }

    /// One String by name.
    pub fn set_string(&self, name: &str, value: &str) -> fmi2Status {
        self.set_string_vr(self.fmu.vr(name), value)
    }

    // ---- FMU state ------------------------------------------------------------------
    // The state handles are the FMU's opaque pointers, passed through as they are (tests
    // pass NULL and damaged handles on purpose): the FMU, not this host, checks them.

    /// `fmi2GetFMUstate` into `slot` (NULL: a new state).
    pub fn get_state(&self, slot: &mut fmi2FMUstate) -> fmi2Status {
        self.note(unsafe { self.api().fmi2GetFMUstate(self.c, slot) })
    }

    /// `fmi2SetFMUstate`.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_state(&self, state: fmi2FMUstate) -> fmi2Status {
        self.note(unsafe { self.api().fmi2SetFMUstate(self.c, state) })
    }

    /// `fmi2FreeFMUstate` (sets `slot` to NULL).
    pub fn free_state(&self, slot: &mut fmi2FMUstate) -> fmi2Status {
        self.note(unsafe { self.api().fmi2FreeFMUstate(self.c, slot) })
    }

    /// `fmi2SerializedFMUstateSize` then `fmi2SerializeFMUstate`; `Err` is the first
    /// status that was not OK.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize_state(&self, state: fmi2FMUstate) -> Result<Vec<u8>, fmi2Status> {
        let mut n = 0usize;
        let s = self.note(unsafe { self.api().fmi2SerializedFMUstateSize(self.c, state, &mut n) });
        if s != fmi2Status_fmi2OK {
            return Err(s);
        }
        let mut buf = vec![0u8; n];
        let s = self.note(unsafe {
            self.api()
                .fmi2SerializeFMUstate(self.c, state, buf.as_mut_ptr().cast(), n)
        });
        if s != fmi2Status_fmi2OK {
            return Err(s);
        }
        Ok(buf)
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let s = self.note(unsafe {
            self.api()
                .fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), &mut st)
        });
        (s, st)
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        if self.fatal.get() {
            return;
        }
        // SAFETY: a live instance; terminate may fail in an error state, which is fine.
        unsafe {
            if self.terminate_on_drop {
                self.fmu.api.fmi2Terminate(self.c);
            }
            self.fmu.api.fmi2FreeInstance(self.c);
        }
        let _ = &self.callbacks;
    }
}
