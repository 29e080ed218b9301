//! Velocity commands through the FMU (issue 12): the `command.*` inputs drive the core
//! exactly as `StepInput::command` does (the FMI layer only converts), a bad command value is
//! refused when it is set, naming its variable, and the walk goes on with the previous
//! command; clamping is reported once, a switch as an event; the footstep parameters are
//! checked by the core.

mod common;
mod fmu_support;

use common::steer::{stop, walk};
use fmu_support::{core_snapshot, vr, Fmu, Slave, ERROR, OK};
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Command, CommandMode, Generator, StepInput};

const DT: f64 = 0.005;

fn set_command(s: &Slave, c: &Command) {
    assert_eq!(s.set_int("command.mode", c.mode.code()), OK, "{:?}", s.logs());
    let v = [c.velocity[0], c.velocity[1], c.yaw_rate];
    let vrs = [
        vr("command.velocity.x"),
        vr("command.velocity.y"),
        vr("command.yawRate"),
    ];
    assert_eq!(s.set_reals(&vrs, &v), OK, "{:?}", s.logs());
}

fn script(t: f64) -> Command {
    match t {
        t if t < 6.0 => walk(0.2, 0.0, 0.3),
        t if t < 10.0 => walk(0.1, 0.05, -0.2),
        t if t < 14.0 => stop(),
        t if t < 18.0 => walk(0.3, 0.0, 0.0),
        _ => Command::default(),
    }
}

#[test]
fn command_walk_through_the_fmu_equals_the_core_bit_for_bit() {
    let mut s = Slave::new(Fmu::get(), "steer", false);
    assert_eq!(s.set_bool("contactSensing", false), OK);
    s.init(0.0);
    let mut g = Generator::new(Params::default(), Plan::default_plan()).unwrap();
    for k in 0..(22.0 / DT) as usize {
        let c = script(k as f64 * DT);
        set_command(&s, &c);
        assert_eq!(s.step(DT), OK, "{:?}", s.logs());
        g.step(&StepInput {
            command: c,
            ..StepInput::default()
        })
        .unwrap();
        assert_eq!(s.snapshot(), core_snapshot(g.output()), "cycle {}", k + 1);
    }
    // 0.3 rad/s for 6 s, then −0.2 rad/s for 4 s.
    assert!((s.real("base.yaw") - 1.0).abs() < 1e-9, "{}", s.real("base.yaw"));
    assert!(s.real("com.x").hypot(s.real("com.y")) > 0.5);
    assert_eq!(g.command_mode(), CommandMode::Stop);
}

#[test]
fn bad_commands_are_refused_when_set_and_the_walk_goes_on() {
    let fmu = Fmu::get();
    let mut s = Slave::new(fmu, "bad", true);
    let mut r = Slave::new(fmu, "reference", false);
    for x in [&mut s, &mut r] {
        assert_eq!(x.set_bool("contactSensing", false), OK);
        x.init(0.0);
        set_command(x, &walk(0.2, 0.0, 0.2));
    }
    for _ in 0..300 {
        assert_eq!(s.step(DT), OK);
        assert_eq!(r.step(DT), OK);
    }
    s.clear_logs();
    for (name, value) in [
        ("command.velocity.x", f64::NAN),
        ("command.velocity.y", f64::INFINITY),
        ("command.yawRate", f64::NEG_INFINITY),
    ] {
        assert_eq!(s.set_real(name, value), ERROR);
        let e = s.take_error().unwrap();
        assert!(
            e.contains(&format!("input `{name}` = {value}")) && e.contains("previous command stays in force"),
            "{e}"
        );
        assert_eq!(
            s.real(name),
            [0.2, 0.0, 0.2][["command.velocity.x", "command.velocity.y", "command.yawRate"]
                .iter()
                .position(|n| *n == name)
                .unwrap()]
        );
    }
    for mode in [3, -1, i32::MAX] {
        assert_eq!(s.set_int("command.mode", mode), ERROR);
        let e = s.take_error().unwrap();
        assert!(
            e.contains(&format!("input `command.mode` = {mode} is not a mode")),
            "{e}"
        );
        assert_eq!(s.get_int("command.mode"), (OK, 1));
    }
    // All or nothing: a bad value among good ones changes none of them.
    let vrs = [vr("command.velocity.x"), vr("command.yawRate")];
    assert_eq!(s.set_reals(&vrs, &[0.5, f64::NAN]), ERROR);
    assert_eq!(s.real("command.velocity.x"), 0.2);
    // The walk goes on with the previous command, exactly as the reference run.
    for _ in 0..600 {
        assert_eq!(s.step(DT), OK);
        assert_eq!(r.step(DT), OK);
    }
    assert_eq!(s.snapshot(), r.snapshot());
    assert!(s.real("com.x") > 0.2);
}

#[test]
fn clamping_is_reported_once_and_switches_as_events() {
    let mut s = Slave::new(Fmu::get(), "log", true);
    assert_eq!(s.set_bool("contactSensing", false), OK);
    s.init(0.0);
    set_command(&s, &walk(1.0, 0.0, 0.0));
    for _ in 0..400 {
        assert_eq!(s.step(DT), OK);
    }
    set_command(&s, &stop());
    for _ in 0..800 {
        assert_eq!(s.step(DT), OK);
    }
    let logs = s.logs();
    let clamped: Vec<_> = logs.iter().filter(|e| e.message.contains("is clamped")).collect();
    assert_eq!(clamped.len(), 1, "{logs:?}");
    assert!(clamped[0].message.contains("command.velocity") && clamped[0].category == "logStatusWarning");
    let events: Vec<_> = logs
        .iter()
        .filter(|e| e.message.contains("takes effect at the step boundary"))
        .collect();
    assert_eq!(events.len(), 2, "{events:?}");
    assert!(
        events[0].message.contains("`command.mode` = 1") && events[1].message.contains("`command.mode` = 2")
    );
}

#[test]
fn footstep_parameters_are_checked_by_the_core() {
    let mut s = Slave::new(Fmu::get(), "params", true);
    s.init(0.0);
    for (name, value, range) in [
        ("step.width", 2.0, "[0.05, 1] m"),
        ("gait.singleSupport", 0.1, "[0.2, 3] s"),
        ("step.maxTurn", f64::NAN, "[0, 1.5] rad"),
        ("leftHand.idlePose.z", -3.0, "[-2, 2] m"),
    ] {
        assert_eq!(s.set_real(name, value), ERROR, "{name}");
        let e = s.take_error().unwrap();
        assert!(
            e.contains(&format!("parameter `{name}` = {value}")) && e.contains(range),
            "{e}"
        );
    }
    assert_eq!(s.set_int("command.gait", 2), ERROR);
    let e = s.take_error().unwrap();
    assert!(
        e.contains("parameter `command.gait` = 2") && e.contains("must be 0 (biped) or 1"),
        "{e}"
    );
    // Tunable during the run.
    assert_eq!(s.set_int("command.gait", 1), OK);
    assert_eq!(s.set_real("step.width", 0.25), OK);
    assert_eq!(s.set_bool("idleLimbsFollowBase", true), OK);
    assert_eq!(s.step(DT), OK);
}
