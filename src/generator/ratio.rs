//! Force distribution ratio interpolation (eq. 12-13, paper §IV-A: "at force transition
//! phase, force distribution ratio is interpolated by a 3rd order time polynomial").
//!
//! # Knots
//!
//! * At every phase boundary `j` (between phase `j-1` and phase `j`) a *boundary ratio*
//!   `b_j`: the target ratio of phase `j-1` when `contacts(j-1) ⊆ contacts(j)` (limbs land:
//!   the landing limbs start at 0), otherwise (`contacts(j) ⊂ contacts(j-1)`, limbs lift
//!   off) the target of phase `j` (the lifting limbs end at 0). `b_0` is the target of
//!   phase 0 and `b_N` (plan end) the target of the last phase.
//! * At the mid-time of every phase its own target `α_j`.
//!
//! # Curves
//!
//! With `s(τ) = 3τ² − 2τ³` and `τ = (t − start_j) / (end_j − start_j)` from the
//! [`Timeline`]'s actual phase times:
//!
//! * *pure transfer phase* — `α_j = (b_j + b_{j+1}) / 2` for every limb and axis within
//!   [`TRANSFER_TOLERANCE`] (biped double support 1 → 0.5 → 0, trot four-limb support
//!   0.4/0.6 → 0.2/0.3 → 0.4/0.6): one cubic `b_j + s(τ)(b_{j+1} − b_j)` over the whole
//!   phase;
//! * otherwise two cubics, `b_j → α_j` over the first half and `α_j → b_{j+1}` over the
//!   second half, each `s` of the local half-time.
//!
//! Every curve is a convex combination of knot vectors, so per-axis sums stay 1 (eq. 13)
//! and values stay in `[0, 1]`; `s'(0) = s'(1) = 0`, so value and first derivative are
//! continuous at every knot. A single-support phase has `b_j = α_j = b_{j+1}` and a
//! constant ratio; a limb is exactly 0 when it lands and when it lifts off.
//!
//! Evaluation never allocates.

use super::cubic::cubic_step;
use super::limb::{Limb, LIMB_COUNT};
use super::plan::{is_subset, Plan};
use super::timeline::Timeline;
use nalgebra::Vector3;

/// Per-limb force distribution ratios `α_i` (eq. 12), index = [`Limb::index`].
pub type Ratios = [Vector3<f64>; LIMB_COUNT];

/// Tolerance of the pure-transfer test `α_j = (b_j + b_{j+1}) / 2`.
pub const TRANSFER_TOLERANCE: f64 = 1e-9;

/// Target ratios `α_j` of phase `j` (eq. 12): the plan's ratio for limbs in contact, zero
/// for the others. All zero when `j` is out of range.
pub fn target_ratios(plan: &Plan, j: usize) -> Ratios {
    let mut out = [Vector3::zeros(); LIMB_COUNT];
    if let Some(phase) = plan.phases.get(j) {
        for l in Limb::ALL {
            if let Some(c) = &phase.contacts[l.index()] {
                out[l.index()] = c.ratio;
            }
        }
    }
    out
}

/// Boundary ratio `b_j` at the start of phase `j` (`j = N` gives the plan end): the target
/// of phase `j-1` when `contacts(j-1) ⊆ contacts(j)`, else the target of phase `j`;
/// `b_0 = α_0`, `b_N = α_{N-1}`. Indices beyond `N` behave like `N`.
pub fn boundary_ratios(plan: &Plan, j: usize) -> Ratios {
    let n = plan.phases.len();
    if n == 0 {
        return [Vector3::zeros(); LIMB_COUNT];
    }
    if j == 0 {
        return target_ratios(plan, 0);
    }
    if j >= n {
        return target_ratios(plan, n - 1);
    }
    if is_subset(&plan.in_contact(j - 1), &plan.in_contact(j)) {
        target_ratios(plan, j - 1)
    } else {
        target_ratios(plan, j)
    }
}

/// True when phase `j` is a pure transfer phase: `α_j = (b_j + b_{j+1}) / 2` on every limb
/// and axis within [`TRANSFER_TOLERANCE`], so one cubic spans the whole phase.
pub fn is_transfer_phase(plan: &Plan, j: usize) -> bool {
    let (b0, a, b1) = knots(plan, j);
    (0..LIMB_COUNT)
        .all(|i| (0..3).all(|k| (a[i][k] - 0.5 * (b0[i][k] + b1[i][k])).abs() <= TRANSFER_TOLERANCE))
}

fn knots(plan: &Plan, j: usize) -> (Ratios, Ratios, Ratios) {
    (
        boundary_ratios(plan, j),
        target_ratios(plan, j),
        boundary_ratios(plan, j + 1),
    )
}

/// Ratios in phase `j` at normalised phase time `tau` ∈ [0, 1] (clamped; NaN gives 0):
/// `b_j` at 0, `α_j` at 0.5, `b_{j+1}` at 1, with the cubic(s) described in the module
/// documentation. `j` beyond the last phase is clamped to it.
pub fn ratio_in_phase(plan: &Plan, j: usize, tau: f64) -> Ratios {
    let n = plan.phases.len();
    if n == 0 {
        return [Vector3::zeros(); LIMB_COUNT];
    }
    let j = j.min(n - 1);
    let tau = if tau.is_nan() { 0.0 } else { tau.clamp(0.0, 1.0) };
    let (b0, a, b1) = knots(plan, j);
    let transfer = (0..LIMB_COUNT)
        .all(|i| (0..3).all(|k| (a[i][k] - 0.5 * (b0[i][k] + b1[i][k])).abs() <= TRANSFER_TOLERANCE));
    // First half: b0 + u (a − b0); second half: a + v (b1 − a); u, v ∈ [0, 1].
    // Pure transfer: u = 2 s(τ), v = 2 s(τ) − 1 (one cubic b0 → b1 through a);
    // otherwise u = s(2τ), v = s(2τ − 1) (two cubics).
    let mut out = [Vector3::zeros(); LIMB_COUNT];
    if tau < 0.5 {
        let u = if transfer {
            (2.0 * cubic_step(tau)[0]).min(1.0)
        } else {
            cubic_step(2.0 * tau)[0]
        };
        for i in 0..LIMB_COUNT {
            out[i] = b0[i] + (a[i] - b0[i]) * u;
        }
    } else {
        let v = if transfer {
            (2.0 * cubic_step(tau)[0] - 1.0).max(0.0)
        } else {
            cubic_step(2.0 * tau - 1.0)[0]
        };
        for i in 0..LIMB_COUNT {
            out[i] = a[i] + (b1[i] - a[i]) * v;
        }
    }
    out
}

/// Force distribution ratios `α_i(t)` (eq. 12) of every limb at time `t` in phase `phase`,
/// using the timeline's actual start and end of that phase (§III-C timing adjustment moves
/// them). `t` outside the phase is clamped to it, so before the plan the start state `b_0`
/// holds and after it the end state `b_N`. Zero for limbs not in contact; per-axis sums
/// are 1 (eq. 13). Never allocates.
pub fn ratio_at(plan: &Plan, timeline: &Timeline, phase: usize, t: f64) -> Ratios {
    let n = plan.phases.len().min(timeline.len());
    if n == 0 {
        return ratio_in_phase(plan, 0, 0.0);
    }
    let j = phase.min(n - 1);
    let (start, end) = (timeline.start(j), timeline.end(j));
    let tau = if end > start {
        (t - start) / (end - start)
    } else if t >= start {
        1.0
    } else {
        0.0
    };
    ratio_in_phase(plan, j, tau)
}
