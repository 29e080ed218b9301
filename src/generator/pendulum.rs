//! The virtual pendulum of one window node (eq. 16-18): the representative point u_k of the
//! contacts (eq. 17, with the σ term of eq. 15) and ω_k = √((g + z̈_G)/(z_G − Σα p_z)) per
//! horizontal axis (eq. 18), or why the plan gives none at that instant.

use super::error::GeneratorError;
use super::height::Segment;
use super::limb::LIMB_COUNT;
use super::long_term::NodeDynamics;
use super::params::{ParamError, Params, MAX_SIGMA_SHIFT};
use super::plan::Plan;
use super::ratio;
use super::sampler::PlanSample;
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
    let sigma = p.sigma;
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
                "ω·ΔT = {:?} > 1: control period too long for this pendulum",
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

/// Check the pendulum of eq. 18 is well defined at every instant of the plan, phase by phase
/// in O(1) each (so O(phases), whatever the durations).
///
/// Within a phase the CoM height is one cubic step between its waypoints and Σ α p_z one
/// cubic step per ratio piece (one for a pure transfer phase, one per half otherwise, see
/// [`ratio`](super::ratio)), so on each piece the pendulum height h(t) = z_G − Σ α p_z
/// (eq. 18, per axis) is a cubic polynomial of t: its minimum and maximum lie at the piece's
/// ends or where h' = 0 (a quadratic). z̈_G is linear on the piece: g + z̈_G is smallest at
/// one of its ends. ω·ΔT ≤ 1 is checked with the largest g + z̈_G over the smallest h
/// (an upper bound of ω² on the piece). Every candidate instant is evaluated with the same
/// functions the window samples with.
///
/// Returns the plan's lowest pendulum height and smallest g + z̈ (what bounds a negative
/// online CoM-height offset and σ).
pub(super) fn check_dynamics(
    params: &Params,
    plan: &Plan,
    tl: &Timeline,
) -> Result<PlanDynamics, GeneratorError> {
    let mut out = PlanDynamics {
        lowest_pendulum: f64::INFINITY,
        min_gz: f64::INFINITY,
    };
    for j in 0..plan.phases.len().min(tl.len()) {
        let d = check_phase(params, plan, tl, j).map_err(|(t, m)| dyn_err(plan, j, t, m))?;
        out.lowest_pendulum = out.lowest_pendulum.min(d.lowest_pendulum);
        out.min_gz = out.min_gz.min(d.min_gz);
    }
    Ok(out)
}

/// Extremes of the pendulum of eq. 18 over a plan or a phase.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct PlanDynamics {
    /// Lowest pendulum height z_G − Σ α p_z (either axis) \[m\].
    pub lowest_pendulum: f64,
    /// Smallest g + z̈_G \[m/s²\].
    pub min_gz: f64,
}

/// How much higher the contacts of phases `from..` in which limb `i` stays in contact may
/// move before a pendulum of eq. 18 gets shorter than `min_pendulum_height` \[m\] (0 when one
/// already is).
pub(super) fn headroom(params: &Params, plan: &Plan, tl: &Timeline, i: usize, from: usize) -> f64 {
    let mut room = f64::INFINITY;
    for j in from..plan.phases.len().min(tl.len()) {
        if plan.phases[j].contacts[i].is_none() {
            break;
        }
        room = room.min(match check_phase(params, plan, tl, j) {
            Ok(d) => d.lowest_pendulum - params.min_pendulum_height,
            Err(_) => 0.0,
        });
    }
    room.max(0.0)
}

/// The check of [`check_dynamics`] on phase `j`: its extremes, or `Err((plan time, message))`.
fn check_phase(params: &Params, plan: &Plan, tl: &Timeline, j: usize) -> Result<PlanDynamics, (f64, String)> {
    let mut lowest = f64::INFINITY;
    let mut min_gz = f64::INFINITY;
    let (start, end) = (tl.start(j), tl.end(j));
    let seg = Segment::in_phase(plan, tl, j);
    let pieces: &[(f64, f64)] = if ratio::is_transfer_phase(plan, j) {
        &[(0.0, 1.0)]
    } else {
        &[(0.0, 0.5), (0.5, 1.0)]
    };
    let len = end - start;
    for &(ua, ub) in pieces {
        let (ta, tb) = (start + ua * len, start + ub * len);
        // g + z̈ at both ends of the piece (left and right limits inside it).
        let zdd = |t: f64| match seg.ends() {
            Some((t0, z0, t1, z1)) if t1 > t0 => {
                let tau = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
                (z1 - z0) * (6.0 - 12.0 * tau) / ((t1 - t0) * (t1 - t0))
            }
            _ => 0.0,
        };
        let (ga, gb) = (params.gravity + zdd(ta), params.gravity + zdd(tb));
        for (t, gz) in [(ta, ga), (tb, gb)] {
            if !(gz > 0.0) {
                return Err((
                    t,
                    format!(
                        "CoM vertical acceleration {:?} m/s² cancels gravity (g + z̈ must be > 0)",
                        gz - params.gravity
                    ),
                ));
            }
        }
        let gz_max = ga.max(gb);
        min_gz = min_gz.min(ga.min(gb));
        for axis in 0..2 {
            // Σ α p_z of the axis at phase time τ ∈ [0, 1].
            let support = |tau: f64| -> f64 {
                let alpha = ratio::ratio_in_phase(plan, j, tau);
                let mut s = 0.0;
                for (i, c) in plan.phases[j].contacts.iter().enumerate() {
                    if let Some(c) = c {
                        s += alpha[i][axis] * c.position.z;
                    }
                }
                s
            };
            let h = |t: f64| {
                let tau = if len > 0.0 {
                    ((t - start) / len).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                seg.at(t)[0] - support(tau)
            };
            let (pa, pb) = (support(ua), support(ub));
            let mut candidates = [ta, tb, f64::NAN, f64::NAN];
            let roots = critical_times(&seg, ta, tb, pb - pa);
            candidates[2..].copy_from_slice(&roots);
            let mut h_min = f64::INFINITY;
            for &t in candidates.iter().filter(|t| t.is_finite()) {
                let v = h(t);
                if !(v >= params.min_pendulum_height) {
                    return Err((
                        t,
                        format!(
                            "virtual pendulum height z_G − Σα p_z = {v:.4} m on axis {} is below min_pendulum_height {} m",
                            ["x", "y"][axis],
                            params.min_pendulum_height
                        ),
                    ));
                }
                h_min = h_min.min(v);
            }
            lowest = lowest.min(h_min);
            let omega = (gz_max / h_min).sqrt();
            if !(omega * params.dt <= 1.0) {
                return Err((
                    ta,
                    format!(
                        "ω·ΔT = {:?} > 1: control period too long for this pendulum",
                        omega * params.dt
                    ),
                ));
            }
        }
    }
    Ok(PlanDynamics {
        lowest_pendulum: lowest,
        min_gz,
    })
}

/// Interior instants of the piece [ta, tb] where h' = 0, for h = z_G − (P_a + ΔP·s(τ_p)),
/// z_G = z0 + Δz·s(τ_z), s(x) = 3x² − 2x³: with s'(x) = 6x(1 − x) the condition
/// Δz/T · τ_z(1 − τ_z) = ΔP/L · τ_p(1 − τ_p) is a quadratic in t. `NaN` for no root.
fn critical_times(seg: &Segment, ta: f64, tb: f64, dp: f64) -> [f64; 2] {
    let lp = tb - ta;
    if !(lp > 0.0) {
        return [f64::NAN; 2];
    }
    // f(t) = c1 (t − T0)(T1 − t) − c2 (t − ta)(tb − t), c1 = Δz/T³, c2 = ΔP/L³.
    let (c1, t0, t1) = match seg.ends() {
        Some((t0, z0, t1, z1)) if t1 > t0 => ((z1 - z0) / (t1 - t0).powi(3), t0, t1),
        _ => (0.0, 0.0, 0.0),
    };
    let c2 = dp / lp.powi(3);
    let a = c2 - c1;
    let b = c1 * (t0 + t1) - c2 * (ta + tb);
    let c = c2 * ta * tb - c1 * t0 * t1;
    let mut out = [f64::NAN; 2];
    let inside = |t: f64| if t > ta && t < tb { t } else { f64::NAN };
    if a.abs() <= 1e-300 {
        if b.abs() > 1e-300 {
            out[0] = inside(-c / b);
        }
        return out;
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return out;
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    out[0] = inside(q / a);
    if q != 0.0 {
        out[1] = inside(c / q);
    }
    out
}

/// σ within its range for this plan: the shift of the representative point by σ (eq. 16-17),
/// σ/(m(g + z̈)), at most [`MAX_SIGMA_SHIFT`] over the plan (its smallest g + z̈).
pub(super) fn check_sigma(params: &Params, d: &PlanDynamics) -> Result<(), ParamError> {
    let limit = MAX_SIGMA_SHIFT * params.mass * d.min_gz;
    for (i, field) in ["sigma[0]", "sigma[1]"].into_iter().enumerate() {
        if !(params.sigma[i].abs() <= limit) {
            return Err(ParamError::OutOfRange {
                field,
                value: params.sigma[i],
                message: "would shift the representative point by more than 0.5 m somewhere in the plan: \
                          |σ| <= 0.5 m × mass × the plan's smallest g + z̈ (eq. 16-17)",
            });
        }
    }
    Ok(())
}
