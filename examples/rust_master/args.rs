//! The command line.

use std::path::{Path, PathBuf};

pub struct Args {
    pub ssp: Option<PathBuf>,
    pub generator: PathBuf,
    pub plant: PathBuf,
    pub connections: PathBuf,
    /// (instance, variable, value as text) of every `--set`.
    pub sets: Vec<(String, String, String)>,
    pub step: f64,
    pub stop: f64,
    /// `None`: `--out -`.
    pub out: Option<PathBuf>,
    pub python: String,
    pub progress: bool,
}

const USAGE: &str = "usage: rust_master [--ssp FILE | --generator FMU --plant FMU --connections CSV] \
[--set INST.VAR=VALUE]... [--step S] [--stop S] [--out CSV|-] [--python EXE] [--no-progress]";

/// Parse `std::env::args()`; `--help` prints the usage and exits.
pub fn parse() -> Result<Args, String> {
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
