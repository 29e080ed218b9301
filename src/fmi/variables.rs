//! THE variable table: the single source of truth of the FMU interface.
//!
//! Every FMI variable is one [`Variable`] row (name, value reference, type, causality,
//! variability, initial, start, unit, description and the [`Access`] that the get/set
//! dispatch of [`super::instance`] matches on). `modelDescription.xml`,
//! `documentation/index.html` and the GUID are generated from [`Table::get`]; start values
//! of parameters come from [`Params::default`](crate::generator::params::Params) so that the
//! core and the FMU cannot disagree.
//!
//! Value references are assigned in blocks (parameters from 1, inputs from 100, outputs
//! from 200, per-limb outputs from 300 + 50·limb) so that they differ from the 1-based
//! ModelVariables positions used by `ModelStructure`.

use crate::generator::limb::{Limb, LIMB_COUNT};
use crate::generator::params::Params;
use std::sync::OnceLock;

/// FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VarType {
    /// `fmi2Real` (f64).
    Real,
    /// `fmi2Integer` (i32).
    Integer,
    /// `fmi2Boolean`.
    Boolean,
    /// `fmi2String`.
    String,
}

impl VarType {
    /// The XML element name (`Real`, `Integer`, `Boolean`, `String`).
    pub const fn xml(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

/// FMI causality (only the ones this FMU uses).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    /// Set by the user before (fixed) or also during (tunable) the simulation.
    Parameter,
    /// Set by the master before each `fmi2DoStep`.
    Input,
    /// Computed by the FMU.
    Output,
}

impl Causality {
    /// The XML attribute value.
    pub const fn xml(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// FMI variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    /// Fixed after initialization.
    Fixed,
    /// May change between communication points (parameters only).
    Tunable,
    /// Changes only at communication points / control cycles (Integer, Boolean).
    Discrete,
    /// Real signal.
    Continuous,
}

impl Variability {
    /// The XML attribute value.
    pub const fn xml(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Initial {
    /// Start value used as is (parameters).
    Exact,
    /// Computed by the FMU during initialization (outputs).
    Calculated,
}

impl Initial {
    /// The XML attribute value.
    pub const fn xml(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Calculated => "calculated",
        }
    }
}

/// Start value of a variable.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    /// Real start value.
    Real(f64),
    /// Integer start value.
    Integer(i32),
    /// Boolean start value.
    Boolean(bool),
    /// String start value.
    String(String),
}

impl Start {
    /// The XML attribute text (shortest round-trip form for reals).
    pub fn xml(&self) -> String {
        match self {
            Start::Real(v) => format!("{v:?}"),
            Start::Integer(v) => v.to_string(),
            Start::Boolean(v) => v.to_string(),
            Start::String(s) => s.clone(),
        }
    }
}

/// What a variable is bound to: the get/set dispatch of the instance matches on this.
/// Axis indices are 0 = x, 1 = y, 2 = z; `Pole` is 0-based (FMI name 1-based).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Access {
    /// Parameter `mass` \[kg\].
    Mass,
    /// Parameter `gravity` \[m/s²\].
    Gravity,
    /// Parameter `dt`, the control period ΔT \[s\].
    Dt,
    /// Parameter `previewTime` T_p = F·ΔT \[s\].
    PreviewTime,
    /// Parameter `shortTermPoles[i+1]`.
    Pole(u8),
    /// Parameter `angularMomentumRate.{x,y}` \[N·m\].
    AngularMomentumRate(u8),
    /// Parameter `minPendulumHeight` \[m\].
    MinPendulumHeight,
    /// Parameter `contactThreshold` \[N\].
    ContactThreshold,
    /// Parameter `contactDebounce` \[cycles\].
    ContactDebounce,
    /// Parameter `timingMargin` \[s\].
    TimingMargin,
    /// Parameter `landingSpeed` \[m/s\].
    LandingSpeed,
    /// Parameter `friction`.
    Friction,
    /// Parameter `contactSensing`.
    ContactSensing,
    /// Parameter `plan` (String).
    Plan,
    /// Input: measured force of a limb, axis \[N\].
    MeasuredForce(Limb, u8),
    /// Input: measured moment of a limb, axis \[N·m\].
    MeasuredMoment(Limb, u8),
    /// Input: next landing position offset, axis \[m\].
    LandingOffset(u8),
    /// Input: current phase duration change \[s\].
    CurrentDurationChange,
    /// Input: next phase duration change \[s\].
    NextDurationChange,
    /// Input: CoM height offset \[m\].
    ComHeightOffset,
    /// Output: CoM position \[m\].
    Com(u8),
    /// Output: CoM velocity \[m/s\].
    ComVel(u8),
    /// Output: CoM acceleration \[m/s²\].
    ComAcc(u8),
    /// Output: generated ZMP of the short-term trajectory \[m\].
    Zmp(u8),
    /// Output: planned ZMP \[m\].
    PlannedZmp(u8),
    /// Output: feasible ZMP of the QP force distribution \[m\].
    FeasibleZmp(u8),
    /// Output: ω per horizontal axis \[1/s\].
    Omega(u8),
    /// Output: current phase index.
    Phase,
    /// Output: time left in the current phase \[s\].
    PhaseTimeLeft,
    /// Output: accumulated timing shift \[s\].
    TimingShift,
    /// Output: missed-contact count.
    MissedContacts,
    /// Output: QP status of the force distribution.
    QpStatus,
    /// Output: wall-clock compute time of the last `fmi2DoStep` \[µs\].
    ComputeTime,
    /// Output: reference position of a limb \[m\].
    LimbPosition(Limb, u8),
    /// Output: reference velocity of a limb \[m/s\].
    LimbVelocity(Limb, u8),
    /// Output: limb in contact according to the (adjusted) plan.
    InContact(Limb),
    /// Output: contact detected from the measured wrench.
    ContactDetected(Limb),
    /// Output: force distribution ratio of a limb.
    Ratio(Limb, u8),
    /// Output: reference force of a limb \[N\].
    Force(Limb, u8),
    /// Output: reference moment of a limb \[N·m\].
    Moment(Limb, u8),
}

impl Access {
    /// The field name the core's [`ParamError`](crate::generator::params::ParamError) uses
    /// for this parameter, if any.
    pub fn core_field(self) -> Option<&'static str> {
        Some(match self {
            Access::Mass => "mass",
            Access::Gravity => "gravity",
            Access::Dt => "dt",
            Access::PreviewTime => "preview_steps",
            Access::Pole(0) => "short_term_poles[0]",
            Access::Pole(1) => "short_term_poles[1]",
            Access::Pole(2) => "short_term_poles[2]",
            Access::AngularMomentumRate(0) => "angular_momentum_rate[0]",
            Access::AngularMomentumRate(1) => "angular_momentum_rate[1]",
            Access::MinPendulumHeight => "min_pendulum_height",
            Access::ContactThreshold => "contact_threshold",
            Access::ContactDebounce => "contact_debounce",
            Access::TimingMargin => "timing_margin",
            Access::LandingSpeed => "landing_speed",
            Access::Friction => "friction",
            _ => return None,
        })
    }
}

/// One FMI variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Structured ASCII name, e.g. `leftFoot.force.z`.
    pub name: String,
    /// Value reference (unique over the whole table).
    pub vr: u32,
    /// Base type.
    pub ty: VarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial` attribute (none for inputs).
    pub initial: Option<Initial>,
    /// Start value (parameters and inputs).
    pub start: Option<Start>,
    /// Unit name from [`UNITS`] (Real only).
    pub unit: Option<&'static str>,
    /// Human description.
    pub description: String,
    /// Binding for get/set.
    pub access: Access,
}

/// A unit: name and SI base-unit exponents (kg, m, s) and factor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    /// Unit name as used in `unit=` attributes.
    pub name: &'static str,
    /// Exponent of kg.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Factor to SI (value_SI = factor · value).
    pub factor: f64,
}

/// Every unit used by the table (written to `UnitDefinitions`).
pub const UNITS: [Unit; 9] = [
    Unit {
        name: "kg",
        kg: 1,
        m: 0,
        s: 0,
        factor: 1.0,
    },
    Unit {
        name: "m",
        kg: 0,
        m: 1,
        s: 0,
        factor: 1.0,
    },
    Unit {
        name: "s",
        kg: 0,
        m: 0,
        s: 1,
        factor: 1.0,
    },
    Unit {
        name: "m/s",
        kg: 0,
        m: 1,
        s: -1,
        factor: 1.0,
    },
    Unit {
        name: "m/s2",
        kg: 0,
        m: 1,
        s: -2,
        factor: 1.0,
    },
    Unit {
        name: "N",
        kg: 1,
        m: 1,
        s: -2,
        factor: 1.0,
    },
    Unit {
        name: "N.m",
        kg: 1,
        m: 2,
        s: -2,
        factor: 1.0,
    },
    Unit {
        name: "1/s",
        kg: 0,
        m: 0,
        s: -1,
        factor: 1.0,
    },
    Unit {
        name: "us",
        kg: 0,
        m: 0,
        s: 1,
        factor: 1e-6,
    },
];

/// The table with O(1) value-reference lookup.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    vars: Vec<Variable>,
    by_vr: Vec<u32>,
}

/// Why a table is malformed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TableError {
    /// Two variables share a name.
    #[error("duplicate variable name `{0}`")]
    DuplicateName(String),
    /// Two variables share a value reference.
    #[error("duplicate value reference {0}")]
    DuplicateVr(u32),
    /// A value reference is too large for the lookup array.
    #[error("value reference {0} exceeds {MAX_VR}")]
    VrTooLarge(u32),
    /// A variable uses a unit missing from [`UNITS`].
    #[error("variable `{0}` uses an undefined unit")]
    UnknownUnit(String),
    /// A name is not plain ASCII structured.
    #[error("variable name `{0}` is not an ASCII structured name")]
    BadName(String),
}

/// Largest value reference a table may use.
pub const MAX_VR: u32 = 4095;
const NO_VAR: u32 = u32::MAX;

const AXES: [&str; 3] = ["x", "y", "z"];

impl Table {
    /// The table of this FMU (built once per process, immutable).
    pub fn get() -> &'static Table {
        static TABLE: OnceLock<Table> = OnceLock::new();
        TABLE.get_or_init(|| match Table::from_variables(build_variables()) {
            Ok(t) => t,
            // The unit test `fmi::variables::tests::table_is_well_formed` proves this
            // cannot happen for the built-in table.
            Err(e) => panic!("built-in FMI variable table is malformed: {e}"),
        })
    }

    /// Index a list of variables; checks names, value references and units.
    pub fn from_variables(vars: Vec<Variable>) -> Result<Table, TableError> {
        let mut by_vr = vec![NO_VAR; MAX_VR as usize + 1];
        let mut names = std::collections::HashSet::new();
        for (i, v) in vars.iter().enumerate() {
            if !is_structured_name(&v.name) {
                return Err(TableError::BadName(v.name.clone()));
            }
            if !names.insert(v.name.as_str()) {
                return Err(TableError::DuplicateName(v.name.clone()));
            }
            if v.vr > MAX_VR {
                return Err(TableError::VrTooLarge(v.vr));
            }
            if by_vr[v.vr as usize] != NO_VAR {
                return Err(TableError::DuplicateVr(v.vr));
            }
            if let Some(u) = v.unit {
                if !UNITS.iter().any(|d| d.name == u) {
                    return Err(TableError::UnknownUnit(v.name.clone()));
                }
            }
            by_vr[v.vr as usize] = i as u32;
        }
        Ok(Table { vars, by_vr })
    }

    /// All variables in ModelVariables order.
    pub fn variables(&self) -> &[Variable] {
        &self.vars
    }

    /// 0-based position of the variable with value reference `vr`.
    pub fn position(&self, vr: u32) -> Option<usize> {
        match self.by_vr.get(vr as usize) {
            Some(&i) if i != NO_VAR => Some(i as usize),
            _ => None,
        }
    }

    /// The variable with value reference `vr`.
    pub fn by_vr(&self, vr: u32) -> Option<&Variable> {
        self.position(vr).map(|i| &self.vars[i])
    }

    /// The variable bound to `access`.
    pub fn by_access(&self, access: Access) -> Option<&Variable> {
        self.vars.iter().find(|v| v.access == access)
    }

    /// The variable with FMI name `name`.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.vars.iter().find(|v| v.name == name)
    }

    /// FMI name of the parameter the core calls `field` (e.g. `short_term_poles[0]` →
    /// `shortTermPoles[1]`); `field` itself when unknown.
    pub fn fmi_name_of_core_field<'a>(&'a self, field: &'a str) -> &'a str {
        self.vars
            .iter()
            .find(|v| v.access.core_field() == Some(field))
            .map_or(field, |v| v.name.as_str())
    }

    /// FMI name bound to `access` (`"?"` if unbound, never for the built-in table).
    pub fn name_of(&self, access: Access) -> &str {
        self.by_access(access).map_or("?", |v| v.name.as_str())
    }
}

/// ASCII structured name: identifiers (letters, digits, `_`, not starting with a digit)
/// separated by `.`, each optionally followed by `[n]` with n ≥ 1.
pub fn is_structured_name(name: &str) -> bool {
    !name.is_empty()
        && name.split('.').all(|part| {
            let (ident, index) = match part.find('[') {
                Some(i) => (&part[..i], Some(&part[i..])),
                None => (part, None),
            };
            let ident_ok = ident
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                && ident.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            let index_ok = index.is_none_or(|s| {
                s.len() > 2
                    && s.ends_with(']')
                    && s[1..s.len() - 1].chars().all(|c| c.is_ascii_digit())
                    && !s[1..].starts_with('0')
            });
            ident_ok && index_ok
        })
}

struct Builder {
    vars: Vec<Variable>,
}

impl Builder {
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        name: String,
        vr: u32,
        ty: VarType,
        causality: Causality,
        variability: Variability,
        start: Option<Start>,
        unit: Option<&'static str>,
        description: String,
        access: Access,
    ) {
        let initial = match causality {
            Causality::Parameter => Some(Initial::Exact),
            Causality::Input => None,
            Causality::Output => Some(Initial::Calculated),
        };
        self.vars.push(Variable {
            name,
            vr,
            ty,
            causality,
            variability,
            initial,
            start,
            unit,
            description,
            access,
        });
    }

    #[allow(clippy::too_many_arguments)]
    fn real_param(
        &mut self,
        name: &str,
        vr: u32,
        tunable: bool,
        start: f64,
        unit: Option<&'static str>,
        description: &str,
        access: Access,
    ) {
        let variability = if tunable {
            Variability::Tunable
        } else {
            Variability::Fixed
        };
        self.push(
            name.to_string(),
            vr,
            VarType::Real,
            Causality::Parameter,
            variability,
            Some(Start::Real(start)),
            unit,
            description.to_string(),
            access,
        );
    }

    fn real_input(&mut self, name: String, vr: u32, unit: &'static str, description: String, access: Access) {
        self.push(
            name,
            vr,
            VarType::Real,
            Causality::Input,
            Variability::Continuous,
            Some(Start::Real(0.0)),
            Some(unit),
            description,
            access,
        );
    }

    fn real_output(
        &mut self,
        name: String,
        vr: u32,
        unit: Option<&'static str>,
        description: String,
        access: Access,
    ) {
        self.push(
            name,
            vr,
            VarType::Real,
            Causality::Output,
            Variability::Continuous,
            None,
            unit,
            description,
            access,
        );
    }

    fn discrete_output(&mut self, name: String, vr: u32, ty: VarType, description: String, access: Access) {
        self.push(
            name,
            vr,
            ty,
            Causality::Output,
            Variability::Discrete,
            None,
            None,
            description,
            access,
        );
    }
}

/// Build the variable list of this FMU (in ModelVariables order).
pub fn build_variables() -> Vec<Variable> {
    let d = Params::default();
    let mut b = Builder {
        vars: Vec::with_capacity(160),
    };

    // ---- parameters (VR 1..) -------------------------------------------------------
    b.real_param(
        "mass",
        1,
        false,
        d.mass,
        Some("kg"),
        "Total robot mass m (fixed).",
        Access::Mass,
    );
    b.real_param(
        "gravity",
        2,
        false,
        d.gravity,
        Some("m/s2"),
        "Gravity g (fixed).",
        Access::Gravity,
    );
    b.real_param(
        "dt",
        3,
        false,
        d.dt,
        Some("s"),
        "Control period DeltaT of the internal control cycles (fixed); cycles run on the grid startTime + k*dt.",
        Access::Dt,
    );
    b.real_param(
        "previewTime",
        4,
        false,
        d.preview_time(),
        Some("s"),
        "Preview time T_p = F*dt of the long-term window (fixed); must be an integer multiple (>= 2) of dt.",
        Access::PreviewTime,
    );
    for i in 0..3u8 {
        b.real_param(
            &format!("shortTermPoles[{}]", i + 1),
            5 + u32::from(i),
            true,
            d.short_term_poles[usize::from(i)],
            None,
            &format!(
                "Closed-loop eigenvalue {} of the short-term tracking (eq. 26), inside the unit circle (tunable).",
                i + 1
            ),
            Access::Pole(i),
        );
    }
    for a in 0..2u8 {
        b.real_param(
            &format!("angularMomentumRate.{}", AXES[usize::from(a)]),
            8 + u32::from(a),
            true,
            d.angular_momentum_rate[usize::from(a)],
            Some("N.m"),
            &format!(
                "Constant angular-momentum-rate term sigma_{} of eq. 15 (tunable).",
                AXES[usize::from(a)]
            ),
            Access::AngularMomentumRate(a),
        );
    }
    b.real_param(
        "minPendulumHeight",
        10,
        false,
        d.min_pendulum_height,
        Some("m"),
        "Smallest accepted virtual pendulum height (fixed).",
        Access::MinPendulumHeight,
    );
    b.real_param(
        "contactThreshold",
        11,
        true,
        d.contact_threshold,
        Some("N"),
        "Normal force above which a limb counts as in contact (tunable).",
        Access::ContactThreshold,
    );
    b.push(
        "contactDebounce".to_string(),
        12,
        VarType::Integer,
        Causality::Parameter,
        Variability::Tunable,
        Some(Start::Integer(
            i32::try_from(d.contact_debounce).unwrap_or(i32::MAX),
        )),
        None,
        "Consecutive control cycles above contactThreshold before a contact is accepted (tunable)."
            .to_string(),
        Access::ContactDebounce,
    );
    b.real_param(
        "timingMargin",
        13,
        true,
        d.timing_margin,
        Some("s"),
        "Largest shortening or extension of a phase by the contact-timing adjustment (tunable).",
        Access::TimingMargin,
    );
    b.real_param(
        "landingSpeed",
        14,
        true,
        d.landing_speed,
        Some("m/s"),
        "Speed of the swing limb along the surface normal during the acceptable landing time (tunable).",
        Access::LandingSpeed,
    );
    b.real_param(
        "friction",
        15,
        true,
        d.friction,
        None,
        "Friction coefficient mu of the friction pyramids (tunable).",
        Access::Friction,
    );
    b.push(
        "contactSensing".to_string(),
        16,
        VarType::Boolean,
        Causality::Parameter,
        Variability::Tunable,
        Some(Start::Boolean(true)),
        None,
        "true: detect contacts from the measured wrench inputs; false: ignore them and assume every contact happens as planned (tunable).".to_string(),
        Access::ContactSensing,
    );
    b.push(
        "plan".to_string(),
        17,
        VarType::String,
        Causality::Parameter,
        Variability::Tunable,
        Some(Start::String(String::new())),
        None,
        "Contact plan: a path to a plan TOML file or the TOML text itself (text when it contains a newline or '='); empty = resources/default_plan.toml. Setting it between steps replans online; on error the old plan keeps running (tunable).".to_string(),
        Access::Plan,
    );

    // ---- inputs (VR 100..) ---------------------------------------------------------
    for l in Limb::ALL {
        let base = 100 + 6 * l.index() as u32;
        for a in 0..3u8 {
            let ax = AXES[usize::from(a)];
            b.real_input(
                format!("{}.measured.force.{ax}", l.fmi_name()),
                base + u32::from(a),
                "N",
                format!(
                    "Measured contact force of the {} (world frame), {ax}.",
                    l.plan_name().replace('_', " ")
                ),
                Access::MeasuredForce(l, a),
            );
        }
        for a in 0..3u8 {
            let ax = AXES[usize::from(a)];
            b.real_input(
                format!("{}.measured.moment.{ax}", l.fmi_name()),
                base + 3 + u32::from(a),
                "N.m",
                format!(
                    "Measured contact moment of the {} about its contact position (world frame), {ax}.",
                    l.plan_name().replace('_', " ")
                ),
                Access::MeasuredMoment(l, a),
            );
        }
    }
    let mb = 100 + 6 * LIMB_COUNT as u32;
    for a in 0..3u8 {
        let ax = AXES[usize::from(a)];
        b.real_input(
            format!("modification.nextLandingOffset.{ax}"),
            mb + u32::from(a),
            "m",
            format!("Offset added to the position of the next landing, {ax} (absolute offset from the loaded plan)."),
            Access::LandingOffset(a),
        );
    }
    b.real_input(
        "modification.currentDurationChange".to_string(),
        mb + 3,
        "s",
        "Change of the current phase's duration (clamped to its min/max).".to_string(),
        Access::CurrentDurationChange,
    );
    b.real_input(
        "modification.nextDurationChange".to_string(),
        mb + 4,
        "s",
        "Change of the next phase's duration (clamped to its min/max).".to_string(),
        Access::NextDurationChange,
    );
    b.real_input(
        "modification.comHeightOffset".to_string(),
        mb + 5,
        "m",
        "Offset added to every CoM height waypoint from now on.".to_string(),
        Access::ComHeightOffset,
    );

    // ---- outputs (VR 200..) --------------------------------------------------------
    let vec3 =
        |b: &mut Builder, name: &str, vr: u32, unit: &'static str, what: &str, acc: fn(u8) -> Access| {
            for a in 0..3u8 {
                let ax = AXES[usize::from(a)];
                b.real_output(
                    format!("{name}.{ax}"),
                    vr + u32::from(a),
                    Some(unit),
                    format!("{what}, {ax}."),
                    acc(a),
                );
            }
        };
    vec3(&mut b, "com", 200, "m", "CoM position", Access::Com);
    vec3(&mut b, "comVel", 203, "m/s", "CoM velocity", Access::ComVel);
    vec3(&mut b, "comAcc", 206, "m/s2", "CoM acceleration", Access::ComAcc);
    vec3(
        &mut b,
        "zmp",
        209,
        "m",
        "Generated ZMP of the short-term trajectory (held over the next control cycle)",
        Access::Zmp,
    );
    vec3(
        &mut b,
        "feasibleZmp",
        230,
        "m",
        "Feasible ZMP realisable by the current contacts (QP force distribution; equals zmp when no QP was needed)",
        Access::FeasibleZmp,
    );
    vec3(
        &mut b,
        "plannedZmp",
        212,
        "m",
        "Planned ZMP (representative point of the plan)",
        Access::PlannedZmp,
    );
    for a in 0..2u8 {
        let ax = AXES[usize::from(a)];
        b.real_output(
            format!("omega.{ax}"),
            215 + u32::from(a),
            Some("1/s"),
            format!("Natural frequency omega of the virtual pendulum (eq. 18), {ax} axis."),
            Access::Omega(a),
        );
    }
    b.discrete_output(
        "phase".to_string(),
        220,
        VarType::Integer,
        "Current phase index (0-based).".to_string(),
        Access::Phase,
    );
    b.real_output(
        "phaseTimeLeft".to_string(),
        221,
        Some("s"),
        "Time left in the current phase (nominal end after adjustments).".to_string(),
        Access::PhaseTimeLeft,
    );
    b.real_output(
        "timingShift".to_string(),
        222,
        Some("s"),
        "Accumulated timing shift of the plan by the contact-timing adjustment (negative: ahead)."
            .to_string(),
        Access::TimingShift,
    );
    b.discrete_output(
        "missedContacts".to_string(),
        223,
        VarType::Integer,
        "Phases that ended at their maximum duration without the expected contact.".to_string(),
        Access::MissedContacts,
    );
    b.discrete_output(
        "qpStatus".to_string(),
        224,
        VarType::Integer,
        "Feasible-ZMP force distribution this cycle: 0 = not needed, 1 = solved, >= 2 = failure (previous solution kept).".to_string(),
        Access::QpStatus,
    );
    b.real_output(
        "computeTime".to_string(),
        225,
        Some("us"),
        "Wall-clock time spent in the control cycles of the last fmi2DoStep. The only non-deterministic output: excluded from reproducibility guarantees.".to_string(),
        Access::ComputeTime,
    );
    for l in Limb::ALL {
        let base = 300 + 50 * l.index() as u32;
        let n = l.fmi_name();
        let limb = l.plan_name().replace('_', " ");
        for a in 0..3u8 {
            let ax = AXES[usize::from(a)];
            b.real_output(
                format!("{n}.position.{ax}"),
                base + u32::from(a),
                Some("m"),
                format!("Reference position of the {limb} (contact position in contact, else swing trajectory), {ax}."),
                Access::LimbPosition(l, a),
            );
        }
        for a in 0..3u8 {
            let ax = AXES[usize::from(a)];
            b.real_output(
                format!("{n}.velocity.{ax}"),
                base + 3 + u32::from(a),
                Some("m/s"),
                format!("Reference velocity of the {limb}, {ax}."),
                Access::LimbVelocity(l, a),
            );
        }
        b.discrete_output(
            format!("{n}.inContact"),
            base + 6,
            VarType::Boolean,
            format!("The {limb} is in contact according to the (timing-adjusted) plan."),
            Access::InContact(l),
        );
        b.discrete_output(
            format!("{n}.contactDetected"),
            base + 7,
            VarType::Boolean,
            format!(
                "Contact of the {limb} detected from the measured wrench (equals inContact without sensing)."
            ),
            Access::ContactDetected(l),
        );
        for a in 0..3u8 {
            let ax = AXES[usize::from(a)];
            b.real_output(
                format!("{n}.ratio.{ax}"),
                base + 8 + u32::from(a),
                None,
                format!("Force distribution ratio alpha of the {limb} (eq. 12), {ax}."),
                Access::Ratio(l, a),
            );
        }
        for a in 0..3u8 {
            let ax = AXES[usize::from(a)];
            b.real_output(
                format!("{n}.force.{ax}"),
                base + 11 + u32::from(a),
                Some("N"),
                format!("Reference force of the {limb} (eq. 10-12, world frame), {ax}."),
                Access::Force(l, a),
            );
        }
        for a in 0..3u8 {
            let ax = AXES[usize::from(a)];
            b.real_output(
                format!("{n}.moment.{ax}"),
                base + 14 + u32::from(a),
                Some("N.m"),
                format!("Reference moment of the {limb} about its position (world frame), {ax}."),
                Access::Moment(l, a),
            );
        }
    }
    b.vars
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_well_formed() {
        let t = Table::from_variables(build_variables()).expect("table");
        // 17 parameters, 30 inputs, 26 scalar outputs + 4 limbs x 17.
        let count = |c| t.variables().iter().filter(|v| v.causality == c).count();
        assert_eq!(count(Causality::Parameter), 17);
        assert_eq!(count(Causality::Input), 30);
        assert_eq!(count(Causality::Output), 26 + 4 * 17);
        for v in t.variables() {
            assert_eq!(t.by_vr(v.vr).map(|x| &x.name), Some(&v.name));
            assert_eq!(t.by_access(v.access).map(|x| x.vr), Some(v.vr), "{}", v.name);
        }
    }

    #[test]
    fn core_field_names_map_to_fmi_names() {
        let t = Table::get();
        assert_eq!(
            t.fmi_name_of_core_field("short_term_poles[0]"),
            "shortTermPoles[1]"
        );
        assert_eq!(t.fmi_name_of_core_field("preview_steps"), "previewTime");
        assert_eq!(t.fmi_name_of_core_field("mass"), "mass");
        assert_eq!(t.fmi_name_of_core_field("unknown"), "unknown");
    }

    #[test]
    fn structured_names() {
        assert!(is_structured_name("leftFoot.force.z"));
        assert!(is_structured_name("shortTermPoles[1]"));
        assert!(!is_structured_name("shortTermPoles[0]"));
        assert!(!is_structured_name("a..b"));
        assert!(!is_structured_name("1a"));
        assert!(!is_structured_name("a b"));
        assert!(!is_structured_name("α"));
    }

    #[test]
    fn duplicates_are_rejected() {
        let mut v = build_variables();
        v[1].vr = v[0].vr;
        assert_eq!(Table::from_variables(v), Err(TableError::DuplicateVr(1)));
        let mut v = build_variables();
        v[1].name = v[0].name.clone();
        assert_eq!(
            Table::from_variables(v),
            Err(TableError::DuplicateName("mass".into()))
        );
    }
}
