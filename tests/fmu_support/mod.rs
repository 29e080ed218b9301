//! The project's FMU under test on the shared FMI host (`tests/host`, crate `fmu-host`),
//! and the helpers that need the crate's variable table.
//!
//! Reuse from a bench: `#[path = "../tests/fmu_support/mod.rs"] mod fmu_support;` then
//! `let fmu = fmu_support::Fmu::get(); let mut s = fmu_support::Slave::new(fmu, "b", false);`
//! `s.init(0.0); s.do_step_at(t, h);`.
//!
//! The FMU comes from `$MULTICONTACT_FMU` when set (used as is); otherwise
//! `cargo run --release -p fmu-build -- --out <target>/fmu/MultiContactCoM.fmu` is run once
//! per process (a no-op when nothing changed) so the tests never see a stale binary.

#![allow(dead_code)]

use fmu_host::fmi2::{fmi2Component, fmi2FMUstate, fmi2Type};
#[allow(unused_imports)]
pub use fmu_host::{LogEntry, ERROR, OK};
use multicontact_com::fmi::variables::{Binding, Causality, Table, VarType, Variable};
use multicontact_com::generator::Output;
use std::ops::{Deref, DerefMut};
use std::path::PathBuf;
use std::sync::OnceLock;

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

/// The FMU under test, built, unzipped and loaded once per process.
pub struct Fmu(fmu_host::Fmu);

impl Fmu {
    /// The loaded FMU (built on first use).
    pub fn get() -> &'static Fmu {
        static FMU: OnceLock<Fmu> = OnceLock::new();
        FMU.get_or_init(|| {
            let path = fmu_path();
            Fmu(fmu_host::Loader::new("mccom-fmu-test")
                .load(&path)
                .unwrap_or_else(|e| panic!("{e}")))
        })
    }
}

impl Deref for Fmu {
    type Target = fmu_host::Fmu;
    fn deref(&self) -> &fmu_host::Fmu {
        &self.0
    }
}

/// Value reference of the variable named `name` (from the FMU's modelDescription.xml).
pub fn vr(name: &str) -> u32 {
    Fmu::get().vr(name)
}

/// An instance of the FMU under test; everything of [`fmu_host::Instance`] plus the
/// asserting helpers of the tests.
pub struct Slave(fmu_host::Instance<'static>);

impl Deref for Slave {
    type Target = fmu_host::Instance<'static>;
    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

impl DerefMut for Slave {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut self.0
    }
}

impl Slave {
    /// Instantiate with the FMU's own GUID and resources.
    pub fn new(fmu: &'static Fmu, name: &str, logging_on: bool) -> Slave {
        let o = fmu_host::Options {
            logging_on,
            ..fmu_host::Options::new(fmu)
        };
        fmu_host::Instance::instantiate(fmu, name, &o)
            .map(Slave)
            .unwrap_or_else(|logs| panic!("fmi2Instantiate failed: {logs:?}"))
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
        let o = fmu_host::Options {
            guid: guid.to_string(),
            resources_uri: resources.map(str::to_string),
            fmu_type,
            logging_on,
            ..fmu_host::Options::new(fmu)
        };
        fmu_host::Instance::instantiate(fmu, name, &o)
            .map(Slave)
            .map_err(|logs| (std::ptr::null_mut(), logs))
    }

    /// `fmi2SetupExperiment(start)` without tolerance and stop time.
    pub fn setup(&mut self, start: f64) -> fmu_host::fmi2::fmi2Status {
        self.0.setup_experiment(start, None)
    }

    /// Setup, enter and exit initialization; panics unless all OK.
    pub fn init(&mut self, start: f64) {
        assert_eq!(self.setup(start), OK, "{:?}", self.logs());
        assert_eq!(self.enter_init(), OK, "{:?}", self.logs());
        assert_eq!(self.exit_init(), OK, "{:?}", self.logs());
    }

    /// One Real by name (panics unless OK).
    pub fn real(&self, name: &str) -> f64 {
        let (s, v) = self.get_real(name);
        assert_eq!(s, OK, "get {name}: {:?}", self.logs());
        v
    }

    /// The last error message logged (and clears the log).
    pub fn take_error(&self) -> Option<String> {
        self.take_errors().pop().map(|e| e.message)
    }

    /// Serialize a state (panics unless OK).
    pub fn serialize(&self, state: fmi2FMUstate) -> Vec<u8> {
        self.serialize_state(state)
            .unwrap_or_else(|s| panic!("serialize: status {s}: {:?}", self.logs()))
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

fn is_compared_output(v: &Variable) -> bool {
    v.causality == Causality::Output && !matches!(v.binding, Binding::ComputeTime | Binding::ComputeTimeMax)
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

/// The serialized current state of `s` with the reals at `edits` (paths of field names into
/// the decoded model, as `first_non_finite` names them: `generator.short[1].state[0]`)
/// replaced: a forged state with a valid frame, as a master or a tool could write it. Done
/// on the decoded model, so it follows the state format.
pub fn forged_state(s: &Slave, edits: &[(&str, f64)]) -> Vec<u8> {
    use multicontact_com::fmi::{model::Model, snapshot};
    use serde::Deserialize;
    use serde_value::Value;
    fn at<'v>(v: &'v mut Value, path: &str) -> Option<&'v mut Value> {
        match v {
            Value::Option(Some(b)) | Value::Newtype(b) => return at(b, path),
            _ if path.is_empty() => return Some(v),
            _ => {}
        }
        let path = path.strip_prefix('.').unwrap_or(path);
        match v {
            Value::Seq(items) => {
                let r = path.strip_prefix('[')?;
                let e = r.find(']')?;
                at(items.get_mut(r[..e].parse::<usize>().ok()?)?, &r[e + 1..])
            }
            Value::Map(m) => {
                let e = path.find(['.', '[']).unwrap_or(path.len());
                at(m.get_mut(&Value::String(path[..e].to_string()))?, &path[e..])
            }
            _ => None,
        }
    }
    let guid = s.fmu.md.guid.clone();
    let mut st = std::ptr::null_mut();
    assert_eq!(s.get_state(&mut st), OK);
    let bytes = s.serialize(st);
    assert_eq!(s.free_state(&mut st), OK);
    let model: Model = snapshot::decode(&guid, &bytes).expect("the FMU's own state decodes");
    let mut v = serde_value::to_value(&model).expect("to a value");
    for (path, x) in edits {
        match at(&mut v, path) {
            Some(r @ Value::F64(_)) => *r = Value::F64(*x),
            other => panic!("{path} is not a real of the state: {other:?}"),
        }
    }
    let model = Model::deserialize(v).expect("the edited model");
    let mut out = vec![0; snapshot::encoded_len(&guid, &model).expect("size")];
    snapshot::encode(&guid, &model, &mut out).expect("encode");
    out
}

/// A slave 10 cycles into the default walk with an ideal plant.
pub fn walked_10(name: &str) -> Slave {
    let mut s = Slave::new(Fmu::get(), name, false);
    s.init(0.0);
    for _ in 0..10 {
        s.feed_back_wrench();
        assert_eq!(s.step(0.005), OK);
    }
    s
}

/// Deserialize `bytes` (a forged state of `s`): it must be refused with a logged error
/// containing every one of `expect`, leave the outputs bit-identical and the instance
/// stepping on. Returns the message.
pub fn assert_state_refused(s: &mut Slave, bytes: &[u8], expect: &[&str]) -> String {
    let before = s.snapshot();
    let (status, st) = s.deserialize(bytes);
    assert_eq!(status, ERROR, "the forged state was accepted");
    assert!(st.is_null());
    let msg = s.take_error().expect("the refusal is logged");
    for e in expect {
        assert!(msg.contains(e), "the message does not say {e:?}: {msg}");
    }
    assert_eq!(s.snapshot(), before, "a refused state changed the outputs");
    s.feed_back_wrench();
    assert_eq!(s.step(0.005), OK, "{:?}", s.logs());
    msg
}

/// The cdylib cargo built with the host toolchain for this test run
/// (`<target>/<profile>/deps/libmulticontact_com.so`, beside the test executable). Cargo
/// copies it up to `<target>/<profile>/` only for `cargo build`, not when the library is
/// built as the tests' dependency: a clean clone running only `cargo test` has no copy
/// there (the CI failure of stop 14).
pub fn native_cdylib() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let deps = exe.parent().expect("test executable in <target>/<profile>/deps");
    let so = deps.join("libmulticontact_com.so");
    assert!(
        so.is_file(),
        "{} not found: cargo builds the cdylib with the tests",
        so.display()
    );
    so
}
