//! Constants of the FMU: its identifier and the tolerances and limits of the C API.

/// The FMI `modelIdentifier` (and the name of the shared library in the FMU).
pub const MODEL_IDENTIFIER: &str = "MultiContactCoM";
/// `currentCommunicationPoint` may differ from the instance time by this fraction of dt.
pub const TIME_TOLERANCE: f64 = 1e-3;
/// A grid point within this fraction of dt after `t + h` still belongs to the step.
pub const GRID_TOLERANCE: f64 = 1e-6;
/// Largest `nvr` accepted (a larger one is taken as a corrupted argument).
pub const MAX_NVR: usize = 1 << 16;
/// Most control cycles one `fmi2DoStep` may run: one hour at the default 5 ms (the work
/// of one call is bounded whatever `dt`).
pub const MAX_CYCLES_PER_STEP: u64 = 720_000;
/// Longest communication step one `fmi2DoStep` may take \[s\]: one hour of simulated time.
pub const MAX_COMMUNICATION_STEP: f64 = 3600.0;
