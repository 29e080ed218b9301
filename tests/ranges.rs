//! Every accepted value keeps every output finite and physical (issue 11 §1): property tests
//! over the whole accepted range of each parameter, online input and plan field. Accepted
//! means the core took it (`Generator::new`, `set_params`, `replan` returned Ok, `step`
//! returned Ok); physical means every output finite, the CoM within 1.5 m (horizontally) of
//! the centre of the contacts in force and its virtual pendulum (eq. 18: z_G − Σ α p_z per
//! axis) between the smallest height allowed and 5 m.

mod common;
use common::PlanText;
use multicontact_com::generator::plan::{MAX_STEP_LENGTH, MAX_STEP_RISE};
use multicontact_com::{Generator, Output, Params, Plan, StepInput};
use nalgebra::Vector3;
use proptest::prelude::*;

fn physical(o: &Output, min_h: f64) -> Result<(), String> {
    let finite = o
        .com
        .iter()
        .chain(o.com_vel.iter())
        .chain(o.com_acc.iter())
        .all(|v| v.is_finite())
        && o.zmp
            .iter()
            .chain(o.feasible_zmp.iter())
            .chain(o.planned_zmp.iter())
            .all(|v| v.is_finite())
        && o.omega.iter().all(|v| v.is_finite())
        && o.limbs.iter().all(|l| {
            l.position
                .iter()
                .chain(l.velocity.iter())
                .chain(l.ratio.iter())
                .all(|v| v.is_finite())
                && l.wrench
                    .force
                    .iter()
                    .chain(l.wrench.moment.iter())
                    .all(|v| v.is_finite())
        });
    if !finite {
        return Err(format!("t = {}: a non-finite output: {o:?}", o.time));
    }
    // The core's envelope (also what a restored FMU state must be inside).
    if let Some(why) = o.outside_envelope(min_h) {
        return Err(format!("t = {}: {why}", o.time));
    }
    Ok(())
}

/// Run `cycles` cycles with `input(cycle)`; every accepted cycle must be physical.
fn run(
    g: &mut Generator,
    cycles: usize,
    mut input: impl FnMut(usize, &Generator) -> StepInput,
) -> Result<(), String> {
    let min_h = g.params().min_pendulum_height;
    physical(g.output(), min_h)?;
    for k in 0..cycles {
        let i = input(k, g);
        if let Ok(o) = g.step(&i) {
            physical(o, min_h)?;
        }
    }
    Ok(())
}

/// The default parameters with one field set.
fn with(set: impl Fn(&mut Params)) -> Params {
    let mut p = Params::default();
    set(&mut p);
    p
}

/// Planned contacts for 3 s, then sensing without any contact force (every landing missed,
/// the QP at work) for 3 s: every accepted parameter set stays physical.
fn check_params(p: Params) -> Result<(), TestCaseError> {
    let Ok(mut g) = Generator::new(p.clone(), Plan::default_plan()) else {
        // Refused: e.g. a pendulum the dynamics check rejects (ω·ΔT > 1).
        return Ok(());
    };
    let n = (3.0 / p.dt) as usize;
    run(&mut g, n, |_, _| StepInput::default()).map_err(TestCaseError::fail)?;
    run(&mut g, n, |_, _| StepInput {
        contact_sensing: true,
        ..StepInput::default()
    })
    .map_err(TestCaseError::fail)
}

/// A walk of the default plan with one online input over its range; `modify(cycle, input)`
/// sets it (sensing on with the planned contacts' weight in the second half).
fn check_input(mut modify: impl FnMut(usize, &mut StepInput)) -> Result<(), TestCaseError> {
    let mut g = Generator::new(Params::default(), Plan::default_plan()).unwrap();
    run(&mut g, 4000, |k, g| {
        let mut i = StepInput {
            contact_sensing: k >= 2000,
            ..StepInput::default()
        };
        for (w, l) in i.wrench.iter_mut().zip(g.output().limbs.iter()) {
            w.force.z = if l.in_contact { 200.0 } else { 0.0 };
        }
        modify(k, &mut i);
        i
    })
    .map_err(TestCaseError::fail)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    // ---- every parameter over its accepted range, the others at their defaults ----------

    #[test]
    fn mass(v in 1.0f64..=1000.0) { check_params(with(|p| p.mass = v))?; }
    #[test]
    fn gravity(v in 1.0f64..=30.0) { check_params(with(|p| p.gravity = v))?; }
    #[test]
    fn dt(v in 0.0005f64..=0.1) { check_params(with(|p| { p.dt = v; p.preview_steps = ((1.6 / v) as usize).clamp(2, 100_000); }))?; }
    #[test]
    fn preview_steps(v in 2usize..=2000) { check_params(with(|p| p.preview_steps = v))?; }
    #[test]
    fn short_term_poles(fast in 0.0f64..1.0, tau in prop::array::uniform2(0.05f64..=2.0)) {
        let dt = Params::default().dt;
        check_params(with(|p| p.short_term_poles = [fast, (-dt / tau[0]).exp(), (-dt / tau[1]).exp()]))?;
    }
    #[test]
    fn sigma(v in prop::array::uniform2(-1.0f64..=1.0)) {
        // Up to the limit of the default plan: 0.5 m × m × its smallest g + z̈ (≈ 9.3 m/s²).
        check_params(with(|p| p.sigma = [v[0] * 0.5 * 65.0 * 9.3, v[1] * 0.5 * 65.0 * 9.3]))?;
    }
    #[test]
    fn min_pendulum_height(v in 0.01f64..=1.0) { check_params(with(|p| p.min_pendulum_height = v))?; }
    #[test]
    fn contact_threshold(v in 1e-3f64..=637.0) { check_params(with(|p| p.contact_threshold = v))?; }
    #[test]
    fn contact_debounce(v in 0u32..=1000) { check_params(with(|p| p.contact_debounce = v))?; }
    #[test]
    fn timing_margin(v in 0.0f64..=2.0) { check_params(with(|p| p.timing_margin = v))?; }
    #[test]
    fn landing_speed(v in 0.01f64..=2.0) { check_params(with(|p| p.landing_speed = v))?; }
    #[test]
    fn friction(v in 0.05f64..=2.0) { check_params(with(|p| p.friction = v))?; }

    // ---- every online input over any finite value (landing offsets are clamped, a height
    // offset out of range is refused), the others nominal ------------------------------------

    #[test]
    fn next_landing_offset(v in prop::array::uniform3(-1e6f64..1e6), on in 0usize..4000) {
        check_input(|k, i| if k >= on { i.modification.next_landing_offset = Vector3::from(v) })?;
    }
    #[test]
    fn current_duration_change(v in -1e6f64..1e6, on in 0usize..4000) {
        check_input(|k, i| if k >= on { i.modification.current_duration_change = v })?;
    }
    #[test]
    fn next_duration_change(v in -1e6f64..1e6, on in 0usize..4000) {
        check_input(|k, i| if k >= on { i.modification.next_duration_change = v })?;
    }
    #[test]
    fn com_height_offset(v in -1.0f64..1.0, on in 0usize..4000) {
        check_input(|k, i| if k >= on { i.modification.com_height_offset = v })?;
    }
    #[test]
    fn measured_forces(seed in any::<u64>(), scale in 0.0f64..1e5) {
        let mut rng = fastrand::Rng::with_seed(seed);
        check_input(|_, i| for w in i.wrench.iter_mut() {
            w.force = Vector3::new(rng.f64() - 0.5, rng.f64() - 0.5, rng.f64() - 0.5) * scale + w.force;
            w.moment = Vector3::new(rng.f64() - 0.5, rng.f64() - 0.5, rng.f64() - 0.5) * scale;
        })?;
    }
    #[test]
    fn measured_positions(seed in any::<u64>(), scale in 0.0f64..1e5) {
        let mut rng = fastrand::Rng::with_seed(seed);
        check_input(|_, i| {
            i.positions_measured = true;
            for p in i.measured_position.iter_mut() {
                *p = Vector3::new(rng.f64() - 0.5, rng.f64() - 0.5, rng.f64() - 0.5) * scale;
            }
        })?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    /// Random walks within the plan's ranges: step lengths and rises up to their limits,
    /// heights, durations; a plan the core accepts stays physical, planned and with late
    /// contacts.
    #[test]
    fn accepted_plans_stay_physical(
        steps in prop::collection::vec((0.0f64..1.0, -1.0f64..1.0, 0.0f64..1.0, 0.1f64..1.5, 0.05f64..0.6), 1..6),
        z0 in 0.3f64..1.2,
    ) {
        let mut p = PlanText::new(z0);
        let (mut l, mut r) = ([0.0, 0.1, 0.0], [0.0, -0.1, 0.0]);
        p.phase(1.0).contact("left_foot", l, 0.5).contact("right_foot", r, 0.5);
        for (k, &(len, side, rise, ss, ds)) in steps.iter().enumerate() {
            let (stance, swing) = if k % 2 == 0 { (l, &mut r) } else { (r, &mut l) };
            let stance_name = if k % 2 == 0 { "left_foot" } else { "right_foot" };
            *swing = [
                stance[0] + len * MAX_STEP_LENGTH * 0.9,
                stance[1] + if k % 2 == 0 { -0.2 } else { 0.2 } + 0.2 * side,
                stance[2] + (rise - 0.5) * MAX_STEP_RISE,
            ];
            p.phase(ss).contact(stance_name, stance, 1.0);
            let zc = l[2].max(r[2]) + z0;
            p.phase(ds).field("min", 0.05).field("com_height", zc).contact("left_foot", l, 0.5).contact("right_foot", r, 0.5);
        }
        p.phase(2.0).contact("left_foot", l, 0.5).contact("right_foot", r, 0.5);
        let Ok(plan) = Plan::from_toml_str(p.text()) else { return Ok(()) };
        let Ok(mut g) = Generator::new(Params::default(), plan.clone()) else { return Ok(()) };
        let n = ((plan.nominal_duration() + 1.0) / 0.005) as usize;
        run(&mut g, n, |_, _| StepInput::default()).map_err(TestCaseError::fail)?;
        let mut g = Generator::new(Params::default(), plan).unwrap();
        run(&mut g, n + 400, |_, g| common::scripted_input(g, |_, j, t_in| t_in >= g.plan().phases[j].duration + 0.1))
            .map_err(TestCaseError::fail)?;
    }
}

// ---- steering (issue 12): the command inputs and the footstep parameters ---------------

/// A walk by velocity command (0.2 m/s turning at 0.2 rad/s) for 15 s, then stop for 5 s,
/// with the planned contacts' weight fed back: every accepted footstep parameter set stays
/// physical.
fn check_command_params(p: Params) -> Result<(), TestCaseError> {
    use multicontact_com::generator::{Command, CommandMode};
    let Ok(mut g) = Generator::new(p, Plan::default_plan()) else {
        return Ok(());
    };
    run(&mut g, 4000, |k, g| {
        let mut i = StepInput {
            contact_sensing: true,
            ..StepInput::default()
        };
        for (w, l) in i.wrench.iter_mut().zip(g.output().limbs.iter()) {
            w.force.z = if l.in_contact { 200.0 } else { 0.0 };
        }
        i.command = Command {
            mode: if k < 3000 {
                CommandMode::Walk
            } else {
                CommandMode::Stop
            },
            velocity: [0.2, 0.0],
            yaw_rate: 0.2,
        };
        i
    })
    .map_err(TestCaseError::fail)?;
    // Every cycle was accepted (the time advances only on an accepted cycle).
    prop_assert!(g.time() > 19.99, "only {} s of 20 s ran", g.time());
    Ok(())
}

fn with_steps(set: impl Fn(&mut multicontact_com::generator::params::FootstepParams)) -> Params {
    with(|p| set(&mut p.footsteps))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, .. ProptestConfig::default() })]

    /// Any finite command (clamped to the step limits, never refused) from any cycle on.
    #[test]
    fn command_velocities(v in prop::array::uniform3(-100.0f64..100.0), on in 0usize..4000, stop in 0usize..4000) {
        use multicontact_com::generator::{Command, CommandMode};
        check_input(|k, i| if k >= on {
            i.command = Command {
                mode: if k >= on + stop { CommandMode::Stop } else { CommandMode::Walk },
                velocity: [v[0], v[1]],
                yaw_rate: v[2],
            };
        })?;
    }
    #[test]
    fn gait_durations(d in prop::array::uniform4(0.0f64..1.0), trot in any::<bool>()) {
        use multicontact_com::generator::params::Gait;
        check_command_params(with_steps(|f| {
            f.gait = if trot { Gait::Trot } else { Gait::Biped };
            f.single_support = 0.2 + 2.8 * d[0];
            f.double_support = 0.05 + 2.95 * d[1];
            f.trot_two_limb = 0.2 + 2.8 * d[2];
            f.trot_four_limb = 0.05 + 2.95 * d[3];
        }))?;
    }
    #[test]
    fn step_limits(width in 0.05f64..=1.0, fwd in 0.0f64..=1.0, back in 0.0f64..=1.0,
                   side in 0.0f64..=0.5, turn in 0.0f64..=1.5, sep in 0.0f64..=1.0) {
        check_command_params(with_steps(|f| {
            f.step_width = width;
            f.max_forward = fwd;
            f.max_backward = back;
            f.max_sideways = side;
            f.max_turn = turn;
            f.min_separation = sep;
        }))?;
    }
    #[test]
    fn idle_poses(v in prop::array::uniform3(-2.0f64..=2.0), limb in 0usize..4, follow in any::<bool>()) {
        check_command_params(with_steps(|f| {
            f.idle_follow_base = follow;
            f.idle_pose[limb] = v;
        }))?;
    }
}
