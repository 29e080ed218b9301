//! Reference: the paper's straightforward *product form* of eq. 19-22, both axes.
//!
//! This is what a direct port of §III-A computes each control cycle, with the per-node
//! matrices A_k, B_k of eq. 18 cached (one `cosh`/`sinh` per axis for the new front node
//! only, like the crate's solver):
//!
//! 1. accumulate Φ(F, P) = A_{F−1}⋯A_P and b = Σ_{i=P}^{F−1} Φ(F, i+1) B_i u_i (eq. 20) as
//!    Φ ← A_k Φ, b ← A_k b + B_k u_k over the 2F intervals of the window, keeping the
//!    partial products Φ(0, P), Φ(1, P) and their b on the way;
//! 2. with x_P = u_P, x_F = u_F, eq. 21 gives ẋ_P (and ẋ_F);
//! 3. x_0 = Φ(0, P) x_P + b(0) and eq. 22: x_1 = Φ(1, P) x_P + b(1).
//!
//! One 2×2·2×2 and one 2×2·2 product per interval and axis: linear in F like the crate's
//! two-sweep solver, but a12 ≈ e^{2ωT_p}/(2ω) makes step 2 a difference of huge numbers, so
//! it loses accuracy at long windows (see `tests/long_term.rs`). At F = 80 both agree to
//! 1e-9 (`tests/baselines.rs`), so the benchmark compares like with like.
//!
//! Bench-only code: not part of the library.

#![allow(dead_code)] // each includer (bench, test) uses its own subset

use multicontact_com::generator::long_term::{LongTermState, NodeDynamics};

/// Cached eq. 18 matrices of one node, one axis: A_k row-major and B_k.
#[derive(Clone, Copy, Debug, Default)]
struct AxisMat {
    a11: f64,
    a12: f64,
    a21: f64,
    a22: f64,
    b1: f64,
    b2: f64,
}

impl AxisMat {
    fn new(omega: f64, dt: f64) -> Self {
        let (c, s) = ((omega * dt).cosh(), (omega * dt).sinh());
        AxisMat {
            a11: c,
            a12: s / omega,
            a21: omega * s,
            a22: c,
            b1: 1.0 - c,
            b2: -omega * s,
        }
    }
}

/// Sliding window −F..=F with cached A_k, B_k (mirrored ring buffer, as in the crate).
#[derive(Clone, Debug)]
pub struct ProductForm {
    f: usize,
    n: usize,
    dt: f64,
    head: usize,
    nodes: Vec<NodeDynamics>,
    mats: Vec<[AxisMat; 2]>,
}

impl ProductForm {
    /// Window with F future and F past steps, every node `init`.
    pub fn new(f: usize, dt: f64, init: NodeDynamics) -> Self {
        let n = 2 * f + 1;
        let m = [AxisMat::new(init.omega[0], dt), AxisMat::new(init.omega[1], dt)];
        ProductForm {
            f,
            n,
            dt,
            head: 0,
            nodes: vec![init; 2 * n],
            mats: vec![m; 2 * n],
        }
    }

    fn write(&mut self, ring: usize, d: NodeDynamics) {
        let m = [
            AxisMat::new(d.omega[0], self.dt),
            AxisMat::new(d.omega[1], self.dt),
        ];
        let ring = ring % self.n;
        self.nodes[ring] = d;
        self.nodes[ring + self.n] = d;
        self.mats[ring] = m;
        self.mats[ring + self.n] = m;
    }

    /// Overwrite window node `i` ∈ −F..=F.
    pub fn set_node(&mut self, i: isize, d: NodeDynamics) {
        let ring = self.head + (i + self.f as isize) as usize;
        self.write(ring, d);
    }

    /// Slide the window one step: node −F is dropped, `front` becomes node F.
    pub fn push(&mut self, front: NodeDynamics) {
        let ring = self.head;
        self.head = (self.head + 1) % self.n;
        self.write(ring, front);
    }

    /// Eq. 19-22 on the current window, both axes.
    pub fn solve(&self) -> LongTermState {
        let f = self.f;
        let nodes = &self.nodes[self.head..self.head + self.n];
        let mats = &self.mats[self.head..self.head + self.n];
        let mut out = LongTermState::default();
        for a in 0..2 {
            // Φ row-major [p11 p12; p21 p22], b = [b1; b2].
            let (mut p11, mut p12, mut p21, mut p22) = (1.0, 0.0, 0.0, 1.0);
            let (mut b1, mut b2) = (0.0, 0.0);
            let mut at0 = [0.0; 6];
            let mut at1 = [0.0; 6];
            for k in 0..2 * f {
                let m = &mats[k][a];
                let u = nodes[k].u[a];
                let (n11, n12) = (m.a11 * p11 + m.a12 * p21, m.a11 * p12 + m.a12 * p22);
                let (n21, n22) = (m.a21 * p11 + m.a22 * p21, m.a21 * p12 + m.a22 * p22);
                let nb1 = m.a11 * b1 + m.a12 * b2 + m.b1 * u;
                let nb2 = m.a21 * b1 + m.a22 * b2 + m.b2 * u;
                (p11, p12, p21, p22, b1, b2) = (n11, n12, n21, n22, nb1, nb2);
                if k + 1 == f {
                    at0 = [p11, p12, p21, p22, b1, b2];
                } else if k + 1 == f + 1 {
                    at1 = [p11, p12, p21, p22, b1, b2];
                }
            }
            // Eq. 21 with x_P = u_P, x_F = u_F.
            let (xp, xf) = (nodes[0].u[a], nodes[2 * f].u[a]);
            let vp = -(p11 * xp - xf + b1) / p12;
            let vf = (-p22 * (p11 * xp - xf + b1) + p12 * (p21 * xp + b2)) / p12;
            std::hint::black_box(vf); // eq. 21's second row, computed as the paper does
            let x0 = [
                at0[0] * xp + at0[1] * vp + at0[4],
                at0[2] * xp + at0[3] * vp + at0[5],
            ];
            // Eq. 22.
            let x1 = [
                at1[0] * xp + at1[1] * vp + at1[4],
                at1[2] * xp + at1[3] * vp + at1[5],
            ];
            let n0 = nodes[f];
            out.x0[a] = x0;
            out.x1[a] = x1;
            out.u0[a] = n0.u[a];
            out.u1[a] = nodes[f + 1].u[a];
            out.omega0[a] = n0.omega[a];
            let m0 = &mats[f][a];
            out.e0[a] = m0.a11 + m0.a21 / n0.omega[a]; // cosh + sinh = e^{ωΔT}
        }
        out
    }
}
