//! Tuning of the force distribution QP (weights, friction, solver, iteration limits) and its
//! validation.

/// Default of [`DistributionSettings::moment_ratio_weight`].
pub const MOMENT_RATIO_WEIGHT_DEFAULT: f64 = 0.1;
/// Default of [`DistributionSettings::active_set_max_iter`]: about 3× the most least-squares
/// solves seen on any test QP (35, cold, 4 limbs); a cold 4-limb solve of ≈ 25 takes
/// ≈ 15 µs in benches/qp.rs, so the cap bounds the active-set work to well under 100 µs.
pub const ACTIVE_SET_MAX_ITER_DEFAULT: u32 = 100;

/// Names of the six wrench components, in the order of [`DistributionSettings::wrench_weight`].
pub const WRENCH_COMPONENTS: [&str; 6] = [
    "force.x", "force.y", "force.z", "moment.x", "moment.y", "moment.z",
];

/// Which solver runs the force distribution QP.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum QpSolver {
    /// The warm-started active-set method (Lawson–Hanson NNLS, no allocation); a cycle it
    /// does not solve to its acceptance bound is solved by clarabel (a fallback, counted in
    /// `Distributor::fallbacks`). Default.
    #[default]
    ActiveSet,
    /// clarabel's interior-point method for every QP (fresh solver each time; allocates).
    /// The reference the active-set method is tested against.
    Clarabel,
}

/// Tuning of the force distribution QP.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DistributionSettings {
    /// Friction coefficient μ of the pyramid edges (±μ, 0, 1), (0, ±μ, 1) (eq. 6). Default 0.7.
    pub friction: f64,
    /// Weight ρ of the deviation of each limb force from its α-split α_i ∘ f_d (eq. 10-12),
    /// relative to the normalised wrench residual. Default 1e-3. Must be > 0: with the
    /// moment term below it makes the limb wrenches of the optimum unique.
    pub ratio_weight: f64,
    /// Weight ρ_n of the deviation of each limb moment (about its contact position p_i)
    /// from its α-split moment (eq. 10-12): the deliberate tie-break that fixes how the
    /// moments are shared between limbs (each limb's centre of pressure), in 1/m² of the
    /// normalised moment. Default [`MOMENT_RATIO_WEIGHT_DEFAULT`]. Must be > 0.
    pub moment_ratio_weight: f64,
    /// Diagonal of W applied to the wrench residual, order [`WRENCH_COMPONENTS`]. The residual
    /// is normalised by the scale s of the module docs (the desired force magnitude unless
    /// the moment about the contacts is larger), so force weights are dimensionless and
    /// moment weights are in 1/m (moment taken about the desired ZMP). Forces must dominate:
    /// a ZMP error e changes the force by about (w_n e / w_f)² relative. Default
    /// [1e3, 1e3, 1e3, 10, 10, 10].
    pub wrench_weight: [f64; 6],
    /// ε of the ε‖λ‖² term that makes clarabel's QP strictly convex in λ (normalised
    /// units). It only selects among vertex forces with the same limb wrenches; the
    /// active-set method solves the ε = 0 problem (see the module docs). Default 1e-9.
    pub regularization: f64,
    /// Iteration limit of clarabel per solve (fallback and reference solves). Default 50.
    pub max_iter: u32,
    /// clarabel's tolerances τ (gap, absolute and relative, and feasibility). Default 1e-8
    /// (clarabel's own). An interior-point solution is accurate to ≈ √(τ / μ) in the
    /// normalised limb wrenches (μ = min(ρ, ρ_n)): the tests use 1e-12 for a tight reference.
    pub clarabel_tolerance: f64,
    /// The solver. Default [`QpSolver::ActiveSet`].
    pub solver: QpSolver,
    /// Cap on the least-squares solves of the active-set method per QP (bounds the cycle
    /// time; reaching it is a fallback to clarabel). Default [`ACTIVE_SET_MAX_ITER_DEFAULT`].
    pub active_set_max_iter: u32,
    /// clarabel's iterative refinement of every KKT solve. Default `true` (clarabel's own
    /// default; clarabel only runs for fallbacks and reference solves, and without it the
    /// tight reference tolerance is not reached).
    pub iterative_refinement: bool,
    /// Solve the QP every cycle even when the cheap check accepts the α-split (the check is
    /// still evaluated and reported in [`DistributionResult::feasible_input`](super::DistributionResult::feasible_input)). For
    /// verification, or to always get the optimised distribution. Default `false`.
    pub always_solve: bool,
}

impl Default for DistributionSettings {
    fn default() -> Self {
        DistributionSettings {
            friction: 0.7,
            ratio_weight: 1e-3,
            moment_ratio_weight: MOMENT_RATIO_WEIGHT_DEFAULT,
            wrench_weight: [1e3, 1e3, 1e3, 10.0, 10.0, 10.0],
            regularization: 1e-9,
            max_iter: 50,
            clarabel_tolerance: 1e-8,
            iterative_refinement: true,
            always_solve: false,
            solver: QpSolver::ActiveSet,
            active_set_max_iter: ACTIVE_SET_MAX_ITER_DEFAULT,
        }
    }
}

/// Why [`DistributionSettings`] were rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DistributionError {
    /// A setting is out of range.
    #[error("distribution setting `{field}` = {value}: {message}")]
    Invalid {
        /// Field name, e.g. `friction` or `wrench_weight[3]` (moment.x).
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What is required.
        message: &'static str,
    },
}

impl DistributionError {
    /// The rule that was broken, as a static string (e.g. for `ParamError::OutOfRange`).
    pub fn static_message(&self) -> &'static str {
        match self {
            DistributionError::Invalid { message, .. } => message,
        }
    }
}

impl DistributionSettings {
    /// Check every field: μ finite and > 0, ρ and ρ_n finite and > 0, every weight finite
    /// and > 0, ε finite and > 0, the clarabel tolerance in (0, 1), `max_iter` and `active_set_max_iter` ≥ 1.
    pub fn validate(&self) -> Result<(), DistributionError> {
        const W: [&str; 6] = [
            "wrench_weight[0]",
            "wrench_weight[1]",
            "wrench_weight[2]",
            "wrench_weight[3]",
            "wrench_weight[4]",
            "wrench_weight[5]",
        ];
        let bad = |field, value, message| {
            Err(DistributionError::Invalid {
                field,
                value,
                message,
            })
        };
        if !(self.friction.is_finite() && self.friction > 0.0) {
            return bad("friction", self.friction, "must be finite and > 0");
        }
        if !(self.ratio_weight.is_finite() && self.ratio_weight > 0.0) {
            return bad("ratio_weight", self.ratio_weight, "must be finite and > 0");
        }
        if !(self.moment_ratio_weight.is_finite() && self.moment_ratio_weight > 0.0) {
            return bad(
                "moment_ratio_weight",
                self.moment_ratio_weight,
                "must be finite and > 0",
            );
        }
        for (k, &w) in self.wrench_weight.iter().enumerate() {
            if !(w.is_finite() && w > 0.0) {
                return bad(W[k], w, "must be finite and > 0");
            }
        }
        if !(self.regularization.is_finite() && self.regularization > 0.0) {
            return bad("regularization", self.regularization, "must be finite and > 0");
        }
        if !(self.clarabel_tolerance.is_finite()
            && self.clarabel_tolerance > 0.0
            && self.clarabel_tolerance < 1.0)
        {
            return bad(
                "clarabel_tolerance",
                self.clarabel_tolerance,
                "must be finite, > 0 and < 1",
            );
        }
        if self.max_iter == 0 {
            return bad("max_iter", 0.0, "must be >= 1");
        }
        if self.active_set_max_iter == 0 {
            return bad("active_set_max_iter", 0.0, "must be >= 1");
        }
        Ok(())
    }
}
