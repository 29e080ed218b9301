//! Why the generator refused something: a parameter set or plan at construction or replan
//! ([`GeneratorError`]), or the input of one control cycle ([`StepError`]). Every variant
//! names the cause; after an error the generator is untouched.

use super::params::ParamError;
use super::plan::PlanError;
use std::borrow::Cow;

/// Longest value echoed into a message \[characters\].
pub const MAX_ECHO: usize = 200;

/// A value for a message: as is up to [`MAX_ECHO`] characters, else its start and its
/// length (a refused 10 MB string is not echoed whole).
pub fn echo(s: &str) -> Cow<'_, str> {
    match s.char_indices().nth(MAX_ECHO) {
        None => Cow::Borrowed(s),
        Some((i, _)) => Cow::Owned(format!("{}… ({} bytes)", &s[..i], s.len())),
    }
}

/// A message with every `backticked` span echoed as [`echo`] does: how a message of
/// another crate (the TOML parser's "unknown field `…`") is kept short.
pub fn echo_quoted(message: &str) -> Cow<'_, str> {
    let mut parts = message.split('`');
    if !message.split('`').any(|p| p.chars().nth(MAX_ECHO).is_some()) {
        return Cow::Borrowed(message);
    }
    let mut out = String::with_capacity(message.len().min(4 * MAX_ECHO));
    if let Some(first) = parts.next() {
        out.push_str(&echo(first));
    }
    for p in parts {
        out.push('`');
        out.push_str(&echo(p));
    }
    Cow::Owned(out)
}

/// Why the generator could not be built or a plan could not be accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeneratorError {
    /// Invalid parameter.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// Invalid plan.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The plan is valid on its own but gives an impossible pendulum at some instant.
    #[error("plan phase {phase} (line {line}) at t = {time:.3} s: {message}")]
    Dynamics {
        /// Phase index.
        phase: usize,
        /// TOML line of the phase (0 if unknown).
        line: usize,
        /// Time of the offending sample \[s\].
        time: f64,
        /// What is wrong.
        message: String,
    },
}

/// Why one control cycle was refused. The generator state is untouched.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// A measured wrench component is NaN or infinite.
    #[error("measured wrench of limb `{limb}`, component `{component}` is not finite ({value:?})")]
    NonFinite {
        /// Limb name.
        limb: &'static str,
        /// `force.x` … `moment.z`.
        component: &'static str,
        /// The value.
        value: f64,
    },
    /// A modification input is NaN or infinite.
    #[error("modification input `{field}` is not finite ({value:?})")]
    NonFiniteModification {
        /// Field name.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// A velocity-command input is NaN or infinite (the previous command stays in force).
    #[error("command input `{field}` is not finite ({value:?}); the previous command stays in force")]
    NonFiniteCommand {
        /// Field name (`command.velocity.x`, `command.velocity.y`, `command.yawRate`).
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// The command mode is not 0 (plan), 1 (walk by velocity command) or 2 (stop).
    #[error(
        "command input `command.mode` = {value} is not a mode (0 follow the plan, 1 walk by velocity command, \
         2 stop); the previous command stays in force"
    )]
    UnknownCommandMode {
        /// The code.
        value: i64,
    },
    /// A modification input is outside its range.
    #[error("modification input `{field}` = {value:?} is outside [{min:?}, {max:?}]{unit}: {why}")]
    OutOfRange {
        /// Field name.
        field: &'static str,
        /// The value.
        value: f64,
        /// Smallest accepted value.
        min: f64,
        /// Largest accepted value.
        max: f64,
        /// Unit, with a leading space (` m`).
        unit: &'static str,
        /// Where the range comes from.
        why: &'static str,
    },
}
