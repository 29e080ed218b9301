//! Force distribution ratio interpolation (eq. 12-13, §IV-A cubic transitions) and the
//! timeline, on the default plan sampled every 1 ms.

mod common;

use multicontact_com::generator::height::cubic_step;
use multicontact_com::generator::limb::{Limb, LIMB_COUNT};
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::ratio::{
    boundary_ratios, is_transfer_phase, ratio_at, ratio_in_phase, target_ratios, Ratios,
};
use multicontact_com::generator::sampler::{self, PlanSample};
use multicontact_com::generator::timeline::Timeline;
use nalgebra::Vector3;

const DT: f64 = 1e-3;

fn setup() -> (Plan, Timeline) {
    let plan = Plan::default_plan();
    let tl = Timeline::nominal(&plan);
    (plan, tl)
}

/// Samples every 1 ms from -0.5 s to 0.5 s past the plan end.
fn samples(plan: &Plan, tl: &Timeline) -> Vec<(f64, PlanSample)> {
    let n = ((tl.plan_end() + 1.0) / DT).round() as i64;
    let mut hint = 0;
    (0..=n)
        .map(|k| {
            let t = -0.5 + k as f64 * DT;
            (t, sampler::sample(plan, tl, t, &mut hint))
        })
        .collect()
}

fn max_diff(a: &Ratios, b: &Ratios) -> f64 {
    (0..LIMB_COUNT).map(|i| (a[i] - b[i]).amax()).fold(0.0, f64::max)
}

#[test]
fn sums_to_one_and_stays_in_unit_interval() {
    let (plan, tl) = setup();
    for (t, s) in samples(&plan, &tl) {
        for axis in 0..3 {
            let sum: f64 = (0..LIMB_COUNT).map(|i| s.alpha[i][axis]).sum();
            assert!((sum - 1.0).abs() <= 1e-12, "t = {t}: axis {axis} sums to {sum}");
        }
        for i in 0..LIMB_COUNT {
            for axis in 0..3 {
                let a = s.alpha[i][axis];
                assert!((0.0..=1.0).contains(&a), "t = {t}: α = {a}");
            }
            if !s.in_contact[i] {
                assert_eq!(s.alpha[i], Vector3::zeros(), "t = {t}: limb {i} not in contact");
                assert_eq!(s.position[i], Vector3::zeros());
            } else {
                let c = plan.phases[s.phase].contacts[i].as_ref().unwrap();
                assert_eq!(s.position[i], c.position);
            }
        }
        assert_eq!(s.alpha, ratio_at(&plan, &tl, s.phase, t));
        assert_eq!(s.phase, tl.phase_at(t, 0));
    }
}

#[test]
fn continuous_in_value_and_slope_every_ms() {
    let (plan, tl) = setup();
    let s = samples(&plan, &tl);
    // Steepest planned transition: 1 -> 0 over 0.35 s (or 0 -> 0.5 over 0.175 s): max slope
    // 1.5 * 1 / 0.35 = 4.3 /s, i.e. < 0.005 per 1 ms; max |α''| = 6 * 0.5 / 0.175² = 98 /s²,
    // i.e. second differences < 1e-4 at 1 ms. A slope jump of D /s would add D * 1 ms to a
    // second difference, so the 2e-4 bound rejects any slope jump above 0.2 /s.
    for w in s.windows(3) {
        let (a, b, c) = (&w[0].1.alpha, &w[1].1.alpha, &w[2].1.alpha);
        assert!(max_diff(a, b) < 0.005, "value jump at t = {}", w[1].0);
        let dd = (0..LIMB_COUNT)
            .map(|i| (a[i] - 2.0 * b[i] + c[i]).amax())
            .fold(0.0, f64::max);
        assert!(dd < 2e-4, "slope jump at t = {}: {dd}", w[1].0);
    }
    // Exactly at each boundary: both phases agree, and both one-sided slopes are ~0 (s' = 0
    // at every knot; |α''| <= 98 /s² gives |slope| <= 1e-5 at h = 1e-7 s).
    let h = 1e-7;
    for j in 1..plan.phases.len() {
        let tb = tl.start(j);
        let left = ratio_at(&plan, &tl, j - 1, tb);
        let right = ratio_at(&plan, &tl, j, tb);
        assert!(max_diff(&left, &right) <= 1e-15, "boundary {j}");
        let sl = max_diff(&left, &ratio_at(&plan, &tl, j - 1, tb - h)) / h;
        let sr = max_diff(&ratio_at(&plan, &tl, j, tb + h), &right) / h;
        assert!(sl < 1e-4 && sr < 1e-4, "boundary {j}: slopes {sl} {sr}");
    }
}

#[test]
fn single_support_is_constant() {
    let (plan, tl) = setup();
    let mut checked = 0;
    for (t, s) in samples(&plan, &tl) {
        let c = plan.in_contact(s.phase);
        let n = c.iter().filter(|&&x| x).count();
        if n == 1 {
            let i = c.iter().position(|&x| x).unwrap();
            assert_eq!(s.alpha[i], Vector3::repeat(1.0), "t = {t}");
            checked += 1;
        }
        if n == 2 && (c[Limb::LeftHand.index()] || c[Limb::RightHand.index()]) {
            // Trot two-limb support: constant 0.4 / 0.6.
            for (i, &in_contact) in c.iter().enumerate() {
                if in_contact {
                    let want = if i >= 2 { 0.4 } else { 0.6 };
                    assert_eq!(s.alpha[i], Vector3::repeat(want), "t = {t}");
                }
            }
        }
    }
    assert!(checked > 8900, "{checked} single-support samples");
}

#[test]
fn zero_at_landing_and_lift_off() {
    let (plan, tl) = setup();
    let (mut landings, mut lift_offs) = (0, 0);
    for j in 1..plan.phases.len() {
        let (before, after) = (plan.in_contact(j - 1), plan.in_contact(j));
        for i in 0..LIMB_COUNT {
            if after[i] && !before[i] {
                landings += 1;
                let tb = tl.start(j);
                assert_eq!(
                    ratio_at(&plan, &tl, j, tb)[i],
                    Vector3::zeros(),
                    "landing phase {j}"
                );
                let mut hint = j - 1;
                let s = sampler::sample(&plan, &tl, tb, &mut hint);
                assert_eq!((s.phase, s.in_contact[i]), (j, true));
                assert_eq!(s.alpha[i], Vector3::zeros());
                assert!(
                    ratio_at(&plan, &tl, j, tb + 0.01)[i].x > 0.0,
                    "load grows after landing"
                );
            }
            if before[i] && !after[i] {
                lift_offs += 1;
                let tb = tl.end(j - 1);
                assert_eq!(
                    ratio_at(&plan, &tl, j - 1, tb)[i],
                    Vector3::zeros(),
                    "lift-off phase {j}"
                );
                assert!(
                    ratio_at(&plan, &tl, j - 1, tb - 0.01)[i].x > 0.0,
                    "load shrinks before lift-off"
                );
            }
        }
    }
    // 10 + 10 foot steps, 2 + 2 hand transitions, 8 trot steps with 2 limbs each.
    assert_eq!(landings, 10 + 2 + 16);
    assert_eq!(lift_offs, 10 + 2 + 16);
}

#[test]
fn mid_phase_targets() {
    let (plan, tl) = setup();
    let mut two = 0;
    let mut four = 0;
    for j in 0..plan.phases.len() {
        // Exactly the target at τ = 0.5, every phase.
        assert_eq!(
            ratio_in_phase(&plan, j, 0.5),
            target_ratios(&plan, j),
            "phase {j}"
        );
        let mid = 0.5 * (tl.start(j) + tl.end(j));
        let at_mid = ratio_at(&plan, &tl, j, mid);
        assert!(max_diff(&at_mid, &target_ratios(&plan, j)) < 1e-12, "phase {j}");
        let c = plan.in_contact(j);
        let hands = c[Limb::LeftHand.index()] || c[Limb::RightHand.index()];
        let n = c.iter().filter(|&&x| x).count();
        let r = ratio_in_phase(&plan, j, 0.5);
        if hands && n == 2 {
            two += 1;
            let h = if c[Limb::LeftHand.index()] {
                Limb::LeftHand
            } else {
                Limb::RightHand
            };
            let f = if h == Limb::LeftHand {
                Limb::RightFoot
            } else {
                Limb::LeftFoot
            };
            assert_eq!(r[h.index()], Vector3::repeat(0.4));
            assert_eq!(r[f.index()], Vector3::repeat(0.6));
        }
        if n == 4 {
            four += 1;
            for l in Limb::ALL {
                let want = if matches!(l, Limb::LeftHand | Limb::RightHand) {
                    0.2
                } else {
                    0.3
                };
                assert_eq!(r[l.index()], Vector3::repeat(want), "phase {j}");
            }
        }
    }
    assert_eq!((two, four), (8, 9));
}

#[test]
fn transfer_phases_use_one_cubic() {
    let (plan, tl) = setup();
    let mut transfers = 0;
    let mut constants = 0;
    for j in 0..plan.phases.len() {
        let c = plan.in_contact(j);
        let n = c.iter().filter(|&&x| x).count();
        // Neighbour with fewer contacts; for four-limb support it must be a trot pair.
        let between = |k: usize| {
            let ck = plan.in_contact(k);
            let hands = ck[Limb::LeftHand.index()] || ck[Limb::RightHand.index()];
            ck.iter().filter(|&&x| x).count() < n && (n == 2 || hands)
        };
        let (b0, b1) = (boundary_ratios(&plan, j), boundary_ratios(&plan, j + 1));
        let a = target_ratios(&plan, j);
        // Biped double support between single supports and steady trot four-limb support
        // hand over the load; single / two-limb support and some standing phases are
        // constant (b_j = α_j = b_{j+1}), which is a degenerate transfer.
        let handover = j > 0 && j + 1 < plan.phases.len() && between(j - 1) && between(j + 1);
        let constant = b0 == a && a == b1;
        let expect = handover || constant;
        assert_eq!(is_transfer_phase(&plan, j), expect, "phase {j}");
        for k in 0..=20 {
            let tau = k as f64 / 20.0;
            let t = tl.start(j) + tau * (tl.end(j) - tl.start(j));
            let got = ratio_at(&plan, &tl, j, t);
            let want: Ratios = if expect {
                let s = cubic_step(tau)[0];
                std::array::from_fn(|i| b0[i] + (b1[i] - b0[i]) * s)
            } else if tau < 0.5 {
                let s = cubic_step(2.0 * tau)[0];
                std::array::from_fn(|i| b0[i] + (a[i] - b0[i]) * s)
            } else {
                let s = cubic_step(2.0 * tau - 1.0)[0];
                std::array::from_fn(|i| a[i] + (b1[i] - a[i]) * s)
            };
            assert!(max_diff(&got, &want) < 1e-12, "phase {j} τ = {tau}");
        }
        transfers += handover as usize;
        constants += constant as usize;
        assert!(!(handover && constant));
    }
    assert_eq!(transfers, 8 + 7);
    // 10 single supports, 8 trot two-limb supports, hands-swing double support, final stand.
    assert_eq!(constants, 10 + 8 + 1 + 1);
    // Standing start: 0.5 / 0.5 held over the first half, then towards 1 / 0 on the left.
    assert!(!is_transfer_phase(&plan, 0));
    let b1 = boundary_ratios(&plan, 1);
    assert_eq!(b1[Limb::LeftFoot.index()], Vector3::repeat(1.0));
    assert_eq!(ratio_in_phase(&plan, 0, 0.25), target_ratios(&plan, 0));
    // Biped double support: 1 -> 0 for the old support foot.
    let r = ratio_in_phase(&plan, 2, 0.0);
    assert_eq!(r[Limb::LeftFoot.index()], Vector3::repeat(1.0));
    assert_eq!(
        ratio_in_phase(&plan, 2, 1.0)[Limb::LeftFoot.index()],
        Vector3::zeros()
    );
}

#[test]
fn start_and_end_states_hold_outside_the_plan() {
    let (plan, tl) = setup();
    let mut hint = 0;
    let first = sampler::sample(&plan, &tl, 0.0, &mut hint);
    for t in [-10.0, -1e-9, f64::NEG_INFINITY] {
        let s = sampler::sample(&plan, &tl, t, &mut hint);
        assert_eq!(s.phase, 0);
        assert_eq!(s.alpha, first.alpha);
        assert_eq!(s.com_z, [0.8, 0.0, 0.0]);
    }
    assert_eq!(first.alpha[0], Vector3::repeat(0.5));
    let last = plan.phases.len() - 1;
    let end = sampler::sample(&plan, &tl, tl.plan_end(), &mut hint);
    for t in [tl.plan_end() + 1e-9, tl.plan_end() + 100.0, f64::INFINITY] {
        let s = sampler::sample(&plan, &tl, t, &mut hint);
        assert_eq!(s.phase, last);
        assert_eq!(s.alpha, end.alpha);
        assert_eq!(s.alpha, target_ratios(&plan, last));
        assert_eq!(s.com_z, [0.8, 0.0, 0.0]);
        assert_eq!(s.position, end.position);
    }
    // NaN time does not panic and keeps the hint's phase.
    let mut hint = 7;
    assert_eq!(sampler::sample(&plan, &tl, f64::NAN, &mut hint).phase, 7);
}

#[test]
fn timeline_phase_at_and_set_end() {
    let (plan, mut tl) = setup();
    let n = plan.phases.len();
    assert_eq!(tl.len(), n);
    assert_eq!(tl.start(0), 0.0);
    assert!((tl.plan_end() - 28.85).abs() < 1e-9);
    // phase_at from arbitrary hints agrees with the definition.
    let mut rng = common::rng(12345);
    for _ in 0..5000 {
        let t = common::uniform(&mut rng, -2.0, 30.0);
        let hint = rng.usize(..n + 5);
        let j = tl.phase_at(t, hint);
        assert!(j < n);
        if t < 0.0 {
            assert_eq!(j, 0);
        } else if t >= tl.plan_end() {
            assert_eq!(j, n - 1);
        } else {
            assert!(tl.start(j) <= t && t < tl.end(j), "t = {t}, j = {j}");
        }
    }
    // Boundaries belong to the later phase.
    assert_eq!(tl.phase_at(tl.start(5), 0), 5);
    assert_eq!(tl.phase_at(tl.start(5) - 1e-12, 40), 4);

    // Early contact: single support 1 ends 0.2 s early; all later phases shift.
    let old: Vec<f64> = (0..=n).map(|j| tl.start(j)).collect();
    tl.set_end(1, old[2] - 0.2);
    assert!((tl.end(1) - (old[2] - 0.2)).abs() < 1e-12);
    assert_eq!(tl.start(1), old[1]);
    for (j, &old_start) in old.iter().enumerate().skip(2) {
        assert!((tl.start(j) - (old_start - 0.2)).abs() < 1e-12, "start {j}");
    }
    // The landing is still exactly at zero load, now at the new time, and the ratios follow
    // the actual (shortened) phases.
    let tb = tl.start(2);
    assert_eq!(
        ratio_at(&plan, &tl, 2, tb)[Limb::RightFoot.index()],
        Vector3::zeros()
    );
    let mid = 0.5 * (tl.start(2) + tl.end(2));
    assert!((ratio_at(&plan, &tl, 2, mid)[Limb::RightFoot.index()].x - 0.5).abs() < 1e-12);
    let mut hint = 0;
    assert_eq!(sampler::sample(&plan, &tl, old[2] - 0.1, &mut hint).phase, 2);
    // Late contact: extend it again by 0.5 s.
    tl.set_end(1, tl.end(1) + 0.5);
    assert!((tl.start(2) - (old[2] + 0.3)).abs() < 1e-12);
    assert!((tl.plan_end() - (old[n] + 0.3)).abs() < 1e-9);
    // Nonsense requests change nothing or clamp.
    let before = tl.clone();
    tl.set_end(n, 100.0);
    tl.set_end(3, f64::NAN);
    assert_eq!(tl, before);
    tl.set_end(3, -5.0);
    assert_eq!(tl.end(3), tl.start(3), "clamped to a zero-length phase");
    let t = tl.start(3);
    assert_eq!(tl.phase_at(t, 0), 4, "zero-length phase is skipped");
    let r = sampler::sample(&plan, &tl, t, &mut hint);
    let sum: f64 = r.alpha.iter().map(|a| a.z).sum();
    assert!((sum - 1.0).abs() < 1e-12);
    // Out-of-range accessors clamp instead of panicking.
    assert_eq!(tl.start(n + 10), tl.plan_end());
    assert_eq!(tl.end(usize::MAX), tl.plan_end());
}

#[test]
fn empty_and_mismatched_inputs_do_not_panic() {
    let (plan, tl) = setup();
    let empty = Plan {
        phases: vec![],
        initial_com_height: 0.8,
        step_height: 0.05,
    };
    let etl = Timeline::nominal(&empty);
    assert!(etl.is_empty());
    assert_eq!(etl.phase_at(1.0, 3), 0);
    let mut hint = 5;
    let s = sampler::sample(&empty, &etl, 1.0, &mut hint);
    assert_eq!(s.alpha, [Vector3::zeros(); LIMB_COUNT]);
    assert_eq!(s.com_z, [0.8, 0.0, 0.0]);
    // Timeline of another plan: clamped, still a valid ratio set of some phase.
    let s = sampler::sample(&plan, &etl, 3.0, &mut hint);
    assert_eq!(s.phase, 0);
    let r = ratio_at(&plan, &etl, 3, 3.0);
    assert_eq!(r, ratio_in_phase(&plan, 0, 0.0));
    let s = sampler::sample(&empty, &tl, 3.0, &mut hint);
    assert_eq!(s.in_contact, [false; LIMB_COUNT]);
    assert_eq!(
        ratio_in_phase(&plan, 1000, 2.0),
        target_ratios(&plan, plan.phases.len() - 1)
    );
    assert_eq!(ratio_in_phase(&plan, 0, f64::NAN), boundary_ratios(&plan, 0));
}
