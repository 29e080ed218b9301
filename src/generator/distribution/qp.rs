//! The QP of the module docs assembled for clarabel: one solver per contact shape, its sparsity
//! fixed by the shape, the values of A, P and b updated in place.

use super::super::limb::LIMB_COUNT;
use super::super::plan::MAX_VERTICES;
use super::super::wrench::Wrench;
use super::check::zmp_on_plane;
use super::contact::{ContactSet, LimbGeom, PYRAMID_EDGES};
use super::settings::DistributionSettings;
use super::status::QpStatus;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{Matrix6, Vector3};

/// Sparsity shape of a QP: the vertex count of each limb in contact (0 = not in contact).
/// Two configurations with the same shape share one solver; only A's values differ.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Shape([usize; LIMB_COUNT]);

impl Shape {
    pub(super) fn of(contacts: &ContactSet) -> Self {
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
pub(super) struct Geometry {
    pub(super) key: [Option<LimbGeom>; LIMB_COUNT],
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
pub(super) struct Qp {
    pub(super) shape: Shape,
    layout: Layout,
    pub(super) geom: Geometry,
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
    pub(super) last_used: u64,
}

impl Qp {
    /// Build the QP of the (validated, non-empty) configuration `contacts`.
    ///
    /// x = [λ; r; d]; rows: 6 wrench rows G λ − r = w_d (moments about the vertex centroid),
    /// 3 ratio rows per limb F_i λ − d_i = α_i ∘ f_d, then λ ≥ 0 (−λ + s = 0, s ∈ ℝ₊ⁿ).
    pub(super) fn build(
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
    pub(super) fn set_geometry(
        &mut self,
        contacts: &ContactSet,
        edges_local: &[Vector3<f64>; PYRAMID_EDGES],
    ) -> bool {
        self.geom
            .load(contacts, &self.layout, edges_local, &mut self.a_nz);
        self.solver.update_A(&self.a_nz).is_ok()
    }

    /// Load one cycle's data: the right-hand side b (desired wrench and α-split, normalised by
    /// the scale s of the module docs) and the 6×6 block 2 Mᵀ W² M of P (moments about the
    /// desired ZMP, clamped near the contacts). Returns s.
    pub(super) fn load(
        &mut self,
        desired: &Wrench,
        alpha: &[Vector3<f64>; LIMB_COUNT],
        z_ref: f64,
        rep: Vector3<f64>,
        s: &DistributionSettings,
    ) -> Result<f64, QpStatus> {
        let f_d = desired.force;
        let n_c = desired.moment - self.geom.center.cross(&f_d);
        let mut scale = f_d.norm().max(n_c.norm());
        if !(scale > 0.0 && scale.is_finite()) {
            scale = 1.0;
        }
        let inv = 1.0 / scale;
        for r in 0..3 {
            self.b[r] = f_d[r] * inv;
            self.b[3 + r] = n_c[r] * inv;
        }
        for (i, a) in alpha.iter().enumerate() {
            if let Some(l) = self.layout.active[i] {
                for r in 0..3 {
                    self.b[6 + 3 * l + r] = a[r] * f_d[r] * inv;
                }
            }
        }
        let mut delta = match zmp_on_plane(desired, z_ref) {
            Some(z) => z - self.geom.center,
            None => rep - self.geom.center,
        };
        let dn = delta.norm();
        if dn > self.geom.radius {
            delta *= self.geom.radius / dn;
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
                self.p_nz[self.p_rr[t]] = block[(r, q)];
                t += 1;
            }
        }
        if self.solver.update_P(&self.p_nz).is_err() || self.solver.update_b(&self.b).is_err() {
            return Err(QpStatus::SetupFailed);
        }
        Ok(scale)
    }

    /// Run clarabel on the loaded data; anything but `Solved` is an error status (a panic
    /// inside clarabel is caught: [`QpStatus::Panicked`]).
    pub(super) fn run(&mut self) -> Result<(), QpStatus> {
        let solver = &mut self.solver;
        let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| solver.solve()));
        if run.is_err() {
            return Err(QpStatus::Panicked);
        }
        match self.solver.solution.status {
            SolverStatus::Solved => Ok(()),
            status => Err(QpStatus::Failed(status)),
        }
    }

    /// clarabel iterations of the last [`Self::run`].
    pub(super) fn iterations(&self) -> u32 {
        self.solver.solution.iterations
    }

    /// Realised vertex forces (eq. 6) and limb wrenches (eq. 8) of the solution, λ multiplied
    /// back by `scale`; `None` if the solution holds a non-finite λ.
    #[allow(clippy::type_complexity)]
    pub(super) fn limb_wrenches(
        &self,
        contacts: &ContactSet,
        scale: f64,
    ) -> Option<(
        [Wrench; LIMB_COUNT],
        [[Vector3<f64>; MAX_VERTICES]; LIMB_COUNT],
        [usize; LIMB_COUNT],
    )> {
        let x = &self.solver.solution.x;
        if x.len() < self.layout.n_lambda || !x[..self.layout.n_lambda].iter().all(|v| v.is_finite()) {
            return None;
        }
        let mut limbs = [Wrench::default(); LIMB_COUNT];
        let mut vf = [[Vector3::zeros(); MAX_VERTICES]; LIMB_COUNT];
        let mut vc = [0usize; LIMB_COUNT];
        for (i, c) in contacts.iter().enumerate() {
            let Some(c) = c else { continue };
            vc[i] = c.n_vertices;
            for j in 0..c.n_vertices {
                let mut f = Vector3::zeros();
                for k in 0..PYRAMID_EDGES {
                    let lambda = x[self.layout.offset[i] + PYRAMID_EDGES * j + k].max(0.0) * scale;
                    f += self.geom.edges[i][k] * lambda;
                }
                vf[i][j] = f;
                limbs[i].force += f;
                limbs[i].moment += self.geom.arm[i][j].cross(&f);
            }
        }
        Some((limbs, vf, vc))
    }
}
