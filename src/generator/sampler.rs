//! The plan sampled at one instant: everything the dynamics need from the plan — contacts,
//! force distribution ratios (eq. 12-13, [`ratio`]) and the CoM height with its rate and
//! acceleration ([`height`]) — on the actual phase times of a [`Timeline`]. It sits above
//! the three, which know nothing of each other's sampling.

use super::height;
use super::limb::{Limb, LIMB_COUNT};
use super::plan::Plan;
use super::ratio;
use super::timeline::Timeline;
use nalgebra::Vector3;

/// Everything the dynamics need from the plan at one instant.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlanSample {
    /// Phase index at this instant (clamped to the plan: before start = 0, after end = last).
    pub phase: usize,
    /// Force distribution ratio (α_x, α_y, α_z) per limb, eq. 12; zero for limbs not in contact.
    pub alpha: [Vector3<f64>; LIMB_COUNT],
    /// Contact position p_i per limb (world) for limbs in contact, else zero.
    pub position: [Vector3<f64>; LIMB_COUNT],
    /// Limbs in contact in this phase.
    pub in_contact: [bool; LIMB_COUNT],
    /// CoM height z_G \[m\], its rate \[m/s\] and acceleration \[m/s²\] (cubic waypoints).
    pub com_z: [f64; 3],
}

/// Sample `plan` at plan time `t` on timeline `tl`. `hint` is a phase index near `t`
/// (updated); O(1) when `t` moves monotonically. Never allocates.
///
/// Ratios follow [`ratio::ratio_at`] (eq. 12-13, cubic transitions), the height
/// [`height::height_in_phase`]. Before t = 0 the plan's start state holds (phase 0,
/// ratios `b_0`, initial height); after the end the end state (last phase, its end
/// ratios, last height).
pub fn sample(plan: &Plan, tl: &Timeline, t: f64, hint: &mut usize) -> PlanSample {
    let n = tl.len().min(plan.phases.len());
    if n == 0 {
        return sample_in_phase(plan, tl, 0, t);
    }
    let j = tl.phase_at(t, *hint).min(n - 1);
    *hint = j;
    sample_in_phase(plan, tl, j, t)
}

/// Sample `plan` at plan time `t` as part of phase `j` (clamped to the phase), e.g. at the
/// instant a phase ends, while the contact-timing adjustment has not yet decided whether
/// it ends. Never allocates.
pub fn sample_in_phase(plan: &Plan, tl: &Timeline, j: usize, t: f64) -> PlanSample {
    let n = tl.len().min(plan.phases.len());
    let mut s = PlanSample {
        phase: 0,
        alpha: [Vector3::zeros(); LIMB_COUNT],
        position: [Vector3::zeros(); LIMB_COUNT],
        in_contact: [false; LIMB_COUNT],
        com_z: [plan.initial_com_height, 0.0, 0.0],
    };
    if n == 0 {
        return s;
    }
    let j = j.min(n - 1);
    s.phase = j;
    s.alpha = ratio::ratio_at(plan, tl, j, t);
    for l in Limb::ALL {
        if let Some(c) = &plan.phases[j].contacts[l.index()] {
            s.in_contact[l.index()] = true;
            s.position[l.index()] = c.position;
        }
    }
    s.com_z = height::height_in_phase(plan, tl, j, t);
    s
}
