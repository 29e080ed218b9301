//! The plan's dynamics check (eq. 18 well defined at every instant) is analytic per phase,
//! O(phases): it must agree with a dense sampled check on plans near the limits — refuse
//! every plan in which a 1 ms grid finds an impossible pendulum, and accept every plan whose
//! grid margins are clear — and stay fast for long plans.

mod common;
use common::PlanText;
use multicontact_com::generator::sampler;
use multicontact_com::generator::timeline::Timeline;
use multicontact_com::{Generator, GeneratorError, Params, Plan};

/// Smallest pendulum height (per axis, z_G − Σ α p_z) and smallest g + z̈ on a 1 ms grid.
fn sampled_margins(plan: &Plan, p: &Params) -> (f64, f64) {
    let tl = Timeline::nominal(plan);
    let (mut h_min, mut g_min) = (f64::INFINITY, f64::INFINITY);
    let mut hint = 0;
    let n = (tl.plan_end() / 1e-3).ceil() as usize + 1;
    for k in 0..=n {
        let s = sampler::sample(plan, &tl, k as f64 * 1e-3, &mut hint);
        for axis in 0..2 {
            let pz: f64 = (0..4).map(|i| s.alpha[i][axis] * s.position[i].z).sum();
            h_min = h_min.min(s.com_z[0] - pz);
        }
        g_min = g_min.min(p.gravity + s.com_z[2]);
    }
    (h_min, g_min)
}

/// A biped walk over steps of random heights with random CoM-height waypoints, some of them
/// low or fast enough to make the pendulum impossible somewhere.
fn random_plan(rng: &mut fastrand::Rng) -> Plan {
    let mut zc = 0.3 + 0.6 * rng.f64();
    let mut p = PlanText::new(zc);
    let (mut zl, mut zr, mut x) = (0.0, 0.0, 0.0);
    p.phase(0.5)
        .contact("left_foot", [0.0, 0.1, zl], 0.5)
        .contact("right_foot", [0.0, -0.1, zr], 0.5);
    for k in 0..6 {
        x += 0.2;
        let ss = 0.2 + 0.6 * rng.f64();
        let dz = 0.25 * rng.f64();
        p.phase(ss);
        // Sometimes a waypoint at the end of the single support too, so that a height
        // segment spans exactly the double support (CoM and weight move together).
        if rng.bool() {
            zc += 0.1 * (rng.f64() - 0.5);
            p.field("com_height", zc);
        }
        if k % 2 == 0 {
            p.contact("left_foot", [x - 0.2, 0.1, zl], 1.0);
            zr += dz;
        } else {
            p.contact("right_foot", [x - 0.2, -0.1, zr], 1.0);
            zl += dz;
        }
        let ds = 0.1 + 0.3 * rng.f64();
        // A waypoint up to 0.15 m from the last one, but never lower than 3 cm above the
        // higher foot: some pendulums get too short, some accelerate faster than g.
        zc = (zc + 0.3 * (rng.f64() - 0.5)).max(zl.max(zr) + 0.03);
        let (xl, xr) = if k % 2 == 0 { (x - 0.2, x) } else { (x, x - 0.2) };
        // Half of the double supports put 80 % on the new foot at mid-phase: the weight then
        // moves in the first half while the CoM height moves over the whole phase, and the
        // pendulum height can have its minimum inside the phase.
        let w = if rng.bool() { 0.5 } else { 0.2 };
        let (rl, rr) = if k % 2 == 0 { (w, 1.0 - w) } else { (1.0 - w, w) };
        p.phase(ds)
            .field("min", 0.05)
            .field("com_height", zc)
            .contact("left_foot", [xl, 0.1, zl], rl)
            .contact("right_foot", [xr, -0.1, zr], rr);
    }
    p.plan()
}

#[test]
fn analytic_check_agrees_with_a_dense_sampled_check() {
    let params = Params::default();
    let mut rng = fastrand::Rng::with_seed(18);
    let (mut refused, mut accepted, mut borderline) = (0, 0, 0);
    for case in 0..400 {
        let plan = random_plan(&mut rng);
        let (h_min, g_min) = sampled_margins(&plan, &params);
        let verdict = Generator::new(params.clone(), plan.clone());
        let impossible = h_min < params.min_pendulum_height || g_min <= 0.0;
        // Clear margins: 1 mm of pendulum height and 0.1 m/s² of g + z̈ (the grid's 1 ms
        // spacing cannot hide more than that between samples of these plans).
        let clear = h_min >= params.min_pendulum_height + 1e-3 && g_min >= 0.1;
        if impossible {
            assert!(
                matches!(verdict, Err(GeneratorError::Dynamics { .. })),
                "case {case}: the grid finds h_min = {h_min}, g + z̈ >= {g_min}, yet the plan was accepted"
            );
            refused += 1;
        } else if clear {
            assert!(
                verdict.is_ok(),
                "case {case}: grid margins h_min = {h_min}, g + z̈ >= {g_min} are clear, yet: {:?}",
                verdict.err()
            );
            accepted += 1;
        } else {
            borderline += 1;
        }
    }
    println!("refused {refused}, accepted {accepted}, borderline {borderline}");
    // The random plans must exercise both verdicts.
    assert!(
        refused >= 40 && accepted >= 40,
        "refused {refused}, accepted {accepted}, borderline {borderline}"
    );
}

#[test]
fn long_plans_are_checked_phase_by_phase() {
    // 2 000 phases of an hour each would take 1.4e9 grid samples; the analytic check
    // does 2 000 phases. (A bound on the count of evaluations, not a timed test.)
    let mut p = PlanText::new(0.8);
    for k in 0..2000 {
        p.phase(3600.0)
            .field("min", 1.0)
            .field("com_height", if k % 2 == 0 { 0.7 } else { 0.8 })
            .contact("left_foot", [0.0, 0.1, 0.0], 0.5)
            .contact("right_foot", [0.0, -0.1, 0.0], 0.5);
    }
    let plan = p.plan();
    assert_eq!(plan.phases.len(), 2000);
    let g = Generator::new(Params::default(), plan).expect("a standing plan with slow height changes");
    assert!((g.timeline().plan_end() - 2000.0 * 3600.0).abs() < 1e-6);
}

#[test]
fn a_pendulum_too_short_inside_a_phase_only_is_found() {
    // Double support onto a foot 0.5 m higher: 80 % of the weight moves there in the first
    // half of the phase (α = 0.2 / 0.8 at mid-phase) while the CoM rises from 0.3 m to 0.9 m
    // over the whole phase. The pendulum height z_G − Σ α p_z is 0.3 m at the start and
    // 0.4 m at the end, but ≈ 0.15 m at 42 % of the phase.
    let mut p = PlanText::new(0.3);
    p.phase(1.0)
        .field("com_height", 0.3)
        .contact("left_foot", [0.0, 0.1, 0.0], 1.0);
    p.phase(1.0)
        .field("com_height", 0.9)
        .contact("left_foot", [0.0, 0.1, 0.0], 0.2)
        .contact("right_foot", [0.3, -0.1, 0.5], 0.8);
    p.phase(1.0).contact("right_foot", [0.3, -0.1, 0.5], 1.0);
    let plan = p.plan();
    let with_min = |h: f64| Params {
        min_pendulum_height: h,
        ..Params::default()
    };
    let (h_min, _) = sampled_margins(&plan, &with_min(0.2));
    assert!((0.14..0.16).contains(&h_min), "grid minimum {h_min}");
    match Generator::new(with_min(0.2), plan.clone()) {
        Err(GeneratorError::Dynamics { phase: 1, time, .. }) => {
            assert!(
                time > 1.3 && time < 1.6,
                "found at t = {time} s, not inside the phase"
            );
        }
        other => panic!(
            "expected the interior minimum to be refused, got {:?}",
            other.err()
        ),
    }
    assert!(Generator::new(with_min(0.1), plan).is_ok());
}
