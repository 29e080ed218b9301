//! Baseline (a): Kajita-style ZMP preview control (Kajita et al., ICRA 2003, "Biped walking
//! pattern generation by using preview control of zero-moment point"), the classic LTI
//! baseline. It cannot vary the CoM height: z_c is a constant of the model.
//!
//! Cart-table model per horizontal axis, ΔT sampling, jerk input:
//!   x_{k+1} = A x_k + B u_k,  x = [x, ẋ, ẍ],  A = [[1, ΔT, ΔT²/2], [0, 1, ΔT], [0, 0, 1]],
//!   B = [ΔT³/6, ΔT²/2, ΔT],   p_k = C x_k = x − (z_c/g) ẍ   (ZMP).
//! Gains (Katayama et al. 1985, as used by Kajita): the augmented (integral) system
//!   Ã = [[1, CA], [0, A]], B̃ = [CB; B], Q̃ = diag(Q_e, 0, 0, 0), R,
//! whose discrete algebraic Riccati equation is iterated at setup until convergence;
//!   K̃ = (R + B̃ᵀPB̃)⁻¹ B̃ᵀPÃ = [G_i, G_x],  Ã_c = Ã − B̃K̃,
//!   G_p(1) = −G_i,  G_p(j) = (R + B̃ᵀPB̃)⁻¹ B̃ᵀ X(j−1),  X(1) = −Ã_cᵀPĨ,  X(j) = Ã_cᵀX(j−1).
//! Control law per cycle:
//!   u_k = −G_i Σ_{i≤k} (p_i − p_ref,i) − G_x x_k − Σ_{j=1}^{N} G_p(j) p_ref,k+j.
//!
//! Per-cycle cost: the preview sum over the N = F future references plus the state update,
//! both axes (the gains are shared by both axes: same z_c).
//!
//! Bench-only code: not part of the library.

#![allow(dead_code)] // each includer (bench, test) uses its own subset

use nalgebra::{Matrix1x4, Matrix3, Matrix4, RowVector3, Vector3, Vector4};

/// Gains of the preview controller, computed once at setup.
#[derive(Clone, Debug)]
pub struct PreviewGains {
    /// Preview steps N.
    pub n: usize,
    /// Cart-table A.
    pub a: Matrix3<f64>,
    /// Cart-table B.
    pub b: Vector3<f64>,
    /// ZMP output row C.
    pub c: RowVector3<f64>,
    /// Integral gain G_i.
    pub gi: f64,
    /// State gain G_x.
    pub gx: RowVector3<f64>,
    /// Preview gains G_p(1..=N) (index j−1).
    pub gp: Vec<f64>,
    /// DARE iterations needed.
    pub dare_iterations: usize,
    /// Augmented Ã, B̃, Q̃, R and the DARE solution P (for checking).
    pub a_aug: Matrix4<f64>,
    /// B̃.
    pub b_aug: Vector4<f64>,
    /// Q̃.
    pub q_aug: Matrix4<f64>,
    /// R.
    pub r: f64,
    /// P.
    pub p_aug: Matrix4<f64>,
}

impl PreviewGains {
    /// Gains for N preview steps, period `dt`, constant CoM height `zc`, gravity `g`,
    /// weights Q_e (ZMP error integral) and R (jerk).
    pub fn new(n: usize, dt: f64, zc: f64, g: f64, qe: f64, r: f64) -> Self {
        let a = Matrix3::new(1.0, dt, dt * dt / 2.0, 0.0, 1.0, dt, 0.0, 0.0, 1.0);
        let b = Vector3::new(dt * dt * dt / 6.0, dt * dt / 2.0, dt);
        let c = RowVector3::new(1.0, 0.0, -zc / g);
        let ca = c * a;
        let cb = (c * b)[0];
        let mut at = Matrix4::zeros();
        at[(0, 0)] = 1.0;
        for j in 0..3 {
            at[(0, j + 1)] = ca[j];
            for i in 0..3 {
                at[(i + 1, j + 1)] = a[(i, j)];
            }
        }
        let bt = Vector4::new(cb, b[0], b[1], b[2]);
        let it = Vector4::new(1.0, 0.0, 0.0, 0.0);
        let mut q = Matrix4::zeros();
        q[(0, 0)] = qe;
        // DARE by fixed-point (Riccati difference equation) iteration.
        let mut p = q;
        let mut iterations = 0;
        loop {
            iterations += 1;
            let pb = p * bt;
            let s = r + (bt.transpose() * pb)[0];
            let pa = p * at;
            let btpa: Matrix1x4<f64> = bt.transpose() * pa;
            let next = q + at.transpose() * pa - btpa.transpose() * btpa / s;
            let next = (next + next.transpose()) * 0.5;
            let diff = (next - p).abs().max();
            let scale = next.abs().max();
            p = next;
            if diff <= 1e-13 * scale {
                break;
            }
            assert!(
                iterations < 1_000_000,
                "preview control DARE did not converge (rel. change {})",
                diff / scale
            );
        }
        let s = r + (bt.transpose() * p * bt)[0];
        let k: Matrix1x4<f64> = bt.transpose() * p * at / s;
        let gi = k[0];
        let gx = RowVector3::new(k[1], k[2], k[3]);
        let ac = at - bt * k;
        let mut x = -ac.transpose() * p * it;
        let mut gp = Vec::with_capacity(n);
        gp.push(-gi);
        for _ in 1..n {
            gp.push((bt.transpose() * x)[0] / s);
            x = ac.transpose() * x;
        }
        PreviewGains {
            n,
            a,
            b,
            c,
            gi,
            gx,
            gp,
            dare_iterations: iterations,
            a_aug: at,
            b_aug: bt,
            q_aug: q,
            r,
            p_aug: p,
        }
    }
}

/// State of one axis.
#[derive(Clone, Copy, Debug, Default)]
struct Axis {
    x: [f64; 3],
    sum_e: f64,
}

/// Preview controller for both horizontal axes with its sliding ZMP reference window.
#[derive(Clone, Debug)]
pub struct PreviewControl {
    g: PreviewGains,
    // Flattened A, B, C and G_x for the per-cycle update.
    a: [[f64; 3]; 3],
    b: [f64; 3],
    c: [f64; 3],
    gx: [f64; 3],
    axes: [Axis; 2],
    /// Mirrored ring of the N+1 references p_ref,k … p_ref,k+N per axis.
    refs: [Vec<f64>; 2],
    head: usize,
}

impl PreviewControl {
    /// Controller at rest over `init` (CoM = ZMP = `init`); the whole reference window is
    /// `init`.
    pub fn new(gains: PreviewGains, init: [f64; 2]) -> Self {
        let n1 = gains.n + 1;
        let mut a = [[0.0; 3]; 3];
        for (i, row) in a.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = gains.a[(i, j)];
            }
        }
        let b = [gains.b[0], gains.b[1], gains.b[2]];
        let c = [gains.c[0], gains.c[1], gains.c[2]];
        let gx = [gains.gx[0], gains.gx[1], gains.gx[2]];
        let axes = [
            Axis {
                x: [init[0], 0.0, 0.0],
                sum_e: 0.0,
            },
            Axis {
                x: [init[1], 0.0, 0.0],
                sum_e: 0.0,
            },
        ];
        let refs = [vec![init[0]; 2 * n1], vec![init[1]; 2 * n1]];
        PreviewControl {
            g: gains,
            a,
            b,
            c,
            gx,
            axes,
            refs,
            head: 0,
        }
    }

    /// The gains.
    pub fn gains(&self) -> &PreviewGains {
        &self.g
    }

    /// Overwrite reference p_ref,k+j of the current window (j ∈ 0..=N).
    pub fn set_reference(&mut self, j: usize, r: [f64; 2]) {
        let n1 = self.g.n + 1;
        let pos = (self.head + j) % n1;
        for a in 0..2 {
            self.refs[a][pos] = r[a];
            self.refs[a][pos + n1] = r[a];
        }
    }

    /// CoM state [x, ẋ, ẍ] of axis `a`.
    pub fn state(&self, a: usize) -> [f64; 3] {
        self.axes[a].x
    }

    /// One control cycle k: computes the jerk from the window p_ref,k … p_ref,k+N, advances
    /// the state, then slides the window (drops p_ref,k, appends `front` = p_ref,k+N+1).
    /// Returns the ZMP p_k = C x_k of this cycle per axis.
    pub fn step(&mut self, front: [f64; 2]) -> [f64; 2] {
        let n = self.g.n;
        let n1 = n + 1;
        let mut zmp = [0.0; 2];
        for (a, ax) in self.axes.iter_mut().enumerate() {
            let w = &self.refs[a][self.head..self.head + n1];
            let x = ax.x;
            let p = self.c[0] * x[0] + self.c[1] * x[1] + self.c[2] * x[2];
            ax.sum_e += p - w[0];
            // Preview sum, 4 accumulators so that it vectorises.
            let mut acc = [0.0; 4];
            let (gc, gr) = self.g.gp.as_chunks::<4>();
            let (wc, wr) = w[1..].as_chunks::<4>();
            for (g4, w4) in gc.iter().zip(wc) {
                for l in 0..4 {
                    acc[l] += g4[l] * w4[l];
                }
            }
            let mut preview = (acc[0] + acc[1]) + (acc[2] + acc[3]);
            for (g, r) in gr.iter().zip(wr) {
                preview += g * r;
            }
            let u =
                -self.g.gi * ax.sum_e - (self.gx[0] * x[0] + self.gx[1] * x[1] + self.gx[2] * x[2]) - preview;
            let mut nx = [0.0; 3];
            for i in 0..3 {
                nx[i] = self.a[i][0] * x[0] + self.a[i][1] * x[1] + self.a[i][2] * x[2] + self.b[i] * u;
            }
            ax.x = nx;
            zmp[a] = p;
        }
        let slot = self.head;
        self.head = (self.head + 1) % n1;
        for a in 0..2 {
            self.refs[a][slot] = front[a];
            self.refs[a][slot + n1] = front[a];
        }
        zmp
    }
}
