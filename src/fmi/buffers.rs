//! The parameter and input buffers of an instance, in FMI units: what `fmi2Set*` writes
//! (through the variable rows' bindings, `variables`) and what the generator is
//! built and stepped from. Both are part of every FMU state (field order = serialized
//! layout). Nothing is validated here: [`ParamValues::to_params`] converts with the core's
//! own conversions and [`Params::validate`]; the core's `Generator::step` checks the inputs.

use crate::generator::limb::LIMB_COUNT;
use crate::generator::params::{FootstepParams, Gait, ParamError, Params};
use crate::generator::wrench::Wrench;
use crate::generator::{Command, CommandMode, Modification, StepInput};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Parameters in FMI units, as buffered between `fmi2Set*` and the generator.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParamValues {
    /// `mass` \[kg\].
    pub mass: f64,
    /// `gravity` \[m/s²\].
    pub gravity: f64,
    /// `dt` \[s\].
    pub dt: f64,
    /// `previewTime` \[s\].
    pub preview_time: f64,
    /// `shortTermPoles[1..3]`.
    pub short_term_poles: [f64; 3],
    /// `angularMomentumRate.{x,y}` \[N·m\].
    pub sigma: [f64; 2],
    /// `minPendulumHeight` \[m\].
    pub min_pendulum_height: f64,
    /// `contactThreshold` \[N\].
    pub contact_threshold: f64,
    /// `contactDebounce` \[cycles\].
    pub contact_debounce: i32,
    /// `timingMargin` \[s\].
    pub timing_margin: f64,
    /// `landingSpeed` \[m/s\].
    pub landing_speed: f64,
    /// `friction`.
    pub friction: f64,
    /// `contactSensing`.
    pub contact_sensing: bool,
    /// `measuredPositionsConnected`.
    pub positions_connected: bool,
    /// `command.gait` (0 biped, 1 trot).
    pub gait: i32,
    /// `gait.singleSupport` \[s\].
    pub single_support: f64,
    /// `gait.doubleSupport` \[s\].
    pub double_support: f64,
    /// `gait.trotTwoLimbSupport` \[s\].
    pub trot_two_limb: f64,
    /// `gait.trotFourLimbSupport` \[s\].
    pub trot_four_limb: f64,
    /// `step.width` \[m\].
    pub step_width: f64,
    /// `step.maxForward` \[m\].
    pub max_forward: f64,
    /// `step.maxBackward` \[m\].
    pub max_backward: f64,
    /// `step.maxSideways` \[m\].
    pub max_sideways: f64,
    /// `step.maxTurn` \[rad\].
    pub max_turn: f64,
    /// `step.minSeparation` \[m\].
    pub min_separation: f64,
    /// `idleLimbsFollowBase`.
    pub idle_follow_base: bool,
    /// `<limb>.idlePose.{x,y,z}` \[m\].
    pub idle_pose: [[f64; 3]; LIMB_COUNT],
}

impl ParamValues {
    /// The start values: the core's [`Params::default`], contacts sensed.
    pub fn initial() -> ParamValues {
        ParamValues::from_params(&Params::default(), true)
    }

    /// The core's parameters in FMI units.
    pub fn from_params(p: &Params, contact_sensing: bool) -> ParamValues {
        ParamValues {
            mass: p.mass,
            gravity: p.gravity,
            dt: p.dt,
            preview_time: p.preview_time(),
            short_term_poles: p.short_term_poles,
            sigma: p.sigma,
            min_pendulum_height: p.min_pendulum_height,
            contact_threshold: p.contact_threshold,
            contact_debounce: i32::try_from(p.contact_debounce).unwrap_or(i32::MAX),
            timing_margin: p.timing_margin,
            landing_speed: p.landing_speed,
            friction: p.friction,
            contact_sensing,
            positions_connected: false,
            gait: p.footsteps.gait.code(),
            single_support: p.footsteps.single_support,
            double_support: p.footsteps.double_support,
            trot_two_limb: p.footsteps.trot_two_limb,
            trot_four_limb: p.footsteps.trot_four_limb,
            step_width: p.footsteps.step_width,
            max_forward: p.footsteps.max_forward,
            max_backward: p.footsteps.max_backward,
            max_sideways: p.footsteps.max_sideways,
            max_turn: p.footsteps.max_turn,
            min_separation: p.footsteps.min_separation,
            idle_follow_base: p.footsteps.idle_follow_base,
            idle_pose: p.footsteps.idle_pose,
        }
    }

    /// The core's [`Params`], converted and validated by the core; the error names the
    /// core's field.
    pub fn to_params(&self) -> Result<Params, ParamError> {
        let p = Params {
            mass: self.mass,
            gravity: self.gravity,
            dt: self.dt,
            preview_steps: Params::preview_steps_for(self.preview_time, self.dt)?,
            short_term_poles: self.short_term_poles,
            sigma: self.sigma,
            min_pendulum_height: self.min_pendulum_height,
            contact_threshold: self.contact_threshold,
            contact_debounce: Params::contact_debounce_for(i64::from(self.contact_debounce))?,
            timing_margin: self.timing_margin,
            landing_speed: self.landing_speed,
            friction: self.friction,
            footsteps: FootstepParams {
                gait: Gait::from_code(i64::from(self.gait))?,
                single_support: self.single_support,
                double_support: self.double_support,
                trot_two_limb: self.trot_two_limb,
                trot_four_limb: self.trot_four_limb,
                step_width: self.step_width,
                max_forward: self.max_forward,
                max_backward: self.max_backward,
                max_sideways: self.max_sideways,
                max_turn: self.max_turn,
                min_separation: self.min_separation,
                idle_follow_base: self.idle_follow_base,
                idle_pose: self.idle_pose,
            },
        };
        p.validate()?;
        Ok(p)
    }
}

/// Inputs in FMI units (held constant over a communication step).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Measured force per limb \[N\].
    pub force: [[f64; 3]; LIMB_COUNT],
    /// Measured moment per limb \[N·m\].
    pub moment: [[f64; 3]; LIMB_COUNT],
    /// `modification.nextLandingOffset` \[m\].
    pub landing_offset: [f64; 3],
    /// `modification.currentDurationChange` \[s\].
    pub current_duration_change: f64,
    /// `modification.nextDurationChange` \[s\].
    pub next_duration_change: f64,
    /// `modification.comHeightOffset` \[m\].
    pub com_height_offset: f64,
    /// Measured position per limb \[m\].
    pub position: [[f64; 3]; LIMB_COUNT],
    /// `command.mode` (0 plan, 1 walk by velocity command, 2 stop).
    pub command_mode: i32,
    /// `command.velocity.{x,y}` \[m/s\] (base frame).
    pub command_velocity: [f64; 2],
    /// `command.yawRate` \[rad/s\].
    pub command_yaw_rate: f64,
}

impl Inputs {
    /// The velocity command of these inputs (an unknown mode reads as following the plan:
    /// the FMU refuses one when it is set).
    pub fn command(&self) -> Command {
        Command {
            mode: CommandMode::from_code(i64::from(self.command_mode)).unwrap_or_default(),
            velocity: self.command_velocity,
            yaw_rate: self.command_yaw_rate,
        }
    }

    /// The core's per-cycle input (`positions`: the measured positions are connected).
    pub fn step_input(&self, contact_sensing: bool, positions: bool) -> StepInput {
        let mut wrench = [Wrench::default(); LIMB_COUNT];
        for (i, w) in wrench.iter_mut().enumerate() {
            w.force = Vector3::from(self.force[i]);
            w.moment = Vector3::from(self.moment[i]);
        }
        StepInput {
            wrench,
            contact_sensing,
            modification: Modification {
                next_landing_offset: Vector3::from(self.landing_offset),
                current_duration_change: self.current_duration_change,
                next_duration_change: self.next_duration_change,
                com_height_offset: self.com_height_offset,
            },
            measured_position: self.position.map(Vector3::from),
            positions_measured: positions,
            command: self.command(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_convert_back_to_the_core_defaults() {
        let v = ParamValues::initial();
        assert!(v.contact_sensing);
        assert_eq!(v.to_params(), Ok(Params::default()));
    }

    #[test]
    fn conversion_errors_are_the_cores() {
        let mut v = ParamValues::initial();
        v.preview_time = 0.0051;
        assert!(matches!(
            v.to_params(),
            Err(ParamError::PreviewTime {
                field: "preview_steps",
                ..
            })
        ));
        let mut v = ParamValues::initial();
        v.contact_debounce = -1;
        assert!(matches!(
            v.to_params(),
            Err(ParamError::OutOfRange {
                field: "contact_debounce",
                ..
            })
        ));
        let mut v = ParamValues::initial();
        v.short_term_poles[2] = 2.0;
        assert!(matches!(
            v.to_params(),
            Err(ParamError::OutOfRange {
                field: "short_term_poles[2]",
                ..
            })
        ));
    }
}
