//! A co-simulation master in Rust for FMI 2.0 Co-Simulation FMUs: it loads the `.fmu`
//! files as any master would (through the shared host `fmu-host`, tests/host: unzip to a
//! temporary folder, `dlopen` the `binaries/linux64/<modelIdentifier>.so`, the FMI 2.0 CS
//! call sequence), connects them from an SSP file's `SystemStructure.ssd` or from a
//! connection table (CSV), steps them at a fixed communication step with a progress bar on
//! long runs, and writes every output to a CSV file.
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
//! FMUs exported by pythonfmu only load into a process that has libpython loaded with
//! `RTLD_GLOBAL`: for such an FMU the host loads the libpython of `--python` (see
//! `fmu_host::python`).
//!
//! Scheme (the same as `examples/cosim/mcc_cosim/master_fmpy.py` and libcosim's fixed-step
//! algorithm): in initialization mode the instances' outputs are passed on in instance
//! order; then every step all instances step from t_k = k·h with the inputs of the
//! previous exchange, outputs are read, recorded and passed on.
//!
//! Modules: `args` (command line), `system` (SSP / connection table), `cosim` (instances,
//! exchange, initialization, the loop), `record` (rows and CSV), `progress` (the bar).

mod args;
mod cosim;
mod progress;
mod record;
mod system;

use fmu_host::python::PythonChoice;
use fmu_host::{Fmu, Loader};
use progress::Progress;
use record::Recorder;
use std::process::ExitCode;
use std::time::Instant;
use system::System;

type Res<T> = Result<T, String>;

/// Load the FMU of every component, in instance order.
fn load(system: &System, loader: &mut Loader) -> Res<Vec<(String, Fmu)>> {
    let mut fmus = Vec::new();
    for (inst, path) in &system.components {
        if !path.is_file() {
            return Err(format!("{inst}: FMU {} does not exist", path.display()));
        }
        fmus.push((inst.clone(), loader.load(path)?));
    }
    Ok(fmus)
}

fn run() -> Res<()> {
    let args = args::parse()?;
    let t_start = Instant::now();
    let system = system::from_args(&args)?;
    let mut loader = Loader::new("rust_master");
    loader.python = PythonChoice {
        exe: args.python.clone(),
        how_to_choose: "pass --python /path/to/python3 (or set PYTHON)".into(),
        see: "see --python".into(),
    };
    let fmus = load(&system, &mut loader)?;
    let (mut ios, header) = cosim::build_io(&fmus, &system.connections)?;
    let n_steps = (args.stop / args.step).round() as usize;
    let h = args.step;
    let stop = n_steps as f64 * h;

    let t_init = Instant::now();
    let mut instances = cosim::instantiate(&fmus)?;
    // After the instantiation of the Python FMUs (which starts the interpreter); dropped
    // before the instances.
    let gil = match loader.libpython() {
        Some(py) => py.hold_gil()?,
        None => None,
    };
    let mut scratch = cosim::Scratch::default();
    cosim::initialize(&mut instances, &mut ios, &system, stop, &mut scratch)?;
    let mut recorder = Recorder::new(header, args.out.is_some(), n_steps + 1);
    cosim::read_all(&instances, &mut ios)?;
    recorder.record(0.0, &ios);
    cosim::write_all(&instances, &ios, &mut scratch)?;
    let progress = Progress::new(args.progress, n_steps)?;
    let t_loop = Instant::now();
    cosim::run(&instances, &mut ios, n_steps, h, &mut scratch, |step, t, ios| {
        recorder.record(t, ios);
        progress.stepped(step);
    })?;
    let loop_s = t_loop.elapsed().as_secs_f64();
    progress.finish();
    drop(gil);
    drop(instances);
    let init_s = t_loop.duration_since(t_init).as_secs_f64();
    let load_s = t_init.duration_since(t_start).as_secs_f64();

    let t_write = Instant::now();
    if let Some(out) = &args.out {
        recorder.write_csv(out)?;
    }
    let write_s = t_write.elapsed().as_secs_f64();
    let total_s = t_start.elapsed().as_secs_f64();
    println!(
        "rust_master: {} instances, {} connections, {n_steps} steps of {h} s = {stop} s simulated",
        fmus.len(),
        system.connections.len()
    );
    if let Some(py) = loader.libpython() {
        println!(
            "rust_master: libpython {} loaded with RTLD_GLOBAL",
            py.path.display()
        );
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

fn main() -> ExitCode {
    let code = match run() {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("rust_master: error: {e}");
            1
        }
    };
    // Leaves without the exit handlers when a pythonfmu binary was loaded (see there).
    fmu_host::python::exit(code)
}
