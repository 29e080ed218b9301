//! A minimal FMI 2.0 Co-Simulation master for tests and benchmarks: builds (or finds) the
//! `.fmu`, unzips it, loads the shared library with `libloading` (through `fmi-sys`'s
//! `Fmi2Binding`) and drives instances through the C API.
//!
//! Reuse from a bench: `#[path = "../tests/fmu_support/mod.rs"] mod fmu_support;` then
//! `let fmu = fmu_support::Fmu::get(); let mut s = fmu_support::Slave::new(fmu, "b", false);`
//! `s.init(0.0); s.do_step(t, h);`.
//!
//! The FMU comes from `$MULTICONTACT_FMU` when set (used as is); otherwise
//! `cargo run --release -p fmu-build -- --out <target>/fmu/MultiContactCoM.fmu` is run once
//! per process (a no-op when nothing changed) so the tests never see a stale binary.

#![allow(dead_code)]

use fmi_sys::fmi2::*;
use multicontact_com::fmi::variables::{Binding, Causality, Table, VarType, Variable};
use multicontact_com::generator::Output;
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// Status values as plain numbers.
pub const OK: fmi2Status = fmi2Status_fmi2OK;
/// `fmi2Error`.
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// An unpacked, loaded FMU.
pub struct Fmu {
    /// Where it was unzipped.
    pub dir: PathBuf,
    /// The loaded binary.
    pub api: Fmi2Binding,
    /// GUID from its modelDescription.xml.
    pub guid: String,
    /// `file:` URI of its resources directory.
    pub resources_uri: String,
}

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => {
            let d = PathBuf::from(d);
            if d.is_relative() {
                workspace().join(d)
            } else {
                d
            }
        }
        _ => workspace().join("target"),
    }
}

/// Path of the `.fmu` to test (built when `$MULTICONTACT_FMU` is not set).
pub fn fmu_path() -> PathBuf {
    if let Some(p) = std::env::var_os("MULTICONTACT_FMU") {
        return PathBuf::from(p);
    }
    let out = target_dir().join("fmu").join("MultiContactCoM.fmu");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let st = std::process::Command::new(cargo)
        .args(["run", "-q", "--release", "-p", "fmu-build", "--", "--out"])
        .arg(&out)
        .current_dir(workspace())
        .stdout(std::process::Stdio::null())
        .status()
        .expect("run cargo to build the FMU");
    assert!(st.success(), "building the FMU with fmu-build failed: {st}");
    out
}

/// Unzip `fmu` into `dir`.
pub fn unzip(fmu: &Path, dir: &Path) {
    let f = std::fs::File::open(fmu).unwrap_or_else(|e| panic!("open {}: {e}", fmu.display()));
    let mut z = zip::ZipArchive::new(f).expect("FMU is a zip archive");
    z.extract(dir).expect("unzip the FMU");
}

/// The `guid` attribute of a modelDescription.xml.
pub fn guid_of(xml: &str) -> String {
    let i = xml.find("guid=\"").expect("guid attribute") + 6;
    let j = xml[i..].find('"').expect("end of guid") + i;
    xml[i..j].to_string()
}

impl Fmu {
    /// The FMU under test, built, unzipped and loaded once per process.
    pub fn get() -> &'static Fmu {
        static FMU: OnceLock<Fmu> = OnceLock::new();
        FMU.get_or_init(|| {
            let path = fmu_path();
            let dir = std::env::temp_dir().join(format!("mccom-fmu-test-{}", std::process::id()));
            let _ = std::fs::remove_dir_all(&dir);
            std::fs::create_dir_all(&dir).expect("temp dir");
            unzip(&path, &dir);
            let so = dir.join("binaries/linux64/MultiContactCoM.so");
            // SAFETY: loading our own FMU binary; its initializers have no preconditions.
            let lib = unsafe { libloading::Library::new(&so) }
                .unwrap_or_else(|e| panic!("load {}: {e}", so.display()));
            // SAFETY: the symbols have the FMI 2.0 signatures (checked at compile time in the FMU).
            let api = unsafe { Fmi2Binding::from_library(lib) }.expect("bind FMI functions");
            let model_description = std::fs::read_to_string(dir.join("modelDescription.xml"))
                .expect("modelDescription.xml in the FMU");
            let guid = guid_of(&model_description);
            let resources_uri = format!("file://{}", dir.join("resources").display());
            Fmu {
                dir,
                api,
                guid,
                resources_uri,
            }
        })
    }
}

/// One message received by the logger callback.
#[derive(Clone, Debug, PartialEq)]
pub struct LogEntry {
    /// Instance name passed by the FMU.
    pub instance: String,
    /// Status.
    pub status: fmi2Status,
    /// Category.
    pub category: String,
    /// Message.
    pub message: String,
    /// Whether the FMU used the `"%s"` format (required).
    pub format_ok: bool,
}

/// Messages of one instance (its `componentEnvironment`).
#[derive(Default)]
pub struct Capture {
    entries: Mutex<Vec<LogEntry>>,
}

/// The logger callback. It is declared with the `"%s"` argument as a sixth fixed parameter
/// and called through the variadic `fmi2CallbackLogger` type: on x86-64 System V a variadic
/// call passes its first variadic pointer exactly like a sixth fixed one (register r9).
/// The format is checked before the argument is read.
unsafe extern "C" fn capture_logger(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
) {
    let s = |p: *const c_char| {
        if p.is_null() {
            String::from("<NULL>")
        } else {
            CStr::from_ptr(p).to_string_lossy().into_owned()
        }
    };
    let fmt = s(format);
    let format_ok = fmt == "%s";
    let message = if format_ok { s(arg) } else { fmt };
    let entry = LogEntry {
        instance: s(instance),
        status,
        category: s(category),
        message,
        format_ok,
    };
    if let Some(cap) = env.cast::<Capture>().as_ref() {
        cap.entries.lock().unwrap().push(entry);
    }
}

/// The capture logger as an `fmi2CallbackLogger`.
pub fn logger() -> fmi2CallbackLogger {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        *const c_char,
    );
    type Variadic =
        unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    // SAFETY: see `capture_logger` (same calling convention for this call on x86-64 SysV).
    Some(unsafe { std::mem::transmute::<Fixed, Variadic>(capture_logger) })
}

/// An FMU instance driven through the C API.
pub struct Slave {
    /// The FMU.
    pub fmu: &'static Fmu,
    /// The instance handle.
    pub c: fmi2Component,
    capture: Box<Capture>,
    callbacks: Box<fmi2CallbackFunctions>,
    /// Communication time kept by the master.
    pub time: f64,
}

/// Value reference of the variable named `name`.
pub fn vr(name: &str) -> u32 {
    Table::get()
        .by_name(name)
        .unwrap_or_else(|| panic!("no variable `{name}`"))
        .vr
}

fn c(s: &str) -> CString {
    CString::new(s).unwrap()
}

impl Slave {
    /// Instantiate with the FMU's own GUID and resources.
    pub fn new(fmu: &'static Fmu, name: &str, logging_on: bool) -> Slave {
        Slave::try_new(
            fmu,
            name,
            &fmu.guid,
            Some(&fmu.resources_uri),
            fmi2Type_fmi2CoSimulation,
            logging_on,
        )
        .unwrap_or_else(|(_, logs)| panic!("fmi2Instantiate failed: {logs:?}"))
    }

    /// Instantiate with explicit arguments; `Err` carries what was logged.
    pub fn try_new(
        fmu: &'static Fmu,
        name: &str,
        guid: &str,
        resources: Option<&str>,
        fmu_type: fmi2Type,
        logging_on: bool,
    ) -> Result<Slave, (fmi2Component, Vec<LogEntry>)> {
        let capture = Box::new(Capture::default());
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: logger(),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: (&*capture as *const Capture).cast_mut().cast::<c_void>(),
        });
        let (n, g) = (c(name), c(guid));
        let r = resources.map(c);
        // SAFETY: valid C strings and callbacks that outlive the instance.
        let comp = unsafe {
            fmu.api.fmi2Instantiate(
                n.as_ptr(),
                fmu_type,
                g.as_ptr(),
                r.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
                &*callbacks,
                0,
                i32::from(logging_on),
            )
        };
        if comp.is_null() {
            let logs = capture.entries.lock().unwrap().clone();
            return Err((comp, logs));
        }
        Ok(Slave {
            fmu,
            c: comp,
            capture,
            callbacks,
            time: 0.0,
        })
    }

    /// Everything logged so far.
    pub fn logs(&self) -> Vec<LogEntry> {
        self.capture.entries.lock().unwrap().clone()
    }

    /// Forget the logged messages.
    pub fn clear_logs(&self) {
        self.capture.entries.lock().unwrap().clear();
    }

    /// The last error message logged (and clears the log).
    pub fn take_error(&self) -> Option<String> {
        let mut e = self.capture.entries.lock().unwrap();
        let m = e
            .iter()
            .rev()
            .find(|x| x.status >= fmi2Status_fmi2Discard)
            .map(|x| x.message.clone());
        e.clear();
        m
    }

    fn api(&self) -> &Fmi2Binding {
        &self.fmu.api
    }

    /// `fmi2SetupExperiment(start)` without tolerance and stop time.
    pub fn setup(&mut self, start: f64) -> fmi2Status {
        self.time = start;
        unsafe { self.api().fmi2SetupExperiment(self.c, 0, 0.0, start, 0, 0.0) }
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_init(&mut self) -> fmi2Status {
        unsafe { self.api().fmi2EnterInitializationMode(self.c) }
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_init(&mut self) -> fmi2Status {
        unsafe { self.api().fmi2ExitInitializationMode(self.c) }
    }

    /// Setup, enter and exit initialization; panics unless all OK.
    pub fn init(&mut self, start: f64) {
        assert_eq!(self.setup(start), OK, "{:?}", self.logs());
        assert_eq!(self.enter_init(), OK, "{:?}", self.logs());
        assert_eq!(self.exit_init(), OK, "{:?}", self.logs());
    }

    /// `fmi2DoStep(t, h)` (does not touch `self.time`).
    pub fn do_step_at(&mut self, t: f64, h: f64) -> fmi2Status {
        unsafe { self.api().fmi2DoStep(self.c, t, h, 1) }
    }

    /// `fmi2DoStep(self.time, h)`; advances `self.time` on success.
    pub fn step(&mut self, h: f64) -> fmi2Status {
        let s = self.do_step_at(self.time, h);
        if s == OK {
            self.time += h;
        }
        s
    }

    /// `fmi2GetReal`.
    pub fn get_reals(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![0.0; vrs.len()];
        let s = unsafe {
            self.api()
                .fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        (s, v)
    }

    /// One Real by name (panics unless OK).
    pub fn real(&self, name: &str) -> f64 {
        let (s, v) = self.get_reals(&[vr(name)]);
        assert_eq!(s, OK, "get {name}: {:?}", self.logs());
        v[0]
    }

    /// `fmi2GetInteger`.
    pub fn get_ints(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut v = vec![0; vrs.len()];
        let s = unsafe {
            self.api()
                .fmi2GetInteger(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        (s, v)
    }

    /// `fmi2GetBoolean`.
    pub fn get_bools(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut v = vec![0; vrs.len()];
        let s = unsafe {
            self.api()
                .fmi2GetBoolean(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        (s, v)
    }

    /// `fmi2GetString` of one variable.
    pub fn get_string(&self, vr: u32) -> (fmi2Status, String) {
        let mut p: fmi2String = std::ptr::null();
        let s = unsafe { self.api().fmi2GetString(self.c, &vr, 1, &mut p) };
        let text = if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        };
        (s, text)
    }

    /// `fmi2SetReal`.
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe {
            self.api()
                .fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }

    /// One Real by name.
    pub fn set_real(&mut self, name: &str, value: f64) -> fmi2Status {
        self.set_reals(&[vr(name)], &[value])
    }

    /// `fmi2SetInteger` of one variable.
    pub fn set_int(&mut self, name: &str, value: i32) -> fmi2Status {
        let r = vr(name);
        unsafe { self.api().fmi2SetInteger(self.c, &r, 1, &value) }
    }

    /// `fmi2SetBoolean` of one variable.
    pub fn set_bool(&mut self, name: &str, value: bool) -> fmi2Status {
        let (r, v) = (vr(name), i32::from(value));
        unsafe { self.api().fmi2SetBoolean(self.c, &r, 1, &v) }
    }

    /// `fmi2SetString` of one variable.
    pub fn set_string(&mut self, name: &str, value: &str) -> fmi2Status {
        let (r, v) = (vr(name), c(value));
        let p = v.as_ptr();
        unsafe { self.api().fmi2SetString(self.c, &r, 1, &p) }
    }

    /// `fmi2GetFMUstate` into `slot` (NULL → new state).
    pub fn get_state(&mut self, slot: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { self.api().fmi2GetFMUstate(self.c, slot) }
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&mut self, state: fmi2FMUstate) -> fmi2Status {
        unsafe { self.api().fmi2SetFMUstate(self.c, state) }
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_state(&mut self, slot: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { self.api().fmi2FreeFMUstate(self.c, slot) }
    }

    /// Serialize a state (size query + serialize; panics unless OK).
    pub fn serialize(&mut self, state: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        assert_eq!(
            unsafe { self.api().fmi2SerializedFMUstateSize(self.c, state, &mut n) },
            OK,
            "{:?}",
            self.logs()
        );
        let mut buf = vec![0u8; n];
        let s = unsafe {
            self.api()
                .fmi2SerializeFMUstate(self.c, state, buf.as_mut_ptr().cast(), n)
        };
        assert_eq!(s, OK, "{:?}", self.logs());
        buf
    }

    /// Deserialize into a new state.
    pub fn deserialize(&mut self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let s = unsafe {
            self.api()
                .fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), &mut st)
        };
        (s, st)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> fmi2Status {
        unsafe { self.api().fmi2Terminate(self.c) }
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> fmi2Status {
        unsafe { self.api().fmi2Reset(self.c) }
    }

    /// Every output (except `computeTime`) as bits, in table order.
    pub fn snapshot(&self) -> Vec<u64> {
        let t = Table::get();
        let outs: Vec<_> = t.variables().iter().filter(|v| is_compared_output(v)).collect();
        let pick = |ty| {
            outs.iter()
                .filter(|v| v.ty == ty)
                .map(|v| v.vr)
                .collect::<Vec<_>>()
        };
        let (s1, reals) = self.get_reals(&pick(VarType::Real));
        let (s2, ints) = self.get_ints(&pick(VarType::Integer));
        let (s3, bools) = self.get_bools(&pick(VarType::Boolean));
        assert_eq!((s1, s2, s3), (OK, OK, OK), "{:?}", self.logs());
        let mut out = Vec::with_capacity(outs.len());
        out.extend(reals.iter().map(|x| x.to_bits()));
        out.extend(ints.iter().map(|&x| x as u32 as u64));
        out.extend(bools.iter().map(|&x| x as u32 as u64));
        out
    }

    /// Set the measured wrench inputs of every limb from the FMU's own reference wrench
    /// outputs (an ideal plant).
    pub fn feed_back_wrench(&mut self) {
        let (vin, vout) = wrench_vrs();
        let (s, vals) = self.get_reals(&vout);
        assert_eq!(s, OK);
        assert_eq!(self.set_reals(&vin, &vals), OK, "{:?}", self.logs());
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        if !self.c.is_null() {
            unsafe { self.fmu.api.fmi2FreeInstance(self.c) };
        }
        let _ = &self.callbacks;
    }
}

fn is_compared_output(v: &Variable) -> bool {
    v.causality == Causality::Output && v.binding != Binding::ComputeTime
}

/// (measured-wrench input VRs, reference-wrench output VRs), matching order.
pub fn wrench_vrs() -> (Vec<u32>, Vec<u32>) {
    let mut vin = Vec::new();
    let mut vout = Vec::new();
    for l in multicontact_com::generator::limb::Limb::ALL {
        for part in ["force", "moment"] {
            for ax in ["x", "y", "z"] {
                vin.push(vr(&format!("{}.measured.{part}.{ax}", l.fmi_name())));
                vout.push(vr(&format!("{}.{part}.{ax}", l.fmi_name())));
            }
        }
    }
    (vin, vout)
}

/// The same outputs as [`Slave::snapshot`], computed from a core [`Output`].
pub fn core_snapshot(o: &Output) -> Vec<u64> {
    let t = Table::get();
    let outs: Vec<_> = t.variables().iter().filter(|v| is_compared_output(v)).collect();
    // Through the rows' own accessors (the golden test pins what they read).
    let real = |v: &Variable| match v.binding {
        Binding::RealOutput(get) => get(o, v.at),
        other => panic!("not a real output: {other:?}"),
    };
    let int = |v: &Variable| match v.binding {
        Binding::IntegerOutput(get) => get(o, v.at),
        other => panic!("not an integer output: {other:?}"),
    };
    let boolean = |v: &Variable| match v.binding {
        Binding::BooleanOutput(get) => get(o, v.at),
        other => panic!("not a boolean output: {other:?}"),
    };
    let mut out = Vec::with_capacity(outs.len());
    out.extend(
        outs.iter()
            .filter(|v| v.ty == VarType::Real)
            .map(|v| real(v).to_bits()),
    );
    out.extend(
        outs.iter()
            .filter(|v| v.ty == VarType::Integer)
            .map(|v| int(v) as u32 as u64),
    );
    out.extend(
        outs.iter()
            .filter(|v| v.ty == VarType::Boolean)
            .map(|v| u64::from(boolean(v))),
    );
    out
}

/// The core's measured-wrench input equal to the output's reference wrench (ideal plant).
pub fn core_feedback(o: &Output, input: &mut multicontact_com::generator::StepInput) {
    for (w, l) in input.wrench.iter_mut().zip(o.limbs.iter()) {
        *w = l.wrench;
    }
}
