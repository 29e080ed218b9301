//! The 5 ms control cycle never touches the heap after construction, QP cycles included
//! (counting allocator): the feasible-ZMP QP runs the active-set method in fixed-capacity
//! storage. Only a clarabel fallback would allocate, and the scenario runs of
//! tests/distribution.rs (the same plan and contact signals) show none happens.

use multicontact_com::fmi::qp_status_code;
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Generator, StepInput};

mod common;
use common::counting::{allocations as allocs, Counting};

#[global_allocator]
static A: Counting = Counting;

/// Step through the whole default plan; returns (cycles without QP, cycles with QP,
/// allocations in cycles without QP, allocations in QP cycles).
fn run(sensing: bool) -> (usize, usize, usize, usize) {
    let mut gen = Generator::new(Params::default(), Plan::default_plan()).unwrap();
    let mut input = StepInput {
        contact_sensing: sensing,
        ..StepInput::default()
    };
    for _ in 0..10 {
        gen.step(&input).unwrap();
    }
    let end = gen.timeline().start(gen.timeline().len()) + 2.0;
    let (mut plain, mut qp, mut a_plain, mut a_qp) = (0, 0, 0, 0);
    while gen.time() < end {
        // Sensing run: only the limbs in contact report force, swing limbs never land, so
        // every phase with a landing is extended to its maximum and reported missed.
        let o = *gen.output();
        for i in 0..4 {
            input.wrench[i].force.z = if o.limbs[i].in_contact { 200.0 } else { 0.0 };
        }
        let before = allocs();
        let status = qp_status_code(&gen.step(&input).unwrap().qp_status);
        let n = allocs() - before;
        if status == 0 {
            plain += 1;
            a_plain += n;
        } else {
            qp += 1;
            a_qp += n;
        }
    }
    (plain, qp, a_plain, a_qp)
}

#[test]
fn step_does_not_allocate_qp_cycles_included() {
    for sensing in [false, true] {
        let (plain, qp, a_plain, a_qp) = run(sensing);
        eprintln!(
            "sensing={sensing}: {plain} cycles without QP ({a_plain} allocations), {qp} QP cycles ({a_qp} allocations)"
        );
        assert!(plain > 4000, "plan too short to be a meaningful check: {plain}");
        assert_eq!(
            a_plain, 0,
            "{a_plain} heap allocations in {plain} cycles without QP (sensing={sensing})"
        );
        assert_eq!(
            a_qp, 0,
            "{a_qp} heap allocations in {qp} QP cycles (sensing={sensing})"
        );
        if sensing {
            // Every landing missed: the QP runs in every contact shape of the plan.
            assert!(
                qp > 1000,
                "the sensing run is meant to exercise the QP: {qp} QP cycles"
            );
        }
    }
}

/// A 60 s walk by velocity command: turns, sideways and backward steps, command changes
/// (steps re-planned from the next boundary), stops and restarts from standing, contacts
/// sensed (every landing re-plans the generated steps) and a gait change to the trot (hands
/// landing) and back; the working plan's past phases are dropped in place on the way. No
/// control cycle touches the heap: the generated phases live in the storage reserved at
/// construction.
#[test]
fn command_walk_does_not_allocate() {
    use common::steer::{sensed, stop, walk};
    use multicontact_com::generator::params::Gait;
    use multicontact_com::generator::{Command, CommandMode};
    // A standing plan: the reserve is the generator's own (horizon) storage, so the walk
    // fills it and past phases get dropped within the 60 s.
    let standing = "initial_com_height = 0.8\n[[phase]]\nduration = 1.0\n\
                    [phase.contacts.left_foot]\nposition = [0.0, 0.1, 0.0]\nratio = 0.5\n\
                    [phase.contacts.right_foot]\nposition = [0.0, -0.1, 0.0]\nratio = 0.5\n";
    let mut gen = Generator::new(Params::default(), Plan::from_toml_str(standing).unwrap()).unwrap();
    let script = |t: f64| -> Command {
        match t {
            t if t < 8.0 => walk(0.2, 0.0, 0.3),
            t if t < 14.0 => walk(0.1, -0.08, -0.25),
            t if t < 18.0 => stop(),
            t if t < 26.0 => walk(-0.1, 0.05, 0.1),
            t if t < 34.0 => walk(0.25, 0.0, -0.4),
            t if t < 38.0 => Command::default(),
            t if t < 52.0 => walk(0.15, 0.03, 0.2),
            _ => stop(),
        }
    };
    let (mut allocs_total, mut cycles, mut switches, mut clamped) = (0, 0, 0, 0);
    let mut trot = false;
    while gen.time() < 60.0 {
        let t = gen.time();
        if !trot && t >= 40.0 {
            // Outside a cycle (a parameter change may allocate): the gait switches at the
            // next step boundary.
            let mut p = gen.params().clone();
            p.footsteps.gait = Gait::Trot;
            gen.set_params(p).unwrap();
            trot = true;
        }
        let input = sensed(&gen, script(t), |t_in| t_in >= 0.85 - 1e-9);
        let before = allocs();
        let o = *gen.step(&input).unwrap();
        allocs_total += allocs() - before;
        cycles += 1;
        switches += o.notices.command_switch.is_some() as usize;
        clamped += o.notices.command_clamped as usize;
    }
    eprintln!(
        "{cycles} command cycles: {allocs_total} allocations; {switches} switches, {clamped} clamped cycles, \
         {} phases dropped, mode {:?}",
        gen.phase_offset(),
        gen.command_mode()
    );
    assert!(
        switches >= 6 && clamped > 100 && gen.phase_offset() > 20,
        "the walk did not exercise the generator"
    );
    assert_eq!(gen.command_mode(), CommandMode::Stop);
    assert_eq!(
        allocs_total, 0,
        "{allocs_total} heap allocations in {cycles} command cycles"
    );
}
