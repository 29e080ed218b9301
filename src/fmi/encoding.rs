//! Integer encodings of core enums for the FMU's Integer outputs: the core keeps its enums,
//! the stable numbers the modelDescription documents belong to this layer.

use crate::generator::distribution::{QpStatus, SolverStatus};

/// The `qpStatus` output: 0 = not needed, 1 = solved, 2 = invalid input, 3 = no contact,
/// 4 = setup failed, 5 = solver panicked, 6 = non-finite solution, 10 + clarabel's status
/// number for any other solver outcome (Unsolved 10, PrimalInfeasible 12, DualInfeasible 13,
/// AlmostSolved 14, AlmostPrimalInfeasible 15, AlmostDualInfeasible 16, MaxIterations 17,
/// MaxTime 18, NumericalError 19, InsufficientProgress 20, CallbackTerminated 21).
pub fn qp_status_code(status: &QpStatus) -> i32 {
    match status {
        QpStatus::NotNeeded => 0,
        QpStatus::Solved => 1,
        QpStatus::InvalidInput { .. } => 2,
        QpStatus::NoContact => 3,
        QpStatus::SetupFailed => 4,
        QpStatus::Panicked => 5,
        QpStatus::NonFiniteSolution => 6,
        QpStatus::Failed(s) => match s {
            SolverStatus::Unsolved => 10,
            SolverStatus::Solved => 11,
            SolverStatus::PrimalInfeasible => 12,
            SolverStatus::DualInfeasible => 13,
            SolverStatus::AlmostSolved => 14,
            SolverStatus::AlmostPrimalInfeasible => 15,
            SolverStatus::AlmostDualInfeasible => 16,
            SolverStatus::MaxIterations => 17,
            SolverStatus::MaxTime => 18,
            SolverStatus::NumericalError => 19,
            SolverStatus::InsufficientProgress => 20,
            SolverStatus::CallbackTerminated => 21,
        },
    }
}
