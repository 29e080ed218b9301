//! Long-term CoM trajectory over the past-to-future window P = −F … F, eq. 17-22.
//!
//! # Stable formulation
//! The paper solves the two-point boundary value problem x_P = u_P, x_F = u_F through the
//! product form Φ(F, P) of eq. 20-21, whose entry a12 ≈ e^{2ωT_p}/(2ω) makes the solution
//! a difference of huge numbers (1e2 m error at F = 1280 in f64). We solve the same discrete
//! system (zero-order-hold u, piecewise-constant ω, exactly eq. 17-18) without ever forming
//! Φ:
//!
//! * On interval k (constant ω_k, u_k) split the state into the divergent and convergent
//!   components ξ = x + ẋ/ω_k and ζ = x − ẋ/ω_k. Across the interval
//!   ξ⁺ − u = E(ξ − u), ζ⁺ − u = (ζ − u)/E with E = e^{ω_k ΔT}.
//! * At node k+1, where ω changes to ω_{k+1}, the components re-mix with
//!   r = ω_k/ω_{k+1}: ξ' = pξ + qζ, ζ' = qξ + pζ, p = (1+r)/2, q = (1−r)/2 (x, ẋ continuous).
//! * A *forward sweep* from P carries the boundary condition x_P = u_P as an affine relation
//!   d·ζ = n·ξ + m (initially d = 1, n = −1, m = 2u_P). Through an interval d grows by E²
//!   while n does not, so the relation only becomes better conditioned: this is the
//!   convergent component integrated in its stable direction.
//! * A *backward sweep* from F carries x_F = u_F as d·ξ = n·ζ + m: the divergent component
//!   integrated backward in time, again its stable direction.
//! * At node 0 the two relations form a 2×2 system with determinant d_f·d_b − n_f·n_b ≈ 1,
//!   which gives ξ_0, ζ_0 and so x_0, ẋ_0; node 1 (eq. 22) is one forward interval away.
//!
//! Both sweeps use the same update (mix, then interval), so they run as four independent
//! lanes (forward/backward × x/y) in one loop of F iterations, with no division except a
//! renormalisation every [`RENORM`] iterations. Per-node coefficients (E, u(E−1), q)
//! are cached in a mirrored ring buffer: each cycle computes only the new front node
//! (one `exp` per axis).

/// Renormalise the homogeneous relations every this many intervals. Growth per interval is
/// E² = e^{2ωΔT}; with ωΔT ≤ 1 (enforced by [`super::Generator`]) 16 intervals stay below e^{32}.
pub const RENORM: usize = 16;

/// Dynamics of one window node k for both horizontal axes (index 0 = x, 1 = y).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NodeDynamics {
    /// u_k, eq. 17 (representative point incl. the σ term) \[m\].
    pub u: [f64; 2],
    /// ω_k, eq. 18 \[1/s\].
    pub omega: [f64; 2],
}

/// Cached sweep coefficients of one node (see module doc). Only what the sweeps read, so
/// the window streams through the cache: p = 1 − q and r = p − q = 1 − 2q are derived.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct Coef {
    /// E_k = e^{ω_k ΔT}.
    e: [f64; 2],
    /// u_k (E_k − 1).
    g: [f64; 2],
    /// Mixing at this node from ω_{k−1} to ω_k: q = (1 − r)/2 with r = ω_{k−1}/ω_k.
    q: [f64; 2],
}

/// Solution of one cycle: long-term state at node 0 and node 1 per axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LongTermState {
    /// [x_0, ẋ_0] per axis (current time).
    pub x0: [[f64; 2]; 2],
    /// [x_1, ẋ_1] per axis (next cycle), eq. 22.
    pub x1: [[f64; 2]; 2],
    /// u_0 per axis.
    pub u0: [f64; 2],
    /// u_1 per axis.
    pub u1: [f64; 2],
    /// ω_0 per axis.
    pub omega0: [f64; 2],
    /// E_0 = e^{ω_0 ΔT} per axis.
    pub e0: [f64; 2],
}

/// The sliding window of node dynamics and the stable two-sweep solver.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct LongTerm {
    f: usize,
    n: usize,
    dt: f64,
    /// Ring position of node −F.
    head: usize,
    nodes: Vec<NodeDynamics>,
    coefs: Vec<Coef>,
}

impl LongTerm {
    /// Window with F future and F past steps, every node initialised to `init`.
    pub fn new(f: usize, dt: f64, init: NodeDynamics) -> Self {
        let n = 2 * f + 1;
        let mut lt = LongTerm {
            f,
            n,
            dt,
            head: 0,
            nodes: vec![init; 2 * n],
            coefs: vec![Coef::default(); 2 * n],
        };
        for i in 0..n {
            lt.write(i, init, init.omega);
        }
        lt
    }

    /// Whether the storage is that of [`LongTerm::new`] for `f` (a decoded FMU state is
    /// checked with it): the sizes, the ring position and the period.
    pub fn is_sized_for(&self, f: usize) -> bool {
        let n = 2 * f + 1;
        self.f == f
            && self.n == n
            && self.nodes.len() == 2 * n
            && self.coefs.len() == 2 * n
            && self.head < n
            && self.dt.is_finite()
            && self.dt > 0.0
    }

    /// Where the cached sweep coefficients disagree with the nodes they are derived from (a
    /// decoded FMU state is checked with it; allocates nothing, runs outside cycles): each
    /// ring slot equal to its mirror, E = e^{ωΔT}, g = u(E − 1), and the mixing q with the
    /// node before (not checked at node −F, whose predecessor has left the window).
    pub fn cache_mismatch(&self) -> Option<String> {
        let n = self.n;
        for r in 0..n {
            if self.nodes[r] != self.nodes[r + n] || self.coefs[r] != self.coefs[r + n] {
                return Some(format!("ring slot {r} differs from its mirror"));
            }
        }
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()));
        let f = self.f as isize;
        for i in -f..=f {
            let d = self.node(i);
            let c = self.coefs[self.pos(i)];
            for a in 0..2 {
                let e = (d.omega[a] * self.dt).exp();
                let mut ok = close(c.e[a], e) && close(c.g[a], d.u[a] * (e - 1.0));
                if i > -f {
                    let q = 0.5 * (1.0 - self.node(i - 1).omega[a] / d.omega[a]);
                    ok &= close(c.q[a], q);
                }
                if !ok {
                    return Some(format!(
                        "the sweep coefficients of window node {i} (axis {a}) are not those of its dynamics"
                    ));
                }
            }
        }
        None
    }

    /// Ring position of window node `i` ∈ −F..=F.
    #[inline]
    fn pos(&self, i: isize) -> usize {
        self.head + (i + self.f as isize) as usize
    }

    /// Dynamics of window node `i` ∈ −F..=F.
    #[inline]
    pub fn node(&self, i: isize) -> NodeDynamics {
        self.nodes[self.pos(i)]
    }

    fn write(&mut self, ring: usize, d: NodeDynamics, omega_prev: [f64; 2]) {
        // Callers pass head + offset < 2n: a subtraction instead of a division.
        let ring = if ring >= self.n { ring - self.n } else { ring };
        // Re-writing a node with an unchanged ω (a refresh after a plan change) reuses its exp.
        let (old, old_c) = (self.nodes[ring], self.coefs[ring]);
        let mut c = Coef::default();
        for a in 0..2 {
            let e = if d.omega[a].to_bits() == old.omega[a].to_bits() && old_c.e[a] != 0.0 {
                old_c.e[a]
            } else if a == 1 && d.omega[1] == d.omega[0] {
                c.e[0]
            } else {
                (d.omega[a] * self.dt).exp()
            };
            c.e[a] = e;
            c.g[a] = d.u[a] * (e - 1.0);
            c.q[a] = if a == 1 && d.omega[1] == d.omega[0] && omega_prev[1] == omega_prev[0] {
                c.q[0]
            } else {
                0.5 * (1.0 - omega_prev[a] / d.omega[a])
            };
        }
        self.nodes[ring] = d;
        self.nodes[ring + self.n] = d;
        self.coefs[ring] = c;
        self.coefs[ring + self.n] = c;
    }

    /// Overwrite window node `i` (and its mixing with node i−1). Callers that change a run of
    /// nodes must go in increasing `i` and then call [`Self::remix`] for node `last+1`.
    pub fn set_node(&mut self, i: isize, d: NodeDynamics) {
        let prev = if i > -(self.f as isize) {
            self.node(i - 1).omega
        } else {
            d.omega
        };
        let ring = self.pos(i);
        self.write(ring, d, prev);
    }

    /// Recompute the mixing of node `i` with node i−1 after node i−1 changed (its data stays).
    pub fn remix(&mut self, i: isize) {
        let d = self.node(i);
        self.set_node(i, d);
    }

    /// Delay the window nodes `from..=F` by `by` nodes: node i takes the data of node
    /// i − `by` (its mixing coefficient stays valid when node i − 1 moved too). Used when
    /// every later phase of the plan shifts by `by`·ΔT; the caller re-sets the nodes before
    /// `from` that changed and node `from` itself (its predecessor changed).
    pub fn shift_nodes(&mut self, from: isize, by: usize) {
        let f = self.f as isize;
        let lo = from.max(by as isize - f);
        if lo > f {
            return;
        }
        // The window is one contiguous run of the doubled buffer: move it there, then bring
        // the mirror copies of the moved slots up to date.
        let (a, b, src) = (self.pos(lo), self.pos(f), self.pos(lo - by as isize));
        self.nodes.copy_within(src..=src + (b - a), a);
        self.coefs.copy_within(src..=src + (b - a), a);
        let n = self.n;
        if a < n {
            let e = b.min(n - 1);
            self.nodes.copy_within(a..=e, a + n);
            self.coefs.copy_within(a..=e, a + n);
        }
        if b >= n {
            let s = a.max(n);
            self.nodes.copy_within(s..=b, s - n);
            self.coefs.copy_within(s..=b, s - n);
        }
    }

    /// Slide the window one step: node −F is dropped, `front` becomes node F.
    pub fn push(&mut self, front: NodeDynamics) {
        let prev = self.node(self.f as isize).omega;
        let ring = self.head;
        self.head = (self.head + 1) % self.n;
        self.write(ring, front, prev);
    }

    /// Solve the boundary value problem x_P = u_P, x_F = u_F on the current window.
    pub fn solve(&self) -> LongTermState {
        let f = self.f;
        let w = &self.coefs[self.head..self.head + self.n];
        let nodes = &self.nodes[self.head..self.head + self.n];
        // Lanes: 0 = forward x, 1 = forward y, 2 = backward x, 3 = backward y.
        let mut d = [1.0f64; 4];
        let mut nn = [-1.0f64; 4];
        let mut m = [
            2.0 * nodes[0].u[0],
            2.0 * nodes[0].u[1],
            2.0 * nodes[2 * f].u[0],
            2.0 * nodes[2 * f].u[1],
        ];
        for it in 0..f {
            let cf = &w[it]; // forward: mix at node P+it, then interval P+it
            let mixb = &w[2 * f - it]; // backward: un-mix at node F−it ...
            let cb = &w[2 * f - it - 1]; // ... then interval F−1−it
                                         // The first iteration of each sweep starts at a boundary node: no mixing.
            let (qf, qn) = if it == 0 {
                ([0.0; 2], [0.0; 2])
            } else {
                (cf.q, mixb.q)
            };
            // Forward lanes mix with (p, q) and rescale m by r; backward lanes un-mix with
            // (p, −q) and keep m (module doc). p = 1 − q, r = 1 − 2q of the node.
            let p = [1.0 - qf[0], 1.0 - qf[1], 1.0 - qn[0], 1.0 - qn[1]];
            let q = [qf[0], qf[1], -qn[0], -qn[1]];
            let r = [1.0 - 2.0 * qf[0], 1.0 - 2.0 * qf[1], 1.0, 1.0];
            let e = [cf.e[0], cf.e[1], cb.e[0], cb.e[1]];
            let g = [cf.g[0], cf.g[1], cb.g[0], cb.g[1]];
            for l in 0..4 {
                let (p, q) = (p[l], q[l]);
                // mix
                let dm = d[l] * p + nn[l] * q;
                let nm = nn[l] * p + d[l] * q;
                let mm = m[l] * r[l];
                // interval
                let de = dm * e[l];
                d[l] = de * e[l];
                nn[l] = nm;
                m[l] = mm * e[l] + g[l] * (nm + de);
            }
            if it % RENORM == RENORM - 1 {
                for l in 0..4 {
                    let inv = 1.0 / d[l];
                    d[l] = 1.0;
                    nn[l] *= inv;
                    m[l] *= inv;
                }
            }
        }
        // Forward lanes: final mix at node 0 into basis ω_0.
        let c0 = &w[f];
        for a in 0..2 {
            let q = c0.q[a];
            let (p, r) = (1.0 - q, 1.0 - 2.0 * q);
            let dm = d[a] * p + nn[a] * q;
            let nm = nn[a] * p + d[a] * q;
            d[a] = dm;
            nn[a] = nm;
            m[a] *= r;
        }
        let mut out = LongTermState::default();
        let n0 = nodes[f];
        let n1 = nodes[f + 1];
        for a in 0..2 {
            let (df, nf, mf) = (d[a], nn[a], m[a]);
            let (db, nb, mb) = (d[a + 2], nn[a + 2], m[a + 2]);
            let det = df * db - nf * nb;
            let xi = (df * mb + nb * mf) / det;
            let zeta = (db * mf + nf * mb) / det;
            let om = n0.omega[a];
            let x0 = 0.5 * (xi + zeta);
            let v0 = 0.5 * om * (xi - zeta);
            let e = c0.e[a];
            let (ch, sh) = (0.5 * (e + 1.0 / e), 0.5 * (e - 1.0 / e));
            let u = n0.u[a];
            out.x0[a] = [x0, v0];
            out.x1[a] = [u + ch * (x0 - u) + sh / om * v0, om * sh * (x0 - u) + ch * v0];
            out.u0[a] = u;
            out.u1[a] = n1.u[a];
            out.omega0[a] = om;
            out.e0[a] = e;
        }
        out
    }
}
