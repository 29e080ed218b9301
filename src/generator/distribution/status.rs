//! Outcomes of one force distribution: [`QpStatus`] (always checked, never ignored) and the
//! [`DistributionResult`] it comes with.

use super::super::limb::LIMB_COUNT;
use super::super::wrench::Wrench;
use super::settings::QpSolver;
use clarabel::solver::SolverStatus;
use nalgebra::Vector3;

/// Which input [`QpStatus::InvalidInput`] rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum InputField {
    /// A component of the desired force is NaN or infinite.
    DesiredForce,
    /// A component of the desired moment is NaN or infinite.
    DesiredMoment,
    /// A force distribution ratio α is NaN or infinite.
    Alpha,
    /// A contact position is not finite.
    ContactPosition,
    /// A contact rotation is not finite, not orthonormal (tolerance 1e-6) or not proper.
    ContactRotation,
    /// `n_vertices` is outside 3..=`MAX_VERTICES`.
    ContactVertexCount,
    /// A vertex is not finite, or the polygon is not convex counter-clockwise with area > 0.
    ContactVertices,
}

impl InputField {
    /// Field path, e.g. `desired.force`, `contact.rotation`.
    pub fn name(&self) -> &'static str {
        match self {
            InputField::DesiredForce => "desired.force",
            InputField::DesiredMoment => "desired.moment",
            InputField::Alpha => "alpha",
            InputField::ContactPosition => "contact.position",
            InputField::ContactRotation => "contact.rotation",
            InputField::ContactVertexCount => "contact.n_vertices",
            InputField::ContactVertices => "contact.vertices",
        }
    }
}

/// Serde mirror of clarabel's [`SolverStatus`] (which has no serde support).
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(remote = "SolverStatus")]
enum SolverStatusDef {
    Unsolved,
    Solved,
    PrimalInfeasible,
    DualInfeasible,
    AlmostSolved,
    AlmostPrimalInfeasible,
    AlmostDualInfeasible,
    MaxIterations,
    MaxTime,
    NumericalError,
    InsufficientProgress,
    CallbackTerminated,
}

/// Outcome of one [`Distributor::solve`](super::Distributor::solve).
///
/// The FMU reports it as a stable integer (`crate::fmi::qp_status_code`): 0 = not needed,
/// 1 = solved, ≥ 2 = failure (the result then holds the previous feasible solution).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum QpStatus {
    /// The α-split passed the cheap check and is returned unchanged (code 0).
    #[default]
    NotNeeded,
    /// The QP was solved; the result is the closest realisable wrench (code 1).
    Solved,
    /// Input rejected before solving (code 2): a non-finite desired wrench or ratio, or an
    /// unusable contact (non-finite, rotation not orthonormal, polygon not convex CCW or with
    /// fewer than 3 / more than `MAX_VERTICES` vertices).
    InvalidInput {
        /// Limb index, if the problem is in a contact or a ratio.
        limb: Option<usize>,
        /// What was rejected.
        field: InputField,
    },
    /// A non-zero wrench is required but no limb is in contact (code 3).
    NoContact,
    /// clarabel refused the problem data or an in-place update (code 4).
    SetupFailed,
    /// clarabel panicked; caught, the solver is dropped and rebuilt next time (code 5).
    Panicked,
    /// clarabel reported `Solved` but the solution holds a non-finite value (code 6).
    NonFiniteSolution,
    /// clarabel terminated with a status other than `Solved` (code 10 + the status number:
    /// Unsolved 10, PrimalInfeasible 12, DualInfeasible 13, AlmostSolved 14,
    /// AlmostPrimalInfeasible 15, AlmostDualInfeasible 16, MaxIterations 17, MaxTime 18,
    /// NumericalError 19, InsufficientProgress 20, CallbackTerminated 21).
    Failed(#[serde(with = "SolverStatusDef")] SolverStatus),
}

impl QpStatus {
    /// `true` for [`QpStatus::NotNeeded`] and [`QpStatus::Solved`]: the result is new and feasible.
    pub fn is_feasible(&self) -> bool {
        matches!(self, QpStatus::NotNeeded | QpStatus::Solved)
    }
}

impl std::fmt::Display for QpStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            QpStatus::NotNeeded => f.write_str("not needed (desired wrench feasible)"),
            QpStatus::Solved => f.write_str("solved"),
            QpStatus::InvalidInput { limb: Some(l), field } => {
                write!(f, "invalid input: limb {l}, `{}`", field.name())
            }
            QpStatus::InvalidInput { limb: None, field } => write!(f, "invalid input: `{}`", field.name()),
            QpStatus::NoContact => f.write_str("no limb in contact for a non-zero wrench"),
            QpStatus::SetupFailed => f.write_str("QP setup/update rejected by clarabel"),
            QpStatus::Panicked => f.write_str("clarabel panicked"),
            QpStatus::NonFiniteSolution => f.write_str("QP solution not finite"),
            QpStatus::Failed(s) => write!(f, "QP failed: {s:?}"),
        }
    }
}

/// Result of one [`Distributor::solve`](super::Distributor::solve).
///
/// On failure (`!status.is_feasible()`), `limbs`, `total` and `zmp` are those of the last
/// feasible result (all zero before the first one).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DistributionResult {
    /// What happened this cycle.
    pub status: QpStatus,
    /// Wrench of each limb (world frame, moment about its contact position p_i, eq. 8);
    /// zero for limbs not in contact.
    pub limbs: [Wrench; LIMB_COUNT],
    /// Realised total wrench Σ [f_i; p_i × f_i + n_i] about the world origin (eq. 9).
    pub total: Wrench,
    /// Feasible ZMP: centre of pressure of `total` on the plane z = z_ref (module docs).
    pub zmp: Vector3<f64>,
    /// `true` when the α-split of the desired wrench passed the cheap check (status
    /// `NotNeeded`, or a QP run anyway with [`DistributionSettings::always_solve`](super::DistributionSettings::always_solve), whatever
    /// its outcome); `false` when the check rejected it or the input was invalid.
    pub feasible_input: bool,
}

/// Why the active-set method did not deliver a solution (the cycle was then solved by
/// clarabel: a fallback).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ActiveSetFailure {
    /// The iteration cap (`DistributionSettings::active_set_max_iter`) was reached.
    IterationLimit,
    /// A column chosen to enter was numerically dependent on the passive set, or the
    /// passive set outgrew its capacity.
    SingularWorkingSet,
    /// A non-finite value appeared.
    NonFinite,
    /// The KKT residual recomputed at the end exceeded the acceptance bound.
    KktResidual,
}

/// Diagnostics of the most recent QP ([`Distributor::last_qp`](super::Distributor::last_qp)).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct QpInfo {
    /// Solver that produced the result (clarabel also for a fallback).
    pub solver: QpSolver,
    /// Active-set least-squares solves, or clarabel iterations.
    pub iterations: u32,
    /// Number of positive λ (the passive set of the active-set method).
    pub passive: u32,
    /// Normalised objective ‖C λ − d‖² of the module docs (without the ε term), saturated at
    /// `f64::MAX`.
    pub objective: f64,
    /// Relative KKT residual of an active-set solution (at most the documented acceptance
    /// bound); `None` for clarabel.
    pub kkt_residual: Option<f64>,
    /// Why the active-set method was not used this time, if it fell back to clarabel.
    pub fallback: Option<ActiveSetFailure>,
}
