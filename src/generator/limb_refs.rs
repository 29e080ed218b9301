//! The limb references of every cycle (§III-C, §IV-B; the paths themselves are [`super::swing`],
//! [`super::idle`] and [`super::orientation`]): a limb in contact stays at its contact, a
//! landed limb where it landed, a swinging limb follows the swing segment planned when it
//! entered its swing phase (re-planned when the timeline changes), anchored at its previous
//! reference so that position and velocity stay continuous; a limb without a pending
//! landing either parks above its last (or next) contact (plan mode, the default) or follows
//! its idle pose relative to the base ([`super::idle`]: command modes, or
//! `FootstepParams::idle_follow_base`). Every limb also gets an orientation reference, and
//! the base yaw is made of the feet's: ψ_b = (ψ_left + ψ_right)/2, the mean of the two feet's
//! (unwrapped) yaws, with ψ̇_b the mean of their rates — constant while both stand, moving
//! with the swing foot's cubic yaw law, so it is continuous with a continuous rate through
//! turns.

use super::contact_timing::{ContactTiming, EPS};
use super::idle::{BaseFrame, IdleSwing};
use super::limb::LIMB_COUNT;
use super::orientation::{continuous_wxyz, Attitude, AttitudeSwing, LimbAttitude};
use super::params::Params;
use super::schedule::Schedule;
use super::swing::{LimbRef, Swing, SwingTarget};
use nalgebra::Vector3;

/// Shortest transfer time left when a swing is re-planned mid-phase \[s\].
pub const MIN_TRANSFER_TIME: f64 = 0.15;
pub(super) const NO_PHASE: usize = usize::MAX;
const FEET: [usize; 2] = [0, 1];
const HANDS: [usize; 2] = [2, 3];

/// The swing stage: one segment per limb, the phase it was planned for, and the references.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct LimbRefs {
    pub swing: [Swing; LIMB_COUNT],
    pub swing_phase: [usize; LIMB_COUNT],
    pub refs: [LimbRef; LIMB_COUNT],
    /// Orientation references.
    pub attitude: [LimbAttitude; LIMB_COUNT],
    /// The orientation change of each limb's current swing (or parking).
    pub attitude_swing: [AttitudeSwing; LIMB_COUNT],
    /// The base-relative path of each idle limb.
    pub idle: [IdleSwing; LIMB_COUNT],
    /// The limb is on its idle path (else on `swing`).
    pub follows_base: [bool; LIMB_COUNT],
    /// The base frame of the last update.
    pub base: BaseFrame,
    /// The orientations output last (`[w, x, y, z]`, kept in one hemisphere).
    pub quaternion: [[f64; 4]; LIMB_COUNT],
}

impl LimbRefs {
    /// Every limb at rest in phase 0 of `schedule` (at its contact, or parked / at its idle
    /// pose about the CoM `com` when `follow`), no swing yet.
    pub fn new(schedule: &Schedule, params: &Params, com: Vector3<f64>, follow: bool) -> Self {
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
        let mut attitude = [LimbAttitude::default(); LIMB_COUNT];
        for (i, (r, a)) in refs.iter_mut().zip(attitude.iter_mut()).enumerate() {
            r.position = schedule.rest_position(i, 0);
            *a = LimbAttitude::at_rest(
                schedule
                    .rest_contact(i, 0)
                    .map_or(Attitude::default(), Attitude::of_contact),
            );
        }
        let base = BaseFrame {
            origin: com,
            yaw: 0.5 * (attitude[0].attitude.yaw + attitude[1].attitude.yaw),
            ..BaseFrame::default()
        };
        let mut follows_base = [false; LIMB_COUNT];
        let mut idle_paths = [IdleSwing::default(); LIMB_COUNT];
        if follow {
            for i in (0..LIMB_COUNT).filter(|&i| schedule.plan.phases[0].contacts[i].is_none()) {
                let pose = Vector3::from(params.footsteps.idle_pose[i]);
                let at = LimbAttitude::at_rest(Attitude::upright(base.yaw));
                idle_paths[i] = IdleSwing::plan(
                    &base.to_world(&LimbRef {
                        position: pose,
                        velocity: Vector3::zeros(),
                    }),
                    &at,
                    &base,
                    0.0,
                    0.0,
                    0.0,
                    pose,
                );
                refs[i] = idle_paths[i].at(0.0, &base).0;
                attitude[i] = at;
                follows_base[i] = true;
            }
        }
        let quaternion = attitude.map(|a| continuous_wxyz(&a.attitude.quaternion(), &[1.0, 0.0, 0.0, 0.0]));
        LimbRefs {
            swing: [idle; LIMB_COUNT],
            swing_phase: [NO_PHASE; LIMB_COUNT],
            refs,
            attitude_swing: attitude.map(|a| AttitudeSwing::hold(a.attitude)),
            attitude,
            idle: idle_paths,
            follows_base,
            base,
            quaternion,
        }
    }

    /// The timeline or the plan changed: every swing is planned again at its next update.
    pub fn replan(&mut self) {
        self.swing_phase = [NO_PHASE; LIMB_COUNT];
    }

    /// The limbs of `mask` plan their swing again at their next update.
    pub fn replan_limbs(&mut self, mask: &[bool; LIMB_COUNT]) {
        for (p, &m) in self.swing_phase.iter_mut().zip(mask) {
            if m {
                *p = NO_PHASE;
            }
        }
    }

    /// The first `k` phases of the working plan were dropped (phase `k` is now phase 0).
    pub fn reindex(&mut self, k: usize) {
        for p in self.swing_phase.iter_mut() {
            *p = if *p == NO_PHASE || *p < k {
                NO_PHASE
            } else {
                *p - k
            };
        }
    }

    /// Reference positions (of the last update).
    pub fn positions(&self) -> [Vector3<f64>; LIMB_COUNT] {
        self.refs.map(|r| r.position)
    }

    /// The base yaw ψ_b and its rate (of the last update; module doc).
    pub fn base_yaw(&self) -> (f64, f64) {
        (self.base.yaw, self.base.yaw_rate)
    }

    /// The references at time `t` in the timing stage's current phase; `com` is the CoM
    /// position and velocity now (the base frame's origin), `follow`: idle limbs follow
    /// their idle pose.
    pub fn update(
        &mut self,
        t: f64,
        schedule: &Schedule,
        timing: &ContactTiming,
        params: &Params,
        com: (Vector3<f64>, Vector3<f64>),
        follow: bool,
    ) {
        let prev = self.base;
        // The feet first (an idle foot follows the last base yaw), then the base yaw from
        // them, then the hands.
        let mut base = BaseFrame {
            origin: com.0,
            velocity: com.1,
            ..prev
        };
        for i in FEET {
            self.update_limb(i, t, schedule, timing, params, follow, &prev, &base);
        }
        let (l, r) = (&self.attitude[0], &self.attitude[1]);
        base.yaw = 0.5 * (l.attitude.yaw + r.attitude.yaw);
        base.yaw_rate = 0.5 * (l.yaw_rate + r.yaw_rate);
        for i in HANDS {
            self.update_limb(i, t, schedule, timing, params, follow, &prev, &base);
        }
        self.base = base;
        for i in 0..LIMB_COUNT {
            self.quaternion[i] =
                continuous_wxyz(&self.attitude[i].attitude.quaternion(), &self.quaternion[i]);
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn update_limb(
        &mut self,
        i: usize,
        t: f64,
        schedule: &Schedule,
        timing: &ContactTiming,
        params: &Params,
        follow: bool,
        prev: &BaseFrame,
        base: &BaseFrame,
    ) {
        let j = timing.current;
        let speed = params.landing_speed;
        let (r, a) = if let Some(c) = &schedule.plan.phases[j].contacts[i] {
            self.swing_phase[i] = j;
            self.follows_base[i] = false;
            let r = LimbRef {
                position: c.position,
                velocity: Vector3::zeros(),
            };
            (r, LimbAttitude::at_rest(Attitude::of_contact(c)))
        } else if let Some(p) = timing.landed_at(i) {
            let landing = schedule
                .plan
                .phases
                .get(j + 1)
                .and_then(|ph| ph.contacts[i].as_ref());
            let a = landing.map_or(self.attitude[i].attitude, Attitude::of_contact);
            let r = LimbRef {
                position: p,
                velocity: Vector3::zeros(),
            };
            (r, LimbAttitude::at_rest(a))
        } else {
            if self.swing_phase[i] != j {
                self.plan_swing(i, j, t, schedule, params, follow, prev);
                self.swing_phase[i] = j;
            }
            if self.follows_base[i] {
                self.idle[i].at(t, base)
            } else {
                (self.swing[i].at(t, speed), self.attitude_swing[i].at(t))
            }
        };
        self.refs[i] = r;
        self.attitude[i] = a;
    }

    /// A swing segment for limb `i` (not in contact in phase `j`) anchored at its reference
    /// of the previous cycle: toward its next contact (approach along the normal through the
    /// acceptable landing time), or to its parking point, or (`follow`) on its idle path in
    /// the base frame `base` of the previous cycle; with the matching orientation change.
    #[allow(clippy::too_many_arguments)]
    fn plan_swing(
        &mut self,
        i: usize,
        j: usize,
        t: f64,
        schedule: &Schedule,
        params: &Params,
        follow: bool,
        base: &BaseFrame,
    ) {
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
            self.swing[i] = Swing { anchor, t0, target };
            self.attitude_swing[i] =
                AttitudeSwing::between(&self.attitude[i], t0, Attitude::of_contact(c), arrive);
            self.follows_base[i] = false;
            return;
        }
        let arrive = schedule.end(j).max(t0 + MIN_TRANSFER_TIME);
        if follow {
            let pose = Vector3::from(params.footsteps.idle_pose[i]);
            self.idle[i] = IdleSwing::plan(&anchor, &self.attitude[i], base, t0, arrive, lift, pose);
            self.follows_base[i] = true;
            return;
        }
        let point = schedule.rest_position(i, j);
        self.swing[i] = Swing {
            anchor,
            t0,
            target: SwingTarget {
                point,
                normal: Vector3::z(),
                landing: None,
                arrive,
                lift,
            },
        };
        let rest = schedule
            .rest_contact(i, j)
            .map_or(self.attitude[i].attitude, Attitude::of_contact);
        self.attitude_swing[i] = AttitudeSwing::between(&self.attitude[i], t0, rest, arrive);
        self.follows_base[i] = false;
    }
}
