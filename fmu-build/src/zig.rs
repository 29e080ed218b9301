//! Finding `cargo-zigbuild` and the zig compiler it drives, for the portable (glibc 2.17)
//! build of the FMU binary. Shared with `tests/fmu_old_glibc.rs` (`#[path]`), which builds its
//! loader with the same zig.
//!
//! Both come from PyPI: `pip install -r fmu-build/requirements.txt` installs `cargo-zigbuild`
//! (a prebuilt binary) and `ziglang` (the zig compiler as a Python package, run as
//! `python -m ziglang`) into one venv; `bash .ci/test` and `bash .ci/main-job` do it in `.venv`.
//!
//! Lookup, first hit wins:
//! 1. `cargo-zigbuild`: `$CARGO_ZIGBUILD` (a path or a command name), else
//!    `<workspace>/.venv/bin/cargo-zigbuild`, else `cargo-zigbuild` on `PATH`.
//! 2. zig: cargo-zigbuild's own rules (`$CARGO_ZIGBUILD_ZIG_PATH`, `$CARGO_ZIGBUILD_PYTHON_PATH`,
//!    `python3 -m ziglang`, `zig` on `PATH`); when neither variable is set and a `python3` sits
//!    beside the chosen `cargo-zigbuild` (its venv), that python is passed as
//!    `CARGO_ZIGBUILD_PYTHON_PATH`, so the venv's ziglang is used without activating the venv.
//!
//! [`Zig::find`] checks that zig answers (`cargo-zigbuild zig cc -- --version`) and otherwise
//! returns an error naming the install commands.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Rust target of the FMU binary, with the glibc version cargo-zigbuild links against.
pub const ZIG_TARGET: &str = "x86_64-unknown-linux-gnu.2.17";
/// The same target as cargo (and the target directory) name it.
pub const RUST_TARGET: &str = "x86_64-unknown-linux-gnu";
/// The same target as `zig cc -target` names it.
pub const ZIG_CC_TARGET: &str = "x86_64-linux-gnu.2.17";
/// Highest glibc symbol version the FMU binary may need (major, minor).
pub const MAX_GLIBC: (u32, u32) = (2, 17);

/// How to install the tools (part of every "not found" error).
pub const INSTALL_HINT: &str = "\
install cargo-zigbuild and zig (both from PyPI) into the project's venv:
    python3 -m venv .venv && .venv/bin/pip install -r fmu-build/requirements.txt
(`bash .ci/test` and `bash .ci/main-job` do this), or point $CARGO_ZIGBUILD at a
cargo-zigbuild (`cargo install cargo-zigbuild`) that finds zig (`pip install ziglang`)";

/// A `cargo-zigbuild` whose zig answered.
#[derive(Clone, Debug)]
pub struct Zig {
    /// The `cargo-zigbuild` executable.
    pub cargo_zigbuild: PathBuf,
    /// `CARGO_ZIGBUILD_PYTHON_PATH` to set for it (the venv's python), if any.
    pub python: Option<PathBuf>,
}

fn search_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

fn non_empty_env(name: &str) -> Option<OsString> {
    std::env::var_os(name).filter(|v| !v.is_empty())
}

impl Zig {
    /// Find `cargo-zigbuild` and check that it finds zig (see the module doc).
    pub fn find(workspace: &Path) -> Result<Zig, String> {
        let venv_bin = workspace.join(".venv").join("bin");
        let cargo_zigbuild = match non_empty_env("CARGO_ZIGBUILD") {
            Some(v) => {
                let p = PathBuf::from(&v);
                let (found, where_) = if p.components().count() > 1 {
                    (p.is_file().then_some(p), "no such file")
                } else {
                    (search_path(&p.to_string_lossy()), "not on PATH")
                };
                found.ok_or_else(|| {
                    format!(
                        "$CARGO_ZIGBUILD = `{}`: {where_}\n{INSTALL_HINT}",
                        v.to_string_lossy()
                    )
                })?
            }
            None => {
                let venv = venv_bin.join("cargo-zigbuild");
                if venv.is_file() {
                    venv
                } else {
                    search_path("cargo-zigbuild").ok_or_else(|| {
                        format!(
                            "cargo-zigbuild not found (looked at $CARGO_ZIGBUILD, {}, PATH)\n{INSTALL_HINT}",
                            venv.display()
                        )
                    })?
                }
            }
        };
        // Absolute: the build runs in another working directory.
        let cargo_zigbuild = std::path::absolute(&cargo_zigbuild).unwrap_or(cargo_zigbuild);
        let python = if non_empty_env("CARGO_ZIGBUILD_PYTHON_PATH").is_none()
            && non_empty_env("CARGO_ZIGBUILD_ZIG_PATH").is_none()
        {
            cargo_zigbuild
                .parent()
                .map(|d| d.join("python3"))
                .filter(|p| p.is_file())
        } else {
            None
        };
        let zig = Zig {
            cargo_zigbuild,
            python,
        };
        let probe = zig
            .command()
            .args(["zig", "cc", "--", "--version"])
            .stdin(Stdio::null())
            .output()
            .map_err(|e| format!("cannot run {}: {e}\n{INSTALL_HINT}", zig.cargo_zigbuild.display()))?;
        if !probe.status.success() {
            let python = match &zig.python {
                Some(p) => format!("{} -m ziglang", p.display()),
                None => {
                    "$CARGO_ZIGBUILD_ZIG_PATH, $CARGO_ZIGBUILD_PYTHON_PATH, python3 -m ziglang, zig".into()
                }
            };
            let why = String::from_utf8_lossy(&probe.stderr);
            let why = why.lines().next().unwrap_or("").trim();
            return Err(format!(
                "{} does not find zig (tried {python}): {why}\n{INSTALL_HINT}",
                zig.cargo_zigbuild.display()
            ));
        }
        Ok(zig)
    }

    /// `cargo-zigbuild` with its environment; add the subcommand and arguments.
    pub fn command(&self) -> Command {
        let mut c = Command::new(&self.cargo_zigbuild);
        if let Some(p) = &self.python {
            c.env("CARGO_ZIGBUILD_PYTHON_PATH", p);
        }
        c
    }

    /// `zig cc` for glibc 2.17 (`cargo-zigbuild zig cc -- -target x86_64-linux-gnu.2.17`);
    /// add the compiler arguments.
    pub fn cc(&self) -> Command {
        let mut c = self.command();
        c.args(["zig", "cc", "--", "-target", ZIG_CC_TARGET]);
        c
    }
}
