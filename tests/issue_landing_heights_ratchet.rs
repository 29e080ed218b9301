//! Regression (issue 13): the landed contact and the CoM-height correction of §III-C used
//! the generator's own limb reference at the moment of detection. With a compliant plant —
//! here a leg that sags 5 mm below its reference, so every swing foot touches the floor
//! while its reference is still 5 mm up — every landed contact was put 5 mm above the floor
//! and the CoM raised with it. With the plant's measured limb positions connected the
//! landed heights and the CoM height stay with the floor and the plan.

mod common;
use multicontact_com::generator::height::height_at;
use multicontact_com::{Generator, Params, Plan, StepInput, LIMB_COUNT};
use nalgebra::Vector3;

const SAG: f64 = 0.005;

/// The default plan on a flat floor with the sagging leg; returns the generator after the
/// walk and the largest |CoM height − plan height on the generator's own timeline|.
fn walk(measured: bool) -> (Generator, f64) {
    let plan = Plan::default_plan();
    let mut g = Generator::new(Params::default(), plan.clone()).unwrap();
    let mut worst = 0.0f64;
    while g.time() < plan.nominal_duration() + 1.0 {
        let o = *g.output();
        let mut input = StepInput {
            contact_sensing: true,
            positions_measured: measured,
            ..StepInput::default()
        };
        for i in 0..LIMB_COUNT {
            let r = o.limbs[i].position;
            let foot = Vector3::new(r.x, r.y, (r.z - SAG).max(0.0));
            input.measured_position[i] = foot;
            input.wrench[i].force.z = if r.z - SAG <= 1e-12 { 200.0 } else { 0.0 };
        }
        let o = *g.step(&input).unwrap();
        let planned = height_at(&plan, g.timeline(), o.time - g.plan_origin())[0];
        worst = worst.max((o.com.z - planned).abs());
    }
    (g, worst)
}

/// Heights of every contact of the working plan (after the landing corrections).
fn landed_heights(g: &Generator) -> Vec<f64> {
    g.plan()
        .phases
        .iter()
        .flat_map(|p| p.contacts.iter().flatten().map(|c| c.position.z))
        .collect()
}

#[test]
fn measured_positions_keep_the_landed_heights_and_the_com_on_the_plan() {
    let (g, com) = walk(true);
    assert_eq!(g.output().missed_contacts, 0);
    let worst = landed_heights(&g).iter().fold(0.0f64, |m, z| m.max(z.abs()));
    assert!(worst <= 0.003, "a landed contact {worst} m off the floor");
    assert!(com <= 0.003, "CoM height {com} m off the plan");
}

#[test]
fn the_references_alone_put_every_landing_above_the_floor() {
    // What the measured positions fix (the defect as it was, not a requirement).
    let (g, com) = walk(false);
    let heights = landed_heights(&g);
    let raised = heights.iter().filter(|z| (**z - SAG).abs() < 1e-3).count();
    assert!(raised > 20, "{raised} contacts landed ≈ 5 mm up: {heights:?}");
    assert!(com > 0.002, "CoM height only {com} m off the plan");
}
