//! The force distribution QP of one cycle as data shared by both solvers: the contact geometry
//! of eq. 4-7 in world coordinates, the stacked least-squares rows C λ ≈ d of the module docs
//! and the structured products with C that the active-set method needs (a column of C,
//! the residual d − C λ, the dual Cᵀ r), all in fixed-capacity storage.

use super::super::limb::LIMB_COUNT;
use super::super::plan::MAX_VERTICES;
use super::super::wrench::Wrench;
use super::check::zmp_on_plane;
use super::contact::{ContactSet, LimbGeom, PYRAMID_EDGES};
use super::settings::DistributionSettings;
use nalgebra::Vector3;

/// Most λ variables: 4 limbs × 8 vertices × 4 pyramid edges (eq. 6).
pub(super) const MAX_LAMBDA: usize = LIMB_COUNT * MAX_VERTICES * PYRAMID_EDGES;
/// Most rows of C: 6 total-wrench rows + 6 rows (force, moment) per limb in contact.
pub(super) const MAX_ROWS: usize = 6 + 6 * LIMB_COUNT;

/// Sparsity shape of a QP: the vertex count of each limb in contact (0 = not in contact).
/// The warm-start working set is kept per shape (its column indices keep their meaning).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub(super) struct Shape(pub(super) [u8; LIMB_COUNT]);

impl Shape {
    pub(super) fn of(contacts: &ContactSet) -> Self {
        Shape(contacts.map(|c| c.map_or(0, |c| c.n_vertices.min(MAX_VERTICES) as u8)))
    }
}

/// Where column j of C lives: limb, vertex, pyramid edge.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Col {
    pub(super) limb: u8,
    pub(super) vertex: u8,
    pub(super) edge: u8,
}

/// One cycle's QP (normalised by the scale s of the module docs).
///
/// Columns j = (limb i, vertex v, edge k) in limb, vertex, edge order. Rows of C:
/// 0..3 `w_f ∘ e` (total force), 3..6 `w_n ∘ ((p_iv − c − δ) × e)` (total moment about the
/// desired ZMP c + δ), and for the l-th limb in contact rows 6 + 6l + (0..3) `√ρ e` (its
/// force, eq. 8) and 6 + 6l + (3..6) `√ρ_n (R_i v × e)` (its moment about p_i, eq. 8).
#[derive(Clone, Debug)]
pub(super) struct Problem {
    /// Contact geometry currently loaded (`None` before the first load).
    pub(super) key: Option<[Option<LimbGeom>; LIMB_COUNT]>,
    pub(super) shape: Shape,
    /// Index of each limb among the limbs in contact (row block of its limb rows).
    pub(super) slot: [Option<usize>; LIMB_COUNT],
    /// First column of each limb in contact.
    pub(super) offset: [usize; LIMB_COUNT],
    /// Number of λ (columns) and of rows.
    pub(super) n: usize,
    pub(super) m: usize,
    pub(super) cols: [Col; MAX_LAMBDA],
    pub(super) position: [Vector3<f64>; LIMB_COUNT],
    /// Moment reference of the rows: centroid c of all contact vertices (world).
    pub(super) center: Vector3<f64>,
    /// Largest distance the moment reference may be moved from `center` [m].
    radius: f64,
    /// Pyramid edges e_ik in world coordinates (same at every vertex of a limb, eq. 6).
    pub(super) edges: [[Vector3<f64>; PYRAMID_EDGES]; LIMB_COUNT],
    /// R_i v_j: vertex relative to p_i, world axes (eq. 4).
    pub(super) arm: [[Vector3<f64>; MAX_VERTICES]; LIMB_COUNT],
    /// p_i + R_i v_j − c.
    lever: [[Vector3<f64>; MAX_VERTICES]; LIMB_COUNT],
    /// Weights: w_f, w_n (diagonal of W), √ρ, √ρ_n.
    wf: Vector3<f64>,
    wn: Vector3<f64>,
    sr: f64,
    srn: f64,
    /// Moment reference offset δ of this cycle (desired ZMP − c, clamped to `radius`).
    delta: Vector3<f64>,
    /// Scale s (normalisation of the wrench, see the module docs).
    pub(super) scale: f64,
    /// Right-hand side d.
    pub(super) d: [f64; MAX_ROWS],
    pub(super) d_norm: f64,
    /// Upper bound of ‖c_j‖ for the columns of each vertex (‖e‖ = 1).
    cnorm: [[f64; MAX_VERTICES]; LIMB_COUNT],
}

impl Problem {
    pub(super) fn new() -> Self {
        Problem {
            key: None,
            shape: Shape::default(),
            slot: [None; LIMB_COUNT],
            offset: [0; LIMB_COUNT],
            n: 0,
            m: 0,
            cols: [Col::default(); MAX_LAMBDA],
            position: [Vector3::zeros(); LIMB_COUNT],
            center: Vector3::zeros(),
            radius: 0.0,
            edges: [[Vector3::zeros(); PYRAMID_EDGES]; LIMB_COUNT],
            arm: [[Vector3::zeros(); MAX_VERTICES]; LIMB_COUNT],
            lever: [[Vector3::zeros(); MAX_VERTICES]; LIMB_COUNT],
            wf: Vector3::zeros(),
            wn: Vector3::zeros(),
            sr: 0.0,
            srn: 0.0,
            delta: Vector3::zeros(),
            scale: 1.0,
            d: [0.0; MAX_ROWS],
            d_norm: 0.0,
            cnorm: [[0.0; MAX_VERTICES]; LIMB_COUNT],
        }
    }

    /// Load the (validated, non-empty) contact geometry: edges, arms, levers (eq. 4-7).
    pub(super) fn load_geometry(
        &mut self,
        contacts: &ContactSet,
        edges_local: &[Vector3<f64>; PYRAMID_EDGES],
    ) {
        let mut key = [None; LIMB_COUNT];
        self.shape = Shape::of(contacts);
        self.slot = [None; LIMB_COUNT];
        self.n = 0;
        let mut n_slots = 0;
        let mut center = Vector3::zeros();
        let mut n_points = 0usize;
        for (i, c) in contacts.iter().enumerate() {
            let Some(c) = c else { continue };
            key[i] = Some(LimbGeom::of(c));
            self.slot[i] = Some(n_slots);
            n_slots += 1;
            self.offset[i] = self.n;
            self.position[i] = c.position;
            for k in 0..PYRAMID_EDGES {
                self.edges[i][k] = c.rotation * edges_local[k];
            }
            for v in 0..c.n_vertices {
                let p = c.vertices[v];
                self.arm[i][v] = c.rotation * Vector3::new(p.x, p.y, 0.0);
                center += c.position + self.arm[i][v];
                n_points += 1;
                for k in 0..PYRAMID_EDGES {
                    self.cols[self.n] = Col {
                        limb: i as u8,
                        vertex: v as u8,
                        edge: k as u8,
                    };
                    self.n += 1;
                }
            }
        }
        self.m = 6 + 6 * n_slots;
        center /= n_points.max(1) as f64;
        let mut radius = 0.0f64;
        for (i, c) in contacts.iter().enumerate() {
            let Some(c) = c else { continue };
            for v in 0..c.n_vertices {
                self.lever[i][v] = c.position + self.arm[i][v] - center;
                radius = radius.max(self.lever[i][v].norm());
            }
        }
        self.center = center;
        self.radius = radius + 1.0;
        self.key = Some(key);
    }

    /// Load one cycle's data: weights, the scale s, the moment reference δ (desired ZMP on
    /// z = `z_ref`, or `rep` without a positive vertical force, clamped to `radius`) and d
    /// from the desired wrench and the α-split `split` (eq. 10-12, moments about p_i).
    pub(super) fn load_cycle(
        &mut self,
        desired: &Wrench,
        split: &[Wrench; LIMB_COUNT],
        z_ref: f64,
        rep: Vector3<f64>,
        s: &DistributionSettings,
    ) {
        let w = &s.wrench_weight;
        self.wf = Vector3::new(w[0], w[1], w[2]);
        self.wn = Vector3::new(w[3], w[4], w[5]);
        self.sr = s.ratio_weight.sqrt();
        self.srn = s.moment_ratio_weight.sqrt();
        let f_d = desired.force;
        let n_c = desired.moment - self.center.cross(&f_d);
        let mut scale = f_d.norm().max(n_c.norm());
        if !(scale > 0.0 && scale.is_finite()) {
            scale = 1.0;
        }
        self.scale = scale;
        let inv = 1.0 / scale;
        let mut delta = match zmp_on_plane(desired, z_ref) {
            Some(z) => z - self.center,
            None => rep - self.center,
        };
        let dn = delta.norm();
        if dn > self.radius {
            delta *= self.radius / dn;
        }
        self.delta = delta;
        let n_delta = n_c - delta.cross(&f_d);
        self.d = [0.0; MAX_ROWS];
        for r in 0..3 {
            self.d[r] = self.wf[r] * f_d[r] * inv;
            self.d[3 + r] = self.wn[r] * n_delta[r] * inv;
        }
        for (i, sp) in split.iter().enumerate() {
            let Some(l) = self.slot[i] else { continue };
            for r in 0..3 {
                self.d[6 + 6 * l + r] = self.sr * sp.force[r] * inv;
                self.d[9 + 6 * l + r] = self.srn * sp.moment[r] * inv;
            }
        }
        self.d_norm = self.d[..self.m].iter().map(|v| v * v).sum::<f64>().sqrt();
        let wf2 = self.wf.amax().powi(2);
        let wn2 = self.wn.amax().powi(2);
        for i in 0..LIMB_COUNT {
            if self.slot[i].is_none() {
                continue;
            }
            for v in 0..self.shape.0[i] as usize {
                let lever = self.lever[i][v] - delta;
                self.cnorm[i][v] = (wf2
                    + wn2 * lever.norm_squared()
                    + s.ratio_weight
                    + s.moment_ratio_weight * self.arm[i][v].norm_squared())
                .sqrt();
            }
        }
    }

    /// Column j of C (rows 0..m; the other entries are left untouched).
    pub(super) fn column(&self, j: usize, out: &mut [f64; MAX_ROWS]) {
        let Col { limb, vertex, edge } = self.cols[j];
        let (i, v) = (limb as usize, vertex as usize);
        let e = self.edges[i][edge as usize];
        let mom = (self.lever[i][v] - self.delta).cross(&e);
        let am = self.arm[i][v].cross(&e);
        out[..self.m].fill(0.0);
        let b = 6 + 6 * self.slot[i].unwrap_or(0);
        for r in 0..3 {
            out[r] = self.wf[r] * e[r];
            out[3 + r] = self.wn[r] * mom[r];
            out[b + r] = self.sr * e[r];
            out[b + 3 + r] = self.srn * am[r];
        }
    }

    /// Weight of row r of C (C = diag(weight) G with G of unit-weight rows).
    pub(super) fn row_weight(&self, r: usize) -> f64 {
        match r {
            0..3 => self.wf[r],
            3..6 => self.wn[r - 3],
            _ if (r - 6) % 6 < 3 => self.sr,
            _ => self.srn,
        }
    }

    /// Upper bound of ‖c_j‖ (used to scale tolerances).
    pub(super) fn column_norm(&self, j: usize) -> f64 {
        let c = self.cols[j];
        self.cnorm[c.limb as usize][c.vertex as usize]
    }

    /// Nonzero rows of a column of limb `i`: the 6 total-wrench rows and the limb's 6 rows.
    pub(super) fn limb_rows(&self, i: usize) -> usize {
        6 + 6 * self.slot[i].unwrap_or(0)
    }

    /// Limb wrenches (normalised, moment about p_i, eq. 8) of the λ in `x` (only the entries
    /// listed in `support` are read; all others are taken as zero).
    pub(super) fn limb_wrenches(&self, x: &[f64; MAX_LAMBDA], support: &[u8]) -> [Wrench; LIMB_COUNT] {
        let mut y = [Wrench::default(); LIMB_COUNT];
        for &j in support {
            let j = j as usize;
            let Col { limb, vertex, edge } = self.cols[j];
            let (i, v) = (limb as usize, vertex as usize);
            let f = self.edges[i][edge as usize] * x[j];
            y[i].force += f;
            y[i].moment += self.arm[i][v].cross(&f);
        }
        y
    }

    /// Limb wrenches (normalised, eq. 8) of a λ with all n entries set.
    pub(super) fn limb_wrenches_dense(&self, x: &[f64; MAX_LAMBDA]) -> [Wrench; LIMB_COUNT] {
        let mut y = [Wrench::default(); LIMB_COUNT];
        for j in 0..self.n {
            let Col { limb, vertex, edge } = self.cols[j];
            let (i, v) = (limb as usize, vertex as usize);
            let f = self.edges[i][edge as usize] * x[j];
            y[i].force += f;
            y[i].moment += self.arm[i][v].cross(&f);
        }
        y
    }

    /// r = d − C λ from the limb wrenches `y` of λ (normalised).
    pub(super) fn residual(&self, y: &[Wrench; LIMB_COUNT], r: &mut [f64; MAX_ROWS]) {
        let mut f = Vector3::zeros();
        let mut n = Vector3::zeros();
        for i in 0..LIMB_COUNT {
            if self.slot[i].is_none() {
                continue;
            }
            f += y[i].force;
            n += (self.position[i] - self.center).cross(&y[i].force) + y[i].moment;
        }
        let n_delta = n - self.delta.cross(&f);
        for k in 0..3 {
            r[k] = self.d[k] - self.wf[k] * f[k];
            r[3 + k] = self.d[3 + k] - self.wn[k] * n_delta[k];
        }
        for i in 0..LIMB_COUNT {
            let Some(l) = self.slot[i] else { continue };
            for k in 0..3 {
                r[6 + 6 * l + k] = self.d[6 + 6 * l + k] - self.sr * y[i].force[k];
                r[9 + 6 * l + k] = self.d[9 + 6 * l + k] - self.srn * y[i].moment[k];
            }
        }
    }

    /// w = Cᵀ r for every column (w_j = e_j · h_v with one 3-vector h_v per vertex:
    /// c_jᵀ r = e·(w_f∘r_f + √ρ r_if + (w_n∘r_n) × (lever − δ) + √ρ_n r_in × R v)).
    pub(super) fn dual(&self, r: &[f64; MAX_ROWS], w: &mut [f64; MAX_LAMBDA]) {
        let rf = Vector3::new(r[0], r[1], r[2]).component_mul(&self.wf);
        let rn = Vector3::new(r[3], r[4], r[5]).component_mul(&self.wn);
        for i in 0..LIMB_COUNT {
            let Some(l) = self.slot[i] else { continue };
            let b = 6 + 6 * l;
            let hf = rf + Vector3::new(r[b], r[b + 1], r[b + 2]) * self.sr;
            let hn = Vector3::new(r[b + 3], r[b + 4], r[b + 5]) * self.srn;
            let mut j = self.offset[i];
            for v in 0..self.shape.0[i] as usize {
                let h = hf + rn.cross(&(self.lever[i][v] - self.delta)) + hn.cross(&self.arm[i][v]);
                for e in &self.edges[i] {
                    w[j] = e.dot(&h);
                    j += 1;
                }
            }
        }
    }
}
