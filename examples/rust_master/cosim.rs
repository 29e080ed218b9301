//! The co-simulation: instances, the data exchange between them, initialization and the
//! fixed-step loop.

use crate::system::{Connection, System};
use fmu_host::fmi2::fmi2ValueReference;
use fmu_host::{Causality, Fmu, Instance, LogEntry, Options, ValueType, Variable, WARNING};

type Res<T> = Result<T, String>;

/// Warnings go to stderr as they arrive; errors are kept for the error report.
fn warning_to_stderr(e: &LogEntry) {
    if e.status == WARNING {
        eprintln!("rust_master: warning from {}: {}", e.instance, e.message);
    }
}

/// Instantiate every FMU (instance names as given), terminated and freed when dropped.
pub fn instantiate<'a>(fmus: &'a [(String, Fmu)]) -> Res<Vec<Instance<'a>>> {
    fmus.iter()
        .map(|(name, fmu)| {
            let o = Options {
                // pythonfmu passes no message at all, not even the text of an error,
                // unless logging is on.
                logging_on: fmu.python,
                keep_from: WARNING,
                echo: Some(warning_to_stderr),
                terminate_on_drop: true,
                ..Options::new(fmu)
            };
            Instance::instantiate(fmu, name, &o).map_err(|logs| {
                format!(
                    "{name}: fmi2Instantiate of {} failed{}",
                    fmu.path.display(),
                    fmu_host::error_suffix(&logs)
                )
            })
        })
        .collect()
}

/// Outputs of one instance read every step, per type, and where they go.
pub struct Io {
    real_vr: Vec<fmi2ValueReference>,
    int_vr: Vec<fmi2ValueReference>,
    bool_vr: Vec<fmi2ValueReference>,
    pub real: Vec<f64>,
    pub int: Vec<i32>,
    pub bool_: Vec<i32>,
    /// Connected inputs of this instance per type: vr list and (source instance, index).
    in_real: (Vec<fmi2ValueReference>, Vec<(usize, usize)>),
    in_int: (Vec<fmi2ValueReference>, Vec<(usize, usize)>),
    in_bool: (Vec<fmi2ValueReference>, Vec<(usize, usize)>),
}

impl Io {
    /// Whether instance `k`'s outputs feed this instance.
    fn fed_by(&self, k: usize) -> bool {
        [&self.in_real.1, &self.in_int.1, &self.in_bool.1]
            .iter()
            .any(|v| v.iter().any(|&(s, _)| s == k))
    }
}

/// Outputs not recorded: wall-clock measurements are not reproducible.
const NOT_RECORDED: [&str; 2] = ["computeTime", "computeTimeMax"];

/// The exchange buffers of every instance and the CSV header (`time`, then per instance
/// its recorded outputs by type: Real, Integer, Boolean).
pub fn build_io(fmus: &[(String, Fmu)], connections: &[Connection]) -> Res<(Vec<Io>, Vec<String>)> {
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
            .filter(|v| v.causality == Causality::Output && !NOT_RECORDED.contains(&v.name.as_str()))
        {
            match v.ty {
                ValueType::Real => {
                    io.real_vr.push(v.vr);
                    n[0].push(v.name.clone());
                }
                ValueType::Integer => {
                    io.int_vr.push(v.vr);
                    n[1].push(v.name.clone());
                }
                ValueType::Boolean => {
                    io.bool_vr.push(v.vr);
                    n[2].push(v.name.clone());
                }
                ValueType::String => {}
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
        if src.causality != Causality::Output {
            return Err(format!("{what}: the source is {}, not an output", src.causality));
        }
        if dst.causality != Causality::Input {
            return Err(format!("{what}: the target is {}, not an input", dst.causality));
        }
        if src.ty != dst.ty {
            return Err(format!("{what}: types differ ({:?} -> {:?})", src.ty, dst.ty));
        }
        let slot = match src.ty {
            ValueType::Real => 0,
            ValueType::Integer => 1,
            ValueType::Boolean => 2,
            ValueType::String => return Err(format!("{what}: String connections are not supported")),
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

fn read_outputs(inst: &Instance, io: &mut Io) -> Res<()> {
    if !io.real_vr.is_empty() {
        inst.check("fmi2GetReal", inst.get_real_into(&io.real_vr, &mut io.real))?;
    }
    if !io.int_vr.is_empty() {
        inst.check("fmi2GetInteger", inst.get_integer_into(&io.int_vr, &mut io.int))?;
    }
    if !io.bool_vr.is_empty() {
        inst.check(
            "fmi2GetBoolean",
            inst.get_boolean_into(&io.bool_vr, &mut io.bool_),
        )?;
    }
    Ok(())
}

/// Scratch buffers of [`write_inputs`] (no allocation in the loop).
#[derive(Default)]
pub struct Scratch {
    real: Vec<f64>,
    int: Vec<i32>,
}

fn write_inputs(inst: &Instance, ios: &[Io], me: usize, scratch: &mut Scratch) -> Res<()> {
    let io = &ios[me];
    let (sr, si) = (&mut scratch.real, &mut scratch.int);
    if !io.in_real.0.is_empty() {
        sr.clear();
        sr.extend(io.in_real.1.iter().map(|&(s, k)| ios[s].real[k]));
        inst.check("fmi2SetReal", inst.set_reals(&io.in_real.0, sr))?;
    }
    if !io.in_int.0.is_empty() {
        si.clear();
        si.extend(io.in_int.1.iter().map(|&(s, k)| ios[s].int[k]));
        inst.check("fmi2SetInteger", inst.set_ints(&io.in_int.0, si))?;
    }
    if !io.in_bool.0.is_empty() {
        si.clear();
        si.extend(io.in_bool.1.iter().map(|&(s, k)| ios[s].bool_[k]));
        inst.check("fmi2SetBoolean", inst.set_bools(&io.in_bool.0, si))?;
    }
    Ok(())
}

/// Read every instance's outputs, in instance order.
pub fn read_all(instances: &[Instance], ios: &mut [Io]) -> Res<()> {
    for (inst, io) in instances.iter().zip(ios.iter_mut()) {
        read_outputs(inst, io)?;
    }
    Ok(())
}

/// Pass the last outputs on to every instance's connected inputs.
pub fn write_all(instances: &[Instance], ios: &[Io], scratch: &mut Scratch) -> Res<()> {
    for (k, inst) in instances.iter().enumerate() {
        write_inputs(inst, ios, k, scratch)?;
    }
    Ok(())
}

/// A parameter or input start value given as text, converted to the variable's type.
fn set_start(inst: &Instance, var: &Variable, text: &str) -> Res<()> {
    let bad = |what: &str| format!("{}.{} = {text:?}: not {what}", inst.name, var.name);
    let vr = [var.vr];
    let st = match var.ty {
        ValueType::Real => {
            let v: f64 = text.trim().parse().map_err(|_| bad("a number"))?;
            inst.set_reals(&vr, &[v])
        }
        ValueType::Integer => {
            let v: i32 = text.trim().parse().map_err(|_| bad("an integer"))?;
            inst.set_ints(&vr, &[v])
        }
        ValueType::Boolean => {
            let v = match text.trim() {
                "true" | "1" => 1,
                "false" | "0" => 0,
                _ => return Err(bad("a Boolean (true/false/1/0)")),
            };
            inst.set_bools(&vr, &[v])
        }
        ValueType::String => {
            if text.contains('\0') {
                return Err(bad("a string without NUL"));
            }
            inst.set_string_vr(var.vr, text)
        }
    };
    inst.check(&format!("setting {}", var.name), st)
}

/// Setup (start 0, `stop`), the start values of `system.params`, initialization mode in
/// which the outputs are passed on in instance order.
pub fn initialize(
    instances: &mut [Instance],
    ios: &mut [Io],
    system: &System,
    stop: f64,
    scratch: &mut Scratch,
) -> Res<()> {
    for i in instances.iter_mut() {
        let st = i.setup_experiment(0.0, Some(stop));
        i.check("fmi2SetupExperiment", st)?;
    }
    for (inst, var, value) in &system.params {
        let i = instances
            .iter()
            .find(|i| i.name == *inst)
            .ok_or_else(|| format!("--set/SSP parameter {inst}.{var}: no instance named {inst}"))?;
        let v = i.fmu.var(var)?;
        if v.causality != Causality::Parameter && v.causality != Causality::Input {
            return Err(format!(
                "{inst}.{var} is an {}, not a parameter or input",
                v.causality
            ));
        }
        set_start(i, v, value)?;
    }
    for i in instances.iter() {
        i.check("fmi2EnterInitializationMode", i.enter_init())?;
    }
    for k in 0..instances.len() {
        read_outputs(&instances[k], &mut ios[k])?;
        for (j, inst) in instances.iter().enumerate() {
            if ios[j].fed_by(k) {
                write_inputs(inst, ios, j, scratch)?;
            }
        }
    }
    for i in instances.iter() {
        i.check("fmi2ExitInitializationMode", i.exit_init())?;
    }
    Ok(())
}

/// `n_steps` steps of `h` from t = 0: every instance steps from t_k = k·h with the inputs
/// of the previous exchange, then outputs are read, handed to `each(step, t, ios)` (t =
/// the step's end: the caller records them) and passed on.
pub fn run(
    instances: &[Instance],
    ios: &mut [Io],
    n_steps: usize,
    h: f64,
    scratch: &mut Scratch,
    mut each: impl FnMut(usize, f64, &[Io]),
) -> Res<()> {
    for step in 0..n_steps {
        let t = step as f64 * h;
        for i in instances {
            i.check("fmi2DoStep", i.do_step_at(t, h))
                .map_err(|e| format!("at t = {t} s: {e}"))?;
        }
        read_all(instances, ios)?;
        each(step, (step + 1) as f64 * h, ios);
        write_all(instances, ios, scratch)?;
    }
    Ok(())
}
