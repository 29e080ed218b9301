//! The per-cycle input of [`super::Generator::step`]: the measured contact wrenches and the
//! online modification of the plan, and the check that refuses a bad one before anything
//! changes.

use super::command::Command;
use super::distribution::WRENCH_COMPONENTS;
use super::error::StepError;
use super::limb::{Limb, LIMB_COUNT};
use super::wrench::Wrench;
use nalgebra::Vector3;

/// Online modification of the plan requested through the per-cycle input. Values are
/// offsets from the plan as loaded (absolute, not increments): setting the same value
/// again changes nothing; setting 0 undoes the change if the affected phase has not begun.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Modification {
    /// Offset added to the position of the next landing (next limb to make contact) \[m\].
    pub next_landing_offset: Vector3<f64>,
    /// Change of the current phase's duration \[s\] (clamped to its min/max).
    pub current_duration_change: f64,
    /// Change of the next phase's duration \[s\] (clamped to its min/max).
    pub next_duration_change: f64,
    /// Offset added to every CoM height waypoint from now on \[m\].
    pub com_height_offset: f64,
}

/// Per-cycle input: the measured contact wrench of each limb (world frame) and the online
/// modification.
///
/// A refused input leaves the generator untouched:
///
/// ```
/// use multicontact_com::{Generator, Params, Plan, StepError, StepInput};
///
/// let mut g = Generator::new(Params::default(), Plan::default_plan()).unwrap();
/// let mut input = StepInput::default();
/// input.modification.com_height_offset = f64::NAN;
/// let before = *g.output();
/// assert!(matches!(g.step(&input), Err(StepError::NonFiniteModification { field: "com_height_offset", .. })));
/// assert_eq!(*g.output(), before);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepInput {
    /// Measured wrench per limb (index = `Limb::index`).
    pub wrench: [Wrench; LIMB_COUNT],
    /// `false`: `wrench` is not used for contact detection (it must still be finite) and every
    /// contact happens exactly as planned.
    pub contact_sensing: bool,
    /// Online modification of the plan.
    pub modification: Modification,
    /// Measured position of each limb \[m\] (world frame, the plant's forward kinematics; the
    /// contact point the limb's wrench is measured about). Used when `positions_measured`.
    pub measured_position: [Vector3<f64>; LIMB_COUNT],
    /// `measured_position` holds the plant's values: with contact sensing, a landed contact
    /// and the CoM-height correction of §III-C use the measured position at the onset of the
    /// contact instead of the limb's reference. (FMU: `measuredPositionsConnected`.)
    pub positions_measured: bool,
    /// The velocity command (FMU `command.*`); the default follows the plan.
    pub command: Command,
}

/// Names of the measured-position components in errors.
const POSITION_COMPONENTS: [&str; 3] = ["position.x", "position.y", "position.z"];

/// Largest horizontal norm of `next_landing_offset` \[m\]: larger offsets are clamped to it.
pub const MAX_LANDING_OFFSET: f64 = 0.5;
/// Largest |z| of `next_landing_offset` \[m\]: larger offsets are clamped to it.
pub const MAX_LANDING_RISE: f64 = 0.3;
/// Largest raise of the CoM height by `com_height_offset` \[m\].
pub const MAX_HEIGHT_OFFSET: f64 = 0.5;

impl Modification {
    /// The landing offset within its range: horizontal norm ≤ [`MAX_LANDING_OFFSET`] (scaled
    /// down along its direction), |z| ≤ [`MAX_LANDING_RISE`]; and whether it was clamped.
    pub fn clamped_landing_offset(&self) -> (Vector3<f64>, bool) {
        let o = self.next_landing_offset;
        let mut c = o;
        let h = o.xy().norm();
        if h > MAX_LANDING_OFFSET {
            let k = MAX_LANDING_OFFSET / h;
            c.x *= k;
            c.y *= k;
        }
        c.z = c.z.clamp(-MAX_LANDING_RISE, MAX_LANDING_RISE);
        (c, c != o)
    }
}

impl StepInput {
    /// Refuse an input before anything changes: every measured wrench component and every
    /// modification finite, and `com_height_offset` within `height_range` (the lowest offset
    /// keeps every pendulum of the plan at least `min_pendulum_height` tall).
    pub(super) fn check(&self, height_range: (f64, f64)) -> Result<(), StepError> {
        for l in Limb::ALL {
            let w = &self.wrench[l.index()];
            for (k, v) in w.force.iter().chain(w.moment.iter()).enumerate() {
                if !v.is_finite() {
                    return Err(StepError::NonFinite {
                        limb: l.plan_name(),
                        component: WRENCH_COMPONENTS[k],
                        value: *v,
                    });
                }
            }
        }
        if self.positions_measured {
            for l in Limb::ALL {
                let p = &self.measured_position[l.index()];
                for (k, v) in p.iter().enumerate() {
                    if !v.is_finite() {
                        return Err(StepError::NonFinite {
                            limb: l.plan_name(),
                            component: POSITION_COMPONENTS[k],
                            value: *v,
                        });
                    }
                }
            }
        }
        self.command.check()?;
        let m = &self.modification;
        let fields = [
            ("next_landing_offset.x", m.next_landing_offset.x),
            ("next_landing_offset.y", m.next_landing_offset.y),
            ("next_landing_offset.z", m.next_landing_offset.z),
            ("current_duration_change", m.current_duration_change),
            ("next_duration_change", m.next_duration_change),
            ("com_height_offset", m.com_height_offset),
        ];
        for (field, value) in fields {
            if !value.is_finite() {
                return Err(StepError::NonFiniteModification { field, value });
            }
        }
        let (lo, hi) = height_range;
        if !(lo..=hi).contains(&m.com_height_offset) {
            return Err(StepError::OutOfRange {
                field: "com_height_offset",
                value: m.com_height_offset,
                min: lo,
                max: hi,
                unit: " m",
                why: "lower, the lowest pendulum of the plan in force (z_G − Σ α p_z, eq. 18) would be \
                      shorter than min_pendulum_height; higher than 0.5 m is not a walking height change",
            });
        }
        Ok(())
    }
}
