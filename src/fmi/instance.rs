//! The safe FMU instance: buffered parameters and inputs (FMI units), the generator, the
//! call-sequence state and the FMU-state snapshots. Every FMI function of
//! [`super::functions`] is one call into a method here.
//!
//! # Error policy
//!
//! * A refused call (illegal call sequence, NULL or implausible argument, unknown value
//!   reference, wrong type, non-finite input, rejected parameter or plan, communication
//!   point mismatch, non-positive step) returns `fmi2Error`, logs the call, the cause and
//!   the state, and changes nothing: the call-sequence state and the model stay as they
//!   were (a master that wants to continue may; the standard's recovery path via
//!   `fmi2SetFMUstate`/`fmi2Reset` works as well).
//! * A failure inside a control cycle after some cycles of the step were done returns
//!   `fmi2Discard` and enters `StepFailed` (`fmi2LastSuccessfulTime` tells how far it got).
//! * A caught panic enters `Error` (`Fatal` if it happened in `fmi2Reset`).
//!
//! # Time
//!
//! Control cycles run on the grid `startTime + k·dt`. `fmi2DoStep(t, h)` runs every cycle
//! whose grid point lies in `(t, t + h]` (within 10⁻⁶·dt), with the inputs held constant
//! over the step; between cycles the outputs hold the values of the last cycle at or
//! before the communication point. `t` must equal the instance time within
//! [`TIME_TOLERANCE`]·dt.

use super::logger::{Category, Logger, Status};
use super::model_description;
use super::state::{self, Call, State};
use super::variables::{Access, Causality, Start, Table, VarType, Variability, Variable};
use crate::generator::limb::{Limb, LIMB_COUNT};
use crate::generator::params::{ParamError, Params};
use crate::generator::plan::{Plan, DEFAULT_PLAN_TOML};
use crate::generator::wrench::Wrench;
use crate::generator::{Generator, GeneratorError, Modification, Output, StepError, StepInput};
use fmi_sys::fmi2;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::ffi::{CStr, CString};
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `currentCommunicationPoint` may differ from the instance time by this fraction of dt.
pub const TIME_TOLERANCE: f64 = 1e-3;
/// A grid point within this fraction of dt after `t + h` still belongs to the step.
pub const GRID_TOLERANCE: f64 = 1e-6;
/// Largest `nvr` accepted (a larger one is taken as a corrupted argument).
pub const MAX_NVR: usize = 1 << 16;
/// Most control cycles one `fmi2DoStep` may run.
pub const MAX_CYCLES_PER_STEP: u64 = 1 << 32;
/// Name of the default plan file in the FMU's `resources/` directory.
pub const DEFAULT_PLAN_FILE: &str = "default_plan.toml";

const INSTANCE_MAGIC: u64 = 0x4d43_436f_4d49_6e73; // "MCCoMIns"
const STATE_MAGIC: u64 = 0x4d43_436f_4d53_7461; // "MCCoMSta"
const SERIAL_MAGIC: [u8; 8] = *b"MCCoMFMU";
/// Bumped whenever the serialized state changes layout: 2 = CRC-32 frame ([`FRAME`]) and
/// per-node contact parts in the generator window.
const SERIAL_VERSION: u32 = 2;

/// A bad pointer/length argument detected by the FFI layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArgError {
    /// The named argument is NULL although its length is not zero.
    Null(&'static str),
    /// The named length is implausibly large.
    TooLong(&'static str, usize),
}

impl fmt::Display for ArgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ArgError::Null(name) => write!(f, "argument `{name}` is NULL"),
            ArgError::TooLong(name, n) => write!(
                f,
                "argument `{name}` = {n} exceeds {MAX_NVR} (corrupted argument?)"
            ),
        }
    }
}

/// An argument as checked by the FFI layer.
pub type Arg<T> = Result<T, ArgError>;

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
    pub poles: [f64; 3],
    /// `angularMomentumRate.{x,y}` \[N·m\].
    pub angular_momentum_rate: [f64; 2],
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
}

impl ParamValues {
    const ZERO: ParamValues = ParamValues {
        mass: 0.0,
        gravity: 0.0,
        dt: 0.0,
        preview_time: 0.0,
        poles: [0.0; 3],
        angular_momentum_rate: [0.0; 2],
        min_pendulum_height: 0.0,
        contact_threshold: 0.0,
        contact_debounce: 0,
        timing_margin: 0.0,
        landing_speed: 0.0,
        friction: 0.0,
        contact_sensing: false,
    };

    fn real_mut(&mut self, a: Access) -> Option<&mut f64> {
        Some(match a {
            Access::Mass => &mut self.mass,
            Access::Gravity => &mut self.gravity,
            Access::Dt => &mut self.dt,
            Access::PreviewTime => &mut self.preview_time,
            Access::Pole(i) => self.poles.get_mut(usize::from(i))?,
            Access::AngularMomentumRate(i) => self.angular_momentum_rate.get_mut(usize::from(i))?,
            Access::MinPendulumHeight => &mut self.min_pendulum_height,
            Access::ContactThreshold => &mut self.contact_threshold,
            Access::TimingMargin => &mut self.timing_margin,
            Access::LandingSpeed => &mut self.landing_speed,
            Access::Friction => &mut self.friction,
            _ => return None,
        })
    }

    fn real(&self, a: Access) -> Option<f64> {
        let mut c = *self;
        c.real_mut(a).map(|v| *v)
    }

    /// Convert to the core's [`Params`] and validate; the error names the FMI variable.
    pub fn to_params(&self, table: &Table) -> Result<Params, String> {
        let name = |a| table.name_of(a).to_string();
        if !self.dt.is_finite() || self.dt <= 0.0 {
            return Err(format!(
                "parameter `{}` = {}: must be > 0 s",
                name(Access::Dt),
                self.dt
            ));
        }
        let steps = self.preview_time / self.dt;
        let n = steps.round();
        if !steps.is_finite() || (steps - n).abs() > 1e-6 * n.abs().max(1.0) {
            return Err(format!(
                "parameter `{}` = {} s is not an integer multiple of `{}` = {} s ({steps} control periods)",
                name(Access::PreviewTime),
                self.preview_time,
                name(Access::Dt),
                self.dt
            ));
        }
        if !(2.0..=100_000.0).contains(&n) {
            return Err(format!(
                "parameter `{}` = {} s: must be 2 to 100000 control periods of `{}` = {} s (got {n})",
                name(Access::PreviewTime),
                self.preview_time,
                name(Access::Dt),
                self.dt
            ));
        }
        let debounce = u32::try_from(self.contact_debounce).map_err(|_| {
            format!(
                "parameter `{}` = {}: must be >= 0 cycles",
                name(Access::ContactDebounce),
                self.contact_debounce
            )
        })?;
        let p = Params {
            mass: self.mass,
            gravity: self.gravity,
            dt: self.dt,
            preview_steps: n as usize,
            short_term_poles: self.poles,
            angular_momentum_rate: self.angular_momentum_rate,
            min_pendulum_height: self.min_pendulum_height,
            contact_threshold: self.contact_threshold,
            contact_debounce: debounce,
            timing_margin: self.timing_margin,
            landing_speed: self.landing_speed,
            friction: self.friction,
        };
        p.validate().map_err(|e| param_error(table, &e, self))?;
        Ok(p)
    }
}

/// A core parameter error in FMI terms.
fn param_error(table: &Table, e: &ParamError, values: &ParamValues) -> String {
    match e {
        ParamError::OutOfRange {
            field: "preview_steps",
            value,
            message,
        } => format!(
            "parameter `{}` = {} s ({value} control periods): {message}",
            table.name_of(Access::PreviewTime),
            values.preview_time
        ),
        ParamError::OutOfRange {
            field,
            value,
            message,
        } => {
            format!(
                "parameter `{}` = {value}: {message}",
                table.fmi_name_of_core_field(field)
            )
        }
        ParamError::Fixed { field, old, new } => format!(
            "parameter `{}` is fixed after initialization (was {old}, got {new})",
            table.fmi_name_of_core_field(field)
        ),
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
}

impl Inputs {
    fn real_mut(&mut self, a: Access) -> Option<&mut f64> {
        Some(match a {
            Access::MeasuredForce(l, i) => self.force[l.index()].get_mut(usize::from(i))?,
            Access::MeasuredMoment(l, i) => self.moment[l.index()].get_mut(usize::from(i))?,
            Access::LandingOffset(i) => self.landing_offset.get_mut(usize::from(i))?,
            Access::CurrentDurationChange => &mut self.current_duration_change,
            Access::NextDurationChange => &mut self.next_duration_change,
            Access::ComHeightOffset => &mut self.com_height_offset,
            _ => return None,
        })
    }

    fn real(&self, a: Access) -> Option<f64> {
        let mut c = *self;
        c.real_mut(a).map(|v| *v)
    }

    /// The first non-finite input, if any.
    fn first_non_finite(&self) -> Option<(Access, f64)> {
        for l in Limb::ALL {
            for i in 0..3u8 {
                let f = self.force[l.index()][usize::from(i)];
                if !f.is_finite() {
                    return Some((Access::MeasuredForce(l, i), f));
                }
                let m = self.moment[l.index()][usize::from(i)];
                if !m.is_finite() {
                    return Some((Access::MeasuredMoment(l, i), m));
                }
            }
        }
        for i in 0..3u8 {
            let v = self.landing_offset[usize::from(i)];
            if !v.is_finite() {
                return Some((Access::LandingOffset(i), v));
            }
        }
        [
            (Access::CurrentDurationChange, self.current_duration_change),
            (Access::NextDurationChange, self.next_duration_change),
            (Access::ComHeightOffset, self.com_height_offset),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite())
    }

    /// The core's per-cycle input.
    pub fn step_input(&self, contact_sensing: bool) -> StepInput {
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
        }
    }
}

/// Everything an FMU state contains (the whole model side of an instance).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Model {
    state: State,
    params: ParamValues,
    plan: String,
    inputs: Inputs,
    start_time: f64,
    stop_time: Option<f64>,
    /// Instance (communication) time.
    time: f64,
    /// Control cycles done since initialization.
    cycle: u64,
    generator: Option<Generator>,
    /// Parameters or plan changed since `generator` was built (before initialization ends).
    stale: bool,
    last_successful_time: f64,
    terminate_requested: bool,
    compute_time_us: f64,
}

impl Model {
    /// A model with every variable at its start value from the table (state Instantiated).
    pub fn initial(table: &Table) -> Model {
        let mut m = Model {
            state: State::Instantiated,
            params: ParamValues::ZERO,
            plan: String::new(),
            inputs: Inputs::default(),
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            cycle: 0,
            generator: None,
            stale: true,
            last_successful_time: 0.0,
            terminate_requested: false,
            compute_time_us: 0.0,
        };
        for v in table.variables() {
            match &v.start {
                Some(Start::Real(x)) => {
                    if let Some(slot) = m
                        .params
                        .real_mut(v.access)
                        .or_else(|| m.inputs.real_mut(v.access))
                    {
                        *slot = *x;
                    }
                }
                Some(Start::Integer(i)) if v.access == Access::ContactDebounce => {
                    m.params.contact_debounce = *i
                }
                Some(Start::Boolean(b)) if v.access == Access::ContactSensing => {
                    m.params.contact_sensing = *b
                }
                Some(Start::String(s)) if v.access == Access::Plan => m.plan = s.clone(),
                _ => {}
            }
        }
        m
    }

    /// The generator, if built.
    pub fn generator(&self) -> Option<&Generator> {
        self.generator.as_ref()
    }
}

/// An FMU state (`fmi2FMUstate` points to one).
#[derive(Clone, Debug)]
pub struct FmuState {
    magic: u64,
    model: Model,
}

impl FmuState {
    fn check(&self) -> Result<(), String> {
        if self.magic == STATE_MAGIC {
            Ok(())
        } else {
            Err("argument `FMUstate` is not an FMU state of this FMU".to_string())
        }
    }

    /// The snapshot's model.
    pub fn model(&self) -> &Model {
        &self.model
    }
}

/// Bytes before the postcard payload of a serialized FMU state: CRC-32 (little endian) of
/// the rest of the frame, then the payload length (u32, little endian). The checksum makes a
/// state damaged in storage a clear error instead of a parseable state with a wrong value.
const FRAME: usize = 8;

/// The payload of a serialized FMU state, after checking its length and checksum.
fn unframe(bytes: &[u8]) -> Result<&[u8], String> {
    let total = bytes.len();
    if total < FRAME {
        return Err(format!("serialized FMU state of {total} bytes is too short"));
    }
    let crc = u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]);
    let n = u32::from_le_bytes([bytes[4], bytes[5], bytes[6], bytes[7]]) as usize;
    let Some(payload) = bytes.get(FRAME..FRAME.saturating_add(n)) else {
        return Err(format!(
            "serialized FMU state of {total} bytes is truncated (its frame announces {n} bytes of data)"
        ));
    };
    if crc32fast::hash(&bytes[4..FRAME + n]) != crc {
        return Err(format!(
            "serialized FMU state of {total} bytes is damaged (checksum mismatch)"
        ));
    }
    Ok(payload)
}

#[derive(Serialize, Deserialize)]
struct Header {
    magic: [u8; 8],
    version: u32,
    guid: String,
}

#[derive(Serialize)]
struct SerRef<'a> {
    header: Header,
    model: &'a Model,
}

#[derive(Deserialize)]
struct SerOwned {
    header: Header,
    model: Model,
}

/// Arguments of `fmi2Instantiate` after the FFI layer read them.
pub struct InstantiateArgs<'a> {
    /// `instanceName`.
    pub instance_name: Option<&'a CStr>,
    /// `fmuType`.
    pub fmu_type: fmi2::fmi2Type,
    /// `fmuGUID`.
    pub guid: Option<&'a CStr>,
    /// `fmuResourceLocation`.
    pub resource_location: Option<&'a CStr>,
    /// `functions->logger`.
    pub logger: fmi2::fmi2CallbackLogger,
    /// `functions->componentEnvironment`.
    pub environment: fmi2::fmi2ComponentEnvironment,
    /// `loggingOn`.
    pub logging_on: bool,
}

/// One FMU instance.
pub struct Instance {
    magic: u64,
    logger: Logger,
    name: String,
    resources: Option<PathBuf>,
    table: &'static Table,
    model: Model,
    strings: Vec<CString>,
}

impl fmt::Debug for Instance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.name)
            .field("state", &self.model.state)
            .finish()
    }
}

/// Parse `fmuResourceLocation` (a `file:` URI) into a directory path.
pub fn resource_dir(uri: &str) -> Option<PathBuf> {
    let rest = uri
        .strip_prefix("file://")
        .or_else(|| uri.strip_prefix("file:"))?;
    // `file://localhost/x`, `file:///x` and `file:/x` all name /x.
    let rest = rest.strip_prefix("localhost").unwrap_or(rest);
    if !rest.starts_with('/') {
        return None;
    }
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    let s = String::from_utf8(out).ok()?;
    Some(PathBuf::from(s))
}

impl Instance {
    /// `fmi2Instantiate`: `None` after logging why (when a logger was given).
    pub fn new(args: InstantiateArgs<'_>) -> Option<Box<Instance>> {
        let name = args.instance_name.map(|n| n.to_string_lossy().into_owned());
        let logger = Logger::new(
            args.logger,
            args.environment,
            name.as_deref().unwrap_or("?"),
            args.logging_on,
        );
        let Some(name) = name else {
            logger.error("fmi2Instantiate: argument `instanceName` is NULL");
            return None;
        };
        if args.fmu_type != fmi2::fmi2Type_fmi2CoSimulation {
            logger.error(&format!(
                "fmi2Instantiate: fmuType = {} is not fmi2CoSimulation ({}): this FMU implements Co-Simulation only",
                args.fmu_type,
                fmi2::fmi2Type_fmi2CoSimulation
            ));
            return None;
        }
        let table = Table::get();
        let guid = model_description::guid_of_built_in();
        match args.guid {
            None => {
                logger.error("fmi2Instantiate: argument `fmuGUID` is NULL");
                return None;
            }
            Some(g) if g.to_bytes() != guid.as_bytes() => {
                logger.error(&format!(
                    "fmi2Instantiate: fmuGUID `{}` does not match this binary's GUID `{guid}` (modelDescription.xml and binary from different builds?)",
                    g.to_string_lossy()
                ));
                return None;
            }
            Some(_) => {}
        }
        let resources = match args.resource_location.map(|r| r.to_string_lossy().into_owned()) {
            None => {
                logger.warning("fmi2Instantiate: fmuResourceLocation is NULL; the built-in copy of the default plan will be used");
                None
            }
            Some(uri) => {
                let dir = resource_dir(&uri);
                if dir.is_none() {
                    logger.warning(&format!(
                        "fmi2Instantiate: fmuResourceLocation `{uri}` is not a file: URI; the built-in copy of the default plan will be used"
                    ));
                }
                dir
            }
        };
        install_quiet_panic_hook();
        let inst = Instance {
            magic: INSTANCE_MAGIC,
            logger,
            name,
            resources,
            table,
            model: Model::initial(table),
            strings: Vec::new(),
        };
        inst.logger
            .event(|| format!("fmi2Instantiate: instance `{}` created (GUID {guid})", inst.name));
        Some(Box::new(inst))
    }

    /// Whether this looks like a live instance (guards against foreign pointers).
    pub fn is_valid(&self) -> bool {
        self.magic == INSTANCE_MAGIC
    }

    /// The call-sequence state.
    pub fn state(&self) -> State {
        self.model.state
    }

    /// The model (for tests and tools).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The instance name.
    pub fn name(&self) -> &str {
        &self.name
    }

    fn fail(&self, call: Call, message: impl fmt::Display) -> Status {
        self.logger.error(&format!(
            "{}: {message} (state {})",
            call.name(),
            self.model.state
        ));
        Status::Error
    }

    /// The one place where the call-sequence rules are checked.
    fn enter(&self, call: Call) -> Result<(), Status> {
        match state::check(call, self.model.state) {
            Ok(()) => {
                self.logger
                    .trace(|| format!("{} (state {})", call.name(), self.model.state));
                Ok(())
            }
            Err(msg) => {
                self.logger.error(&msg);
                Err(Status::Error)
            }
        }
    }

    /// Record a caught panic: log it and enter `Error` (`Fatal` when it happened in reset).
    pub fn on_panic(&mut self, call: Call, payload: &(dyn std::any::Any + Send)) {
        let msg = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        let next = if call == Call::Reset {
            State::Fatal
        } else {
            State::Error
        };
        self.model.state = next;
        self.logger.log(
            if next == State::Fatal { Status::Fatal } else { Status::Error },
            Category::StatusError,
            &format!(
                "{}: internal error (caught panic: {msg}); the instance is now in state {next}: restore an FMU state, or call fmi2Reset or fmi2FreeInstance",
                call.name()
            ),
        );
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: Arg<Vec<Option<&CStr>>>) -> Status {
        let call = Call::SetDebugLogging;
        if let Err(s) = self.enter(call) {
            return s;
        }
        let cats = match categories {
            Ok(c) => c,
            Err(e) => return self.fail(call, e),
        };
        let mut list = Vec::with_capacity(cats.len());
        for (i, c) in cats.into_iter().enumerate() {
            match c {
                Some(c) => list.push(c),
                None => return self.fail(call, format!("argument `categories[{i}]` is NULL")),
            }
        }
        match self.logger.set_debug_logging(on, &list) {
            Ok(()) => Status::Ok,
            Err(msg) => {
                self.logger.error(&msg);
                Status::Error
            }
        }
    }

    /// `fmi2SetupExperiment` (the tolerance is ignored: the generator has a fixed grid).
    pub fn setup_experiment(&mut self, _tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Status {
        let call = Call::SetupExperiment;
        if let Err(s) = self.enter(call) {
            return s;
        }
        if !start.is_finite() {
            return self.fail(call, format!("startTime = {start} is not finite"));
        }
        if let Some(t) = stop {
            if !t.is_finite() || t < start {
                return self.fail(
                    call,
                    format!("stopTime = {t} must be finite and >= startTime = {start}"),
                );
            }
        }
        self.model.start_time = start;
        self.model.stop_time = stop;
        self.model.time = start;
        Status::Ok
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.enter(Call::EnterInitializationMode) {
            return s;
        }
        self.model.state = State::InitializationMode;
        Status::Ok
    }

    /// `fmi2ExitInitializationMode`: builds the generator from the parameters and plan.
    pub fn exit_initialization_mode(&mut self) -> Status {
        let call = Call::ExitInitializationMode;
        if let Err(s) = self.enter(call) {
            return s;
        }
        if let Err(msg) = self.ensure_generator() {
            return self.fail(call, msg);
        }
        let m = &mut self.model;
        m.state = State::StepComplete;
        m.time = m.start_time;
        m.last_successful_time = m.start_time;
        m.cycle = 0;
        let phases = m.generator.as_ref().map_or(0, |g| g.plan().phases.len());
        self.logger.event(|| {
            format!(
                "fmi2ExitInitializationMode: generator ready, plan of {phases} phases, t = {} s",
                self.model.time
            )
        });
        Status::Ok
    }

    /// Build the generator if parameters or plan changed since the last build.
    fn ensure_generator(&mut self) -> Result<(), String> {
        if self.model.generator.is_some() && !self.model.stale {
            return Ok(());
        }
        let params = self.model.params.to_params(self.table)?;
        let (plan, source) = self.load_plan(&self.model.plan)?;
        let g = Generator::new(params, plan).map_err(|e| self.generator_error(&e, &source))?;
        self.model.generator = Some(g);
        self.model.stale = false;
        Ok(())
    }

    fn generator_error(&self, e: &GeneratorError, source: &str) -> String {
        match e {
            GeneratorError::Param(p) => param_error(self.table, p, &self.model.params),
            other => format!(
                "parameter `{}` ({source}): {other}",
                self.table.name_of(Access::Plan)
            ),
        }
    }

    /// Read and parse the plan named by the `plan` parameter value. Returns the plan and a
    /// description of where it came from.
    fn load_plan(&self, value: &str) -> Result<(Plan, String), String> {
        let pname = self.table.name_of(Access::Plan);
        let (text, source) = if value.trim().is_empty() {
            match &self.resources {
                Some(dir) => {
                    let path = default_plan_path(dir);
                    match std::fs::read_to_string(&path) {
                        Ok(t) => (t, format!("default plan `{}`", path.display())),
                        Err(e) => {
                            return Err(format!(
                                "parameter `{pname}` is empty but the default plan `{}` cannot be read: {e}",
                                path.display()
                            ))
                        }
                    }
                }
                None => (DEFAULT_PLAN_TOML.to_string(), "built-in default plan".to_string()),
            }
        } else if value.contains('\n') || value.contains('=') {
            (value.to_string(), "inline TOML text".to_string())
        } else {
            let path = self.plan_path(value);
            match std::fs::read_to_string(&path) {
                Ok(t) => (t, format!("file `{}`", path.display())),
                Err(e) => {
                    return Err(format!(
                        "parameter `{pname}`: cannot read plan file `{}`: {e}",
                        path.display()
                    ))
                }
            }
        };
        let plan = Plan::from_toml_str(&text).map_err(|e| format!("parameter `{pname}` ({source}): {e}"))?;
        Ok((plan, source))
    }

    /// A plan path: `file:` URIs are accepted; a relative path is taken from the working
    /// directory, or from the FMU's `resources/` when it does not exist there.
    fn plan_path(&self, value: &str) -> PathBuf {
        let value = value.trim();
        let p = if value.starts_with("file:") {
            resource_dir(value).unwrap_or_else(|| PathBuf::from(value))
        } else {
            PathBuf::from(value)
        };
        if p.is_relative() && !p.exists() {
            if let Some(dir) = &self.resources {
                let alt = dir.join(&p);
                if alt.exists() {
                    return alt;
                }
            }
        }
        p
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.enter(Call::Terminate) {
            return s;
        }
        self.model.state = State::Terminated;
        self.logger
            .event(|| format!("fmi2Terminate at t = {} s", self.model.time));
        Status::Ok
    }

    /// `fmi2Reset`: every variable back to its start value, state Instantiated.
    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.enter(Call::Reset) {
            return s;
        }
        self.model = Model::initial(self.table);
        self.logger
            .event(|| "fmi2Reset: back to state Instantiated".to_string());
        Status::Ok
    }

    /// `fmi2FreeInstance` check (the FFI layer frees in any case).
    pub fn free_instance(&mut self) {
        // An illegal call is logged, but the memory is released anyway.
        let _ = self.enter(Call::FreeInstance);
        self.magic = 0;
    }

    // ---- get ---------------------------------------------------------------------

    /// The variable of value reference `r`, which must exist and be of type `ty`.
    fn lookup(&self, call: Call, r: u32, ty: VarType) -> Result<&'static Variable, Status> {
        let Some(v) = self.table.by_vr(r) else {
            return Err(self.fail(call, format!("unknown value reference {r}")));
        };
        if v.ty != ty {
            let msg = format!(
                "value reference {r} is {} variable `{}`, not {}",
                v.ty.xml(),
                v.name,
                ty.xml()
            );
            return Err(self.fail(call, msg));
        }
        Ok(v)
    }

    /// Resolve value references for a getter: checks existence and type, and builds the
    /// generator when outputs are asked for during initialization.
    fn resolve_get(&mut self, call: Call, vr: &[u32], ty: VarType) -> Result<(), Status> {
        let mut wants_output = false;
        for &r in vr {
            let v = self.lookup(call, r, ty)?;
            wants_output |= v.causality == Causality::Output;
        }
        if wants_output {
            if self.model.state == State::InitializationMode {
                if let Err(msg) = self.ensure_generator() {
                    return Err(self.fail(call, format!("outputs cannot be computed: {msg}")));
                }
            } else if self.model.generator.is_none() {
                return Err(self.fail(call, "outputs are not available: the generator was never built"));
            }
        }
        Ok(())
    }

    fn output(&self) -> Option<&Output> {
        self.model.generator.as_ref().map(|g| g.output())
    }

    fn real_value(&self, a: Access) -> f64 {
        if let Some(v) = self.model.params.real(a).or_else(|| self.model.inputs.real(a)) {
            return v;
        }
        if a == Access::ComputeTime {
            return self.model.compute_time_us;
        }
        let Some(o) = self.output() else { return 0.0 };
        let ax = |i: u8| usize::from(i);
        match a {
            Access::Com(i) => o.com[ax(i)],
            Access::ComVel(i) => o.com_vel[ax(i)],
            Access::ComAcc(i) => o.com_acc[ax(i)],
            Access::Zmp(i) => o.zmp[ax(i)],
            Access::PlannedZmp(i) => o.planned_zmp[ax(i)],
            Access::FeasibleZmp(i) => o.feasible_zmp[ax(i)],
            Access::Omega(i) => o.omega[ax(i)],
            Access::PhaseTimeLeft => o.phase_time_left,
            Access::TimingShift => o.timing_shift,
            Access::LimbPosition(l, i) => o.limbs[l.index()].position[ax(i)],
            Access::LimbVelocity(l, i) => o.limbs[l.index()].velocity[ax(i)],
            Access::Ratio(l, i) => o.limbs[l.index()].ratio[ax(i)],
            Access::Force(l, i) => o.limbs[l.index()].wrench.force[ax(i)],
            Access::Moment(l, i) => o.limbs[l.index()].wrench.moment[ax(i)],
            _ => 0.0,
        }
    }

    fn integer_value(&self, a: Access) -> i32 {
        let sat = |v: usize| i32::try_from(v).unwrap_or(i32::MAX);
        match (a, self.output()) {
            (Access::ContactDebounce, _) => self.model.params.contact_debounce,
            (Access::Phase, Some(o)) => sat(o.phase),
            (Access::MissedContacts, Some(o)) => i32::try_from(o.missed_contacts).unwrap_or(i32::MAX),
            (Access::QpStatus, Some(o)) => super::qp_status_code(&o.qp_status),
            _ => 0,
        }
    }

    fn boolean_value(&self, a: Access) -> bool {
        match (a, self.output()) {
            (Access::ContactSensing, _) => self.model.params.contact_sensing,
            (Access::InContact(l), Some(o)) => o.limbs[l.index()].in_contact,
            (Access::ContactDetected(l), Some(o)) => o.limbs[l.index()].contact_detected,
            _ => false,
        }
    }

    fn get_values<T>(
        &mut self,
        call: Call,
        ty: VarType,
        vr: Arg<&[u32]>,
        values: Arg<&mut [T]>,
        read: impl Fn(&Self, Access) -> T,
    ) -> Status {
        if let Err(s) = self.enter(call) {
            return s;
        }
        let (vr, values) = match (vr, values) {
            (Ok(v), Ok(x)) => (v, x),
            (Err(e), _) | (_, Err(e)) => return self.fail(call, e),
        };
        if let Err(s) = self.resolve_get(call, vr, ty) {
            return s;
        }
        for (r, out) in vr.iter().zip(values.iter_mut()) {
            if let Some(v) = self.table.by_vr(*r) {
                *out = read(self, v.access);
            }
        }
        Status::Ok
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [f64]>) -> Status {
        self.get_values(Call::GetReal, VarType::Real, vr, values, Self::real_value)
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [i32]>) -> Status {
        self.get_values(
            Call::GetInteger,
            VarType::Integer,
            vr,
            values,
            Self::integer_value,
        )
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [fmi2::fmi2Boolean]>) -> Status {
        self.get_values(Call::GetBoolean, VarType::Boolean, vr, values, |s, a| {
            fmi2::fmi2Boolean::from(s.boolean_value(a))
        })
    }

    /// `fmi2GetString`: the returned pointers stay valid until the next call on this
    /// instance.
    pub fn get_string(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [fmi2::fmi2String]>) -> Status {
        let call = Call::GetString;
        if let Err(s) = self.enter(call) {
            return s;
        }
        let (vr, values) = match (vr, values) {
            (Ok(v), Ok(x)) => (v, x),
            (Err(e), _) | (_, Err(e)) => return self.fail(call, e),
        };
        if let Err(s) = self.resolve_get(call, vr, VarType::String) {
            return s;
        }
        self.strings.clear();
        self.strings
            .push(CString::new(self.model.plan.replace('\0', "")).unwrap_or_default());
        for out in values.iter_mut() {
            // `plan` is the only String variable.
            *out = self.strings[0].as_ptr();
        }
        Status::Ok
    }

    // ---- set ---------------------------------------------------------------------

    /// Check every value reference of a setter before anything changes.
    fn resolve_set(&self, call: Call, vr: &[u32], ty: VarType) -> Result<(), Status> {
        for &r in vr {
            let v = self.lookup(call, r, ty)?;
            if v.causality == Causality::Output {
                return Err(self.fail(
                    call,
                    format!("variable `{}` is an output and cannot be set", v.name),
                ));
            }
            if self.model.state == State::StepComplete
                && v.causality == Causality::Parameter
                && v.variability == Variability::Fixed
            {
                return Err(self.fail(
                    call,
                    format!(
                        "parameter `{}` is fixed: it can only be set before fmi2ExitInitializationMode",
                        v.name
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Apply a changed parameter set: buffered before initialization ends, given to the
    /// running generator afterwards. `Err` is the log message; nothing was changed then.
    fn apply_params(&mut self, new: ParamValues) -> Result<(), String> {
        if new == self.model.params {
            return Ok(());
        }
        if self.model.state == State::StepComplete {
            let p = new.to_params(self.table)?;
            if let Some(g) = self.model.generator.as_mut() {
                g.set_params(p).map_err(|e| param_error(self.table, &e, &new))?;
            }
        } else {
            self.model.stale = true;
        }
        self.model.params = new;
        Ok(())
    }

    /// Common start of every `fmi2Set*`: the call-sequence check, the argument check and the
    /// value references (known, of type `ty`, settable in this state), in that order.
    fn begin_set<'v, T>(
        &self,
        call: Call,
        vr: Arg<&'v [u32]>,
        values: Arg<T>,
        ty: VarType,
    ) -> Result<(&'v [u32], T), Status> {
        self.enter(call)?;
        let (vr, values) = match (vr, values) {
            (Ok(v), Ok(x)) => (v, x),
            (Err(e), _) | (_, Err(e)) => return Err(self.fail(call, e)),
        };
        self.resolve_set(call, vr, ty)?;
        Ok((vr, values))
    }

    /// `fmi2SetReal`: all or nothing.
    pub fn set_real(&mut self, vr: Arg<&[u32]>, values: Arg<&[f64]>) -> Status {
        let call = Call::SetReal;
        let (vr, values) = match self.begin_set(call, vr, values, VarType::Real) {
            Ok(args) => args,
            Err(s) => return s,
        };
        let mut params = self.model.params;
        let mut inputs = self.model.inputs;
        for (r, x) in vr.iter().zip(values) {
            if let Some(v) = self.table.by_vr(*r) {
                if let Some(slot) = params.real_mut(v.access).or_else(|| inputs.real_mut(v.access)) {
                    *slot = *x;
                }
            }
        }
        if let Err(msg) = self.apply_params(params) {
            return self.fail(call, msg);
        }
        self.model.inputs = inputs;
        Status::Ok
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status {
        let call = Call::SetInteger;
        let (vr, values) = match self.begin_set(call, vr, values, VarType::Integer) {
            Ok(args) => args,
            Err(s) => return s,
        };
        let mut params = self.model.params;
        for (r, x) in vr.iter().zip(values) {
            if self.table.by_vr(*r).map(|v| v.access) == Some(Access::ContactDebounce) {
                params.contact_debounce = *x;
            }
        }
        match self.apply_params(params) {
            Ok(()) => Status::Ok,
            Err(msg) => self.fail(call, msg),
        }
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&[fmi2::fmi2Boolean]>) -> Status {
        let call = Call::SetBoolean;
        let (vr, values) = match self.begin_set(call, vr, values, VarType::Boolean) {
            Ok(args) => args,
            Err(s) => return s,
        };
        for (r, x) in vr.iter().zip(values) {
            if self.table.by_vr(*r).map(|v| v.access) == Some(Access::ContactSensing) {
                // Only enters the per-cycle input: no validation, no rebuild needed.
                self.model.params.contact_sensing = *x != 0;
            }
        }
        Status::Ok
    }

    /// `fmi2SetString`: `plan` before initialization ends is buffered (read at
    /// `fmi2ExitInitializationMode`); during the run it is loaded and replanned at once,
    /// and on any error the old plan keeps running.
    pub fn set_string(&mut self, vr: Arg<&[u32]>, values: Arg<Vec<Option<&CStr>>>) -> Status {
        let call = Call::SetString;
        // `plan` is the only String variable: resolve_set has checked every reference is it.
        let (_, values) = match self.begin_set(call, vr, values, VarType::String) {
            Ok(args) => args,
            Err(s) => return s,
        };
        let mut new_plan = None;
        for (i, x) in values.iter().enumerate() {
            match x {
                Some(s) => new_plan = Some(s.to_string_lossy().into_owned()),
                None => return self.fail(call, format!("argument `value[{i}]` is NULL")),
            }
        }
        let Some(text) = new_plan else { return Status::Ok };
        if self.model.state != State::StepComplete {
            if text != self.model.plan {
                self.model.plan = text;
                self.model.stale = true;
            }
            return Status::Ok;
        }
        let (plan, source) = match self.load_plan(&text) {
            Ok(p) => p,
            Err(msg) => return self.fail(call, format!("{msg}; the old plan keeps running")),
        };
        let Some(g) = self.model.generator.as_mut() else {
            return self.fail(call, "no generator to replan");
        };
        if let Err(e) = g.replan(plan) {
            let msg = self.generator_error(&e, &source);
            return self.fail(call, format!("{msg}; the old plan keeps running"));
        }
        self.model.plan = text;
        self.logger.event(|| {
            format!(
                "fmi2SetString: replanned at t = {} s from {source}",
                self.model.time
            )
        });
        Status::Ok
    }

    // ---- step --------------------------------------------------------------------

    /// `fmi2DoStep`: run every control cycle on the grid in `(t, t + h]`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        let call = Call::DoStep;
        if let Err(s) = self.enter(call) {
            return s;
        }
        let m = &self.model;
        let dt = m.params.dt;
        if !h.is_finite() || h <= 0.0 {
            return self.fail(
                call,
                format!("communicationStepSize = {h} must be finite and > 0"),
            );
        }
        if !t.is_finite() || (t - m.time).abs() > TIME_TOLERANCE * dt {
            return self.fail(
                call,
                format!(
                    "currentCommunicationPoint = {t} s does not match the FMU time {} s (tolerance {} s)",
                    m.time,
                    TIME_TOLERANCE * dt
                ),
            );
        }
        if let Some((a, v)) = m.inputs.first_non_finite() {
            return self.fail(
                call,
                format!(
                    "input `{}` = {v} is not finite; the step was not done",
                    self.table.name_of(a)
                ),
            );
        }
        let target = ((t + h - m.start_time) / dt + GRID_TOLERANCE).floor();
        let target = if target > 0.0 { target as u64 } else { 0 };
        if target.saturating_sub(m.cycle) > MAX_CYCLES_PER_STEP {
            return self.fail(
                call,
                format!(
                    "communicationStepSize = {h} s would run more than {MAX_CYCLES_PER_STEP} control cycles"
                ),
            );
        }
        let input = m.inputs.step_input(m.params.contact_sensing);
        let log_events = self.logger.enabled(Category::Events);
        let Some(g) = self.model.generator.as_mut() else {
            return self.fail(call, "no generator (internal error)");
        };
        let started = Instant::now();
        let first_cycle = self.model.cycle;
        let mut failure: Option<StepError> = None;
        while self.model.cycle < target {
            let before = if log_events { g.output().phase } else { 0 };
            match g.step(&input) {
                Ok(o) => {
                    self.model.cycle += 1;
                    if log_events && o.phase != before {
                        let (phase, time) = (o.phase, o.time);
                        self.logger
                            .event(|| format!("t = {time} s: phase {before} -> {phase}"));
                    }
                }
                Err(e) => {
                    failure = Some(e);
                    break;
                }
            }
        }
        self.model.compute_time_us = started.elapsed().as_secs_f64() * 1e6;
        let Some(e) = failure else {
            self.model.time = t + h;
            self.model.last_successful_time = self.model.time;
            return Status::Ok;
        };
        if self.model.cycle == first_cycle {
            return self.fail(call, format!("control cycle refused: {e}; the step was not done"));
        }
        let m = &mut self.model;
        m.last_successful_time = m.start_time + m.cycle as f64 * dt;
        m.time = m.last_successful_time;
        m.state = State::StepFailed;
        m.terminate_requested = true;
        self.logger.log(
            Status::Discard,
            Category::StatusError,
            &format!(
                "fmi2DoStep: control cycle at t = {} s failed: {e}; the step stopped there (see fmi2LastSuccessfulTime)",
                self.model.last_successful_time
            ),
        );
        Status::Discard
    }

    /// `fmi2CancelStep` (never legal: steps are synchronous).
    pub fn cancel_step(&mut self) -> Status {
        match self.enter(Call::CancelStep) {
            Err(s) => s,
            Ok(()) => Status::Ok,
        }
    }

    /// `fmi2GetStatus` and its typed variants. Only `fmi2LastSuccessfulTime` (Real) and
    /// `fmi2Terminated` (Boolean) exist: steps are synchronous, so there is never a pending
    /// step to report on.
    pub fn get_status(&mut self, call: Call, kind: fmi2::fmi2StatusKind, out: StatusOut<'_>) -> Status {
        if let Err(s) = self.enter(call) {
            return s;
        }
        match (kind, out) {
            (_, StatusOut::Status(Err(e)) | StatusOut::Real(Err(e)) | StatusOut::Integer(Err(e))) => {
                self.fail(call, e)
            }
            (_, StatusOut::Boolean(Err(e)) | StatusOut::String(Err(e))) => self.fail(call, e),
            (fmi2::fmi2StatusKind_fmi2LastSuccessfulTime, StatusOut::Real(Ok(v))) => {
                *v = self.model.last_successful_time;
                Status::Ok
            }
            (fmi2::fmi2StatusKind_fmi2Terminated, StatusOut::Boolean(Ok(v))) => {
                *v = fmi2::fmi2Boolean::from(self.model.terminate_requested);
                Status::Ok
            }
            (fmi2::fmi2StatusKind_fmi2DoStepStatus | fmi2::fmi2StatusKind_fmi2PendingStatus, _) => self.fail(
                call,
                "no asynchronous fmi2DoStep is pending (this FMU never returns fmi2Pending)",
            ),
            (k, _) => self.fail(call, format!("status kind {k} is not provided by this function")),
        }
    }

    /// Functions that are exported but not supported (Model Exchange, derivatives).
    pub fn unsupported(&mut self, call: Call, what: &str) -> Status {
        if let Err(s) = self.enter(call) {
            return s;
        }
        self.fail(call, what)
    }

    // ---- FMU state ---------------------------------------------------------------

    /// `fmi2GetFMUstate`: a new snapshot, or overwrite `*slot` when it holds one.
    pub fn get_fmu_state(&mut self, slot: Arg<&mut Option<Box<FmuState>>>) -> Status {
        let call = Call::GetFmuState;
        if let Err(s) = self.enter(call) {
            return s;
        }
        let slot = match slot {
            Ok(s) => s,
            Err(e) => return self.fail(call, e),
        };
        match slot {
            Some(existing) => {
                if let Err(msg) = existing.check() {
                    return self.fail(call, msg);
                }
                existing.model.clone_from(&self.model);
            }
            None => {
                *slot = Some(Box::new(FmuState {
                    magic: STATE_MAGIC,
                    model: self.model.clone(),
                }))
            }
        }
        Status::Ok
    }

    /// `fmi2SetFMUstate`: restore a snapshot (including its call-sequence state).
    pub fn set_fmu_state(&mut self, state: Arg<Option<&FmuState>>) -> Status {
        let call = Call::SetFmuState;
        if let Err(s) = self.enter(call) {
            return s;
        }
        let st = match state {
            Ok(Some(s)) => s,
            Ok(None) => return self.fail(call, ArgError::Null("FMUstate")),
            Err(e) => return self.fail(call, e),
        };
        if let Err(msg) = st.check() {
            return self.fail(call, msg);
        }
        self.model.clone_from(&st.model);
        Status::Ok
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_fmu_state(&mut self, slot: Arg<&mut Option<Box<FmuState>>>) -> Status {
        let call = Call::FreeFmuState;
        if let Err(s) = self.enter(call) {
            return s;
        }
        match slot {
            Ok(slot) => {
                if let Some(st) = slot {
                    if let Err(msg) = st.check() {
                        return self.fail(call, msg);
                    }
                }
                *slot = None;
                Status::Ok
            }
            // A NULL pointer to the state pointer: nothing to free.
            Err(_) => Status::Ok,
        }
    }

    fn header() -> Header {
        Header {
            magic: SERIAL_MAGIC,
            version: SERIAL_VERSION,
            guid: model_description::guid_of_built_in().to_string(),
        }
    }

    /// `fmi2SerializedFMUstateSize`.
    pub fn serialized_size(&mut self, state: Arg<Option<&FmuState>>, size: Arg<&mut usize>) -> Status {
        let call = Call::SerializedFmuStateSize;
        if let Err(s) = self.enter(call) {
            return s;
        }
        let (st, size) = match (state, size) {
            (Ok(Some(st)), Ok(size)) => (st, size),
            (Ok(None), _) => return self.fail(call, ArgError::Null("FMUstate")),
            (Err(e), _) | (_, Err(e)) => return self.fail(call, e),
        };
        if let Err(msg) = st.check() {
            return self.fail(call, msg);
        }
        let r = SerRef {
            header: Self::header(),
            model: &st.model,
        };
        match postcard::serialize_with_flavor(&r, postcard::ser_flavors::Size::default()) {
            Ok(n) => {
                *size = FRAME + n;
                Status::Ok
            }
            Err(e) => self.fail(call, format!("cannot serialize the FMU state: {e}")),
        }
    }

    /// `fmi2SerializeFMUstate`: `bytes` must be at least the size reported by
    /// `fmi2SerializedFMUstateSize`.
    pub fn serialize_fmu_state(&mut self, state: Arg<Option<&FmuState>>, bytes: Arg<&mut [u8]>) -> Status {
        let call = Call::SerializeFmuState;
        if let Err(s) = self.enter(call) {
            return s;
        }
        let (st, bytes) = match (state, bytes) {
            (Ok(Some(st)), Ok(b)) => (st, b),
            (Ok(None), _) => return self.fail(call, ArgError::Null("FMUstate")),
            (Err(e), _) | (_, Err(e)) => return self.fail(call, e),
        };
        if let Err(msg) = st.check() {
            return self.fail(call, msg);
        }
        let len = bytes.len();
        let r = SerRef {
            header: Self::header(),
            model: &st.model,
        };
        let Some((frame, payload)) = bytes.split_at_mut_checked(FRAME) else {
            return self.fail(call, format!("cannot serialize the FMU state into {len} bytes"));
        };
        match postcard::to_slice(&r, payload) {
            Ok(used) => {
                let n = used.len() as u32;
                let mut crc = crc32fast::Hasher::new();
                crc.update(&n.to_le_bytes());
                crc.update(used);
                frame[..4].copy_from_slice(&crc.finalize().to_le_bytes());
                frame[4..].copy_from_slice(&n.to_le_bytes());
                Status::Ok
            }
            Err(e) => self.fail(
                call,
                format!("cannot serialize the FMU state into {len} bytes: {e}"),
            ),
        }
    }

    /// `fmi2DeSerializeFMUstate`: a new snapshot (or overwrite `*slot`).
    pub fn deserialize_fmu_state(
        &mut self,
        bytes: Arg<&[u8]>,
        slot: Arg<&mut Option<Box<FmuState>>>,
    ) -> Status {
        let call = Call::DeSerializeFmuState;
        if let Err(s) = self.enter(call) {
            return s;
        }
        let (bytes, slot) = match (bytes, slot) {
            (Ok(b), Ok(s)) => (b, s),
            (Err(e), _) | (_, Err(e)) => return self.fail(call, e),
        };
        let payload = match unframe(bytes) {
            Ok(p) => p,
            Err(msg) => return self.fail(call, msg),
        };
        let de: SerOwned = match postcard::from_bytes(payload) {
            Ok(d) => d,
            Err(e) => {
                return self.fail(
                    call,
                    format!(
                        "serialized FMU state of {} bytes is not readable: {e}",
                        bytes.len()
                    ),
                )
            }
        };
        let expected = Self::header();
        if de.header.magic != expected.magic || de.header.version != expected.version {
            return self.fail(
                call,
                "serialized FMU state is not from this FMU (bad magic or format version)",
            );
        }
        if de.header.guid != expected.guid {
            return self.fail(
                call,
                format!(
                    "serialized FMU state is from FMU GUID `{}`, this is `{}`",
                    de.header.guid, expected.guid
                ),
            );
        }
        *slot = Some(Box::new(FmuState {
            magic: STATE_MAGIC,
            model: de.model,
        }));
        Status::Ok
    }
}

/// Where a `fmi2Get*Status` call writes its value.
pub enum StatusOut<'a> {
    /// `fmi2GetStatus`.
    Status(Arg<&'a mut fmi2::fmi2Status>),
    /// `fmi2GetRealStatus`.
    Real(Arg<&'a mut f64>),
    /// `fmi2GetIntegerStatus`.
    Integer(Arg<&'a mut i32>),
    /// `fmi2GetBooleanStatus`.
    Boolean(Arg<&'a mut fmi2::fmi2Boolean>),
    /// `fmi2GetStringStatus`.
    String(Arg<&'a mut fmi2::fmi2String>),
}

std::thread_local! {
    static IN_FMI_CALL: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
}

/// Marks the current thread as inside an FMI call while alive (panics there stay quiet).
pub struct CallGuard(());

impl CallGuard {
    /// Enter an FMI call.
    pub fn new() -> CallGuard {
        IN_FMI_CALL.with(|c| c.set(c.get() + 1));
        CallGuard(())
    }
}

impl Default for CallGuard {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for CallGuard {
    fn drop(&mut self) {
        IN_FMI_CALL.with(|c| c.set(c.get().saturating_sub(1)));
    }
}

/// Keep panics inside FMI calls off stderr (they are logged through the master's logger
/// instead); panics elsewhere go to the previous hook.
fn install_quiet_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if IN_FMI_CALL.with(|c| c.get()) == 0 {
                previous(info);
            }
        }));
    });
}

/// The default plan file next to a resources directory (for tools).
pub fn default_plan_path(resources: &Path) -> PathBuf {
    resources.join(DEFAULT_PLAN_FILE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris() {
        assert_eq!(
            resource_dir("file:///tmp/a%20b/resources"),
            Some(PathBuf::from("/tmp/a b/resources"))
        );
        assert_eq!(
            resource_dir("file:/x/resources"),
            Some(PathBuf::from("/x/resources"))
        );
        assert_eq!(resource_dir("file://localhost/x"), Some(PathBuf::from("/x")));
        assert_eq!(resource_dir("file://otherhost/x"), None);
        assert_eq!(resource_dir("http://x/y"), None);
        assert_eq!(resource_dir("file:///bad%zz"), None);
    }

    #[test]
    fn params_convert_with_fmi_names_in_errors() {
        let t = Table::get();
        let m = Model::initial(t);
        assert_eq!(m.params.to_params(t).unwrap(), Params::default());
        let mut p = m.params;
        p.preview_time = 0.0051;
        assert!(p.to_params(t).unwrap_err().contains("`previewTime`"));
        let mut p = m.params;
        p.poles[2] = 2.0;
        assert!(p.to_params(t).unwrap_err().contains("`shortTermPoles[3]` = 2"));
        let mut p = m.params;
        p.preview_time = 0.005;
        assert!(p.to_params(t).unwrap_err().contains("2 to 100000"));
    }
}
