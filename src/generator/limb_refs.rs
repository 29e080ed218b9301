//! The limb references of every cycle (§III-C, §IV-B; the paths themselves are [`super::swing`]):
//! a limb in contact stays at its contact, a landed limb where it landed, a swinging limb
//! follows the swing segment planned when it entered its swing phase (re-planned when the
//! timeline changes), anchored at its previous reference so that position and velocity stay
//! continuous.

use super::contact_timing::{ContactTiming, EPS};
use super::limb::LIMB_COUNT;
use super::params::Params;
use super::schedule::Schedule;
use super::swing::{LimbRef, Swing, SwingTarget};
use nalgebra::Vector3;

/// Shortest transfer time left when a swing is re-planned mid-phase \[s\].
pub const MIN_TRANSFER_TIME: f64 = 0.15;
pub(super) const NO_PHASE: usize = usize::MAX;

/// The swing stage: one segment per limb, the phase it was planned for, and the references.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct LimbRefs {
    pub swing: [Swing; LIMB_COUNT],
    pub swing_phase: [usize; LIMB_COUNT],
    pub refs: [LimbRef; LIMB_COUNT],
}

impl LimbRefs {
    /// Every limb at rest in phase 0 of `schedule` (at its contact or parked), no swing yet.
    pub fn new(schedule: &Schedule) -> Self {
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
        let mut refs = [LimbRef::default(); LIMB_COUNT];
        for (i, r) in refs.iter_mut().enumerate() {
            r.position = schedule.rest_position(i, 0);
        }
        LimbRefs {
            swing: [idle; LIMB_COUNT],
            swing_phase: [NO_PHASE; LIMB_COUNT],
            refs,
        }
    }

    /// The timeline or the plan changed: every swing is planned again at its next update.
    pub fn replan(&mut self) {
        self.swing_phase = [NO_PHASE; LIMB_COUNT];
    }

    /// Reference positions (of the last update).
    pub fn positions(&self) -> [Vector3<f64>; LIMB_COUNT] {
        self.refs.map(|r| r.position)
    }

    /// The references at time `t` in the timing stage's current phase.
    pub fn update(&mut self, t: f64, schedule: &Schedule, timing: &ContactTiming, params: &Params) {
        let j = timing.current;
        let speed = params.landing_speed;
        for i in 0..LIMB_COUNT {
            let r = if let Some(c) = &schedule.plan.phases[j].contacts[i] {
                self.swing_phase[i] = j;
                LimbRef {
                    position: c.position,
                    velocity: Vector3::zeros(),
                }
            } else if let Some(p) = timing.landed_at(i) {
                LimbRef {
                    position: p,
                    velocity: Vector3::zeros(),
                }
            } else {
                if self.swing_phase[i] != j {
                    self.swing[i] = self.plan_swing(i, j, t, schedule, params);
                    self.swing_phase[i] = j;
                }
                self.swing[i].at(t, speed)
            };
            self.refs[i] = r;
        }
    }

    /// A swing segment for limb `i` (not in contact in phase `j`) anchored at its reference
    /// of the previous cycle: toward its next contact (approach along the normal through the
    /// acceptable landing time), or to its parking point.
    fn plan_swing(&self, i: usize, j: usize, t: f64, schedule: &Schedule, params: &Params) -> Swing {
        let plan = &schedule.plan;
        let t0 = t - params.dt;
        let anchor = self.refs[i];
        let start = schedule.start(j);
        let from_contact = j > 0 && plan.phases[j - 1].contacts[i].is_some() && t0 <= start + EPS;
        let lift = if from_contact { plan.step_height } else { 0.0 };
        if let Some(c) = plan.phases.get(j + 1).and_then(|p| p.contacts[i].as_ref()) {
            let (t_a, t_nom, _) = schedule.phase_limits(j, params.timing_margin);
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
        let point = schedule.rest_position(i, j);
        let arrive = schedule.end(j).max(t0 + MIN_TRANSFER_TIME);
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
}
