//! Baseline (b): condensed linear MPC over the same horizon F, solved with clarabel every
//! cycle (the MPC side of the paper's Fig. 5 comparison).
//!
//! Per horizontal axis, the cart-table model of the preview-control baseline
//! (x = [x, ẋ, ẍ], jerk input, p = x − (z_c/g) ẍ, constant z_c, ΔT sampling). Condensed
//! over the horizon i = 1..=F:
//!   p_{k+i} = C A^i x_k + Σ_{j<i} C A^{i−1−j} B u_{k+j},  i.e.  p = S x_k + T U,
//! with T lower-triangular Toeplitz (F×F) and U the F jerks (decision variables). The QP
//!   minimise  Σ_i (p_{k+i} − p_ref,k+i)² + r Σ_j u_{k+j}² + w_T (ξ_{k+F} − p_ref,k+F)²
//!   s.t.      p_ref,k+i − β ≤ p_{k+i} ≤ p_ref,k+i + β      (β = 0.1 m, 2F box inequalities)
//! has the dense F×F Hessian 2(TᵀT + rI + w_T t tᵀ) and the dense 2F×F constraint matrix
//! [T; −T]. ξ = x + ẋ/ω (ω = √(g/z_c)) is the DCM, ξ_{k+F} = c_ξ A^F x_k + tᵀU.
//!
//! The terminal DCM term (weight w_T; the benchmark uses 100) is what makes the receding
//! horizon loop *work* at short horizons: the ZMP-only cost is blind to the divergent mode
//! x ∝ e^{ωt} (its ZMP x − (z_c/g)ẍ is 0), and with the jerk regularisation alone the closed
//! loop lets the CoM run away after a 0.1 m ZMP step for F ≤ 160 (0.8 s); it only tracks at
//! F = 320. The term is a rank-one update of the dense Hessian: it changes neither the size
//! nor the structure of the QP.
//!
//! Each cycle builds the whole problem as clarabel `CscMatrix`es from the current state and
//! reference window (a real MPC with changing references does this), solves it with a fresh
//! `DefaultSolver`, checks `SolverStatus::Solved` (fails loudly otherwise), applies the first
//! jerk and advances the state. Both axes: two QPs per cycle.
//!
//! Bench-only code: not part of the library.

#![allow(dead_code)] // each includer (bench, test) uses its own subset

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};

/// Condensed MPC for both horizontal axes with its sliding reference window.
#[derive(Clone, Debug)]
pub struct CondensedMpc {
    f: usize,
    a: [[f64; 3]; 3],
    b: [f64; 3],
    c: [f64; 3],
    /// Rows C A^i, i = 1..=F.
    s: Vec<[f64; 3]>,
    /// Toeplitz column h_m = C A^m B, m = 0..F−1 (T[i][j] = h_{i−j}).
    h: Vec<f64>,
    /// c_ξ A^F: terminal DCM of the free response.
    xi_free: [f64; 3],
    /// t_j = c_ξ A^{F−1−j} B.
    xi_t: Vec<f64>,
    /// Terminal DCM weight w_T.
    wt: f64,
    /// Upper triangle of the Hessian 2(TᵀT + rI + w_T t tᵀ), column-major (column j: rows 0..=j).
    hess: Vec<f64>,
    bound: f64,
    x: [[f64; 3]; 2],
    /// Mirrored ring of p_ref,k+1 … p_ref,k+F per axis.
    refs: [Vec<f64>; 2],
    head: usize,
    /// Solver iterations of the last cycle per axis.
    pub last_iterations: [u32; 2],
    /// Predicted ZMP p_{k+1..=k+F} of the last cycle per axis.
    pub last_prediction: [Vec<f64>; 2],
    /// Reference window p_ref,k+1..=k+F of the last cycle per axis.
    pub last_reference: [Vec<f64>; 2],
}

impl CondensedMpc {
    /// MPC with horizon `f`, period `dt`, CoM height `zc`, gravity `g`, jerk weight `r`,
    /// terminal DCM weight `wt`, ZMP band ±`bound` around the reference; at rest over `init`
    /// with the whole window `init`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(f: usize, dt: f64, zc: f64, g: f64, r: f64, wt: f64, bound: f64, init: [f64; 2]) -> Self {
        assert!(f >= 1);
        let a = [[1.0, dt, dt * dt / 2.0], [0.0, 1.0, dt], [0.0, 0.0, 1.0]];
        let b = [dt * dt * dt / 6.0, dt * dt / 2.0, dt];
        let c = [1.0, 0.0, -zc / g];
        let mul_row = |row: [f64; 3]| {
            let mut o = [0.0; 3];
            for (j, v) in o.iter_mut().enumerate() {
                *v = row[0] * a[0][j] + row[1] * a[1][j] + row[2] * a[2][j];
            }
            o
        };
        let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
        // row·A^m for m = 0..=F.
        let powers = |row: [f64; 3]| {
            let mut v = Vec::with_capacity(f + 1);
            v.push(row);
            for m in 0..f {
                let next = mul_row(v[m]);
                v.push(next);
            }
            v
        };
        let cam = powers(c);
        let s: Vec<[f64; 3]> = cam[1..].to_vec();
        let h: Vec<f64> = (0..f).map(|m| dot(cam[m], b)).collect();
        let xiam = powers([1.0, (zc / g).sqrt(), 0.0]);
        let xi_free = xiam[f];
        let xi_t: Vec<f64> = (0..f).map(|j| dot(xiam[f - 1 - j], b)).collect();
        // (TᵀT)_{jl} = Σ_{i ≥ max(j,l)} h_{i−j} h_{i−l}.
        let mut hess = Vec::with_capacity(f * (f + 1) / 2);
        for l in 0..f {
            for j in 0..=l {
                let mut sum = 0.0;
                for i in l..f {
                    sum += h[i - j] * h[i - l];
                }
                sum += wt * xi_t[j] * xi_t[l];
                if j == l {
                    sum += r;
                }
                hess.push(2.0 * sum);
            }
        }
        let refs = [vec![init[0]; 2 * f], vec![init[1]; 2 * f]];
        CondensedMpc {
            f,
            a,
            b,
            c,
            s,
            h,
            xi_free,
            xi_t,
            wt,
            hess,
            bound,
            x: [[init[0], 0.0, 0.0], [init[1], 0.0, 0.0]],
            refs,
            head: 0,
            last_iterations: [0; 2],
            last_prediction: [vec![0.0; f], vec![0.0; f]],
            last_reference: [vec![0.0; f], vec![0.0; f]],
        }
    }

    /// ZMP band half-width β [m].
    pub fn bound(&self) -> f64 {
        self.bound
    }

    /// CoM state [x, ẋ, ẍ] of axis `a`.
    pub fn state(&self, a: usize) -> [f64; 3] {
        self.x[a]
    }

    /// Replace the CoM state of axis `a` (a measured state).
    pub fn set_state(&mut self, a: usize, x: [f64; 3]) {
        self.x[a] = x;
    }

    /// Overwrite reference p_ref,k+i of the current window (i ∈ 1..=F).
    pub fn set_reference(&mut self, i: usize, r: [f64; 2]) {
        let pos = (self.head + i - 1) % self.f;
        for a in 0..2 {
            self.refs[a][pos] = r[a];
            self.refs[a][pos + self.f] = r[a];
        }
    }

    /// Build and solve the QP of axis `a` for the current state and window; returns the
    /// optimal first jerk.
    fn solve_axis(&mut self, a: usize) -> f64 {
        let f = self.f;
        let x = self.x[a];
        let w = &self.refs[a][self.head..self.head + f];
        // Free response minus reference: e_i = C A^{i+1} x − p_ref,k+1+i.
        let e: Vec<f64> = (0..f)
            .map(|i| self.s[i][0] * x[0] + self.s[i][1] * x[1] + self.s[i][2] * x[2] - w[i])
            .collect();
        // Terminal DCM error of the free response.
        let xf = &self.xi_free;
        let exi = xf[0] * x[0] + xf[1] * x[1] + xf[2] * x[2] - w[f - 1];
        // q = 2 (Tᵀ e + w_T t e_ξ).
        let q: Vec<f64> = (0..f)
            .map(|j| {
                let s: f64 = (j..f).map(|i| self.h[i - j] * e[i]).sum();
                2.0 * (s + self.wt * self.xi_t[j] * exi)
            })
            .collect();
        // P: upper triangle of the dense Hessian.
        let mut colptr = Vec::with_capacity(f + 1);
        let mut rowval = Vec::with_capacity(self.hess.len());
        colptr.push(0);
        for l in 0..f {
            rowval.extend(0..=l);
            colptr.push(rowval.len());
        }
        let p = CscMatrix::new(f, f, colptr, rowval, self.hess.clone());
        // A = [T; −T], b = [β − e; β + e]:  T U + s = β − e,  −T U + s = β + e,  s ≥ 0.
        let nnz = f * (f + 1);
        let mut colptr = Vec::with_capacity(f + 1);
        let mut rowval = Vec::with_capacity(nnz);
        let mut nzval = Vec::with_capacity(nnz);
        colptr.push(0);
        for j in 0..f {
            for i in j..f {
                rowval.push(i);
                nzval.push(self.h[i - j]);
            }
            for i in j..f {
                rowval.push(f + i);
                nzval.push(-self.h[i - j]);
            }
            colptr.push(rowval.len());
        }
        let am = CscMatrix::new(2 * f, f, colptr, rowval, nzval);
        let mut bv = Vec::with_capacity(2 * f);
        bv.extend(e.iter().map(|ei| self.bound - ei));
        bv.extend(e.iter().map(|ei| self.bound + ei));
        let cones = [NonnegativeConeT(2 * f)];
        let settings = DefaultSettings {
            verbose: false,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&p, &q, &am, &bv, &cones, settings)
            .unwrap_or_else(|err| panic!("MPC F={f} axis {a}: clarabel setup failed: {err:?}"));
        solver.solve();
        let status = solver.solution.status;
        assert!(
            status == SolverStatus::Solved,
            "MPC F={f} axis {a}: clarabel status {status:?} after {} iterations",
            solver.solution.iterations
        );
        let u = &solver.solution.x;
        self.last_iterations[a] = solver.solution.iterations;
        for i in 0..f {
            let tu: f64 = (0..=i).map(|j| self.h[i - j] * u[j]).sum();
            self.last_prediction[a][i] = e[i] + w[i] + tu;
            self.last_reference[a][i] = w[i];
        }
        u[0]
    }

    /// One control cycle k: solve both axes' QPs over p_ref,k+1 … p_ref,k+F, apply the first
    /// jerk, then slide the window (append `front` = p_ref,k+F+1). Returns the ZMP p_{k+1} of
    /// the new state per axis.
    pub fn step(&mut self, front: [f64; 2]) -> [f64; 2] {
        let mut zmp = [0.0; 2];
        for (a, z) in zmp.iter_mut().enumerate() {
            let u = self.solve_axis(a);
            let x = self.x[a];
            let mut nx = [0.0; 3];
            for i in 0..3 {
                nx[i] = self.a[i][0] * x[0] + self.a[i][1] * x[1] + self.a[i][2] * x[2] + self.b[i] * u;
            }
            self.x[a] = nx;
            *z = self.c[0] * nx[0] + self.c[1] * nx[1] + self.c[2] * nx[2];
        }
        let slot = self.head;
        self.head = (self.head + 1) % self.f;
        for a in 0..2 {
            self.refs[a][slot] = front[a];
            self.refs[a][slot + self.f] = front[a];
        }
        zmp
    }
}
