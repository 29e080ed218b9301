//! The generator's serialized form (FMU states): every field that influences later outputs,
//! in one fixed order independent of how the stages hold them in memory, so that the format
//! changes only when its content does.

use super::contact_timing::{ContactState, ContactTiming};
use super::distribution::Distributor;
use super::footsteps::Footsteps;
use super::height_offset::HeightOffset;
use super::idle::{BaseFrame, IdleSwing};
use super::input::Modification;
use super::limb::LIMB_COUNT;
use super::limb_refs::LimbRefs;
use super::long_term::{LongTerm, LongTermState};
use super::modification::Modifications;
use super::orientation::{AttitudeSwing, LimbAttitude};
use super::output::Output;
use super::params::Params;
use super::pendulum::{PlanDynamics, PlanPart};
use super::plan::Plan;
use super::schedule::Schedule;
use super::short_term::ShortTermAxis;
use super::swing::{LimbRef, Swing};
use super::timeline::Timeline;
use super::window::Window;
use super::Generator;
use serde::{Deserialize, Serialize};

#[derive(Serialize)]
struct WireRef<'a> {
    params: &'a Params,
    plan: &'a Plan,
    timeline: &'a Timeline,
    origin: f64,
    dynamics: &'a PlanDynamics,
    raised: f64,
    long: &'a LongTerm,
    parts: &'a Vec<PlanPart>,
    short: &'a [ShortTermAxis; 2],
    cycle: u64,
    hint_front: usize,
    hint_now: usize,
    current: usize,
    contact: &'a ContactState,
    missed: u32,
    shift: f64,
    height: &'a HeightOffset,
    swing: &'a [Swing; LIMB_COUNT],
    swing_phase: &'a [usize; LIMB_COUNT],
    limb_ref: &'a [LimbRef; LIMB_COUNT],
    last_mod: &'a Modification,
    distributor: &'a Distributor,
    lt: &'a LongTermState,
    output: &'a Output,
    phase_base: usize,
    capacity: usize,
    footsteps: &'a Footsteps,
    attitude: &'a [LimbAttitude; LIMB_COUNT],
    attitude_swing: &'a [AttitudeSwing; LIMB_COUNT],
    idle: &'a [IdleSwing; LIMB_COUNT],
    follows_base: &'a [bool; LIMB_COUNT],
    base: &'a BaseFrame,
    quaternion: &'a [[f64; 4]; LIMB_COUNT],
}

#[derive(Deserialize)]
struct Wire {
    params: Params,
    plan: Plan,
    timeline: Timeline,
    origin: f64,
    dynamics: PlanDynamics,
    raised: f64,
    long: LongTerm,
    parts: Vec<PlanPart>,
    short: [ShortTermAxis; 2],
    cycle: u64,
    hint_front: usize,
    hint_now: usize,
    current: usize,
    contact: ContactState,
    missed: u32,
    shift: f64,
    height: HeightOffset,
    swing: [Swing; LIMB_COUNT],
    swing_phase: [usize; LIMB_COUNT],
    limb_ref: [LimbRef; LIMB_COUNT],
    last_mod: Modification,
    distributor: Distributor,
    lt: LongTermState,
    output: Output,
    phase_base: usize,
    capacity: usize,
    footsteps: Footsteps,
    attitude: [LimbAttitude; LIMB_COUNT],
    attitude_swing: [AttitudeSwing; LIMB_COUNT],
    idle: [IdleSwing; LIMB_COUNT],
    follows_base: [bool; LIMB_COUNT],
    base: BaseFrame,
    quaternion: [[f64; 4]; LIMB_COUNT],
}

impl Serialize for Generator {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        WireRef {
            params: &self.params,
            plan: &self.schedule.plan,
            timeline: &self.schedule.timeline,
            origin: self.schedule.origin,
            dynamics: &self.schedule.dynamics,
            raised: self.schedule.raised,
            long: &self.window.long,
            parts: &self.window.parts,
            short: &self.short,
            cycle: self.cycle,
            hint_front: self.window.hint_front,
            hint_now: self.window.hint_now,
            current: self.timing.current,
            contact: &self.timing.contact,
            missed: self.timing.missed,
            shift: self.timing.shift,
            height: &self.height,
            swing: &self.limbs.swing,
            swing_phase: &self.limbs.swing_phase,
            limb_ref: &self.limbs.refs,
            last_mod: &self.modification.last,
            distributor: &self.distributor,
            lt: &self.window.lt,
            output: &self.output,
            phase_base: self.schedule.phase_base,
            capacity: self.schedule.capacity,
            footsteps: &self.footsteps,
            attitude: &self.limbs.attitude,
            attitude_swing: &self.limbs.attitude_swing,
            idle: &self.limbs.idle,
            follows_base: &self.limbs.follows_base,
            base: &self.limbs.base,
            quaternion: &self.limbs.quaternion,
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Generator {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let w = Wire::deserialize(deserializer)?;
        let mut schedule = Schedule {
            plan: w.plan,
            timeline: w.timeline,
            origin: w.origin,
            dynamics: w.dynamics,
            raised: w.raised,
            phase_base: w.phase_base,
            capacity: 0,
        };
        // The generated phases' storage, as the serialized generator had it (never more than
        // a generator of these parameters can reserve for the longest plan). Parameters not
        // validated yet (`check_restored` refuses them) reserve nothing: a forged preview
        // time must not size an allocation.
        let most = if w.params.validate().is_ok() {
            super::plan::MAX_PHASES.max(schedule.len()) + 2 * super::footsteps::horizon_phases(&w.params)
        } else {
            schedule.len()
        };
        schedule.reserve(w.capacity.min(most));
        Ok(Generator {
            params: w.params,
            schedule,
            window: Window {
                long: w.long,
                parts: w.parts,
                hint_front: w.hint_front,
                hint_now: w.hint_now,
                lt: w.lt,
            },
            short: w.short,
            cycle: w.cycle,
            timing: ContactTiming {
                current: w.current,
                contact: w.contact,
                missed: w.missed,
                shift: w.shift,
            },
            height: w.height,
            limbs: LimbRefs {
                swing: w.swing,
                swing_phase: w.swing_phase,
                refs: w.limb_ref,
                attitude: w.attitude,
                attitude_swing: w.attitude_swing,
                idle: w.idle,
                follows_base: w.follows_base,
                base: w.base,
                quaternion: w.quaternion,
            },
            footsteps: w.footsteps,
            modification: Modifications { last: w.last_mod },
            distributor: w.distributor,
            output: w.output,
        })
    }
}

/// The first non-finite real in a serializable value, as the path of field names to it
/// (`output.com_vel[1]`): how a decoded FMU state with a NaN or an infinity is refused
/// naming the field.
pub fn first_non_finite<T: Serialize>(value: &T) -> Option<String> {
    first_real_beyond(value, f64::MAX)
}

/// The first real in a serializable value that is not finite or whose magnitude exceeds
/// `bound`, as the path of field names to it (see [`first_non_finite`]).
pub fn first_real_beyond<T: Serialize>(value: &T, bound: f64) -> Option<String> {
    use serde_value::Value;
    fn walk(v: &Value, path: &mut String, bound: f64) -> bool {
        let n = path.len();
        let found = match v {
            Value::F64(x) => !(x.abs() <= bound),
            Value::F32(x) => !(f64::from(*x).abs() <= bound),
            Value::Option(Some(b)) | Value::Newtype(b) => walk(b, path, bound),
            Value::Seq(items) => items.iter().enumerate().any(|(i, item)| {
                path.truncate(n);
                path.push_str(&format!("[{i}]"));
                walk(item, path, bound)
            }),
            Value::Map(m) => m.iter().any(|(k, item)| {
                path.truncate(n);
                match k {
                    Value::String(name) => {
                        if !path.is_empty() {
                            path.push('.');
                        }
                        path.push_str(name);
                    }
                    other => path.push_str(&format!("[{other:?}]")),
                }
                walk(item, path, bound)
            }),
            _ => false,
        };
        if !found {
            path.truncate(n);
        }
        found
    }
    let v = serde_value::to_value(value).ok()?;
    let mut path = String::new();
    walk(&v, &mut path, bound).then_some(path)
}

impl Generator {
    /// Check a generator decoded from an FMU state is one a generator can be in: every real
    /// finite, parameters and plan valid (the checks of [`Generator::new`]), and every phase
    /// index and window size consistent with them. A state with a correct frame can still
    /// have been written by a tool or damaged before framing; this is what refuses it. The
    /// error names the field.
    pub fn check_restored(&self) -> Result<(), String> {
        if let Some(field) = first_non_finite(self) {
            return Err(format!("generator field `{field}` is not finite"));
        }
        self.params.validate().map_err(|e| e.to_string())?;
        let plan = &self.schedule.plan;
        plan.validate().map_err(|e| e.to_string())?;
        plan.check_slopes(self.params.friction, 0)
            .map_err(|e| e.to_string())?;
        let phases = plan.phases.len();
        let tl = self.schedule.timeline.len();
        let f = self.params.preview_steps;
        let index = |name: &str, i: usize, n: usize| {
            if i < n {
                Ok(())
            } else {
                Err(format!("generator field `{name}` = {i} is not below {n}"))
            }
        };
        if tl != phases {
            return Err(format!("the timeline has {tl} phases, the plan {phases}"));
        }
        index("current", self.timing.current, phases)?;
        index("hint_front", self.window.hint_front, phases)?;
        index("hint_now", self.window.hint_now, phases)?;
        for (i, &j) in self.limbs.swing_phase.iter().enumerate() {
            if j != super::limb_refs::NO_PHASE {
                index(&format!("swing_phase[{i}]"), j, phases)?;
            }
        }
        if self.window.parts.len() != f + 1 {
            return Err(format!(
                "the window has {} nodes, preview_steps = {f} needs {}",
                self.window.parts.len(),
                f + 1
            ));
        }
        if !self.window.long.is_sized_for(f) {
            return Err(format!(
                "the long-term window is not sized for preview_steps = {f}"
            ));
        }
        // The window caches derived data (window.rs: cache = re-sampled plan).
        if let Some(why) = self.window.long.cache_mismatch() {
            return Err(format!("its long-term window is inconsistent: {why}"));
        }
        let fresh = self.resampled_window();
        for (i, d) in fresh.iter().enumerate() {
            let w = self.window_node(i as isize);
            for a in 0..2 {
                let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * (1.0 + x.abs().max(y.abs()));
                if !(close(w.u[a], d.u[a]) && close(w.omega[a], d.omega[a])) {
                    return Err(format!(
                        "window node {i} (axis {a}) holds (u, ω) = ({:?}, {:?}), the plan in force gives ({:?}, {:?})",
                        w.u[a], w.omega[a], d.u[a], d.omega[a]
                    ));
                }
            }
        }
        // The last modification applied is the difference base of the next one: it must be a
        // value the input check accepts and the clamp leaves as it is.
        let last = self.modification.last;
        let (clamped, changed) = last.clamped_landing_offset();
        if changed {
            return Err(format!(
                "the last modification's landing offset {:?} is outside its clamp range (nearest {:?})",
                last.next_landing_offset.as_slice(),
                clamped.as_slice()
            ));
        }
        let input = super::StepInput {
            modification: last,
            ..Default::default()
        };
        // Not `com_height_offset_range()`: its lower end moves with later landings, so a value
        // accepted then may lie below it now; below this one the CoM was never above ground.
        let d = &self.schedule;
        let lowest = -(d.dynamics.lowest_pendulum + d.raised.abs());
        input
            .check((lowest, super::input::MAX_HEIGHT_OFFSET))
            .map_err(|e| format!("the last modification applied: {e}"))?;
        if self.output.cycle != self.cycle {
            return Err(format!(
                "the output is of cycle {}, the generator at cycle {}",
                self.output.cycle, self.cycle
            ));
        }
        Ok(())
    }
}
