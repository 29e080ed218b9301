//! Feasible ZMP by optimization-based force distribution (paper §IV-A, last paragraph).
//!
//! The generated ZMP (in multi-contact: the required total wrench of eq. 3) may leave the
//! support region, e.g. when the contact timing is adjusted (paper Fig. 8 b, c). This module
//! turns the desired total wrench into the closest wrench the current contacts can realise
//! and reports the matching feasible ZMP and per-limb wrenches.
//!
//! # Contact model (eq. 4-7)
//!
//! Limb i in contact has the polygon vertices `v_j` (limb frame) at the world points
//! p_ij = p_i + R_i [v_j; 0] (eq. 4). Each vertex force is a non-negative combination of the
//! [`PYRAMID_EDGES`] = 4 edges of a friction pyramid (eq. 6),
//! f_ij = Σ_k λ_ijk e_ijk, λ_ijk ≥ 0, with e_ijk = R_i ê_k and ê_k the normalised
//! (±μ, 0, 1), (0, ±μ, 1) in the limb frame (z = surface normal). This pyramid is the one
//! inscribed in the Coulomb cone: |f_t1| + |f_t2| ≤ μ f_n. The total wrench about the world
//! origin is A λ with the columns of eq. 7 summed as in eq. 5: [e_ijk; p_ij × e_ijk].
//!
//! # Cheap check (no QP)
//!
//! The α-split of eq. 10-12 ([`wrench::distribute`]) is tested limb by limb, in the limb frame:
//! normal force ≥ 0, force inside the pyramid, centre of pressure inside the contact polygon
//! and the yaw moment not exceeding what the remaining friction can surely produce (see
//! [`Distributor::solve`]). If every limb passes, the α-split *is* realisable by eq. 6-7 and is
//! returned unchanged ([`QpStatus::NotNeeded`]). The check is sufficient, not necessary: a
//! rejected but realisable split only costs a QP, whose optimum then reproduces the desired
//! wrench up to the weight trade-offs (≈ 1e-10 relative in force, ≈ 1e-5 m in ZMP in the
//! tests).
//!
//! # QP
//!
//! With a scale s > 0 (the larger of the desired force magnitude and the desired moment
//! magnitude about the vertex centroid, usually the force; the problem is positively
//! homogeneous, so the normalised problem is solved and λ is multiplied back by s), clarabel
//! solves
//!
//! minimise ‖W M (A λ − w_d)‖² + ρ Σ_i ‖f_i(λ) − α_i ∘ f_d‖² + ε ‖λ‖²   subject to λ ≥ 0,
//!
//! where W = diag(`wrench_weight`), ρ = `ratio_weight`, ε = `regularization`, and M moves the
//! moment residual to the *desired ZMP* (so the moment term is f_z² ‖ZMP − ZMP_d‖² plus the yaw
//! residual, and scaling the force does not buy ZMP accuracy). It is lifted to a sparse form:
//! x = [λ; r; d] with the equalities A λ − r = w_d (6 rows), F_i λ − d_i = α_i ∘ f_d (3 rows per
//! limb in contact), λ ∈ ℝ₊ⁿ (clarabel `NonnegativeConeT`), and
//! P = blkdiag(2ε I, 2 Mᵀ W² M, 2ρ I), q = 0. The desired wrench and the ratios only enter the
//! right-hand side b; the desired ZMP only enters the 6×6 block of P (q stays 0). Between
//! cycles with the same contacts the solver is therefore kept and only `update_b` and
//! `update_P` (values, same sparsity) are called before re-solving: no rebuild. The sparsity
//! depends only on the contact *shape* (which limbs are in contact and their vertex counts);
//! a new position, rotation or polygon of the same shape only changes the values of A, which
//! are loaded with `update_A` (A keeps all 10 entries of every λ column, structural zeros
//! included, and clarabel's presolve and zero dropping are disabled so updates are allowed).
//! Solvers are cached per shape (up to [`MAX_CACHED_SOLVERS`]); one is built only the first
//! time a shape is met (or after a settings change).
//!
//! Why the lifted form rather than a dense P = 2(AᵀW²A + …) with the desired wrench in q
//! (`update_q`): the dense form makes the KKT factorisation dense in λ; measured with clarabel
//! 0.11 it is 1.5× (2 limbs) to 3× (4 limbs) slower than the lifted form. Both keep the
//! solver across cycles.
//!
//! # Realised ZMP
//!
//! The ZMP reported is the point on the horizontal plane z = z_ref where the horizontal
//! components of the realised total moment vanish (the centre of pressure of the total wrench
//! on that plane), z_ref = Σ α_zi p_zi / Σ α_zi over the limbs in contact (= Σ α_zi p_zi of the
//! generator when the ratios sum to 1, eq. 13). On flat ground this is the usual ZMP; for
//! non-coplanar contacts it is the "pseudo-ZMP" of the total wrench on that plane. When the
//! realised vertical force is not positive the ZMP is undefined and the representative point
//! (Σ α_zi p_xi, Σ α_zi p_yi, z_ref) (normalised likewise) is reported instead.
//!
//! # Failures
//!
//! Every solve checks clarabel's [`SolverStatus`]. Anything but `Solved` (including
//! `AlmostSolved`), non-finite input, an unusable contact, a solver setup error or a panic
//! inside clarabel yields a failure [`QpStatus`], counted in [`Distributor::failures`]; the result
//! then carries the last feasible solution (never NaN, never a panic). Nothing is printed
//! (clarabel's `verbose` is off).
//!
//! # Allocation
//!
//! The cheap path allocates nothing. On the QP path this module allocates nothing per cycle
//! either (b and the values of A and P are preallocated and passed to clarabel's in-place
//! updaters, which do not allocate). clarabel's `solve` itself makes one allocation per call
//! (≈ 400 bytes, freed before it returns): it resets its internal `Timers` at the start of
//! every solve (`clarabel/src/timers/timers.rs`, `reset_timer("solve")` replaces the sub-timer
//! `HashMap`) and the first `start_subtimer` re-creates the map's table. This cannot be turned
//! off through clarabel's API. Building a solver for a new contact shape allocates the
//! matrices and clarabel's workspace (≈ 120 allocations, ≈ 160 kB for 4 limbs).
//! `tests/distribution.rs` measures all of this with a counting global allocator.

use super::limb::LIMB_COUNT;
use super::plan::{Contact, MAX_VERTICES};
use super::wrench::{self, Wrench};
use clarabel::algebra::CscMatrix;
/// clarabel's solver status, carried by [`QpStatus::Failed`].
pub use clarabel::solver::SolverStatus;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SupportedConeT};
use nalgebra::{Matrix3, Matrix6, Vector2, Vector3};

/// Number of edges of the polyhedral friction cone at every contact vertex (N_j = 4, eq. 6).
pub const PYRAMID_EDGES: usize = 4;

/// Names of the six wrench components, in the order of [`DistributionSettings::wrench_weight`].
pub const WRENCH_COMPONENTS: [&str; 6] = [
    "force.x", "force.y", "force.z", "moment.x", "moment.y", "moment.z",
];

/// The active contacts of one cycle: `Some(contact)` for each limb in contact
/// (index = `Limb::index`). Only `position`, `rotation`, `vertices` and `n_vertices` are used;
/// the surface normal is the z column of `rotation` (eq. 4).
pub type ContactSet<'a> = [Option<&'a Contact>; LIMB_COUNT];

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

/// Outcome of one [`Distributor::solve`].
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

/// Result of one [`Distributor::solve`].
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
    /// `NotNeeded`, or a QP run anyway with [`DistributionSettings::always_solve`], whatever
    /// its outcome); `false` when the check rejected it or the input was invalid.
    pub feasible_input: bool,
}

/// Centre of pressure of wrench `w` (moment about the world origin) on the horizontal plane
/// at height `z`: the point q = (x, y, z) where the horizontal components of w's moment about
/// q vanish, x = (z f_x − n_y)/f_z, y = (z f_y + n_x)/f_z. `None` if f_z is not positive
/// (relative to ‖f‖) or the result is not finite.
pub fn zmp_on_plane(w: &Wrench, z: f64) -> Option<Vector3<f64>> {
    let f = &w.force;
    let n = &w.moment;
    if !(f.z > 1e-9 * f.norm()) {
        return None;
    }
    let q = Vector3::new((z * f.x - n.y) / f.z, (z * f.y + n.x) / f.z, z);
    if q.iter().all(|v| v.is_finite()) {
        Some(q)
    } else {
        None
    }
}

/// The contact geometry that determines the QP structure (cache key of the solver).
#[derive(Clone, Copy, Debug, PartialEq)]
struct LimbGeom {
    position: Vector3<f64>,
    rotation: Matrix3<f64>,
    vertices: [Vector2<f64>; MAX_VERTICES],
    n_vertices: usize,
}

impl LimbGeom {
    fn of(c: &Contact) -> Self {
        LimbGeom {
            position: c.position,
            rotation: c.rotation,
            vertices: c.vertices,
            n_vertices: c.n_vertices,
        }
    }

    /// Same geometry as `c` (exact comparison of the used fields).
    fn matches(&self, c: &Contact) -> bool {
        self.n_vertices == c.n_vertices
            && self.position == c.position
            && self.rotation == c.rotation
            && self.vertices[..self.n_vertices.min(MAX_VERTICES)]
                == c.vertices[..c.n_vertices.min(MAX_VERTICES)]
    }
}

fn same_config(key: &[Option<LimbGeom>; LIMB_COUNT], contacts: &ContactSet) -> bool {
    key.iter().zip(contacts.iter()).all(|(k, c)| match (k, c) {
        (None, None) => true,
        (Some(k), Some(c)) => k.matches(c),
        _ => false,
    })
}

/// Check one contact is usable; `Err(field)` names the problem.
fn validate_contact(c: &Contact) -> Result<(), InputField> {
    if !c.position.iter().all(|v| v.is_finite()) {
        return Err(InputField::ContactPosition);
    }
    let r = &c.rotation;
    if !r.iter().all(|v| v.is_finite()) {
        return Err(InputField::ContactRotation);
    }
    let err = (r.transpose() * r - Matrix3::identity()).amax();
    if !(err <= 1e-6 && r.determinant() > 0.0) {
        return Err(InputField::ContactRotation);
    }
    let m = c.n_vertices;
    if !(3..=MAX_VERTICES).contains(&m) {
        return Err(InputField::ContactVertexCount);
    }
    let v = &c.vertices[..m];
    if !v.iter().all(|p| p.x.is_finite() && p.y.is_finite()) {
        return Err(InputField::ContactVertices);
    }
    // Convex and counter-clockwise: every vertex on the left of (or on) every edge.
    let mut area2 = 0.0;
    for j in 0..m {
        let a = v[j];
        let b = v[(j + 1) % m];
        area2 += a.x * b.y - a.y * b.x;
        let e = b - a;
        for p in v {
            if cross2(&e, &(p - a)) < -1e-12 {
                return Err(InputField::ContactVertices);
            }
        }
    }
    if !(area2 > 1e-12) {
        return Err(InputField::ContactVertices);
    }
    Ok(())
}

fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Length tolerance of the cheap check [m].
const GEOM_TOL: f64 = 1e-9;

/// Cheap sufficient test that wrench (f, n) (world, moment about p_i) is realisable by
/// pyramid forces at the vertices of contact `c` (eq. 6-8). See [`Distributor::solve`].
fn limb_feasible(c: &Contact, w: &Wrench, mu: f64) -> bool {
    let rt = c.rotation.transpose();
    let f = rt * w.force;
    let n = rt * w.moment;
    if !(f.z > 0.0) {
        // Only a zero wrench is realisable without normal force.
        return w.force == Vector3::zeros() && w.moment == Vector3::zeros();
    }
    let slack = mu * f.z - (f.x.abs() + f.y.abs());
    if slack < -1e-12 * mu * f.z {
        return false;
    }
    let slack = slack.max(0.0);
    let cop = Vector2::new(-n.y / f.z, n.x / f.z);
    let v = &c.vertices[..c.n_vertices];
    let m = v.len();
    for j in 0..m {
        let a = v[j];
        let e = v[(j + 1) % m] - a;
        if cross2(&e, &(cop - a)) < -GEOM_TOL * e.norm() {
            return false;
        }
    }
    // Yaw: distributing f with barycentric weights β_j of the CoP yields the moment cop × f;
    // the extra yaw τ' is produced by tangential forces t_j = γ β_j e_z × (v_j − cop)
    // (Σ t_j = 0), which fit in the remaining friction β_j·slack if √2 |γ| |v_j − cop| ≤ slack.
    let tau = n.z - (cop.x * f.y - cop.y * f.x);
    if tau.abs() <= 1e-12 * (n.norm() + f.norm()) {
        return true;
    }
    for j in 1..m - 1 {
        let (a, b, d) = (v[0], v[j], v[j + 1]);
        let area = cross2(&(b - a), &(d - a));
        if !(area > 0.0) {
            continue;
        }
        let mut beta = [
            cross2(&(b - cop), &(d - cop)) / area,
            cross2(&(d - cop), &(a - cop)) / area,
            cross2(&(a - cop), &(b - cop)) / area,
        ];
        if beta.iter().any(|&x| x < -1e-9) {
            continue;
        }
        let sum: f64 = beta.iter().map(|x| x.max(0.0)).sum();
        for x in &mut beta {
            *x = x.max(0.0) / sum;
        }
        let pts = [a, b, d];
        let mut dmax = 0.0f64;
        let mut moment = 0.0;
        for k in 0..3 {
            let dist = (pts[k] - cop).norm();
            if beta[k] > 1e-12 {
                dmax = dmax.max(dist);
            }
            moment += beta[k] * dist * dist;
        }
        return dmax > 0.0 && tau.abs() <= slack * moment / (std::f64::consts::SQRT_2 * dmax);
    }
    false
}

/// Sparsity shape of a QP: the vertex count of each limb in contact (0 = not in contact).
/// Two configurations with the same shape share one solver; only A's values differ.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Shape([usize; LIMB_COUNT]);

impl Shape {
    fn of(contacts: &ContactSet) -> Self {
        Shape(contacts.map(|c| c.map_or(0, |c| c.n_vertices)))
    }
}

/// Most clarabel solvers kept at once (one per contact shape: the limbs in contact and their
/// vertex counts; the least recently used is evicted).
/// A walking plan uses a handful of shapes (double support, each single support, quadruped
/// phases), so after each shape was met once no solver is built any more.
pub const MAX_CACHED_SOLVERS: usize = 8;

/// Index layout of the QP of one [`Shape`].
#[derive(Clone, Copy, Debug)]
struct Layout {
    /// First λ of each limb in contact.
    offset: [usize; LIMB_COUNT],
    /// Index of each limb in contact among the limbs in contact (rows of the ratio term).
    active: [Option<usize>; LIMB_COUNT],
    n_active: usize,
    n_lambda: usize,
}

impl Layout {
    fn of(shape: Shape) -> Self {
        let mut l = Layout {
            offset: [0; LIMB_COUNT],
            active: [None; LIMB_COUNT],
            n_active: 0,
            n_lambda: 0,
        };
        for (i, &m) in shape.0.iter().enumerate() {
            if m > 0 {
                l.offset[i] = l.n_lambda;
                l.active[i] = Some(l.n_active);
                l.n_active += 1;
                l.n_lambda += PYRAMID_EDGES * m;
            }
        }
        l
    }

    /// Rows of the equality constraints: 6 wrench rows + 3 ratio rows per limb in contact.
    fn n_eq(&self) -> usize {
        6 + 3 * self.n_active
    }

    /// Variables x = [λ; r; d].
    fn n_x(&self) -> usize {
        self.n_lambda + self.n_eq()
    }
}

/// Geometry-dependent data of a QP: edges, lever arms and the values of A.
struct Geometry {
    key: [Option<LimbGeom>; LIMB_COUNT],
    /// Moment reference of the A rows: centroid of all contact vertices (world).
    center: Vector3<f64>,
    /// Largest distance the moment reference point may be moved from `center` [m].
    radius: f64,
    /// Pyramid edges e_ijk in world coordinates (same for all vertices of a limb).
    edges: [[Vector3<f64>; PYRAMID_EDGES]; LIMB_COUNT],
    /// R_i v_j: vertex positions relative to p_i, world axes.
    arm: [[Vector3<f64>; MAX_VERTICES]; LIMB_COUNT],
}

impl Geometry {
    /// Compute the geometry of `contacts` (of shape `layout`) and write the values of A
    /// (column order of [`Qp::build`]) into `a_nz` (already of the right length).
    fn load(
        &mut self,
        contacts: &ContactSet,
        layout: &Layout,
        edges_local: &[Vector3<f64>; PYRAMID_EDGES],
        a_nz: &mut [f64],
    ) {
        let mut center = Vector3::zeros();
        let mut n_points = 0usize;
        for (i, c) in contacts.iter().enumerate() {
            self.key[i] = c.map(LimbGeom::of);
            let Some(c) = c else { continue };
            for k in 0..PYRAMID_EDGES {
                self.edges[i][k] = c.rotation * edges_local[k];
            }
            for j in 0..c.n_vertices {
                let v = c.vertices[j];
                self.arm[i][j] = c.rotation * Vector3::new(v.x, v.y, 0.0);
                center += c.position + self.arm[i][j];
                n_points += 1;
            }
        }
        center /= n_points.max(1) as f64;
        let mut radius = 0.0f64;
        let mut t = 0;
        for (i, c) in contacts.iter().enumerate() {
            let Some(c) = c else { continue };
            for j in 0..c.n_vertices {
                let lever = c.position + self.arm[i][j] - center;
                radius = radius.max(lever.norm());
                for e in &self.edges[i] {
                    let m = lever.cross(e);
                    for v in [e.x, e.y, e.z, m.x, m.y, m.z, e.x, e.y, e.z, -1.0] {
                        a_nz[t] = v;
                        t += 1;
                    }
                }
            }
        }
        for v in &mut a_nz[t..t + layout.n_eq()] {
            *v = -1.0;
        }
        self.center = center;
        self.radius = radius + 1.0;
    }
}

/// One built QP: a clarabel solver for one contact [`Shape`] and its in-place buffers.
struct Qp {
    shape: Shape,
    layout: Layout,
    geom: Geometry,
    solver: DefaultSolver<f64>,
    /// Values of A (updated in place on a geometry change; sparsity fixed by the shape).
    a_nz: Vec<f64>,
    /// Right-hand side (updated in place each cycle).
    b: Vec<f64>,
    /// Values of P (updated in place each cycle; sparsity fixed).
    p_nz: Vec<f64>,
    /// Positions in `p_nz` of the upper triangle of the 6×6 residual block, column-major.
    p_rr: [usize; 21],
    /// Value of the use counter when this QP was last used (LRU eviction).
    last_used: u64,
}

impl Qp {
    /// Build the QP of the (validated, non-empty) configuration `contacts`.
    ///
    /// x = [λ; r; d]; rows: 6 wrench rows G λ − r = w_d (moments about the vertex centroid),
    /// 3 ratio rows per limb F_i λ − d_i = α_i ∘ f_d, then λ ≥ 0 (−λ + s = 0, s ∈ ℝ₊ⁿ).
    fn build(
        contacts: &ContactSet,
        settings: &DistributionSettings,
        edges_local: &[Vector3<f64>; PYRAMID_EDGES],
    ) -> Result<Qp, QpStatus> {
        let s = settings;
        let shape = Shape::of(contacts);
        let layout = Layout::of(shape);
        if layout.n_lambda == 0 {
            return Err(QpStatus::NoContact);
        }
        let (n_lambda, n_eq, n_x) = (layout.n_lambda, layout.n_eq(), layout.n_x());
        let n_rows = n_eq + n_lambda;

        // P: upper triangle, column by column: 2ε I, the 6×6 residual block, 2ρ I.
        let mut p_col = Vec::with_capacity(n_x + 1);
        let mut p_row = Vec::with_capacity(n_x + 21);
        let mut p_val = Vec::with_capacity(n_x + 21);
        let mut p_rr = [0usize; 21];
        p_col.push(0);
        for col in 0..n_lambda {
            p_row.push(col);
            p_val.push(2.0 * s.regularization);
            p_col.push(p_row.len());
        }
        let mut t = 0;
        for q in 0..6 {
            for r in 0..=q {
                p_rr[t] = p_row.len();
                t += 1;
                p_row.push(n_lambda + r);
                p_val.push(if r == q {
                    2.0 * s.wrench_weight[q] * s.wrench_weight[q]
                } else {
                    0.0
                });
            }
            p_col.push(p_row.len());
        }
        for a in 0..3 * layout.n_active {
            p_row.push(n_lambda + 6 + a);
            p_val.push(2.0 * s.ratio_weight);
            p_col.push(p_row.len());
        }
        let p = CscMatrix::new(n_x, n_x, p_col, p_row, p_val.clone());

        // A = [G −I 0; F 0 −I; −I 0 0]: pattern from the shape, values from the geometry.
        // Every λ column stores all 10 entries (structural zeros kept) so that any geometry
        // of the same shape fits the same pattern (update_A).
        let nnz = 10 * n_lambda + n_eq;
        let mut a_col = Vec::with_capacity(n_x + 1);
        let mut a_row = Vec::with_capacity(nnz);
        a_col.push(0);
        for (i, &m) in shape.0.iter().enumerate() {
            let Some(l) = layout.active[i] else { continue };
            for _ in 0..PYRAMID_EDGES * m {
                let col = a_col.len() - 1;
                a_row.extend(0..6);
                a_row.extend(6 + 3 * l..9 + 3 * l);
                a_row.push(n_eq + col);
                a_col.push(a_row.len());
            }
        }
        for r in 0..n_eq {
            a_row.push(r);
            a_col.push(a_row.len());
        }
        let mut a_nz = vec![0.0; nnz];
        let mut geom = Geometry {
            key: [None; LIMB_COUNT],
            center: Vector3::zeros(),
            radius: 0.0,
            edges: [[Vector3::zeros(); PYRAMID_EDGES]; LIMB_COUNT],
            arm: [[Vector3::zeros(); MAX_VERTICES]; LIMB_COUNT],
        };
        geom.load(contacts, &layout, edges_local, &mut a_nz);
        let a = CscMatrix::new(n_rows, n_x, a_col, a_row, a_nz.clone());
        let b = vec![0.0; n_rows];
        let q = vec![0.0; n_x];
        let cones = [
            SupportedConeT::ZeroConeT(n_eq),
            SupportedConeT::NonnegativeConeT(n_lambda),
        ];
        let settings = DefaultSettings::<f64> {
            verbose: false,
            presolve_enable: false,
            input_sparse_dropzeros: false,
            max_iter: s.max_iter,
            iterative_refinement_enable: s.iterative_refinement,
            ..DefaultSettings::default()
        };
        let solver =
            DefaultSolver::new(&p, &q, &a, &b, &cones, settings).map_err(|_| QpStatus::SetupFailed)?;
        if !solver.is_data_update_allowed() {
            return Err(QpStatus::SetupFailed);
        }
        Ok(Qp {
            shape,
            layout,
            geom,
            solver,
            a_nz,
            b,
            p_nz: p_val,
            p_rr,
            last_used: 0,
        })
    }

    /// Load a new geometry of the same shape into the solver (values of A only, no rebuild).
    fn set_geometry(&mut self, contacts: &ContactSet, edges_local: &[Vector3<f64>; PYRAMID_EDGES]) -> bool {
        self.geom
            .load(contacts, &self.layout, edges_local, &mut self.a_nz);
        self.solver.update_A(&self.a_nz).is_ok()
    }
}

/// Optimization-based force distribution: built once, reused every control cycle.
///
/// Owns the clarabel solvers (up to [`MAX_CACHED_SOLVERS`], one per contact shape), their
/// in-place update buffers and the last feasible result.
///
/// `Clone` and serde (FMU state save/restore) carry the settings, the last feasible result,
/// the vertex forces and the counters, but not the clarabel solvers (which support neither):
/// a clone or a restored distributor rebuilds its solvers when it needs them (counted in
/// [`Distributor::rebuilds`]); the results are the same.
pub struct Distributor {
    settings: DistributionSettings,
    /// Pyramid edges ê_k in the limb frame (eq. 6).
    edges_local: [Vector3<f64>; PYRAMID_EDGES],
    /// Last validated contact geometry (skips re-validation while unchanged).
    validated: Option<[Option<LimbGeom>; LIMB_COUNT]>,
    /// Solver cache, capacity [`MAX_CACHED_SOLVERS`] reserved up front.
    cache: Vec<Qp>,
    vertex_forces: [[Vector3<f64>; MAX_VERTICES]; LIMB_COUNT],
    vertex_count: [usize; LIMB_COUNT],
    last_feasible: DistributionResult,
    last_failure: Option<QpStatus>,
    last_iterations: u32,
    rebuilds: u64,
    geometry_updates: u64,
    qp_solves: u64,
    failures: u64,
}

impl Clone for Distributor {
    /// Everything but the clarabel solvers, which the clone rebuilds when needed.
    fn clone(&self) -> Self {
        let mut d = Distributor::restore(self.snapshot());
        d.validated = self.validated;
        d
    }
}

impl serde::Serialize for Distributor {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.snapshot().serialize(serializer)
    }
}

impl<'de> serde::Deserialize<'de> for Distributor {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let s = Snapshot::deserialize(deserializer)?;
        s.settings.validate().map_err(serde::de::Error::custom)?;
        Ok(Distributor::restore(s))
    }
}

impl std::fmt::Debug for Distributor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Distributor")
            .field("settings", &self.settings)
            .field("cached_solvers", &self.cache.len())
            .field("last_feasible", &self.last_feasible)
            .field("last_failure", &self.last_failure)
            .field("rebuilds", &self.rebuilds)
            .field("geometry_updates", &self.geometry_updates)
            .field("qp_solves", &self.qp_solves)
            .field("failures", &self.failures)
            .finish()
    }
}

/// Pyramid edges ê_k in the limb frame: normalised (±μ, 0, 1), (0, ±μ, 1) (eq. 6).
fn pyramid_edges(mu: f64) -> [Vector3<f64>; PYRAMID_EDGES] {
    let k = 1.0 / (1.0 + mu * mu).sqrt();
    [
        Vector3::new(mu, 0.0, 1.0) * k,
        Vector3::new(-mu, 0.0, 1.0) * k,
        Vector3::new(0.0, mu, 1.0) * k,
        Vector3::new(0.0, -mu, 1.0) * k,
    ]
}

/// What `Clone` and serde keep of a [`Distributor`] (everything but the solvers).
#[derive(Clone, Copy, serde::Serialize, serde::Deserialize)]
struct Snapshot {
    settings: DistributionSettings,
    last_feasible: DistributionResult,
    vertex_forces: [[Vector3<f64>; MAX_VERTICES]; LIMB_COUNT],
    vertex_count: [usize; LIMB_COUNT],
    last_failure: Option<QpStatus>,
    last_iterations: u32,
    rebuilds: u64,
    geometry_updates: u64,
    qp_solves: u64,
    failures: u64,
}

impl Distributor {
    /// Build a distributor (no solver yet: one is built at the first QP of each contact shape).
    pub fn new(settings: DistributionSettings) -> Result<Self, DistributionError> {
        settings.validate()?;
        Ok(Distributor::restore(Snapshot {
            settings,
            last_feasible: DistributionResult::default(),
            vertex_forces: [[Vector3::zeros(); MAX_VERTICES]; LIMB_COUNT],
            vertex_count: [0; LIMB_COUNT],
            last_failure: None,
            last_iterations: 0,
            rebuilds: 0,
            geometry_updates: 0,
            qp_solves: 0,
            failures: 0,
        }))
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            settings: self.settings,
            last_feasible: self.last_feasible,
            vertex_forces: self.vertex_forces,
            vertex_count: self.vertex_count,
            last_failure: self.last_failure,
            last_iterations: self.last_iterations,
            rebuilds: self.rebuilds,
            geometry_updates: self.geometry_updates,
            qp_solves: self.qp_solves,
            failures: self.failures,
        }
    }

    /// Restore from a snapshot whose settings are valid (no solver: built when needed).
    fn restore(s: Snapshot) -> Self {
        Distributor {
            settings: s.settings,
            edges_local: pyramid_edges(s.settings.friction),
            validated: None,
            cache: Vec::with_capacity(MAX_CACHED_SOLVERS),
            vertex_forces: s.vertex_forces,
            vertex_count: s.vertex_count.map(|n| n.min(MAX_VERTICES)),
            last_feasible: s.last_feasible,
            last_failure: s.last_failure,
            last_iterations: s.last_iterations,
            rebuilds: s.rebuilds,
            geometry_updates: s.geometry_updates,
            qp_solves: s.qp_solves,
            failures: s.failures,
        }
    }

    /// The settings in force.
    pub fn settings(&self) -> &DistributionSettings {
        &self.settings
    }

    /// Replace the settings (validated first; on error nothing changes). All cached solvers
    /// are dropped if anything changed (rebuilt at the next QP of each shape).
    pub fn set_settings(&mut self, settings: DistributionSettings) -> Result<(), DistributionError> {
        settings.validate()?;
        if settings != self.settings {
            self.settings = settings;
            self.edges_local = pyramid_edges(settings.friction);
            self.cache.clear();
        }
        Ok(())
    }

    /// Change the friction coefficient μ (eq. 6), e.g. a tunable FMU parameter. Must be finite
    /// and > 0; on error nothing changes. Solvers are rebuilt at the next QP if μ changed.
    pub fn set_friction(&mut self, friction: f64) -> Result<(), DistributionError> {
        self.set_settings(DistributionSettings {
            friction,
            ..self.settings
        })
    }

    /// How many clarabel solvers were built: once per contact shape (set of limbs in contact
    /// and their vertex counts) while it stays in the cache, after a settings change, and
    /// after a clarabel panic.
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// How many times a cached solver got a new contact geometry (positions, rotations or
    /// polygons of the same shape) through clarabel's in-place `update_A` instead of a rebuild.
    pub fn geometry_updates(&self) -> u64 {
        self.geometry_updates
    }

    /// How many QPs were attempted (cheap-path cycles excluded).
    pub fn qp_solves(&self) -> u64 {
        self.qp_solves
    }

    /// How many cycles ended with a failure status.
    pub fn failures(&self) -> u64 {
        self.failures
    }

    /// Status of the most recent failure, if any (the "log" of failures).
    pub fn last_failure(&self) -> Option<QpStatus> {
        self.last_failure
    }

    /// clarabel iterations of the most recent QP.
    pub fn last_iterations(&self) -> u32 {
        self.last_iterations
    }

    /// The last feasible result (what a failure returns).
    pub fn last_feasible(&self) -> &DistributionResult {
        &self.last_feasible
    }

    /// World-frame forces f_ij at the contact vertices p_ij of `limb` (eq. 6), from the most
    /// recent [`QpStatus::Solved`] QP (the same order as the contact's `vertices`). Empty for a
    /// limb not in contact in that QP and before the first QP.
    pub fn vertex_forces(&self, limb: usize) -> &[Vector3<f64>] {
        match self.vertex_forces.get(limb) {
            Some(v) => &v[..self.vertex_count[limb]],
            None => &[],
        }
    }

    /// Distribute the desired total wrench `desired` (world frame, moment about the world
    /// origin, eq. 3) over the limbs in `contacts` with the ratios `alpha` (eq. 12).
    ///
    /// 1. Input check: non-finite wrench/ratios or unusable contacts → `InvalidInput`.
    /// 2. Cheap check of the α-split (no QP, no allocation). For every limb, in its frame:
    ///    a limb not in contact must get a zero wrench; a limb in contact needs f_n > 0 (or a
    ///    zero wrench), |f_t1| + |f_t2| ≤ μ f_n, the CoP (−n_y/f_n, n_x/f_n) inside the polygon,
    ///    and the yaw moment beyond cop × f within what the friction slack surely produces
    ///    (constructive bound with the CoP's barycentric weights in a fan triangle). All pass
    ///    → `NotNeeded` and the α-split unchanged.
    /// 3. Otherwise the QP of the module docs → `Solved`, or a failure status with the last
    ///    feasible result. The solver of the contact shape is reused (built only the first
    ///    time the shape is met); a new geometry of the same shape is loaded with `update_A`.
    pub fn solve(
        &mut self,
        contacts: &ContactSet,
        desired: &Wrench,
        alpha: &[Vector3<f64>; LIMB_COUNT],
    ) -> DistributionResult {
        if let Err(status) = self.validate_input(contacts, desired, alpha) {
            return self.fail(status);
        }
        let mut position = [Vector3::zeros(); LIMB_COUNT];
        for (p, c) in position.iter_mut().zip(contacts.iter()) {
            if let Some(c) = c {
                *p = c.position;
            }
        }
        let (rep, z_ref) = representative_point(contacts, alpha);
        let split = wrench::distribute(desired, alpha, &position);
        let mu = self.settings.friction;
        let feasible = contacts.iter().zip(split.iter()).all(|(c, w)| match c {
            Some(c) => limb_feasible(c, w, mu),
            None => w.force == Vector3::zeros() && w.moment == Vector3::zeros(),
        });
        if feasible && !self.settings.always_solve {
            let total = total_wrench(&split, &position);
            let zmp = zmp_on_plane(&total, z_ref).unwrap_or(rep);
            let r = DistributionResult {
                status: QpStatus::NotNeeded,
                limbs: split,
                total,
                zmp,
                feasible_input: true,
            };
            self.last_feasible = r;
            return r;
        }
        if contacts.iter().all(|c| c.is_none()) {
            return self.fail(QpStatus::NoContact);
        }
        let mut r = self.solve_qp(contacts, desired, alpha, &position, rep, z_ref);
        r.feasible_input = feasible;
        r
    }

    /// A failure: counted, and the last feasible result returned (`feasible_input` false;
    /// [`Self::solve`] sets it for the QP path).
    fn fail(&mut self, status: QpStatus) -> DistributionResult {
        self.failures += 1;
        self.last_failure = Some(status);
        DistributionResult {
            status,
            feasible_input: false,
            ..self.last_feasible
        }
    }

    fn validate_input(
        &mut self,
        contacts: &ContactSet,
        desired: &Wrench,
        alpha: &[Vector3<f64>; LIMB_COUNT],
    ) -> Result<(), QpStatus> {
        if !desired.force.iter().all(|v| v.is_finite()) {
            return Err(QpStatus::InvalidInput {
                limb: None,
                field: InputField::DesiredForce,
            });
        }
        if !desired.moment.iter().all(|v| v.is_finite()) {
            return Err(QpStatus::InvalidInput {
                limb: None,
                field: InputField::DesiredMoment,
            });
        }
        for (i, a) in alpha.iter().enumerate() {
            if !a.iter().all(|v| v.is_finite()) {
                return Err(QpStatus::InvalidInput {
                    limb: Some(i),
                    field: InputField::Alpha,
                });
            }
        }
        if let Some(key) = &self.validated {
            if same_config(key, contacts) {
                return Ok(());
            }
        }
        self.validated = None;
        let mut key = [None; LIMB_COUNT];
        for (i, c) in contacts.iter().enumerate() {
            if let Some(c) = c {
                validate_contact(c).map_err(|field| QpStatus::InvalidInput { limb: Some(i), field })?;
                key[i] = Some(LimbGeom::of(c));
            }
        }
        self.validated = Some(key);
        Ok(())
    }

    /// Index in the cache of a solver loaded with `contacts` (reused, updated or built).
    fn prepare(&mut self, contacts: &ContactSet) -> Result<usize, QpStatus> {
        let shape = Shape::of(contacts);
        if let Some(i) = self.cache.iter().position(|q| q.shape == shape) {
            if same_config(&self.cache[i].geom.key, contacts) {
                return Ok(i);
            }
            if self.cache[i].set_geometry(contacts, &self.edges_local) {
                self.geometry_updates += 1;
                return Ok(i);
            }
            // clarabel refused the update: rebuild this shape.
            self.cache.swap_remove(i);
        }
        let qp = Qp::build(contacts, &self.settings, &self.edges_local)?;
        self.rebuilds += 1;
        if self.cache.len() < MAX_CACHED_SOLVERS {
            self.cache.push(qp);
            Ok(self.cache.len() - 1)
        } else {
            let lru = (0..self.cache.len())
                .min_by_key(|&i| self.cache[i].last_used)
                .unwrap_or(0);
            self.cache[lru] = qp;
            Ok(lru)
        }
    }

    fn solve_qp(
        &mut self,
        contacts: &ContactSet,
        desired: &Wrench,
        alpha: &[Vector3<f64>; LIMB_COUNT],
        position: &[Vector3<f64>; LIMB_COUNT],
        rep: Vector3<f64>,
        z_ref: f64,
    ) -> DistributionResult {
        self.qp_solves += 1;
        let idx = match self.prepare(contacts) {
            Ok(i) => i,
            Err(status) => return self.fail(status),
        };
        let s = &self.settings;
        let qp = &mut self.cache[idx];
        qp.last_used = self.qp_solves;

        // Right-hand side, normalised by the scale.
        let f_d = desired.force;
        let n_c = desired.moment - qp.geom.center.cross(&f_d);
        let mut scale = f_d.norm().max(n_c.norm());
        if !(scale > 0.0 && scale.is_finite()) {
            scale = 1.0;
        }
        let inv = 1.0 / scale;
        for r in 0..3 {
            qp.b[r] = f_d[r] * inv;
            qp.b[3 + r] = n_c[r] * inv;
        }
        for (i, a) in alpha.iter().enumerate() {
            if let Some(l) = qp.layout.active[i] {
                for r in 0..3 {
                    qp.b[6 + 3 * l + r] = a[r] * f_d[r] * inv;
                }
            }
        }

        // Moment residual about the desired ZMP (clamped near the contacts): P block 2 Mᵀ W² M.
        let mut delta = match zmp_on_plane(desired, z_ref) {
            Some(z) => z - qp.geom.center,
            None => rep - qp.geom.center,
        };
        let dn = delta.norm();
        if dn > qp.geom.radius {
            delta *= qp.geom.radius / dn;
        }
        let mut m = Matrix6::<f64>::identity();
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-delta.cross_matrix()));
        let mut w2 = Matrix6::<f64>::zeros();
        for k in 0..6 {
            w2[(k, k)] = 2.0 * s.wrench_weight[k] * s.wrench_weight[k];
        }
        let block = m.transpose() * w2 * m;
        let mut t = 0;
        for q in 0..6 {
            for r in 0..=q {
                qp.p_nz[qp.p_rr[t]] = block[(r, q)];
                t += 1;
            }
        }
        if qp.solver.update_P(&qp.p_nz).is_err() || qp.solver.update_b(&qp.b).is_err() {
            return self.fail(QpStatus::SetupFailed);
        }

        let solver = &mut qp.solver;
        let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| solver.solve()));
        if run.is_err() {
            self.cache.swap_remove(idx);
            return self.fail(QpStatus::Panicked);
        }
        self.last_iterations = qp.solver.solution.iterations;
        let status = qp.solver.solution.status;
        if status != SolverStatus::Solved {
            return self.fail(QpStatus::Failed(status));
        }
        let x = &qp.solver.solution.x;
        if x.len() < qp.layout.n_lambda || !x[..qp.layout.n_lambda].iter().all(|v| v.is_finite()) {
            return self.fail(QpStatus::NonFiniteSolution);
        }

        // Realised vertex forces (eq. 6), limb wrenches (eq. 8) and total (eq. 9).
        let mut limbs = [Wrench::default(); LIMB_COUNT];
        let mut vf = [[Vector3::zeros(); MAX_VERTICES]; LIMB_COUNT];
        let mut vc = [0usize; LIMB_COUNT];
        for (i, c) in contacts.iter().enumerate() {
            let Some(c) = c else { continue };
            vc[i] = c.n_vertices;
            for j in 0..c.n_vertices {
                let mut f = Vector3::zeros();
                for k in 0..PYRAMID_EDGES {
                    let lambda = x[qp.layout.offset[i] + PYRAMID_EDGES * j + k].max(0.0) * scale;
                    f += qp.geom.edges[i][k] * lambda;
                }
                vf[i][j] = f;
                limbs[i].force += f;
                limbs[i].moment += qp.geom.arm[i][j].cross(&f);
            }
        }
        let total = total_wrench(&limbs, position);
        if !(total
            .force
            .iter()
            .chain(total.moment.iter())
            .all(|v| v.is_finite()))
        {
            return self.fail(QpStatus::NonFiniteSolution);
        }
        self.vertex_forces = vf;
        self.vertex_count = vc;
        let zmp = zmp_on_plane(&total, z_ref).unwrap_or(rep);
        let r = DistributionResult {
            status: QpStatus::Solved,
            limbs,
            total,
            zmp,
            feasible_input: false,
        };
        self.last_feasible = r;
        r
    }
}

/// Σ [f_i; p_i × f_i + n_i] (eq. 9).
fn total_wrench(limbs: &[Wrench; LIMB_COUNT], position: &[Vector3<f64>; LIMB_COUNT]) -> Wrench {
    let mut t = Wrench::default();
    for (w, p) in limbs.iter().zip(position.iter()) {
        t.force += w.force;
        t.moment += p.cross(&w.force) + w.moment;
    }
    t
}

/// Representative point Σ α_zi p_i / Σ α_zi over the limbs in contact (mean contact position
/// if the ratios do not sum to a positive value; origin without contact) and its height z_ref.
fn representative_point(contacts: &ContactSet, alpha: &[Vector3<f64>; LIMB_COUNT]) -> (Vector3<f64>, f64) {
    let mut num = Vector3::zeros();
    let mut den = 0.0;
    let mut mean = Vector3::zeros();
    let mut n = 0usize;
    for (c, a) in contacts.iter().zip(alpha.iter()) {
        if let Some(c) = c {
            num += c.position * a.z;
            den += a.z;
            mean += c.position;
            n += 1;
        }
    }
    let p = if den > 1e-12 {
        num / den
    } else if n > 0 {
        mean / n as f64
    } else {
        Vector3::zeros()
    };
    (p, p.z)
}
