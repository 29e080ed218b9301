//! The working plan in time: the plan as loaded plus online modifications and landing
//! corrections, its actual phase timing ([`Timeline`], moved by the contact-timing
//! adjustment of §III-C) and the instant at which its t = 0 happened (changes on a replan).
//! Every stage asks it where and when the contacts are.

use super::error::GeneratorError;
use super::limb::LIMB_COUNT;
use super::params::Params;
use super::pendulum::{check_dynamics, headroom, PlanDynamics};
use super::plan::{Phase, Plan};
use super::sampler::{self, PlanSample};
use super::timeline::Timeline;
use nalgebra::Vector3;

/// Height above the last (or next) contact at which a limb without a pending landing is parked \[m\].
pub const PARK_HEIGHT: f64 = 0.1;

/// The working plan, its timeline (plan time) and its origin (absolute time of plan t = 0).
///
/// **Storage of generated phases**: the footstep generator appends phases to the plan and the
/// timeline in control cycles, so both keep `capacity` phases reserved (at construction, on
/// a replan, after a change of the footstep parameters — never in a cycle) and the reserve
/// survives a clone or an FMU state ([`Clone`] re-reserves; so does deserialisation). When
/// the reserve runs short, [`Schedule::drop_front`] drops phases of the past (moving the
/// rest down in place, no allocation); `phase_base` counts them so that the phase numbers
/// the generator reports keep increasing.
#[derive(Debug, PartialEq)]
pub(super) struct Schedule {
    pub plan: Plan,
    pub timeline: Timeline,
    pub origin: f64,
    /// The lowest pendulum height z_G − Σ α p_z and the smallest g + z̈ of the plan as
    /// loaded (eq. 18).
    pub dynamics: PlanDynamics,
    /// The largest upward move of a contact (landing correction or landing offset) since the
    /// plan was loaded \[m\]: it uses up the pendulum headroom the CoM-height offset may use.
    pub raised: f64,
    /// Phases dropped from the front of the working plan so far.
    pub phase_base: usize,
    /// Phases reserved in the plan and the timeline.
    pub capacity: usize,
}

impl Clone for Schedule {
    fn clone(&self) -> Self {
        let mut s = Schedule {
            plan: self.plan.clone(),
            timeline: self.timeline.clone(),
            origin: self.origin,
            dynamics: self.dynamics,
            raised: self.raised,
            phase_base: self.phase_base,
            capacity: self.capacity,
        };
        s.reserve(self.capacity);
        s
    }
}

impl Schedule {
    /// The plan with its nominal timing, starting at absolute time `origin`, after the
    /// dynamics check of eq. 18 (its error names the phase and instant).
    pub fn new(plan: Plan, origin: f64, params: &Params) -> Result<Schedule, GeneratorError> {
        let timeline = Timeline::nominal(&plan);
        let dynamics = check_dynamics(params, &plan, &timeline)?;
        let capacity = plan.phases.len();
        Ok(Schedule {
            plan,
            timeline,
            origin,
            dynamics,
            raised: 0.0,
            phase_base: 0,
            capacity,
        })
    }

    /// Reserve room for `capacity` phases in the plan and the timeline (allocates: call it
    /// outside control cycles).
    pub fn reserve(&mut self, capacity: usize) {
        let capacity = capacity.max(self.len());
        self.plan.phases.reserve_exact(capacity - self.plan.phases.len());
        self.timeline.reserve(capacity);
        self.capacity = capacity;
    }

    /// Phases that can still be appended without reallocation.
    pub fn room(&self) -> usize {
        self.capacity
            .min(self.plan.phases.capacity())
            .min(self.timeline.capacity())
            .saturating_sub(self.len())
    }

    /// Append `phase` after the last one; `false` (nothing changed) when there is no room.
    pub fn push(&mut self, phase: Phase) -> bool {
        if self.room() == 0 {
            return false;
        }
        self.timeline
            .push_phase(phase.duration, phase.com_height.is_some());
        self.plan.phases.push(phase);
        true
    }

    /// Give the last phase the CoM height waypoint `z` \[m\].
    pub fn set_last_waypoint(&mut self, z: f64) {
        if let Some(p) = self.plan.phases.last_mut() {
            p.com_height = Some(z);
            self.timeline.mark_last_waypoint();
        }
    }

    /// Keep the first `n` phases.
    pub fn truncate(&mut self, n: usize) {
        self.plan.phases.truncate(n);
        self.timeline.truncate(n);
    }

    /// Drop the first `k` phases in place (they are past: the caller keeps every phase the
    /// stages still read). The heights stay the same: the CoM height of the dropped part's
    /// last waypoint becomes the plan's initial height, which the caller must make valid
    /// ([`Schedule::droppable`]).
    pub fn drop_front(&mut self, k: usize) {
        let k = k.min(self.len());
        if k == 0 {
            return;
        }
        if let Some(z) = self.plan.phases[..k].iter().rev().find_map(|p| p.com_height) {
            self.plan.initial_com_height = z;
        }
        self.plan.phases.drain(..k);
        self.timeline.drop_front(k);
        self.phase_base += k;
    }

    /// How many of the phases before `keep` can be dropped with every later CoM height the
    /// same (module doc of [`super::height`]: the segment of a kept phase starts at the last
    /// waypoint before it): all of them when the first waypoint from `keep` on (if any) has
    /// the height of the last waypoint before `keep`; else up to that last waypoint only.
    pub fn droppable(&self, keep: usize) -> usize {
        let keep = keep.min(self.len());
        let ph = &self.plan.phases;
        let last_before = ph[..keep].iter().rposition(|p| p.com_height.is_some());
        let z_before = last_before.map_or(self.plan.initial_com_height, |k| ph[k].com_height.unwrap_or(0.0));
        match ph[keep..].iter().find_map(|p| p.com_height) {
            Some(z) if z.to_bits() != z_before.to_bits() => last_before.unwrap_or(0),
            _ => keep,
        }
    }

    /// Absolute start time of phase `j`.
    pub fn start(&self, j: usize) -> f64 {
        self.origin + self.timeline.start(j)
    }

    /// Absolute end time of phase `j`.
    pub fn end(&self, j: usize) -> f64 {
        self.origin + self.timeline.end(j)
    }

    /// Move the end of phase `j` to absolute time `t_end` (every later phase shifts).
    pub fn set_end(&mut self, j: usize, t_end: f64) {
        self.timeline.set_end(j, t_end - self.origin);
    }

    /// Number of phases.
    pub fn len(&self) -> usize {
        self.plan.phases.len()
    }

    /// The plan sampled at absolute time `t` (no online height offset).
    pub fn sample(&self, t: f64, hint: &mut usize) -> PlanSample {
        sampler::sample(&self.plan, &self.timeline, t - self.origin, hint)
    }

    /// The plan sampled at absolute time `t` as part of phase `j`.
    pub fn sample_in_phase(&self, j: usize, t: f64) -> PlanSample {
        sampler::sample_in_phase(&self.plan, &self.timeline, j, t - self.origin)
    }

    /// How much higher limb `i`'s contact from phase `from` on may move before a pendulum
    /// of eq. 18 gets shorter than `min_pendulum_height` with a CoM-height offset of
    /// `height_offset` \[m\]; records the move `wanted` (limited to that) as a raise.
    pub fn raise(&mut self, params: &Params, i: usize, from: usize, height_offset: f64, wanted: f64) -> f64 {
        if !(wanted > 0.0) {
            return wanted;
        }
        let room = (headroom(params, &self.plan, &self.timeline, i, from) + height_offset.min(0.0)).max(0.0);
        let d = wanted.min(room);
        self.raised = self.raised.max(d);
        d
    }

    /// Absolute (min, nominal, max) end times of phase `j` for the timing adjustment, with
    /// the generator's `margin` on top of the phase's own min/max (§III-C).
    pub fn phase_limits(&self, j: usize, margin: f64) -> (f64, f64, f64) {
        let p = &self.plan.phases[j];
        let start = self.start(j);
        (
            start + p.min_duration.max(p.duration - margin),
            start + p.duration,
            start + p.max_duration.min(p.duration + margin),
        )
    }

    /// Limbs that land at the end of phase `j` (in contact in j+1, not in j).
    pub fn landing_limbs(&self, j: usize) -> [bool; LIMB_COUNT] {
        let ph = &self.plan.phases;
        let mut out = [false; LIMB_COUNT];
        if j + 1 < ph.len() {
            for (i, o) in out.iter_mut().enumerate() {
                *o = ph[j].contacts[i].is_none() && ph[j + 1].contacts[i].is_some();
            }
        }
        out
    }

    /// Where limb `i` is at rest in phase `j`: its contact, or parked above its last/next contact.
    pub fn rest_position(&self, i: usize, j: usize) -> Vector3<f64> {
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

    /// The contact [`Self::rest_position`] parks limb `i` above in phase `j` (its contact in
    /// `j`, else its last one, else its next one).
    pub fn rest_contact(&self, i: usize, j: usize) -> Option<&super::plan::Contact> {
        let ph = &self.plan.phases;
        if let Some(c) = &ph[j].contacts[i] {
            return Some(c);
        }
        ph[..j]
            .iter()
            .rev()
            .chain(ph[j..].iter())
            .find_map(|p| p.contacts[i].as_ref())
    }

    /// Normal of limb `i`'s contact in phase `current`, or of its next one while it swings
    /// (its last one after the plan's final contact).
    pub fn contact_normal(&self, i: usize, current: usize) -> Vector3<f64> {
        let ph = &self.plan.phases;
        ph[current..]
            .iter()
            .chain(ph[..current].iter().rev())
            .find_map(|p| p.contacts[i].as_ref().map(|c| c.normal))
            .unwrap_or(Vector3::z())
    }
}
