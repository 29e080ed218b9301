//! Velocity commands (the per-cycle `command` input) and the commanded base path they
//! integrate to: the walk the footstep generator (`footsteps.rs`) places steps on.
//!
//! * **Mode**: 0 follow the plan (the default, today's behaviour), 1 walk by the velocity
//!   command, 2 stop (finish the current step, close the feet, stand). Any other code is
//!   refused ([`StepError::UnknownCommandMode`]); so is a non-finite velocity
//!   ([`StepError::NonFiniteCommand`]).
//! * **Velocity** `(v_x, v_y)` \[m/s\] in the base frame (x along the base yaw) and yaw rate
//!   ω \[rad/s\]. Limits follow from the step limits of [`FootstepParams`]: a step of nominal
//!   duration T moves the base by at most `max_forward`, `max_backward`, `max_sideways` and
//!   `max_turn`, so |v| and |ω| are clamped to those over T (reported, never refused).
//! * **Commanded path**: while walking, the base pose B(t) = (x, y, ψ) integrates the
//!   (clamped) command exactly along circular arcs, from the cycle the command arrived;
//!   a step landing at t lands at B(t) (± half the step width). Stopping freezes B.

use super::error::StepError;
use super::params::{FootstepParams, Gait};

/// What the generator's future consists of (FMU `command.mode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum CommandMode {
    /// Follow the plan (code 0, the default). After walking by command: stop.
    #[default]
    Plan,
    /// Walk by the velocity command (code 1): footsteps generated on a receding horizon.
    Walk,
    /// Stop (code 2): finish the current step, close the feet, stand in double support.
    Stop,
}

impl CommandMode {
    /// The mode of an FMU code; any code but 0, 1, 2 is refused naming `command.mode`.
    pub fn from_code(code: i64) -> Result<CommandMode, StepError> {
        match code {
            0 => Ok(CommandMode::Plan),
            1 => Ok(CommandMode::Walk),
            2 => Ok(CommandMode::Stop),
            value => Err(StepError::UnknownCommandMode { value }),
        }
    }

    /// The FMU code of this mode.
    pub fn code(self) -> i32 {
        match self {
            CommandMode::Plan => 0,
            CommandMode::Walk => 1,
            CommandMode::Stop => 2,
        }
    }
}

/// The velocity command of one cycle (part of [`super::StepInput`]).
///
/// ```
/// use multicontact_com::{Generator, Params, Plan, StepInput};
/// use multicontact_com::generator::{Command, CommandMode};
///
/// let mut g = Generator::new(Params::default(), Plan::default_plan()).unwrap();
/// let walk = StepInput {
///     command: Command { mode: CommandMode::Walk, velocity: [0.2, 0.0], yaw_rate: 0.2 },
///     ..StepInput::default()
/// };
/// for _ in 0..2000 {
///     g.step(&walk).unwrap(); // 10 s of a circle of radius v / ω = 1 m
/// }
/// // The footsteps follow the commanded base: 0.2 rad/s for the 10 s, less the steps not
/// // landed yet (the base yaw is the mean of the feet's yaws).
/// assert!(g.commanded_base(g.time()).yaw > 1.99);
/// assert!(g.output().base_yaw > 1.5 && g.output().base_yaw < 2.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Command {
    /// Mode; [`CommandMode::Plan`] (the default) ignores the velocities.
    pub mode: CommandMode,
    /// Base velocity (v_x forward, v_y left) in the base frame \[m/s\].
    pub velocity: [f64; 2],
    /// Base yaw rate ω \[rad/s\] (positive: turning left).
    pub yaw_rate: f64,
}

/// Names of the command's Real fields in errors (the core's and the FMU's).
pub const COMMAND_FIELDS: [&str; 3] = ["command.velocity.x", "command.velocity.y", "command.yawRate"];

impl Command {
    /// Refuse a non-finite velocity or yaw rate, naming it.
    pub fn check(&self) -> Result<(), StepError> {
        let values = [self.velocity[0], self.velocity[1], self.yaw_rate];
        for (field, value) in COMMAND_FIELDS.into_iter().zip(values) {
            if !value.is_finite() {
                return Err(StepError::NonFiniteCommand { field, value });
            }
        }
        Ok(())
    }

    /// The twist (v_x, v_y, ω) within the limits of `gait`'s steps, and whether it was clamped.
    pub fn clamped(&self, p: &FootstepParams, gait: Gait) -> ([f64; 3], bool) {
        let t = p.step_duration(gait);
        let want = [self.velocity[0], self.velocity[1], self.yaw_rate];
        let lo = [-p.max_backward / t, -p.max_sideways / t, -p.max_turn / t];
        let hi = [p.max_forward / t, p.max_sideways / t, p.max_turn / t];
        let got: [f64; 3] = std::array::from_fn(|k| want[k].clamp(lo[k], hi[k]));
        (got, got != want)
    }
}

/// A horizontal pose: position (x, y) \[m\] and yaw ψ \[rad\] (not wrapped).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pose2 {
    /// x \[m\].
    pub x: f64,
    /// y \[m\].
    pub y: f64,
    /// Yaw ψ \[rad\].
    pub yaw: f64,
}

impl Pose2 {
    /// The point `(lx, ly)` of this pose's frame in the world.
    pub fn point(&self, lx: f64, ly: f64) -> [f64; 2] {
        let (s, c) = self.yaw.sin_cos();
        [self.x + c * lx - s * ly, self.y + s * lx + c * ly]
    }

    /// This pose moved by the displacement `d` = (dx, dy, dψ) expressed in its own frame.
    pub fn moved(&self, d: [f64; 3]) -> Pose2 {
        let [x, y] = self.point(d[0], d[1]);
        Pose2 {
            x,
            y,
            yaw: self.yaw + d[2],
        }
    }

    /// The displacement from this pose to `other`, in this pose's frame (`self.moved(d) ==
    /// other`).
    pub fn to(&self, other: &Pose2) -> [f64; 3] {
        let (s, c) = self.yaw.sin_cos();
        let (dx, dy) = (other.x - self.x, other.y - self.y);
        [c * dx + s * dy, -s * dx + c * dy, other.yaw - self.yaw]
    }
}

/// The commanded base path B(t): from `origin` at time `t0`, the constant twist `twist`
/// (v_x, v_y, ω in the moving base frame) integrated exactly along a circular arc.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CommandPath {
    /// B(t0).
    pub origin: Pose2,
    /// Start time \[s\].
    pub t0: f64,
    /// (v_x \[m/s\], v_y \[m/s\], ω \[rad/s\]).
    pub twist: [f64; 3],
}

impl CommandPath {
    /// B(t) (held at the origin before `t0`).
    pub fn at(&self, t: f64) -> Pose2 {
        let tau = (t - self.t0).max(0.0);
        let [vx, vy, w] = self.twist;
        let a = w * tau;
        // ∫₀^τ R(ω s) ds · v = [S −C; C S] v with S = sin(a)/ω, C = (1 − cos a)/ω.
        let (s, c) = if a.abs() < 1e-4 {
            let a2 = a * a;
            (tau * (1.0 - a2 / 6.0), tau * a * (0.5 - a2 / 24.0))
        } else {
            (a.sin() / w, (1.0 - a.cos()) / w)
        };
        self.origin.moved([s * vx - c * vy, c * vx + s * vy, a])
    }

    /// The path from B(`t`) on with a new twist.
    pub fn rebased(&self, t: f64, twist: [f64; 3]) -> CommandPath {
        CommandPath {
            origin: self.at(t),
            t0: t,
            twist,
        }
    }
}
