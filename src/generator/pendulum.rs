//! The virtual pendulum of one window node (eq. 16-18): the representative point u_k of the
//! contacts (eq. 17, with the σ term of eq. 15) and ω_k = √((g + z̈_G)/(z_G − Σα p_z)) per
//! horizontal axis (eq. 18), or why the plan gives none at that instant.

use super::error::GeneratorError;
use super::limb::LIMB_COUNT;
use super::long_term::NodeDynamics;
use super::params::Params;
use super::plan::Plan;
use super::sampler::{self, PlanSample};
use super::timeline::Timeline;

/// The part of a window node that comes from the contacts and ratios alone (not from the
/// CoM height): Σ α_z p (x, y) and Σ α p_z (per axis) of eq. 17-18.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct PlanPart {
    rep: [f64; 2],
    hz: [f64; 2],
}

impl PlanPart {
    /// The contact part of plan sample `s`.
    pub fn of(s: &PlanSample) -> Self {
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
pub(super) fn node_dynamics(p: &Params, s: &PlanSample) -> Result<NodeDynamics, String> {
    pendulum(p, &PlanPart::of(s), &s.com_z)
}

/// Pendulum of eq. 17-18 from the contact part of a node and the CoM height `[z, ż, z̈]`.
pub(super) fn pendulum(p: &Params, part: &PlanPart, com_z: &[f64; 3]) -> Result<NodeDynamics, String> {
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

/// A [`GeneratorError::Dynamics`] at phase `phase` of `plan`.
pub(super) fn dyn_err(plan: &Plan, phase: usize, time: f64, message: String) -> GeneratorError {
    let line = plan.phases.get(phase).map_or(0, |p| p.line);
    GeneratorError::Dynamics {
        phase,
        line,
        time,
        message,
    }
}

/// Check the pendulum of eq. 18 is well defined on every ΔT sample of the plan.
pub(super) fn check_dynamics(params: &Params, plan: &Plan, tl: &Timeline) -> Result<(), GeneratorError> {
    let end = tl.plan_end();
    let n = (end / params.dt).ceil() as u64 + 1;
    let mut hint = 0;
    for k in 0..=n {
        let t = k as f64 * params.dt;
        let s = sampler::sample(plan, tl, t, &mut hint);
        node_dynamics(params, &s).map_err(|m| dyn_err(plan, s.phase, t, m))?;
    }
    Ok(())
}
