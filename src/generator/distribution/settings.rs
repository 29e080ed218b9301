//! Tuning of the force distribution QP (weights, friction, iteration limit) and its validation.

/// Names of the six wrench components, in the order of [`DistributionSettings::wrench_weight`].
pub const WRENCH_COMPONENTS: [&str; 6] = [
    "force.x", "force.y", "force.z", "moment.x", "moment.y", "moment.z",
];

/// Tuning of the force distribution QP.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DistributionSettings {
    /// Friction coefficient μ of the pyramid edges (±μ, 0, 1), (0, ±μ, 1) (eq. 6). Default 0.7.
    pub friction: f64,
    /// Weight ρ of the deviation of each limb force from its α-split α_i ∘ f_d (eq. 10-12),
    /// relative to the normalised wrench residual. Default 1e-3.
    pub ratio_weight: f64,
    /// Diagonal of W applied to the wrench residual, order [`WRENCH_COMPONENTS`]. The residual
    /// is normalised by the scale s of the module docs (the desired force magnitude unless
    /// the moment about the contacts is larger), so force weights are dimensionless and
    /// moment weights are in 1/m (moment taken about the desired ZMP). Forces must dominate:
    /// a ZMP error e changes the force by about (w_n e / w_f)² relative. Default
    /// [1e3, 1e3, 1e3, 10, 10, 10].
    pub wrench_weight: [f64; 6],
    /// ε of the ε‖λ‖² term making the QP strictly convex (normalised units). Default 1e-9.
    pub regularization: f64,
    /// Iteration limit of clarabel per solve (bounds the cycle time). Default 50.
    pub max_iter: u32,
    /// clarabel's iterative refinement of every KKT solve. Default `false`: about 40 % faster
    /// here and no measurable difference on the tests' and the random sweep's solutions
    /// (termination still uses clarabel's exact residuals and tolerances 1e-8).
    pub iterative_refinement: bool,
    /// Solve the QP every cycle even when the cheap check accepts the α-split (the check is
    /// still evaluated and reported in [`DistributionResult::feasible_input`]). For
    /// verification, or to always get the optimised distribution. Default `false`.
    pub always_solve: bool,
}

impl Default for DistributionSettings {
    fn default() -> Self {
        DistributionSettings {
            friction: 0.7,
            ratio_weight: 1e-3,
            wrench_weight: [1e3, 1e3, 1e3, 10.0, 10.0, 10.0],
            regularization: 1e-9,
            max_iter: 50,
            iterative_refinement: false,
            always_solve: false,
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
    /// Check every field: μ finite and > 0, ρ finite and ≥ 0, every weight finite and > 0,
    /// ε finite and > 0, `max_iter` ≥ 1.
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
        if !(self.ratio_weight.is_finite() && self.ratio_weight >= 0.0) {
            return bad("ratio_weight", self.ratio_weight, "must be finite and >= 0");
        }
        for (k, &w) in self.wrench_weight.iter().enumerate() {
            if !(w.is_finite() && w > 0.0) {
                return bad(W[k], w, "must be finite and > 0");
            }
        }
        if !(self.regularization.is_finite() && self.regularization > 0.0) {
            return bad("regularization", self.regularization, "must be finite and > 0");
        }
        if self.max_iter == 0 {
            return bad("max_iter", 0.0, "must be >= 1");
        }
        Ok(())
    }
}
