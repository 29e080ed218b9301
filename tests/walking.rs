//! Closed-loop checks of the generator on the bundled default plan (paper §IV-B walk):
//! ZMP tracking, pendulum dynamics at every sample, variable height, wrench sums, ratios.

use multicontact_com::generator::limb::{Limb, LIMB_COUNT};
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Generator, Output, StepInput};

/// Run the default plan to its end plus `tail` seconds; outputs at every cycle (t = 0 first).
fn run(plan: Plan, tail: f64) -> (Vec<Output>, Params) {
    let params = Params::default();
    let mut gen = Generator::new(params.clone(), plan).unwrap();
    let end = gen.timeline().start(gen.timeline().len()) + tail;
    let mut out = vec![*gen.output()];
    let input = StepInput::default();
    while gen.time() < end {
        out.push(*gen.step(&input).unwrap());
    }
    (out, params)
}

#[test]
fn generated_zmp_tracks_planned_zmp_within_1cm_after_start() {
    let (out, _) = run(Plan::default_plan(), 2.0);
    let mut worst = (0.0f64, 0.0);
    for o in out.iter().filter(|o| o.time >= 0.5) {
        let e = (o.zmp.xy() - o.planned_zmp.xy()).norm();
        if e > worst.0 {
            worst = (e, o.time);
        }
    }
    assert!(
        worst.0 < 0.01,
        "max |ZMP − planned| = {:.4} m at t = {:.3} s",
        worst.0,
        worst.1
    );
}

#[test]
fn com_ends_at_final_support_centre_at_rest() {
    let plan = Plan::default_plan();
    let last = plan.phases.last().unwrap();
    let mut centre = nalgebra::Vector2::zeros();
    for c in last.contacts.iter().flatten() {
        centre += c.ratio.z * c.position.xy();
    }
    let (out, _) = run(plan, 3.5);
    let o = out.last().unwrap();
    assert!(
        (o.com.xy() - centre).norm() < 0.005,
        "final CoM {:?} vs support centre {:?}",
        o.com.xy(),
        centre
    );
    assert!(o.com_vel.norm() < 0.01, "final CoM velocity {:?}", o.com_vel);
}

#[test]
fn outputs_satisfy_pendulum_dynamics_at_every_sample() {
    let (out, p) = run(Plan::default_plan(), 1.0);
    let dt = p.dt;
    for w in out.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        for ax in 0..2 {
            let om = a.omega[ax];
            let (x, v, u) = (a.com[ax], a.com_vel[ax], a.zmp[ax]);
            // Exact zero-order-hold solution of p̈ = ω²(p − u) over one cycle (eq. 17, 24).
            let (c, s) = ((om * dt).cosh(), (om * dt).sinh());
            let x1 = u + c * (x - u) + s / om * v;
            let v1 = om * s * (x - u) + c * v;
            assert!(
                (b.com[ax] - x1).abs() < 1e-12,
                "t={} axis {ax}: position {} vs {}",
                a.time,
                b.com[ax],
                x1
            );
            assert!(
                (b.com_vel[ax] - v1).abs() < 1e-11,
                "t={} axis {ax}: velocity",
                a.time
            );
            // Continuous form: the reported acceleration is ω²(p − u) and matches the
            // velocity change to within the discretisation, |Δa| ≤ ω²|v|ΔT over one cycle.
            assert!((a.com_acc[ax] - om * om * (x - u)).abs() < 1e-12);
            let fd = (b.com_vel[ax] - a.com_vel[ax]) / dt;
            let tol = om * om * (v.abs() + 1e-3) * dt * 1.01 + 1e-9;
            assert!(
                (fd - a.com_acc[ax]).abs() <= tol,
                "t={}: fd {} acc {} tol {}",
                a.time,
                fd,
                a.com_acc[ax],
                tol
            );
        }
        // Vertical: ż and z̈ of the height cubic consistent with z to second order.
        let fdz = (b.com.z - a.com.z) / dt;
        let mid = 0.5 * (a.com_vel.z + b.com_vel.z);
        assert!((fdz - mid).abs() < 1e-6, "t={}: ż", a.time);
    }
}

#[test]
fn lowering_the_com_keeps_tracking_and_dynamics() {
    let (out, _) = run(Plan::default_plan(), 0.0);
    let z0 = out[0].com.z;
    let zmin = out.iter().map(|o| o.com.z).fold(f64::INFINITY, f64::min);
    assert!(
        z0 - zmin >= 0.2 - 1e-9,
        "the default plan lowers the CoM by ≥ 0.2 m (got {})",
        z0 - zmin
    );
    // While the height changes, ω varies and the ZMP still tracks the plan.
    let moving: Vec<&Output> = out.iter().filter(|o| o.com_vel.z.abs() > 0.02).collect();
    assert!(
        moving.len() > 100,
        "height changes over {} samples only",
        moving.len()
    );
    let om: Vec<f64> = moving.iter().map(|o| o.omega[0]).collect();
    let (lo, hi) = om
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), &w| (l.min(w), h.max(w)));
    assert!(hi - lo > 0.1, "ω should vary with height ({lo}..{hi})");
    // ω² = (g + z̈)/(z − Σα p_z) (eq. 18) at every sample, with flat ground (p_z = 0).
    for o in &out {
        let w2 = (9.8 + o.com_acc.z) / o.com.z;
        assert!(
            (o.omega[0] * o.omega[0] - w2).abs() < 1e-9 * w2,
            "t={}: ω² {} vs {}",
            o.time,
            o.omega[0].powi(2),
            w2
        );
    }
    for o in &moving {
        let e = (o.zmp.xy() - o.planned_zmp.xy()).norm();
        assert!(e < 0.01, "t={}: |ZMP − planned| {e}", o.time);
        // ω² = (g + z̈)/(z − Σα p_z) with flat ground.
        let w2 = (9.8 + o.com_acc.z) / o.com.z;
        assert!(
            (o.omega[0] * o.omega[0] - w2).abs() < 1e-9 * w2,
            "t={}: ω² {} vs {}",
            o.time,
            o.omega[0].powi(2),
            w2
        );
    }
}

#[test]
fn wrench_sum_equals_centroidal_wrench_and_ratios_sum_to_one() {
    let (out, p) = run(Plan::default_plan(), 0.5);
    for o in &out {
        let f_total = p.mass * (o.com_acc + nalgebra::Vector3::new(0.0, 0.0, p.gravity));
        let n_total = o.com.cross(&f_total);
        let mut f = nalgebra::Vector3::zeros();
        let mut n = nalgebra::Vector3::zeros();
        let mut ratio = nalgebra::Vector3::zeros();
        for l in Limb::ALL {
            let lo = &o.limbs[l.index()];
            f += lo.wrench.force;
            n += lo.position.cross(&lo.wrench.force) + lo.wrench.moment;
            ratio += lo.ratio;
            if !lo.in_contact {
                assert_eq!(
                    lo.ratio,
                    nalgebra::Vector3::zeros(),
                    "t={}: ratio on {l} not in contact",
                    o.time
                );
                assert_eq!(lo.wrench.force, nalgebra::Vector3::zeros());
            }
        }
        for a in 0..3 {
            assert!(
                (f[a] - f_total[a]).abs() < 1e-9 * f_total.norm(),
                "t={}: force axis {a}",
                o.time
            );
            assert!(
                (n[a] - n_total[a]).abs() < 1e-9 * (n_total.norm() + f_total.norm()),
                "t={}: moment axis {a}",
                o.time
            );
            assert!(
                (ratio[a] - 1.0).abs() < 1e-12,
                "t={}: ratios sum to {} on axis {a}",
                o.time,
                ratio[a]
            );
        }
    }
}

#[test]
fn quadruped_phases_use_the_40_60_and_20_30_split() {
    let plan = Plan::default_plan();
    let params = Params::default();
    let mut gen = Generator::new(params, plan.clone()).unwrap();
    let (mut two, mut four) = (0, 0);
    let input = StepInput::default();
    let end = gen.timeline().start(gen.timeline().len());
    while gen.time() < end {
        let o = *gen.step(&input).unwrap();
        let tl = gen.timeline();
        let j = o.phase;
        let mid = 0.5 * (tl.start(j) + tl.start(j + 1));
        // Phase durations are multiples of 10 ms, so mid-phase is a sample.
        if (o.time - mid).abs() > 1e-6 {
            continue;
        }
        let n = o.limbs.iter().filter(|l| l.in_contact).count();
        let hands = [Limb::LeftHand, Limb::RightHand]
            .iter()
            .filter(|l| o.limbs[l.index()].in_contact)
            .count();
        let get = |l: Limb| o.limbs[l.index()].ratio.z;
        if n == 2 && hands == 1 {
            two += 1;
            for l in Limb::ALL.iter().filter(|l| o.limbs[l.index()].in_contact) {
                let want = if matches!(l, Limb::LeftHand | Limb::RightHand) {
                    0.4
                } else {
                    0.6
                };
                assert!(
                    (get(*l) - want).abs() < 1e-6,
                    "t={}: {l} ratio {}",
                    o.time,
                    get(*l)
                );
            }
        }
        if n == LIMB_COUNT {
            four += 1;
            for l in Limb::ALL {
                let want = if matches!(l, Limb::LeftHand | Limb::RightHand) {
                    0.2
                } else {
                    0.3
                };
                assert!((get(l) - want).abs() < 1e-6, "t={}: {l} ratio {}", o.time, get(l));
            }
        }
    }
    // The bundled trot: 8 two-limb and 9 four-limb phases, each sampled at its mid-time.
    assert_eq!((two, four), (8, 9), "trot phases seen: two-limb, four-limb");
}

#[test]
fn sigma_shifts_the_representative_point_as_eq_17() {
    // u_x = Σα_z p_x − σ_y/(m(g + z̈)), u_y = Σα_z p_y + σ_x/(m(g + z̈)).
    let sigma = [3.0, -5.0];
    let base = Params::default();
    let with = Params {
        sigma,
        ..Params::default()
    };
    let mut a = Generator::new(base.clone(), Plan::default_plan()).unwrap();
    let mut b = Generator::new(with, Plan::default_plan()).unwrap();
    let input = StepInput::default();
    for _ in 0..3000 {
        let (oa, ob) = (*a.step(&input).unwrap(), *b.step(&input).unwrap());
        let gz = base.mass * (base.gravity + oa.com_acc.z);
        assert!(
            (ob.planned_zmp.x - oa.planned_zmp.x + sigma[1] / gz).abs() < 1e-12,
            "t={}",
            oa.time
        );
        assert!(
            (ob.planned_zmp.y - oa.planned_zmp.y - sigma[0] / gz).abs() < 1e-12,
            "t={}",
            oa.time
        );
    }
}

#[test]
fn start_transient_is_bounded_from_t_0() {
    // From rest at t = 0 the generated ZMP first moves away from the planned one (a
    // counter-movement toward the first weight shift, measured 13.5 mm at 0.01 s) and
    // returns to it over the first half second.
    let (out, _) = run(Plan::default_plan(), 2.0);
    let early: Vec<(f64, f64)> = out
        .iter()
        .filter(|o| o.time < 0.5)
        .map(|o| (o.time, (o.zmp.xy() - o.planned_zmp.xy()).norm()))
        .collect();
    let (t_worst, worst) = early
        .iter()
        .copied()
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    println!("start transient: |ZMP - planned| at most {worst:.4} m at t = {t_worst:.3} s");
    assert!(worst < 0.015, "start transient {worst} m at t = {t_worst} s");
    let late = early
        .iter()
        .filter(|(t, _)| *t >= 0.4)
        .map(|e| e.1)
        .fold(0.0, f64::max);
    assert!(late < 0.005, "still {late} m after 0.4 s");
}
