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
