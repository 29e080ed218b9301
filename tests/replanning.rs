//! Online replanning at any cycle (§I, §III): next landing position, phase durations, CoM
//! height and a whole new plan, each taking effect in the same cycle with the CoM position
//! and velocity continuous.

mod common;
use common::*;
use multicontact_com::generator::limb::Limb;
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Generator, Modification, Output, StepInput};

const DT: f64 = 0.005;
/// Stated bound on the CoM acceleration [m/s²]: |Δv| ≤ A_MAX·ΔT per cycle.
const A_MAX: f64 = 5.0;
/// Stated bound on the ZMP overshoot after a change (Fig. 4) [m]: half a sole length.
const ZMP_OVERSHOOT: f64 = 0.12;

fn plan() -> Plan {
    Plan::from_toml_str(&biped_toml(0.8, 0.2, 6, 0.2)).unwrap()
}

/// Run with planned contact timing; `modify(t, gen)` gives the modification input at time t
/// and may replan.
fn run(mut modify: impl FnMut(f64, &mut Generator) -> Modification) -> (Generator, Vec<Output>) {
    let mut gen = Generator::new(Params::default(), plan()).unwrap();
    let mut out = vec![*gen.output()];
    loop {
        let tl = gen.timeline();
        if gen.time() >= gen.plan_origin() + tl.start(tl.len()) + 2.0 {
            break;
        }
        let t = gen.time();
        let modification = modify(t, &mut gen);
        let input = StepInput {
            modification,
            ..StepInput::default()
        };
        out.push(*gen.step(&input).unwrap());
    }
    (gen, out)
}

fn continuity(out: &[Output]) {
    assert!(max_dv(out) <= A_MAX * DT, "CoM velocity jump {} m/s", max_dv(out));
    assert!(all_finite(out));
}

#[test]
fn next_landing_moved_0_3_s_before_landing() {
    // Phase 3 (second single support, left foot swings) starts at 1 + 0.8 + 0.2 = 2.0 s and
    // lands at 2.8 s; move that landing at 2.5 s.
    let offset = nalgebra::Vector3::new(0.05, 0.03, 0.0);
    let (_, nominal) = run(|_, _| Modification::default());
    let (gen, out) = run(|t, _| Modification {
        next_landing_offset: if t >= 2.5 - 1e-9 {
            offset
        } else {
            nalgebra::Vector3::zeros()
        },
        ..Modification::default()
    });
    continuity(&out);
    // The left foot lands at the new position and stays there during phases 4 and 5.
    let i = Limb::LeftFoot.index();
    let at = |o: &[Output], t: f64| *o.iter().find(|o| (o.time - t).abs() < 1e-9).unwrap();
    let want = at(&nominal, 3.0).limbs[i].position + offset;
    assert!((at(&out, 3.0).limbs[i].position - want).norm() < 1e-12);
    assert_eq!(gen.plan().phases[4].contacts[i].as_ref().unwrap().position, want);
    // The swing reference stays continuous through the change.
    // (Touch-down itself stops the limb from the landing speed: compare swing cycles only.)
    let dv_limb = out
        .windows(2)
        .filter(|w| !w[0].limbs[i].in_contact && !w[1].limbs[i].in_contact)
        .map(|w| (w[1].limbs[i].velocity - w[0].limbs[i].velocity).norm())
        .fold(0.0, f64::max);
    // Stated bound on the swing acceleration after a late change: 20 m/s².
    assert!(dv_limb < 20.0 * DT, "swing velocity jump {dv_limb}");
    let overshoot = out
        .iter()
        .filter(|o| o.time > 2.5)
        .map(|o| (o.zmp.xy() - o.planned_zmp.xy()).norm())
        .fold(0.0, f64::max);
    assert!(overshoot < ZMP_OVERSHOOT, "ZMP overshoot {overshoot}");
    // The change shifts the planned ZMP of phase 4 by the offset (same cycle effect on the plan).
    // (mid double support, 2.9 s: half the ratio on the moved foot)
    assert!(
        (at(&out, 2.9).planned_zmp.xy() - at(&nominal, 2.9).planned_zmp.xy() - 0.5 * offset.xy()).norm()
            < 1e-9
    );
}

#[test]
fn duration_changed_mid_phase() {
    // In the middle of phase 3 (2.0 .. 2.8 s) extend it by 0.1 s.
    let (gen, out) = run(|t, _| Modification {
        current_duration_change: if t >= 2.4 - 1e-9 { 0.1 } else { 0.0 },
        ..Modification::default()
    });
    continuity(&out);
    let ts: Vec<f64> = out.iter().filter(|o| o.phase == 3).map(|o| o.time).collect();
    let d = ts.last().unwrap() - ts.first().unwrap() + DT;
    assert!((d - 0.9).abs() < 1e-9, "phase 3 lasted {d}");
    assert!((gen.plan().phases[3].duration - 0.9).abs() < 1e-12);
    // Next phase shortened through the other input, clamped to its minimum (0.05 s).
    let (_, out) = run(|t, _| Modification {
        next_duration_change: if t >= 2.4 - 1e-9 { -1.0 } else { 0.0 },
        ..Modification::default()
    });
    continuity(&out);
    let n = out.iter().filter(|o| o.phase == 4).count();
    assert_eq!(n, 10, "phase 4 should be clamped to its 0.05 s minimum");
}

#[test]
fn com_height_offset_is_blended_in() {
    let (_, out) = run(|t, _| Modification {
        com_height_offset: if t >= 3.0 - 1e-9 { -0.1 } else { 0.0 },
        ..Modification::default()
    });
    continuity(&out);
    let last = out.last().unwrap();
    assert!((last.com.z - 0.7).abs() < 1e-9, "final height {}", last.com.z);
    let dz = out
        .windows(2)
        .map(|w| (w[1].com_vel.z - w[0].com_vel.z).abs())
        .fold(0.0, f64::max);
    assert!(dz <= A_MAX * DT, "vertical velocity jump {dz}");
}

#[test]
fn new_plan_swapped_in_mid_walk() {
    let mut swapped = false;
    let mut goal = nalgebra::Vector2::zeros();
    let (gen, out) = run(|t, gen| {
        if !swapped && t >= 4.9 - 1e-9 {
            // In double support (phase 8, 4.8 .. 5.0 s): from the current feet, one step that
            // brings the right foot beside the left one, then stand at a lower height.
            let o = *gen.output();
            let (l, r) = (
                o.limbs[Limb::LeftFoot.index()].position,
                o.limbs[Limb::RightFoot.index()].position,
            );
            assert!(
                o.limbs[0].in_contact && o.limbs[1].in_contact,
                "swap must happen in double support"
            );
            let p = PlanText::new(0.75)
                .phase(0.4)
                .contact("left_foot", [l.x, l.y, 0.0], 0.5)
                .contact("right_foot", [r.x, r.y, 0.0], 0.5)
                .phase(0.8)
                .contact("left_foot", [l.x, l.y, 0.0], 1.0)
                .phase(3.0)
                .field("com_height", 0.75)
                .contact("left_foot", [l.x, l.y, 0.0], 0.5)
                .contact("right_foot", [l.x, r.y, 0.0], 0.5)
                .plan();
            goal = 0.5 * (l.xy() + nalgebra::Vector2::new(l.x, r.y));
            gen.replan(p).unwrap();
            swapped = true;
        }
        Modification::default()
    });
    assert!(swapped);
    continuity(&out);
    assert_eq!(gen.plan().phases.len(), 3, "the new plan is in force");
    let last = out.last().unwrap();
    assert!(
        (last.com.xy() - goal).norm() < 0.005,
        "CoM {:?} vs new goal {:?}",
        last.com.xy(),
        goal
    );
    assert!((last.com.z - 0.75).abs() < 1e-9);
    let dz = out
        .windows(2)
        .map(|w| (w[1].com.z - w[0].com.z).abs())
        .fold(0.0, f64::max);
    assert!(dz < 0.01, "height jump {dz}");
}
