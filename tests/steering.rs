//! Steerable walking (issue 12): velocity commands with footsteps generated on a receding
//! horizon, turning, stopping and starting, orientation and base-yaw references, idle limbs
//! with the body, and the window invariant, the timing adjustment and the support polygon in
//! command mode.

mod common;
use common::steer::*;
use multicontact_com::generator::params::{Gait, Params};
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Command, CommandMode, Generator, Output, StepError, StepInput};
use nalgebra::{Vector2, Vector3};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Largest horizontal CoM acceleration of these walks [m/s²]: ω² ≈ 12.3 s⁻² (CoM at 0.8 m)
/// times the largest CoM-ZMP distance of a step (≈ 0.15 m); measured ≤ 1.7 m/s². Velocity
/// continuity means |Δv| ≤ A_MAX·ΔT every cycle.
const A_MAX: f64 = 2.0;

/// What every cycle of a command run is checked for.
#[derive(Default, Debug)]
struct Seen {
    /// Largest window error (cache − re-sampled plan).
    window: f64,
    /// Smallest depth of the generated and the feasible ZMP in the support polygon [m].
    zmp: f64,
    feasible: f64,
    /// Cycles with overlapping soles.
    overlaps: usize,
    /// Largest |Δv| [m/s], |a| [m/s²], |Δp| − |v|ΔT [m] between cycles.
    dv: f64,
    acc: f64,
    dp: f64,
    /// Switches that took effect: (mode, boundary time, cycle time).
    switches: Vec<(CommandMode, f64, f64)>,
}

/// Run `g` to `t_end` with `command(t)`, sensing through `landing` when given, checking
/// every cycle (window invariant, support polygon, soles, continuity).
fn checked(
    g: &mut Generator,
    t_end: f64,
    mut command: impl FnMut(f64) -> Command,
    landing: Option<&dyn Fn(f64) -> bool>,
) -> (Vec<Output>, Seen) {
    let mut seen = Seen {
        zmp: f64::INFINITY,
        feasible: f64::INFINITY,
        ..Seen::default()
    };
    let mut out = vec![*g.output()];
    while g.time() < t_end - 1e-9 {
        let c = command(g.time());
        let input = match landing {
            Some(f) => sensed(g, c, f),
            None => StepInput {
                command: c,
                ..StepInput::default()
            },
        };
        let o = *g.step(&input).unwrap();
        let last = out.last().unwrap();
        seen.window = seen.window.max(window_error(g));
        let h = support(g);
        seen.zmp = seen.zmp.min(depth(&h, &o.zmp.xy()));
        seen.feasible = seen.feasible.min(depth(&h, &o.feasible_zmp.xy()));
        seen.overlaps += feet_overlap(g) as usize;
        seen.dv = seen.dv.max((o.com_vel - last.com_vel).norm());
        seen.acc = seen.acc.max(o.com_acc.xy().norm());
        seen.dp = seen
            .dp
            .max((o.com - last.com).norm() - last.com_vel.norm().max(o.com_vel.norm()) * DT);
        if let Some((m, at)) = o.notices.command_switch {
            seen.switches.push((m, at, o.time));
        }
        out.push(o);
    }
    // The generated phases obey every rule of the plan format (nested contact sets, limbs
    // in contact do not slide, ratios sum to 1, disjoint soles, step lengths).
    if let Err(e) = g.plan().validate() {
        panic!("the working plan is not a valid plan: {e}");
    }
    (out, seen)
}

fn default_gen(params: Params) -> Generator {
    Generator::new(params, Plan::default_plan()).unwrap()
}

/// Left-minus-right foot position of the output, and the feet's headings.
fn stance(o: &Output) -> (Vector2<f64>, [f64; 2]) {
    (
        (o.limbs[0].position - o.limbs[1].position).xy(),
        [heading(&o.limbs[0].orientation), heading(&o.limbs[1].orientation)],
    )
}

#[test]
fn turn_in_place_by_90_degrees_ends_at_the_commanded_yaw() {
    let w = 0.3;
    let n = (FRAC_PI_2 / (w * DT)).round();
    let (t0, t1) = (0.5, 0.5 + n * DT);
    let mut g = default_gen(Params::default());
    let mut cycles = 0usize;
    let (out, seen) = checked(
        &mut g,
        20.0,
        |t| {
            if t < t0 - 1e-9 {
                Command::default()
            } else if t < t1 - 1e-9 {
                cycles += 1;
                walk(0.0, 0.0, w)
            } else {
                stop()
            }
        },
        None,
    );
    assert_eq!(cycles as f64, n);
    let commanded = w * n * DT;
    assert!((commanded - FRAC_PI_2).abs() < w * DT);
    let o = out.last().unwrap();
    assert_eq!(g.command_mode(), CommandMode::Stop);
    // Both feet and the base at the commanded total yaw.
    let (lr, headings) = stance(o);
    assert!(
        (o.base_yaw - commanded).abs() < 1e-9,
        "base yaw {} vs commanded {commanded}",
        o.base_yaw
    );
    for h in headings {
        assert!(
            (wrap(h - commanded)).abs() < 1e-9,
            "foot heading {h} vs {commanded}"
        );
    }
    // Side by side at the nominal step width about the base.
    let want = Vector2::new(-commanded.sin(), commanded.cos()) * 0.2;
    assert!((lr - want).norm() < 1e-9, "left − right {lr:?} vs {want:?}");
    let mid = (o.limbs[0].position + o.limbs[1].position).xy() * 0.5;
    assert!(mid.norm() < 1e-9, "turned about the base: mid-feet {mid:?}");
    // The CoM at rest over the centre of the final double support.
    assert!(
        (o.com.xy() - mid).norm() < 1e-4 && o.com_vel.norm() < 1e-4,
        "{:?} {:?}",
        o.com,
        o.com_vel
    );
    // Every cycle: disjoint soles, ZMP inside the rotated support polygon, exact window.
    assert_eq!(seen.overlaps, 0);
    assert!(seen.zmp > 0.02 && seen.feasible > 0.02, "{seen:?}");
    assert!(seen.window < 1e-12, "{seen:?}");
    assert!(seen.dv <= A_MAX * DT, "{seen:?}");
    // Turning in place: the base (CoM) never moved more than the sway.
    assert!(out.iter().all(|o| o.com.xy().norm() < 0.1));
}

/// Centre and radius of the least-squares circle through `p` (Kåsa fit).
fn fit_circle(p: &[Vector2<f64>]) -> (Vector2<f64>, f64) {
    // x² + y² = 2 a x + 2 b y + c.
    let mut m = nalgebra::Matrix3::zeros();
    let mut r = Vector3::zeros();
    for q in p {
        let row = Vector3::new(2.0 * q.x, 2.0 * q.y, 1.0);
        m += row * row.transpose();
        r += row * q.norm_squared();
    }
    let s = m.lu().solve(&r).unwrap();
    let c = Vector2::new(s.x, s.y);
    (c, (s.z + c.norm_squared()).sqrt())
}

#[test]
fn circle_has_the_commanded_radius_and_returns_to_the_start() {
    let (v, w) = (0.2, 0.2);
    let t0 = 0.5;
    let t1 = t0 + TAU / w;
    let mut g = default_gen(Params::default());
    let (out, seen) = checked(
        &mut g,
        t1 + 10.0,
        |t| {
            if t < t0 {
                Command::default()
            } else if t < t1 {
                walk(v, 0.0, w)
            } else {
                stop()
            }
        },
        None,
    );
    let path: Vec<Vector2<f64>> = out
        .iter()
        .filter(|o| o.time > t0 + 3.0 && o.time < t1)
        .map(|o| o.com.xy())
        .collect();
    let (centre, radius) = fit_circle(&path);
    eprintln!("circle: centre {centre:?}, radius {radius}");
    assert!((radius - v / w).abs() < 0.05 * v / w, "radius {radius}");
    assert!(
        (centre - Vector2::new(0.0, v / w)).norm() < 0.05,
        "centre {centre:?}"
    );
    let o = out.last().unwrap();
    eprintln!("circle: final CoM {:?}, base yaw {}", o.com.xy(), o.base_yaw);
    assert!(o.com.xy().norm() < 0.1, "final CoM {:?}", o.com);
    assert!((o.base_yaw - TAU).abs() < 0.05, "base yaw {}", o.base_yaw);
    assert!(o.com_vel.norm() < 1e-3);
    assert_eq!(seen.overlaps, 0);
    assert!(seen.zmp > 0.02 && seen.window < 1e-12, "{seen:?}");
}

#[test]
fn sideways_and_backwards_walks_go_the_commanded_distance() {
    for (vx, vy) in [(0.0, 0.1), (0.0, -0.1), (-0.1, 0.0)] {
        let mut g = default_gen(Params::default());
        let (out, seen) = checked(
            &mut g,
            20.0,
            |t| if t < 12.0 { walk(vx, vy, 0.0) } else { stop() },
            None,
        );
        let o = out.last().unwrap();
        let want = Vector2::new(vx, vy) * 12.0;
        eprintln!("walk ({vx}, {vy}): final CoM {:?}", o.com.xy());
        assert!(
            (o.com.xy() - want).norm() < 0.005,
            "({vx}, {vy}): final CoM {:?} vs {want:?}",
            o.com
        );
        assert!(o.base_yaw.abs() < 1e-12 && o.com_vel.norm() < 1e-3);
        assert_eq!(seen.overlaps, 0);
        assert!(
            seen.zmp > 0.02 && seen.window < 1e-12 && seen.dv <= A_MAX * DT,
            "{seen:?}"
        );
        // Sideways the inner foot never crosses: left stays left of right (lateral gap ≥
        // the minimum separation) in every planned phase.
        assert!(out
            .iter()
            .all(|o| o.limbs[0].position.y - o.limbs[1].position.y >= 0.16 - 1e-9));
    }
}

#[test]
fn velocity_steps_keep_the_com_smooth_and_clamp_once() {
    let mut g = default_gen(Params::default());
    let cmd = |t: f64| {
        if t < 1.0 {
            walk(0.0, 0.0, 0.0)
        } else if t < 10.0 {
            walk(0.3, 0.0, 0.0)
        } else if t < 20.0 {
            walk(-0.1, 0.0, 0.0)
        } else {
            stop()
        }
    };
    let (out, seen) = checked(&mut g, 30.0, cmd, None);
    // 0.3 m/s is above step.maxForward / step duration = 0.3 / 1.25 = 0.24 m/s: clamped.
    for o in &out[1..] {
        let t = o.time - DT;
        assert_eq!(o.notices.command_clamped, (1.0..10.0).contains(&t), "t = {t}");
    }
    let o = out.last().unwrap();
    let want = 0.24 * 9.0 - 0.1 * 10.0;
    eprintln!(
        "velocity steps: final x {} (want {want}), max |a| {}, max |Δv| {}",
        o.com.x, seen.acc, seen.dv
    );
    assert!((o.com.x - want).abs() < 0.005 && o.com.y.abs() < 1e-9);
    // No jump in position or velocity; acceleration within the pendulum's bound.
    assert!(seen.acc <= A_MAX, "{seen:?}");
    assert!(seen.dv <= A_MAX * DT, "{seen:?}");
    assert!(seen.dp <= 0.5 * A_MAX * DT * DT, "{seen:?}");
    assert!(seen.zmp > 0.02 && seen.window < 1e-12, "{seen:?}");
}

#[test]
fn trot_turns_in_command_mode_with_the_hands() {
    let mut p = Params::default();
    p.footsteps.gait = Gait::Trot;
    let mut g = default_gen(p);
    let (t0, t1, w) = (12.0, 30.0, 0.15);
    let mut phases = Vec::new();
    let (out, seen) = checked(
        &mut g,
        40.0,
        |t| {
            if t < t0 {
                Command::default()
            } else if t < t1 {
                walk(0.1, 0.0, w)
            } else {
                stop()
            }
        },
        None,
    );
    // The generated trot: two-limb supports on a diagonal pair (foot 0.6, hand 0.4) and
    // four-limb supports (0.3 / 0.2).
    let (walk_from, _, _) = seen.switches[0];
    assert_eq!(walk_from, CommandMode::Walk);
    for ph in &g.plan().phases {
        phases.push(
            ph.contacts
                .iter()
                .map(|c| c.as_ref().map(|c| c.ratio.z))
                .collect::<Vec<_>>(),
        );
    }
    let diag = |v: &Vec<Option<f64>>| {
        v == &vec![Some(0.6), None, None, Some(0.4)] || v == &vec![None, Some(0.6), Some(0.4), None]
    };
    let four = |v: &Vec<Option<f64>>| v == &vec![Some(0.3), Some(0.3), Some(0.2), Some(0.2)];
    let generated = &phases[phases.len() - 20..phases.len() - 1];
    assert!(generated.iter().all(|v| diag(v) || four(v)), "{generated:?}");
    let o = out.last().unwrap();
    let commanded = w * (t1 - t0);
    eprintln!(
        "trot: base yaw {} (commanded {commanded}), CoM {:?}",
        o.base_yaw, o.com
    );
    assert!((o.base_yaw - commanded).abs() < 1e-9);
    // The hands stand at the plan's placement about the base: 0.45 m ahead, ±0.25 m.
    let b = g.stop_target().unwrap();
    for (h, y) in [(2, 0.25), (3, -0.25)] {
        let q = o.limbs[h].position.xy() - Vector2::new(b.x, b.y);
        let local = Vector2::new(
            b.yaw.cos() * q.x + b.yaw.sin() * q.y,
            -b.yaw.sin() * q.x + b.yaw.cos() * q.y,
        );
        assert!(
            (local - Vector2::new(0.45, y)).norm() < 1e-9,
            "hand {h}: {local:?}"
        );
        assert!(wrap(heading(&o.limbs[h].orientation) - commanded).abs() < 1e-9);
        assert!(o.limbs[h].in_contact);
    }
    // The trot's lowered CoM (the plan's last waypoint) is kept.
    assert!((o.com.z - 0.55).abs() < 1e-12);
    assert_eq!(seen.overlaps, 0);
    assert!(
        seen.zmp > 0.02 && seen.window < 1e-12 && seen.dv <= A_MAX * DT,
        "{seen:?}"
    );
}

/// Durations of the phases of `out` between `t0` and `t1` that no foot but one stood in
/// (the biped single supports), by output phase number.
fn single_supports(out: &[Output], t0: f64, t1: f64) -> Vec<f64> {
    let mut d: Vec<(usize, f64, f64)> = Vec::new();
    for o in out.iter().filter(|o| o.time > t0 && o.time < t1) {
        let feet = o.limbs[0].in_contact as u8 + o.limbs[1].in_contact as u8;
        if feet != 1 {
            continue;
        }
        match d.last_mut() {
            Some(x) if x.0 == o.phase => x.2 = o.time,
            _ => d.push((o.phase, o.time, o.time)),
        }
    }
    // Drop the first and last (cut by the window).
    d.iter()
        .skip(1)
        .take(d.len().saturating_sub(2))
        .map(|x| x.2 - x.1 + DT)
        .collect()
}

#[test]
fn early_and_late_contacts_shift_the_generated_steps() {
    let cmd = |t: f64| if t < 15.0 { walk(0.2, 0.0, 0.1) } else { stop() };
    let mut on_time = default_gen(Params::default());
    let (nominal, _) = checked(&mut on_time, 20.0, cmd, Some(&|t_in| t_in >= 0.9 - 1e-9));
    for (name, at, shift) in [("early", 0.7, -0.2), ("late", 1.0, 0.1)] {
        let mut g = default_gen(Params::default());
        let (out, seen) = checked(&mut g, 20.0, cmd, Some(&move |t_in| t_in >= at - 1e-9));
        // Every generated single support lasts until its contact (± one cycle for the
        // debounce's first sample).
        let ss = single_supports(&out, 2.0, 15.0);
        eprintln!(
            "{name}: single supports {ss:?}, timing shift {}",
            out.last().unwrap().timing_shift
        );
        assert!(ss.len() >= 6, "{ss:?}");
        assert!(ss.iter().all(|d| (d - at).abs() <= DT + 1e-9), "{name}: {ss:?}");
        // The timing shift accumulates step by step as for planned phases (Fig. 8 b, c).
        let o = out.last().unwrap();
        let steps = (o.timing_shift / shift).round();
        assert!(
            steps >= 8.0 && (o.timing_shift - steps * shift).abs() < 0.01 * steps,
            "{name}: {}",
            o.timing_shift
        );
        assert_eq!(nominal.last().unwrap().timing_shift, 0.0);
        assert!(seen.window < 1e-12, "{name}: {seen:?}");
        assert_eq!(seen.overlaps, 0);
    }
}

#[test]
fn a_landed_foot_height_feeds_the_next_generated_step() {
    // Early contacts 3 cm above the generated contact: the reference at the first sample.
    let mut g = default_gen(Params::default());
    let (_, seen) = checked(
        &mut g,
        12.0,
        |_| walk(0.15, 0.0, 0.0),
        Some(&|t_in| t_in >= 0.75 - 1e-9),
    );
    assert!(seen.window < 1e-12);
    // In the working plan: a generated landing that has not happened yet is placed at the
    // height of the foot standing while it swings (that foot's landed height); one that
    // has happened was corrected to where the reference first touched: 0.2 m/s × 0.15 s =
    // 3 cm above, so the standing heights climb by 3 cm a step.
    let ph = &g.plan().phases;
    let (mut ahead, mut landed) = (0, 0);
    let mut heights = Vec::new();
    for k in 1..ph.len() - 1 {
        let single = |p: &multicontact_com::generator::plan::Phase| {
            (0..2).find(|&f| p.contacts[f].is_some() && p.contacts[1 - f].is_none())
        };
        let Some(f) = single(&ph[k]) else { continue };
        let Some(next) = ph[k + 1].contacts[1 - f].as_ref() else {
            continue;
        };
        if ph[k].line != 0 {
            continue; // a phase of the bundled plan
        }
        let stand = ph[k].contacts[f].as_ref().unwrap().position.z;
        heights.push(stand);
        if k + 1 > g.phase_index() {
            assert_eq!(
                next.position.z.to_bits(),
                stand.to_bits(),
                "phase {k}: generated at {} vs standing {stand}",
                next.position.z
            );
            ahead += 1;
        } else {
            assert!(
                (next.position.z - stand - 0.03).abs() < 1e-3,
                "phase {k}: landed {} vs standing {stand}",
                next.position.z
            );
            landed += 1;
        }
    }
    eprintln!("standing heights {heights:?}");
    assert!(ahead >= 2 && landed >= 6, "{ahead} {landed}");
    assert!(
        heights.windows(2).all(|w| w[1] >= w[0]) && heights[landed] > 0.15,
        "{heights:?}"
    );
}

#[test]
fn bad_commands_are_refused_and_the_walk_goes_on() {
    let mut g = default_gen(Params::default());
    let mut reference = default_gen(Params::default());
    let good = StepInput {
        command: walk(0.2, 0.0, 0.1),
        ..StepInput::default()
    };
    for _ in 0..600 {
        g.step(&good).unwrap();
        reference.step(&good).unwrap();
    }
    for (field, bad) in [
        ("command.velocity.x", walk(f64::NAN, 0.0, 0.1)),
        ("command.velocity.y", walk(0.2, f64::INFINITY, 0.1)),
        ("command.yawRate", walk(0.2, 0.0, f64::NEG_INFINITY)),
    ] {
        let before = *g.output();
        let input = StepInput { command: bad, ..good };
        match g.step(&input) {
            Err(StepError::NonFiniteCommand { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: {other:?}"),
        }
        assert_eq!(*g.output(), before, "{field}: nothing changed");
    }
    assert!(matches!(
        CommandMode::from_code(3),
        Err(StepError::UnknownCommandMode { value: 3 })
    ));
    assert!(matches!(
        CommandMode::from_code(-1),
        Err(StepError::UnknownCommandMode { value: -1 })
    ));
    assert_eq!(CommandMode::from_code(2), Ok(CommandMode::Stop));
    // It keeps walking with the previous command: exactly as a run that never saw them.
    for _ in 0..600 {
        g.step(&good).unwrap();
        reference.step(&good).unwrap();
    }
    assert_eq!(g.output(), reference.output());
    assert!(g.output().com.x > 0.3);
}

#[test]
fn plan_commands_stop_commands_and_a_new_plan_switch_at_step_boundaries() {
    let mut g = default_gen(Params::default());
    let mut replanned_at = None;
    let mut seen_all = Vec::new();
    let mut stood = None;
    let cmd = |t: f64| {
        if t < 3.2 {
            Command::default()
        } else if t < 10.0 {
            walk(0.2, 0.05, 0.15)
        } else if t < 16.0 {
            stop()
        } else {
            walk(0.1, 0.0, -0.2)
        }
    };
    let mut out = vec![*g.output()];
    let (mut dv, mut zmp, mut window) = (0.0f64, f64::INFINITY, 0.0f64);
    while g.time() < 40.0 {
        let t = g.time();
        let mut c = cmd(t);
        // From 22 s: back to a plan, given in the first double support after 22 s.
        if t >= 22.0 && replanned_at.is_none() {
            let o = g.output();
            if o.limbs[0].in_contact && o.limbs[1].in_contact {
                let (l, r) = (o.limbs[0].position, o.limbs[1].position);
                let toml = format!(
                    "initial_com_height = 0.8\n\
                     [[phase]]\nduration = 1.0\n[phase.contacts.left_foot]\nposition = [{}, {}, {}]\nyaw = {}\nratio = 0.5\n[phase.contacts.right_foot]\nposition = [{}, {}, {}]\nyaw = {}\nratio = 0.5\n",
                    l.x, l.y, l.z, g.plan().phases[g.phase_index()].contacts[0].as_ref().unwrap().yaw,
                    r.x, r.y, r.z, g.plan().phases[g.phase_index()].contacts[1].as_ref().unwrap().yaw
                );
                g.replan(Plan::from_toml_str(&toml).unwrap()).unwrap();
                replanned_at = Some(t);
            }
        }
        if replanned_at.is_some() {
            c = Command::default();
        }
        let o = *g
            .step(&StepInput {
                command: c,
                ..StepInput::default()
            })
            .unwrap();
        if let Some(s) = o.notices.command_switch {
            seen_all.push((s.0, s.1, o.time, o.phase_start));
        }
        if (15.9..16.0).contains(&o.time) {
            stood = Some(o);
        }
        dv = dv.max((o.com_vel - out.last().unwrap().com_vel).norm());
        zmp = zmp.min(depth(&support(&g), &o.feasible_zmp.xy()));
        window = window.max(window_error(&g));
        out.push(o);
    }
    eprintln!("switches {seen_all:?}, replanned at {replanned_at:?}");
    // Walk at a boundary after 3.2 s, stop after 10 s, walk again after 16 s.
    let modes: Vec<CommandMode> = seen_all.iter().map(|s| s.0).collect();
    assert_eq!(
        modes,
        vec![CommandMode::Walk, CommandMode::Stop, CommandMode::Walk]
    );
    for &(_, at, now, _) in &seen_all {
        // The boundary is a phase boundary at or after the cycle that asked: the phase that
        // began there follows a different one.
        assert!(at >= now - 2.0 * DT, "boundary {at} before the switch at {now}");
        let k = out
            .iter()
            .position(|o| (o.phase_start - at).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no phase began at {at}"));
        assert_ne!(out[k].phase, out[k - 1].phase);
    }
    // Stopped: the CoM at rest over the centre of the final double support.
    let s = stood.unwrap();
    let mid = (s.limbs[0].position + s.limbs[1].position).xy() * 0.5;
    assert!(
        (s.com.xy() - mid).norm() < 1e-3 && s.com_vel.norm() < 1e-3,
        "{:?} {:?} {mid:?}",
        s.com,
        s.com_vel
    );
    assert!(replanned_at.is_some());
    assert_eq!(g.command_mode(), CommandMode::Plan);
    assert!(dv <= A_MAX * DT, "|Δv| {dv}");
    assert!(
        zmp >= -1e-9,
        "feasible ZMP outside the support polygon by {}",
        -zmp
    );
    assert!(window < 1e-12, "window error {window}");
}

#[test]
fn orientations_are_fixed_in_contact_and_smooth_in_swing() {
    let mut g = default_gen(Params::default());
    let (out, _) = checked(
        &mut g,
        20.0,
        |t| if t < 14.0 { walk(0.15, 0.0, 0.25) } else { stop() },
        None,
    );
    for w in out.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        for i in 0..2 {
            let (la, lb) = (&a.limbs[i], &b.limbs[i]);
            let q = |o: &[f64; 4]| {
                nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(o[0], o[1], o[2], o[3]))
            };
            // Unit quaternions that never flip sign between cycles.
            let norm: f64 = lb.orientation.iter().map(|x| x * x).sum();
            assert!((norm - 1.0).abs() < 1e-12);
            let dot: f64 = la
                .orientation
                .iter()
                .zip(&lb.orientation)
                .map(|(x, y)| x * y)
                .sum();
            assert!(dot > 0.0);
            if la.in_contact && lb.in_contact {
                assert_eq!(lb.angular_velocity, Vector3::zeros());
                assert_eq!(la.orientation, lb.orientation);
                continue;
            }
            // The angular velocity output integrates to the next orientation.
            let d = q(&lb.orientation) * q(&la.orientation).inverse();
            let w_fd = d.scaled_axis() / DT;
            let w_mid = (la.angular_velocity + lb.angular_velocity) * 0.5;
            assert!(
                (w_fd - w_mid).norm() < 2e-3 * (1.0 + w_mid.norm()),
                "{i} at {}: {w_fd:?} vs {w_mid:?}",
                b.time
            );
        }
        // Lift-off and landing at zero angular velocity: at lift-off it grows from zero with
        // the cubic law (a swing foot turns by up to two base turns, 2 × max_turn = 0.8 rad:
        // at most 6·0.8/T² · ΔT ≈ 0.05 rad/s one cycle in, T = 0.7 s transfer); through the
        // approach the landing orientation is held.
        for i in 0..2 {
            let (la, lb) = (&a.limbs[i], &b.limbs[i]);
            if la.in_contact && !lb.in_contact {
                assert_eq!(la.angular_velocity, Vector3::zeros());
                assert!(
                    lb.angular_velocity.norm() < 0.05,
                    "{i} at {}: {:?}",
                    b.time,
                    lb.angular_velocity
                );
            }
            if !la.in_contact && lb.in_contact {
                assert_eq!(la.angular_velocity, Vector3::zeros(), "{i} at {}", b.time);
                assert_eq!(lb.angular_velocity, Vector3::zeros());
            }
        }
        // The base yaw is continuous, its rate its derivative.
        let fd = (b.base_yaw - a.base_yaw) / DT;
        assert!(
            (fd - 0.5 * (a.base_yaw_rate + b.base_yaw_rate)).abs() < 1e-3,
            "{} {fd}",
            b.time
        );
    }
    // The base yaw is the mean of the feet's yaws while both stand.
    let o = out.last().unwrap();
    let (_, h) = stance(o);
    assert!((wrap(o.base_yaw - 0.5 * (h[0] + h[1]))).abs() < 1e-9);
    // Turned: 0.25 rad/s for 14 s.
    assert!((o.base_yaw - 0.25 * 14.0).abs() < 1e-9, "{}", o.base_yaw);
}

#[test]
fn idle_hands_stay_with_the_body() {
    // Command mode: the hands settle at their idle pose beside the hips and follow the turns.
    let mut g = default_gen(Params::default());
    let (out, _) = checked(&mut g, 16.0, |_| walk(0.2, 0.0, 0.2), None);
    for o in out.iter().filter(|o| o.time > 3.0) {
        for (h, y) in [(2, 0.25), (3, -0.25)] {
            let d = o.limbs[h].position - o.com;
            let (s, c) = o.base_yaw.sin_cos();
            let local = Vector3::new(c * d.x + s * d.y, -s * d.x + c * d.y, d.z);
            assert!(
                (local - Vector3::new(0.0, y, -0.2)).norm() < 1e-9,
                "t = {}: hand {h} at {local:?}",
                o.time
            );
        }
    }
    // Plan mode with idleLimbsFollowBase: the bundled walk's hands stay within reach of the
    // CoM through the biped part (parked, they sit up to 1.7 m ahead) and still land at
    // their contacts.
    for follow in [false, true] {
        let mut p = Params::default();
        p.footsteps.idle_follow_base = follow;
        let mut g = default_gen(p);
        let (out, _) = checked(&mut g, 12.0, |_| Command::default(), None);
        let far = out
            .iter()
            .filter(|o| o.time < 8.5)
            .map(|o| (o.limbs[2].position - o.com).xy().norm())
            .fold(0.0, f64::max);
        eprintln!("follow {follow}: hands up to {far} m from the CoM in the biped part");
        if follow {
            assert!(far < 0.3, "{far}");
        } else {
            assert!(far > 1.0, "{far}");
        }
        let landed = out.iter().find(|o| o.limbs[2].in_contact).unwrap();
        let c = g
            .plan()
            .phases
            .iter()
            .find_map(|p| p.contacts[2].as_ref())
            .unwrap();
        assert_eq!(landed.limbs[2].position, c.position);
    }
}

#[test]
fn a_long_walk_drops_past_phases_in_place() {
    let mut g = default_gen(Params::default());
    let cap = g.plan().phases.capacity();
    let cmd = |t: f64| match ((t / 10.0) as i32) % 4 {
        0 => walk(0.2, 0.0, 0.2),
        1 => walk(0.15, -0.05, -0.3),
        2 => stop(),
        _ => walk(-0.1, 0.05, 0.1),
    };
    let (out, seen) = checked(&mut g, 200.0, cmd, None);
    assert!(g.phase_offset() > 100, "{}", g.phase_offset());
    assert_eq!(g.plan().phases.capacity(), cap, "the working plan reallocated");
    assert!(
        out.windows(2).all(|w| w[1].phase >= w[0].phase),
        "phase numbers keep increasing"
    );
    assert!(
        seen.window < 1e-12 && seen.zmp > 0.02 && seen.overlaps == 0,
        "{seen:?}"
    );
    // A clone keeps the reserve (a receding horizon must not reallocate after an FMU state).
    let c = g.clone();
    assert!(c.plan().phases.capacity() >= cap);
}

#[test]
fn starting_from_standing_waits_for_no_phase_and_converges() {
    // After the bundled plan's end the robot stands: walking starts one cycle later with a
    // support phase (the weight still shared), and a stop from 0.3 m/s comes to rest.
    let mut g = default_gen(Params::default());
    let end = g.timeline().plan_end();
    let (out, seen) = checked(
        &mut g,
        end + 25.0,
        |t| {
            if t < end + 1.0 {
                Command::default()
            } else if t < end + 12.0 {
                walk(0.3, 0.0, 0.0)
            } else {
                stop()
            }
        },
        None,
    );
    let (m, at, now) = seen.switches[0];
    assert_eq!(m, CommandMode::Walk);
    assert!((at - now).abs() < 1e-9, "walk started at {at}, asked at {now}");
    let o = out.last().unwrap();
    let mid = (o.limbs[0].position + o.limbs[1].position).xy() * 0.5;
    assert!((o.com.xy() - mid).norm() < 1e-3 && o.com_vel.norm() < 1e-3);
    assert!(
        seen.dv <= A_MAX * DT && seen.window < 1e-12 && seen.zmp > 0.02,
        "{seen:?}"
    );
    let _ = PI;
}

#[test]
fn a_gait_change_lands_the_hands_and_lifts_them_again() {
    let mut g = default_gen(Params::default());
    let mut p = g.params().clone();
    let (_, seen) = checked(&mut g, 6.0, |_| walk(0.15, 0.0, 0.1), None);
    assert!(seen.window < 1e-12);
    // Trot from the next step boundary: the hands swing from beside the hips while the
    // feet share the load, land at the hand placement about the base, and the trot goes on.
    p.footsteps.gait = Gait::Trot;
    g.set_params(p.clone()).unwrap();
    let (out, seen) = checked(&mut g, 16.0, |_| walk(0.15, 0.0, 0.1), None);
    let first_hand = out
        .iter()
        .position(|o| o.limbs[2].in_contact && o.limbs[3].in_contact)
        .unwrap();
    let o = &out[first_hand];
    assert!(
        !out[first_hand - 1].limbs[2].in_contact,
        "both hands land at once"
    );
    assert!(o.limbs.iter().all(|l| l.in_contact), "a four-limb support");
    for (h, y) in [(2usize, 0.25), (3, -0.25)] {
        let (s, c) = o.base_yaw.sin_cos();
        let mid = (o.limbs[0].position + o.limbs[1].position).xy() * 0.5;
        let d = o.limbs[h].position.xy() - mid;
        let local = Vector2::new(c * d.x + s * d.y, -s * d.x + c * d.y);
        // Relative to the feet's midpoint the placement differs by the last step's offset.
        assert!(
            (local.x - 0.45).abs() < 0.2 && (local.y - y).abs() < 0.05,
            "hand {h}: {local:?}"
        );
    }
    assert!(out.last().unwrap().limbs.iter().filter(|l| l.in_contact).count() >= 2);
    assert!(
        seen.window < 1e-12 && seen.zmp > 0.0 && seen.dv <= A_MAX * DT,
        "{seen:?}"
    );
    // Back to biped: the hands lift off in a double support and follow the base again.
    p.footsteps.gait = Gait::Biped;
    g.set_params(p).unwrap();
    let (out, seen) = checked(&mut g, 26.0, |_| walk(0.15, 0.0, 0.1), None);
    let o = out.last().unwrap();
    assert!(!o.limbs[2].in_contact && !o.limbs[3].in_contact);
    let d = o.limbs[2].position - o.com;
    assert!(
        (d.norm() - (0.25f64.powi(2) + 0.2f64.powi(2)).sqrt()).abs() < 1e-9,
        "hand beside the hip: {d:?}"
    );
    assert!(
        seen.window < 1e-12 && seen.zmp > 0.0 && seen.dv <= A_MAX * DT,
        "{seen:?}"
    );
}

#[test]
fn stop_in_plan_mode_closes_the_feet_biped_and_trot() {
    // Mid-biped (5 s) and mid-trot (14 s) of the bundled plan: the current step is
    // finished, the feet (and in the trot the hands) are closed about the base of the last
    // landed foot, and the robot stands with the CoM at rest over its support.
    for (t_stop, limbs) in [(5.0, 2usize), (14.0, 4)] {
        let mut g = default_gen(Params::default());
        let (out, seen) = checked(
            &mut g,
            t_stop + 10.0,
            |t| if t < t_stop { Command::default() } else { stop() },
            None,
        );
        assert_eq!(seen.switches.len(), 1);
        let (m, at, now) = seen.switches[0];
        assert_eq!(m, CommandMode::Stop);
        assert!(
            at > now && at < now + 2.5,
            "stop boundary {at} for a stop at {now}"
        );
        let o = out.last().unwrap();
        assert_eq!(o.limbs.iter().filter(|l| l.in_contact).count(), limbs);
        let (lr, h) = stance(o);
        let b = g.stop_target().unwrap();
        let want = Vector2::new(-b.yaw.sin(), b.yaw.cos()) * 0.2;
        assert!((lr - want).norm() < 1e-9, "closed: {lr:?}");
        assert!(h.iter().all(|h| wrap(h - b.yaw).abs() < 1e-9));
        // At rest over the centre of the support (ratio-weighted: feet 0.3 / hands 0.2 in
        // the four-limb support).
        let ph = &g.plan().phases[g.phase_index()];
        let centre: Vector2<f64> = ph
            .contacts
            .iter()
            .flatten()
            .map(|c| c.position.xy() * c.ratio.z)
            .sum();
        assert!(
            (o.com.xy() - centre).norm() < 1e-3 && o.com_vel.norm() < 1e-3,
            "{:?} vs {centre:?}",
            o.com
        );
        assert!(
            seen.window < 1e-12 && seen.feasible > -1e-9 && seen.dv <= A_MAX * DT,
            "{seen:?}"
        );
    }
}

#[test]
fn a_serialized_command_walk_continues_bit_for_bit_without_allocating_more_storage() {
    use multicontact_com::fmi::snapshot::{decode, encode, encoded_len};
    let cmd = |t: f64| {
        if t < 12.0 {
            walk(0.2, 0.05, 0.2)
        } else {
            walk(0.1, 0.0, -0.3)
        }
    };
    let mut g = default_gen(Params::default());
    run(&mut g, 9.0, cmd, |_, _| {});
    let mut bytes = vec![0u8; encoded_len("test", &g).unwrap()];
    encode("test", &g, &mut bytes).unwrap();
    let mut h: Generator = decode("test", &bytes).unwrap();
    // The restored generator has the reserve of the original (no reallocation later).
    assert_eq!(h.plan().phases.capacity(), g.plan().phases.capacity());
    let a = run(&mut g, 20.0, cmd, |_, _| {});
    let b = run(&mut h, 20.0, cmd, |_, _| {});
    assert_eq!(a, b);
    assert_eq!(h.command_mode(), CommandMode::Walk);
}
