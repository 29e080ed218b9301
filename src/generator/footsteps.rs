//! The footstep generator of the velocity commands (issue 12): walking where the user wants
//! by appending phases to the working plan on a receding horizon — the paper's claim that
//! any locomotion parameter may change at any cycle, exercised by a velocity command.
//!
//! # Steps
//!
//! A step is a *swing phase* (biped: single support on one foot while the other swings;
//! trot: two-limb support on a diagonal pair, foot 0.6 / hand 0.4, while the other pair
//! swings) and a *support phase* (double support 0.5 / 0.5; four-limb support, feet 0.3 /
//! hands 0.2), of the nominal durations of [`FootstepParams`]. The ratios follow the plan's
//! rules (§IV-A: the phases are plan phases; [`super::ratio`] interpolates them). Step k
//! lands at the time t_k its swing phase is due to end; its base pose is the commanded base
//! pose B(t_k) ([`CommandPath`]: the command integrated from the cycle it arrived), moved
//! from the previous step's base by at most the step limits (`max_forward`, `max_backward`,
//! `max_sideways`, `max_turn`, in the previous base's frame), so a commanded path that
//! runs ahead is caught up step by step. The landing foot goes to the base ± half the step
//! width, with the base's yaw (footsteps turn about the base), at the height of the
//! standing foot (a landed foot's actual position and height, §III-C, feed the next step);
//! seen from the standing foot it stays at least `min_separation` to its own side and the
//! soles never overlap (pushed further out 1 cm at a time), so the inner foot of a turn
//! never crosses the outer one. Trot hands land at the plan's hand placement relative to
//! the base ([`Template`]).
//!
//! # Switching (the next step boundary that can still be changed)
//!
//! A boundary is the end of a phase j (the current one or later) in which both feet stand
//! and after which nothing lands (or the plan ends), that ends after now; if phase j has
//! begun, the first new phase must leave the force distribution ratios of phase j unchanged
//! (same boundary ratio, eq. 12-13 rules), so nothing up to now changes. Phases after j are
//! replaced. Walking (mode 1) starts from the support of phase j (after a standing phase
//! at the end of the plan: one more support phase, the weight still shared, then the steps);
//! a change of the command re-plans from the next boundary; stopping (mode 2, or mode 0
//! after walking) finishes the steps up to the boundary and walks the feet to the stop pose —
//! B frozen at the stop command when walking, else the base of the standing support — then
//! closes them (both at the stop pose ± half the step width) and stands in a final support of
//! twice the nominal support duration. A gait change adds the transition (hands lift off
//! in a double support; or hands swing during a double support and land in a four-limb
//! support). A plan waypoint beyond the boundary that the plan was ramping to becomes a
//! waypoint of the first new phase ending at or after the plan's own time for it (or of the
//! last phase generated then); any CoM-height difference at now is blended out
//! ([`HeightOffset`], as a replan does). Every other generated phase keeps the CoM height.
//!
//! # Storage and the window
//!
//! Phases live in the working plan's reserved storage ([`Schedule`]): while walking, the
//! plan is extended one phase at a time whenever its last phase starts less than one step
//! after the window's front node; that phase and everything it influences (its ratio
//! curve) lie beyond the window, so the window stays exact without re-sampling (its
//! invariant, [`super::window`]). Re-planning from a boundary re-samples the window from
//! the first node it changes ([`Steps::resample_from`]). Phases of the past are dropped when
//! the reserve runs short ([`make_room`]).

use super::command::{Command, CommandMode, CommandPath, Pose2};
use super::contact_timing::{ContactTiming, TimelineChange, EPS};
use super::height::height_at;
use super::height_offset::{HeightOffset, HEIGHT_BLEND_TIME};
use super::limb::Limb;
use super::limb::LIMB_COUNT;
use super::limb_refs::LimbRefs;
use super::params::{FootstepParams, Gait, Params};
use super::plan::{default_vertices, is_subset, Contact, Phase, Plan, MAX_VERTICES};
use super::ratio::{self, Ratios};
use super::schedule::Schedule;
use super::window::Window;
use nalgebra::{Vector2, Vector3};

/// Most steps a stop takes to close the feet.
pub const MAX_STOP_STEPS: usize = 8;
/// The final support of a stop lasts this many nominal support durations.
const FINAL_SUPPORT: f64 = 2.0;
/// Force distribution ratios of generated phases (§IV-B): single support, double support,
/// trot two-limb support (foot, hand), four-limb support (foot, hand).
const SINGLE: f64 = 1.0;
const DOUBLE: f64 = 0.5;
const TWO_LIMB: [f64; 2] = [0.6, 0.4];
const FOUR_LIMB: [f64; 2] = [0.3, 0.2];
/// Hand placement relative to the base when the plan has no four-limb support \[m\].
const DEFAULT_HAND: [f64; 3] = [0.45, 0.25, 0.0];

/// What the generated future consists of.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub(super) enum Active {
    /// The plan (nothing generated).
    #[default]
    Plan,
    /// Steps from the velocity command, appended on the receding horizon.
    Walk,
    /// A stop sequence ending in a standing support.
    Stop,
}

/// A generated limb pose.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct Pose {
    position: Vector3<f64>,
    yaw: f64,
    normal: Vector3<f64>,
}

impl Pose {
    fn of(c: &Contact) -> Pose {
        Pose {
            position: c.position,
            yaw: c.yaw,
            normal: c.normal,
        }
    }

    fn planar(&self) -> Pose2 {
        Pose2 {
            x: self.position.x,
            y: self.position.y,
            yaw: self.yaw,
        }
    }
}

/// What the generated contacts take from the plan: every limb's contact polygon (of its
/// last contact in the plan, else the built-in one) and the hands' placement relative to
/// the base for the trot (from the plan's first four-limb support: relative to the feet's
/// midpoint and mean yaw, the height above the feet's mean height; else 0.45 m ahead,
/// ±0.25 m, on the feet's level, upright).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct Template {
    polygon: [[Vector2<f64>; MAX_VERTICES]; LIMB_COUNT],
    n_vertices: [usize; LIMB_COUNT],
    /// Per hand (left, right): x, y in the base frame, z above the feet's mean height \[m\].
    hand_offset: [[f64; 3]; 2],
    /// Per hand: yaw relative to the base \[rad\].
    hand_yaw: [f64; 2],
    /// Per hand: the surface normal in the base frame.
    hand_normal: [Vector3<f64>; 2],
}

impl Template {
    pub fn of(plan: &Plan) -> Template {
        let mut t = Template {
            polygon: [[Vector2::zeros(); MAX_VERTICES]; LIMB_COUNT],
            n_vertices: [0; LIMB_COUNT],
            hand_offset: [DEFAULT_HAND, [DEFAULT_HAND[0], -DEFAULT_HAND[1], DEFAULT_HAND[2]]],
            hand_yaw: [0.0; 2],
            hand_normal: [Vector3::z(); 2],
        };
        for l in Limb::ALL {
            let i = l.index();
            match plan.phases.iter().rev().find_map(|p| p.contacts[i].as_ref()) {
                Some(c) => {
                    t.polygon[i] = c.vertices;
                    t.n_vertices[i] = c.n_vertices;
                }
                None => {
                    let v = default_vertices(l);
                    for (k, p) in v.iter().enumerate() {
                        t.polygon[i][k] = Vector2::new(p[0], p[1]);
                    }
                    t.n_vertices[i] = v.len();
                }
            }
        }
        if let Some(p) = plan
            .phases
            .iter()
            .find(|p| p.contacts.iter().all(Option::is_some))
        {
            let (Some(l), Some(r)) = (&p.contacts[0], &p.contacts[1]) else {
                return t;
            };
            let mid = (l.position + r.position) * 0.5;
            let base = Pose2 {
                x: mid.x,
                y: mid.y,
                yaw: 0.5 * (l.yaw + r.yaw),
            };
            for h in 0..2 {
                if let Some(c) = &p.contacts[2 + h] {
                    let d = base.to(&Pose2 {
                        x: c.position.x,
                        y: c.position.y,
                        yaw: c.yaw,
                    });
                    t.hand_offset[h] = [d[0], d[1], c.position.z - mid.z];
                    t.hand_yaw[h] = d[2];
                    t.hand_normal[h] = super::orientation::rotate_z(-base.yaw, &c.normal);
                }
            }
        }
        t
    }

    fn contact(&self, limb: usize, pose: &Pose, ratio: Vector3<f64>) -> Option<Contact> {
        let n = self.n_vertices[limb].min(MAX_VERTICES);
        Contact::with_yaw(
            pose.position,
            pose.normal,
            pose.yaw,
            &self.polygon[limb][..n],
            ratio,
        )
    }
}

/// The stage of a generated sequence: what its next phase is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
enum Stage {
    /// One more support phase like the boundary's (after the plan's last phase).
    StartSupport,
    /// Decide the transition from the boundary's support to the gait.
    Start,
    /// The hands land: a four-limb support.
    HandsLand,
    /// A swing phase.
    Swing,
    /// A support phase.
    Support,
    /// The final support of a stop.
    Final,
    /// Nothing more.
    Done,
}

/// The end of a generated sequence: where the next phase starts from.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct Cursor {
    /// Base pose of the last step.
    base: Pose2,
    /// The feet's contacts at the end of the sequence.
    feet: [Pose; 2],
    /// The hands' contacts (trot), if any.
    hands: [Option<Pose>; 2],
    /// The foot that swings next (0 left, 1 right).
    swing: usize,
    stage: Stage,
    gait: Gait,
    /// Absolute start time of the next phase \[s\].
    time: f64,
    /// Steps made (a stop's guard).
    steps: usize,
    /// A stop's target base pose.
    target: Option<Pose2>,
    /// Target ratios of the boundary's support (repeated by [`Stage::StartSupport`]).
    start_ratio: Ratios,
}

impl Default for Cursor {
    fn default() -> Self {
        Cursor {
            base: Pose2::default(),
            feet: [Pose::default(); 2],
            hands: [None; 2],
            swing: 1,
            stage: Stage::Done,
            gait: Gait::Biped,
            time: 0.0,
            steps: 0,
            target: None,
            start_ratio: [Vector3::zeros(); LIMB_COUNT],
        }
    }
}

/// What the generation reads.
struct Ctx<'a> {
    p: &'a FootstepParams,
    margin: f64,
    template: &'a Template,
    path: &'a CommandPath,
}

const fn side(k: usize) -> f64 {
    if k == 0 {
        1.0
    } else {
        -1.0
    }
}

impl Cursor {
    fn durations(&self, p: &FootstepParams) -> (f64, f64) {
        match self.gait {
            Gait::Biped => (p.single_support, p.double_support),
            Gait::Trot => (p.trot_two_limb, p.trot_four_limb),
        }
    }

    /// The foot `k`'s nominal place about `base`.
    fn foot_place(base: &Pose2, k: usize, p: &FootstepParams, z: f64) -> Pose {
        let [x, y] = base.point(0.0, side(k) * 0.5 * p.step_width);
        Pose {
            position: Vector3::new(x, y, z),
            yaw: base.yaw,
            normal: Vector3::z(),
        }
    }

    /// The hand `h`'s place about `base` (trot), at the feet's mean height plus its offset.
    fn hand_place(&self, base: &Pose2, h: usize, cx: &Ctx) -> Pose {
        let o = cx.template.hand_offset[h];
        let [x, y] = base.point(o[0], o[1]);
        let z = 0.5 * (self.feet[0].position.z + self.feet[1].position.z) + o[2];
        Pose {
            position: Vector3::new(x, y, z),
            yaw: base.yaw + cx.template.hand_yaw[h],
            normal: super::orientation::rotate_z(base.yaw, &cx.template.hand_normal[h]),
        }
    }

    /// Where foot `k` lands about `base`: its nominal place, kept at least `min_separation`
    /// to its side of the standing foot (in that foot's frame) and with disjoint soles.
    fn landing(&self, base: &Pose2, k: usize, cx: &Ctx) -> Pose {
        let stance = &self.feet[1 - k];
        let mut pose = Cursor::foot_place(base, k, cx.p, stance.position.z);
        let s = side(k);
        let frame = stance.planar();
        let mut rel = frame.to(&pose.planar());
        let Some(standing) = cx.template.contact(1 - k, stance, Vector3::zeros()) else {
            return pose;
        };
        let mut moved = false;
        if s * rel[1] < cx.p.min_separation {
            rel[1] = s * cx.p.min_separation;
            moved = true;
        }
        for _ in 0..100 {
            if moved {
                let [x, y] = frame.point(rel[0], rel[1]);
                pose.position.x = x;
                pose.position.y = y;
            }
            match cx.template.contact(k, &pose, Vector3::zeros()) {
                Some(c) if c.overlaps(&standing) => {
                    rel[1] += s * 0.01;
                    moved = true;
                }
                _ => break,
            }
        }
        pose
    }

    /// The stop's feet (and trot hands) are at their places about its target.
    fn closed(&self, cx: &Ctx) -> bool {
        let Some(target) = self.target else {
            return false;
        };
        let near = |a: &Pose, b: &Pose| {
            (a.position.xy() - b.position.xy()).norm() < 1e-9 && (a.yaw - b.yaw).abs() < 1e-9
        };
        let feet = (0..2).all(|k| near(&self.feet[k], &Cursor::foot_place(&target, k, cx.p, 0.0)));
        let hands = self.gait == Gait::Biped
            || (0..2).all(|h| self.hands[h].is_some_and(|p| near(&p, &self.hand_place(&target, h, cx))));
        feet && hands
    }

    /// A phase of `duration` with the given limbs in contact (pose, ratio); min/max are the
    /// duration ∓ the timing margin (at least half the duration).
    fn phase(&self, cx: &Ctx, duration: f64, limbs: [Option<(Pose, f64)>; LIMB_COUNT]) -> Option<Phase> {
        self.phase_with(
            cx,
            duration,
            limbs.map(|l| l.map(|(p, r)| (p, Vector3::repeat(r)))),
        )
    }

    /// [`Self::phase`] with per-axis ratios.
    fn phase_with(
        &self,
        cx: &Ctx,
        duration: f64,
        limbs: [Option<(Pose, Vector3<f64>)>; LIMB_COUNT],
    ) -> Option<Phase> {
        let mut contacts: [Option<Contact>; LIMB_COUNT] = Default::default();
        for (i, l) in limbs.iter().enumerate() {
            if let Some((pose, ratio)) = l {
                contacts[i] = Some(cx.template.contact(i, pose, *ratio)?);
            }
        }
        Some(Phase {
            duration,
            min_duration: (duration - cx.margin).max(0.5 * duration),
            max_duration: duration + cx.margin,
            contacts,
            com_height: None,
            line: 0,
        })
    }

    /// The support phase of the feet and the hands in contact.
    fn support(&self, cx: &Ctx, duration: f64) -> Option<Phase> {
        let hands = self.hands.iter().all(Option::is_some);
        let (f, h) = if hands {
            (FOUR_LIMB[0], FOUR_LIMB[1])
        } else {
            (DOUBLE, 0.0)
        };
        let mut limbs = [None; LIMB_COUNT];
        limbs[0] = Some((self.feet[0], f));
        limbs[1] = Some((self.feet[1], f));
        if hands {
            limbs[2] = self.hands[0].map(|p| (p, h));
            limbs[3] = self.hands[1].map(|p| (p, h));
        }
        self.phase(cx, duration, limbs)
    }

    /// The next phase of the sequence (module doc), or `None` at its end.
    fn next(&mut self, cx: &Ctx) -> Option<Phase> {
        let p = cx.p;
        let (t_swing, t_support) = self.durations(p);
        loop {
            match self.stage {
                Stage::StartSupport => {
                    self.stage = Stage::Start;
                    let mut limbs = [None; LIMB_COUNT];
                    for k in 0..2 {
                        limbs[k] = Some((self.feet[k], self.start_ratio[k]));
                        limbs[2 + k] = self.hands[k].map(|h| (h, self.start_ratio[2 + k]));
                    }
                    let d = p.double_support.max(t_support);
                    let ph = self.phase_with(cx, d, limbs)?;
                    self.time += d;
                    return Some(ph);
                }
                Stage::Start => {
                    let all_hands = self.hands.iter().all(Option::is_some);
                    let any_hand = self.hands.iter().any(Option::is_some);
                    let after = if self.closed(cx) {
                        Stage::Final
                    } else {
                        Stage::Swing
                    };
                    match self.gait {
                        Gait::Biped if any_hand => {
                            // The hands lift off: double support on the feet.
                            self.hands = [None; 2];
                            self.stage = after;
                            let ph = self.support(cx, p.double_support)?;
                            self.time += p.double_support;
                            return Some(ph);
                        }
                        Gait::Trot if !all_hands => {
                            // The hands swing while the feet share the load, then land.
                            self.hands = [None; 2];
                            self.stage = Stage::HandsLand;
                            let ph = self.support(cx, p.trot_two_limb)?;
                            self.time += p.trot_two_limb;
                            return Some(ph);
                        }
                        _ => self.stage = after,
                    }
                }
                Stage::HandsLand => {
                    self.hands = [
                        Some(self.hand_place(&self.base, 0, cx)),
                        Some(self.hand_place(&self.base, 1, cx)),
                    ];
                    self.stage = if self.closed(cx) {
                        Stage::Final
                    } else {
                        Stage::Swing
                    };
                    let ph = self.support(cx, p.trot_four_limb)?;
                    self.time += p.trot_four_limb;
                    return Some(ph);
                }
                Stage::Swing => {
                    let k = self.swing;
                    let want = self.target.unwrap_or_else(|| cx.path.at(self.time + t_swing));
                    let d = self.base.to(&want);
                    let d = [
                        d[0].clamp(-p.max_backward, p.max_forward),
                        d[1].clamp(-p.max_sideways, p.max_sideways),
                        d[2].clamp(-p.max_turn, p.max_turn),
                    ];
                    // Unclamped, the step lands exactly on the commanded (or stop) pose.
                    let base = if d == self.base.to(&want) {
                        want
                    } else {
                        self.base.moved(d)
                    };
                    let foot = self.landing(&base, k, cx);
                    let mut limbs = [None; LIMB_COUNT];
                    let trot = self.gait == Gait::Trot;
                    limbs[1 - k] = Some((self.feet[1 - k], if trot { TWO_LIMB[0] } else { SINGLE }));
                    if trot {
                        // Diagonal pairs: the stance foot's opposite hand stands with it.
                        limbs[2 + k] = self.hands[k].map(|h| (h, TWO_LIMB[1]));
                    }
                    let ph = self.phase(cx, t_swing, limbs)?;
                    self.feet[k] = foot;
                    if trot {
                        self.hands[1 - k] = Some(self.hand_place(&base, 1 - k, cx));
                    }
                    self.base = base;
                    self.stage = Stage::Support;
                    self.steps += 1;
                    self.time += t_swing;
                    return Some(ph);
                }
                Stage::Support => {
                    let ph = self.support(cx, t_support)?;
                    self.swing = 1 - self.swing;
                    self.stage = match self.target {
                        Some(_) if self.closed(cx) || self.steps >= MAX_STOP_STEPS => Stage::Final,
                        _ => Stage::Swing,
                    };
                    self.time += t_support;
                    return Some(ph);
                }
                Stage::Final => {
                    self.stage = Stage::Done;
                    let d = FINAL_SUPPORT * t_support;
                    let ph = self.support(cx, d)?;
                    self.time += d;
                    return Some(ph);
                }
                Stage::Done => return None,
            }
        }
    }
}

/// The phase where limb `i`'s contact of phase `j` began.
fn contact_since(plan: &Plan, j: usize, i: usize) -> usize {
    let mut k = j;
    while k > 0 && plan.phases[k - 1].contacts[i].is_some() {
        k -= 1;
    }
    k
}

/// The base pose of the support in phase `j`: that of the foot that landed last (its place
/// minus half the step width to its side, with its yaw), or of the midpoint and mean yaw
/// when both have stood since the same phase; `None` without a foot in contact.
fn support_base(plan: &Plan, j: usize, width: f64) -> Option<Pose2> {
    let ph = &plan.phases[j];
    let from_foot = |k: usize, c: &Contact| Pose::of(c).planar().moved([0.0, -side(k) * 0.5 * width, 0.0]);
    match (&ph.contacts[0], &ph.contacts[1]) {
        (Some(l), Some(r)) => {
            let (sl, sr) = (contact_since(plan, j, 0), contact_since(plan, j, 1));
            Some(if sl > sr {
                from_foot(0, l)
            } else if sr > sl {
                from_foot(1, r)
            } else {
                let m = (l.position + r.position) * 0.5;
                Pose2 {
                    x: m.x,
                    y: m.y,
                    yaw: 0.5 * (l.yaw + r.yaw),
                }
            })
        }
        (Some(l), None) => Some(from_foot(0, l)),
        (None, Some(r)) => Some(from_foot(1, r)),
        (None, None) => None,
    }
}

/// Target ratios of a phase (eq. 12; zero for limbs not in contact).
fn targets(p: &Phase) -> Ratios {
    std::array::from_fn(|i| p.contacts[i].as_ref().map_or(Vector3::zeros(), |c| c.ratio))
}

/// The boundary ratio between two consecutive phases ([`ratio::boundary_ratios`]' rule).
fn boundary_between(prev: &Phase, next: &Phase) -> Ratios {
    let a: [bool; LIMB_COUNT] = std::array::from_fn(|i| prev.contacts[i].is_some());
    let b: [bool; LIMB_COUNT] = std::array::from_fn(|i| next.contacts[i].is_some());
    if is_subset(&a, &b) {
        targets(prev)
    } else {
        targets(next)
    }
}

/// Phases the receding horizon may need at once: a re-planned horizon (the window plus
/// three steps and 2 s of lead, at the shortest step the timing margin allows) and a stop.
pub fn horizon_phases(params: &Params) -> usize {
    let p = &params.footsteps;
    let m = params.timing_margin;
    let short = |d: f64| (d - m).max(0.5 * d);
    let t_min = (short(p.single_support) + short(p.double_support))
        .min(short(p.trot_two_limb) + short(p.trot_four_limb));
    let t_max = p.step_duration(Gait::Biped).max(p.step_duration(Gait::Trot));
    // `as` saturates (NaN → 0); saturating sums: a decoded FMU state's parameters are
    // sized here before they are validated.
    let steps = ((params.preview_time() + 3.0 * t_max + 2.0) / t_min).ceil() as usize;
    steps.saturating_mul(2).saturating_add(2 * MAX_STOP_STEPS + 8)
}

/// What the footstep stage did this cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Steps {
    /// Phases from this time on changed \[s\]: re-sample the window from there.
    pub resample_from: Option<f64>,
    /// Limbs whose swing must be planned again (their next contact may have changed).
    pub replan: [bool; LIMB_COUNT],
    /// The velocity command was outside its limits and was clamped.
    pub clamped: bool,
    /// A switch took effect: the new mode and the boundary time \[s\].
    pub switched: Option<(CommandMode, f64)>,
}

/// The footstep stage: what the future is, the commanded path, the end of the generated
/// sequence and what the steps take from the plan.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct Footsteps {
    pub active: Active,
    /// A switch (or re-plan) waiting for its boundary.
    pub pending: Option<Active>,
    pub path: CommandPath,
    /// The clamped command of `path`.
    pub twist: [f64; 3],
    /// The stop's base pose (frozen B when stopping a walk).
    pub stop_target: Option<Pose2>,
    pub cursor: Cursor,
    pub template: Template,
}

impl Footsteps {
    /// Following `plan`.
    pub fn new(plan: &Plan) -> Footsteps {
        Footsteps {
            active: Active::Plan,
            pending: None,
            path: CommandPath::default(),
            twist: [0.0; 3],
            stop_target: None,
            cursor: Cursor::default(),
            template: Template::of(plan),
        }
    }

    /// What the future will be once the pending switch is done.
    fn goal(&self) -> Active {
        self.pending.unwrap_or(self.active)
    }

    /// Idle limbs follow the base (always in the command modes).
    pub fn follow_base(&self, params: &Params) -> bool {
        params.footsteps.idle_follow_base || self.goal() != Active::Plan || self.active != Active::Plan
    }

    /// The footstep parameters changed: re-plan the generated steps at the next boundary.
    pub fn params_changed(&mut self) {
        if self.goal() != Active::Plan {
            self.pending = Some(self.goal());
        }
    }

    /// One cycle at time `t` (module doc): register the command, switch or re-plan at the
    /// next boundary when one is due, keep the horizon one step beyond the window's front
    /// node at `front` \[s\]. `change` is what the timing adjustment did this cycle.
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        t: f64,
        cmd: &Command,
        change: TimelineChange,
        schedule: &mut Schedule,
        height: &mut HeightOffset,
        current: usize,
        params: &Params,
        front: f64,
    ) -> Steps {
        let fp = &params.footsteps;
        let mut out = Steps::default();
        let gait = match cmd.mode {
            CommandMode::Walk => fp.gait,
            _ => self.cursor.gait,
        };
        let (twist, clamped) = cmd.clamped(fp, gait);
        let width = fp.step_width;
        match cmd.mode {
            CommandMode::Walk => {
                out.clamped = clamped;
                if self.goal() != Active::Walk {
                    let origin = support_base(&schedule.plan, current, width).unwrap_or(self.path.at(t));
                    self.path = CommandPath { origin, t0: t, twist };
                    self.twist = twist;
                    self.pending = Some(Active::Walk);
                } else if twist != self.twist {
                    self.path = self.path.rebased(t, twist);
                    self.twist = twist;
                    self.pending = Some(Active::Walk);
                }
            }
            CommandMode::Stop | CommandMode::Plan => {
                let goal = self.goal();
                if goal == Active::Walk || (cmd.mode == CommandMode::Stop && goal == Active::Plan) {
                    self.stop_target = (goal == Active::Walk).then(|| self.path.at(t));
                    self.pending = Some(Active::Stop);
                }
            }
        }
        // A landing moved contacts or ended a phase early: the generated steps follow the
        // landed feet (and the shifted landing times).
        if change == TimelineChange::Other && self.pending.is_none() && self.active != Active::Plan {
            self.pending = Some(self.active);
        }
        if let Some(goal) = self.pending {
            let was = self.active;
            if let Some(b) = self.boundary(schedule, current, t, goal, params) {
                if goal == Active::Stop {
                    self.stop_target = b.2.target;
                }
                out.resample_from = Some(self.regenerate(b, goal, schedule, height, t, params, front));
                self.active = goal;
                self.pending = None;
                let j = b.0;
                for i in 0..LIMB_COUNT {
                    let ph = &schedule.plan.phases;
                    let free = ph[current].contacts[i].is_none();
                    let next_changed =
                        j == current || ph.get(current + 1).is_none_or(|p| p.contacts[i].is_none());
                    out.replan[i] = free && next_changed;
                }
                if was != goal {
                    let mode = match goal {
                        Active::Plan => CommandMode::Plan,
                        Active::Walk => CommandMode::Walk,
                        Active::Stop => CommandMode::Stop,
                    };
                    out.switched = Some((mode, b.1));
                }
            }
        }
        if self.active == Active::Walk && self.pending.is_none() {
            self.extend(schedule, params, front);
        }
        out
    }

    /// The next boundary (module doc) at or after phase `current` for the switch to `goal`:
    /// the phase j, the boundary time and the sequence starting there.
    fn boundary(
        &self,
        schedule: &Schedule,
        current: usize,
        t: f64,
        goal: Active,
        params: &Params,
    ) -> Option<(usize, f64, Cursor)> {
        let plan = &schedule.plan;
        let n = plan.phases.len();
        let fp = &params.footsteps;
        for j in current..n {
            let ph = &plan.phases[j];
            if ph.contacts[0].is_none() || ph.contacts[1].is_none() {
                continue;
            }
            let last = j + 1 == n;
            if !last && !is_subset(&plan.in_contact(j + 1), &plan.in_contact(j)) {
                continue;
            }
            let end = schedule.end(j);
            let t_b = if end > t + EPS {
                end
            } else if last {
                t + params.dt
            } else {
                continue;
            };
            let mut cursor = Cursor {
                feet: [
                    Pose::of(ph.contacts[0].as_ref()?),
                    Pose::of(ph.contacts[1].as_ref()?),
                ],
                hands: [
                    ph.contacts[2].as_ref().map(Pose::of),
                    ph.contacts[3].as_ref().map(Pose::of),
                ],
                base: support_base(plan, j, fp.step_width)?,
                stage: if last { Stage::StartSupport } else { Stage::Start },
                time: t_b,
                start_ratio: targets(ph),
                ..Cursor::default()
            };
            let both_hands = cursor.hands.iter().all(Option::is_some);
            cursor.gait = match goal {
                Active::Walk => fp.gait,
                _ => {
                    if both_hands {
                        Gait::Trot
                    } else {
                        Gait::Biped
                    }
                }
            };
            if goal == Active::Stop {
                cursor.target = Some(self.stop_target.unwrap_or(cursor.base));
            }
            // The foot to swing first: the one the plan lifts next, else toward the command.
            let lifted: Vec2Mask =
                std::array::from_fn(|k| plan.phases.get(j + 1).is_some_and(|p| p.contacts[k].is_none()));
            cursor.swing = match lifted {
                [true, false] => 0,
                [false, true] => 1,
                _ => self.first_swing(&cursor, params),
            };
            let cx = self.ctx(params);
            if goal == Active::Stop && last && cursor.closed(&cx) {
                // Standing closed already: nothing to generate.
                cursor.stage = Stage::Done;
            }
            if schedule.start(j) <= t + EPS {
                // Phase j has begun: its ratios must not change.
                let mut peek = cursor;
                let b_new = match peek.next(&cx) {
                    Some(first) => boundary_between(ph, &first),
                    None => targets(ph),
                };
                let b_old = ratio::boundary_ratios(plan, j + 1);
                if b_new != b_old {
                    continue;
                }
            }
            return Some((j, t_b, cursor));
        }
        None
    }

    /// The first swing foot when the plan does not say: toward the lateral command, else
    /// toward the turn, else the right one (as the bundled plan); for a stop the foot
    /// farther from its place.
    fn first_swing(&self, c: &Cursor, params: &Params) -> usize {
        if let Some(target) = c.target {
            let d = |k: usize| {
                (c.feet[k].position.xy()
                    - Cursor::foot_place(&target, k, &params.footsteps, 0.0)
                        .position
                        .xy())
                .norm()
                    + (c.feet[k].yaw - target.yaw).abs()
            };
            return if d(0) > d(1) { 0 } else { 1 };
        }
        let [_, vy, w] = self.twist;
        if vy > 0.0 || (vy == 0.0 && w > 0.0) {
            0
        } else {
            1
        }
    }

    fn ctx<'a>(&'a self, params: &'a Params) -> Ctx<'a> {
        ctx(&self.template, &self.path, params)
    }

    /// Replace the phases after boundary `b` by the sequence of `goal`; returns the time
    /// from which the plan changed.
    #[allow(clippy::too_many_arguments)]
    fn regenerate(
        &mut self,
        b: (usize, f64, Cursor),
        goal: Active,
        schedule: &mut Schedule,
        height: &mut HeightOffset,
        t: f64,
        params: &Params,
        front: f64,
    ) -> f64 {
        let (j, t_b, cursor) = b;
        let plan = &schedule.plan;
        // The plan's height: a waypoint beyond the boundary it was ramping to is kept.
        let z_last = plan.phases[..=j]
            .iter()
            .rev()
            .find_map(|p| p.com_height)
            .unwrap_or(plan.initial_com_height);
        // The next waypoint beyond the boundary and when the plan reached it.
        let z_next = (j + 1..plan.phases.len())
            .find(|&k| plan.phases[k].com_height.is_some())
            .and_then(|k| Some((plan.phases[k].com_height?, schedule.end(k))))
            .filter(|(z, _)| z.to_bits() != z_last.to_bits());
        let z_old = height_at(plan, &schedule.timeline, t - schedule.origin);
        let b_old = ratio::boundary_ratios(plan, j + 1);
        schedule.truncate(j + 1);
        if t_b > schedule.end(j) + EPS {
            schedule.set_end(j, t_b);
        }
        self.cursor = cursor;
        let mut first = true;
        let mut waypoint = z_next;
        loop {
            if schedule.room() == 0 {
                break;
            }
            if goal == Active::Walk
                && !first
                && schedule.start(schedule.len() - 1) > front + self.step_time(params)
            {
                break;
            }
            let cx = ctx(&self.template, &self.path, params);
            let Some(mut phase) = self.cursor.next(&cx) else {
                break;
            };
            first = false;
            // The ramp keeps its course: the waypoint goes on the first new phase ending at
            // or after the plan's own time for it (the cursor's time is that phase's end).
            if let Some((z, _)) = waypoint.filter(|&(_, at)| self.cursor.time >= at - EPS) {
                phase.com_height = Some(z);
                waypoint = None;
            }
            schedule.push(phase);
        }
        if let Some((z, _)) = waypoint {
            // The plan reached it later than the horizon generated now: at its end.
            schedule.set_last_waypoint(z);
        }
        let plan = &schedule.plan;
        let mut from = t_b;
        if ratio::boundary_ratios(plan, j + 1) != b_old {
            from = schedule.start(j).max(t);
        }
        let z_new = height_at(plan, &schedule.timeline, t - schedule.origin);
        if z_new[0].to_bits() != z_old[0].to_bits() || z_new[1].to_bits() != z_old[1].to_bits() {
            // Blend the CoM height difference at now out (C¹), keeping the offset's target.
            let h = height.at(t);
            *height = HeightOffset::blend(
                h[0] + z_old[0] - z_new[0],
                h[1] + z_old[1] - z_new[1],
                height.target(),
                t,
                t + HEIGHT_BLEND_TIME,
            );
            from = t;
        }
        from
    }

    /// Nominal step duration of the generated gait \[s\].
    fn step_time(&self, params: &Params) -> f64 {
        params.footsteps.step_duration(self.cursor.gait)
    }

    /// Keep the plan one step beyond the window's front: append phases while the last one
    /// starts within one step of `front` (its changed ratio curve lies beyond the window).
    fn extend(&mut self, schedule: &mut Schedule, params: &Params, front: f64) {
        let horizon = self.step_time(params);
        while schedule.len() > 0
            && schedule.start(schedule.len() - 1) <= front + horizon
            && schedule.room() > 0
        {
            self.cursor.time = schedule.end(schedule.len() - 1);
            let cx = ctx(&self.template, &self.path, params);
            match self.cursor.next(&cx) {
                Some(phase) => {
                    schedule.push(phase);
                }
                None => break,
            }
        }
    }
}

type Vec2Mask = [bool; 2];

fn ctx<'a>(template: &'a Template, path: &'a CommandPath, params: &'a Params) -> Ctx<'a> {
    Ctx {
        p: &params.footsteps,
        margin: params.timing_margin,
        template,
        path,
    }
}

/// Room for a generated horizon before the cycle: drop phases of the past (every phase
/// before the one preceding the current phase, as far as the CoM heights allow,
/// [`Schedule::droppable`]) and re-index the stages that hold phase indices.
pub(super) fn make_room(
    footsteps: &Footsteps,
    schedule: &mut Schedule,
    timing: &mut ContactTiming,
    limbs: &mut LimbRefs,
    window: &mut Window,
    params: &Params,
) {
    if footsteps.active == Active::Plan && footsteps.pending.is_none() {
        return;
    }
    if schedule.room() >= horizon_phases(params) {
        return;
    }
    let k = schedule.droppable(timing.current.saturating_sub(1));
    if k == 0 {
        return;
    }
    schedule.drop_front(k);
    timing.reindex(k);
    limbs.reindex(k);
    window.reindex(k);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Step durations of 1e-300 s (a forged FMU state's parameters, sized before they are
    /// validated) saturate the count; `2 * steps` overflowed (a panic with overflow checks,
    /// a wrap to a small count without them).
    #[test]
    fn horizon_phases_saturates() {
        let mut p = Params::default();
        for d in [
            &mut p.footsteps.single_support,
            &mut p.footsteps.double_support,
            &mut p.footsteps.trot_two_limb,
            &mut p.footsteps.trot_four_limb,
        ] {
            *d = 1e-300;
        }
        assert_eq!(horizon_phases(&p), usize::MAX);
        assert!(horizon_phases(&Params::default()) < 1000);
    }
}
