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

/// A serialized FMU state the fuzzer wrote (`tests/regressions/<file>`: its flags byte, then
/// the state), with its GUID replaced by `guid` and the frame (payload length, CRC-32)
/// recomputed, as a master writing a state would. A change of the state format fails at the
/// FMU's version check, loudly.
pub fn fuzzed_state(file: &str, guid: &str) -> Vec<u8> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/regressions")
        .join(file);
    let input = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut b = input[1..].to_vec();
    assert_eq!(&b[8..16], b"MCCoMFMU", "layout: frame, then the magic");
    let n = usize::from(b[17]);
    assert_eq!(n, guid.len(), "layout: a GUID of the same length");
    b[18..18 + n].copy_from_slice(guid.as_bytes());
    let len = (b.len() - 8) as u32;
    b[4..8].copy_from_slice(&len.to_le_bytes());
    let crc = crc32fast::hash(&b[4..]);
    b[..4].copy_from_slice(&crc.to_le_bytes());
    b
}
