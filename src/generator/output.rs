//! What the generator outputs for one instant.

use super::command::CommandMode;
use super::contact_timing::{ContactTiming, MissedContact};
use super::distribution::{DistributionResult, QpStatus};
use super::limb::LIMB_COUNT;
use super::long_term::{LongTermState, NodeDynamics};
use super::orientation::LimbAttitude;
use super::sampler::PlanSample;
use super::swing::LimbRef;
use super::wrench::Wrench;
use nalgebra::Vector3;

/// Output of one limb.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LimbOutput {
    /// Limb in contact according to the plan at this time.
    pub in_contact: bool,
    /// Contact detected from the measured wrench (debounced); equals `in_contact` without sensing.
    pub contact_detected: bool,
    /// Reference position \[m\]: the contact position while in contact, else the swing trajectory.
    pub position: Vector3<f64>,
    /// Reference velocity \[m/s\].
    pub velocity: Vector3<f64>,
    /// Force distribution ratio (α_x, α_y, α_z), eq. 12.
    pub ratio: Vector3<f64>,
    /// Reference wrench of the limb (eq. 10-12), moment about `position`.
    pub wrench: Wrench,
    /// Measured normal force along the normal of the limb's current (or next) contact, as
    /// used for the contact detection \[N\] (0 without sensing; negative: pulling).
    pub normal_force: f64,
    /// Reference orientation, limb frame to world, as a unit quaternion `[w, x, y, z]`
    /// (the contact's R_ci in contact; kept in one hemisphere from cycle to cycle).
    pub orientation: [f64; 4],
    /// Reference angular velocity in the world frame \[rad/s\].
    pub angular_velocity: Vector3<f64>,
}

/// What happened to the inputs in one cycle, for whoever reports it (the FMU logs it).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Notices {
    /// The landing offset input was outside its range and was clamped to it.
    pub landing_offset_clamped: bool,
    /// A phase ended at its maximum duration without its contact this cycle (§III-C).
    pub missed_contact: Option<MissedContact>,
    /// The velocity command was outside its limits and was clamped to them.
    pub command_clamped: bool,
    /// A command switch took effect this cycle: the mode and the step boundary \[s\] from
    /// which the new footsteps run.
    pub command_switch: Option<(CommandMode, f64)>,
}

/// Everything the generator outputs for one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Output {
    /// Time t = k·ΔT \[s\] these values describe.
    pub time: f64,
    /// Control cycles done (k).
    pub cycle: u64,
    /// CoM position p_G \[m\].
    pub com: Vector3<f64>,
    /// CoM velocity \[m/s\].
    pub com_vel: Vector3<f64>,
    /// CoM acceleration [m/s²]: horizontal ω²(p − u) (eq. 16), vertical from the height cubic.
    pub com_acc: Vector3<f64>,
    /// Generated ZMP u of the short-term trajectory (held over the next cycle) \[m\];
    /// z = Σ α_z p_z.
    pub zmp: Vector3<f64>,
    /// Planned ZMP (representative point u_k of eq. 17 from the plan) \[m\].
    pub planned_zmp: Vector3<f64>,
    /// Long-term trajectory at this time: [x, ẋ] per horizontal axis.
    pub long_term: [[f64; 2]; 2],
    /// ω per horizontal axis (eq. 18) \[1/s\].
    pub omega: [f64; 2],
    /// Current phase index.
    pub phase: usize,
    /// When the current phase began (after the contact-timing adjustment) \[s\]: a landing
    /// is taken at the first sample of its contact, so a phase may have begun before the
    /// cycle in which `phase` changed.
    pub phase_start: f64,
    /// Time left in the current phase (nominal end after adjustments) \[s\].
    pub phase_time_left: f64,
    /// Accumulated timing shift of the plan by the contact-timing adjustment \[s\]
    /// (negative: ahead of the nominal plan).
    pub timing_shift: f64,
    /// Phases that ended at their maximum duration without the expected contact.
    pub missed_contacts: u32,
    /// Outcome of the feasible-ZMP force distribution this cycle (a failure keeps the previous
    /// feasible solution).
    pub qp_status: QpStatus,
    /// QPs solved by the clarabel fallback since the start, because the active-set method did
    /// not converge or met a singular working set (0 on every run the tests know).
    pub qp_fallbacks: u64,
    /// Feasible ZMP realisable by the current contacts (equals `zmp` when no QP was needed) \[m\].
    pub feasible_zmp: Vector3<f64>,
    /// Per-limb outputs (index = `Limb::index`).
    pub limbs: [LimbOutput; LIMB_COUNT],
    /// What happened to the inputs this cycle.
    pub notices: Notices,
    /// Base (waist) yaw reference ψ_b \[rad\]: the mean of the two feet's yaws (unwrapped).
    pub base_yaw: f64,
    /// Its rate \[rad/s\].
    pub base_yaw_rate: f64,
}

/// The CoM motion of one instant: horizontal from the short-term tracking (eq. 23-26) on the
/// pendulum of window node 0 (eq. 16: p̈ = ω²(p − u)), vertical from the CoM-height plan.
#[derive(Clone, Copy, Debug)]
pub(super) struct ComMotion {
    pub com: Vector3<f64>,
    pub com_vel: Vector3<f64>,
    pub com_acc: Vector3<f64>,
    pub zmp: Vector3<f64>,
    pub planned_zmp: Vector3<f64>,
}

impl ComMotion {
    /// From the short-term states `[x, ẋ, u]` per axis, node 0's pendulum and the plan now
    /// (its CoM height and the ZMP height Σ α_z p_z).
    pub fn of(short: [Vector3<f64>; 2], node: &NodeDynamics, now: &PlanSample) -> Self {
        let mut m = ComMotion {
            com: Vector3::zeros(),
            com_vel: Vector3::zeros(),
            com_acc: Vector3::zeros(),
            zmp: Vector3::zeros(),
            planned_zmp: Vector3::zeros(),
        };
        let mut zmp_z = 0.0;
        for i in 0..LIMB_COUNT {
            zmp_z += now.alpha[i].z * now.position[i].z;
        }
        for a in 0..2 {
            let st = short[a];
            m.com[a] = st[0];
            m.com_vel[a] = st[1];
            m.zmp[a] = st[2];
            m.com_acc[a] = node.omega[a] * node.omega[a] * (st[0] - st[2]);
            m.planned_zmp[a] = node.u[a];
        }
        m.zmp.z = zmp_z;
        m.planned_zmp.z = zmp_z;
        m.com.z = now.com_z[0];
        m.com_vel.z = now.com_z[1];
        m.com_acc.z = now.com_z[2];
        m
    }
}

/// Everything one instant's [`Output`] is assembled from.
pub(super) struct OutputParts<'a> {
    pub time: f64,
    pub cycle: u64,
    pub phase: usize,
    pub phase_start: f64,
    pub phase_end: f64,
    pub timing: &'a ContactTiming,
    pub motion: &'a ComMotion,
    pub node: &'a NodeDynamics,
    pub long_term: &'a LongTermState,
    pub now: &'a PlanSample,
    pub limbs: &'a [LimbRef; LIMB_COUNT],
    pub attitudes: &'a [LimbAttitude; LIMB_COUNT],
    pub quaternions: &'a [[f64; 4]; LIMB_COUNT],
    pub base_yaw: (f64, f64),
    pub distribution: &'a DistributionResult,
    pub qp_fallbacks: u64,
    pub normal_force: [f64; LIMB_COUNT],
    pub notices: Notices,
}

/// Largest horizontal distance of the CoM from the centre of the contacts in force \[m\]
/// ([`Output::outside_envelope`]): the longest step the plan ranges allow (1.5 m between
/// supports) plus the largest landing offset (0.5 m).
pub const MAX_COM_DISTANCE: f64 = 2.0;
/// Largest virtual pendulum height z_G − Σ α p_z (eq. 18) of the envelope \[m\].
pub const MAX_PENDULUM_HEIGHT: f64 = 5.0;

impl Output {
    /// Why this output is outside the physical envelope every accepted plan, parameter set
    /// and input keeps (property-tested in `tests/ranges.rs`), or `None`: the CoM within
    /// [`MAX_COM_DISTANCE`] horizontally of the centre of the contacts in force, and its
    /// virtual pendulum (eq. 18, per axis) between `min_pendulum_height` and
    /// [`MAX_PENDULUM_HEIGHT`]. A restored FMU state must be inside it.
    pub fn outside_envelope(&self, min_pendulum_height: f64) -> Option<String> {
        let on = (0..LIMB_COUNT).filter(|&i| self.limbs[i].in_contact);
        let n = on.clone().count();
        if n == 0 {
            return Some("no contact is in force".to_string());
        }
        let centre = on.fold(Vector3::zeros(), |s, i| s + self.limbs[i].position) / n as f64;
        let d = (self.com.xy() - centre.xy()).norm();
        if !(d <= MAX_COM_DISTANCE) {
            return Some(format!(
                "the CoM {:?} is {d:?} m from the centre {:?} of the contacts in force (at most {MAX_COM_DISTANCE:?} m)",
                self.com.as_slice(),
                centre.as_slice()
            ));
        }
        for a in 0..2 {
            let h = self.com.z
                - (0..LIMB_COUNT)
                    .map(|i| self.limbs[i].ratio[a] * self.limbs[i].position.z)
                    .sum::<f64>();
            if !(h >= min_pendulum_height - 1e-9 && h <= MAX_PENDULUM_HEIGHT) {
                return Some(format!(
                    "the virtual pendulum height (eq. 18, axis {a}) {h:?} m is outside [{min_pendulum_height:?}, {MAX_PENDULUM_HEIGHT:?}] m"
                ));
            }
        }
        None
    }
}

impl OutputParts<'_> {
    /// The output of this instant.
    pub fn output(&self) -> Output {
        let m = self.motion;
        let d = self.distribution;
        let mut o = Output {
            time: self.time,
            cycle: self.cycle,
            phase: self.phase,
            phase_start: self.phase_start,
            omega: self.node.omega,
            phase_time_left: (self.phase_end - self.time).max(0.0),
            timing_shift: self.timing.shift,
            missed_contacts: self.timing.missed,
            com: m.com,
            com_vel: m.com_vel,
            com_acc: m.com_acc,
            zmp: m.zmp,
            planned_zmp: m.planned_zmp,
            qp_status: d.status,
            qp_fallbacks: self.qp_fallbacks,
            feasible_zmp: d.zmp,
            notices: self.notices,
            base_yaw: self.base_yaw.0,
            base_yaw_rate: self.base_yaw.1,
            ..Output::default()
        };
        for a in 0..2 {
            o.long_term[a] = self.long_term.x0[a];
        }
        for i in 0..LIMB_COUNT {
            o.limbs[i] = LimbOutput {
                in_contact: self.now.in_contact[i],
                contact_detected: self.timing.detected(i),
                position: self.limbs[i].position,
                velocity: self.limbs[i].velocity,
                ratio: self.now.alpha[i],
                wrench: d.limbs[i],
                normal_force: self.normal_force[i],
                orientation: self.quaternions[i],
                angular_velocity: self.attitudes[i].angular_velocity,
            };
        }
        o
    }
}
