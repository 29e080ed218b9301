//! The FMU driven through its C API as a master would: unzip the built `.fmu`, load the
//! shared library with `libloading`, run the full call sequence; outputs equal the core's
//! own `Generator::step` bit for bit; bad calls return fmi2Error with a logged message and
//! never crash.

mod fmu_support;

use fmi_sys::fmi2::*;
use fmu_support::{core_feedback, core_snapshot, vr, Fmu, Slave, ERROR, OK};
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Generator, StepInput};
use std::ffi::CString;

const DT: f64 = 0.005;

fn core() -> Generator {
    Generator::new(Params::default(), Plan::default_plan()).expect("default generator")
}

fn sensing_input() -> StepInput {
    StepInput {
        contact_sensing: true,
        ..StepInput::default()
    }
}

fn has_log(s: &Slave, needles: &[&str]) -> bool {
    s.logs()
        .iter()
        .any(|e| e.status == ERROR && needles.iter().all(|n| e.message.contains(n)))
}

#[test]
fn every_fmi2_function_is_exported() {
    let fmu = Fmu::get();
    let so = fmu.dir.join("binaries/linux64/MultiContactCoM.so");
    let lib = unsafe { libloading::Library::new(&so) }.unwrap();
    let names = fmu_host::FMI2_FUNCTIONS;
    for n in names {
        let sym = unsafe { lib.get::<*const std::ffi::c_void>(n.as_bytes()) };
        assert!(sym.is_ok(), "{n} is not exported");
    }
    let v = unsafe { std::ffi::CStr::from_ptr(fmu.api.fmi2GetVersion()) };
    assert_eq!(v.to_str().unwrap(), "2.0");
    let p = unsafe { std::ffi::CStr::from_ptr(fmu.api.fmi2GetTypesPlatform()) };
    assert_eq!(p.to_str().unwrap(), "default");
    assert_eq!(
        fmu.md.guid,
        multicontact_com::fmi::model_description::guid_of_built_in(),
        "FMU is stale"
    );
}

/// Closed loop with an ideal plant (measured wrench = last reference wrench), one control
/// cycle per communication step, over the whole default plan.
#[test]
fn full_run_equals_core_bit_for_bit() {
    let mut s = Slave::new(Fmu::get(), "full", false);
    s.init(0.0);
    let mut g = core();
    let mut input = sensing_input();
    assert_eq!(s.snapshot(), core_snapshot(g.output()), "initial outputs");
    let cycles = (Plan::default_plan().nominal_duration() / DT).ceil() as usize;
    for k in 0..cycles {
        s.feed_back_wrench();
        assert_eq!(s.step(DT), OK, "{:?}", s.logs());
        core_feedback(&g.output().clone(), &mut input);
        g.step(&input).expect("core step");
        assert_eq!(s.snapshot(), core_snapshot(g.output()), "cycle {}", k + 1);
    }
    assert!(s.real("com.x") > 1.0, "the default plan walks forward");
    assert!(s.real("computeTime") >= 0.0);
    assert_eq!(s.terminate(), OK);
    assert!(
        s.logs().is_empty(),
        "nothing logged with logging off: {:?}",
        s.logs()
    );
}

/// Variable communication steps: every grid point in (t, t+h] runs, inputs held.
#[test]
fn variable_step_sizes_run_the_cycles_on_the_grid() {
    let mut s = Slave::new(Fmu::get(), "var", false);
    s.init(10.0);
    let mut g = core();
    let mut input = sensing_input();
    let hs = [
        DT,
        3.0 * DT,
        0.5 * DT,
        0.5 * DT,
        2.5 * DT,
        0.5 * DT,
        7.0 * DT,
        0.3 * DT,
        0.7 * DT,
        0.25 * DT,
    ];
    let mut t = 10.0;
    let mut k: u64 = 0;
    for round in 0..40 {
        for h in hs {
            s.feed_back_wrench();
            let before = s.snapshot();
            assert_eq!(s.do_step_at(t, h), OK, "{:?}", s.logs());
            t += h;
            let target = ((t - 10.0) / DT + 1e-6).floor() as u64;
            core_feedback(&g.output().clone(), &mut input);
            let ran = target - k;
            while k < target {
                g.step(&input).unwrap();
                k += 1;
            }
            let after = s.snapshot();
            assert_eq!(after, core_snapshot(g.output()), "round {round} h {h}");
            if ran == 0 {
                assert_eq!(after, before, "no cycle in the step: outputs hold");
            }
        }
    }
    assert!(k > 400);
}

#[test]
fn fmu_state_rollback_is_bit_exact() {
    let mut s = Slave::new(Fmu::get(), "state", false);
    s.init(0.0);
    let run = |s: &mut Slave, n: usize| -> Vec<Vec<u64>> {
        (0..n)
            .map(|_| {
                s.feed_back_wrench();
                assert_eq!(s.step(DT), OK);
                s.snapshot()
            })
            .collect()
    };
    run(&mut s, 300);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(s.get_state(&mut st), OK);
    assert!(!st.is_null());
    let t0 = s.time;
    let a = run(&mut s, 200);

    // Restore and re-run.
    assert_eq!(s.set_state(st), OK);
    s.time = t0;
    assert_eq!(run(&mut s, 200), a, "restore + step reproduces the run");

    // Serialize, deserialize, restore.
    let bytes = s.serialize(st);
    assert!(bytes.len() > 1000);
    let (ds, st2) = s.deserialize(&bytes);
    assert_eq!(ds, OK, "{:?}", s.logs());
    assert_eq!(s.serialize(st2), bytes, "serialization round-trips");
    assert_eq!(s.set_state(st2), OK);
    s.time = t0;
    assert_eq!(run(&mut s, 200), a, "deserialized state reproduces the run");

    // Overwrite an existing state in place.
    let slot_before = st;
    assert_eq!(s.get_state(&mut st), OK);
    assert_eq!(st, slot_before, "existing state reused");
    let t1 = s.time;
    let b = run(&mut s, 50);
    assert_eq!(s.set_state(st), OK);
    s.time = t1;
    assert_eq!(run(&mut s, 50), b);

    // Bad serialized data and bad buffers.
    let (ds, bad) = s.deserialize(&bytes[..bytes.len() / 2]);
    assert_eq!((ds, bad.is_null()), (ERROR, true));
    assert!(s.take_error().unwrap().contains("fmi2DeSerializeFMUstate"));
    let mut garbage = bytes.clone();
    garbage[0] ^= 0xff;
    assert_eq!(s.deserialize(&garbage).0, ERROR);
    let mut small = vec![0u8; 8];
    let api = &s.fmu.api;
    assert_eq!(
        unsafe { api.fmi2SerializeFMUstate(s.c, st, small.as_mut_ptr().cast(), small.len()) },
        ERROR
    );
    assert_eq!(s.set_state(std::ptr::null_mut()), ERROR);

    assert_eq!(s.free_state(&mut st), OK);
    assert!(st.is_null());
    let mut st2 = st2;
    assert_eq!(s.free_state(&mut st2), OK);
    assert_eq!(s.free_state(&mut st2), OK, "freeing NULL is fine");
}

#[test]
fn reset_and_rerun_equals_the_first_run() {
    let mut s = Slave::new(Fmu::get(), "reset", false);
    let mut runs = Vec::new();
    for _ in 0..2 {
        s.init(0.0);
        assert_eq!(s.set_real("modification.comHeightOffset", -0.02), OK);
        let mut snaps = Vec::new();
        for _ in 0..400 {
            s.feed_back_wrench();
            assert_eq!(s.step(DT), OK);
            snaps.push(s.snapshot());
        }
        runs.push(snaps);
        assert_eq!(s.terminate(), OK);
        assert_eq!(s.reset(), OK);
        // Back in Instantiated: getters are illegal again and inputs are at their start.
        assert_eq!(s.get_reals(&[vr("com.x")]).0, ERROR);
    }
    assert_eq!(runs[0], runs[1]);
}

#[test]
fn illegal_call_order_is_refused_and_logged() {
    let mut s = Slave::new(Fmu::get(), "order", false);
    assert_eq!(s.do_step_at(0.0, DT), ERROR);
    assert!(
        has_log(&s, &["fmi2DoStep", "illegal call sequence", "Instantiated"]),
        "{:?}",
        s.logs()
    );
    assert_eq!(s.get_reals(&[vr("com.x")]).0, ERROR);
    assert!(has_log(&s, &["fmi2GetReal", "Instantiated"]));
    assert_eq!(s.exit_init(), ERROR);
    assert_eq!(s.terminate(), ERROR);
    s.clear_logs();
    // The refused calls changed nothing: the normal sequence works.
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    assert_eq!(s.setup(0.0), ERROR);
    assert!(has_log(&s, &["fmi2SetupExperiment", "InitializationMode"]));
    assert_eq!(s.enter_init(), ERROR);
    assert_eq!(s.exit_init(), OK);
    assert_eq!(s.exit_init(), ERROR);
    assert!(has_log(&s, &["fmi2ExitInitializationMode", "StepComplete"]));
    let mut v = 0.0;
    let api = &s.fmu.api;
    assert_eq!(unsafe { api.fmi2CancelStep(s.c) }, ERROR);
    assert_eq!(
        unsafe { api.fmi2GetRealStatus(s.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut v) },
        OK
    );
    assert_eq!(s.step(DT), OK);
    assert_eq!(s.terminate(), OK);
    assert_eq!(s.do_step_at(s.time, DT), ERROR);
    assert!(has_log(&s, &["fmi2DoStep", "Terminated"]));
    assert_eq!(s.set_real("modification.comHeightOffset", 0.1), ERROR);
    assert_eq!(
        s.get_reals(&[vr("com.x")]).0,
        OK,
        "getters stay legal after terminate"
    );
    assert!(s.logs().iter().all(|e| e.format_ok && e.instance == "order"));
}

#[test]
fn null_pointers_unknown_references_and_bad_nvr_are_errors() {
    let fmu = Fmu::get();
    let api = &fmu.api;
    let null: fmi2Component = std::ptr::null_mut();
    let r = [vr("com.x")];
    let mut x = [0.0f64];
    unsafe {
        assert_eq!(api.fmi2DoStep(null, 0.0, DT, 1), ERROR);
        assert_eq!(api.fmi2GetReal(null, r.as_ptr(), 1, x.as_mut_ptr()), ERROR);
        assert_eq!(api.fmi2SetReal(null, r.as_ptr(), 1, x.as_ptr()), ERROR);
        assert_eq!(api.fmi2ExitInitializationMode(null), ERROR);
        assert_eq!(api.fmi2Reset(null), ERROR);
        assert_eq!(api.fmi2SetTime(null, 0.0), ERROR);
        api.fmi2FreeInstance(null);
        // No callbacks, wrong GUID, wrong type, no name: no instance.
        let (n, g) = (
            CString::new("x").unwrap(),
            CString::new(fmu.md.guid.as_str()).unwrap(),
        );
        assert!(api
            .fmi2Instantiate(
                n.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                g.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0
            )
            .is_null());
        // A non-instance pointer is refused (its first word is not the instance tag).
        let mut fake = [0u64; 32];
        assert_eq!(api.fmi2Terminate(fake.as_mut_ptr().cast()), ERROR);
    }
    let e = Slave::try_new(
        fmu,
        "g",
        "{00000000-0000-0000-0000-000000000000}",
        None,
        fmi2Type_fmi2CoSimulation,
        false,
    )
    .err()
    .unwrap();
    assert!(e.1.iter().any(|l| l.message.contains("fmuGUID")), "{:?}", e.1);
    let e = Slave::try_new(fmu, "me", &fmu.md.guid, None, fmi2Type_fmi2ModelExchange, false)
        .err()
        .unwrap();
    assert!(
        e.1.iter().any(|l| l.message.contains("Co-Simulation only")),
        "{:?}",
        e.1
    );

    let mut s = Slave::new(fmu, "args", false);
    s.init(0.0);
    unsafe {
        assert_eq!(api.fmi2GetReal(s.c, std::ptr::null(), 2, x.as_mut_ptr()), ERROR);
        assert!(s.take_error().unwrap().contains("argument `vr` is NULL"));
        assert_eq!(api.fmi2GetReal(s.c, r.as_ptr(), 1, std::ptr::null_mut()), ERROR);
        assert!(s.take_error().unwrap().contains("argument `value` is NULL"));
        assert_eq!(
            api.fmi2GetReal(s.c, std::ptr::null(), 0, std::ptr::null_mut()),
            OK,
            "nvr = 0 needs no arrays"
        );
        assert_eq!(api.fmi2GetReal(s.c, r.as_ptr(), 1 << 20, x.as_mut_ptr()), ERROR);
        assert!(s.take_error().unwrap().contains("nvr"));
        assert_eq!(api.fmi2SetString(s.c, r.as_ptr(), 1, std::ptr::null()), ERROR);
        let nulls = [std::ptr::null::<std::ffi::c_char>()];
        let pr = [vr("plan")];
        assert_eq!(api.fmi2SetString(s.c, pr.as_ptr(), 1, nulls.as_ptr()), ERROR);
        assert!(s.take_error().unwrap().contains("value[0]"));
        let mut st: fmi2Status = 0;
        assert_eq!(
            api.fmi2GetStatus(s.c, fmi2StatusKind_fmi2DoStepStatus, &mut st),
            ERROR
        );
        assert_eq!(
            api.fmi2GetRealStatus(s.c, fmi2StatusKind_fmi2LastSuccessfulTime, std::ptr::null_mut()),
            ERROR
        );
        let mut term: fmi2Boolean = 1;
        assert_eq!(
            api.fmi2GetBooleanStatus(s.c, fmi2StatusKind_fmi2Terminated, &mut term),
            OK
        );
        assert_eq!(term, 0);
        let cats = [std::ptr::null::<std::ffi::c_char>()];
        assert_eq!(api.fmi2SetDebugLogging(s.c, 1, 1, cats.as_ptr()), ERROR);
        assert_eq!(api.fmi2GetFMUstate(s.c, std::ptr::null_mut()), ERROR);
    }
    for bad in [9999u32, 0, 4096, u32::MAX] {
        assert_eq!(s.get_reals(&[bad]).0, ERROR);
        assert!(s
            .take_error()
            .unwrap()
            .contains(&format!("unknown value reference {bad}")));
    }
    assert_eq!(
        s.get_reals(&[vr("phase")]).0,
        ERROR,
        "Integer VR through fmi2GetReal"
    );
    assert!(s.take_error().unwrap().contains("`phase`"));
    assert_eq!(s.get_ints(&[vr("com.x")]).0, ERROR);
    assert_eq!(s.set_real("com.x", 1.0), ERROR);
    assert!(s.take_error().unwrap().contains("output"));
    assert_eq!(s.set_real("mass", 70.0), ERROR);
    assert!(s.take_error().unwrap().contains("`mass` is fixed"));
    // Model Exchange functions and unsupported derivatives are refused with a message.
    unsafe {
        assert_eq!(api.fmi2SetTime(s.c, 0.0), ERROR);
        assert!(s.take_error().unwrap().contains("Model Exchange"));
        let mut ev = fmi2EventInfo::default();
        assert_eq!(api.fmi2NewDiscreteStates(s.c, &mut ev), ERROR);
        assert_eq!(api.fmi2GetDerivatives(s.c, x.as_mut_ptr(), 1), ERROR);
        let o = [0];
        assert_eq!(
            api.fmi2GetRealOutputDerivatives(s.c, r.as_ptr(), 1, o.as_ptr(), x.as_mut_ptr()),
            ERROR
        );
        assert!(s.take_error().unwrap().contains("maxOutputDerivativeOrder"));
        let mut d = [0.0];
        assert_eq!(
            api.fmi2GetDirectionalDerivative(s.c, r.as_ptr(), 1, r.as_ptr(), 1, x.as_ptr(), d.as_mut_ptr()),
            ERROR
        );
    }
    // A batch with one bad VR changes nothing.
    let before = s.real("modification.comHeightOffset");
    assert_eq!(
        s.set_reals(&[vr("modification.comHeightOffset"), 9999], &[0.05, 1.0]),
        ERROR
    );
    assert_eq!(s.real("modification.comHeightOffset").to_bits(), before.to_bits());
    // Still fully usable.
    assert_eq!(s.step(DT), OK);
}

fn init_error(setup: impl FnOnce(&mut Slave), needles: &[&str]) {
    let mut s = Slave::new(Fmu::get(), "bad", false);
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    setup(&mut s);
    assert_eq!(s.exit_init(), ERROR);
    let msg = s.take_error().expect("an error message");
    for n in needles {
        assert!(msg.contains(n), "`{msg}` lacks `{n}`");
    }
    assert!(msg.contains("fmi2ExitInitializationMode"), "{msg}");
    // Usable after reset.
    assert_eq!(s.reset(), OK);
    s.init(0.0);
    assert_eq!(s.step(DT), OK);
}

#[test]
fn bad_parameters_fail_at_exit_initialization_mode() {
    init_error(|s| assert_eq!(s.set_real("mass", -1.0), OK), &["`mass`", "-1"]);
    init_error(|s| assert_eq!(s.set_real("mass", 0.0), OK), &["`mass`"]);
    init_error(|s| assert_eq!(s.set_real("dt", 0.0), OK), &["`dt`"]);
    init_error(|s| assert_eq!(s.set_real("dt", -0.005), OK), &["`dt`"]);
    init_error(
        |s| assert_eq!(s.set_real("previewTime", 1.6012), OK),
        &["`previewTime`", "multiple"],
    );
    init_error(
        |s| assert_eq!(s.set_real("shortTermPoles[2]", 1.5), OK),
        &["`shortTermPoles[2]`", "unit circle"],
    );
    init_error(
        |s| assert_eq!(s.set_real("shortTermPoles[1]", -1.0), OK),
        &["`shortTermPoles[1]`"],
    );
    init_error(
        |s| assert_eq!(s.set_real("friction", f64::NAN), OK),
        &["`friction`"],
    );
    init_error(
        |s| assert_eq!(s.set_int("contactDebounce", -1), OK),
        &["`contactDebounce`"],
    );
    init_error(
        |s| assert_eq!(s.set_string("plan", "/nonexistent/plan.toml"), OK),
        &["`plan`", "cannot read", "/nonexistent/plan.toml"],
    );
    init_error(
        |s| assert_eq!(s.set_string("plan", "initial_com_height = \n[[phase]"), OK),
        &["`plan`", "line"],
    );
    init_error(
        |s| {
            let text = "initial_com_height = 0.8\n[[phase]]\nduration = 1.0\n[phase.contacts.left_foot]\nposition = [0, 0.1, 0]\nratio = 0.7\n";
            assert_eq!(s.set_string("plan", text), OK)
        },
        &["`plan`", "inline TOML"],
    );
}

#[test]
fn a_bad_parameter_can_be_fixed_in_initialization_mode() {
    let mut s = Slave::new(Fmu::get(), "fix", false);
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    assert_eq!(s.set_real("mass", -3.0), OK);
    assert_eq!(
        s.get_reals(&[vr("com.x")]).0,
        ERROR,
        "outputs need valid parameters"
    );
    assert!(s.take_error().unwrap().contains("`mass`"));
    assert_eq!(s.exit_init(), ERROR);
    assert_eq!(s.set_real("mass", 65.0), OK);
    assert_eq!(s.exit_init(), OK);
    assert_eq!(s.snapshot(), core_snapshot(core().output()));
}

#[test]
fn non_finite_inputs_and_bad_steps_do_not_advance() {
    let mut s = Slave::new(Fmu::get(), "nan", false);
    s.init(0.0);
    for _ in 0..50 {
        s.feed_back_wrench();
        assert_eq!(s.step(DT), OK);
    }
    let before = s.snapshot();
    let t = s.time;
    for (name, v) in [
        ("leftFoot.measured.force.z", f64::NAN),
        ("rightHand.measured.moment.x", f64::INFINITY),
        ("modification.nextLandingOffset.y", f64::NEG_INFINITY),
    ] {
        let old = s.real(name);
        assert_eq!(s.set_real(name, v), OK);
        assert_eq!(s.do_step_at(t, DT), ERROR);
        let msg = s.take_error().unwrap();
        assert!(msg.contains(name) && msg.contains("not finite"), "{msg}");
        assert_eq!(s.snapshot(), before, "state not advanced");
        assert_eq!(s.set_real(name, old), OK);
    }
    assert_eq!(s.do_step_at(t + 0.5 * DT, DT), ERROR);
    assert!(s.take_error().unwrap().contains("currentCommunicationPoint"));
    assert_eq!(s.do_step_at(t - DT, DT), ERROR);
    for h in [0.0, -DT, f64::NAN, f64::INFINITY] {
        assert_eq!(s.do_step_at(t, h), ERROR);
        assert!(s.take_error().unwrap().contains("communicationStepSize"));
    }
    assert_eq!(s.snapshot(), before);
    // A communication point within the tolerance is accepted.
    assert_eq!(s.do_step_at(t + 1e-9, DT), OK);
}

#[test]
fn tunable_parameters_and_plan_change_online() {
    let fmu = Fmu::get();
    let mut a = Slave::new(fmu, "a", false);
    let mut b = Slave::new(fmu, "b", false);
    a.init(0.0);
    b.init(0.0);
    let step_both = |a: &mut Slave, b: &mut Slave, n: usize| {
        for _ in 0..n {
            a.feed_back_wrench();
            b.feed_back_wrench();
            assert_eq!(a.step(DT), OK);
            assert_eq!(b.step(DT), OK);
            assert_eq!(a.snapshot(), b.snapshot());
        }
    };
    step_both(&mut a, &mut b, 100);
    // Rejected changes on `a` leave it identical to `b`.
    assert_eq!(a.set_real("shortTermPoles[1]", 1.5), ERROR);
    assert!(a.take_error().unwrap().contains("shortTermPoles[1]"));
    assert_eq!(a.real("shortTermPoles[1]"), 0.015);
    assert_eq!(
        a.set_string("plan", "initial_com_height = 0.8\n[[phase]\n"),
        ERROR
    );
    let msg = a.take_error().unwrap();
    assert!(
        msg.contains("`plan`") && msg.contains("old plan keeps running"),
        "{msg}"
    );
    assert_eq!(a.set_string("plan", "/nonexistent.toml"), ERROR);
    assert_eq!(a.get_string(vr("plan")), (OK, String::new()));
    step_both(&mut a, &mut b, 100);
    // An accepted tunable change is applied at once.
    assert_eq!(a.set_real("shortTermPoles[2]", 0.95), OK);
    assert_eq!(a.real("shortTermPoles[2]"), 0.95);
    // Replanning online with the default plan text itself.
    let text = std::fs::read_to_string(fmu.dir.join("resources/default_plan.toml")).unwrap();
    assert_eq!(b.set_string("plan", &text), OK, "{:?}", b.logs());
    assert_eq!(b.get_string(vr("plan")).1, text);
    for _ in 0..50 {
        b.feed_back_wrench();
        assert_eq!(b.step(DT), OK);
    }
    assert_eq!(b.get_ints(&[vr("phase")]).1[0], 0, "the new plan starts now");
}

#[test]
fn eight_threads_equal_sequential() {
    fn run(i: usize) -> Vec<Vec<u64>> {
        let mut s = Slave::new(Fmu::get(), &format!("thread{i}"), false);
        assert_eq!(s.setup(0.0), OK);
        assert_eq!(s.enter_init(), OK);
        assert_eq!(s.set_real("mass", 60.0 + i as f64), OK);
        assert_eq!(s.exit_init(), OK);
        assert_eq!(s.set_real("modification.comHeightOffset", -0.005 * i as f64), OK);
        (0..600)
            .map(|_| {
                s.feed_back_wrench();
                assert_eq!(s.step(DT), OK);
                s.snapshot()
            })
            .collect()
    }
    let sequential: Vec<_> = (0..8).map(run).collect();
    let threads: Vec<_> = (0..8).map(|i| std::thread::spawn(move || run(i))).collect();
    let parallel: Vec<_> = threads.into_iter().map(|t| t.join().unwrap()).collect();
    assert_eq!(parallel, sequential);
    assert_ne!(sequential[0], sequential[7], "the variants differ");
}

#[test]
fn log_categories_are_honoured() {
    let mut s = Slave::new(Fmu::get(), "log", false);
    s.init(0.0);
    assert!(s.logs().is_empty());
    assert_eq!(s.reset(), OK);
    let cats = [CString::new("logEvents").unwrap()];
    let ptrs: Vec<_> = cats.iter().map(|c| c.as_ptr()).collect();
    let api = &s.fmu.api;
    assert_eq!(unsafe { api.fmi2SetDebugLogging(s.c, 1, 1, ptrs.as_ptr()) }, OK);
    s.init(0.0);
    for _ in 0..400 {
        assert_eq!(s.step(DT), OK);
    }
    let logs = s.logs();
    assert!(logs
        .iter()
        .any(|e| e.category == "logEvents" && e.message.contains("fmi2ExitInitializationMode")));
    assert!(
        logs.iter()
            .any(|e| e.category == "logEvents" && e.message.contains("phase 0 -> 1")),
        "{logs:?}"
    );
    assert!(logs.iter().all(|e| e.category == "logEvents" && e.format_ok));
    s.clear_logs();
    let bad = [CString::new("logNothing").unwrap()];
    let bp: Vec<_> = bad.iter().map(|c| c.as_ptr()).collect();
    assert_eq!(unsafe { api.fmi2SetDebugLogging(s.c, 1, 1, bp.as_ptr()) }, ERROR);
    assert!(s.take_error().unwrap().contains("logNothing"));
    assert_eq!(
        unsafe { api.fmi2SetDebugLogging(s.c, 1, 0, std::ptr::null()) },
        OK
    );
    assert_eq!(s.step(DT), OK);
    assert!(s
        .logs()
        .iter()
        .any(|e| e.category == "logAll" && e.message.contains("fmi2DoStep")));
    assert_eq!(
        unsafe { api.fmi2SetDebugLogging(s.c, 0, 0, std::ptr::null()) },
        OK
    );
    s.clear_logs();
    assert_eq!(s.step(DT), OK);
    assert!(s.logs().is_empty());
}

#[test]
fn outputs_are_available_in_initialization_mode() {
    let mut s = Slave::new(Fmu::get(), "initout", false);
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    assert_eq!(s.snapshot(), core_snapshot(core().output()));
    assert_eq!(s.exit_init(), OK);
    assert_eq!(s.snapshot(), core_snapshot(core().output()));
}

#[test]
fn a_relative_plan_path_is_found_in_the_resources() {
    let mut s = Slave::new(Fmu::get(), "relative", false);
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    assert_eq!(s.set_string("plan", "default_plan.toml"), OK);
    assert_eq!(s.exit_init(), OK, "{:?}", s.logs());
    assert_eq!(s.snapshot(), core_snapshot(core().output()));
    let e = Slave::try_new(
        Fmu::get(),
        "nores",
        &Fmu::get().md.guid,
        None,
        fmi2Type_fmi2CoSimulation,
        true,
    );
    let mut s = e.unwrap_or_else(|_| panic!("instantiate without resources"));
    s.init(0.0);
    assert!(s
        .logs()
        .iter()
        .any(|l| l.message.contains("built-in copy of the default plan")));
    assert_eq!(s.snapshot(), core_snapshot(core().output()));
}
