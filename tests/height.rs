//! CoM height waypoint interpolation (cubic, zero slope at the waypoints; the z_G, z̈_G of
//! eq. 16 / 18).

mod common;

use multicontact_com::generator::height::{cubic_step, height_at, height_at_hint, height_in_phase};
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::sampler;
use multicontact_com::generator::timeline::Timeline;

/// Waypoints (time, height) of the default plan on the nominal timeline.
fn waypoints(plan: &Plan, tl: &Timeline) -> Vec<(f64, f64)> {
    let mut w = vec![(0.0, plan.initial_com_height)];
    for (j, p) in plan.phases.iter().enumerate() {
        if let Some(z) = p.com_height {
            w.push((tl.end(j), z));
        }
    }
    w
}

#[test]
fn cubic_step_shape() {
    assert_eq!(cubic_step(0.0), [0.0, 0.0, 6.0]);
    assert_eq!(cubic_step(1.0), [1.0, 0.0, -6.0]);
    assert_eq!(cubic_step(0.5), [0.5, 1.5, 0.0]);
    assert_eq!(cubic_step(-3.0), [0.0, 0.0, 0.0]);
    assert_eq!(cubic_step(7.0), [1.0, 0.0, 0.0]);
    assert_eq!(cubic_step(f64::NAN), [0.0, 0.0, 0.0]);
    let [s, ds, dds] = cubic_step(0.25);
    assert_eq!(s, 3.0 * 0.0625 - 2.0 * 0.015625);
    assert_eq!(ds, 6.0 * 0.25 * 0.75);
    assert_eq!(dds, 3.0);
}

#[test]
fn waypoints_are_hit_exactly_with_zero_slope() {
    let plan = Plan::default_plan();
    let tl = Timeline::nominal(&plan);
    let w = waypoints(&plan, &tl);
    assert_eq!(w.len(), 8, "{w:?}");
    for &(t, z) in &w {
        let [zz, dz, _] = height_at(&plan, &tl, t);
        assert_eq!(zz, z, "waypoint at t = {t}");
        assert_eq!(dz, 0.0, "zero slope at t = {t}");
        // Just before the waypoint the slope vanishes too (quadratically).
        let [zb, dzb, _] = height_at(&plan, &tl, t - 1e-6);
        assert!((zb - z).abs() < 1e-10 && dzb.abs() < 1e-5, "t = {t}: {zb} {dzb}");
    }
    // The default plan's profile: 0.8 -> 0.6 (waist drop) -> 0.8 -> 0.55 (quadruped) -> 0.8.
    let zs: Vec<f64> = w.iter().map(|p| p.1).collect();
    assert_eq!(zs, vec![0.8, 0.8, 0.6, 0.6, 0.8, 0.55, 0.55, 0.8]);
}

#[test]
fn constant_outside_the_waypoints() {
    let plan = Plan::default_plan();
    let tl = Timeline::nominal(&plan);
    let w = waypoints(&plan, &tl);
    let (t_last, z_last) = *w.last().unwrap();
    for t in [-100.0, -1.0, -1e-12, f64::NEG_INFINITY, f64::NAN] {
        assert_eq!(height_at(&plan, &tl, t), [0.8, 0.0, 0.0], "t = {t}");
    }
    // t = 0 is the first waypoint; the first segment (0.8 -> 0.8) is flat.
    assert_eq!(height_at(&plan, &tl, 0.0), [0.8, 0.0, 0.0]);
    let mut t = t_last;
    while t < tl.plan_end() + 5.0 {
        assert_eq!(height_at(&plan, &tl, t), [z_last, 0.0, 0.0], "t = {t}");
        t += 0.01;
    }
    assert_eq!(height_at(&plan, &tl, f64::INFINITY), [z_last, 0.0, 0.0]);
}

#[test]
fn rate_and_acceleration_match_finite_differences() {
    // Central differences with h = 1e-5 s. For a cubic, the ż difference has truncation
    // error h²/6 |z'''| < 1e-11 (|z'''| = 12 Δz / T³ < 1 m/s³ here) and rounding error about
    // ε |z| / h ≈ 2e-11 m/s; the z̈ difference of the quadratic ż is exact up to rounding
    // ≈ ε |ż| / h. Tolerances: 1e-8 m/s for ż, 1e-7 m/s² for z̈. Samples within 2h of a
    // waypoint (where z̈ jumps) are skipped.
    let plan = Plan::default_plan();
    let tl = Timeline::nominal(&plan);
    let w = waypoints(&plan, &tl);
    let h = 1e-5;
    let (mut checked, mut moving) = (0, 0);
    let mut hint = 0;
    let mut k = 0;
    loop {
        let t = k as f64 * 1e-3;
        k += 1;
        if t > tl.plan_end() {
            break;
        }
        if w.iter().any(|&(tw, _)| (t - tw).abs() < 2.0 * h) {
            continue;
        }
        let [_, dz, ddz] = height_at_hint(&plan, &tl, t, &mut hint);
        let p = height_at_hint(&plan, &tl, t + h, &mut hint);
        let m = height_at_hint(&plan, &tl, t - h, &mut hint);
        let fd1 = (p[0] - m[0]) / (2.0 * h);
        let fd2 = (p[1] - m[1]) / (2.0 * h);
        assert!((fd1 - dz).abs() < 1e-8, "t = {t}: ż {dz} vs {fd1}");
        assert!((fd2 - ddz).abs() < 1e-7, "t = {t}: z̈ {ddz} vs {fd2}");
        checked += 1;
        if dz.abs() > 1e-3 {
            moving += 1;
        }
    }
    assert!(checked > 28000, "{checked}");
    assert!(moving > 8000, "the height actually moves: {moving}");
}

#[test]
fn segments_are_zero_slope_cubics() {
    let plan = Plan::default_plan();
    let tl = Timeline::nominal(&plan);
    let w = waypoints(&plan, &tl);
    for seg in w.windows(2) {
        let ((t0, z0), (t1, z1)) = (seg[0], seg[1]);
        let (span, dz) = (t1 - t0, z1 - z0);
        for k in 0..=50 {
            let tau = k as f64 / 50.0;
            let t = t0 + tau * span;
            let [z, v, a] = height_at(&plan, &tl, t);
            let tau = (t - t0) / span;
            let s = 3.0 * tau * tau - 2.0 * tau * tau * tau;
            assert!((z - (z0 + dz * s)).abs() < 1e-12, "t = {t}");
            assert!((v - dz * 6.0 * tau * (1.0 - tau) / span).abs() < 1e-12, "t = {t}");
            if k < 50 {
                assert!(
                    (a - dz * (6.0 - 12.0 * tau) / (span * span)).abs() < 1e-10,
                    "t = {t}"
                );
            }
            // Stays between the two waypoints.
            assert!(z >= z0.min(z1) - 1e-15 && z <= z0.max(z1) + 1e-15);
        }
        // Mid-segment: half-way, peak rate 1.5 Δz / T, zero acceleration.
        let [z, v, a] = height_at(&plan, &tl, t0 + 0.5 * span);
        assert!((z - 0.5 * (z0 + z1)).abs() < 1e-12);
        assert!((v - 1.5 * dz / span).abs() < 1e-9);
        assert!(a.abs() < 1e-9);
    }
    // The waist drop: 0.8 -> 0.6 between the 2nd and 3rd waypoints.
    assert_eq!((w[1].1, w[2].1), (0.8, 0.6));
    let [_, v, _] = height_at(&plan, &tl, 0.5 * (w[1].0 + w[2].0));
    assert!(v < -0.1, "going down: {v}");
}

#[test]
fn hints_and_phases_agree() {
    let plan = Plan::default_plan();
    let tl = Timeline::nominal(&plan);
    let mut hint = 0;
    let mut rng = common::rng(99);
    for _ in 0..3000 {
        let t = common::uniform(&mut rng, -2.0, 32.0);
        let a = height_at(&plan, &tl, t);
        let b = height_at_hint(&plan, &tl, t, &mut hint);
        let c = height_in_phase(&plan, &tl, tl.phase_at(t, 0), t);
        assert_eq!(a, b, "t = {t}");
        assert_eq!(a, c, "t = {t}");
        let mut h2 = 0;
        assert_eq!(sampler::sample(&plan, &tl, t, &mut h2).com_z, a);
        assert_eq!(hint, tl.phase_at(t, 0));
    }
}

#[test]
fn waypoints_follow_the_actual_timeline() {
    let plan = Plan::default_plan();
    let mut tl = Timeline::nominal(&plan);
    let k = plan
        .phases
        .iter()
        .position(|p| p.com_height == Some(0.6))
        .unwrap();
    let t_nominal = tl.end(k);
    // Contact-timing adjustment extends an earlier phase by 0.15 s.
    tl.set_end(1, tl.end(1) + 0.15);
    assert!((tl.end(k) - t_nominal - 0.15).abs() < 1e-12);
    assert_eq!(height_at(&plan, &tl, tl.end(k)), [0.6, 0.0, 0.0]);
    assert!(
        height_at(&plan, &tl, t_nominal)[0] > 0.6,
        "not there yet at the nominal time"
    );
    // Moving the waypoint's own phase end.
    tl.set_end(k, tl.end(k) - 0.1);
    assert_eq!(height_at(&plan, &tl, tl.end(k)), [0.6, 0.0, 0.0]);
}

#[test]
fn plan_without_waypoints_is_flat() {
    let text = "initial_com_height = 0.7\n[[phase]]\nduration = 2.0\n\
                [phase.contacts.left_foot]\nposition = [0.0, 0.1, 0.0]\nratio = 0.5\n\
                [phase.contacts.right_foot]\nposition = [0.0, -0.1, 0.0]\nratio = 0.5\n";
    let plan = Plan::from_toml_str(text).unwrap();
    let tl = Timeline::nominal(&plan);
    for t in [-1.0, 0.0, 0.5, 1.99, 2.0, 50.0] {
        assert_eq!(height_at(&plan, &tl, t), [0.7, 0.0, 0.0]);
    }
    // One waypoint at the end of a single phase: one cubic from t = 0.
    let plan =
        Plan::from_toml_str(&text.replace("duration = 2.0", "duration = 2.0\ncom_height = 0.5")).unwrap();
    let tl = Timeline::nominal(&plan);
    let [z, v, a] = height_at(&plan, &tl, 0.0);
    assert_eq!((z, v), (0.7, 0.0));
    assert!((a - 6.0 * -0.2 / 4.0).abs() < 1e-12, "z̈(0) = 6 Δz / T²: {a}");
    let [z, v, _] = height_at(&plan, &tl, 1.0);
    assert!((z - 0.6).abs() < 1e-12 && (v - 1.5 * -0.2 / 2.0).abs() < 1e-12);
    assert_eq!(height_at(&plan, &tl, 2.0), [0.5, 0.0, 0.0]);
    assert_eq!(height_at(&plan, &tl, 3.0), [0.5, 0.0, 0.0]);
}
