//! Contact-timing adjustment (§III-C), reproducing Fig. 8 (a)-(c), missed contacts and
//! the trot rule, with a scripted contact signal "provided without dynamical simulation"
//! as in §IV-A.

mod common;
use common::*;
use multicontact_com::generator::limb::Limb;
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Generator, Output};

const DT: f64 = 0.005;
/// Largest CoM acceleration of these walks [m/s²]: ω² (≈ 12.3 s⁻² at 0.8 m) times the largest
/// CoM-ZMP distance (≈ 0.4 m). Velocity continuity means |Δv| ≤ A_MAX·ΔT every cycle.
const A_MAX: f64 = 5.0;

/// The scripted signal is the detection itself: no debounce delay.
fn params() -> Params {
    Params {
        contact_debounce: 1,
        ..Params::default()
    }
}

/// Single-support phases of the Fig. 8 plan.
const SS: [usize; 7] = [1, 3, 5, 7, 9, 11, 13];

fn fig8_plan() -> Plan {
    // Paper Fig. 8: single support 0.8 s (±0.2 s).
    Plan::from_toml_str(&biped_toml(0.8, 0.2, 6, 0.2)).unwrap()
}

/// Phase index of the first single support (phase 1) and its actual duration.
fn phase_duration(o: &[Output], j: usize) -> f64 {
    let ts: Vec<f64> = o.iter().filter(|o| o.phase == j).map(|o| o.time).collect();
    ts.last().unwrap() - ts.first().unwrap() + DT
}

/// Mean of (generated − planned ZMP) along the CoM velocity over [t0, t1) [m].
fn mean_deviation(o: &[Output], t0: f64, t1: f64) -> f64 {
    let w: Vec<f64> = o
        .iter()
        .filter(|o| o.time >= t0 - 1e-9 && o.time < t1 - 1e-9)
        .map(|o| (o.zmp.xy() - o.planned_zmp.xy()).dot(&o.com_vel.xy().normalize()))
        .collect();
    w.iter().sum::<f64>() / w.len() as f64
}

fn run(landing_at: Option<f64>) -> Scripted<impl Fn(Limb, usize, f64) -> bool> {
    // Every single support lands at `landing_at` s after its start (None: never).
    let mut s = Scripted::new(fig8_plan(), params(), move |_l, j, t_in| {
        j % 2 == 1 && landing_at.is_some_and(|ta| t_in >= ta - 1e-9) || j % 2 == 0
    });
    s.run_to_end(2.0);
    s
}

fn nominal() -> Vec<Output> {
    run(Some(0.8)).out
}

#[test]
fn fig8a_on_time_contacts_keep_the_plan_and_track_the_zmp() {
    let s = run(Some(0.8));
    for j in SS {
        assert!(
            (phase_duration(&s.out, j) - 0.8).abs() < DT / 2.0,
            "phase {j}: {}",
            phase_duration(&s.out, j)
        );
    }
    let worst = s
        .out
        .iter()
        .filter(|o| o.time > 0.5)
        .map(|o| (o.zmp.xy() - o.planned_zmp.xy()).norm())
        .fold(0.0, f64::max);
    assert!(worst < 0.01, "|ZMP − planned| = {worst}");
    assert_eq!(s.out.last().unwrap().missed_contacts, 0);
}

#[test]
fn fig8b_early_contact_shortens_single_support_and_accelerates_the_com() {
    let nom = nominal();
    let s = run(Some(0.6));
    for j in SS {
        let d = phase_duration(&s.out, j);
        assert!(
            (d - 0.6).abs() <= DT + 1e-9,
            "single support {j} lasted {d} s, expected 0.6 ± ΔT"
        );
    }
    // Later phases shift earlier: the final standing phase starts 7 × 0.2 s earlier.
    let start = |o: &[Output], j: usize| o.iter().find(|o| o.phase == j).unwrap().time;
    let last = s.out.last().unwrap().phase;
    let shift = start(&s.out, last) - start(&nom, last);
    assert!(
        (shift + 0.2 * SS.len() as f64).abs() <= SS.len() as f64 * DT + 1e-9,
        "final phase shifted by {shift} s"
    );
    assert!((s.out.last().unwrap().timing_shift - shift).abs() < 1e-9);
    assert!(
        max_dv(&s.out) <= A_MAX * DT,
        "CoM velocity jump {}",
        max_dv(&s.out)
    );
    // Right after each early contact the generated ZMP moves away from the planned one
    // against the CoM velocity, which accelerates the CoM (Fig. 8(b)): by more than 10 cm
    // beyond what the on-time walk shows at the same instant of its step (measured: 13-16 cm;
    // the closing step, which only brings the feet together, 1.5 cm).
    for j in SS {
        let t_land = start(&s.out, j + 1);
        let dev = mean_deviation(&s.out, t_land, t_land + 0.1);
        let t_on = start(&nom, j) + 0.6;
        let dev_on = mean_deviation(&nom, t_on, t_on + 0.1);
        let bound = if j == SS[6] { -0.01 } else { -0.10 };
        assert!(
            dev - dev_on < bound,
            "phase {j}: generated − planned ZMP along v = {dev} (on time {dev_on}; expected {bound} beyond)"
        );
    }
    // The walk still ends at its goal (the early landings were 4 cm high: compare x, y).
    let (a, b) = (s.out.last().unwrap(), nom.last().unwrap());
    assert!((a.com.xy() - b.com.xy()).norm() < 1e-3);
    let _ = nom;
}

#[test]
fn fig8c_late_contact_extends_single_support_one_cycle_at_a_time() {
    let nom = nominal();
    let s = run(Some(1.0));
    for j in SS {
        let d = phase_duration(&s.out, j);
        assert!(
            (d - 1.0).abs() <= DT + 1e-9,
            "single support {j} lasted {d} s, expected 1.0 ± ΔT"
        );
    }
    // Extension happens by one ΔT per cycle.
    for w in s.out.windows(2) {
        let ds = w[1].timing_shift - w[0].timing_shift;
        assert!(
            ds.abs() < 1e-9 || (ds - DT).abs() < 1e-9,
            "timing shift jumped by {ds} at t={}",
            w[1].time
        );
    }
    assert!(
        max_dv(&s.out) <= A_MAX * DT,
        "CoM velocity jump {}",
        max_dv(&s.out)
    );
    // While waiting for the contact the generated ZMP overshoots the planned one in the
    // direction of the CoM velocity, which decelerates the CoM (Fig. 8(c)).
    let start = |o: &[Output], j: usize| o.iter().find(|o| o.phase == j).unwrap().time;
    // (The closing step, SS[6], only brings the feet together: no forward velocity.)
    for j in SS[..6].iter().copied() {
        let t_nom_end = start(&s.out, j) + 0.8;
        let dev = mean_deviation(&s.out, t_nom_end, t_nom_end + 0.2);
        // Against the on-time walk at the same instant of its step (measured: 10.7 cm vs 0.2 mm).
        let t_on = start(&nom, j) + 0.8;
        let dev_on = mean_deviation(&nom, t_on, t_on + 0.2);
        assert!(
            dev - dev_on > 0.09,
            "phase {j}: generated − planned ZMP along v = {dev} (on time {dev_on}; expected 9 cm beyond)"
        );
    }
    assert_eq!(s.out.last().unwrap().missed_contacts, 0);
    assert!((s.out.last().unwrap().com.xy() - nom.last().unwrap().com.xy()).norm() < 1e-3);
}

#[test]
fn no_contact_ends_the_phase_at_its_maximum_and_is_reported() {
    let nom = nominal();
    // Only the first single support never gets its contact.
    let mut s = Scripted::new(fig8_plan(), params(), |_l, j, t_in| {
        j != 1 && (j % 2 == 0 || t_in >= 0.8 - 1e-9)
    });
    s.run_to_end(2.0);
    let d = phase_duration(&s.out, 1);
    assert!(
        (d - 1.0).abs() <= DT + 1e-9,
        "phase lasted {d} s, expected nominal + 0.2 s"
    );
    let o = s.out.last().unwrap();
    assert_eq!(o.missed_contacts, 1);
    assert!(all_finite(&s.out));
    assert!(
        (o.com.xy() - nom.last().unwrap().com.xy()).norm() < 1e-3,
        "walk did not continue to its goal"
    );
}

#[test]
fn trot_phase_ends_only_when_both_swing_limbs_have_landed() {
    let plan = Plan::default_plan();
    // Find the first trot two-limb phase (one hand and the opposite foot in contact).
    let j = (0..plan.phases.len())
        .find(|&j| {
            let c = plan.in_contact(j);
            c.iter().filter(|&&x| x).count() == 2 && (c[Limb::LeftHand.index()] || c[Limb::RightHand.index()])
        })
        .unwrap();
    let nominal = plan.phases[j].duration;
    // In that phase one limb lands 0.1 s early, the other 0.1 s late.
    let swing: Vec<Limb> = Limb::ALL
        .into_iter()
        .filter(|l| !plan.in_contact(j)[l.index()])
        .collect();
    let (first, second) = (swing[0], swing[1]);
    let durations: Vec<f64> = plan.phases.iter().map(|p| p.duration).collect();
    let mut s = Scripted::new(plan, params(), move |l, k, t_in| {
        if k != j {
            return t_in >= durations[k] - 1e-9;
        }
        if l == first {
            t_in >= nominal - 0.1
        } else {
            assert_eq!(l, second);
            t_in >= nominal + 0.1
        }
    });
    s.run_to_end(1.0);
    let d = phase_duration(&s.out, j);
    assert!(
        (d - (nominal + 0.1)).abs() <= 2.0 * DT + 1e-9,
        "trot phase lasted {d} s, expected {} s",
        nominal + 0.1
    );
    assert_eq!(s.out.last().unwrap().missed_contacts, 0);
    assert!(max_dv(&s.out) <= A_MAX * DT);
}

#[test]
fn window_stays_equal_to_the_shifted_plan_through_extensions_and_landings() {
    // Late contacts (Fig. 8(c)) on the default plan, which also changes the CoM height: after
    // every cycle the cached window must equal the plan re-sampled with the shifted timeline,
    // whether it was shifted (flat height, constant ratio) or re-sampled.
    let plan = Plan::default_plan();
    let durations: Vec<f64> = plan.phases.iter().map(|p| p.duration).collect();
    let mut s = Scripted::new(plan, params(), move |_l, j, t_in| {
        t_in >= durations[j] + 0.1 - 1e-9
    });
    let mut extensions = 0;
    while s.gen.time() < 20.0 {
        let before = s.gen.output().timing_shift;
        let o = s.step();
        if (o.timing_shift - before - DT).abs() < 1e-12 {
            extensions += 1;
        }
        assert_window_fresh(&s.gen);
    }
    assert!(extensions > 100, "only {extensions} extension cycles");
}

/// The cached long-term window equals the plan re-sampled with the timeline in force.
fn assert_window_fresh(g: &Generator) {
    let fresh = g.resampled_window();
    for (i, d) in fresh.iter().enumerate() {
        let w = g.window_node(i as isize);
        for a in 0..2 {
            assert!(
                (w.u[a] - d.u[a]).abs() < 1e-12 && (w.omega[a] - d.omega[a]).abs() < 1e-12,
                "t={} node {i} axis {a}: (u, ω) = ({}, {}) vs re-sampled ({}, {})",
                g.time(),
                w.u[a],
                w.omega[a],
                d.u[a],
                d.omega[a]
            );
        }
    }
}

#[test]
fn window_stays_equal_to_the_plan_through_stretched_ramps_height_offsets_and_a_replan() {
    // Late contacts stretch the default plan's CoM-height ramps (window shifted, pendulums
    // recomputed up to the ramp's end), with a non-zero angular momentum term σ, an online
    // height offset (blend running: re-sampled), a replan mid-walk (plan origin ≠ 0) and a
    // cloned generator (FMU state save/restore) carrying on.
    let plan = Plan::default_plan();
    let durations: Vec<f64> = plan.phases.iter().map(|p| p.duration).collect();
    let p = Params {
        sigma: [1.5, -2.0],
        ..params()
    };
    let mut s = Scripted::new(plan, p, move |_l, j, t_in| t_in >= durations[j] + 0.15 - 1e-9);
    let mut extensions = 0;
    let mut offset = 0.0;
    let mut replanned = false;
    while s.gen.time() < 16.0 {
        let t = s.gen.time();
        if (t - 3.0).abs() < 1e-9 {
            offset = -0.03;
        }
        if !replanned && t >= 7.0 {
            // The replan's durations differ from the script's, which then lands when the
            // new plan's maximum is reached (missed contacts): still a valid walk.
            s.gen.replan(Plan::default_plan()).unwrap();
            replanned = true;
        }
        if (t - 9.0).abs() < 1e-9 {
            s.gen = s.gen.clone();
        }
        let mut input = s.input();
        input.modification.com_height_offset = offset;
        let before = s.gen.output().timing_shift;
        let o = *s.gen.step(&input).unwrap();
        if (o.timing_shift - before - DT).abs() < 1e-12 {
            extensions += 1;
        }
        assert_window_fresh(&s.gen);
    }
    assert!(replanned);
    assert!(extensions > 150, "only {extensions} extension cycles");
}

/// Stairs: every step lands 0.1 m higher, the CoM height ramps up step by step (a waypoint
/// at the end of every double support) and the double-support ratios differ per axis, so
/// Σ α p_z differs between x and y.
fn stairs_plan() -> Plan {
    let mut p = PlanText::new(0.8);
    p.phase(1.0)
        .contact("left_foot", [0.0, 0.1, 0.0], 0.5)
        .contact("right_foot", [0.0, -0.1, 0.0], 0.5);
    let (mut l, mut r) = ((0.0, 0.0), (0.0, 0.0));
    for k in 0..6 {
        p.phase(0.8);
        if k % 2 == 0 {
            p.contact("left_foot", [l.0, 0.1, l.1], 1.0);
            r = (l.0 + 0.25, 0.1 * (k + 1) as f64);
        } else {
            p.contact("right_foot", [r.0, -0.1, r.1], 1.0);
            l = (r.0 + 0.25, 0.1 * (k + 1) as f64);
        }
        p.phase(0.4)
            .field("com_height", 0.8 + 0.1 * (k + 1) as f64)
            .contact("left_foot", [l.0, 0.1, l.1], "[0.3, 0.6, 0.5]")
            .contact("right_foot", [r.0, -0.1, r.1], "[0.7, 0.4, 0.5]");
    }
    p.phase(2.0)
        .contact("left_foot", [l.0, 0.1, l.1], 0.5)
        .contact("right_foot", [r.0, -0.1, r.1], 0.5);
    p.plan()
}

#[test]
fn window_stays_equal_to_the_plan_on_stairs_with_per_axis_pendulum_heights() {
    let plan = stairs_plan();
    let durations: Vec<f64> = plan.phases.iter().map(|p| p.duration).collect();
    let p = Params {
        sigma: [0.5, 1.0],
        ..params()
    };
    let mut s = Scripted::new(plan, p, move |_l, j, t_in| t_in >= durations[j] + 0.1 - 1e-9);
    let mut extensions = 0;
    let mut axes_differ = 0;
    while s.gen.time() < 10.0 {
        let before = s.gen.output().timing_shift;
        let o = s.step();
        if (o.timing_shift - before - DT).abs() < 1e-12 {
            extensions += 1;
        }
        let w = s.gen.window_node(s.gen.params().preview_steps as isize / 2);
        axes_differ += (w.omega[0] != w.omega[1]) as usize;
        assert_window_fresh(&s.gen);
    }
    assert!(extensions > 100, "only {extensions} extension cycles");
    assert!(
        axes_differ > 100,
        "per-axis pendulums seen in only {axes_differ} cycles"
    );
}
