//! A co-simulation master in Rust for FMI 2.0 Co-Simulation FMUs: it loads the `.fmu`
//! files as any master would (unzip to a temporary folder, `dlopen` the
//! `binaries/linux64/<modelIdentifier>.so`, the FMI 2.0 CS call sequence), connects them
//! from an SSP file's `SystemStructure.ssd` or from a connection table (CSV), steps them
//! at a fixed communication step with a progress bar on long runs, and writes every
//! output to a CSV file.
//!
//! ```text
//! cargo run --release --example rust_master -- [OPTIONS]
//!   --ssp FILE            system from an SSP (.ssp: SystemStructure.ssd + FMUs in resources/)
//!   --generator FMU       generator FMU (default <target>/fmu/MultiContactCoM.fmu), instance `generator`
//!   --plant FMU           plant FMU (default <target>/fmu/RobotPlant.fmu), instance `plant`
//!   --connections CSV     connection table (default examples/cosim/connections.csv)
//!   --set INST.VAR=VALUE  parameter / input start value (repeatable), e.g. --set plant.seed=3
//!   --step S              communication step [s] (default 0.005)
//!   --stop S              stop time [s] (default 30)
//!   --out CSV             result file (default <target>/cosim/rust_master.csv); `-` = none
//!                         (<target> = $CARGO_TARGET_DIR or the repository's target/)
//!   --python EXE          Python whose libpython hosts Python FMUs (default $PYTHON or python3)
//!   --no-progress         no progress bar
//! ```
//!
//! FMUs exported by pythonfmu have undefined `Py*` symbols and no dependency on libpython:
//! they only load into a process that has libpython loaded with `RTLD_GLOBAL`. For such
//! an FMU this master asks `--python` for its `sysconfig` (LIBDIR, INSTSONAME/LDLIBRARY)
//! and loads that library globally itself; it also sets PYTHONHOME (the interpreter's
//! prefix: pythonfmu starts the interpreter with the program name `./PythonFMU`, so the
//! standard library would otherwise only be found through the compiled-in prefix) and
//! prepends that Python's site-packages to PYTHONPATH (so a Python FMU can import the
//! packages of a virtual environment), unless they are already set.
//!
//! Scheme (the same as `examples/cosim/mcc_cosim/master_fmpy.py` and libcosim's fixed-step
//! algorithm): in initialization mode the instances' outputs are passed on in instance
//! order; then every step all instances step from t_k = k·h with the inputs of the
//! previous exchange, outputs are read, recorded and passed on.

use std::collections::HashMap;
use std::ffi::{c_char, c_void, CStr, CString};
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use fmi_sys::fmi2::*;
use libloading::os::unix::{Library, RTLD_GLOBAL, RTLD_LOCAL, RTLD_NOW};
use quick_xml::events::{BytesStart, Event};

type Res<T> = Result<T, String>;

// ---------------------------------------------------------------------------------------
// FMU log messages: errors are kept for the error report, warnings go to stderr.

struct Message {
    instance: String,
    status: fmi2Status,
    text: String,
}

static MESSAGES: Mutex<Vec<Message>> = Mutex::new(Vec::new());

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
unsafe extern "C" fn fmu_logger(
    _env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    message: fmi2String,
    arg0: *const c_char,
) {
    let format = c_text(message);
    let first_conversion = format
        .match_indices('%')
        .map(|(i, _)| &format[i..])
        .find(|r| !r.starts_with("%%"));
    let text = match first_conversion {
        Some(r) if r.starts_with("%s") => format.replacen("%s", &c_text(arg0), 1),
        _ => format,
    };
    let instance = c_text(instance);
    if status == fmi2Status_fmi2Warning {
        eprintln!("rust_master: warning from {instance}: {text}");
    }
    if status >= fmi2Status_fmi2Warning {
        let mut m = MESSAGES.lock().unwrap_or_else(|e| e.into_inner());
        m.push(Message {
            instance,
            status,
            text,
        });
    }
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

fn errors_of(instance: &str) -> String {
    let mut m = MESSAGES.lock().unwrap_or_else(|e| e.into_inner());
    let texts: Vec<String> = m
        .iter()
        .filter(|x| x.instance == instance && x.status >= fmi2Status_fmi2Discard)
        .map(|x| x.text.clone())
        .collect();
    m.clear();
    if texts.is_empty() {
        " (the FMU logged no message)".to_string()
    } else {
        format!("; FMU log: {}", texts.join(" | "))
    }
}

unsafe extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

unsafe extern "C" fn fmu_calloc(n: usize, size: usize) -> *mut c_void {
    unsafe { calloc(n, size) }
}

unsafe extern "C" fn fmu_free(p: *mut c_void) {
    unsafe { free(p) }
}

// ---------------------------------------------------------------------------------------
// Model description

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Kind {
    Real,
    Integer,
    Boolean,
    String,
}

impl Kind {
    fn parse(tag: &[u8]) -> Option<Kind> {
        match tag {
            b"Real" => Some(Kind::Real),
            b"Integer" | b"Enumeration" => Some(Kind::Integer),
            b"Boolean" => Some(Kind::Boolean),
            b"String" => Some(Kind::String),
            _ => None,
        }
    }
}

#[derive(Clone, Debug)]
struct Variable {
    name: String,
    vr: fmi2ValueReference,
    causality: String,
    kind: Kind,
}

#[derive(Debug, Default)]
struct ModelDescription {
    guid: String,
    model_identifier: String,
    generation_tool: String,
    variables: Vec<Variable>,
}

fn attrs(e: &BytesStart) -> Res<HashMap<String, String>> {
    let mut out = HashMap::new();
    for a in e.attributes() {
        let a = a.map_err(|x| format!("bad XML attribute: {x}"))?;
        let key = String::from_utf8_lossy(a.key.local_name().as_ref()).into_owned();
        let value = a
            .unescape_value()
            .map_err(|x| format!("bad XML attribute value: {x}"))?;
        out.insert(key, value.into_owned());
    }
    Ok(out)
}

fn parse_model_description(xml: &str, origin: &Path) -> Res<ModelDescription> {
    let err = |m: String| format!("{}: modelDescription.xml: {m}", origin.display());
    let mut md = ModelDescription::default();
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut current: Option<(String, fmi2ValueReference, String)> = None;
    loop {
        let ev = reader.read_event().map_err(|e| err(format!("XML error: {e}")))?;
        let (e, empty) = match &ev {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) => {
                if e.local_name().as_ref() == b"ScalarVariable" {
                    current = None;
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let name = e.local_name();
        match name.as_ref() {
            b"fmiModelDescription" => {
                let a = attrs(e).map_err(err)?;
                if a.get("fmiVersion").map(String::as_str) != Some("2.0") {
                    return Err(err(format!(
                        "fmiVersion is {:?}, this master runs FMI 2.0 only",
                        a.get("fmiVersion")
                    )));
                }
                md.guid = a.get("guid").cloned().ok_or_else(|| err("no guid".into()))?;
                md.generation_tool = a.get("generationTool").cloned().unwrap_or_default();
            }
            b"CoSimulation" => {
                let a = attrs(e).map_err(err)?;
                md.model_identifier = a
                    .get("modelIdentifier")
                    .cloned()
                    .ok_or_else(|| err("CoSimulation has no modelIdentifier".into()))?;
            }
            b"ScalarVariable" => {
                let a = attrs(e).map_err(err)?;
                let vname = a
                    .get("name")
                    .cloned()
                    .ok_or_else(|| err("a ScalarVariable has no name".into()))?;
                let vr = a
                    .get("valueReference")
                    .and_then(|v| v.parse().ok())
                    .ok_or_else(|| err(format!("variable {vname}: bad valueReference")))?;
                let causality = a.get("causality").cloned().unwrap_or_else(|| "local".into());
                if !empty {
                    current = Some((vname, vr, causality));
                }
            }
            tag => {
                if let (Some((vname, vr, causality)), Some(kind)) = (&current, Kind::parse(tag)) {
                    md.variables.push(Variable {
                        name: vname.clone(),
                        vr: *vr,
                        causality: causality.clone(),
                        kind,
                    });
                }
            }
        }
    }
    if md.model_identifier.is_empty() {
        return Err(err("no CoSimulation element: not a co-simulation FMU".into()));
    }
    Ok(md)
}

// ---------------------------------------------------------------------------------------
// Python for pythonfmu FMUs

struct PythonInfo {
    candidates: Vec<PathBuf>,
    base_prefix: String,
    base_exec_prefix: String,
    site_packages: Vec<String>,
}

const PY_PROBE: &str = "import os, site, sys, sysconfig\n\
v = sysconfig.get_config_var\n\
print(v('LIBDIR') or '')\n\
print(v('INSTSONAME') or '')\n\
print(v('LDLIBRARY') or '')\n\
print(v('MULTIARCH') or '')\n\
print(sys.base_prefix)\n\
print(sys.base_exec_prefix)\n\
print(os.pathsep.join(p for p in site.getsitepackages() if os.path.isdir(p)))\n";

fn probe_python(python: &str) -> Res<PythonInfo> {
    let out = Command::new(python)
        .args(["-c", PY_PROBE])
        .output()
        .map_err(|e| {
            format!(
                "a Python FMU needs libpython, but `{python}` could not be run to find it ({e}); \
             pass --python /path/to/python3 (or set PYTHON)"
            )
        })?;
    if !out.status.success() {
        return Err(format!(
            "`{python} -c <sysconfig probe>` failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = text.lines().collect();
    if lines.len() < 7 {
        return Err(format!(
            "`{python}` printed an unexpected sysconfig probe: {text:?}"
        ));
    }
    let (libdir, soname, ldlib, multiarch) = (lines[0], lines[1], lines[2], lines[3]);
    let mut names: Vec<&str> = Vec::new();
    for n in [soname, ldlib] {
        if !n.is_empty() && n.contains(".so") && !names.contains(&n) {
            names.push(n);
        }
    }
    if names.is_empty() {
        return Err(format!(
            "`{python}` has no shared libpython (LDLIBRARY = {ldlib:?}, INSTSONAME = {soname:?}): \
             a Python FMU can only be hosted by a Python built with --enable-shared \
             (Debian: install libpython3-dev; pyenv: PYTHON_CONFIGURE_OPTS=--enable-shared)"
        ));
    }
    let mut candidates = Vec::new();
    for n in &names {
        if !libdir.is_empty() {
            candidates.push(Path::new(libdir).join(n));
            if !multiarch.is_empty() {
                candidates.push(Path::new(libdir).join(multiarch).join(n));
            }
        }
    }
    for n in &names {
        candidates.push(PathBuf::from(n)); // the dynamic linker's search path
    }
    Ok(PythonInfo {
        candidates,
        base_prefix: lines[4].to_string(),
        base_exec_prefix: lines[5].to_string(),
        site_packages: lines[6]
            .split(':')
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect(),
    })
}

/// Load libpython with RTLD_GLOBAL and prepare the environment of the embedded interpreter.
fn load_python(python: &str) -> Res<(Library, PathBuf)> {
    let info = probe_python(python)?;
    let mut tried = Vec::new();
    for c in &info.candidates {
        if c.is_absolute() && !c.exists() {
            tried.push(format!("{} (no such file)", c.display()));
            continue;
        }
        // SAFETY: loading libpython runs no user code; its constructors are benign.
        match unsafe { Library::open(Some(c), RTLD_NOW | RTLD_GLOBAL) } {
            Ok(lib) => {
                // Set before any FMU (and so any other thread) exists: the interpreter
                // reads them when the first Python FMU is instantiated.
                if std::env::var_os("PYTHONHOME").is_none() {
                    let home = if info.base_prefix == info.base_exec_prefix {
                        info.base_prefix.clone()
                    } else {
                        format!("{}:{}", info.base_prefix, info.base_exec_prefix)
                    };
                    std::env::set_var("PYTHONHOME", home);
                }
                if !info.site_packages.is_empty() {
                    let mut p = info.site_packages.join(":");
                    if let Some(old) = std::env::var_os("PYTHONPATH") {
                        p = format!("{p}:{}", old.to_string_lossy());
                    }
                    std::env::set_var("PYTHONPATH", p);
                }
                return Ok((lib, c.clone()));
            }
            Err(e) => tried.push(format!("{}: {e}", c.display())),
        }
    }
    Err(format!(
        "could not load libpython of `{python}` with RTLD_GLOBAL; tried: {}",
        tried.join("; ")
    ))
}

// ---------------------------------------------------------------------------------------
// A loaded FMU

struct Api {
    instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    free_instance: unsafe extern "C" fn(fmi2Component),
    setup_experiment: unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Real,
        fmi2Boolean,
        fmi2Real,
    ) -> fmi2Status,
    enter_init: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    exit_init: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    terminate: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
    get_real:
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status,
    get_integer:
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Integer) -> fmi2Status,
    get_boolean:
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Boolean) -> fmi2Status,
    set_real:
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status,
    set_integer: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
    ) -> fmi2Status,
    set_boolean: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Boolean,
    ) -> fmi2Status,
    set_string: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2String,
    ) -> fmi2Status,
}

struct Fmu {
    path: PathBuf,
    dir: PathBuf,
    md: ModelDescription,
    /// Exported by pythonfmu: it needs libpython, and it passes no message at all (not even
    /// the text of an error) to the logger unless logging is on, so it is instantiated with
    /// loggingOn = true.
    python: bool,
    api: Api,
    // Declared last: dropped after `api` (whose pointers point into it).
    _lib: Library,
}

impl Drop for Fmu {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn unzip(archive: &Path, dir: &Path) -> Res<()> {
    let f = File::open(archive).map_err(|e| format!("{}: {e}", archive.display()))?;
    let mut z =
        zip::ZipArchive::new(f).map_err(|e| format!("{}: not a zip archive: {e}", archive.display()))?;
    z.extract(dir)
        .map_err(|e| format!("{}: cannot unzip into {}: {e}", archive.display(), dir.display()))
}

fn temp_dir(tag: &str) -> Res<PathBuf> {
    let base = std::env::temp_dir();
    for k in 0..1000 {
        let d = base.join(format!("rust_master-{}-{tag}-{k}", std::process::id()));
        if std::fs::create_dir(&d).is_ok() {
            return Ok(d);
        }
    }
    Err(format!("cannot create a temporary folder in {}", base.display()))
}

fn is_python_fmu(md: &ModelDescription, dir: &Path) -> bool {
    md.generation_tool.to_ascii_lowercase().contains("pythonfmu")
        || dir.join("resources").join("slavemodule.txt").is_file()
}

macro_rules! sym {
    ($lib:expr, $path:expr, $name:literal, $ty:ty) => {{
        // SAFETY: FMI 2.0 fixes the signature of the symbol (fmi-sys's `*TYPE` alias).
        let s = unsafe { $lib.get::<$ty>(concat!($name, "\0").as_bytes()) }
            .map_err(|e| format!("{}: the FMU binary lacks {}: {e}", $path.display(), $name))?;
        (*s).ok_or_else(|| format!("{}: {} is a null pointer", $path.display(), $name))?
    }};
}

struct PythonHost {
    python: String,
    lib: Option<(Library, PathBuf)>,
}

/// The GIL held by the master's thread for the whole run.
///
/// pythonfmu wraps every FMI call in `PyGILState_Ensure` / `PyGILState_Release`. In a
/// thread without a Python thread state that pair creates and destroys one on every call
/// (tens of microseconds, most of a step). Holding one thread state (and the GIL) across
/// the run makes the FMU's pairs nest, which is what a Python host (fmpy) has anyway.
struct GilHold {
    release: unsafe extern "C" fn(i32),
    state: i32,
}

impl GilHold {
    fn take(py: &Library) -> Res<Option<GilHold>> {
        // SAFETY: libpython's C API signatures: int Py_IsInitialized(void),
        // PyGILState_STATE PyGILState_Ensure(void), void PyGILState_Release(PyGILState_STATE).
        unsafe {
            let is_init = py
                .get::<unsafe extern "C" fn() -> i32>(b"Py_IsInitialized\0")
                .map_err(|e| e.to_string())?;
            if is_init() == 0 {
                return Ok(None);
            }
            let ensure = py
                .get::<unsafe extern "C" fn() -> i32>(b"PyGILState_Ensure\0")
                .map_err(|e| e.to_string())?;
            let release = py
                .get::<unsafe extern "C" fn(i32)>(b"PyGILState_Release\0")
                .map_err(|e| e.to_string())?;
            let state = ensure();
            Ok(Some(GilHold {
                release: *release,
                state,
            }))
        }
    }
}

impl Drop for GilHold {
    fn drop(&mut self) {
        // SAFETY: releases the state taken in `take`, on the same thread.
        unsafe { (self.release)(self.state) }
    }
}

impl Fmu {
    fn load(path: &Path, python: &mut PythonHost) -> Res<Fmu> {
        let tag = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let dir = temp_dir(&tag)?;
        let cleanup = |e: String| {
            let _ = std::fs::remove_dir_all(&dir);
            e
        };
        unzip(path, &dir).map_err(cleanup)?;
        let xml_path = dir.join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path)
            .map_err(|e| cleanup(format!("{}: no modelDescription.xml ({e})", path.display())))?;
        let md = parse_model_description(&xml, path).map_err(cleanup)?;
        let so = dir
            .join("binaries")
            .join("linux64")
            .join(format!("{}.so", md.model_identifier));
        if !so.is_file() {
            return Err(cleanup(format!(
                "{}: has no binaries/linux64/{}.so",
                path.display(),
                md.model_identifier
            )));
        }
        let python_fmu = is_python_fmu(&md, &dir);
        if python_fmu {
            PYTHON_FMU_LOADED.store(true, Ordering::SeqCst);
        }
        if python_fmu && python.lib.is_none() {
            python.lib =
                Some(load_python(&python.python).map_err(|e| cleanup(format!("{}: {e}", path.display())))?);
        }
        // SAFETY: loading an FMU binary runs its constructors, as in every FMI master.
        let lib = unsafe { Library::open(Some(&so), RTLD_NOW | RTLD_LOCAL) }.map_err(|e| {
            let hint = if python_fmu {
                " (a pythonfmu binary: libpython must be loaded globally first, see --python)"
            } else {
                ""
            };
            cleanup(format!(
                "{}: cannot load {}: {e}{hint}",
                path.display(),
                so.display()
            ))
        })?;
        let api = (|| -> Res<Api> {
            Ok(Api {
                instantiate: sym!(lib, path, "fmi2Instantiate", fmi2InstantiateTYPE),
                free_instance: sym!(lib, path, "fmi2FreeInstance", fmi2FreeInstanceTYPE),
                setup_experiment: sym!(lib, path, "fmi2SetupExperiment", fmi2SetupExperimentTYPE),
                enter_init: sym!(
                    lib,
                    path,
                    "fmi2EnterInitializationMode",
                    fmi2EnterInitializationModeTYPE
                ),
                exit_init: sym!(
                    lib,
                    path,
                    "fmi2ExitInitializationMode",
                    fmi2ExitInitializationModeTYPE
                ),
                terminate: sym!(lib, path, "fmi2Terminate", fmi2TerminateTYPE),
                do_step: sym!(lib, path, "fmi2DoStep", fmi2DoStepTYPE),
                get_real: sym!(lib, path, "fmi2GetReal", fmi2GetRealTYPE),
                get_integer: sym!(lib, path, "fmi2GetInteger", fmi2GetIntegerTYPE),
                get_boolean: sym!(lib, path, "fmi2GetBoolean", fmi2GetBooleanTYPE),
                set_real: sym!(lib, path, "fmi2SetReal", fmi2SetRealTYPE),
                set_integer: sym!(lib, path, "fmi2SetInteger", fmi2SetIntegerTYPE),
                set_boolean: sym!(lib, path, "fmi2SetBoolean", fmi2SetBooleanTYPE),
                set_string: sym!(lib, path, "fmi2SetString", fmi2SetStringTYPE),
            })
        })()
        .map_err(cleanup)?;
        Ok(Fmu {
            path: path.to_path_buf(),
            dir,
            md,
            python: python_fmu,
            api,
            _lib: lib,
        })
    }

    fn var(&self, name: &str) -> Res<&Variable> {
        self.md
            .variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| format!("{}: no variable named `{name}`", self.path.display()))
    }
}

// ---------------------------------------------------------------------------------------
// An instance

struct Callbacks(fmi2CallbackFunctions);

// SAFETY: immutable; the only pointer (componentEnvironment) is null.
unsafe impl Sync for Callbacks {}

static CALLBACKS: Callbacks = Callbacks(fmi2CallbackFunctions {
    // SAFETY: see `fmu_logger`: ABI-compatible with the variadic type for what it reads.
    logger: Some(unsafe { std::mem::transmute::<FixedLogger, VariadicLogger>(fmu_logger as FixedLogger) }),
    allocateMemory: Some(fmu_calloc),
    freeMemory: Some(fmu_free),
    stepFinished: None,
    componentEnvironment: std::ptr::null_mut(),
});

struct Instance<'a> {
    name: String,
    fmu: &'a Fmu,
    c: fmi2Component,
    /// fmi2Fatal was returned: FMI 2.0 allows no further call, not even fmi2FreeInstance
    /// (pythonfmu has freed its Python object by then).
    fatal: std::cell::Cell<bool>,
}

const STATUS: [&str; 6] = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"];

impl<'a> Instance<'a> {
    fn new(fmu: &'a Fmu, name: &str) -> Res<Instance<'a>> {
        let cname = CString::new(name).map_err(|_| format!("instance name {name:?} contains NUL"))?;
        let guid = CString::new(fmu.md.guid.clone()).map_err(|_| "GUID contains NUL".to_string())?;
        let uri = CString::new(format!("file://{}", fmu.dir.join("resources").display()))
            .map_err(|_| "path contains NUL".to_string())?;
        // SAFETY: FMI 2.0 fmi2Instantiate with valid C strings and static callbacks.
        let c = unsafe {
            (fmu.api.instantiate)(
                cname.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                uri.as_ptr(),
                &CALLBACKS.0,
                0,
                fmi2Boolean::from(fmu.python),
            )
        };
        if c.is_null() {
            return Err(format!(
                "{name}: fmi2Instantiate of {} failed{}",
                fmu.path.display(),
                errors_of(name)
            ));
        }
        Ok(Instance {
            name: name.to_string(),
            fmu,
            c,
            fatal: std::cell::Cell::new(false),
        })
    }

    fn check(&self, what: &str, status: fmi2Status) -> Res<()> {
        if status <= fmi2Status_fmi2Warning {
            return Ok(());
        }
        if status == fmi2Status_fmi2Fatal {
            self.fatal.set(true);
        }
        let s = STATUS
            .get(status as usize)
            .copied()
            .unwrap_or("an illegal status");
        Err(format!(
            "{}: {what} returned {s}{}",
            self.name,
            errors_of(&self.name)
        ))
    }

    fn setup(&self, start: f64, stop: f64) -> Res<()> {
        // SAFETY: valid instance (all calls below likewise).
        self.check("fmi2SetupExperiment", unsafe {
            (self.fmu.api.setup_experiment)(self.c, 0, 0.0, start, 1, stop)
        })
    }

    fn enter_init(&self) -> Res<()> {
        self.check("fmi2EnterInitializationMode", unsafe {
            (self.fmu.api.enter_init)(self.c)
        })
    }

    fn exit_init(&self) -> Res<()> {
        self.check("fmi2ExitInitializationMode", unsafe {
            (self.fmu.api.exit_init)(self.c)
        })
    }

    fn do_step(&self, t: f64, h: f64) -> Res<()> {
        self.check("fmi2DoStep", unsafe { (self.fmu.api.do_step)(self.c, t, h, 1) })
    }

    fn set_start(&self, var: &Variable, text: &str) -> Res<()> {
        let bad = |what: &str| format!("{}.{} = {text:?}: not {what}", self.name, var.name);
        let vr = [var.vr];
        let st = match var.kind {
            Kind::Real => {
                let v: f64 = text.trim().parse().map_err(|_| bad("a number"))?;
                unsafe { (self.fmu.api.set_real)(self.c, vr.as_ptr(), 1, &v) }
            }
            Kind::Integer => {
                let v: i32 = text.trim().parse().map_err(|_| bad("an integer"))?;
                unsafe { (self.fmu.api.set_integer)(self.c, vr.as_ptr(), 1, &v) }
            }
            Kind::Boolean => {
                let v: fmi2Boolean = match text.trim() {
                    "true" | "1" => 1,
                    "false" | "0" => 0,
                    _ => return Err(bad("a Boolean (true/false/1/0)")),
                };
                unsafe { (self.fmu.api.set_boolean)(self.c, vr.as_ptr(), 1, &v) }
            }
            Kind::String => {
                let s = CString::new(text).map_err(|_| bad("a string without NUL"))?;
                let p: fmi2String = s.as_ptr();
                unsafe { (self.fmu.api.set_string)(self.c, vr.as_ptr(), 1, &p) }
            }
        };
        self.check(&format!("setting {}", var.name), st)
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        if !self.fatal.get() {
            // SAFETY: valid instance; terminate may fail in an error state, which is fine.
            unsafe {
                (self.fmu.api.terminate)(self.c);
                (self.fmu.api.free_instance)(self.c);
            }
        }
        MESSAGES
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .retain(|m| m.instance != self.name);
    }
}

// ---------------------------------------------------------------------------------------
// The coupled system

struct Connection {
    from: (String, String),
    to: (String, String),
}

struct System {
    /// (instance name, FMU path) in instance order.
    components: Vec<(String, PathBuf)>,
    connections: Vec<Connection>,
    /// (instance, variable, value as text).
    params: Vec<(String, String, String)>,
    _ssp_dir: Option<TempDir>,
}

struct TempDir(PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn read_connections_csv(path: &Path) -> Res<Vec<Connection>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines().enumerate();
    let header = lines.next().map(|(_, l)| l.trim()).unwrap_or("");
    if header != "source,source_variable,target,target_variable,type" {
        return Err(format!(
            "{}: the first line must be `source,source_variable,target,target_variable,type`",
            path.display()
        ));
    }
    let mut out = Vec::new();
    for (n, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        if f.len() != 5 {
            return Err(format!(
                "{} line {}: expected 5 fields, got {}",
                path.display(),
                n + 1,
                f.len()
            ));
        }
        out.push(Connection {
            from: (f[0].into(), f[1].into()),
            to: (f[2].into(), f[3].into()),
        });
    }
    Ok(out)
}

fn read_ssp(path: &Path) -> Res<System> {
    let dir = TempDir(temp_dir("ssp")?);
    unzip(path, &dir.0)?;
    let ssd = dir.0.join("SystemStructure.ssd");
    let xml = std::fs::read_to_string(&ssd)
        .map_err(|e| format!("{}: no SystemStructure.ssd ({e})", path.display()))?;
    let err = |m: String| format!("{}: SystemStructure.ssd: {m}", path.display());
    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut components = Vec::new();
    let mut connections = Vec::new();
    let mut params = Vec::new();
    let mut component: Option<String> = None;
    let mut parameter: Option<String> = None;
    loop {
        let ev = reader.read_event().map_err(|e| err(format!("XML error: {e}")))?;
        match &ev {
            Event::Start(e) | Event::Empty(e) => {
                let a = attrs(e).map_err(err)?;
                let empty = matches!(ev, Event::Empty(_));
                match e.local_name().as_ref() {
                    b"Component" => {
                        let name = a
                            .get("name")
                            .cloned()
                            .ok_or_else(|| err("a Component has no name".into()))?;
                        let source = a
                            .get("source")
                            .ok_or_else(|| err(format!("component {name} has no source")))?;
                        let fmu = dir.0.join(source);
                        if !fmu.is_file() {
                            return Err(err(format!(
                                "component {name}: source {source} is not in the SSP"
                            )));
                        }
                        components.push((name.clone(), fmu));
                        if !empty {
                            component = Some(name);
                        }
                    }
                    b"Connection" => {
                        let get = |k: &str| {
                            a.get(k)
                                .cloned()
                                .ok_or_else(|| err(format!("a Connection has no {k}")))
                        };
                        connections.push(Connection {
                            from: (get("startElement")?, get("startConnector")?),
                            to: (get("endElement")?, get("endConnector")?),
                        });
                    }
                    b"Parameter" => parameter = a.get("name").cloned(),
                    b"Real" | b"Integer" | b"Boolean" | b"String" | b"Enumeration" => {
                        if let (Some(c), Some(p), Some(v)) = (&component, &parameter, a.get("value")) {
                            params.push((c.clone(), p.clone(), v.clone()));
                        }
                    }
                    _ => {}
                }
            }
            Event::End(e) => match e.local_name().as_ref() {
                b"Component" => component = None,
                b"Parameter" => parameter = None,
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    if components.is_empty() {
        return Err(err("no Component".into()));
    }
    Ok(System {
        components,
        connections,
        params,
        _ssp_dir: Some(dir),
    })
}

// ---------------------------------------------------------------------------------------
// Command line

struct Args {
    ssp: Option<PathBuf>,
    generator: PathBuf,
    plant: PathBuf,
    connections: PathBuf,
    sets: Vec<(String, String, String)>,
    step: f64,
    stop: f64,
    out: Option<PathBuf>,
    python: String,
    progress: bool,
}

const USAGE: &str = "usage: rust_master [--ssp FILE | --generator FMU --plant FMU --connections CSV] \
[--set INST.VAR=VALUE]... [--step S] [--stop S] [--out CSV|-] [--python EXE] [--no-progress]";

fn parse_args() -> Res<Args> {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo.join("target"));
    let mut a = Args {
        ssp: None,
        generator: target.join("fmu/MultiContactCoM.fmu"),
        plant: target.join("fmu/RobotPlant.fmu"),
        connections: repo.join("examples/cosim/connections.csv"),
        sets: Vec::new(),
        step: 0.005,
        stop: 30.0,
        out: Some(target.join("cosim/rust_master.csv")),
        python: std::env::var("PYTHON").unwrap_or_else(|_| "python3".into()),
        progress: true,
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        let mut value = |name: &str| it.next().ok_or_else(|| format!("{name} needs a value\n{USAGE}"));
        match arg.as_str() {
            "--ssp" => a.ssp = Some(value("--ssp")?.into()),
            "--generator" => a.generator = value("--generator")?.into(),
            "--plant" => a.plant = value("--plant")?.into(),
            "--connections" => a.connections = value("--connections")?.into(),
            "--set" => {
                let s = value("--set")?;
                let (lhs, v) = s
                    .split_once('=')
                    .ok_or_else(|| format!("--set {s}: expected INSTANCE.VARIABLE=VALUE"))?;
                let (inst, var) = lhs
                    .split_once('.')
                    .ok_or_else(|| format!("--set {s}: expected INSTANCE.VARIABLE=VALUE"))?;
                a.sets.push((inst.into(), var.into(), v.into()));
            }
            "--step" => {
                a.step = value("--step")?
                    .parse()
                    .map_err(|_| "--step: not a number".to_string())?
            }
            "--stop" => {
                a.stop = value("--stop")?
                    .parse()
                    .map_err(|_| "--stop: not a number".to_string())?
            }
            "--out" => {
                let v = value("--out")?;
                a.out = if v == "-" { None } else { Some(v.into()) };
            }
            "--python" => a.python = value("--python")?,
            "--no-progress" => a.progress = false,
            "-h" | "--help" => {
                println!("{USAGE}");
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other:?}\n{USAGE}")),
        }
    }
    if !(a.step > 0.0 && a.step.is_finite()) {
        return Err(format!("--step {}: must be a positive number", a.step));
    }
    if !(a.stop >= a.step && a.stop.is_finite()) {
        return Err(format!(
            "--stop {}: must be at least one step ({} s)",
            a.stop, a.step
        ));
    }
    Ok(a)
}

// ---------------------------------------------------------------------------------------
// Simulation

/// Outputs of one instance read every step, per type, and where they go.
struct Io {
    real_vr: Vec<fmi2ValueReference>,
    int_vr: Vec<fmi2ValueReference>,
    bool_vr: Vec<fmi2ValueReference>,
    real: Vec<f64>,
    int: Vec<i32>,
    bool_: Vec<i32>,
    /// Connected inputs of this instance per type: vr list and (source instance, index).
    in_real: (Vec<fmi2ValueReference>, Vec<(usize, usize)>),
    in_int: (Vec<fmi2ValueReference>, Vec<(usize, usize)>),
    in_bool: (Vec<fmi2ValueReference>, Vec<(usize, usize)>),
}

fn read_outputs(inst: &Instance, io: &mut Io) -> Res<()> {
    let api = &inst.fmu.api;
    // SAFETY: buffers have the lengths passed.
    unsafe {
        if !io.real_vr.is_empty() {
            inst.check(
                "fmi2GetReal",
                (api.get_real)(
                    inst.c,
                    io.real_vr.as_ptr(),
                    io.real_vr.len(),
                    io.real.as_mut_ptr(),
                ),
            )?;
        }
        if !io.int_vr.is_empty() {
            inst.check(
                "fmi2GetInteger",
                (api.get_integer)(inst.c, io.int_vr.as_ptr(), io.int_vr.len(), io.int.as_mut_ptr()),
            )?;
        }
        if !io.bool_vr.is_empty() {
            inst.check(
                "fmi2GetBoolean",
                (api.get_boolean)(
                    inst.c,
                    io.bool_vr.as_ptr(),
                    io.bool_vr.len(),
                    io.bool_.as_mut_ptr(),
                ),
            )?;
        }
    }
    Ok(())
}

fn write_inputs(inst: &Instance, ios: &[Io], me: usize, scratch: &mut (Vec<f64>, Vec<i32>)) -> Res<()> {
    let api = &inst.fmu.api;
    let io = &ios[me];
    let (sr, si) = scratch;
    if !io.in_real.0.is_empty() {
        sr.clear();
        sr.extend(io.in_real.1.iter().map(|&(s, k)| ios[s].real[k]));
        // SAFETY: lengths match.
        inst.check("fmi2SetReal", unsafe {
            (api.set_real)(inst.c, io.in_real.0.as_ptr(), sr.len(), sr.as_ptr())
        })?;
    }
    if !io.in_int.0.is_empty() {
        si.clear();
        si.extend(io.in_int.1.iter().map(|&(s, k)| ios[s].int[k]));
        inst.check("fmi2SetInteger", unsafe {
            (api.set_integer)(inst.c, io.in_int.0.as_ptr(), si.len(), si.as_ptr())
        })?;
    }
    if !io.in_bool.0.is_empty() {
        si.clear();
        si.extend(io.in_bool.1.iter().map(|&(s, k)| ios[s].bool_[k]));
        inst.check("fmi2SetBoolean", unsafe {
            (api.set_boolean)(inst.c, io.in_bool.0.as_ptr(), si.len(), si.as_ptr())
        })?;
    }
    Ok(())
}

/// Outputs not recorded: wall-clock measurements are not reproducible.
const NOT_RECORDED: [&str; 1] = ["computeTime"];

fn build_io(fmus: &[(String, Fmu)], connections: &[Connection]) -> Res<(Vec<Io>, Vec<String>)> {
    let mut ios = Vec::new();
    let mut header = vec!["time".to_string()];
    let mut names: Vec<[Vec<String>; 3]> = Vec::new();
    for (inst, fmu) in fmus {
        let mut io = Io {
            real_vr: vec![],
            int_vr: vec![],
            bool_vr: vec![],
            real: vec![],
            int: vec![],
            bool_: vec![],
            in_real: (vec![], vec![]),
            in_int: (vec![], vec![]),
            in_bool: (vec![], vec![]),
        };
        let mut n: [Vec<String>; 3] = [vec![], vec![], vec![]];
        for v in fmu
            .md
            .variables
            .iter()
            .filter(|v| v.causality == "output" && !NOT_RECORDED.contains(&v.name.as_str()))
        {
            match v.kind {
                Kind::Real => {
                    io.real_vr.push(v.vr);
                    n[0].push(v.name.clone());
                }
                Kind::Integer => {
                    io.int_vr.push(v.vr);
                    n[1].push(v.name.clone());
                }
                Kind::Boolean => {
                    io.bool_vr.push(v.vr);
                    n[2].push(v.name.clone());
                }
                Kind::String => {}
            }
        }
        io.real = vec![0.0; io.real_vr.len()];
        io.int = vec![0; io.int_vr.len()];
        io.bool_ = vec![0; io.bool_vr.len()];
        for group in &n {
            header.extend(group.iter().map(|v| format!("{inst}.{v}")));
        }
        names.push(n);
        ios.push(io);
    }
    let index = |inst: &str| fmus.iter().position(|(n, _)| n == inst);
    for c in connections {
        let what = format!("connection {}.{} -> {}.{}", c.from.0, c.from.1, c.to.0, c.to.1);
        let s = index(&c.from.0).ok_or_else(|| format!("{what}: no instance named {}", c.from.0))?;
        let d = index(&c.to.0).ok_or_else(|| format!("{what}: no instance named {}", c.to.0))?;
        let src = fmus[s].1.var(&c.from.1).map_err(|e| format!("{what}: {e}"))?;
        let dst = fmus[d].1.var(&c.to.1).map_err(|e| format!("{what}: {e}"))?;
        if src.causality != "output" {
            return Err(format!("{what}: the source is {}, not an output", src.causality));
        }
        if dst.causality != "input" {
            return Err(format!("{what}: the target is {}, not an input", dst.causality));
        }
        if src.kind != dst.kind {
            return Err(format!("{what}: types differ ({:?} -> {:?})", src.kind, dst.kind));
        }
        let slot = match src.kind {
            Kind::Real => 0,
            Kind::Integer => 1,
            Kind::Boolean => 2,
            Kind::String => return Err(format!("{what}: String connections are not supported")),
        };
        let k = names[s][slot]
            .iter()
            .position(|n| *n == c.from.1)
            .ok_or_else(|| format!("{what}: the source output is not recorded"))?;
        let target = match slot {
            0 => &mut ios[d].in_real,
            1 => &mut ios[d].in_int,
            _ => &mut ios[d].in_bool,
        };
        if target.0.contains(&dst.vr) {
            return Err(format!("{what}: the input is connected twice"));
        }
        target.0.push(dst.vr);
        target.1.push((s, k));
    }
    Ok((ios, header))
}

fn record(row: &mut Vec<f64>, t: f64, ios: &[Io]) {
    row.push(t);
    for io in ios {
        row.extend_from_slice(&io.real);
        row.extend(io.int.iter().map(|&v| v as f64));
        row.extend(io.bool_.iter().map(|&v| if v != 0 { 1.0 } else { 0.0 }));
    }
}

fn run() -> Res<()> {
    let args = parse_args()?;
    let t_start = Instant::now();
    let mut system = match &args.ssp {
        Some(ssp) => read_ssp(ssp)?,
        None => System {
            components: vec![
                ("generator".into(), args.generator.clone()),
                ("plant".into(), args.plant.clone()),
            ],
            connections: read_connections_csv(&args.connections)?,
            params: Vec::new(),
            _ssp_dir: None,
        },
    };
    system.params.extend(args.sets.iter().cloned());
    let mut python = PythonHost {
        python: args.python.clone(),
        lib: None,
    };
    let mut fmus = Vec::new();
    for (inst, path) in &system.components {
        if !path.is_file() {
            return Err(format!("{inst}: FMU {} does not exist", path.display()));
        }
        fmus.push((inst.clone(), Fmu::load(path, &mut python)?));
    }
    let (mut ios, header) = build_io(&fmus, &system.connections)?;
    let n_steps = (args.stop / args.step).round() as usize;
    let h = args.step;
    let stop = n_steps as f64 * h;

    let t_init = Instant::now();
    let instances: Vec<Instance> = fmus
        .iter()
        .map(|(n, f)| Instance::new(f, n))
        .collect::<Res<_>>()?;
    // After the instantiation of the Python FMUs (which starts the interpreter); dropped
    // before the instances (pythonfmu finalizes the interpreter when it is unloaded).
    let gil = match &python.lib {
        Some((lib, _)) => GilHold::take(lib)?,
        None => None,
    };
    for i in &instances {
        i.setup(0.0, stop)?;
    }
    for (inst, var, value) in &system.params {
        let i = instances
            .iter()
            .find(|i| i.name == *inst)
            .ok_or_else(|| format!("--set/SSP parameter {inst}.{var}: no instance named {inst}"))?;
        let v = i.fmu.var(var)?;
        if v.causality != "parameter" && v.causality != "input" {
            return Err(format!(
                "{inst}.{var} is an {}, not a parameter or input",
                v.causality
            ));
        }
        i.set_start(v, value)?;
    }
    for i in &instances {
        i.enter_init()?;
    }
    let mut scratch = (Vec::new(), Vec::new());
    for k in 0..instances.len() {
        read_outputs(&instances[k], &mut ios[k])?;
        for (j, inst) in instances.iter().enumerate() {
            let feeds = [&ios[j].in_real.1, &ios[j].in_int.1, &ios[j].in_bool.1]
                .iter()
                .any(|v| v.iter().any(|&(s, _)| s == k));
            if feeds {
                write_inputs(inst, &ios, j, &mut scratch)?;
            }
        }
    }
    for i in &instances {
        i.exit_init()?;
    }
    let width = header.len();
    let mut rows: Vec<f64> = Vec::with_capacity(if args.out.is_some() {
        width * (n_steps + 1)
    } else {
        0
    });
    let keep = args.out.is_some();
    for (k, inst) in instances.iter().enumerate() {
        read_outputs(inst, &mut ios[k])?;
    }
    if keep {
        record(&mut rows, 0.0, &ios);
    }
    for (k, inst) in instances.iter().enumerate() {
        write_inputs(inst, &ios, k, &mut scratch)?;
    }
    let bar = if args.progress && n_steps >= 2000 {
        let b = indicatif::ProgressBar::new(n_steps as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} steps {msg}")
                .map_err(|e| e.to_string())?
                .progress_chars("=> "),
        );
        Some(b)
    } else {
        None
    };
    let t_loop = Instant::now();
    for step in 0..n_steps {
        let t = step as f64 * h;
        for i in &instances {
            i.do_step(t, h).map_err(|e| format!("at t = {t} s: {e}"))?;
        }
        for (k, inst) in instances.iter().enumerate() {
            read_outputs(inst, &mut ios[k])?;
        }
        if keep {
            record(&mut rows, (step + 1) as f64 * h, &ios);
        }
        for (k, inst) in instances.iter().enumerate() {
            write_inputs(inst, &ios, k, &mut scratch)?;
        }
        if let Some(b) = &bar {
            if step % 200 == 0 {
                b.set_position(step as u64);
            }
        }
    }
    let loop_s = t_loop.elapsed().as_secs_f64();
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    drop(gil);
    drop(instances);
    let init_s = t_loop.duration_since(t_init).as_secs_f64();
    let load_s = t_init.duration_since(t_start).as_secs_f64();
    let t_write = Instant::now();
    if let Some(out) = &args.out {
        if let Some(parent) = out.parent() {
            std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
        }
        let f = File::create(out).map_err(|e| format!("{}: {e}", out.display()))?;
        let mut w = BufWriter::new(f);
        let io_err = |e: std::io::Error| format!("{}: {e}", out.display());
        writeln!(w, "{}", header.join(",")).map_err(io_err)?;
        let mut line = String::new();
        for row in rows.chunks(width) {
            line.clear();
            for (j, v) in row.iter().enumerate() {
                if j > 0 {
                    line.push(',');
                }
                if v.fract() == 0.0 && v.abs() < 1e15 {
                    let _ = write!(line, "{}", *v as i64);
                } else {
                    let _ = write!(line, "{v:?}");
                }
            }
            line.push('\n');
            w.write_all(line.as_bytes()).map_err(io_err)?;
        }
        w.flush().map_err(io_err)?;
    }
    let write_s = t_write.elapsed().as_secs_f64();
    let total_s = t_start.elapsed().as_secs_f64();
    println!(
        "rust_master: {} instances, {} connections, {n_steps} steps of {h} s = {stop} s simulated",
        fmus.len(),
        system.connections.len()
    );
    if let Some((_, lib)) = &python.lib {
        println!("rust_master: libpython {} loaded with RTLD_GLOBAL", lib.display());
    }
    println!(
        "rust_master: wall time: load {load_s:.3} s, init {init_s:.3} s, loop {loop_s:.3} s ({:.1} us/step), write {write_s:.3} s, total {total_s:.3} s",
        loop_s / n_steps as f64 * 1e6
    );
    println!(
        "rust_master: real-time factor: loop {:.0}x, total {:.0}x",
        stop / loop_s,
        stop / total_s
    );
    if let Some(out) = &args.out {
        println!("rust_master: wrote {}", out.display());
    }
    Ok(())
}

/// A pythonfmu binary was loaded (see `main`).
static PYTHON_FMU_LOADED: AtomicBool = AtomicBool::new(false);

unsafe extern "C" {
    fn _exit(code: i32) -> !;
}

fn main() -> ExitCode {
    let code = match run() {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("rust_master: error: {e}");
            1
        }
    };
    if PYTHON_FMU_LOADED.load(Ordering::SeqCst) {
        // pythonfmu 0.7's binary is never unloaded (its STB_GNU_UNIQUE symbols make it
        // NODELETE) and at process exit its `finalizePythonInterpreter` destructor reads the
        // interpreter state that its static destructor has already freed (a use-after-free
        // that valgrind shows and that can abort the process with a heap-corruption
        // message). Everything of ours is written and closed here, so leave without the
        // exit handlers.
        let _ = std::io::stdout().flush();
        let _ = std::io::stderr().flush();
        // SAFETY: _exit ends the process immediately; nothing of ours needs cleanup.
        unsafe { _exit(code) }
    }
    if code == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
