//! Regression (issue 11 §4): with contacts exactly on time every landing was detected two
//! control cycles late (timing shifts +0.010 s, the debounce and the sample in which the
//! force first showed), and the CoM moved up to 4 mm, the ZMP 1 cm away from the planned
//! walk. A landing is now taken at the first sample of its (debounced) contact, and a phase
//! whose contact began by its end is held, not extended, while the debounce confirms it.

mod common;
mod fmu_support;
use common::*;
use fmu_support::{vr, Fmu, Slave, OK};
use multicontact_com::generator::limb::{Limb, LIMB_COUNT};
use multicontact_com::{Generator, Output, Params, Plan, StepInput};

/// The default plan with contacts exactly on time: each limb reports 200 N from the first
/// cycle of the phase in which the plan has it in contact (a plant without delay).
fn on_time_run() -> (Vec<Output>, Vec<Output>) {
    let plan = Plan::default_plan();
    let mut off = Generator::new(Params::default(), plan.clone()).unwrap();
    let mut on = off.clone();
    let (mut a, mut b) = (vec![*off.output()], vec![*on.output()]);
    while off.time() < plan.nominal_duration() + 1.0 {
        a.push(*off.step(&StepInput::default()).unwrap());
        let input = scripted_input(&on, |_, j, t_in| t_in >= on.plan().phases[j].duration - 1e-9);
        b.push(*on.step(&input).unwrap());
    }
    (a, b)
}

#[test]
fn contacts_on_time_leave_the_plan_and_the_com_untouched() {
    let (off, on) = on_time_run();
    let landings = Plan::default_plan()
        .phases
        .windows(2)
        .map(|w| (0..LIMB_COUNT).any(|i| w[0].contacts[i].is_none() && w[1].contacts[i].is_some()) as usize)
        .sum::<usize>();
    assert!(landings > 10);
    let mut lagging = 0;
    for (k, (a, b)) in off.iter().zip(&on).enumerate() {
        assert_eq!(b.timing_shift, 0.0, "cycle {k}: shift {}", b.timing_shift);
        assert_eq!(b.missed_contacts, 0);
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-9;
        for (x, y) in [
            (a.com, b.com),
            (a.com_vel, b.com_vel),
            (a.com_acc, b.com_acc),
            (a.zmp, b.zmp),
            (a.planned_zmp, b.planned_zmp),
            (a.feasible_zmp, b.feasible_zmp),
        ] {
            assert!(
                x.iter().zip(y.iter()).all(|(p, q)| close(*p, *q)),
                "cycle {k}: {x:?} vs {y:?}"
            );
        }
        assert!(close(a.long_term[0][0], b.long_term[0][0]) && close(a.long_term[1][1], b.long_term[1][1]));
        // Only the phase change itself waits for the debounce (one cycle with the default 2).
        lagging += (a.phase != b.phase) as usize;
        if a.phase == b.phase {
            for i in 0..LIMB_COUNT {
                let (p, q) = (&a.limbs[i], &b.limbs[i]);
                assert!(close((p.position - q.position).norm(), 0.0), "cycle {k} limb {i}");
                assert!(close((p.ratio - q.ratio).norm(), 0.0), "cycle {k} limb {i}");
                assert!(
                    close((p.wrench.force - q.wrench.force).norm(), 0.0),
                    "cycle {k} limb {i}"
                );
            }
        }
    }
    assert_eq!(lagging, landings, "one cycle of lag per landing");
}

/// Through the FMU, as the issue measured it: the sensing-on instance gets 200 N on a limb
/// exactly while a sensing-off instance has it in contact at the communication point.
#[test]
fn through_the_fmu_the_first_landing_is_one_communication_step_late_and_the_rest_on_time() {
    let fmu = Fmu::get();
    let mut off = Slave::new(fmu, "off", false);
    assert_eq!(off.set_bool("contactSensing", false), OK);
    off.init(0.0);
    let mut on = Slave::new(fmu, "on", false);
    // The plant tracks the references without error and reports where its limbs are.
    assert_eq!(on.set_bool("measuredPositionsConnected", true), OK);
    on.init(0.0);
    let pos_in: Vec<u32> = Limb::ALL
        .iter()
        .flat_map(|l| ["x", "y", "z"].map(|a| vr(&format!("{}.measured.position.{a}", l.fmi_name()))))
        .collect();
    let pos_out: Vec<u32> = Limb::ALL
        .iter()
        .flat_map(|l| ["x", "y", "z"].map(|a| vr(&format!("{}.position.{a}", l.fmi_name()))))
        .collect();
    let contact: Vec<u32> = Limb::ALL
        .iter()
        .map(|l| vr(&format!("{}.inContact", l.fmi_name())))
        .collect();
    let force: Vec<u32> = Limb::ALL
        .iter()
        .map(|l| vr(&format!("{}.measured.force.z", l.fmi_name())))
        .collect();
    let (mut shifts, mut com_on, mut com_off) = (Vec::new(), Vec::new(), Vec::new());
    let end = Plan::default_plan().nominal_duration() + 1.0;
    while on.time < end {
        let (s, c) = off.get_bools(&contact);
        assert_eq!(s, OK);
        let f: Vec<f64> = c.iter().map(|&x| if x != 0 { 200.0 } else { 0.0 }).collect();
        assert_eq!(on.set_reals(&force, &f), OK);
        let (_, p) = off.get_reals(&pos_out);
        assert_eq!(on.set_reals(&pos_in, &p), OK);
        assert_eq!(off.step(0.005), OK);
        assert_eq!(on.step(0.005), OK);
        shifts.push(on.real("timingShift"));
        com_on.push(["x", "y", "z"].map(|a| on.real(&format!("com.{a}"))));
        com_off.push(["x", "y", "z"].map(|a| off.real(&format!("com.{a}"))));
    }
    // The plant reports a contact one communication step after the reference that made it
    // (it steps from the generator's outputs of t to its own of t + h): the first landing is
    // one step late, which delays the rest of the plan by that step; every later landing then
    // arrives on time for the delayed plan.
    let first = shifts
        .iter()
        .position(|&s| s != 0.0)
        .expect("the first landing is late");
    assert!(shifts[..first].iter().all(|&s| s == 0.0));
    for (k, s) in shifts[first..].iter().enumerate() {
        assert!(
            (s - 0.005).abs() < 1e-12,
            "{} s after the first landing: shift {s}",
            k as f64 * 0.005
        );
    }
    // (Before: +0.010 s per landing's detection delay, the CoM up to 4 mm away.)
    // Before the first landing the two runs are the same walk; after it, the same walk one
    // step later. (Before the fix: 10 ms per landing, the CoM up to 4 mm away.)
    let dist = |a: &[f64; 3], b: &[f64; 3]| (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max);
    let before = (0..first)
        .map(|k| dist(&com_on[k], &com_off[k]))
        .fold(0.0, f64::max);
    assert!(before <= 1e-12, "{before}");
    let delayed = (first + 400..com_on.len())
        .map(|k| dist(&com_on[k], &com_off[k - 1]))
        .fold(0.0, f64::max);
    println!("CoM: {delayed} m from the run without sensing delayed by one step");

    assert!(
        delayed < 1e-4,
        "CoM {delayed} m from the delayed run without sensing"
    );
}
