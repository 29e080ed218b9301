//! The generator core: pure Rust, no `unsafe`, no FFI types, no I/O.
//!
//! [`Generator::step`] is one control cycle of the paper, one stage per line:
//!
//! ```text
//!  input ─▶ check ─▶ room for generated phases ─▶ online modification (§I)
//!            ─▶ contact sensing + timing adjustment (§III-C) ─▶ footsteps of the velocity command
//!            │                                     │ TimelineChange, re-planned steps
//!            ▼                                     ▼
//!  window follows the timeline (eq. 17-22: shift or re-sample) ─▶ short-term tracking (eq. 23-26)
//!            ─▶ window slides one node, long-term solve (eq. 17-22) ─▶ CoM motion
//!            ─▶ limb references and orientations, base yaw (§III-C) ─▶ centroidal wrench (eq. 3)
//!            ─▶ feasible ZMP by force distribution (§IV-A, eq. 4-7) ─▶ output
//! ```
//!
//! Stages are types that own their state and invariant (private modules: `schedule` the
//! working plan in time, `contact_timing` §III-C, `window` the long-term window with its
//! invariant "cache = re-sampled plan", `height_offset` online CoM-height offsets,
//! `limb_refs` swing references, `modification`, `footsteps` the footstep generator of the
//! velocity commands; and [`distribution`]), and pass their
//! results to the next stage as values. The methods of the paper they use are the public modules: [`long_term`]
//! (eq. 17-22), [`short_term`] (eq. 23-26), [`height`] (CoM height waypoints), [`ratio`]
//! (eq. 12-13), [`sampler`] (the plan at one instant), [`timeline`], [`swing`], [`wrench`]
//! (eq. 3, 10-12), [`command`] (velocity commands and the commanded base path),
//! [`orientation`] and [`idle`] (limb orientations, idle limbs following the base).

pub mod command;
mod contact_timing;
mod cubic;
pub mod distribution;
mod error;
mod footsteps;
pub mod height;
mod height_offset;
pub mod idle;
mod input;
pub mod limb;
mod limb_refs;
pub mod long_term;
mod modification;
pub mod orientation;
mod output;
pub mod params;
mod pendulum;
pub mod plan;
pub mod ratio;
pub mod sampler;
mod schedule;
pub mod short_term;
mod state;
pub mod swing;
pub mod timeline;
mod window;
pub mod wrench;

pub use command::{Command, CommandMode, CommandPath, Pose2};
pub use contact_timing::MissedContact;
pub use error::{echo, echo_quoted, GeneratorError, StepError, MAX_ECHO};
pub use footsteps::MAX_STOP_STEPS;
pub use height_offset::HEIGHT_BLEND_TIME;
pub use input::{Modification, StepInput, MAX_HEIGHT_OFFSET, MAX_LANDING_OFFSET, MAX_LANDING_RISE};
pub use limb_refs::MIN_TRANSFER_TIME;
pub use output::{LimbOutput, Notices, Output, MAX_COM_DISTANCE, MAX_PENDULUM_HEIGHT};
pub use schedule::PARK_HEIGHT;
pub use state::{first_non_finite, first_real_beyond};

use contact_timing::ContactTiming;
use distribution::{DistributionSettings, Distributor};
use footsteps::{horizon_phases, Active, Footsteps};
use height_offset::HeightOffset;
use limb::LIMB_COUNT;
use limb_refs::LimbRefs;
use long_term::{LongTermState, NodeDynamics};
use modification::Modifications;
use output::{ComMotion, OutputParts};
use params::{ParamError, Params};
use pendulum::{check_sigma, dyn_err, node_dynamics};
use plan::Plan;
use schedule::Schedule;
use short_term::ShortTermAxis;
use timeline::Timeline;
use window::{Nodes, Window};

/// The online multi-contact CoM trajectory generator.
///
/// ```
/// use multicontact_com::generator::{Generator, StepInput};
/// use multicontact_com::generator::params::Params;
/// use multicontact_com::generator::plan::Plan;
///
/// // The bundled §IV-B walk, contacts exactly as planned (no sensing).
/// let mut g = Generator::new(Params::default(), Plan::default_plan()).unwrap();
/// for _ in 0..200 {
///     g.step(&StepInput::default()).unwrap();
/// }
/// let o = g.output();
/// assert!((o.time - 1.0).abs() < 1e-12);
/// assert!(o.com.iter().all(|v| v.is_finite()));
/// ```
#[derive(Clone, Debug)]
pub struct Generator {
    params: Params,
    /// The working plan in time (plan, timeline, origin).
    schedule: Schedule,
    /// The long-term window (eq. 17-22) and its solution.
    window: Window,
    /// Short-term tracking per horizontal axis (eq. 23-26).
    short: [ShortTermAxis; 2],
    /// Control cycles done (k).
    cycle: u64,
    /// Contact sensing and timing adjustment (§III-C).
    timing: ContactTiming,
    /// Online CoM-height offset (modification, landing correction, replan).
    height: HeightOffset,
    /// Limb references (swing paths, orientations, base yaw).
    limbs: LimbRefs,
    /// The footstep generator of the velocity commands.
    footsteps: Footsteps,
    /// The last online modification applied.
    modification: Modifications,
    /// Feasible-ZMP force distribution (§IV-A); its clarabel workspace is a cache that clones
    /// and deserialisation drop (rebuilt at the next QP).
    distributor: Distributor,
    output: Output,
}

impl Generator {
    /// Build a generator at t = 0, standing on the plan's first phase.
    pub fn new(params: Params, plan: Plan) -> Result<Self, GeneratorError> {
        params.validate()?;
        plan.validate()?;
        plan.check_slopes(params.friction, 0)?;
        let mut schedule = Schedule::new(plan, 0.0, &params)?;
        check_sigma(&params, &schedule.dynamics)?;
        schedule.reserve(schedule.len() + 2 * horizon_phases(&params));
        let mut hint = 0;
        let s0 = schedule.sample(0.0, &mut hint);
        let d0 = node_dynamics(&params, &s0).map_err(|m| dyn_err(&schedule.plan, 0, 0.0, m))?;
        let settings = DistributionSettings {
            friction: params.friction,
            ..Default::default()
        };
        // Params::validate has checked the friction coefficient, the only setting taken from it.
        let distributor = Distributor::new(settings).map_err(|e| ParamError::OutOfRange {
            field: "friction",
            value: params.friction,
            message: e.static_message(),
        })?;
        let mut g = Generator {
            window: Window::new(&params, d0),
            short: [ShortTermAxis::new(d0.u[0]), ShortTermAxis::new(d0.u[1])],
            cycle: 0,
            timing: ContactTiming::new(&schedule),
            height: HeightOffset::default(),
            limbs: LimbRefs::new(
                &schedule,
                &params,
                nalgebra::Vector3::new(d0.u[0], d0.u[1], s0.com_z[0]),
                params.footsteps.idle_follow_base,
            ),
            footsteps: Footsteps::new(&schedule.plan),
            modification: Modifications::default(),
            distributor,
            output: Output::default(),
            params,
            schedule,
        };
        g.window
            .refresh(&Nodes::of(&g.params, &g.schedule, &g.height, g.cycle));
        g.output = g.instant([0.0; LIMB_COUNT], Notices::default());
        Ok(g)
    }

    /// Advance one control cycle ΔT. On error nothing changes.
    pub fn step(&mut self, input: &StepInput) -> Result<&Output, StepError> {
        self.check_input(input)?;
        // Everything below is infallible: the input was the only thing that could be wrong.
        // Receding horizon: room for generated phases (phases of the past dropped in place).
        footsteps::make_room(
            &self.footsteps,
            &mut self.schedule,
            &mut self.timing,
            &mut self.limbs,
            &mut self.window,
            &self.params,
        );
        let (t, current) = (self.time(), self.timing.current);
        // §I: any locomotion parameter may change at any cycle.
        let (modified, landing_offset_clamped) = self.modification.apply(
            &input.modification,
            t,
            current,
            &mut self.schedule,
            &mut self.height,
            &self.params,
        );
        // §III-C: debounced contact detection, then the contact-timing adjustment.
        let limb_pos = self.limbs.positions();
        let normal_force = self
            .timing
            .sense(t, input, &limb_pos, &self.schedule, &self.params);
        let (change, missed_contact) = self.timing.adjust(
            t,
            input.contact_sensing,
            &mut self.schedule,
            &mut self.height,
            &limb_pos,
            self.modification.last.com_height_offset,
            &self.params,
        );
        // Velocity commands: switches at the next changeable step boundary, footsteps on a
        // receding horizon one step beyond the window's front node (issue 12).
        let front = (self.cycle + 1 + self.params.preview_steps as u64) as f64 * self.params.dt;
        let steps = self.footsteps.update(
            t,
            &input.command,
            change,
            &mut self.schedule,
            &mut self.height,
            self.timing.current,
            &self.params,
            front,
        );
        // Eq. 17-22: the window follows the changed timeline (shifted, or re-sampled — and
        // then every swing is planned again) and the re-planned steps.
        let nodes = Nodes::of(&self.params, &self.schedule, &self.height, self.cycle);
        if self.window.follow(change, modified, steps.resample_from, &nodes) {
            self.limbs.replan();
        } else {
            self.limbs.replan_limbs(&steps.replan);
        }
        // Eq. 23-26: short-term tracking of the long-term trajectory toward the next cycle.
        short_term::track(
            &mut self.short,
            &self.window.solution(),
            self.params.dt,
            self.params.short_term_poles,
        );
        self.cycle += 1;
        // Eq. 17-22: the window slides one node; the long-term trajectory of the new window.
        let nodes = Nodes::of(&self.params, &self.schedule, &self.height, self.cycle);
        self.window.slide(&nodes);
        // Limb references, CoM motion, centroidal wrench (eq. 3), feasible ZMP (§IV-A).
        let base = self.schedule.phase_base;
        let notices = Notices {
            landing_offset_clamped,
            missed_contact: missed_contact.map(|m| MissedContact {
                phase: m.phase + base,
                ..m
            }),
            command_clamped: steps.clamped,
            command_switch: steps.switched,
        };
        self.output = self.instant(normal_force, notices);
        Ok(&self.output)
    }

    /// The outputs of the current instant k·ΔT (also at t = 0 and right after a replan).
    fn instant(&mut self, normal_force: [f64; LIMB_COUNT], notices: Notices) -> Output {
        let t = self.time();
        let j = self.timing.current;
        // The plan now, as part of the current phase (the next cycle's timing adjustment
        // decides whether a phase due to end does), with node 0's CoM height.
        let mut now = self.schedule.sample_in_phase(j, t);
        now.com_z = self.height.add(self.window.height_now(&self.schedule, t), t);
        // CoM motion: horizontal from the short-term tracking, vertical from the height plan.
        let node = self.window.long.node(0);
        let motion = ComMotion::of([self.short[0].state, self.short[1].state], &node, &now);
        // Limb references and orientations: at the contact, where landed, along the swing
        // (§III-C, §IV-B), or following the base (the CoM, the feet's mean yaw) when idle.
        let follow = self.footsteps.follow_base(&self.params);
        let com = (motion.com, motion.com_vel);
        self.limbs
            .update(t, &self.schedule, &self.timing, &self.params, com, follow);
        // Eq. 3: the centroidal wrench this motion needs (L̇ = 0).
        let total = wrench::centroidal_wrench(
            self.params.mass,
            self.params.gravity,
            &motion.com,
            &motion.com_acc,
        );
        // §IV-A: realised by the current contacts — the α-split if feasible, else the QP.
        let contacts: distribution::ContactSet =
            std::array::from_fn(|i| self.schedule.plan.phases[j].contacts[i].as_ref());
        let dist = self.distributor.solve(&contacts, &total, &now.alpha);
        OutputParts {
            time: t,
            cycle: self.cycle,
            phase: self.schedule.phase_base + j,
            phase_start: self.schedule.start(j),
            phase_end: self.schedule.end(j),
            timing: &self.timing,
            motion: &motion,
            node: &node,
            long_term: &self.window.solution(),
            now: &now,
            limbs: &self.limbs.refs,
            attitudes: &self.limbs.attitude,
            quaternions: &self.limbs.quaternion,
            base_yaw: self.limbs.base_yaw(),
            distribution: &dist,
            qp_fallbacks: self.distributor.fallbacks(),
            normal_force,
            notices,
        }
        .output()
    }

    /// Check a per-cycle input as [`Self::step`] does, without running a cycle: every value
    /// finite, `com_height_offset` within [`Self::com_height_offset_range`].
    pub fn check_input(&self, input: &StepInput) -> Result<(), StepError> {
        input.check(self.com_height_offset_range())
    }

    /// The range of the `com_height_offset` modification \[m\]: down to the offset that makes
    /// the plan's lowest pendulum (eq. 18) exactly `min_pendulum_height` tall, up to
    /// [`input::MAX_HEIGHT_OFFSET`].
    pub fn com_height_offset_range(&self) -> (f64, f64) {
        let room = self.schedule.dynamics.lowest_pendulum - self.schedule.raised;
        let lo = (self.params.min_pendulum_height - room).min(0.0);
        (lo, input::MAX_HEIGHT_OFFSET)
    }

    /// Where the window's nodes come from now (for `&self` queries; stages that change the
    /// window borrow the fields apart with [`Nodes::of`]).
    fn nodes(&self) -> Nodes<'_> {
        Nodes::of(&self.params, &self.schedule, &self.height, self.cycle)
    }

    /// The parameters in force.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The working plan (as loaded, plus online modifications and landing corrections).
    pub fn plan(&self) -> &Plan {
        &self.schedule.plan
    }

    /// The actual phase timing, in plan time (see [`Self::plan_origin`]).
    pub fn timeline(&self) -> &Timeline {
        &self.schedule.timeline
    }

    /// Phases dropped from the front of the working plan by the receding horizon: the
    /// output's `phase` is this plus the index into [`Self::plan`]'s phases.
    pub fn phase_offset(&self) -> usize {
        self.schedule.phase_base
    }

    /// Index of the current phase in [`Self::plan`]'s phases.
    pub fn phase_index(&self) -> usize {
        self.timing.current
    }

    /// What the generated future is: [`CommandMode::Plan`] (the plan), `Walk` (steps of the
    /// velocity command) or `Stop` (a stop sequence, then standing).
    pub fn command_mode(&self) -> CommandMode {
        match self.footsteps.active {
            Active::Plan => CommandMode::Plan,
            Active::Walk => CommandMode::Walk,
            Active::Stop => CommandMode::Stop,
        }
    }

    /// The commanded base pose B(t) at time `t` \[s\] (the velocity command integrated from
    /// the cycle it arrived; frozen by a stop, whose target is [`Self::stop_target`]).
    pub fn commanded_base(&self, t: f64) -> Pose2 {
        self.footsteps.path.at(t)
    }

    /// The base pose the current (or last) stop closes the feet about.
    pub fn stop_target(&self) -> Option<Pose2> {
        self.footsteps.stop_target
    }

    /// Time at which the plan in force started \[s\] (0 unless replanned).
    pub fn plan_origin(&self) -> f64 {
        self.schedule.origin
    }

    /// Output of the last cycle (or of t = 0 before the first one).
    pub fn output(&self) -> &Output {
        &self.output
    }

    /// Current time k·ΔT \[s\].
    pub fn time(&self) -> f64 {
        self.cycle as f64 * self.params.dt
    }

    /// Dynamics of window node `i` ∈ −F..=F relative to the current time (for tests and tools).
    pub fn window_node(&self, i: isize) -> NodeDynamics {
        self.window.long.node(i)
    }

    /// Long-term trajectory on the current window (what the next `step` tracks).
    pub fn long_term(&self) -> LongTermState {
        self.window.solution()
    }

    /// The window nodes 0..=F sampled afresh from the plan and timeline in force: what the
    /// cached window must equal (for tests and tools; allocates).
    pub fn resampled_window(&self) -> Vec<NodeDynamics> {
        self.window.resampled(&self.nodes())
    }

    /// The feasible-ZMP force distribution (its counters and last results, for tests and tools).
    pub fn distributor(&self) -> &Distributor {
        &self.distributor
    }

    /// Change tunable parameters. Fixed ones must stay equal; on error nothing changes.
    pub fn set_params(&mut self, params: Params) -> Result<(), ParamError> {
        self.params.validate_change(&params)?;
        let sigma_changed = params.sigma != self.params.sigma;
        check_sigma(&params, &self.schedule.dynamics)?;
        if params.friction < self.params.friction
            && self
                .schedule
                .plan
                .check_slopes(params.friction, self.timing.current)
                .is_err()
        {
            return Err(ParamError::OutOfRange {
                field: "friction",
                value: params.friction,
                message: "too low for a contact of the plan in force: the friction cone angle atan(μ) \
                          must cover the slope of every contact (paper §V)",
            });
        }
        if let Err(e) = self.distributor.set_friction(params.friction) {
            return Err(ParamError::OutOfRange {
                field: "friction",
                value: params.friction,
                message: e.static_message(),
            });
        }
        if params.footsteps != self.params.footsteps || params.timing_margin != self.params.timing_margin {
            // The generated steps follow the new settings from the next step boundary on; the
            // storage grows (here, never in a cycle) if the horizon needs more phases.
            self.footsteps.params_changed();
            let need = self.schedule.len() + 2 * horizon_phases(&params);
            if need > self.schedule.capacity {
                self.schedule.reserve(need);
            }
        }
        self.params = params;
        for s in &mut self.short {
            s.invalidate_gain();
        }
        if sigma_changed {
            self.window
                .refresh(&Nodes::of(&self.params, &self.schedule, &self.height, self.cycle));
        }
        Ok(())
    }

    /// Replace the remaining plan: the new plan's t = 0 is now. CoM position, velocity and
    /// height stay continuous (the height difference is blended out over
    /// [`HEIGHT_BLEND_TIME`]). On error the old plan keeps running.
    pub fn replan(&mut self, plan: Plan) -> Result<(), GeneratorError> {
        plan.validate()?;
        plan.check_slopes(self.params.friction, 0)?;
        let t = self.time();
        let mut schedule = Schedule::new(plan, t, &self.params)?;
        check_sigma(&self.params, &schedule.dynamics)?;
        schedule.reserve(schedule.len() + 2 * horizon_phases(&self.params));
        let z_new = height::height_at(&schedule.plan, &schedule.timeline, 0.0);
        let (z, dz) = (self.output.com.z, self.output.com_vel.z);
        self.footsteps = Footsteps::new(&schedule.plan);
        self.schedule = schedule;
        self.timing.restart();
        self.window.hint_now = 0;
        self.window.hint_front = 0;
        let to = self.modification.last.com_height_offset;
        self.height = HeightOffset::blend(z - z_new[0], dz - z_new[1], to, t, t + HEIGHT_BLEND_TIME);
        self.limbs.replan();
        self.window
            .refresh(&Nodes::of(&self.params, &self.schedule, &self.height, self.cycle));
        self.output = self.instant([0.0; LIMB_COUNT], Notices::default());
        Ok(())
    }
}
