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
//! inscribed in the Coulomb cone: |f_t1| + |f_t2| ≤ μ f_n. The limb wrench (moment about p_i)
//! is Σ_j [f_ij; R_i v_j × f_ij] (eq. 8) and the total wrench their sum as in eq. 9.
//!
//! # Cheap check (no QP)
//!
//! The α-split of eq. 10-12 ([`wrench::distribute`]) is tested limb by limb, in the limb frame:
//! normal force ≥ 0, force inside the pyramid, centre of pressure inside the contact polygon
//! and the yaw moment not exceeding what the remaining friction can surely produce (see
//! [`Distributor::solve`]). If every limb passes, the α-split *is* realisable by eq. 6-7 and is
//! returned unchanged ([`QpStatus::NotNeeded`]). The check is sufficient, not necessary: a
//! rejected but realisable split only costs a QP, whose optimum then is that same split (see
//! below).
//!
//! # QP
//!
//! With a scale s > 0 (the larger of the desired force magnitude and the desired moment
//! magnitude about the vertex centroid c; the problem is positively homogeneous, so the
//! normalised problem is solved and λ is multiplied back by s), the QP is
//!
//! minimise J(λ) = ‖W M (A λ − w_d)‖² + ρ Σ_i ‖f_i(λ) − α_i ∘ f_d‖² + ρ_n Σ_i ‖n_i(λ) − n_i^α‖²
//! subject to λ ≥ 0,
//!
//! where A λ is the total wrench (eq. 9, moments about c), W = diag(`wrench_weight`), M moves
//! the moment to the *desired ZMP* (so the moment term is f_z² ‖ZMP − ZMP_d‖² plus the yaw
//! residual; the reference point is clamped to 1 m beyond the farthest vertex from c), and
//! f_i, n_i are the force and moment (about p_i) of limb i (eq. 8). α_i ∘ f_d and
//! n_i^α = α_i ∘ (n_o − Σ_j p_j × α_j ∘ f_d) are the limb's share of the α-split (eq. 10-12,
//! [`wrench::distribute`]): its force and its centre-of-pressure offset.
//!
//! **The split between limbs is decided on purpose.** The first term fixes the total wrench
//! only; the second and third keep every limb's force *and moment* as close to its α-split
//! as the contacts allow. Together they are strictly convex in the limb wrenches, so the
//! optimal limb wrenches (each foot's force and CoP in double support) are unique, and two
//! exact solvers agree on them. ρ = `ratio_weight` = 1e-3, ρ_n = `moment_ratio_weight` =
//! 0.1 = ρ / (0.1 m)²: a limb's CoP moved by 10 cm costs as much as moving all its force to
//! another limb. (Before, only an ε‖λ‖² term with ε = 1e-9 ≪ 1e6 = w_f² decided the moments:
//! at the rounding-noise level, with up to ≈ 2 cm of per-foot CoP between solvers.) When
//! the α-split is realisable it has J = 0 and is the optimum. When it is not but the total
//! wrench is, the total deviates from the desired one by the weight ratios ρ / w_f² = 1e-9
//! (force) and ρ_n / w_n² = 1e-3 (moment, about the desired ZMP) times the split deviation:
//! at most 2.5e-5 m (moment / force) in the random sweep of the tests. Vertex forces with
//! the same limb wrenches are not unique; neither solver's choice among them is part of the
//! results' contract.
//!
//! As least squares, J = ‖C λ − d‖² with the rows of C (`problem`): 3 force rows `w_f ∘ e`,
//! 3 moment rows `w_n ∘ ((p_ij − c − δ) × e)` (δ: desired ZMP − c), and per limb in contact
//! 3 force rows `√ρ e` and 3 moment rows `√ρ_n (R_i v_j × e)`. The total-wrench rows are
//! combinations of the limb rows (eq. 9): C has rank 6 L for L limbs in contact.
//!
//! # Solvers
//!
//! **Active-set method** ([`QpSolver::ActiveSet`], default; `active_set`): Lawson–Hanson
//! non-negative least squares on C, warm-started with the previous passive set of the same
//! contact shape, with a QR factorisation of the passive columns updated as columns enter
//! and leave (Householder / Givens, fixed-capacity storage; nalgebra has no QR updating),
//! rank handled in column space, an anti-cycling rule, an iteration cap
//! ([`DistributionSettings::active_set_max_iter`]) and a KKT-residual check before a solution
//! is accepted: every accepted solution has |w_j| ≤ ‖c_j‖ (1e-10 ‖r‖ + 1e-13 ‖d‖) for the
//! positive λ_j and w_j ≤ the same for the zero ones, w = Cᵀ r, r = d − C λ ([`KKT_TOL_R`],
//! [`KKT_TOL_D`]). Why our own: measured in issue 10 on a copy of the previous formulation
//! (2 soles; 2 soles + 2 finger triangles at CoM height 0.55 m; 4 soles; 240 consecutive
//! 5 ms cycles each), a warm-started Lawson–Hanson method on nalgebra took median
//! 0.7-1.7 µs, p95 2.4-9.6 µs, cold 5-31 µs with no allocation; the `nnls` crate is accurate
//! but took 52-165 µs with 6 allocations per solve and no warm start; `osqp` 1.0 does not
//! build offline (its build fetches a dependency) and 0.6.3 took 170-1100 µs with 1-10 of
//! 240 solves not solved; a semismooth-Newton dual method returned garbage on 4 limbs; and
//! clarabel (interior point) took 263 µs (2 limbs) to 567 µs (4 limbs). `benches/qp.rs`
//! times this implementation (warm, cold) against clarabel on the same three cases.
//!
//! **clarabel** ([`QpSolver::Clarabel`]; `qp`): the same J (plus ε ‖λ‖², ε =
//! `regularization`, which only picks among vertex forces) lifted to a sparse QP, built
//! fresh for every solve, so that its answer depends on the problem alone. It is the
//! reference of the tests and the run-time **fallback**: a QP the active-set method does not
//! solve within its cap, or for which it meets a singular working set, a non-finite value or
//! a KKT residual above the bound, is solved by clarabel in the same cycle, counted in
//! [`Distributor::fallbacks`] and named in [`QpInfo::fallback`]; the shape's warm start is
//! dropped (the next QP of that shape starts cold, whatever the history). The status is
//! [`QpStatus::Solved`] either way, or clarabel's failure status.
//!
//! # Accuracy (tests/distribution.rs)
//!
//! Against clarabel at tolerance 1e-12 on 3000 random QPs (1-4 limbs, tilted and yawed
//! contacts, 3-8 vertices) and on the 2790 QPs of four generator scenarios (default plan
//! with landings 0.1 s late and with no contact forces; the biped of Fig. 8 b, c): limb
//! forces within 4.3e-4 N, limb moments within 1.5e-4 N m, feasible ZMP within 4.4e-9 m, the
//! active-set objective never above clarabel's, and the KKT conditions, recomputed from
//! the limb wrenches alone, hold to 2e-9 (normalised gradient). clarabel's own accuracy is
//! the limit of such comparisons: an interior-point solution is only accurate to ≈ √(τ/μ)
//! (tolerance τ, μ = min(ρ, ρ_n)) in the split between limbs; at its default τ = 1e-8 it
//! differs from the active-set solution by up to ≈ 1 N and 0.6 mm of ZMP on the random
//! problems (≈ 1.5e-2 N on the scenarios).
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
//! Non-finite input or an unusable contact is `InvalidInput`. A QP the active-set method
//! does not accept goes to clarabel (above); clarabel's [`SolverStatus`] is always checked:
//! anything but `Solved` (including `AlmostSolved`), a setup error or a panic inside
//! clarabel yields a failure [`QpStatus`], counted in [`Distributor::failures`]; the result
//! then carries the last feasible solution (never NaN, never a panic). Nothing is printed.
//!
//! # State
//!
//! Everything that influences later results is in `Clone` and serde (the FMU state): the
//! settings, the warm-start passive set of each contact shape (in factorisation order), the
//! last feasible result, vertex forces, diagnostics and counters. The problem data and the
//! factorisation are recomputed from the inputs every QP, so a clone or a restored
//! distributor continues bit-identically (tested with postcard, fallbacks included).
//!
//! # Allocation
//!
//! [`Distributor::new`] allocates the QP storage once (one allocation, ≈ 59 kB: room for
//! 4 limbs × 8 vertices × 4 edges = 128 λ and 30 rows). After that no cycle allocates, QP
//! cycles included, also the first QP of a contact shape: the active-set method works in
//! that fixed-capacity storage. A clarabel solve (fallback, or [`QpSolver::Clarabel`])
//! allocates: its matrices and workspace, ≈ 120 allocations / 190 kB for 4 limbs.
//! `tests/distribution.rs`, `tests/no_alloc.rs` and `tests/fmu_alloc.rs` count this with a
//! counting global allocator.
//!
//! # Files
//!
//! [`settings`](DistributionSettings) (tuning, validation), `status` ([`QpStatus`],
//! [`DistributionResult`], [`QpInfo`]), `contact` (the contact model of eq. 4-7 and its
//! validation), `check` (the cheap check, realised wrench and ZMP), `problem` (the QP as
//! C λ ≈ d, shared by both solvers), `active_set` (the Lawson–Hanson method), `qp` (the QP
//! for clarabel), this file (the [`Distributor`]: warm starts, the path from check to QP,
//! fallback).

mod active_set;
mod check;
mod contact;
mod problem;
mod qp;
mod settings;
mod status;

pub use active_set::{KKT_TOL_D, KKT_TOL_R};
pub use check::zmp_on_plane;
pub use clarabel::solver::SolverStatus;
pub use contact::{ContactSet, PYRAMID_EDGES};
pub use settings::{
    DistributionError, DistributionSettings, QpSolver, ACTIVE_SET_MAX_ITER_DEFAULT,
    MOMENT_RATIO_WEIGHT_DEFAULT, WRENCH_COMPONENTS,
};
pub use status::{ActiveSetFailure, DistributionResult, InputField, QpInfo, QpStatus};

use super::limb::LIMB_COUNT;
use super::plan::MAX_VERTICES;
use super::wrench::{self, Wrench};
use active_set::ActiveSet;
use check::{limb_feasible, representative_point, total_wrench};
use contact::{pyramid_edges, same_config, validate_contact, LimbGeom};
use nalgebra::Vector3;
use problem::{Problem, Shape, MAX_LAMBDA, MAX_ROWS};

/// Most contact shapes (the limbs in contact and their vertex counts) whose warm-start
/// working set is kept at once (the least recently used is replaced). A walking plan uses a
/// handful of shapes (double support, each single support, quadruped phases).
pub const MAX_CACHED_SOLVERS: usize = 8;

/// Largest warm-start working set (never more than the rows of C).
const MAX_WARM: usize = MAX_ROWS;

/// The passive set an active-set solve of one contact shape ended with: the next solve of
/// that shape starts from it. Part of the serde state (it influences later results).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct WarmStart {
    shape: Shape,
    len: u8,
    set: [u8; MAX_WARM],
    /// Value of the QP counter when last used (least-recently-used replacement).
    last_used: u64,
}

impl WarmStart {
    fn set(&self) -> &[u8] {
        &self.set[..(self.len as usize).min(MAX_WARM)]
    }
}

/// Scratch storage of the QP path, allocated once at construction: the problem data and the
/// active-set workspace. Everything in it is recomputed from the inputs (and the warm start)
/// each QP, so it is not part of the state.
#[derive(Clone)]
struct Scratch {
    problem: Problem,
    active: ActiveSet,
    /// λ of a clarabel solve.
    lambda: [f64; MAX_LAMBDA],
}

/// Optimization-based force distribution: built once, reused every control cycle.
///
/// `Clone` and serde (FMU state save/restore) carry everything that influences later results:
/// the settings, the warm-start working sets of the active-set method, the last feasible
/// result, the vertex forces, the diagnostics and the counters. The scratch storage (problem
/// data, factorisation workspace) is recomputed from the inputs every QP, so a clone or a
/// restored distributor continues bit-identically.
pub struct Distributor {
    settings: DistributionSettings,
    /// Pyramid edges ê_k in the limb frame (eq. 6).
    edges_local: [Vector3<f64>; PYRAMID_EDGES],
    /// Last validated contact geometry (skips re-validation while unchanged).
    validated: Option<[Option<LimbGeom>; LIMB_COUNT]>,
    scratch: Box<Scratch>,
    warm: [WarmStart; MAX_CACHED_SOLVERS],
    vertex_forces: [[Vector3<f64>; MAX_VERTICES]; LIMB_COUNT],
    vertex_count: [usize; LIMB_COUNT],
    last_feasible: DistributionResult,
    last_failure: Option<QpStatus>,
    last_qp: QpInfo,
    rebuilds: u64,
    geometry_updates: u64,
    /// Hash of the contact geometry of the last QP (state: a clone, whose scratch starts
    /// empty, counts a geometry update only when the contacts really changed).
    geometry_hash: u64,
    qp_solves: u64,
    failures: u64,
    fallbacks: u64,
}

impl Clone for Distributor {
    /// Everything but the scratch storage, which the clone recomputes at its next QP.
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
            .field("last_feasible", &self.last_feasible)
            .field("last_failure", &self.last_failure)
            .field("last_qp", &self.last_qp)
            .field("rebuilds", &self.rebuilds)
            .field("geometry_updates", &self.geometry_updates)
            .field("qp_solves", &self.qp_solves)
            .field("failures", &self.failures)
            .field("fallbacks", &self.fallbacks)
            .finish()
    }
}

/// What `Clone` and serde keep of a [`Distributor`] (everything but the scratch storage).
#[derive(Clone, Copy, serde::Serialize, serde::Deserialize)]
struct Snapshot {
    settings: DistributionSettings,
    warm: [WarmStart; MAX_CACHED_SOLVERS],
    last_feasible: DistributionResult,
    vertex_forces: [[Vector3<f64>; MAX_VERTICES]; LIMB_COUNT],
    vertex_count: [usize; LIMB_COUNT],
    last_failure: Option<QpStatus>,
    last_qp: QpInfo,
    rebuilds: u64,
    geometry_updates: u64,
    geometry_hash: u64,
    qp_solves: u64,
    failures: u64,
    fallbacks: u64,
}

/// FNV-1a over the words of the used contact fields (position, rotation, vertices).
fn geometry_hash(contacts: &ContactSet) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut word = |w: u64| h = (h ^ w).wrapping_mul(0x0000_0100_0000_01b3);
    for c in contacts {
        let Some(c) = c else {
            word(u64::MAX);
            continue;
        };
        word(c.n_vertices as u64);
        c.position
            .iter()
            .chain(c.rotation.iter())
            .for_each(|v| word(v.to_bits()));
        for v in &c.vertices[..c.n_vertices.min(MAX_VERTICES)] {
            word(v.x.to_bits());
            word(v.y.to_bits());
        }
    }
    h
}

impl Distributor {
    /// Build a distributor; all storage of the QP path is allocated here (a QP cycle of the
    /// active-set method allocates nothing, also for a contact shape met for the first time).
    pub fn new(settings: DistributionSettings) -> Result<Self, DistributionError> {
        settings.validate()?;
        Ok(Distributor::restore(Snapshot {
            settings,
            warm: [WarmStart::default(); MAX_CACHED_SOLVERS],
            last_feasible: DistributionResult::default(),
            vertex_forces: [[Vector3::zeros(); MAX_VERTICES]; LIMB_COUNT],
            vertex_count: [0; LIMB_COUNT],
            last_failure: None,
            last_qp: QpInfo::default(),
            rebuilds: 0,
            geometry_updates: 0,
            geometry_hash: 0,
            qp_solves: 0,
            failures: 0,
            fallbacks: 0,
        }))
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            settings: self.settings,
            warm: self.warm,
            last_feasible: self.last_feasible,
            vertex_forces: self.vertex_forces,
            vertex_count: self.vertex_count,
            last_failure: self.last_failure,
            last_qp: self.last_qp,
            rebuilds: self.rebuilds,
            geometry_updates: self.geometry_updates,
            geometry_hash: self.geometry_hash,
            qp_solves: self.qp_solves,
            failures: self.failures,
            fallbacks: self.fallbacks,
        }
    }

    /// Restore from a snapshot whose settings are valid (fresh scratch storage).
    fn restore(s: Snapshot) -> Self {
        let mut warm = s.warm;
        for w in &mut warm {
            w.len = w.len.min(MAX_WARM as u8);
        }
        Distributor {
            settings: s.settings,
            edges_local: pyramid_edges(s.settings.friction),
            validated: None,
            scratch: Box::new(Scratch {
                problem: Problem::new(),
                active: ActiveSet::new(),
                lambda: [0.0; MAX_LAMBDA],
            }),
            warm,
            vertex_forces: s.vertex_forces,
            vertex_count: s.vertex_count.map(|n| n.min(MAX_VERTICES)),
            last_feasible: s.last_feasible,
            last_failure: s.last_failure,
            last_qp: s.last_qp,
            rebuilds: s.rebuilds,
            geometry_updates: s.geometry_updates,
            geometry_hash: s.geometry_hash,
            qp_solves: s.qp_solves,
            failures: s.failures,
            fallbacks: s.fallbacks,
        }
    }

    /// The settings in force.
    pub fn settings(&self) -> &DistributionSettings {
        &self.settings
    }

    /// Replace the settings (validated first; on error nothing changes). The warm-start sets
    /// are kept (a warm start is only a starting guess).
    pub fn set_settings(&mut self, settings: DistributionSettings) -> Result<(), DistributionError> {
        settings.validate()?;
        if settings != self.settings {
            self.settings = settings;
            self.edges_local = pyramid_edges(settings.friction);
            // The loaded geometry holds the edges of the old μ.
            self.scratch.problem.key = None;
        }
        Ok(())
    }

    /// Change the friction coefficient μ (eq. 6), e.g. a tunable FMU parameter. Must be finite
    /// and > 0; on error nothing changes.
    pub fn set_friction(&mut self, friction: f64) -> Result<(), DistributionError> {
        self.set_settings(DistributionSettings {
            friction,
            ..self.settings
        })
    }

    /// How many clarabel solvers were built: one per fallback and per QP with
    /// [`QpSolver::Clarabel`] (each is built fresh and dropped after its solve).
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// How many times a new contact geometry (limbs in contact, positions, rotations,
    /// polygons, or μ) was loaded into the QP data. A QP with the same contacts as the
    /// previous one reuses the loaded geometry.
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

    /// How many QPs the active-set method handed to clarabel (iteration cap, singular working
    /// set, non-finite value or KKT residual above the bound; see [`QpInfo::fallback`]).
    pub fn fallbacks(&self) -> u64 {
        self.fallbacks
    }

    /// Status of the most recent failure, if any (the "log" of failures).
    pub fn last_failure(&self) -> Option<QpStatus> {
        self.last_failure
    }

    /// Iterations of the most recent QP: active-set least-squares solves, or clarabel
    /// iterations for a clarabel solve.
    pub fn last_iterations(&self) -> u32 {
        self.last_qp.iterations
    }

    /// Diagnostics of the most recent QP.
    pub fn last_qp(&self) -> &QpInfo {
        &self.last_qp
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
    /// 3. Otherwise the QP of the module docs → `Solved` (by the active-set method, or by
    ///    clarabel as a counted fallback), or a failure status with the last feasible result.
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
        let mut r = self.solve_qp(contacts, desired, &split, &position, rep, z_ref);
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

    /// Warm-start slot of `shape`, if one is kept.
    fn warm_slot(&self, shape: Shape) -> Option<usize> {
        self.warm.iter().position(|w| w.len > 0 && w.shape == shape)
    }

    /// Keep `set` as the warm start of `shape` (its slot, a free one, or the least recently
    /// used; ties by position, so the choice is deterministic).
    fn store_warm(&mut self, shape: Shape, set: &[u8]) {
        let i = self.warm_slot(shape).unwrap_or_else(|| {
            (0..MAX_CACHED_SOLVERS)
                .min_by_key(|&i| (self.warm[i].len > 0, self.warm[i].last_used))
                .unwrap_or(0)
        });
        let w = &mut self.warm[i];
        w.shape = shape;
        w.len = set.len().min(MAX_WARM) as u8;
        w.set[..w.len as usize].copy_from_slice(&set[..w.len as usize]);
        w.last_used = self.qp_solves;
    }

    fn solve_qp(
        &mut self,
        contacts: &ContactSet,
        desired: &Wrench,
        split: &[Wrench; LIMB_COUNT],
        position: &[Vector3<f64>; LIMB_COUNT],
        rep: Vector3<f64>,
        z_ref: f64,
    ) -> DistributionResult {
        self.qp_solves += 1;
        let loaded = match &self.scratch.problem.key {
            Some(key) => same_config(key, contacts),
            None => false,
        };
        if !loaded {
            self.scratch.problem.load_geometry(contacts, &self.edges_local);
            let h = geometry_hash(contacts) ^ self.settings.friction.to_bits();
            if h != self.geometry_hash || self.geometry_updates == 0 {
                self.geometry_updates += 1;
                self.geometry_hash = h;
            }
        }
        let settings = self.settings;
        self.scratch
            .problem
            .load_cycle(desired, split, z_ref, rep, &settings);
        let shape = self.scratch.problem.shape;
        let mut fallback = None;
        if settings.solver == QpSolver::ActiveSet {
            let slot = self.warm_slot(shape);
            let mut warm = [0u8; MAX_WARM];
            let n_warm = slot.map_or(0, |i| {
                let s = self.warm[i].set();
                warm[..s.len()].copy_from_slice(s);
                s.len()
            });
            let Scratch { problem, active, .. } = &mut *self.scratch;
            match active.solve(problem, &warm[..n_warm], settings.active_set_max_iter) {
                Ok(report) => {
                    let mut set = [0u8; MAX_WARM];
                    let n = active.passive().len().min(MAX_WARM);
                    set[..n].copy_from_slice(&active.passive()[..n]);
                    self.store_warm(shape, &set[..n]);
                    self.last_qp = QpInfo {
                        solver: QpSolver::ActiveSet,
                        iterations: report.iterations,
                        passive: n as u32,
                        objective: report.objective,
                        kkt_residual: Some(report.kkt),
                        fallback: None,
                    };
                    return self.finish(false, contacts, position, rep, z_ref);
                }
                Err(reason) => {
                    // Deterministic continuation: this shape starts cold next time.
                    if let Some(i) = slot {
                        self.warm[i].len = 0;
                    }
                    self.fallbacks += 1;
                    fallback = Some(reason);
                }
            }
        }
        self.rebuilds += 1;
        let Scratch { problem, lambda, .. } = &mut *self.scratch;
        match qp::solve(problem, &settings, lambda) {
            Ok(iterations) => {
                let y = problem.limb_wrenches_dense(lambda);
                let mut r = [0.0; MAX_ROWS];
                problem.residual(&y, &mut r);
                self.last_qp = QpInfo {
                    solver: QpSolver::Clarabel,
                    iterations,
                    passive: lambda[..problem.n].iter().filter(|&&v| v > 0.0).count() as u32,
                    objective: r[..problem.m].iter().map(|v| v * v).sum::<f64>().min(f64::MAX),
                    kkt_residual: None,
                    fallback,
                };
                self.finish(true, contacts, position, rep, z_ref)
            }
            Err(status) => {
                self.last_qp = QpInfo {
                    solver: QpSolver::Clarabel,
                    fallback,
                    ..QpInfo::default()
                };
                self.fail(status)
            }
        }
    }

    /// Vertex forces (eq. 6), limb wrenches (eq. 8), total wrench (eq. 9) and feasible ZMP of
    /// the solution (λ of clarabel if `clarabel`, else of the active-set method), λ
    /// multiplied back by the scale.
    fn finish(
        &mut self,
        clarabel: bool,
        contacts: &ContactSet,
        position: &[Vector3<f64>; LIMB_COUNT],
        rep: Vector3<f64>,
        z_ref: f64,
    ) -> DistributionResult {
        let s = &*self.scratch;
        let p = &s.problem;
        let x = if clarabel { &s.lambda } else { &s.active.x };
        let mut limbs = [Wrench::default(); LIMB_COUNT];
        let mut vf = [[Vector3::zeros(); MAX_VERTICES]; LIMB_COUNT];
        let mut vc = [0usize; LIMB_COUNT];
        for (i, c) in contacts.iter().enumerate() {
            let Some(c) = c else { continue };
            vc[i] = c.n_vertices;
            for j in 0..c.n_vertices {
                let mut f = Vector3::zeros();
                for k in 0..PYRAMID_EDGES {
                    let lambda = x[p.offset[i] + PYRAMID_EDGES * j + k] * p.scale;
                    f += p.edges[i][k] * lambda;
                }
                vf[i][j] = f;
                limbs[i].force += f;
                limbs[i].moment += p.arm[i][j].cross(&f);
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
