//! THE variable table: the single source of truth of the FMU interface.
//!
//! Every FMI variable (or family of variables: the axes of a vector, the limbs) is ONE
//! [`Row`] below: name, value reference, unit, the core field it stands for, its binding
//! (a typed accessor of the parameter/input buffers or of the generator's [`Output`]) and
//! its description. Everything else follows from the row:
//!
//! * type and causality from the kind of [`Binding`]; `initial` from the causality;
//! * variability: a parameter is `fixed` exactly when the core refuses to change its field
//!   during a run ([`Params::is_fixed`], the list `Params::validate_change` checks), else
//!   `tunable`; Real inputs and outputs are `continuous`, other inputs and outputs `discrete`;
//! * start values: the binding read on the start buffers ([`ParamValues::initial`], i.e.
//!   [`Params::default`], and zero inputs), so the core and the FMU cannot disagree;
//! * the get/set dispatch of `instance` calls the binding; the core's errors are
//!   mapped to FMI names through the rows' core fields ([`Table::fmi_name_of_core_field`]).
//!
//! `modelDescription.xml`, `documentation/index.html` and the GUID are generated from
//! [`Table::get`] (`model_description`).
//!
//! Names and descriptions are templates filled per element: `{axis}` (x, y, z), `{n}`
//! (1-based element), `{i}` (0-based element), and in per-limb rows `{limb}` (`leftFoot`),
//! `{limb_plan}` (`left_foot`) and `{limb_text}` (`left foot`).
//!
//! Adding a tunable Real parameter: the field, its default and its check in the core's
//! `Params` (`params.rs`); the field in [`ParamValues`] and its two conversions
//! (`from_params`, `to_params`: the compiler points to both); one `param(…)` row below; then
//! `cargo run -p fmu-build -- --model-description-only` (new GUID) and a new
//! [`super::snapshot::VERSION`] (the FMU state layout grows).
//!
//! Value references are assigned in blocks (parameters from 1, inputs from 100, outputs
//! from 200, per-limb outputs from 300 + 50·limb) so that they differ from the 1-based
//! ModelVariables positions used by `ModelStructure`.

use super::buffers::{Inputs, ParamValues};
use super::encoding::qp_status_code;
use super::plan_source;
use crate::generator::limb::Limb;
use crate::generator::params::{self, Params, Range};
use crate::generator::Output;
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

/// The element of a row family a variable addresses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct At {
    /// Limb index ([`Limb::index`]; 0 outside per-limb rows).
    pub limb: usize,
    /// Element: the axis (0 = x, 1 = y, 2 = z) or the 0-based position in a vector.
    pub i: usize,
}

/// What a variable is bound to; the get/set dispatch only calls these accessors.
#[derive(Clone, Copy, Debug)]
pub enum Binding {
    /// Real parameter: its slot in the parameter buffer.
    RealParam(fn(&mut ParamValues, At) -> &mut f64),
    /// Integer parameter: its slot in the parameter buffer.
    IntegerParam(fn(&mut ParamValues, At) -> &mut i32),
    /// Boolean parameter that only enters the per-cycle input: set at once, no conversion,
    /// no rebuild of the generator.
    StepSwitch(fn(&mut ParamValues, At) -> &mut bool),
    /// Boolean parameter of the core: its slot in the parameter buffer.
    BooleanParam(fn(&mut ParamValues, At) -> &mut bool),
    /// The `plan` String parameter (see [`plan_source`]).
    Plan,
    /// Real input: its slot in the input buffer.
    RealInput(fn(&mut Inputs, At) -> &mut f64),
    /// Integer input: its slot in the input buffer.
    IntegerInput(fn(&mut Inputs, At) -> &mut i32),
    /// Real output of the generator.
    RealOutput(fn(&Output, At) -> f64),
    /// Integer output of the generator.
    IntegerOutput(fn(&Output, At) -> i32),
    /// Boolean output of the generator.
    BooleanOutput(fn(&Output, At) -> bool),
    /// Wall-clock time of the last `fmi2DoStep` (kept by the instance, not the generator).
    ComputeTime,
    /// Largest wall-clock time of one `fmi2DoStep` since instantiation or reset.
    ComputeTimeMax,
}

impl PartialEq for Binding {
    fn eq(&self, other: &Self) -> bool {
        use std::ptr::fn_addr_eq as same;
        match (*self, *other) {
            (Binding::RealParam(a), Binding::RealParam(b)) => same(a, b),
            (Binding::IntegerParam(a), Binding::IntegerParam(b)) => same(a, b),
            (Binding::StepSwitch(a), Binding::StepSwitch(b)) => same(a, b),
            (Binding::BooleanParam(a), Binding::BooleanParam(b)) => same(a, b),
            (Binding::IntegerInput(a), Binding::IntegerInput(b)) => same(a, b),
            (Binding::RealInput(a), Binding::RealInput(b)) => same(a, b),
            (Binding::RealOutput(a), Binding::RealOutput(b)) => same(a, b),
            (Binding::IntegerOutput(a), Binding::IntegerOutput(b)) => same(a, b),
            (Binding::BooleanOutput(a), Binding::BooleanOutput(b)) => same(a, b),
            (Binding::Plan, Binding::Plan)
            | (Binding::ComputeTime, Binding::ComputeTime)
            | (Binding::ComputeTimeMax, Binding::ComputeTimeMax) => true,
            _ => false,
        }
    }
}

impl Binding {
    /// The FMI type of a variable with this binding.
    pub const fn ty(self) -> VarType {
        match self {
            Binding::RealParam(_)
            | Binding::RealInput(_)
            | Binding::RealOutput(_)
            | Binding::ComputeTime
            | Binding::ComputeTimeMax => VarType::Real,
            Binding::IntegerParam(_) | Binding::IntegerInput(_) | Binding::IntegerOutput(_) => {
                VarType::Integer
            }
            Binding::StepSwitch(_) | Binding::BooleanParam(_) | Binding::BooleanOutput(_) => VarType::Boolean,
            Binding::Plan => VarType::String,
        }
    }

    /// The causality of a variable with this binding.
    pub const fn causality(self) -> Causality {
        match self {
            Binding::RealParam(_)
            | Binding::IntegerParam(_)
            | Binding::StepSwitch(_)
            | Binding::BooleanParam(_)
            | Binding::Plan => Causality::Parameter,
            Binding::RealInput(_) | Binding::IntegerInput(_) => Causality::Input,
            Binding::RealOutput(_)
            | Binding::IntegerOutput(_)
            | Binding::BooleanOutput(_)
            | Binding::ComputeTime
            | Binding::ComputeTimeMax => Causality::Output,
        }
    }

    /// The start value: the binding read on the start buffers (none for outputs).
    fn start(self, at: At) -> Option<Start> {
        let (mut p, mut i) = (ParamValues::initial(), Inputs::default());
        Some(match self {
            Binding::RealParam(slot) => Start::Real(*slot(&mut p, at)),
            Binding::IntegerParam(slot) => Start::Integer(*slot(&mut p, at)),
            Binding::StepSwitch(slot) | Binding::BooleanParam(slot) => Start::Boolean(*slot(&mut p, at)),
            Binding::Plan => Start::String(plan_source::START.to_string()),
            Binding::RealInput(slot) => Start::Real(*slot(&mut i, at)),
            Binding::IntegerInput(slot) => Start::Integer(*slot(&mut i, at)),
            _ => return None,
        })
    }
}

/// One row of the table: one variable, or one family of them (see the module doc).
#[derive(Clone, Copy, Debug)]
pub struct Row {
    /// Name template.
    pub name: &'static str,
    /// Value reference of the first element (of the first limb in per-limb rows).
    pub vr: u32,
    /// Number of elements (x, y, z or 1-based numbers); 1 for a scalar.
    pub len: usize,
    /// Unit from [`UNITS`] (Real only).
    pub unit: Option<&'static str>,
    /// Template of the core's name of the field (parameters and inputs): the name the
    /// core's errors use.
    pub core: Option<&'static str>,
    /// The binding.
    pub binding: Binding,
    /// Description template.
    pub description: &'static str,
    /// The core's constant range of the field, when it has one (the closed ends become the
    /// `min`/`max` attributes).
    pub range: Option<Range>,
}

impl Row {
    const fn new(
        name: &'static str,
        vr: u32,
        unit: Option<&'static str>,
        core: Option<&'static str>,
        binding: Binding,
        description: &'static str,
    ) -> Row {
        Row {
            name,
            vr,
            len: 1,
            unit,
            core,
            binding,
            description,
            range: None,
        }
    }

    /// The same row with the core's constant range of its field.
    const fn range(self, range: Range) -> Row {
        Row {
            range: Some(range),
            ..self
        }
    }

    /// The same row for `len` elements (VR, VR + 1, …).
    const fn times(self, len: usize) -> Row {
        Row { len, ..self }
    }

    /// The same row for the axes x, y, z.
    const fn xyz(self) -> Row {
        self.times(3)
    }
}

/// A Real parameter bound to the core field `core`.
const fn param(
    name: &'static str,
    vr: u32,
    unit: Option<&'static str>,
    core: &'static str,
    slot: fn(&mut ParamValues, At) -> &mut f64,
    description: &'static str,
) -> Row {
    Row::new(name, vr, unit, Some(core), Binding::RealParam(slot), description)
}

/// An Integer parameter bound to the core field `core`.
const fn integer_param(
    name: &'static str,
    vr: u32,
    core: &'static str,
    slot: fn(&mut ParamValues, At) -> &mut i32,
    description: &'static str,
) -> Row {
    Row::new(
        name,
        vr,
        None,
        Some(core),
        Binding::IntegerParam(slot),
        description,
    )
}

/// A Real input bound to the core field `core`.
const fn input(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    core: &'static str,
    slot: fn(&mut Inputs, At) -> &mut f64,
    description: &'static str,
) -> Row {
    Row::new(
        name,
        vr,
        Some(unit),
        Some(core),
        Binding::RealInput(slot),
        description,
    )
}

/// A Real output.
const fn output(
    name: &'static str,
    vr: u32,
    unit: Option<&'static str>,
    get: fn(&Output, At) -> f64,
    description: &'static str,
) -> Row {
    Row::new(name, vr, unit, None, Binding::RealOutput(get), description)
}

/// An Integer output.
const fn integer_output(
    name: &'static str,
    vr: u32,
    get: fn(&Output, At) -> i32,
    description: &'static str,
) -> Row {
    Row::new(name, vr, None, None, Binding::IntegerOutput(get), description)
}

/// A Boolean output.
const fn boolean_output(
    name: &'static str,
    vr: u32,
    get: fn(&Output, At) -> bool,
    description: &'static str,
) -> Row {
    Row::new(name, vr, None, None, Binding::BooleanOutput(get), description)
}

/// A count as an FMI Integer (saturating; the counts never get near `i32::MAX`).
fn count(n: impl TryInto<i32>) -> i32 {
    n.try_into().unwrap_or(i32::MAX)
}

// ---- THE ROWS ----------------------------------------------------------------------------

/// Parameters (VR 1..).
const PARAMETERS: &[Row] = &[
    param("mass", 1, Some("kg"), "mass", |p, _| &mut p.mass, "Total robot mass m, 1 to 1000 kg (fixed).")
        .range(params::MASS_RANGE),
    param("gravity", 2, Some("m/s2"), "gravity", |p, _| &mut p.gravity, "Gravity g, 1 to 30 m/s2 (fixed).")
        .range(params::GRAVITY_RANGE),
    param(
        "dt",
        3,
        Some("s"),
        "dt",
        |p, _| &mut p.dt,
        "Control period DeltaT of the internal control cycles, in (0, 0.1] s (fixed); cycles run on the grid startTime + k*dt.",
    )
    .range(params::DT_RANGE),
    param(
        "previewTime",
        4,
        Some("s"),
        "preview_steps",
        |p, _| &mut p.preview_time,
        "Preview time T_p = F*dt of the long-term window (fixed): an integer multiple of dt, 2 to 100000 periods.",
    ),
    param(
        "shortTermPoles[{n}]",
        5,
        None,
        "short_term_poles[{i}]",
        |p, at| &mut p.short_term_poles[at.i],
        "Closed-loop eigenvalue {n} of the short-term tracking (eq. 26), in [0, 1); the two larger ones in [exp(-dt/0.05 s), exp(-dt/2 s)], a tracking time constant of 50 ms to 2 s (tunable).",
    )
    // No min/max attributes: the range of the two larger poles depends on `dt`.
    .times(3),
    param(
        "sigma.{axis}",
        8,
        Some("N.m"),
        "sigma[{i}]",
        |p, at| &mut p.sigma[at.i],
        "Constant moment term sigma_{axis} of eq. 14-16 (sigma = -dL/dt + internal-force and contact moments, eq. 15), |sigma| <= 0.5 m * mass * gravity; it shifts the representative point u of eq. 17; the limb wrenches keep dL/dt = 0 (tunable).",
    )
    .times(2),
    param(
        "minPendulumHeight",
        10,
        Some("m"),
        "min_pendulum_height",
        |p, _| &mut p.min_pendulum_height,
        "Smallest accepted virtual pendulum height z_G - sum(alpha p_z) of eq. 18, 0.01 to 1 m (fixed).",
    )
    .range(params::MIN_PENDULUM_HEIGHT_RANGE),
    param(
        "contactThreshold",
        11,
        Some("N"),
        "contact_threshold",
        |p, _| &mut p.contact_threshold,
        "Normal force above which a limb counts as in contact, > 0 and at most mass * gravity (tunable).",
    ),
    integer_param(
        "contactDebounce",
        12,
        "contact_debounce",
        |p, _| &mut p.contact_debounce,
        "Consecutive control cycles above contactThreshold that confirm a contact, 0 to 1000; a landing is taken at the first of them (tunable).",
    )
    .range(Range::closed(0.0, params::CONTACT_DEBOUNCE_MAX as f64)),
    param(
        "timingMargin",
        13,
        Some("s"),
        "timing_margin",
        |p, _| &mut p.timing_margin,
        "Largest shortening or extension of a phase by the contact-timing adjustment, 0 to 2 s (tunable).",
    )
    .range(params::TIMING_MARGIN_RANGE),
    param(
        "landingSpeed",
        14,
        Some("m/s"),
        "landing_speed",
        |p, _| &mut p.landing_speed,
        "Speed of the swing limb along the surface normal during the acceptable landing time, 0.01 to 2 m/s (tunable).",
    )
    .range(params::LANDING_SPEED_RANGE),
    param(
        "friction",
        15,
        None,
        "friction",
        |p, _| &mut p.friction,
        "Friction coefficient mu of the friction pyramids, 0.05 to 2; contact slopes up to atan(mu) are accepted (tunable).",
    )
    .range(params::FRICTION_RANGE),
    Row::new(
        "contactSensing",
        16,
        None,
        None,
        Binding::StepSwitch(|p, _| &mut p.contact_sensing),
        "true: detect contacts from the measured wrench inputs; false: ignore them and assume every contact happens as planned (tunable).",
    ),
    Row::new(
        "measuredPositionsConnected",
        18,
        None,
        None,
        Binding::StepSwitch(|p, _| &mut p.positions_connected),
        "true: the <limb>.measured.position inputs carry the plant's limb positions, and a landed contact and the CoM-height correction use the measured position at the onset of the contact; false: the limb's reference position (tunable).",
    ),
    Row::new(
        "plan",
        17,
        None,
        None,
        Binding::Plan,
        "Contact plan: the TOML text itself when the value contains a line break, else a path or file: URI of a plan file (a regular file of at most 16 MiB); empty = resources/default_plan.toml. Setting it between steps replans online; on error the old plan keeps running (tunable).",
    ),
];

/// Measured wrench inputs, per limb (VR 100 + 6·limb).
const MEASURED_WRENCH: &[Row] = &[
    input(
        "{limb}.measured.force.{axis}",
        100,
        "N",
        "{limb_plan}.force.{axis}",
        |u, at| &mut u.force[at.limb][at.i],
        "Measured contact force of the {limb_text} (world frame), {axis}; any finite value (a normal force at most contactThreshold, pulling included, is no contact).",
    )
    .xyz(),
    input(
        "{limb}.measured.moment.{axis}",
        103,
        "N.m",
        "{limb_plan}.moment.{axis}",
        |u, at| &mut u.moment[at.limb][at.i],
        "Measured contact moment of the {limb_text} about its contact position (world frame), {axis}; any finite value.",
    )
    .xyz(),
];

/// Measured limb positions, per limb (VR 130 + 3·limb).
const MEASURED_POSITION: &[Row] = &[input(
    "{limb}.measured.position.{axis}",
    130,
    "m",
    "{limb_plan}.position.{axis}",
    |u, at| &mut u.position[at.limb][at.i],
    "Measured position of the {limb_text} (world frame, the plant's forward kinematics; the point its measured wrench is about), {axis}; any finite value, used when measuredPositionsConnected (a landing correction is clamped to 0.2 m along the contact normal).",
)
.xyz()];

/// Online modification inputs (VR 124..).
const MODIFICATION: &[Row] = &[
    input(
        "modification.nextLandingOffset.{axis}",
        124,
        "m",
        "next_landing_offset.{axis}",
        |u, at| &mut u.landing_offset[at.i],
        "Offset added to the position of the next landing, {axis} (absolute offset from the loaded plan; clamped to a horizontal norm of 0.5 m and |z| <= 0.3 m).",
    )
    .xyz(),
    input(
        "modification.currentDurationChange",
        127,
        "s",
        "current_duration_change",
        |u, _| &mut u.current_duration_change,
        "Change of the current phase's duration, any finite value (the duration is clamped to the phase's min/max).",
    ),
    input(
        "modification.nextDurationChange",
        128,
        "s",
        "next_duration_change",
        |u, _| &mut u.next_duration_change,
        "Change of the next phase's duration, any finite value (the duration is clamped to the phase's min/max).",
    ),
    input(
        "modification.comHeightOffset",
        129,
        "m",
        "com_height_offset",
        |u, _| &mut u.com_height_offset,
        "Offset added to every CoM height waypoint from now on, at most +0.5 m and down to the offset that makes the plan's lowest virtual pendulum minPendulumHeight tall (refused outside).",
    ),
];

/// Outputs (VR 200..).
const OUTPUTS: &[Row] = &[
    output("com.{axis}", 200, Some("m"), |o, at| o.com[at.i], "CoM position, {axis}.").xyz(),
    output("comVel.{axis}", 203, Some("m/s"), |o, at| o.com_vel[at.i], "CoM velocity, {axis}.").xyz(),
    output("comAcc.{axis}", 206, Some("m/s2"), |o, at| o.com_acc[at.i], "CoM acceleration, {axis}.").xyz(),
    output(
        "zmp.{axis}",
        209,
        Some("m"),
        |o, at| o.zmp[at.i],
        "Generated ZMP of the short-term trajectory (held over the next control cycle), {axis}.",
    )
    .xyz(),
    output(
        "feasibleZmp.{axis}",
        230,
        Some("m"),
        |o, at| o.feasible_zmp[at.i],
        "Feasible ZMP realisable by the current contacts (QP force distribution; equals zmp when no QP was needed), {axis}.",
    )
    .xyz(),
    output(
        "plannedZmp.{axis}",
        212,
        Some("m"),
        |o, at| o.planned_zmp[at.i],
        "Planned ZMP (representative point of the plan), {axis}.",
    )
    .xyz(),
    output(
        "omega.{axis}",
        215,
        Some("1/s"),
        |o, at| o.omega[at.i],
        "Natural frequency omega of the virtual pendulum (eq. 18), {axis} axis.",
    )
    .times(2),
    integer_output("phase", 220, |o, _| count(o.phase), "Current phase index (0-based)."),
    output(
        "phaseStart",
        227,
        Some("s"),
        |o, _| o.phase_start,
        "When the current phase began, after the contact-timing adjustment: a landing is taken at the first sample of its (debounced) contact, so the phase index changes contactDebounce - 1 cycles after this time.",
    ),
    output(
        "phaseTimeLeft",
        221,
        Some("s"),
        |o, _| o.phase_time_left,
        "Time left in the current phase (nominal end after adjustments).",
    ),
    output(
        "timingShift",
        222,
        Some("s"),
        |o, _| o.timing_shift,
        "Accumulated timing shift of the plan by the contact-timing adjustment (negative: ahead).",
    ),
    integer_output(
        "missedContacts",
        223,
        |o, _| count(o.missed_contacts),
        "Phases that ended at their maximum duration without the expected contact.",
    ),
    integer_output(
        "qpStatus",
        224,
        |o, _| qp_status_code(&o.qp_status),
        "Feasible-ZMP force distribution this cycle: 0 = not needed, 1 = solved, >= 2 = failure (previous solution kept).",
    ),
    integer_output(
        "qpFallbacks",
        228,
        |o, _| count(o.qp_fallbacks),
        "QPs of the feasible-ZMP force distribution solved by the clarabel fallback since initialization (the warm-started active-set method did not converge or met a singular working set).",
    ),
    Row::new(
        "computeTime",
        225,
        Some("us"),
        None,
        Binding::ComputeTime,
        "Wall-clock time spent in the control cycles of the last fmi2DoStep. Non-deterministic (with computeTimeMax the only such outputs): excluded from reproducibility guarantees and from FMU states.",
    ),
    Row::new(
        "computeTimeMax",
        226,
        Some("us"),
        None,
        Binding::ComputeTimeMax,
        "Largest computeTime of one fmi2DoStep since instantiation or fmi2Reset (the worst case seen). Non-deterministic; not part of FMU states.",
    ),
];

/// Outputs per limb (VR 300 + 50·limb).
const LIMB_OUTPUTS: &[Row] = &[
    output(
        "{limb}.position.{axis}",
        300,
        Some("m"),
        |o, at| o.limbs[at.limb].position[at.i],
        "Reference position of the {limb_text} (contact position in contact, else swing trajectory), {axis}.",
    )
    .xyz(),
    output(
        "{limb}.velocity.{axis}",
        303,
        Some("m/s"),
        |o, at| o.limbs[at.limb].velocity[at.i],
        "Reference velocity of the {limb_text}, {axis}.",
    )
    .xyz(),
    boolean_output(
        "{limb}.inContact",
        306,
        |o, at| o.limbs[at.limb].in_contact,
        "The {limb_text} is in contact according to the (timing-adjusted) plan.",
    ),
    boolean_output(
        "{limb}.contactDetected",
        307,
        |o, at| o.limbs[at.limb].contact_detected,
        "Contact of the {limb_text} detected from the measured wrench (equals inContact without sensing).",
    ),
    output(
        "{limb}.ratio.{axis}",
        308,
        None,
        |o, at| o.limbs[at.limb].ratio[at.i],
        "Force distribution ratio alpha of the {limb_text} (eq. 12), {axis}.",
    )
    .xyz(),
    output(
        "{limb}.force.{axis}",
        311,
        Some("N"),
        |o, at| o.limbs[at.limb].wrench.force[at.i],
        "Reference force of the {limb_text} (eq. 10-12, world frame), {axis}.",
    )
    .xyz(),
    output(
        "{limb}.moment.{axis}",
        314,
        Some("N.m"),
        |o, at| o.limbs[at.limb].wrench.moment[at.i],
        "Reference moment of the {limb_text} about its position (world frame), {axis}.",
    )
    .xyz(),
];

// ---- steerable walking (issue 12) ----------------------------------------------------

/// Parameters of the footstep generator (VR 40..).
const COMMAND_PARAMETERS: &[Row] = &[
    integer_param(
        "command.gait",
        40,
        "footsteps.gait",
        |p, _| &mut p.gait,
        "Gait of the footsteps generated from velocity commands: 0 biped, 1 quadruped trot (diagonal pairs foot + opposite hand, two-limb support 0.6/0.4, four-limb support 0.3/0.2) with the plan's hand contacts; a change applies from the next step boundary (tunable).",
    ),
    param(
        "gait.singleSupport",
        41,
        Some("s"),
        "footsteps.single_support",
        |p, _| &mut p.single_support,
        "Nominal single-support duration of a generated biped step, 0.2 to 3 s (tunable).",
    ),
    param(
        "gait.doubleSupport",
        42,
        Some("s"),
        "footsteps.double_support",
        |p, _| &mut p.double_support,
        "Nominal double-support duration of a generated biped step, 0.05 to 3 s (tunable).",
    ),
    param(
        "gait.trotTwoLimbSupport",
        43,
        Some("s"),
        "footsteps.trot_two_limb",
        |p, _| &mut p.trot_two_limb,
        "Nominal two-limb support duration of a generated trot step, 0.2 to 3 s (tunable).",
    ),
    param(
        "gait.trotFourLimbSupport",
        44,
        Some("s"),
        "footsteps.trot_four_limb",
        |p, _| &mut p.trot_four_limb,
        "Nominal four-limb support duration of a generated trot step, 0.05 to 3 s (tunable).",
    ),
    param(
        "step.width",
        45,
        Some("m"),
        "footsteps.step_width",
        |p, _| &mut p.step_width,
        "Nominal step width: lateral distance of the feet's centres in a generated stance, 0.05 to 1 m (tunable).",
    ),
    param(
        "step.maxForward",
        46,
        Some("m"),
        "footsteps.max_forward",
        |p, _| &mut p.max_forward,
        "Largest forward displacement of the base per generated step, 0 to 1 m; command.velocity.x is clamped to it over the step duration (tunable).",
    ),
    param(
        "step.maxBackward",
        47,
        Some("m"),
        "footsteps.max_backward",
        |p, _| &mut p.max_backward,
        "Largest backward displacement of the base per generated step, 0 to 1 m (tunable).",
    ),
    param(
        "step.maxSideways",
        48,
        Some("m"),
        "footsteps.max_sideways",
        |p, _| &mut p.max_sideways,
        "Largest sideways displacement of the base per generated step, 0 to 0.5 m (tunable).",
    ),
    param(
        "step.maxTurn",
        49,
        Some("rad"),
        "footsteps.max_turn",
        |p, _| &mut p.max_turn,
        "Largest turn of the base per generated step, 0 to 1.5 rad; command.yawRate is clamped to it over the step duration (tunable).",
    ),
    param(
        "step.minSeparation",
        50,
        Some("m"),
        "footsteps.min_separation",
        |p, _| &mut p.min_separation,
        "Smallest lateral distance of a landing foot's centre from the standing foot's, in the standing foot's frame, 0 to 1 m (above step.width it widens every stance; the soles are kept disjoint too) (tunable).",
    ),
    Row::new(
        "idleLimbsFollowBase",
        51,
        None,
        Some("footsteps.idle_follow_base"),
        Binding::BooleanParam(|p, _| &mut p.idle_follow_base),
        "true: in plan mode too, a limb without a pending landing follows its idlePose relative to the base (always so while walking by command); false: it parks 0.1 m above its last or next contact (tunable).",
    ),
];

/// Idle poses per limb (VR 60 + 3·limb).
const IDLE_POSE: &[Row] = &[param(
    "{limb}.idlePose.{axis}",
    60,
    Some("m"),
    "footsteps.idle_pose.{limb_plan}.{axis}",
    |p, at| &mut p.idle_pose[at.limb][at.i],
    "Pose of the {limb_text} relative to the base when it has no pending landing (base frame: origin at the CoM, x along base.yaw, z up), {axis}, -2 to 2 m (tunable).",
)
.xyz()];

/// Velocity-command inputs (VR 150..).
const COMMAND_INPUTS: &[Row] = &[
    Row::new(
        "command.mode",
        150,
        None,
        Some("command.mode"),
        Binding::IntegerInput(|u, _| &mut u.command_mode),
        "0 follow the plan (default); 1 walk by the velocity command (footsteps generated on a receding horizon); 2 stop: finish the current step, close the feet and stand. A switch takes effect at the next step boundary that can still be changed; any other value is refused and the previous command stays in force.",
    ),
    input(
        "command.velocity.{axis}",
        151,
        "m/s",
        "command.velocity.{axis}",
        |u, at| &mut u.command_velocity[at.i],
        "Commanded base velocity in the base frame (x forward along base.yaw, y left), {axis}; clamped to the step limits over the step duration (reported once); a non-finite value is refused.",
    )
    .times(2),
    input(
        "command.yawRate",
        153,
        "rad/s",
        "command.yawRate",
        |u, _| &mut u.command_yaw_rate,
        "Commanded base yaw rate (positive: turning left); clamped to step.maxTurn over the step duration; a non-finite value is refused.",
    ),
];

/// Base yaw outputs (VR 240..).
const BASE_OUTPUTS: &[Row] = &[
    output(
        "base.yaw",
        240,
        Some("rad"),
        |o, _| o.base_yaw,
        "Base (waist) yaw reference: the mean of the two feet's yaws (unwrapped, continuous through turns; the swing foot's yaw follows a cubic time law).",
    ),
    output(
        "base.yawRate",
        241,
        Some("rad/s"),
        |o, _| o.base_yaw_rate,
        "Rate of base.yaw.",
    ),
];

/// Orientation outputs per limb (VR 320 + 50·limb).
const LIMB_ORIENTATION: &[Row] = &[
    output(
        "{limb}.orientation.{quat}",
        320,
        None,
        |o, at| o.limbs[at.limb].orientation[at.i],
        "Reference orientation of the {limb_text} (limb frame to world) as a unit quaternion, {quat}: the contact's (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach.",
    )
    .times(4),
    output(
        "{limb}.angularVelocity.{axis}",
        324,
        Some("rad/s"),
        |o, at| o.limbs[at.limb].angular_velocity[at.i],
        "Reference angular velocity of the {limb_text} (world frame), {axis}; zero at lift-off and landing.",
    )
    .xyz(),
];

/// A block of rows in ModelVariables order.
#[derive(Clone, Copy, Debug)]
pub enum Block {
    /// Rows as they are.
    Rows(&'static [Row]),
    /// Rows repeated for every limb (limb-major), value references `vr + stride·limb`.
    PerLimb {
        /// VR distance between limbs.
        stride: u32,
        /// The rows of one limb.
        rows: &'static [Row],
    },
}

/// The whole interface, in ModelVariables order.
pub const BLOCKS: &[Block] = &[
    Block::Rows(PARAMETERS),
    Block::PerLimb {
        stride: 6,
        rows: MEASURED_WRENCH,
    },
    Block::Rows(MODIFICATION),
    Block::PerLimb {
        stride: 3,
        rows: MEASURED_POSITION,
    },
    Block::Rows(OUTPUTS),
    Block::PerLimb {
        stride: 50,
        rows: LIMB_OUTPUTS,
    },
    Block::Rows(COMMAND_PARAMETERS),
    Block::PerLimb {
        stride: 3,
        rows: IDLE_POSE,
    },
    Block::Rows(COMMAND_INPUTS),
    Block::Rows(BASE_OUTPUTS),
    Block::PerLimb {
        stride: 50,
        rows: LIMB_ORIENTATION,
    },
];

// ---- variables, expanded from the rows -------------------------------------------------

/// One FMI variable (one element of a [`Row`]).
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
    pub binding: Binding,
    /// The element of the row this variable is (the binding's argument).
    pub at: At,
    /// The core's name of the field (parameters and inputs bound to the core).
    pub core_field: Option<String>,
    /// The core's constant range of the field (`min`/`max` attributes of its closed ends).
    pub range: Option<Range>,
}

const AXES: [&str; 3] = ["x", "y", "z"];
const QUATERNION: [&str; 4] = ["w", "x", "y", "z"];

/// Fill a name or description template (see the module doc).
fn fill(template: &str, limb: Option<Limb>, i: usize) -> String {
    let mut s = template
        .replace("{axis}", AXES.get(i).copied().unwrap_or("?"))
        .replace("{quat}", QUATERNION.get(i).copied().unwrap_or("?"))
        .replace("{n}", &(i + 1).to_string())
        .replace("{i}", &i.to_string());
    if let Some(l) = limb {
        s = s
            .replace("{limb}", l.fmi_name())
            .replace("{limb_plan}", l.plan_name())
            .replace("{limb_text}", &l.plan_name().replace('_', " "));
    }
    s
}

impl Row {
    /// The variables of this row (of one limb in per-limb rows), VR offset `vr_offset`.
    fn variables(&self, limb: Option<Limb>, vr_offset: u32) -> impl Iterator<Item = Variable> + '_ {
        (0..self.len).map(move |i| {
            let at = At {
                limb: limb.map_or(0, Limb::index),
                i,
            };
            let b = self.binding;
            let core_field = self.core.map(|c| fill(c, limb, i));
            let variability = match (b.causality(), b.ty(), &core_field) {
                (Causality::Parameter, _, Some(f)) if Params::is_fixed(f) => Variability::Fixed,
                (Causality::Parameter, _, _) => Variability::Tunable,
                (Causality::Input | Causality::Output, VarType::Real, _) => Variability::Continuous,
                // FMI 2.0: only Real variables are continuous.
                (Causality::Input | Causality::Output, _, _) => Variability::Discrete,
            };
            Variable {
                name: fill(self.name, limb, i),
                vr: self.vr + vr_offset + i as u32,
                ty: b.ty(),
                causality: b.causality(),
                variability,
                initial: match b.causality() {
                    Causality::Parameter => Some(Initial::Exact),
                    Causality::Input => None,
                    Causality::Output => Some(Initial::Calculated),
                },
                start: b.start(at),
                unit: self.unit,
                description: fill(self.description, limb, i),
                binding: b,
                at,
                core_field,
                range: self.range,
            }
        })
    }
}

/// Build the variable list of this FMU (in ModelVariables order) from [`BLOCKS`].
pub fn build_variables() -> Vec<Variable> {
    let mut vars = Vec::with_capacity(160);
    for block in BLOCKS {
        match *block {
            Block::Rows(rows) => rows.iter().for_each(|r| vars.extend(r.variables(None, 0))),
            Block::PerLimb { stride, rows } => {
                for l in Limb::ALL {
                    let offset = stride * l.index() as u32;
                    rows.iter()
                        .for_each(|r| vars.extend(r.variables(Some(l), offset)));
                }
            }
        }
    }
    vars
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
pub const UNITS: [Unit; 11] = [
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
    // Angles are dimensionless in SI.
    Unit {
        name: "rad",
        kg: 0,
        m: 0,
        s: 0,
        factor: 1.0,
    },
    Unit {
        name: "rad/s",
        kg: 0,
        m: 0,
        s: -1,
        factor: 1.0,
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

    /// The variable with FMI name `name`.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.vars.iter().find(|v| v.name == name)
    }

    /// FMI name of the variable bound to the field the core calls `field` (e.g.
    /// `short_term_poles[0]` → `shortTermPoles[1]`, `left_foot.force.z` →
    /// `leftFoot.measured.force.z`); `field` itself when no row binds it.
    pub fn fmi_name_of_core_field<'a>(&'a self, field: &'a str) -> &'a str {
        self.vars
            .iter()
            .find(|v| v.core_field.as_deref() == Some(field))
            .map_or(field, |v| v.name.as_str())
    }

    /// FMI name of the `plan` parameter.
    pub fn plan_name(&self) -> &str {
        self.vars
            .iter()
            .find(|v| v.binding == Binding::Plan)
            .map_or("plan", |v| v.name.as_str())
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_well_formed() {
        let t = Table::from_variables(build_variables()).expect("table");
        // 18 + 12 footstep + 4 x 3 idle-pose parameters, 30 + 12 + 4 command inputs, 29 + 2
        // base-yaw scalar outputs + 4 limbs x (17 + 7 orientation).
        let count = |c| t.variables().iter().filter(|v| v.causality == c).count();
        assert_eq!(count(Causality::Parameter), 18 + 12 + 12);
        assert_eq!(count(Causality::Input), 42 + 4);
        assert_eq!(count(Causality::Output), 29 + 2 + 4 * (17 + 7));
        for v in t.variables() {
            assert_eq!(t.by_vr(v.vr).map(|x| &x.name), Some(&v.name));
            assert_eq!(t.by_name(&v.name).map(|x| x.vr), Some(v.vr), "{}", v.name);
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
        assert_eq!(
            t.fmi_name_of_core_field("right_hand.moment.y"),
            "rightHand.measured.moment.y"
        );
        assert_eq!(t.plan_name(), "plan");
    }

    #[test]
    fn a_parameter_is_fixed_exactly_when_the_core_refuses_changing_its_field() {
        let t = Table::get();
        let base = ParamValues::initial();
        let core = base.to_params().unwrap();
        for v in t
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
        {
            // A valid change of this parameter alone: does the core refuse it during a run?
            let mut p = base;
            match v.binding {
                Binding::RealParam(slot) => {
                    // The first of a few changes the core's ranges accept.
                    let x0 = *slot(&mut p, v.at);
                    for k in [0.5, 0.9, 0.99] {
                        *slot(&mut p, v.at) = if x0 == 0.0 { k } else { x0 * k };
                        if p.to_params().is_ok() {
                            break;
                        }
                    }
                }
                Binding::IntegerParam(slot) => *slot(&mut p, v.at) += 1,
                Binding::BooleanParam(slot) => {
                    let x = slot(&mut p, v.at);
                    *x = !*x;
                }
                Binding::StepSwitch(_) | Binding::Plan => {
                    assert_eq!(v.variability, Variability::Tunable, "{}", v.name);
                    assert!(v.core_field.is_none(), "{} is not a core parameter", v.name);
                    continue;
                }
                other => panic!("{}: {other:?} is not a parameter binding", v.name),
            }
            let changed = p.to_params().unwrap();
            assert_ne!(changed, core, "{}", v.name);
            let refused = matches!(
                core.validate_change(&changed),
                Err(crate::generator::params::ParamError::Fixed { .. })
            );
            assert_eq!(v.variability == Variability::Fixed, refused, "{}", v.name);
            // The description says the same.
            let says = if refused { "(fixed)" } else { "(tunable)" };
            assert!(v.description.contains(says), "{}: {}", v.name, v.description);
        }
    }

    #[test]
    fn every_parameter_and_input_has_a_slot_of_its_own() {
        let t = Table::get();
        let (mut p, mut u) = (ParamValues::initial(), Inputs::default());
        // Write 1, 2, 3, … through every binding, then read all back: two variables on
        // one slot would read the later value.
        let mut k = 0.0;
        let mut write = |v: &Variable, p: &mut ParamValues, u: &mut Inputs| {
            k += 1.0;
            match v.binding {
                Binding::RealParam(s) => *s(p, v.at) = k,
                Binding::IntegerParam(s) => *s(p, v.at) = k as i32,
                Binding::RealInput(s) => *s(u, v.at) = k,
                Binding::IntegerInput(s) => *s(u, v.at) = k as i32,
                _ => k -= 1.0,
            }
        };
        t.variables().iter().for_each(|v| write(v, &mut p, &mut u));
        let mut k = 0.0;
        for v in t.variables() {
            let got = match v.binding {
                Binding::RealParam(s) => *s(&mut p, v.at),
                Binding::IntegerParam(s) => f64::from(*s(&mut p, v.at)),
                Binding::RealInput(s) => *s(&mut u, v.at),
                Binding::IntegerInput(s) => f64::from(*s(&mut u, v.at)),
                _ => continue,
            };
            k += 1.0;
            assert_eq!(got, k, "{}", v.name);
        }
        // Every Real or Integer parameter and every input was visited.
        let slots = t
            .variables()
            .iter()
            .filter(|v| v.causality != Causality::Output && matches!(v.ty, VarType::Real | VarType::Integer))
            .count();
        assert_eq!(k as usize, slots);
    }

    #[test]
    fn every_real_output_reads_a_field_of_its_own() {
        // An output with every Real field distinct: no two rows may read the same one.
        let mut o = Output::default();
        let mut k = 0.0;
        let mut next = || {
            k += 1.0;
            k
        };
        for v in [
            &mut o.com,
            &mut o.com_vel,
            &mut o.com_acc,
            &mut o.zmp,
            &mut o.planned_zmp,
            &mut o.feasible_zmp,
        ] {
            v.iter_mut().for_each(|x| *x = next());
        }
        o.omega = [next(), next()];
        o.base_yaw = next();
        o.base_yaw_rate = next();
        o.phase_start = next();
        o.phase_time_left = next();
        o.timing_shift = next();
        for l in o.limbs.iter_mut() {
            for v in [
                &mut l.position,
                &mut l.velocity,
                &mut l.ratio,
                &mut l.wrench.force,
                &mut l.wrench.moment,
            ] {
                v.iter_mut().for_each(|x| *x = next());
            }
            l.angular_velocity.iter_mut().for_each(|x| *x = next());
            l.orientation.iter_mut().for_each(|x| *x = next());
        }
        let mut seen = std::collections::HashMap::new();
        for v in Table::get().variables() {
            if let Binding::RealOutput(get) = v.binding {
                let x = get(&o, v.at);
                assert!(x > 0.0, "{} reads a field left at zero", v.name);
                if let Some(other) = seen.insert(x.to_bits(), &v.name) {
                    panic!("{} and {other} read the same field", v.name);
                }
            }
        }
        // Every Real output but the wall-clock computeTime(Max) reads the generator's output.
        let reals = Table::get()
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
            .count();
        assert_eq!(seen.len(), reals - 2);
        // Spot checks that a name reads the field it says.
        let read = |name: &str| match Table::get().by_name(name).map(|v| (v.binding, v.at)) {
            Some((Binding::RealOutput(get), at)) => get(&o, at),
            other => panic!("{name}: {other:?}"),
        };
        assert_eq!(read("com.x"), o.com.x);
        assert_eq!(read("comVel.z"), o.com_vel.z);
        assert_eq!(read("feasibleZmp.y"), o.feasible_zmp.y);
        assert_eq!(read("plannedZmp.x"), o.planned_zmp.x);
        assert_eq!(read("omega.y"), o.omega[1]);
        assert_eq!(read("timingShift"), o.timing_shift);
        assert_eq!(read("leftHand.velocity.y"), o.limbs[2].velocity.y);
        assert_eq!(read("rightHand.moment.z"), o.limbs[3].wrench.moment.z);
        assert_eq!(read("rightFoot.ratio.x"), o.limbs[1].ratio.x);
        assert_eq!(read("base.yaw"), o.base_yaw);
        assert_eq!(read("leftHand.orientation.w"), o.limbs[2].orientation[0]);
        assert_eq!(read("rightFoot.orientation.z"), o.limbs[1].orientation[3]);
        assert_eq!(read("rightHand.angularVelocity.y"), o.limbs[3].angular_velocity.y);
    }

    #[test]
    fn start_values_are_the_core_defaults() {
        let t = Table::get();
        let d = Params::default();
        let start = |n: &str| t.by_name(n).and_then(|v| v.start.clone());
        assert_eq!(start("mass"), Some(Start::Real(d.mass)));
        assert_eq!(start("previewTime"), Some(Start::Real(d.preview_time())));
        assert_eq!(
            start("shortTermPoles[3]"),
            Some(Start::Real(d.short_term_poles[2]))
        );
        assert_eq!(
            start("contactDebounce"),
            Some(Start::Integer(d.contact_debounce as i32))
        );
        assert_eq!(start("contactSensing"), Some(Start::Boolean(true)));
        assert_eq!(start("plan"), Some(Start::String(String::new())));
        assert_eq!(start("leftHand.measured.force.y"), Some(Start::Real(0.0)));
        assert_eq!(start("com.x"), None);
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
