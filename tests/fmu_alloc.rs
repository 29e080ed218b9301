//! `fmi2DoStep` (and the per-step `fmi2SetReal`/`fmi2GetReal`) do not heap-allocate after
//! initialization, QP cycles included, and add nothing to what the core's `Generator::step`
//! does. The exported functions are called through the rlib so that a counting
//! global allocator sees every allocation of the FMU glue and the core.

use fmi_sys::fmi2::*;
use multicontact_com::fmi::functions::*;
use multicontact_com::fmi::model_description::guid_of_built_in;
use multicontact_com::fmi::qp_status_code;
use multicontact_com::fmi::variables::{Causality, Table, VarType};
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Generator, StepInput};
use std::ffi::CString;

mod common;
use common::counting::{counted, Counting};

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A Co-Simulation instance of the built-in FMU (no logger, no resources), set up at t = 0
/// and in initialization mode. The callbacks are leaked: the FMU keeps a pointer to them
/// for the instance's life.
fn instance_in_init(name: &str) -> fmi2Component {
    let callbacks: &'static fmi2CallbackFunctions = Box::leak(Box::new(fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }));
    let name = CString::new(name).unwrap();
    let guid = CString::new(guid_of_built_in()).unwrap();
    // SAFETY: valid C strings and callbacks that outlive the instance.
    unsafe {
        let c = fmi2Instantiate(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status_fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
        c
    }
}

/// Allocations of `steps` communication steps through the C API, of the same control cycles
/// through the core's `Generator::step` with the same (zero) inputs, and how many of those
/// core cycles ran the QP.
fn allocations(steps: usize, sensing: bool) -> (usize, usize, usize) {
    let t = Table::get();
    let vrs = |c: Causality| -> Vec<u32> {
        t.variables()
            .iter()
            .filter(|v| v.causality == c && v.ty == VarType::Real)
            .map(|v| v.vr)
            .collect()
    };
    let (inputs, outputs) = (vrs(Causality::Input), vrs(Causality::Output));
    let dt = 0.005;
    let h_of = |k: usize| if k.is_multiple_of(10) { 4 } else { 1 };
    let fmu_allocs = unsafe {
        let c = instance_in_init("alloc");
        let vr = t
            .variables()
            .iter()
            .find(|v| v.name == "contactSensing")
            .unwrap()
            .vr;
        let flag: fmi2Boolean = sensing as fmi2Boolean;
        assert_eq!(fmi2SetBoolean(c, &vr, 1, &flag), fmi2Status_fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
        let mut time = 0.0;
        let mut out = vec![0.0; outputs.len()];
        let input = vec![0.0; inputs.len()];
        let mut statuses = Vec::with_capacity(3 * steps);
        let (_, n) = counted(|| {
            for k in 0..steps {
                statuses.push(fmi2SetReal(c, inputs.as_ptr(), inputs.len(), input.as_ptr()));
                // Mix one-cycle and multi-cycle communication steps.
                let h = h_of(k) as f64 * dt;
                statuses.push(fmi2DoStep(c, time, h, 1));
                time += h;
                statuses.push(fmi2GetReal(c, outputs.as_ptr(), outputs.len(), out.as_mut_ptr()));
            }
        });
        assert!(statuses.iter().all(|&s| s == fmi2Status_fmi2OK));
        assert!(out.iter().all(|v| v.is_finite()));
        fmi2FreeInstance(c);
        n
    };
    let mut g = Generator::new(Params::default(), Plan::default_plan()).unwrap();
    let input = StepInput {
        contact_sensing: sensing,
        ..StepInput::default()
    };
    let (mut core_allocs, mut qp_cycles) = (0, 0);
    for k in 0..steps {
        for _ in 0..h_of(k) {
            let (status, n) = counted(|| qp_status_code(&g.step(&input).unwrap().qp_status));
            core_allocs += n;
            qp_cycles += (status != 0) as usize;
        }
    }
    (fmu_allocs, core_allocs, qp_cycles)
}

#[test]
fn fmi_layer_adds_no_allocations_to_the_core() {
    // With contact sensing and no measured force every landing is missed and the QP runs
    // often: neither the core (active-set QP, fixed capacity) nor the FMI layer allocates.
    let (fmu, core, qp_cycles) = allocations(1500, true);
    assert!(
        qp_cycles > 100,
        "this run is meant to exercise the QP: {qp_cycles} QP cycles"
    );
    assert_eq!(
        (fmu, core),
        (0, 0),
        "heap allocations in {qp_cycles} QP cycles (FMU, core)"
    );
}

/// Planned contact timing over the default plan never needs the QP (see tests/no_alloc.rs),
/// so the whole call sequence must not allocate at all.
#[test]
fn do_step_does_not_allocate() {
    let (fmu, core, qp_cycles) = allocations(1500, false);
    assert_eq!(
        (fmu, core, qp_cycles),
        (0, 0, 0),
        "heap allocations during 1500 communication steps"
    );
}

/// A 60 s walk by velocity command through the C API (turns, command changes, stops and a
/// restart; `command.*` set every step): neither `fmi2SetInteger`/`fmi2SetReal`,
/// `fmi2DoStep` nor `fmi2GetReal` allocates, the generated phases included.
#[test]
fn command_walk_through_the_c_api_does_not_allocate() {
    let t = Table::get();
    let vr = |n: &str| t.by_name(n).unwrap().vr;
    let outputs: Vec<u32> = t
        .variables()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect();
    let (mode_vr, vel_vr) = (
        vr("command.mode"),
        [
            vr("command.velocity.x"),
            vr("command.velocity.y"),
            vr("command.yawRate"),
        ],
    );
    let script = |t: f64| -> (i32, [f64; 3]) {
        match t {
            t if t < 12.0 => (1, [0.2, 0.0, 0.3]),
            t if t < 20.0 => (1, [0.1, -0.05, -0.2]),
            t if t < 26.0 => (2, [0.0; 3]),
            t if t < 45.0 => (1, [-0.05, 0.05, 0.25]),
            _ => (2, [0.0; 3]),
        }
    };
    unsafe {
        let c = instance_in_init("alloc-command");
        let sensing = t.by_name("contactSensing").unwrap().vr;
        assert_eq!(fmi2SetBoolean(c, &sensing, 1, &0), fmi2Status_fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
        let mut out = vec![0.0; outputs.len()];
        let dt = 0.005;
        let steps = 12_000;
        let mut statuses = Vec::with_capacity(4 * steps);
        let (_, n) = counted(|| {
            for k in 0..steps {
                let time = k as f64 * dt;
                let (mode, v) = script(time);
                statuses.push(fmi2SetInteger(c, &mode_vr, 1, &mode));
                statuses.push(fmi2SetReal(c, vel_vr.as_ptr(), 3, v.as_ptr()));
                statuses.push(fmi2DoStep(c, time, dt, 1));
                statuses.push(fmi2GetReal(c, outputs.as_ptr(), outputs.len(), out.as_mut_ptr()));
            }
        });
        assert!(statuses.iter().all(|&s| s == fmi2Status_fmi2OK));
        let yaw = t.by_name("base.yaw").unwrap().vr;
        let mut psi = 0.0;
        assert_eq!(fmi2GetReal(c, &yaw, 1, &mut psi), fmi2Status_fmi2OK);
        fmi2FreeInstance(c);
        eprintln!("60 s command walk through the C API: {n} allocations, final base yaw {psi}");
        assert!(psi > 3.0, "the walk turned: {psi}");
        assert_eq!(n, 0, "{n} heap allocations in the command walk");
    }
}
