//! `fmu-build`: packages the generator as an FMI 2.0 Co-Simulation FMU.
//!
//! Writes `modelDescription.xml` and `documentation/index.html` from the variable table,
//! builds the release cdylib (`cargo build --release -p multicontact-com --lib`) unless
//! `--lib` names one, and zips
//!
//! ```text
//! modelDescription.xml
//! binaries/linux64/MultiContactCoM.so      (renamed from cargo's libmulticontact_com.so)
//! resources/default_plan.toml
//! documentation/index.html
//! ```
//!
//! into `<target dir>/fmu/MultiContactCoM.fmu` (or `--out`), and prints the path of the FMU.
//! The archive is reproducible (fixed timestamps and permissions).

use multicontact_com::fmi::model_description::{documentation_html, model_description_xml};
use multicontact_com::fmi::variables::Table;
use multicontact_com::fmi::MODEL_IDENTIFIER;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

const USAGE: &str = "\
usage: cargo run -p fmu-build --release -- [OPTIONS]

Builds the FMI 2.0 Co-Simulation FMU MultiContactCoM.fmu.

options:
  --out PATH                  where to write the .fmu
                              (default: <target dir>/fmu/MultiContactCoM.fmu, target dir =
                              $CARGO_TARGET_DIR or <workspace>/target)
  --lib PATH                  use this shared library instead of building it
                              (default: cargo build --release -p multicontact-com --lib)
  --write-model-description   also write modelDescription/modelDescription.xml (the
                              committed copy) in the workspace
  --model-description-only    only write modelDescription/modelDescription.xml, no FMU
  -h, --help                  this text

The path of the written .fmu is printed on stdout.";

struct Options {
    out: Option<PathBuf>,
    lib: Option<PathBuf>,
    write_md: bool,
    md_only: bool,
}

fn parse(args: &[String]) -> Result<Option<Options>, String> {
    let mut o = Options {
        out: None,
        lib: None,
        write_md: false,
        md_only: false,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "-h" | "--help" => return Ok(None),
            "--out" => o.out = Some(it.next().ok_or("--out needs a path")?.into()),
            "--lib" => o.lib = Some(it.next().ok_or("--lib needs a path")?.into()),
            "--write-model-description" => o.write_md = true,
            "--model-description-only" => o.md_only = true,
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    Ok(Some(o))
}

fn workspace_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => {
            let d = PathBuf::from(d);
            if d.is_relative() {
                workspace_dir().join(d)
            } else {
                d
            }
        }
        _ => workspace_dir().join("target"),
    }
}

/// Build the release cdylib and return its path.
fn build_library() -> Result<PathBuf, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(&cargo)
        .args(["build", "--release", "-p", "multicontact-com", "--lib"])
        .current_dir(workspace_dir())
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!(
            "cargo build --release -p multicontact-com --lib failed ({status})"
        ));
    }
    let lib = target_dir().join("release").join("libmulticontact_com.so");
    if lib.is_file() {
        Ok(lib)
    } else {
        Err(format!("built library not found at {}", lib.display()))
    }
}

fn write_committed_model_description(xml: &str) -> Result<PathBuf, String> {
    let dir = workspace_dir().join("modelDescription");
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let path = dir.join("modelDescription.xml");
    std::fs::write(&path, xml).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path)
}

fn zip_fmu(out: &Path, entries: &[(String, Vec<u8>, u32)]) -> Result<(), String> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let tmp = out.with_extension("fmu.part");
    let file = std::fs::File::create(&tmp).map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
    let mut z = ZipWriter::new(file);
    for (name, data, mode) in entries {
        let opts = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(*mode);
        z.start_file(name.as_str(), opts)
            .map_err(|e| format!("zip {name}: {e}"))?;
        z.write_all(data).map_err(|e| format!("zip {name}: {e}"))?;
    }
    z.finish().map_err(|e| format!("zip: {e}"))?;
    std::fs::rename(&tmp, out).map_err(|e| format!("cannot move the FMU to {}: {e}", out.display()))?;
    Ok(())
}

fn run(o: Options) -> Result<(), String> {
    let table = Table::get();
    let xml = model_description_xml(table).map_err(|e| format!("modelDescription.xml: {e}"))?;
    if o.write_md || o.md_only {
        let p = write_committed_model_description(&xml)?;
        eprintln!("wrote {}", p.display());
        if o.md_only {
            return Ok(());
        }
    }
    let lib = match o.lib {
        Some(l) => l,
        None => build_library()?,
    };
    let so = std::fs::read(&lib).map_err(|e| format!("cannot read {}: {e}", lib.display()))?;
    let plan_path = workspace_dir().join("resources").join("default_plan.toml");
    let plan = std::fs::read(&plan_path).map_err(|e| format!("cannot read {}: {e}", plan_path.display()))?;
    let entries = vec![
        ("modelDescription.xml".to_string(), xml.into_bytes(), 0o644),
        (format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), so, 0o755),
        ("resources/default_plan.toml".to_string(), plan, 0o644),
        (
            "documentation/index.html".to_string(),
            documentation_html(table).into_bytes(),
            0o644,
        ),
    ];
    let out = o
        .out
        .unwrap_or_else(|| target_dir().join("fmu").join(format!("{MODEL_IDENTIFIER}.fmu")));
    zip_fmu(&out, &entries)?;
    let shown = out.canonicalize().unwrap_or(out);
    println!("{}", shown.display());
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match parse(&args) {
        Ok(None) => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        Ok(Some(o)) => match run(o) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("fmu-build: {e}");
                ExitCode::FAILURE
            }
        },
        Err(e) => {
            eprintln!("fmu-build: {e}\n\n{USAGE}");
            ExitCode::from(2)
        }
    }
}
