//! The QP of the module docs for clarabel (the reference solver and the run-time fallback):
//! the same C and d as the active-set method ([`Problem`]), lifted to a sparse form, built
//! fresh for every solve.
//!
//! With C = Ω G, d = Ω g (Ω = diag of the row weights w_f, w_n, √ρ, √ρ_n, so G and g have
//! unit-weight rows): x = [λ; t], the equalities G λ − t = g (m rows), λ ∈ ℝ₊ⁿ (clarabel
//! `NonnegativeConeT`), P = 2κ blkdiag(ε I, Ω²), q = 0: minimise κ (‖Ω t‖² + ε ‖λ‖²) =
//! κ (‖C λ − d‖² + ε ‖λ‖²) with κ = 1 / min(ρ, ρ_n). (The weights in P rather than in A: with the weights in A, clarabel
//! reports `AlmostSolved` on some random problems at tolerance 1e-8 and cannot reach 1e-10.) A fresh solver per solve makes the answer a function of the problem alone (a
//! solver updated in place answers differently, by up to ≈ 1e-6, from a fresh one), so a
//! fallback cycle gives the same bits whatever the history, e.g. after an FMU state restore.
//! Building allocates (≈ 120 allocations, ≈ 100 kB for 4 limbs); only fallback and reference
//! cycles do it.

use super::problem::{Problem, MAX_LAMBDA, MAX_ROWS};
use super::settings::DistributionSettings;
use super::status::QpStatus;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// clarabel's static regularisation (its default 1e-8 makes it stall, `InsufficientProgress`,
/// on ≈ 5 % of random problems with the objective scale κ; 1e-12: none in 10 000).
const STATIC_REGULARIZATION: f64 = 1e-12;

/// Solve `p` with a fresh clarabel solver; λ (normalised, clamped at 0) into `x`.
/// Returns clarabel's iteration count; anything but `Solved` (a caught panic included) is
/// an error status.
pub(super) fn solve(
    p: &Problem,
    s: &DistributionSettings,
    x: &mut [f64; MAX_LAMBDA],
) -> Result<u32, QpStatus> {
    let (n, m) = (p.n, p.m);
    if n == 0 {
        return Err(QpStatus::NoContact);
    }
    let n_x = n + m;
    // P: upper triangle (diagonal only).
    let p_col: Vec<usize> = (0..=n_x).collect();
    let p_row: Vec<usize> = (0..n_x).collect();
    // Objective scale κ = 1 / min(ρ, ρ_n): the softest curvature of the objective becomes
    // O(1), so clarabel's absolute gap tolerance does not decide the split between limbs.
    let kappa = 1.0 / s.ratio_weight.min(s.moment_ratio_weight);
    let p_val: Vec<f64> = (0..n_x)
        .map(|c| {
            if c < n {
                2.0 * s.regularization * kappa
            } else {
                2.0 * p.row_weight(c - n).powi(2) * kappa
            }
        })
        .collect();
    let pm = CscMatrix::new(n_x, n_x, p_col, p_row, p_val);
    // A = [C −I; −I 0]: the 12 structural nonzeros of every λ column (total-wrench rows and
    // the limb's rows), then the −1 of λ ≥ 0; one −1 per t column.
    let mut a_col = Vec::with_capacity(n_x + 1);
    let mut a_row = Vec::with_capacity(13 * n + m);
    let mut a_val = Vec::with_capacity(13 * n + m);
    let mut c = [0.0; MAX_ROWS];
    a_col.push(0);
    for j in 0..n {
        p.column(j, &mut c);
        let b = p.limb_rows(p.cols[j].limb as usize);
        for r in (0..6).chain(b..b + 6) {
            a_row.push(r);
            a_val.push(c[r] / p.row_weight(r));
        }
        a_row.push(m + j);
        a_val.push(-1.0);
        a_col.push(a_row.len());
    }
    for r in 0..m {
        a_row.push(r);
        a_val.push(-1.0);
        a_col.push(a_row.len());
    }
    let am = CscMatrix::new(m + n, n_x, a_col, a_row, a_val);
    let mut b = vec![0.0; m + n];
    for (r, br) in b[..m].iter_mut().enumerate() {
        *br = p.d[r] / p.row_weight(r);
    }
    let q = vec![0.0; n_x];
    let cones = [SupportedConeT::ZeroConeT(m), SupportedConeT::NonnegativeConeT(n)];
    let tol = s.clarabel_tolerance;
    let settings = DefaultSettings::<f64> {
        verbose: false,
        max_iter: s.max_iter,
        iterative_refinement_enable: s.iterative_refinement,
        tol_gap_abs: tol,
        tol_gap_rel: tol,
        tol_feas: tol,
        static_regularization_constant: STATIC_REGULARIZATION,
        ..DefaultSettings::default()
    };
    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut solver = DefaultSolver::new(&pm, &q, &am, &b, &cones, settings).ok()?;
        solver.solve();
        Some((
            solver.solution.status,
            solver.solution.iterations,
            solver.solution.x,
        ))
    }));
    let (status, iterations, sol) = match run {
        Err(_) => return Err(QpStatus::Panicked),
        Ok(None) => return Err(QpStatus::SetupFailed),
        Ok(Some(r)) => r,
    };
    if status != SolverStatus::Solved {
        return Err(QpStatus::Failed(status));
    }
    if sol.len() < n || !sol[..n].iter().all(|v| v.is_finite()) {
        return Err(QpStatus::NonFiniteSolution);
    }
    for (xj, &v) in x[..n].iter_mut().zip(&sol[..n]) {
        *xj = v.max(0.0);
    }
    Ok(iterations)
}
