//! The generator core: pure Rust, no `unsafe`, no FFI types, no I/O.
//!
//! Pipeline of one control cycle ([`Generator::step`]):
//! plan sample at the window front → long-term trajectory (eq. 17-22, [`long_term`]) →
//! short-term tracking (eq. 23-26, [`short_term`]) → CoM height ([`height`]) →
//! limb wrenches (eq. 10-12, [`wrench`]).

pub mod distribution;
pub mod height;
pub mod limb;
pub mod long_term;
pub mod params;
pub mod plan;
pub mod ratio;
pub mod short_term;
pub mod timeline;
pub mod wrench;

use limb::LIMB_COUNT;
use long_term::{LongTerm, LongTermState, NodeDynamics};
use nalgebra::Vector3;
use params::{ParamError, Params};
use plan::{Plan, PlanError};
use short_term::{Reference, ShortTermAxis};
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
    /// The pole-placement gain could not be computed (ω not positive).
    #[error("short-term gain not computable for ω = {omega} (axis {axis})")]
    Gain {
        /// `x` or `y`.
        axis: &'static str,
        /// ω at the current node.
        omega: f64,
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
    /// `false`: ignore `wrench` and assume every contact happens exactly as planned.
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
    /// Outcome of the feasible-ZMP force distribution this cycle (0 = not needed, 1 = solved,
    /// ≥ 2 = failure, previous feasible solution kept).
    pub qp_status: i32,
    /// Per-limb outputs (index = `Limb::index`).
    pub limbs: [LimbOutput; LIMB_COUNT],
}

/// The online multi-contact CoM trajectory generator.
#[derive(Clone, Debug)]
pub struct Generator {
    params: Params,
    plan: Plan,
    timeline: Timeline,
    long: LongTerm,
    short: [ShortTermAxis; 2],
    cycle: u64,
    hint_front: usize,
    hint_now: usize,
    /// Long-term solution on the current window (kept in step with `long`).
    lt: LongTermState,
    output: Output,
}

/// Pendulum of one plan sample, eq. 17-18; `Err` explains what is impossible.
fn node_dynamics(p: &Params, s: &PlanSample) -> Result<NodeDynamics, String> {
    let [z, _, zdd] = s.com_z;
    let gz = p.gravity + zdd;
    if !(gz > 0.0) {
        return Err(format!("CoM vertical acceleration {zdd:.3} m/s² cancels gravity (g + z̈ must be > 0)"));
    }
    let mut out = NodeDynamics::default();
    let mut rep = [0.0; 2];
    let mut hz = [0.0; 2];
    for i in 0..LIMB_COUNT {
        rep[0] += s.alpha[i].z * s.position[i].x;
        rep[1] += s.alpha[i].z * s.position[i].y;
        hz[0] += s.alpha[i].x * s.position[i].z;
        hz[1] += s.alpha[i].y * s.position[i].z;
    }
    let sigma = p.angular_momentum_rate;
    out.u = [rep[0] - sigma[1] / (p.mass * gz), rep[1] + sigma[0] / (p.mass * gz)];
    for a in 0..2 {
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
            return Err(format!("ω·ΔT = {:.3} > 1: control period too long for this pendulum", out.omega[a] * p.dt));
        }
    }
    Ok(out)
}

impl Generator {
    /// Build a generator at t = 0, standing on the plan's first phase.
    pub fn new(params: Params, plan: Plan) -> Result<Self, GeneratorError> {
        params.validate()?;
        plan.validate()?;
        let timeline = Timeline::nominal(&plan);
        Self::check_dynamics(&params, &plan, &timeline)?;
        let f = params.preview_steps;
        let mut hint = 0;
        let s0 = timeline.sample(&plan, 0.0, &mut hint);
        let d0 = node_dynamics(&params, &s0).map_err(|m| Self::dyn_err(&plan, 0, 0.0, m))?;
        let mut long = LongTerm::new(f, params.dt, d0);
        // Past nodes hold the initial state; nodes 0..=F come from the plan.
        let mut hint_front = 0;
        for i in 0..=f as isize {
            let t = i as f64 * params.dt;
            let s = timeline.sample(&plan, t, &mut hint_front);
            let d = node_dynamics(&params, &s).map_err(|m| Self::dyn_err(&plan, s.phase, t, m))?;
            long.set_node(i, d);
        }
        let short = [ShortTermAxis::new(d0.u[0]), ShortTermAxis::new(d0.u[1])];
        let mut g = Generator { params, plan, timeline, long, short, cycle: 0, hint_front, hint_now: 0, lt: LongTermState::default(), output: Output::default() };
        g.lt = g.long.solve();
        g.output = g.make_output();
        Ok(g)
    }

    fn dyn_err(plan: &Plan, phase: usize, time: f64, message: String) -> GeneratorError {
        let line = plan.phases.get(phase).map_or(0, |p| p.line);
        GeneratorError::Dynamics { phase, line, time, message }
    }

    /// Check the pendulum of eq. 18 is well defined on every ΔT sample of the plan.
    fn check_dynamics(params: &Params, plan: &Plan, tl: &Timeline) -> Result<(), GeneratorError> {
        let end = tl.start(tl.len());
        let n = (end / params.dt).ceil() as u64 + 1;
        let mut hint = 0;
        for k in 0..=n {
            let t = k as f64 * params.dt;
            let s = tl.sample(plan, t, &mut hint);
            node_dynamics(params, &s).map_err(|m| Self::dyn_err(plan, s.phase, t, m))?;
        }
        Ok(())
    }

    /// The parameters in force.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The plan in force.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The actual phase timing.
    pub fn timeline(&self) -> &Timeline {
        &self.timeline
    }

    /// Output of the last cycle (or of t = 0 before the first one).
    pub fn output(&self) -> &Output {
        &self.output
    }

    /// Current time k·ΔT [s].
    pub fn time(&self) -> f64 {
        self.cycle as f64 * self.params.dt
    }

    /// Dynamics of window node `i` ∈ −F..=F relative to the current time (for tests and tools).
    pub fn window_node(&self, i: isize) -> NodeDynamics {
        self.long.node(i)
    }

    /// Long-term trajectory on the current window (what the next `step` tracks).
    pub fn long_term(&self) -> LongTermState {
        self.lt
    }

    /// Change tunable parameters (short-term poles, σ). Fixed ones must stay equal.
    pub fn set_params(&mut self, params: Params) -> Result<(), ParamError> {
        self.params.validate_change(&params)?;
        let sigma_changed = params.angular_momentum_rate != self.params.angular_momentum_rate;
        self.params = params;
        for s in &mut self.short {
            s.invalidate_gain();
        }
        if sigma_changed {
            // σ enters u_k of every future node.
            self.refresh_future();
        }
        Ok(())
    }

    /// Recompute window nodes 1..=F from the plan and timeline (after a change).
    fn refresh_future(&mut self) {
        let dt = self.params.dt;
        let t0 = self.time();
        let mut hint = self.hint_now;
        for i in 1..=self.params.preview_steps as isize {
            let s = self.timeline.sample(&self.plan, t0 + i as f64 * dt, &mut hint);
            // check_dynamics proved every sample valid; keep the old node if not.
            if let Ok(d) = node_dynamics(&self.params, &s) {
                self.long.set_node(i, d);
            }
        }
        self.hint_front = hint;
        self.lt = self.long.solve();
    }

    /// Advance one control cycle ΔT. On error nothing changes.
    pub fn step(&mut self, input: &StepInput) -> Result<&Output, StepError> {
        validate_input(input)?;
        let lt = self.lt;
        let dt = self.params.dt;
        let poles = self.params.short_term_poles;
        let mut next = self.short.clone();
        for (a, axis) in next.iter_mut().enumerate() {
            let r = Reference { x0: lt.x0[a], u: [lt.u0[a], lt.u1[a]], omega: lt.omega0[a], e: lt.e0[a] };
            if !axis.step(&r, dt, poles) {
                return Err(StepError::Gain { axis: ["x", "y"][a], omega: lt.omega0[a] });
            }
        }
        self.short = next;
        self.cycle += 1;
        let f = self.params.preview_steps;
        let t_front = (self.cycle + f as u64) as f64 * dt;
        let s = self.timeline.sample(&self.plan, t_front, &mut self.hint_front);
        // check_dynamics proved every sample valid; past the plan the end state holds.
        let d = node_dynamics(&self.params, &s).unwrap_or(self.long.node(f as isize));
        self.long.push(d);
        self.lt = self.long.solve();
        self.output = self.make_output();
        Ok(&self.output)
    }

    fn make_output(&mut self) -> Output {
        let lt = self.lt;
        let p = &self.params;
        let t = self.time();
        let s = self.timeline.sample(&self.plan, t, &mut self.hint_now);
        let node = self.long.node(0);
        let mut o = Output { time: t, cycle: self.cycle, phase: s.phase, omega: node.omega, ..Output::default() };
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
        let w = wrench::distribute(&total, &s.alpha, &s.position);
        for i in 0..LIMB_COUNT {
            o.limbs[i] = LimbOutput {
                in_contact: s.in_contact[i],
                contact_detected: s.in_contact[i],
                velocity: Vector3::zeros(),
                position: if s.in_contact[i] { s.position[i] } else { self.next_contact(i, s.phase) },
                ratio: s.alpha[i],
                wrench: w[i],
            };
        }
        o
    }

    /// Position of limb `i`'s next contact after phase `j` (or its last one).
    fn next_contact(&self, i: usize, j: usize) -> Vector3<f64> {
        let ph = &self.plan.phases;
        ph[j..]
            .iter()
            .chain(ph[..j].iter().rev())
            .find_map(|p| p.contacts[i].as_ref().map(|c| c.position))
            .unwrap_or_default()
    }
}

fn validate_input(input: &StepInput) -> Result<(), StepError> {
    const NAMES: [&str; 6] = ["force.x", "force.y", "force.z", "moment.x", "moment.y", "moment.z"];
    for l in limb::Limb::ALL {
        let w = &input.wrench[l.index()];
        for (k, v) in w.force.iter().chain(w.moment.iter()).enumerate() {
            if !v.is_finite() {
                return Err(StepError::NonFinite { limb: l.plan_name(), component: NAMES[k], value: *v });
            }
        }
    }
    Ok(())
}
