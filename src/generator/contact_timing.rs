//! Contact sensing and the contact-timing adjustment of §III-C — the home of the paper's
//! timing rules as this generator implements them.
//!
//! * **Detection**: a limb is in contact when its measured normal force (along the normal of
//!   its current contact, or of its next one while it swings) exceeds `contact_threshold`
//!   for `contact_debounce` consecutive cycles. Without sensing the contacts are the plan's.
//! * **Acceptable landing time**: a phase that ends with a landing may end in
//!   [duration − margin, duration + margin] (margin = `timing_margin`, within the phase's own
//!   `min`/`max`). A detection counts as the landing only inside it, and only after the
//!   landing limb was seen unloaded in that phase (the decaying force of a lift-off is not a
//!   landing). With several landing limbs (trot) the phase ends when all have landed.
//! * **Early contact**: the phase ends at once (never before its minimum): every later phase
//!   moves earlier by the same amount, in the same cycle.
//! * **Late contact**: while no contact is detected at the nominal end the phase is extended
//!   by one ΔT per cycle, every later phase moving with it; at the maximum it ends anyway and
//!   the miss is counted.
//! * **First sample**: a landing is taken at the first sample of a debounced contact — the
//!   cycle at which the measured force first exceeded the threshold, with the limb's position
//!   then — once the contact has lasted `contact_debounce` cycles (confirmation). While a
//!   contact that began at or before the phase's end awaits its confirmation the phase is
//!   held, not extended. So a contact that arrives when planned leaves the timeline untouched
//!   (timing shift exactly 0, the window and the CoM/ZMP trajectory identical to a run
//!   without sensing; only the phase change itself waits for the confirmation).
//! * **Landing correction**: a landed contact moves along its normal to where the limb
//!   actually landed — its measured position when the plant provides one
//!   (`StepInput::positions_measured`), else its reference position — at most
//!   [`MAX_LANDING_CORRECTION`], and the CoM height of the next step is corrected by the
//!   ratio-weighted average landing-height error.
//!
//! The stage returns what it changed in the timeline as a value ([`TimelineChange`]): the
//! long-term window shifts itself after a pure extension and re-samples after anything else.

use super::height_offset::HeightOffset;
use super::input::StepInput;
use super::limb::LIMB_COUNT;
use super::params::Params;
use super::schedule::Schedule;
use nalgebra::Vector3;

/// Time tolerance of the phase-end comparisons \[s\].
pub(super) const EPS: f64 = 1e-9;
/// Largest landing correction of a contact along its normal \[m\] (a larger measured landing
/// error is clamped to it).
pub const MAX_LANDING_CORRECTION: f64 = 0.2;

/// What the contact-timing adjustment changed in one cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum TimelineChange {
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

    fn moved(moved: bool) -> TimelineChange {
        if moved {
            TimelineChange::Other
        } else {
            TimelineChange::None
        }
    }
}

/// A phase that ended at its maximum duration without the contact it waited for.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MissedContact {
    /// The phase.
    pub phase: usize,
    /// The limbs that did not land (index = `Limb::index`).
    pub limbs: [bool; LIMB_COUNT],
    /// Its planned end (start + nominal duration) \[s\].
    pub planned_end: f64,
    /// Where it ended: the planned end extended to the maximum \[s\].
    pub end: f64,
}

/// Contact detection and timing-adjustment state of the current phase (§III-C).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct ContactState {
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
    /// Time of the first sample of the current above-threshold run of each limb \[s\].
    first_time: [f64; LIMB_COUNT],
    /// The limb's position at that first sample (measured or reference) \[m\].
    first_pos: [Vector3<f64>; LIMB_COUNT],
    /// Time at which the limb landed in the current phase \[s\].
    landing_time: [f64; LIMB_COUNT],
}

/// The §III-C stage: the phase the generator is in (advanced by the timing adjustment, not by
/// the clock alone), the contact state, and what the adjustment did so far.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct ContactTiming {
    pub current: usize,
    pub contact: ContactState,
    pub missed: u32,
    pub shift: f64,
}

impl ContactTiming {
    /// In phase 0 of `schedule`, its contacts detected.
    pub fn new(schedule: &Schedule) -> Self {
        ContactTiming {
            current: 0,
            contact: ContactState {
                detected: schedule.plan.in_contact(0),
                ..Default::default()
            },
            missed: 0,
            shift: 0.0,
        }
    }

    /// A new plan starts: phase 0, the debounce counters and detections kept.
    pub fn restart(&mut self) {
        self.current = 0;
        self.contact = ContactState {
            count: self.contact.count,
            detected: self.contact.detected,
            first_time: self.contact.first_time,
            first_pos: self.contact.first_pos,
            ..Default::default()
        };
    }

    /// The first `k` phases of the working plan were dropped (phase `k` is now phase 0).
    pub fn reindex(&mut self, k: usize) {
        self.current = self.current.saturating_sub(k);
    }

    /// Debounced contact of limb `i`.
    pub fn detected(&self, i: usize) -> bool {
        self.contact.detected[i]
    }

    /// Limb `i` has landed in the current phase, at this reference position.
    pub fn landed_at(&self, i: usize) -> Option<Vector3<f64>> {
        self.contact.landed[i].then_some(self.contact.landing_pos[i])
    }

    /// Debounced contact detection from the measured normal forces at time `t`; returns them
    /// (along the normal of each limb's current or next contact; zero without sensing). A
    /// negative (pulling) normal force — a toe scraping the side of a block — is "not in
    /// contact". The first sample of every contact records its time and the limb's position
    /// (measured when the input has positions, else `limb_pos`, the references).
    pub fn sense(
        &mut self,
        t: f64,
        input: &StepInput,
        limb_pos: &[Vector3<f64>; LIMB_COUNT],
        schedule: &Schedule,
        params: &Params,
    ) -> [f64; LIMB_COUNT] {
        let mut normal = [0.0; LIMB_COUNT];
        if !input.contact_sensing {
            self.contact.detected = schedule.plan.in_contact(self.current);
            return normal;
        }
        let need = params.contact_debounce.max(1);
        for i in 0..LIMB_COUNT {
            let fnorm = input.wrench[i]
                .force
                .dot(&schedule.contact_normal(i, self.current));
            normal[i] = fnorm;
            let c = &mut self.contact;
            c.count[i] = if fnorm > params.contact_threshold {
                c.count[i].saturating_add(1)
            } else {
                0
            };
            if c.count[i] == 1 {
                c.first_time[i] = t;
                c.first_pos[i] = if input.positions_measured {
                    input.measured_position[i]
                } else {
                    limb_pos[i]
                };
            }
            c.detected[i] = c.count[i] >= need;
        }
        normal
    }

    /// The timing adjustment at time `t`: end, extend or keep the current phase (module doc),
    /// moving the schedule's phase ends and landed contacts and re-targeting the CoM-height
    /// offset. `limb_pos` are the limbs' reference positions (of the previous cycle), where a
    /// limb detected now has landed; `height_offset` is the modification's CoM height offset.
    /// Returns what changed in the timeline, and the last phase that ended at its maximum
    /// without its contact this cycle.
    #[allow(clippy::too_many_arguments)]
    pub fn adjust(
        &mut self,
        t: f64,
        sensing: bool,
        schedule: &mut Schedule,
        height: &mut HeightOffset,
        limb_pos: &[Vector3<f64>; LIMB_COUNT],
        height_offset: f64,
        params: &Params,
    ) -> (TimelineChange, Option<MissedContact>) {
        let dt = params.dt;
        let need = params.contact_debounce.max(1);
        let mut changed = TimelineChange::None;
        let mut miss = None;
        let mut landing_ctx = Landing {
            schedule,
            height,
            t,
            height_offset,
            params,
        };
        while self.current + 1 < landing_ctx.schedule.len() {
            let j = self.current;
            let schedule = &mut *landing_ctx.schedule;
            let end = schedule.end(j);
            let landing = schedule.landing_limbs(j);
            let any = landing.iter().any(|&l| l);
            if !any || !sensing {
                if t >= end - EPS {
                    if any {
                        for i in (0..LIMB_COUNT).filter(|&i| landing[i]) {
                            self.contact.landing_pos[i] = limb_pos[i];
                        }
                        let moved = landing_ctx.finish(&mut self.contact, j, &landing);
                        changed = changed.and(TimelineChange::moved(moved));
                    }
                    self.enter_phase(j + 1);
                    continue;
                }
                break;
            }
            // A contact counts as the landing only inside the acceptable landing time
            // [t_min, t_max] and after the limb was seen unloaded in this phase: the force of
            // the lift-off (or a plant's transient at it) is not a landing. Once debounced it
            // is taken at its first sample (clamped to t_min when it began earlier).
            let (t_min, _, t_max) = schedule.phase_limits(j, params.timing_margin);
            let window = t >= t_min - EPS;
            let mut awaiting = false;
            for i in (0..LIMB_COUNT).filter(|&i| landing[i]) {
                let c = &mut self.contact;
                if c.count[i] == 0 {
                    c.unloaded_seen[i] = true;
                } else if window && c.unloaded_seen[i] && !c.landed[i] {
                    if c.count[i] >= need {
                        c.landed[i] = true;
                        c.landing_pos[i] = c.first_pos[i];
                        c.landing_time[i] = c.first_time[i].max(t_min);
                    } else {
                        awaiting = true;
                    }
                }
            }
            let all = (0..LIMB_COUNT).all(|i| !landing[i] || self.contact.landed[i]);
            if all {
                let new_end = (0..LIMB_COUNT)
                    .filter(|&i| landing[i])
                    .map(|i| self.contact.landing_time[i])
                    .fold(t_min, f64::max);
                if (new_end - end).abs() > EPS {
                    self.shift += new_end - end;
                    schedule.set_end(j, new_end);
                    changed = TimelineChange::Other;
                }
                let moved = landing_ctx.finish(&mut self.contact, j, &landing);
                changed = changed.and(TimelineChange::moved(moved));
                self.enter_phase(j + 1);
                continue;
            }
            if t < end - EPS || awaiting {
                // Not due yet, or a contact that began by now awaits its confirmation.
                break;
            }
            if end + EPS < t_max {
                // No contact yet: extend by one ΔT (never past the maximum).
                let new_end = (t + dt).min(t_max);
                self.shift += new_end - end;
                schedule.set_end(j, new_end);
                changed = changed.and(TimelineChange::Extended {
                    phase: j,
                    old_end: end,
                    new_end,
                });
                break;
            }
            // Maximum reached without contact: report and move on, landing where the limb is.
            self.missed += 1;
            let planned_end = schedule.start(j) + schedule.plan.phases[j].duration;
            miss = Some(MissedContact {
                phase: j,
                limbs: std::array::from_fn(|i| landing[i] && !self.contact.landed[i]),
                planned_end,
                end,
            });
            for i in (0..LIMB_COUNT).filter(|&i| landing[i] && !self.contact.landed[i]) {
                self.contact.landing_pos[i] = limb_pos[i];
            }
            let moved = landing_ctx.finish(&mut self.contact, j, &landing);
            changed = changed.and(TimelineChange::moved(moved));
            self.enter_phase(j + 1);
        }
        (changed, miss)
    }

    fn enter_phase(&mut self, j: usize) {
        self.current = j;
        let c = &mut self.contact;
        c.landed = [false; LIMB_COUNT];
        c.unloaded_seen = [false; LIMB_COUNT];
    }
}

/// What a landing changes: the schedule's contacts and the CoM-height offset.
struct Landing<'a> {
    schedule: &'a mut Schedule,
    height: &'a mut HeightOffset,
    t: f64,
    height_offset: f64,
    params: &'a Params,
}

impl Landing<'_> {
    /// Landings at the end of phase `j`: the contacts of the landed limbs move (along the
    /// normal) to where they landed, and the CoM height of the next step is corrected by the
    /// ratio-weighted average landing height error (§III-C). Returns true if anything moved.
    fn finish(&mut self, contact: &mut ContactState, j: usize, landing: &[bool; LIMB_COUNT]) -> bool {
        let mut moved = false;
        for i in (0..LIMB_COUNT).filter(|&i| landing[i]) {
            let Some(c) = &self.schedule.plan.phases[j + 1].contacts[i] else {
                continue;
            };
            let (position, normal) = (c.position, c.normal);
            let mut err = (contact.landing_pos[i] - position)
                .dot(&normal)
                .clamp(-MAX_LANDING_CORRECTION, MAX_LANDING_CORRECTION);
            // A contact raised so high that a pendulum of eq. 18 gets too short is raised only
            // as far as the plan allows.
            if err * normal.z > 0.0 {
                let up = self
                    .schedule
                    .raise(self.params, i, j + 1, self.height_offset, err * normal.z);
                err = up / normal.z;
            }
            contact.height_error[i] = err * normal.z;
            if err.abs() > 1e-12 {
                let delta = normal * err;
                for p in self.schedule.plan.phases[j + 1..].iter_mut() {
                    match &mut p.contacts[i] {
                        Some(c) => c.position += delta,
                        None => break,
                    }
                }
                moved = true;
            }
        }
        if moved {
            let next = &self.schedule.plan.phases[j + 1];
            let target: f64 = (0..LIMB_COUNT)
                .filter_map(|i| {
                    next.contacts[i]
                        .as_ref()
                        .map(|c| c.ratio.z * contact.height_error[i])
                })
                .sum();
            let t1 = self.schedule.end(j + 1);
            self.height.retarget(self.t, target + self.height_offset, t1);
        }
        moved
    }
}
