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
use super::pendulum::PlanPart;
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
    lowest_pendulum: f64,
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
    lowest_pendulum: f64,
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
            lowest_pendulum: self.schedule.lowest_pendulum,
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
            lowest_pendulum: w.lowest_pendulum,
            phase_base: w.phase_base,
            capacity: 0,
        };
        // The generated phases' storage, as the serialized generator had it (never more than
        // a generator of these parameters can reserve for the longest plan).
        let most =
            super::plan::MAX_PHASES.max(schedule.len()) + 2 * super::footsteps::horizon_phases(&w.params);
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
