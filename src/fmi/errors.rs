//! The core's errors in FMI terms: the field a core error names is replaced by the FMI
//! variable bound to it, looked up in the rows ([`Table::fmi_name_of_core_field`]). The
//! rules themselves are the core's; nothing is checked here.

use super::variables::Table;
use crate::generator::params::ParamError;
use crate::generator::{GeneratorError, StepError};

/// A refused parameter set, naming the FMI variable.
pub fn param_error(table: &Table, e: &ParamError) -> String {
    let name = |field| table.fmi_name_of_core_field(field);
    match e {
        ParamError::OutOfRange {
            field,
            value,
            message,
        } => format!("parameter `{}` = {value:?}: {message}", name(field)),
        ParamError::PreviewTime {
            field,
            value,
            dt,
            periods,
            message,
        } => format!(
            "parameter `{}` = {value:?} s ({periods:?} control periods of `{}` = {dt:?} s): {message}",
            name(field),
            name("dt")
        ),
        ParamError::Fixed { field, old, new } => format!(
            "parameter `{}` is fixed after initialization (was {old:?}, got {new:?})",
            name(field)
        ),
    }
}

/// A generator that could not be built or replanned; `source` says where the plan came
/// from.
pub fn generator_error(table: &Table, e: &GeneratorError, source: &str) -> String {
    match e {
        GeneratorError::Param(p) => param_error(table, p),
        other => format!("parameter `{}` ({source}): {other}", table.plan_name()),
    }
}

/// A velocity-command value the core refused when it was set: the previous command stays in
/// force.
pub fn command_refused(table: &Table, e: &StepError) -> String {
    match e {
        StepError::NonFiniteCommand { field, value } => format!(
            "input `{}` = {value} is not finite: refused, the previous command stays in force",
            table.fmi_name_of_core_field(field)
        ),
        StepError::UnknownCommandMode { value } => format!(
            "input `{}` = {value} is not a mode (0 follow the plan, 1 walk by velocity command, 2 stop): \
             refused, the previous command stays in force",
            table.fmi_name_of_core_field("command.mode")
        ),
        other => format!("{other}"),
    }
}

/// A control cycle the core refused before it ran; a non-finite input names its FMI
/// variable.
pub fn step_refused(table: &Table, e: &StepError) -> String {
    let (field, value) = match e {
        StepError::NonFinite {
            limb,
            component,
            value,
        } => (format!("{limb}.{component}"), value),
        StepError::NonFiniteModification { field, value } => ((*field).to_string(), value),
        StepError::NonFiniteCommand { field, value } => ((*field).to_string(), value),
        other => return format!("control cycle refused: {other}; the step was not done"),
    };
    format!(
        "input `{}` = {value:?} is not finite; the step was not done",
        table.fmi_name_of_core_field(&field)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::buffers::{Inputs, ParamValues};
    use crate::fmi::variables::{Binding, Causality};
    use crate::generator::params::Params;
    use crate::generator::plan::Plan;
    use crate::generator::Generator;

    #[test]
    fn params_convert_with_fmi_names_in_errors() {
        let t = Table::get();
        let p = ParamValues::initial();
        assert_eq!(p.to_params().unwrap(), Params::default());
        let err = |p: ParamValues| param_error(t, &p.to_params().unwrap_err());
        let mut q = p;
        q.preview_time = 0.0051;
        assert!(err(q).contains("`previewTime`"));
        let mut q = p;
        q.short_term_poles[2] = 2.0;
        assert!(err(q).contains("`shortTermPoles[3]` = 2"));
        let mut q = p;
        q.preview_time = 0.005;
        assert!(err(q).contains("2 to 100000"));
        let mut q = p;
        q.contact_debounce = -1;
        assert!(err(q).contains("`contactDebounce` = -1"), "{}", err(q));
    }

    #[test]
    fn every_bad_parameter_is_named_by_its_own_variable() {
        let t = Table::get();
        for v in t.variables() {
            let mut p = ParamValues::initial();
            match v.binding {
                Binding::RealParam(slot) => *slot(&mut p, v.at) = f64::NAN,
                Binding::IntegerParam(slot) => *slot(&mut p, v.at) = -1,
                _ => continue,
            }
            let msg = param_error(t, &p.to_params().unwrap_err());
            assert!(
                msg.starts_with(&format!("parameter `{}` = ", v.name)),
                "{}: {msg}",
                v.name
            );
        }
    }

    #[test]
    fn every_non_finite_input_is_named_by_its_own_variable() {
        let t = Table::get();
        let mut g = Generator::new(Params::default(), Plan::default_plan()).unwrap();
        let mut n = 0;
        for v in t.variables().iter().filter(|v| v.causality == Causality::Input) {
            let slot = match v.binding {
                Binding::RealInput(slot) => slot,
                // `command.mode`: refused when set (test below).
                Binding::IntegerInput(_) => continue,
                _ => panic!("{}: inputs are Real or Integer", v.name),
            };
            let mut u = Inputs::default();
            *slot(&mut u, v.at) = f64::INFINITY;
            let e = g.step(&u.step_input(false, true)).unwrap_err();
            assert_eq!(
                step_refused(t, &e),
                format!("input `{}` = inf is not finite; the step was not done", v.name)
            );
            n += 1;
        }
        assert_eq!(n, 45);
    }

    #[test]
    fn bad_commands_are_named_by_their_variables() {
        let t = Table::get();
        let mut u = Inputs::default();
        u.command_velocity[1] = f64::NAN;
        let e = u.command().check().unwrap_err();
        assert_eq!(
            command_refused(t, &e),
            "input `command.velocity.y` = NaN is not finite: refused, the previous command stays in force"
        );
        let e = crate::generator::CommandMode::from_code(7).unwrap_err();
        assert!(command_refused(t, &e).starts_with("input `command.mode` = 7 is not a mode"));
    }
}
