//! Hosting FMUs exported by pythonfmu in a process that is not Python.
//!
//! pythonfmu binaries have undefined `Py*` symbols and no dependency on libpython: they only
//! load into a process that has libpython loaded with `RTLD_GLOBAL` (what `LD_PRELOAD` of
//! `libpython3.X.so` does). [`LibPython::load`] asks an interpreter for its `sysconfig`
//! (LIBDIR, INSTSONAME/LDLIBRARY) and loads that library globally; it also sets PYTHONHOME
//! (the interpreter's prefix: pythonfmu starts the interpreter with the program name
//! `./PythonFMU`, so the standard library would otherwise only be found through the
//! compiled-in prefix) and prepends that Python's site-packages to PYTHONPATH (so a Python
//! FMU can import the packages of a virtual environment), unless they are already set.

use libloading::os::unix::{Library, RTLD_GLOBAL, RTLD_NOW};
use std::io::Write;
use std::marker::PhantomData;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::sync::atomic::{AtomicBool, Ordering};

/// Which interpreter hosts Python FMUs, and how a user picks another one (for errors).
#[derive(Clone, Debug)]
pub struct PythonChoice {
    /// The interpreter to ask (a name on PATH or a path).
    pub exe: String,
    /// Appended to "could not be run" errors, e.g. "pass --python /path/to/python3".
    pub how_to_choose: String,
    /// Appended to a failed load of a pythonfmu binary, e.g. "see --python".
    pub see: String,
}

impl Default for PythonChoice {
    /// `$PYTHON`, else `python3`.
    fn default() -> PythonChoice {
        PythonChoice {
            exe: std::env::var("PYTHON").unwrap_or_else(|_| "python3".into()),
            how_to_choose: "set PYTHON to /path/to/python3".into(),
            see: "see PYTHON".into(),
        }
    }
}

/// A pythonfmu binary was seen in this process (see [`exit`]).
static PYTHONFMU_SEEN: AtomicBool = AtomicBool::new(false);

pub(crate) fn note_pythonfmu() {
    PYTHONFMU_SEEN.store(true, Ordering::SeqCst);
}

unsafe extern "C" {
    fn _exit(code: i32) -> !;
}

/// End the process with `code` safely when a pythonfmu FMU was loaded.
///
/// pythonfmu 0.7's binary is never unloaded (its STB_GNU_UNIQUE symbols make it NODELETE)
/// and at process exit its `finalizePythonInterpreter` destructor reads the interpreter
/// state that its static destructor has already freed (a use-after-free that valgrind
/// shows and that can abort the process with a heap-corruption message). So when one was
/// loaded, stdout and stderr are flushed and the process leaves without the exit handlers;
/// otherwise `code` is returned for `main` to return.
pub fn exit(code: u8) -> ExitCode {
    if PYTHONFMU_SEEN.load(Ordering::SeqCst) {
        let _ = std::io::stdout().flush();
        let _ = std::io::stderr().flush();
        // SAFETY: _exit ends the process immediately; the caller has nothing left to clean up.
        unsafe { _exit(i32::from(code)) }
    }
    ExitCode::from(code)
}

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

fn probe_python(choice: &PythonChoice) -> Result<PythonInfo, String> {
    let python = &choice.exe;
    let out = Command::new(python)
        .args(["-c", PY_PROBE])
        .output()
        .map_err(|e| {
            format!(
                "a Python FMU needs libpython, but `{python}` could not be run to find it ({e}); {}",
                choice.how_to_choose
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

/// libpython, loaded with `RTLD_GLOBAL`.
pub struct LibPython {
    lib: Library,
    /// The file that was loaded.
    pub path: PathBuf,
}

impl LibPython {
    /// Load the libpython of `choice.exe` with RTLD_GLOBAL and prepare the environment of
    /// the embedded interpreter (PYTHONHOME, PYTHONPATH). Call it before any FMU (and so any
    /// other thread) exists: the interpreter reads them when the first Python FMU is
    /// instantiated.
    pub fn load(choice: &PythonChoice) -> Result<LibPython, String> {
        let info = probe_python(choice)?;
        let mut tried = Vec::new();
        for c in &info.candidates {
            if c.is_absolute() && !c.exists() {
                tried.push(format!("{} (no such file)", c.display()));
                continue;
            }
            // SAFETY: loading libpython runs no user code; its constructors are benign.
            match unsafe { Library::open(Some(c), RTLD_NOW | RTLD_GLOBAL) } {
                Ok(lib) => {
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
                    return Ok(LibPython { lib, path: c.clone() });
                }
                Err(e) => tried.push(format!("{}: {e}", c.display())),
            }
        }
        Err(format!(
            "could not load libpython of `{}` with RTLD_GLOBAL; tried: {}",
            choice.exe,
            tried.join("; ")
        ))
    }

    /// Hold the GIL on this thread until the guard is dropped (`None` while no interpreter
    /// runs, i.e. before a Python FMU is instantiated).
    ///
    /// pythonfmu wraps every FMI call in `PyGILState_Ensure` / `PyGILState_Release`. In a
    /// thread without a Python thread state that pair creates and destroys one on every call
    /// (tens of microseconds, most of a step). Holding one thread state (and the GIL) across
    /// a run makes the FMU's pairs nest, which is what a Python host (fmpy) has anyway. Drop
    /// the guard before the Python FMUs' instances (pythonfmu finalizes the interpreter when
    /// it is unloaded).
    pub fn hold_gil(&self) -> Result<Option<GilHold>, String> {
        // SAFETY: libpython's C API signatures: int Py_IsInitialized(void),
        // PyGILState_STATE PyGILState_Ensure(void), void PyGILState_Release(PyGILState_STATE).
        unsafe {
            let is_init = self
                .lib
                .get::<unsafe extern "C" fn() -> i32>(b"Py_IsInitialized\0")
                .map_err(|e| e.to_string())?;
            if is_init() == 0 {
                return Ok(None);
            }
            let ensure = self
                .lib
                .get::<unsafe extern "C" fn() -> i32>(b"PyGILState_Ensure\0")
                .map_err(|e| e.to_string())?;
            let release = self
                .lib
                .get::<unsafe extern "C" fn(i32)>(b"PyGILState_Release\0")
                .map_err(|e| e.to_string())?;
            let state = ensure();
            Ok(Some(GilHold {
                release: *release,
                state,
                _thread: PhantomData,
            }))
        }
    }
}

/// The GIL held by this thread (see [`LibPython::hold_gil`]).
pub struct GilHold {
    release: unsafe extern "C" fn(i32),
    state: i32,
    /// Not `Send`: released on the thread that took it.
    _thread: PhantomData<*const ()>,
}

impl Drop for GilHold {
    fn drop(&mut self) {
        // SAFETY: releases the state taken in `hold_gil`, on the same thread (not `Send`).
        unsafe { (self.release)(self.state) }
    }
}
