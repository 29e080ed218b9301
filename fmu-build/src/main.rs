//! `fmu-build`: packages the generator as an FMI 2.0 Co-Simulation FMU.
//!
//! Writes `modelDescription.xml` and `documentation/index.html` from the variable table,
//! builds the release cdylib unless `--lib` names one, and zips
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
//!
//! The cdylib is built for glibc 2.17, so the FMU also loads on distributions with an older
//! glibc than the build machine's (Ubuntu 20.04 has 2.31, RHEL 8 2.28; a binary linked on
//! this Debian 12 needs 2.34): `cargo-zigbuild zigbuild --release -p multicontact-com --lib --target
//! x86_64-unknown-linux-gnu.2.17`, which links with zig against glibc 2.17's symbol versions
//! and compiles fmi-sys's C part and its bindgen input with zig's headers, as maturin does for
//! manylinux wheels. The result lands in `<target dir>/x86_64-unknown-linux-gnu/release/`, one
//! directory reused by every build (tests, `.ci/test`, `.ci/main-job`), apart from the host's
//! `<target dir>/release/`, so neither invalidates the other. Finding cargo-zigbuild and zig:
//! see `zig.rs`; without them fmu-build stops with an error naming the install commands (it
//! never falls back to a non-portable binary). `--native` builds with the host toolchain
//! instead (`cargo build --release -p multicontact-com --lib`: needs the build machine's glibc
//! or newer), for development only.

use multicontact_com::fmi::model_description::{documentation_html, model_description_xml};
use multicontact_com::fmi::variables::Table;
use multicontact_com::fmi::MODEL_IDENTIFIER;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

// Parts of it are used only by tests/fmu_old_glibc.rs, which includes the file with #[path].
#[allow(dead_code)]
mod zig;

const USAGE: &str = "\
usage: cargo run -p fmu-build --release -- [OPTIONS]

Builds the FMI 2.0 Co-Simulation FMU MultiContactCoM.fmu.

options:
  --out PATH                  where to write the .fmu
                              (default: <target dir>/fmu/MultiContactCoM.fmu, target dir =
                              $CARGO_TARGET_DIR or <workspace>/target)
  --lib PATH                  use this shared library instead of building it
                              (default: cargo-zigbuild zigbuild --release -p multicontact-com
                              --lib --target x86_64-unknown-linux-gnu.2.17: glibc 2.17)
  --native                    build the library with the host toolchain instead (cargo build
                              --release -p multicontact-com --lib): it then needs this
                              machine's glibc or newer, so the FMU is NOT portable; for
                              development without cargo-zigbuild/zig
  --write-model-description   also write modelDescription/modelDescription.xml (the
                              committed copy) in the workspace
  --model-description-only    only write modelDescription/modelDescription.xml, no FMU
  -h, --help                  this text

cargo-zigbuild: $CARGO_ZIGBUILD, else <workspace>/.venv/bin/cargo-zigbuild, else PATH; zig:
the python beside it (its venv's ziglang) or cargo-zigbuild's own lookup. Install both with
    python3 -m venv .venv && .venv/bin/pip install -r fmu-build/requirements.txt

The path of the written .fmu is printed on stdout.";

struct Options {
    out: Option<PathBuf>,
    lib: Option<PathBuf>,
    native: bool,
    write_md: bool,
    md_only: bool,
}

fn parse(args: &[String]) -> Result<Option<Options>, String> {
    let mut o = Options {
        out: None,
        lib: None,
        native: false,
        write_md: false,
        md_only: false,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "-h" | "--help" => return Ok(None),
            "--out" => o.out = Some(it.next().ok_or("--out needs a path")?.into()),
            "--lib" => o.lib = Some(it.next().ok_or("--lib needs a path")?.into()),
            "--native" => o.native = true,
            "--write-model-description" => o.write_md = true,
            "--model-description-only" => o.md_only = true,
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    if o.native && o.lib.is_some() {
        return Err("--native and --lib exclude each other".into());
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

fn run_build(mut cmd: Command, what: &str) -> Result<(), String> {
    let status = cmd.status().map_err(|e| format!("cannot run {what}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{what} failed ({status})"))
    }
}

fn built(lib: PathBuf) -> Result<PathBuf, String> {
    if lib.is_file() {
        Ok(lib)
    } else {
        Err(format!("built library not found at {}", lib.display()))
    }
}

/// Build the release cdylib for glibc 2.17 with cargo-zigbuild and return its path.
fn build_library_portable() -> Result<PathBuf, String> {
    let ws = workspace_dir();
    let zig = zig::Zig::find(&ws).map_err(|e| {
        format!(
            "cannot build the portable (glibc 2.17) FMU binary: {e}\n\
             For development only, a binary for this machine's glibc (not portable): \
             cargo run --release -p fmu-build -- --native"
        )
    })?;
    let mut cmd = zig.command();
    cmd.arg("zigbuild")
        .arg("--manifest-path")
        .arg(ws.join("Cargo.toml"))
        .args([
            "--release",
            "-p",
            "multicontact-com",
            "--lib",
            "--target",
            zig::ZIG_TARGET,
        ])
        // Not the workspace root: zig 0.17 prints its include directories relative to the
        // working directory when they lie below it (a venv in the workspace), cargo-zigbuild
        // 0.24 hands them to bindgen as they are, and fmi-sys's build script, which runs in
        // fmi-sys's own directory, then fails with "'stddef.h' file not found".
        .current_dir(ws.join("fmu-build"));
    run_build(
        cmd,
        &format!(
            "{} zigbuild --release -p multicontact-com --lib --target {}",
            zig.cargo_zigbuild.display(),
            zig::ZIG_TARGET
        ),
    )?;
    built(
        target_dir()
            .join(zig::RUST_TARGET)
            .join("release")
            .join("libmulticontact_com.so"),
    )
}

/// Build the release cdylib with the host toolchain (`--native`) and return its path.
fn build_library_native() -> Result<PathBuf, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(&cargo);
    cmd.args(["build", "--release", "-p", "multicontact-com", "--lib"])
        .current_dir(workspace_dir());
    run_build(cmd, "cargo build --release -p multicontact-com --lib")?;
    eprintln!(
        "fmu-build: --native: the FMU binary is linked against this machine's glibc and does not load on older distributions (without --native it needs only glibc 2.17)"
    );
    built(target_dir().join("release").join("libmulticontact_com.so"))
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
        None if o.native => build_library_native()?,
        None => build_library_portable()?,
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
