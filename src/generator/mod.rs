//! The generator core: pure Rust, no `unsafe`, no FFI types, no I/O.
//!
//! Pipeline of one control cycle ([`Generator::step`]): input check → online modification →
//! contact detection and timing adjustment (§III-C; the window follows a changed timeline) →
//! short-term tracking (eq. 23-26, [`short_term`]) of the long-term trajectory on the current
//! window → plan sample at the new window front (CoM height from [`height`], ratios from
//! [`ratio`]) and the long-term trajectory for the next cycle (eq. 17-22, [`long_term`]) →
//! limb references ([`swing`]), limb wrenches (eq. 10-12, [`wrench`]) and the feasible ZMP
//! ([`distribution`]).

pub mod distribution;
pub mod height;
pub mod limb;
pub mod long_term;
pub mod params;
pub mod plan;
pub mod ratio;
pub mod short_term;
pub mod swing;
pub mod timeline;
pub mod wrench;

use limb::LIMB_COUNT;
use long_term::{LongTerm, LongTermState, NodeDynamics};
use nalgebra::Vector3;
use params::{ParamError, Params};
use plan::{Plan, PlanError};
use short_term::{Reference, ShortTermAxis};
use swing::{LimbRef, Swing, SwingTarget};
use timeline::{PlanSample, Timeline};
use wrench::Wrench;

/// Why the generator could not be built or a plan could not be accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeneratorError {
    /// Invalid parameter.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// Invalid plan.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The plan is valid on its own but gives an impossible pendulum at some instant.
    #[error("plan phase {phase} (line {line}) at t = {time:.3} s: {message}")]
    Dynamics {
        /// Phase index.
        phase: usize,
        /// TOML line of the phase (0 if unknown).
        line: usize,
        /// Time of the offending sample [s].
        time: f64,
        /// What is wrong.
        message: String,
    },
}

/// Why one control cycle was refused. The generator state is untouched.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// A measured wrench component is NaN or infinite.
    #[error("measured wrench of limb `{limb}`, component `{component}` is not finite ({value})")]
    NonFinite {
        /// Limb name.
        limb: &'static str,
        /// `force.x` … `moment.z`.
        component: &'static str,
        /// The value.
        value: f64,
    },
    /// A measured normal force pulls (below −contact_threshold along the contact normal).
    #[error(
        "measured wrench of limb `{limb}`: normal force {value} N pulls on the surface (< −{threshold} N)"
    )]
    NegativeNormal {
        /// Limb name.
        limb: &'static str,
        /// Normal component f·n [N].
        value: f64,
        /// The tolerance band (the contact threshold) [N].
        threshold: f64,
    },
    /// A modification input is NaN or infinite.
    #[error("modification input `{field}` is not finite ({value})")]
    NonFiniteModification {
        /// Field name.
        field: &'static str,
        /// The value.
        value: f64,
    },
}

/// Online modification of the plan requested through the per-cycle input. Values are
/// offsets from the plan as loaded (absolute, not increments): setting the same value
/// again changes nothing; setting 0 undoes the change if the affected phase has not begun.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Modification {
    /// Offset added to the position of the next landing (next limb to make contact) [m].
    pub next_landing_offset: Vector3<f64>,
    /// Change of the current phase's duration [s] (clamped to its min/max).
    pub current_duration_change: f64,
    /// Change of the next phase's duration [s] (clamped to its min/max).
    pub next_duration_change: f64,
    /// Offset added to every CoM height waypoint from now on [m].
    pub com_height_offset: f64,
}

/// Per-cycle input: the measured contact wrench of each limb (world frame) and the online
/// modification.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepInput {
    /// Measured wrench per limb (index = `Limb::index`).
    pub wrench: [Wrench; LIMB_COUNT],
    /// `false`: `wrench` is not used for contact detection (it must still be finite) and every
    /// contact happens exactly as planned.
    pub contact_sensing: bool,
    /// Online modification of the plan.
    pub modification: Modification,
}

/// Output of one limb.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LimbOutput {
    /// Limb in contact according to the plan at this time.
    pub in_contact: bool,
    /// Contact detected from the measured wrench (debounced); equals `in_contact` without sensing.
    pub contact_detected: bool,
    /// Reference position [m]: the contact position while in contact, else the swing trajectory.
    pub position: Vector3<f64>,
    /// Reference velocity [m/s].
    pub velocity: Vector3<f64>,
    /// Force distribution ratio (α_x, α_y, α_z), eq. 12.
    pub ratio: Vector3<f64>,
    /// Reference wrench of the limb (eq. 10-12), moment about `position`.
    pub wrench: Wrench,
}

/// Everything the generator outputs for one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Output {
    /// Time t = k·ΔT [s] these values describe.
    pub time: f64,
    /// Control cycles done (k).
    pub cycle: u64,
    /// CoM position p_G [m].
    pub com: Vector3<f64>,
    /// CoM velocity [m/s].
    pub com_vel: Vector3<f64>,
    /// CoM acceleration [m/s²]: horizontal ω²(p − u) (eq. 16), vertical from the height cubic.
    pub com_acc: Vector3<f64>,
    /// Generated ZMP u of the short-term trajectory (held over the next cycle) [m];
    /// z = Σ α_z p_z.
    pub zmp: Vector3<f64>,
    /// Planned ZMP (representative point u_k of eq. 17 from the plan) [m].
    pub planned_zmp: Vector3<f64>,
    /// Long-term trajectory at this time: [x, ẋ] per horizontal axis.
    pub long_term: [[f64; 2]; 2],
    /// ω per horizontal axis (eq. 18) [1/s].
    pub omega: [f64; 2],
    /// Current phase index.
    pub phase: usize,
    /// Time left in the current phase (nominal end after adjustments) [s].
    pub phase_time_left: f64,
    /// Accumulated timing shift of the plan by the contact-timing adjustment [s]
    /// (negative: ahead of the nominal plan).
    pub timing_shift: f64,
    /// Phases that ended at their maximum duration without the expected contact.
    pub missed_contacts: u32,
    /// Outcome of the feasible-ZMP force distribution this cycle (a failure keeps the previous
    /// feasible solution).
    pub qp_status: distribution::QpStatus,
    /// Feasible ZMP realisable by the current contacts (equals `zmp` when no QP was needed) [m].
    pub feasible_zmp: Vector3<f64>,
    /// Per-limb outputs (index = `Limb::index`).
    pub limbs: [LimbOutput; LIMB_COUNT],
}

/// Smooth CoM-height offset: cubic Hermite from (value, rate) at t0 to (target, 0) at t1.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct Blend {
    from: f64,
    rate: f64,
    to: f64,
    t0: f64,
    t1: f64,
}

impl Blend {
    fn at(&self, t: f64) -> [f64; 3] {
        let d = self.t1 - self.t0;
        if t >= self.t1 || d <= 0.0 {
            return [self.to, 0.0, 0.0];
        }
        let s = ((t - self.t0) / d).max(0.0);
        let (s2, s3) = (s * s, s * s * s);
        let (a, v, b) = (self.from, self.rate * d, self.to);
        let z = (2.0 * s3 - 3.0 * s2 + 1.0) * a + (s3 - 2.0 * s2 + s) * v + (-2.0 * s3 + 3.0 * s2) * b;
        let dz = (6.0 * s2 - 6.0 * s) * a + (3.0 * s2 - 4.0 * s + 1.0) * v + (-6.0 * s2 + 6.0 * s) * b;
        let ddz = (12.0 * s - 6.0) * a + (6.0 * s - 4.0) * v + (-12.0 * s + 6.0) * b;
        [z, dz / d, ddz / (d * d)]
    }

    /// Re-target from the current value and rate at `t`, arriving at `to` at `t1`.
    fn retarget(&mut self, t: f64, to: f64, t1: f64) {
        let [z, dz, _] = self.at(t);
        *self = Blend {
            from: z,
            rate: dz,
            to,
            t0: t,
            t1: t1.max(t + 1e-3),
        };
    }
}

/// Time over which a CoM height offset (input or replan) is blended in [s].
pub const HEIGHT_BLEND_TIME: f64 = 1.0;
/// Height above the last (or next) contact at which a limb without a pending landing is parked [m].
pub const PARK_HEIGHT: f64 = 0.1;
/// Shortest transfer time left when a swing is re-planned mid-phase [s].
pub const MIN_TRANSFER_TIME: f64 = 0.15;
const EPS: f64 = 1e-9;
const NO_PHASE: usize = usize::MAX;

/// What the contact-timing adjustment changed in one cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
enum TimelineChange {
    None,
    /// Only the end of `phase` moved later, from `old_end` to `new_end` (a late contact):
    /// every later phase shifts rigidly, so the window can be shifted instead of re-sampled.
    Extended {
        phase: usize,
        old_end: f64,
        new_end: f64,
    },
    /// Anything else (an early end, a landing that moved contacts, a missed contact).
    Other,
}

impl TimelineChange {
    fn and(self, other: TimelineChange) -> TimelineChange {
        match (self, other) {
            (TimelineChange::None, x) | (x, TimelineChange::None) => x,
            _ => TimelineChange::Other,
        }
    }
}

/// Contact detection and timing-adjustment state of the current phase (§III-C).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct ContactState {
    /// Consecutive cycles above the threshold per limb.
    count: [u32; LIMB_COUNT],
    /// Debounced contact per limb.
    detected: [bool; LIMB_COUNT],
    /// The limb was seen unloaded during the current phase (so a detection is a landing,
    /// not the force of the lift-off still decaying).
    unloaded_seen: [bool; LIMB_COUNT],
    /// The limb has landed during the current phase (latched).
    landed: [bool; LIMB_COUNT],
    /// Reference position at which the limb landed.
    landing_pos: [Vector3<f64>; LIMB_COUNT],
    /// Landing height error of each limb's current contact: the vertical component of the
    /// correction (actual − planned along the normal, times the normal's z).
    height_error: [f64; LIMB_COUNT],
}

/// The online multi-contact CoM trajectory generator.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Generator {
    params: Params,
    /// Working plan: the plan as loaded plus online modifications and landing corrections.
    plan: Plan,
    /// Phase timing in plan time (t − origin).
    timeline: Timeline,
    /// Time at which the plan's t = 0 happened (changes on `replan`).
    origin: f64,
    long: LongTerm,
    /// Contact part of the future window nodes 0..=F, ring indexed by absolute node number
    /// (cycle + i) mod (F + 1): lets a stretched CoM-height ramp recompute the pendulums
    /// without re-sampling the ratios (see `shift_window`).
    parts: Vec<PlanPart>,
    short: [ShortTermAxis; 2],
    cycle: u64,
    hint_front: usize,
    hint_now: usize,
    /// Phase the generator is in (advanced by the timing adjustment, not by the clock alone).
    current: usize,
    contact: ContactState,
    missed: u32,
    shift: f64,
    height: Blend,
    swing: [Swing; LIMB_COUNT],
    swing_phase: [usize; LIMB_COUNT],
    limb_ref: [LimbRef; LIMB_COUNT],
    last_mod: Modification,
    /// Feasible-ZMP force distribution; its clarabel workspace is a cache that clones and
    /// deserialisation drop (rebuilt at the next QP).
    distributor: distribution::Distributor,
    /// Long-term solution on the current window (kept in step with `long`).
    lt: LongTermState,
    output: Output,
}

/// The part of a window node that comes from the contacts and ratios alone (not from the
/// CoM height): Σ α_z p (x, y) and Σ α p_z (per axis) of eq. 17-18.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct PlanPart {
    rep: [f64; 2],
    hz: [f64; 2],
}

impl PlanPart {
    fn of(s: &PlanSample) -> Self {
        let mut out = PlanPart::default();
        for i in 0..LIMB_COUNT {
            out.rep[0] += s.alpha[i].z * s.position[i].x;
            out.rep[1] += s.alpha[i].z * s.position[i].y;
            out.hz[0] += s.alpha[i].x * s.position[i].z;
            out.hz[1] += s.alpha[i].y * s.position[i].z;
        }
        out
    }
}

/// Pendulum of one plan sample, eq. 17-18; `Err` explains what is impossible.
fn node_dynamics(p: &Params, s: &PlanSample) -> Result<NodeDynamics, String> {
    pendulum(p, &PlanPart::of(s), &s.com_z)
}

/// Pendulum of eq. 17-18 from the contact part of a node and the CoM height `[z, ż, z̈]`.
fn pendulum(p: &Params, part: &PlanPart, com_z: &[f64; 3]) -> Result<NodeDynamics, String> {
    let [z, _, zdd] = *com_z;
    let gz = p.gravity + zdd;
    if !(gz > 0.0) {
        return Err(format!(
            "CoM vertical acceleration {zdd:.3} m/s² cancels gravity (g + z̈ must be > 0)"
        ));
    }
    let mut out = NodeDynamics::default();
    let (rep, hz) = (part.rep, part.hz);
    let sigma = p.angular_momentum_rate;
    out.u = if sigma == [0.0; 2] {
        rep
    } else {
        [
            rep[0] - sigma[1] / (p.mass * gz),
            rep[1] + sigma[0] / (p.mass * gz),
        ]
    };
    for a in 0..2 {
        // Same pendulum height on both axes (the usual case): same ω, no second root.
        if a == 1 && hz[1] == hz[0] {
            out.omega[1] = out.omega[0];
            break;
        }
        let h = z - hz[a];
        if !(h >= p.min_pendulum_height) {
            return Err(format!(
                "virtual pendulum height z_G − Σα p_z = {h:.4} m on axis {} is below min_pendulum_height {} m",
                ["x", "y"][a],
                p.min_pendulum_height
            ));
        }
        out.omega[a] = (gz / h).sqrt();
        if !(out.omega[a] * p.dt <= 1.0) {
            return Err(format!(
                "ω·ΔT = {:.3} > 1: control period too long for this pendulum",
                out.omega[a] * p.dt
            ));
        }
    }
    Ok(out)
}

fn dyn_err(plan: &Plan, phase: usize, time: f64, message: String) -> GeneratorError {
    let line = plan.phases.get(phase).map_or(0, |p| p.line);
    GeneratorError::Dynamics {
        phase,
        line,
        time,
        message,
    }
}

/// Check the pendulum of eq. 18 is well defined on every ΔT sample of the plan.
fn check_dynamics(params: &Params, plan: &Plan, tl: &Timeline) -> Result<(), GeneratorError> {
    let end = tl.plan_end();
    let n = (end / params.dt).ceil() as u64 + 1;
    let mut hint = 0;
    for k in 0..=n {
        let t = k as f64 * params.dt;
        let s = tl.sample(plan, t, &mut hint);
        node_dynamics(params, &s).map_err(|m| dyn_err(plan, s.phase, t, m))?;
    }
    Ok(())
}

/// Limbs that land at the end of phase `j` (in contact in j+1, not in j).
fn landing_limbs(plan: &Plan, j: usize) -> [bool; LIMB_COUNT] {
    let mut out = [false; LIMB_COUNT];
    if j + 1 < plan.phases.len() {
        for (i, o) in out.iter_mut().enumerate() {
            *o = plan.phases[j].contacts[i].is_none() && plan.phases[j + 1].contacts[i].is_some();
        }
    }
    out
}

impl Generator {
    /// Build a generator at t = 0, standing on the plan's first phase.
    pub fn new(params: Params, plan: Plan) -> Result<Self, GeneratorError> {
        params.validate()?;
        plan.validate()?;
        let timeline = Timeline::nominal(&plan);
        check_dynamics(&params, &plan, &timeline)?;
        let mut hint = 0;
        let s0 = timeline.sample(&plan, 0.0, &mut hint);
        let d0 = node_dynamics(&params, &s0).map_err(|m| dyn_err(&plan, 0, 0.0, m))?;
        let long = LongTerm::new(params.preview_steps, params.dt, d0);
        let short = [ShortTermAxis::new(d0.u[0]), ShortTermAxis::new(d0.u[1])];
        let settings = distribution::DistributionSettings {
            friction: params.friction,
            ..Default::default()
        };
        // Params::validate has checked the friction coefficient, the only setting taken from it.
        let distributor = distribution::Distributor::new(settings).map_err(|e| ParamError::OutOfRange {
            field: "friction",
            value: params.friction,
            message: e.static_message(),
        })?;
        let idle = Swing {
            anchor: LimbRef::default(),
            t0: 0.0,
            target: SwingTarget {
                point: Vector3::zeros(),
                normal: Vector3::z(),
                landing: None,
                arrive: 0.0,
                lift: 0.0,
            },
        };
        let parts = vec![PlanPart::default(); params.preview_steps + 1];
        let mut g = Generator {
            params,
            plan,
            timeline,
            origin: 0.0,
            long,
            parts,
            short,
            cycle: 0,
            hint_front: 0,
            hint_now: 0,
            current: 0,
            contact: ContactState::default(),
            missed: 0,
            shift: 0.0,
            height: Blend::default(),
            swing: [idle; LIMB_COUNT],
            swing_phase: [NO_PHASE; LIMB_COUNT],
            limb_ref: [LimbRef::default(); LIMB_COUNT],
            last_mod: Modification::default(),
            distributor,
            lt: LongTermState::default(),
            output: Output::default(),
        };
        for i in 0..LIMB_COUNT {
            g.limb_ref[i].position = g.rest_position(i, 0);
        }
        g.contact.detected = g.plan.in_contact(0);
        g.refresh_future();
        g.output = g.make_output();
        Ok(g)
    }

    /// Where limb `i` is at rest in phase `j`: its contact, or parked above its last/next contact.
    fn rest_position(&self, i: usize, j: usize) -> Vector3<f64> {
        let ph = &self.plan.phases;
        if let Some(c) = &ph[j].contacts[i] {
            return c.position;
        }
        ph[..j]
            .iter()
            .rev()
            .chain(ph[j..].iter())
            .find_map(|p| {
                p.contacts[i]
                    .as_ref()
                    .map(|c| c.position + c.normal * PARK_HEIGHT)
            })
            .unwrap_or_default()
    }

    /// The parameters in force.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The working plan (as loaded, plus online modifications and landing corrections).
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The actual phase timing, in plan time (see [`Self::plan_origin`]).
    pub fn timeline(&self) -> &Timeline {
        &self.timeline
    }

    /// Time at which the plan in force started [s] (0 unless replanned).
    pub fn plan_origin(&self) -> f64 {
        self.origin
    }

    /// Output of the last cycle (or of t = 0 before the first one).
    pub fn output(&self) -> &Output {
        &self.output
    }

    /// Current time k·ΔT [s].
    pub fn time(&self) -> f64 {
        self.cycle as f64 * self.params.dt
    }

    /// Time of window node `i` (relative to now), computed one way everywhere so that a node
    /// at a discontinuity of the plan (a height waypoint) is always sampled on the same side.
    fn node_time(&self, i: isize) -> f64 {
        (self.cycle as i64 + i as i64) as f64 * self.params.dt
    }

    /// Dynamics of window node `i` ∈ −F..=F relative to the current time (for tests and tools).
    pub fn window_node(&self, i: isize) -> NodeDynamics {
        self.long.node(i)
    }

    /// Long-term trajectory on the current window (what the next `step` tracks).
    pub fn long_term(&self) -> LongTermState {
        self.lt
    }

    /// Change tunable parameters. Fixed ones must stay equal; on error nothing changes.
    pub fn set_params(&mut self, params: Params) -> Result<(), ParamError> {
        self.params.validate_change(&params)?;
        let sigma_changed = params.angular_momentum_rate != self.params.angular_momentum_rate;
        if let Err(e) = self.distributor.set_friction(params.friction) {
            return Err(ParamError::OutOfRange {
                field: "friction",
                value: params.friction,
                message: e.static_message(),
            });
        }
        self.params = params;
        for s in &mut self.short {
            s.invalidate_gain();
        }
        if sigma_changed {
            self.refresh_future();
        }
        Ok(())
    }

    /// Replace the remaining plan: the new plan's t = 0 is now. CoM position, velocity and
    /// height stay continuous (the height difference is blended out over
    /// [`HEIGHT_BLEND_TIME`]). On error the old plan keeps running.
    pub fn replan(&mut self, plan: Plan) -> Result<(), GeneratorError> {
        plan.validate()?;
        let timeline = Timeline::nominal(&plan);
        check_dynamics(&self.params, &plan, &timeline)?;
        let t = self.time();
        let z_new = height::height_at(&plan, &timeline, 0.0);
        let (z, dz) = (self.output.com.z, self.output.com_vel.z);
        self.plan = plan;
        self.timeline = timeline;
        self.origin = t;
        self.current = 0;
        self.hint_now = 0;
        self.hint_front = 0;
        self.contact = ContactState {
            count: self.contact.count,
            detected: self.contact.detected,
            ..Default::default()
        };
        let to = self.last_mod.com_height_offset;
        self.height = Blend {
            from: z - z_new[0],
            rate: dz - z_new[1],
            to,
            t0: t,
            t1: t + HEIGHT_BLEND_TIME,
        };
        self.swing_phase = [NO_PHASE; LIMB_COUNT];
        self.refresh_future();
        self.output = self.make_output();
        Ok(())
    }

    /// Plan sample at absolute time `t`, with the CoM height offset applied.
    fn sample(&self, t: f64, hint: &mut usize) -> PlanSample {
        let s = self.timeline.sample(&self.plan, t - self.origin, hint);
        self.with_height_offset(s, t)
    }

    /// Add the online CoM-height offset (inputs, landings, replan blend) to a plan sample.
    fn with_height_offset(&self, mut s: PlanSample, t: f64) -> PlanSample {
        s.com_z = self.add_height_offset(s.com_z, t);
        s
    }

    /// The plan's CoM height `[z, ż, z̈]` at absolute time `t` plus the online offset.
    fn add_height_offset(&self, mut z: [f64; 3], t: f64) -> [f64; 3] {
        let h = self.height.at(t);
        for k in 0..3 {
            z[k] += h[k];
        }
        z
    }

    /// Recompute window nodes 0..=F from the plan and timeline (after a change) and re-solve.
    fn refresh_future(&mut self) {
        let mut hint = self.hint_now;
        for i in 0..=self.params.preview_steps as isize {
            self.resample_node(i, &mut hint);
        }
        self.hint_front = hint;
        self.lt = self.long.solve();
    }

    /// Ring slot of the contact part of future window node `i` ∈ 0..=F.
    fn part_slot(&self, i: isize) -> usize {
        ((self.cycle as i64 + i as i64) as u64 % self.parts.len() as u64) as usize
    }

    /// Sample window node `i` from the plan, storing its contact part: its pendulum, or
    /// `Err` if the sample gives none (only possible through online height offsets).
    fn sample_node(&mut self, i: isize, hint: &mut usize) -> Result<NodeDynamics, String> {
        let s = self.sample(self.node_time(i), hint);
        let slot = self.part_slot(i);
        self.parts[slot] = PlanPart::of(&s);
        pendulum(&self.params, &self.parts[slot], &s.com_z)
    }

    /// Sample window node `i` afresh from the plan; without a valid pendulum the previous
    /// node is kept.
    fn resample_node(&mut self, i: isize, hint: &mut usize) {
        if let Ok(d) = self.sample_node(i, hint) {
            self.long.set_node(i, d);
        }
    }

    /// Advance one control cycle ΔT. On error nothing changes.
    pub fn step(&mut self, input: &StepInput) -> Result<&Output, StepError> {
        self.validate_input(input)?;
        // Everything below is infallible: the input was the only thing that could be wrong.
        let modified = self.apply_modification(&input.modification);
        self.detect_contacts(input);
        let change = self.adjust_timing(input.contact_sensing);
        let shifted = match change {
            TimelineChange::Extended {
                phase,
                old_end,
                new_end,
            } if !modified => self.shift_window(phase, old_end, new_end),
            _ => false,
        };
        if (modified || change != TimelineChange::None) && !shifted {
            self.swing_phase = [NO_PHASE; LIMB_COUNT];
            self.refresh_future();
        }
        let lt = self.lt;
        let dt = self.params.dt;
        let poles = self.params.short_term_poles;
        for (a, axis) in self.short.iter_mut().enumerate() {
            let r = Reference {
                x0: lt.x0[a],
                u: [lt.u0[a], lt.u1[a]],
                omega: lt.omega0[a],
                e: lt.e0[a],
            };
            axis.step(&r, dt, poles);
        }
        self.cycle += 1;
        let f = self.params.preview_steps;
        let mut hint = self.hint_front;
        // check_dynamics proved every sample valid; past the plan the end state holds.
        let d = self
            .sample_node(f as isize, &mut hint)
            .unwrap_or(self.long.node(f as isize));
        self.hint_front = hint;
        self.long.push(d);
        self.lt = self.long.solve();
        self.output = self.make_output();
        Ok(&self.output)
    }

    fn validate_input(&self, input: &StepInput) -> Result<(), StepError> {
        for l in limb::Limb::ALL {
            let w = &input.wrench[l.index()];
            for (k, v) in w.force.iter().chain(w.moment.iter()).enumerate() {
                if !v.is_finite() {
                    return Err(StepError::NonFinite {
                        limb: l.plan_name(),
                        component: distribution::WRENCH_COMPONENTS[k],
                        value: *v,
                    });
                }
            }
            if input.contact_sensing {
                let fnorm = w.force.dot(&self.contact_normal(l.index()));
                if fnorm < -self.params.contact_threshold {
                    return Err(StepError::NegativeNormal {
                        limb: l.plan_name(),
                        value: fnorm,
                        threshold: self.params.contact_threshold,
                    });
                }
            }
        }
        let m = &input.modification;
        let fields = [
            ("next_landing_offset.x", m.next_landing_offset.x),
            ("next_landing_offset.y", m.next_landing_offset.y),
            ("next_landing_offset.z", m.next_landing_offset.z),
            ("current_duration_change", m.current_duration_change),
            ("next_duration_change", m.next_duration_change),
            ("com_height_offset", m.com_height_offset),
        ];
        for (field, value) in fields {
            if !value.is_finite() {
                return Err(StepError::NonFiniteModification { field, value });
            }
        }
        Ok(())
    }

    /// Normal of limb `i`'s current contact, or of its next one while it swings.
    fn contact_normal(&self, i: usize) -> Vector3<f64> {
        let ph = &self.plan.phases;
        ph[self.current..]
            .iter()
            .chain(ph[..self.current].iter().rev())
            .find_map(|p| p.contacts[i].as_ref().map(|c| c.normal))
            .unwrap_or(Vector3::z())
    }

    /// Debounced contact detection from the measured normal forces (§III-C).
    fn detect_contacts(&mut self, input: &StepInput) {
        if !input.contact_sensing {
            self.contact.detected = self.plan.in_contact(self.current);
            return;
        }
        let need = self.params.contact_debounce.max(1);
        for i in 0..LIMB_COUNT {
            let fnorm = input.wrench[i].force.dot(&self.contact_normal(i));
            let c = &mut self.contact;
            c.count[i] = if fnorm > self.params.contact_threshold {
                c.count[i].saturating_add(1)
            } else {
                0
            };
            c.detected[i] = c.count[i] >= need;
        }
    }

    /// Absolute (min, nominal, max) end times of phase `j` for the timing adjustment.
    fn phase_limits(&self, j: usize) -> (f64, f64, f64) {
        let p = &self.plan.phases[j];
        let start = self.origin + self.timeline.start(j);
        let m = self.params.timing_margin;
        (
            start + p.min_duration.max(p.duration - m),
            start + p.duration,
            start + p.max_duration.min(p.duration + m),
        )
    }

    /// Contact-timing adjustment (§III-C). Returns what changed in the timeline and plan.
    fn adjust_timing(&mut self, sensing: bool) -> TimelineChange {
        let t = self.time();
        let dt = self.params.dt;
        let mut changed = TimelineChange::None;
        let other = |moved: bool| {
            if moved {
                TimelineChange::Other
            } else {
                TimelineChange::None
            }
        };
        while self.current + 1 < self.plan.phases.len() {
            let j = self.current;
            let end = self.origin + self.timeline.end(j);
            let landing = landing_limbs(&self.plan, j);
            let any = landing.iter().any(|&l| l);
            if !any || !sensing {
                if t >= end - EPS {
                    if any {
                        for i in (0..LIMB_COUNT).filter(|&i| landing[i]) {
                            self.contact.landing_pos[i] = self.limb_ref[i].position;
                        }
                        let moved = self.finish_landing(j, &landing);
                        changed = changed.and(other(moved));
                    }
                    self.enter_phase(j + 1);
                    continue;
                }
                break;
            }
            // A detection counts as the landing only inside the acceptable landing time
            // [t_min, t_max] and after the limb was seen unloaded in this phase: the force of
            // the lift-off (or a plant's transient at it) is not a landing.
            let (t_min, _, t_max) = self.phase_limits(j);
            let window = t >= t_min - EPS;
            for i in (0..LIMB_COUNT).filter(|&i| landing[i]) {
                let c = &mut self.contact;
                if !c.detected[i] {
                    c.unloaded_seen[i] = true;
                } else if window && c.unloaded_seen[i] && !c.landed[i] {
                    c.landed[i] = true;
                    c.landing_pos[i] = self.limb_ref[i].position;
                }
            }
            let all = (0..LIMB_COUNT).all(|i| !landing[i] || self.contact.landed[i]);
            if all {
                let new_end = t.max(t_min);
                if (new_end - end).abs() > EPS {
                    self.shift += new_end - end;
                    self.timeline.set_end(j, new_end - self.origin);
                    changed = TimelineChange::Other;
                }
                if t >= new_end - EPS {
                    let moved = self.finish_landing(j, &landing);
                    changed = changed.and(other(moved));
                    self.enter_phase(j + 1);
                    continue;
                }
                break;
            }
            if t < end - EPS {
                break;
            }
            if end + EPS < t_max {
                // No contact yet: extend by one ΔT (never past the maximum).
                let new_end = (t + dt).min(t_max);
                self.shift += new_end - end;
                self.timeline.set_end(j, new_end - self.origin);
                changed = changed.and(TimelineChange::Extended {
                    phase: j,
                    old_end: end,
                    new_end,
                });
                break;
            }
            // Maximum reached without contact: report and move on, landing where the limb is.
            self.missed += 1;
            for i in (0..LIMB_COUNT).filter(|&i| landing[i] && !self.contact.landed[i]) {
                self.contact.landing_pos[i] = self.limb_ref[i].position;
            }
            let moved = self.finish_landing(j, &landing);
            changed = changed.and(other(moved));
            self.enter_phase(j + 1);
        }
        changed
    }

    /// Fast path of a late-contact extension (§III-C): phase `j` now ends at `new_end`
    /// instead of `old_end` and every later phase is delayed by the same whole number of
    /// cycles, so the window nodes after `new_end` are the old ones moved by that many nodes,
    /// with their contact parts. Where phase `j` lies inside a CoM-height ramp, the ramp is
    /// stretched by the extension: the nodes up to its end get their pendulum recomputed from
    /// the stored contact part and the stretched cubic (no ratio re-sampling). Exact when
    /// phase `j` has a constant ratio and no online height blend is running; otherwise
    /// returns false and the caller re-samples the window.
    fn shift_window(&mut self, j: usize, old_end: f64, new_end: f64) -> bool {
        let dt = self.params.dt;
        let now = self.time();
        let steps = ((new_end - old_end) / dt).round();
        if steps < 1.0 || ((new_end - old_end) - steps * dt).abs() > 1e-9 || self.height.t1 > now {
            return false;
        }
        let target = ratio::target_ratios(&self.plan, j);
        if ratio::boundary_ratios(&self.plan, j) != target
            || ratio::boundary_ratios(&self.plan, j + 1) != target
        {
            return false;
        }
        // The CoM-height segment through phase j (already stretched by the new timeline).
        let seg = height::Segment::in_phase(&self.plan, &self.timeline, j);
        let ramp = seg.is_ramp();
        let f = self.params.preview_steps as isize;
        let first = |t: f64| (((t - now) / dt) - 1e-9).ceil().max(0.0) as isize;
        let (i_old, i_new) = (first(old_end), first(new_end));
        let by = steps as usize;
        self.long.shift_nodes(i_new, by);
        let lo = i_new.max(by as isize);
        if lo <= f {
            let n = self.parts.len();
            let (mut dst, mut src) = (self.part_slot(f), self.part_slot(f - by as isize));
            for _ in lo..=f {
                self.parts[dst] = self.parts[src];
                dst = if dst == 0 { n - 1 } else { dst - 1 };
                src = if src == 0 { n - 1 } else { src - 1 };
            }
        }
        // Nodes now inside the extension were the start of phase j+1: sample them again.
        // Without a ramp the nodes before them are unchanged and the first moved node (i_new,
        // re-sampled) is the last whose predecessor changed. On a ramp every node before the
        // ramp's (new) end is re-evaluated, then the first node after it is re-set for its
        // changed predecessor.
        let seg_end = seg.end_time().unwrap_or(f64::NEG_INFINITY);
        let mut hint = j;
        let start = if ramp { 0 } else { i_old };
        let mut slot = self.part_slot(start);
        for i in start..=f {
            let this = slot;
            slot = if slot + 1 == self.parts.len() { 0 } else { slot + 1 };
            // (Nodes before `by` had no moved contact part: only when old_end was in the past.)
            if i >= i_old && (i <= i_new || i < by as isize) {
                self.resample_node(i, &mut hint);
                continue;
            }
            if !ramp {
                break;
            }
            let t = self.node_time(i);
            if t - self.origin >= seg_end {
                self.long.remix(i);
                break;
            }
            let z = self.add_height_offset(seg.at(t - self.origin), t);
            if let Ok(d) = pendulum(&self.params, &self.parts[this], &z) {
                self.long.set_node(i, d);
            }
        }
        // A moved node on a later phase boundary (the plan's durations are whole cycles, so
        // most boundaries fall on a node) may be on the other side of it than a fresh sample
        // (rounding of k·ΔT against the shifted phase starts), and the CoM-height cubic
        // jumps in z̈ at a waypoint: sample such nodes again, then re-set their successor.
        let horizon = self.node_time(f) + dt;
        let mut m = j + 2;
        while m < self.timeline.len() {
            let tb = self.origin + self.timeline.start(m);
            if tb > horizon {
                break;
            }
            let ib = ((tb - now) / dt).round() as isize;
            if ib > i_new && ib <= f && (self.node_time(ib) - tb).abs() < 1e-9 {
                let mut hint = m;
                self.resample_node(ib, &mut hint);
                if ib < f {
                    self.long.remix(ib + 1);
                }
            }
            m += 1;
        }
        self.lt = self.long.solve();
        true
    }

    /// The window nodes 0..=F sampled afresh from the plan and timeline in force: what the
    /// cached window must equal (for tests and tools; allocates).
    pub fn resampled_window(&self) -> Vec<NodeDynamics> {
        let mut hint = self.hint_now;
        (0..=self.params.preview_steps as isize)
            .map(|i| {
                let s = self.sample(self.node_time(i), &mut hint);
                node_dynamics(&self.params, &s).unwrap_or_default()
            })
            .collect()
    }

    /// Landings at the end of phase `j`: the contacts of the landed limbs move (along the
    /// normal) to where they landed, and the CoM height of the next step is corrected by the
    /// ratio-weighted average landing height error (§III-C). Returns true if anything moved.
    fn finish_landing(&mut self, j: usize, landing: &[bool; LIMB_COUNT]) -> bool {
        let mut moved = false;
        for i in (0..LIMB_COUNT).filter(|&i| landing[i]) {
            let Some(c) = &self.plan.phases[j + 1].contacts[i] else {
                continue;
            };
            let err = (self.contact.landing_pos[i] - c.position).dot(&c.normal);
            self.contact.height_error[i] = err * c.normal.z;
            if err.abs() > 1e-12 {
                let delta = c.normal * err;
                for p in self.plan.phases[j + 1..].iter_mut() {
                    match &mut p.contacts[i] {
                        Some(c) => c.position += delta,
                        None => break,
                    }
                }
                moved = true;
            }
        }
        if moved {
            let next = &self.plan.phases[j + 1];
            let target: f64 = (0..LIMB_COUNT)
                .filter_map(|i| {
                    next.contacts[i]
                        .as_ref()
                        .map(|c| c.ratio.z * self.contact.height_error[i])
                })
                .sum();
            let t = self.time();
            let t1 = self.origin + self.timeline.end(j + 1);
            self.height
                .retarget(t, target + self.last_mod.com_height_offset, t1);
        }
        moved
    }

    fn enter_phase(&mut self, j: usize) {
        self.current = j;
        let c = &mut self.contact;
        c.landed = [false; LIMB_COUNT];
        c.unloaded_seen = [false; LIMB_COUNT];
    }

    /// Apply a change of the modification input (differences to the last seen value).
    fn apply_modification(&mut self, m: &Modification) -> bool {
        let last = self.last_mod;
        if *m == last {
            return false;
        }
        self.last_mod = *m;
        let t = self.time();
        let j = self.current;
        let d_land = m.next_landing_offset - last.next_landing_offset;
        if d_land != Vector3::zeros() {
            // The next landing: the first phase from now whose end has landing limbs.
            if let Some(jl) =
                (j..self.plan.phases.len()).find(|&k| landing_limbs(&self.plan, k).iter().any(|&l| l))
            {
                let landing = landing_limbs(&self.plan, jl);
                for i in (0..LIMB_COUNT).filter(|&i| landing[i]) {
                    for p in self.plan.phases[jl + 1..].iter_mut() {
                        match &mut p.contacts[i] {
                            Some(c) => c.position += d_land,
                            None => break,
                        }
                    }
                }
            }
        }
        let set_duration = |g: &mut Self, k: usize, delta: f64| {
            if delta == 0.0 || k >= g.plan.phases.len() {
                return;
            }
            let start = g.origin + g.timeline.start(k);
            let p = &mut g.plan.phases[k];
            let lo = p.min_duration.max(t - start);
            let new = (p.duration + delta).clamp(lo, p.max_duration.max(lo));
            p.duration = new;
            g.timeline.set_end(k, start + new - g.origin);
        };
        set_duration(self, j, m.current_duration_change - last.current_duration_change);
        set_duration(self, j + 1, m.next_duration_change - last.next_duration_change);
        let d_h = m.com_height_offset - last.com_height_offset;
        if d_h != 0.0 {
            let to = self.height.to + d_h;
            self.height.retarget(t, to, t + HEIGHT_BLEND_TIME);
        }
        true
    }

    /// Swing-limb references at the current time (§III-C; module [`swing`]).
    fn update_limb_refs(&mut self) {
        let t = self.time();
        let j = self.current;
        let speed = self.params.landing_speed;
        for i in 0..LIMB_COUNT {
            let r = if let Some(c) = &self.plan.phases[j].contacts[i] {
                self.swing_phase[i] = j;
                LimbRef {
                    position: c.position,
                    velocity: Vector3::zeros(),
                }
            } else if self.contact.landed[i] {
                LimbRef {
                    position: self.contact.landing_pos[i],
                    velocity: Vector3::zeros(),
                }
            } else {
                if self.swing_phase[i] != j {
                    self.swing[i] = self.plan_swing(i, j, t);
                    self.swing_phase[i] = j;
                }
                self.swing[i].at(t, speed)
            };
            self.limb_ref[i] = r;
        }
    }

    /// A swing segment for limb `i` (not in contact in phase `j`) anchored at its reference
    /// of the previous cycle.
    fn plan_swing(&self, i: usize, j: usize, t: f64) -> Swing {
        let dt = self.params.dt;
        let t0 = t - dt;
        let anchor = self.limb_ref[i];
        let start = self.origin + self.timeline.start(j);
        let from_contact = j > 0 && self.plan.phases[j - 1].contacts[i].is_some() && t0 <= start + EPS;
        let lift = if from_contact { self.plan.step_height } else { 0.0 };
        if let Some(c) = self.plan.phases.get(j + 1).and_then(|p| p.contacts[i].as_ref()) {
            let (t_a, t_nom, _) = self.phase_limits(j);
            let arrive = t_a.max(t0 + MIN_TRANSFER_TIME);
            let target = SwingTarget {
                point: c.position,
                normal: c.normal,
                landing: Some((arrive, t_nom)),
                arrive,
                lift,
            };
            return Swing { anchor, t0, target };
        }
        let point = self.rest_position(i, j);
        let arrive = (self.origin + self.timeline.end(j)).max(t0 + MIN_TRANSFER_TIME);
        Swing {
            anchor,
            t0,
            target: SwingTarget {
                point,
                normal: Vector3::z(),
                landing: None,
                arrive,
                lift,
            },
        }
    }

    fn make_output(&mut self) -> Output {
        self.update_limb_refs();
        let lt = self.lt;
        let p = &self.params;
        let t = self.time();
        let j = self.current;
        // Sample as part of the current phase: at the instant a phase is due to end the
        // timing adjustment of the next cycle decides whether it does.
        let mut s = self.timeline.sample_in_phase(&self.plan, j, t - self.origin);
        // The height (right-continuous in z̈ at waypoints) as in window node 0, so that the
        // outputs are consistent with the ω of eq. 18 used for this cycle.
        // (Only the height: a second full plan sample would redo the ratios.)
        let mut hint = self.hint_now;
        let z = height::height_at_hint(&self.plan, &self.timeline, t - self.origin, &mut hint);
        s.com_z = self.add_height_offset(z, t);
        self.hint_now = hint;
        let node = self.long.node(0);
        let mut o = Output {
            time: t,
            cycle: self.cycle,
            phase: j,
            omega: node.omega,
            phase_time_left: (self.origin + self.timeline.end(j) - t).max(0.0),
            timing_shift: self.shift,
            missed_contacts: self.missed,
            ..Output::default()
        };
        let mut zmp_z = 0.0;
        for i in 0..LIMB_COUNT {
            zmp_z += s.alpha[i].z * s.position[i].z;
        }
        for a in 0..2 {
            let st = self.short[a].state;
            o.com[a] = st[0];
            o.com_vel[a] = st[1];
            o.zmp[a] = st[2];
            o.com_acc[a] = node.omega[a] * node.omega[a] * (st[0] - st[2]);
            o.planned_zmp[a] = node.u[a];
            o.long_term[a] = lt.x0[a];
        }
        o.zmp.z = zmp_z;
        o.planned_zmp.z = zmp_z;
        o.com.z = s.com_z[0];
        o.com_vel.z = s.com_z[1];
        o.com_acc.z = s.com_z[2];
        let total = wrench::centroidal_wrench(p.mass, p.gravity, &o.com, &o.com_acc);
        let contacts: [Option<&plan::Contact>; LIMB_COUNT] =
            std::array::from_fn(|i| self.plan.phases[j].contacts[i].as_ref());
        let d = self.distributor.solve(&contacts, &total, &s.alpha);
        o.qp_status = d.status;
        o.feasible_zmp = d.zmp;
        for i in 0..LIMB_COUNT {
            o.limbs[i] = LimbOutput {
                in_contact: s.in_contact[i],
                contact_detected: self.contact.detected[i],
                position: self.limb_ref[i].position,
                velocity: self.limb_ref[i].velocity,
                ratio: s.alpha[i],
                wrench: d.limbs[i],
            };
        }
        o
    }
}
