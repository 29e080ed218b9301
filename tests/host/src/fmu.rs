//! A loaded FMU: unpacked into a temporary folder, its model description parsed, its
//! binary loaded and bound.

use crate::model_description::{ModelDescription, Variable};
use crate::python::{self, LibPython, PythonChoice};
use fmi_sys::fmi2::Fmi2Binding;
use libloading::os::unix::{Library, RTLD_LOCAL, RTLD_NOW};
use std::ffi::c_void;
use std::fs::File;
use std::path::{Path, PathBuf};

/// The functions a Co-Simulation master calls: an FMU that lacks one is refused at load.
/// (The others are bound too; calling one the FMU lacks panics in fmi-sys.)
const REQUIRED: [&str; 14] = [
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2DoStep",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
];

/// Unzip `archive` into `dir`.
pub fn unzip(archive: &Path, dir: &Path) -> Result<(), String> {
    let f = File::open(archive).map_err(|e| format!("{}: {e}", archive.display()))?;
    let mut z =
        zip::ZipArchive::new(f).map_err(|e| format!("{}: not a zip archive: {e}", archive.display()))?;
    z.extract(dir)
        .map_err(|e| format!("{}: cannot unzip into {}: {e}", archive.display(), dir.display()))
}

/// A new folder `<temp>/<prefix>-<pid>-<tag>-<k>`.
pub fn temp_dir(prefix: &str, tag: &str) -> Result<PathBuf, String> {
    let base = std::env::temp_dir();
    for k in 0..1000 {
        let d = base.join(format!("{prefix}-{}-{tag}-{k}", std::process::id()));
        if std::fs::create_dir(&d).is_ok() {
            return Ok(d);
        }
    }
    Err(format!("cannot create a temporary folder in {}", base.display()))
}

/// Loads FMUs; keeps the libpython that pythonfmu FMUs need once one was loaded.
pub struct Loader {
    /// Prefix of the temporary folders the FMUs are unpacked into.
    pub temp_prefix: String,
    /// The interpreter whose libpython hosts pythonfmu FMUs.
    pub python: PythonChoice,
    libpython: Option<LibPython>,
}

impl Loader {
    /// A loader unpacking into `<temp>/<temp_prefix>-…`, Python from `$PYTHON` or `python3`.
    pub fn new(temp_prefix: &str) -> Loader {
        Loader {
            temp_prefix: temp_prefix.to_string(),
            python: PythonChoice::default(),
            libpython: None,
        }
    }

    /// The libpython loaded for a pythonfmu FMU, if any.
    pub fn libpython(&self) -> Option<&LibPython> {
        self.libpython.as_ref()
    }

    /// Unpack and load the `.fmu` at `path` (FMI 2.0 Co-Simulation, `binaries/linux64`).
    /// For a pythonfmu FMU libpython is loaded globally first (see [`crate::python`]).
    pub fn load(&mut self, path: &Path) -> Result<Fmu, String> {
        let tag = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let dir = temp_dir(&self.temp_prefix, &tag)?;
        let cleanup = |e: String| {
            let _ = std::fs::remove_dir_all(&dir);
            e
        };
        unzip(path, &dir).map_err(cleanup)?;
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml"))
            .map_err(|e| cleanup(format!("{}: no modelDescription.xml ({e})", path.display())))?;
        let md = ModelDescription::parse(&xml, path).map_err(cleanup)?;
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
        let python_fmu = md.generation_tool.to_ascii_lowercase().contains("pythonfmu")
            || dir.join("resources").join("slavemodule.txt").is_file();
        if python_fmu {
            python::note_pythonfmu();
            if self.libpython.is_none() {
                let lib =
                    LibPython::load(&self.python).map_err(|e| cleanup(format!("{}: {e}", path.display())))?;
                self.libpython = Some(lib);
            }
        }
        // SAFETY: loading an FMU binary runs its constructors, as in every FMI master.
        let lib = unsafe { Library::open(Some(&so), RTLD_NOW | RTLD_LOCAL) }.map_err(|e| {
            let hint = if python_fmu {
                format!(
                    " (a pythonfmu binary: libpython must be loaded globally first, {})",
                    self.python.see
                )
            } else {
                String::new()
            };
            cleanup(format!(
                "{}: cannot load {}: {e}{hint}",
                path.display(),
                so.display()
            ))
        })?;
        for name in REQUIRED {
            let symbol = format!("{name}\0");
            // SAFETY: only the address is read.
            match unsafe { lib.get::<*const c_void>(symbol.as_bytes()) } {
                Err(e) => {
                    return Err(cleanup(format!(
                        "{}: the FMU binary lacks {name}: {e}",
                        path.display()
                    )))
                }
                Ok(s) if s.is_null() => {
                    return Err(cleanup(format!("{}: {name} is a null pointer", path.display())))
                }
                Ok(_) => {}
            }
        }
        // SAFETY: FMI 2.0 fixes the signatures of the symbols (fmi-sys's bindings).
        let api = unsafe { Fmi2Binding::from_library(lib) }
            .map_err(|e| cleanup(format!("{}: cannot bind the FMI functions: {e}", path.display())))?;
        Ok(Fmu {
            path: path.to_path_buf(),
            dir,
            md,
            python: python_fmu,
            api,
        })
    }
}

/// An unpacked, loaded FMU (its folder is removed when it is dropped).
pub struct Fmu {
    /// The `.fmu` file.
    pub path: PathBuf,
    /// Where it was unpacked.
    pub dir: PathBuf,
    /// Its modelDescription.xml.
    pub md: ModelDescription,
    /// Exported by pythonfmu: it needs libpython, and it passes no message at all (not even
    /// the text of an error) to the logger unless logging is on.
    pub python: bool,
    /// The bound FMI 2.0 functions of its binary.
    pub api: Fmi2Binding,
}

impl Drop for Fmu {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

impl Fmu {
    /// Load with a [`Loader`] unpacking into `<temp>/fmu-host-…`.
    pub fn load(path: &Path) -> Result<Fmu, String> {
        Loader::new("fmu-host").load(path)
    }

    /// The variable named `name`; the error names the FMU.
    pub fn var(&self, name: &str) -> Result<&Variable, String> {
        self.md
            .variable(name)
            .ok_or_else(|| format!("{}: no variable named `{name}`", self.path.display()))
    }

    /// Value reference of the variable named `name` (panics when there is none: for
    /// callers that name variables in code).
    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).unwrap_or_else(|e| panic!("{e}")).vr
    }

    /// The `file:` URI of its resources folder.
    pub fn resources_uri(&self) -> String {
        format!("file://{}", self.dir.join("resources").display())
    }
}
