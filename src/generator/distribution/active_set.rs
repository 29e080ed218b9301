//! Warm-started Lawson–Hanson active-set method for the force distribution QP of the module
//! docs written as non-negative least squares: minimise ‖C λ − d‖² subject to λ ≥ 0 (eq. 6-7:
//! λ are the friction-pyramid edge magnitudes), C and d from [`Problem`].
//!
//! # Method
//!
//! The passive set P (the λ allowed to be positive) holds linearly independent columns of C;
//! λ_P is the unconstrained least-squares solution on P, from a QR factorisation Qᵀ C_P = [R; 0]
//! kept in fixed-capacity storage and *updated* as columns enter (the new column is
//! transformed by the recorded reflections and rotations, then one Householder reflection
//! of its tail gives the new diagonal of R) and leave (the column is cut out of R and the
//! Hessenberg part re-triangularised by Givens rotations). Qᵀ d is updated alongside, so a
//! least-squares solve is one back substitution. C is never multiplied out into normal
//! equations: the conditioning stays that of C (≈ 1e3 / √ρ), not its square.
//!
//! Rank: the 6 total-wrench rows of C are linear combinations of the 6 limb rows of every
//! limb in contact (eq. 9), so C has rank 6 L (L limbs in contact), not 6 + 6 L; columns are
//! dependent too (the same edge at the four corners of a rectangle: c_3 = c_0 − c_1 + c_2).
//! This is handled in column space: a column whose component outside span(C_P) is below
//! [`RANK_TOL`] × its norm is never added. In exact arithmetic such a column has a zero dual
//! and is never chosen; if round-off gives it a dual within the acceptance bound it is
//! blocked, a larger dual means the factorisation is off: a singular working set, and the
//! caller falls back to clarabel. So at most 6 L columns are passive and R stays regular.
//!
//! Iteration (Lawson & Hanson 1974, ch. 23): with x feasible and the dual w = Cᵀ (d − C x),
//! the column with the largest scaled dual w_j / ‖c_j‖ enters if w_j exceeds the entering
//! tolerance ‖c_j‖ (1e-12 ‖r‖ + 1e-15 ‖d‖); if the new least-squares solution z has
//! non-positive entries, x moves towards z until the first one reaches 0 and that column
//! leaves (repeat). A column whose dual is at the round-off level does not enter, so a
//! degenerate (zero-dual) column cannot cycle in and out. (The tolerance relative to ‖r‖
//! matters: relative to ‖d‖ alone, nearly feasible problems, ‖r‖ ≪ ‖d‖, stopped early by
//! up to 0.1 N in the limb forces.)
//!
//! Anti-cycling: a column whose own z entry is not positive right after it entered (which
//! only round-off can cause) is taken out again and blocked until the next successful step;
//! after [`BLAND_AFTER`] least-squares solves the entering column is the lowest-index one
//! with a positive dual (Bland's rule) instead of the largest; and the number of
//! least-squares solves per call is capped (`DistributionSettings::active_set_max_iter`).
//!
//! Warm start: P starts as the previous cycle's passive set of the same contact shape (in
//! its order); columns with a non-positive least-squares value are dropped until the
//! solution is positive, then the iteration above runs. A fresh factorisation per cycle is
//! unavoidable: the moment rows of C move with the desired ZMP.
//!
//! Acceptance: a solution is returned only if its KKT residual, recomputed from scratch
//! (residual, dual), is within [`KKT_TOL_R`], [`KKT_TOL_D`] (100 × the entering tolerance,
//! see [`Report::kkt`]).
//!
//! Allocation: none; all storage is fixed-capacity and part of the struct.

use super::problem::{Problem, MAX_LAMBDA, MAX_ROWS};
use super::status::ActiveSetFailure;

/// Most passive columns (never more than the number of rows).
const MAX_PASSIVE: usize = MAX_ROWS;
/// Capacity of the recorded Householder reflections and Givens rotations; when full the
/// passive set is refactorised from scratch (which needs at most `MAX_PASSIVE` reflections).
const MAX_HOUSE: usize = 4 * MAX_ROWS;
const MAX_GIVENS: usize = 16 * MAX_ROWS;
const MAX_LOG: usize = MAX_HOUSE + MAX_GIVENS;

/// A column enters only if its dual w_j exceeds ‖c_j‖ (`DUAL_TOL_R` ‖r‖ + `DUAL_TOL_D` ‖d‖):
/// the residual r = d − C x is orthogonal to c_j within an angle of 1e-12, or w_j is at the
/// round-off level of r (≈ 1e-16 ‖d‖ per entry, times ‖c_j‖ and a few).
const DUAL_TOL_R: f64 = 1e-12;
const DUAL_TOL_D: f64 = 1e-15;
/// Acceptance bound, 100 × the entering tolerance: every accepted solution has
/// |w_j| ≤ ‖c_j‖ (`KKT_TOL_R` ‖r‖ + `KKT_TOL_D` ‖d‖) for λ_j > 0 and w_j ≤ the same for
/// λ_j = 0 (w = Cᵀ r = −½ ∂‖C λ − d‖²/∂λ, normalised units; λ ≥ 0 holds exactly).
pub const KKT_TOL_R: f64 = 1e-10;
/// See [`KKT_TOL_R`].
pub const KKT_TOL_D: f64 = 1e-13;
/// A column whose part outside span(C_P) is at most `RANK_TOL` ‖c_j‖ is dependent.
pub(super) const RANK_TOL: f64 = 1e-10;
/// Least-squares solves after which the entering column is chosen by Bland's rule.
const BLAND_AFTER: u32 = 60;

/// Outcome details of an accepted solve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Report {
    /// Least-squares solves (each a back substitution on the updated factorisation).
    pub(super) iterations: u32,
    /// KKT residual relative to the acceptance bound: max_j v_j / (‖c_j‖ (KKT_TOL_R ‖r‖ +
    /// KKT_TOL_D ‖d‖)) with v_j = |w_j| for λ_j > 0 and max(w_j, 0) for λ_j = 0, w = Cᵀ r,
    /// r = d − C λ; at most 1 (0.01 is the iteration's own entering tolerance).
    pub(super) kkt: f64,
    /// ‖C λ − d‖² (normalised objective without ε).
    pub(super) objective: f64,
}

#[derive(Clone, Copy, Debug)]
enum Op {
    House(u16),
    Givens(u16),
}

/// Workspace of the active-set method (fixed capacity, no allocation after construction).
#[derive(Clone)]
pub(super) struct ActiveSet {
    /// Qᵀ c_j of the passive columns, position-major: rows 0..=pos hold column `pos` of R.
    qc: [[f64; MAX_ROWS]; MAX_PASSIVE],
    /// Qᵀ d.
    qd: [f64; MAX_ROWS],
    /// Passive columns in factorisation order.
    passive: [u8; MAX_PASSIVE],
    k: usize,
    m: usize,
    house_v: [[f64; MAX_ROWS]; MAX_HOUSE],
    house_beta: [f64; MAX_HOUSE],
    house_start: [u8; MAX_HOUSE],
    n_house: usize,
    givens: [(u8, f64, f64); MAX_GIVENS],
    n_givens: usize,
    /// Orthogonal transformations in the order they were applied.
    log: [Op; MAX_LOG],
    n_log: usize,
    /// Current iterate (normalised λ).
    pub(super) x: [f64; MAX_LAMBDA],
    in_p: [bool; MAX_LAMBDA],
    blocked: [bool; MAX_LAMBDA],
    w: [f64; MAX_LAMBDA],
    zp: [f64; MAX_PASSIVE],
    r: [f64; MAX_ROWS],
    col: [f64; MAX_ROWS],
}

impl ActiveSet {
    pub(super) fn new() -> Self {
        ActiveSet {
            qc: [[0.0; MAX_ROWS]; MAX_PASSIVE],
            qd: [0.0; MAX_ROWS],
            passive: [0; MAX_PASSIVE],
            k: 0,
            m: 0,
            house_v: [[0.0; MAX_ROWS]; MAX_HOUSE],
            house_beta: [0.0; MAX_HOUSE],
            house_start: [0; MAX_HOUSE],
            n_house: 0,
            givens: [(0, 1.0, 0.0); MAX_GIVENS],
            n_givens: 0,
            log: [Op::House(0); MAX_LOG],
            n_log: 0,
            x: [0.0; MAX_LAMBDA],
            in_p: [false; MAX_LAMBDA],
            blocked: [false; MAX_LAMBDA],
            w: [0.0; MAX_LAMBDA],
            zp: [0.0; MAX_PASSIVE],
            r: [0.0; MAX_ROWS],
            col: [0.0; MAX_ROWS],
        }
    }

    /// The passive set of the last solve, in factorisation order (the next warm start).
    pub(super) fn passive(&self) -> &[u8] {
        &self.passive[..self.k]
    }

    /// Empty factorisation of `p` (Qᵀ d = d).
    fn reset(&mut self, p: &Problem) {
        self.k = 0;
        self.m = p.m;
        self.n_house = 0;
        self.n_givens = 0;
        self.n_log = 0;
        self.qd[..p.m].copy_from_slice(&p.d[..p.m]);
    }

    /// Apply the recorded transformations (Qᵀ) to `self.col`.
    fn apply_log(&mut self) {
        let m = self.m;
        for op in &self.log[..self.n_log] {
            match *op {
                Op::House(h) => {
                    let h = h as usize;
                    let s = self.house_start[h] as usize;
                    let v = &self.house_v[h][..m - s];
                    let x = &mut self.col[s..m];
                    let t = self.house_beta[h] * v.iter().zip(x.iter()).map(|(a, b)| a * b).sum::<f64>();
                    for (xi, vi) in x.iter_mut().zip(v) {
                        *xi -= t * vi;
                    }
                }
                Op::Givens(g) => {
                    let (row, c, s) = self.givens[g as usize];
                    let row = row as usize;
                    let (a, b) = (self.col[row], self.col[row + 1]);
                    self.col[row] = c * a + s * b;
                    self.col[row + 1] = -s * a + c * b;
                }
            }
        }
    }

    /// Refactorise the current passive set from scratch (empties the transformation log).
    fn refactor(&mut self, p: &Problem) -> Result<(), ActiveSetFailure> {
        let k = self.k;
        let mut cols = [0u8; MAX_PASSIVE];
        cols[..k].copy_from_slice(&self.passive[..k]);
        self.reset(p);
        for &j in &cols[..k] {
            self.in_p[j as usize] = false;
        }
        for &j in &cols[..k] {
            if !self.append(p, j as usize)? {
                return Err(ActiveSetFailure::SingularWorkingSet);
            }
        }
        Ok(())
    }

    /// Add column j at the end of the factorisation. `Ok(false)` (nothing changed) if it is
    /// numerically dependent on the passive columns or there is no room.
    fn append(&mut self, p: &Problem, j: usize) -> Result<bool, ActiveSetFailure> {
        let (k, m) = (self.k, self.m);
        if k >= m || k >= MAX_PASSIVE {
            return Ok(false);
        }
        if self.n_house >= MAX_HOUSE || self.n_log >= MAX_LOG {
            self.refactor(p)?;
        }
        p.column(j, &mut self.col);
        self.apply_log();
        let tail = &self.col[k..m];
        let sigma2: f64 = tail.iter().map(|v| v * v).sum();
        let sigma = sigma2.sqrt();
        if !sigma.is_finite() {
            return Err(ActiveSetFailure::NonFinite);
        }
        if !(sigma > RANK_TOL * p.column_norm(j)) {
            return Ok(false);
        }
        let alpha = if self.col[k] > 0.0 { -sigma } else { sigma };
        let h = self.n_house;
        let v = &mut self.house_v[h];
        v[..m - k].copy_from_slice(&self.col[k..m]);
        v[0] -= alpha;
        let vn2 = sigma2 - self.col[k] * self.col[k] + v[0] * v[0];
        let beta = 2.0 / vn2;
        self.house_beta[h] = beta;
        self.house_start[h] = k as u8;
        let t = beta
            * v[..m - k]
                .iter()
                .zip(&self.qd[k..m])
                .map(|(a, b)| a * b)
                .sum::<f64>();
        for (q, vi) in self.qd[k..m].iter_mut().zip(&v[..m - k]) {
            *q -= t * vi;
        }
        self.n_house += 1;
        self.log[self.n_log] = Op::House(h as u16);
        self.n_log += 1;
        let dst = &mut self.qc[k];
        dst[..k].copy_from_slice(&self.col[..k]);
        dst[k] = alpha;
        dst[k + 1..m].fill(0.0);
        self.passive[k] = j as u8;
        self.in_p[j] = true;
        self.k += 1;
        Ok(true)
    }

    /// Remove the passive column at position `pos` and re-triangularise R (Givens rotations).
    fn delete(&mut self, p: &Problem, pos: usize) -> Result<(), ActiveSetFailure> {
        if self.n_givens + self.k > MAX_GIVENS || self.n_log + self.k > MAX_LOG {
            self.refactor(p)?;
        }
        let j = self.passive[pos] as usize;
        self.in_p[j] = false;
        self.x[j] = 0.0;
        let k = self.k - 1;
        for c in pos..k {
            self.qc[c] = self.qc[c + 1];
            self.passive[c] = self.passive[c + 1];
        }
        self.k = k;
        for c in pos..k {
            let (a, b) = (self.qc[c][c], self.qc[c][c + 1]);
            let rr = a.hypot(b);
            let (cs, sn) = if rr > 0.0 { (a / rr, b / rr) } else { (1.0, 0.0) };
            self.qc[c][c] = rr;
            self.qc[c][c + 1] = 0.0;
            for cc in c + 1..k {
                let (x, y) = (self.qc[cc][c], self.qc[cc][c + 1]);
                self.qc[cc][c] = cs * x + sn * y;
                self.qc[cc][c + 1] = -sn * x + cs * y;
            }
            let (x, y) = (self.qd[c], self.qd[c + 1]);
            self.qd[c] = cs * x + sn * y;
            self.qd[c + 1] = -sn * x + cs * y;
            self.givens[self.n_givens] = (c as u8, cs, sn);
            self.log[self.n_log] = Op::Givens(self.n_givens as u16);
            self.n_givens += 1;
            self.n_log += 1;
        }
        Ok(())
    }

    /// Least-squares solution on P into `zp` (by position). `false` if not finite.
    fn ls(&mut self) -> bool {
        let k = self.k;
        for c in (0..k).rev() {
            let mut s = self.qd[c];
            for cc in c + 1..k {
                s -= self.qc[cc][c] * self.zp[cc];
            }
            self.zp[c] = s / self.qc[c][c];
        }
        self.zp[..k].iter().all(|v| v.is_finite())
    }

    /// Residual r = d − C x and dual w = Cᵀ r of the current iterate.
    /// Returns ‖r‖.
    fn dual(&mut self, p: &Problem) -> f64 {
        let y = p.limb_wrenches(&self.x, &self.passive[..self.k]);
        p.residual(&y, &mut self.r);
        p.dual(&self.r, &mut self.w);
        self.r[..p.m].iter().map(|v| v * v).sum::<f64>().sqrt()
    }

    /// Solve the problem `p` starting from the passive set `warm` (column indices, in order;
    /// entries out of range or repeated are ignored), with at most `max_iter` least-squares
    /// solves. On success the solution is `self.x` (normalised λ, zero outside
    /// [`Self::passive`]).
    pub(super) fn solve(
        &mut self,
        p: &Problem,
        warm: &[u8],
        max_iter: u32,
    ) -> Result<Report, ActiveSetFailure> {
        let n = p.n;
        self.reset(p);
        self.x[..n].fill(0.0);
        self.in_p[..n].fill(false);
        self.blocked[..n].fill(false);
        let mut iterations = 0u32;
        let count = |iterations: &mut u32| {
            *iterations += 1;
            if *iterations > max_iter {
                Err(ActiveSetFailure::IterationLimit)
            } else {
                Ok(())
            }
        };
        for &j in warm {
            let j = j as usize;
            if j < n && !self.in_p[j] {
                // A dependent warm column is simply not taken.
                self.append(p, j)?;
            }
        }
        // Warm start: drop columns until the least-squares solution on P is positive.
        while self.k > 0 {
            count(&mut iterations)?;
            if !self.ls() {
                return Err(ActiveSetFailure::NonFinite);
            }
            if self.zp[..self.k].iter().all(|&z| z > 0.0) {
                break;
            }
            for c in (0..self.k).rev() {
                if !(self.zp[c] > 0.0) {
                    self.delete(p, c)?;
                }
            }
        }
        for c in 0..self.k {
            self.x[self.passive[c] as usize] = self.zp[c];
        }
        // Lawson–Hanson.
        loop {
            let rn = self.dual(p);
            let tol = DUAL_TOL_R * rn + DUAL_TOL_D * p.d_norm;
            let accept = KKT_TOL_R * rn + KKT_TOL_D * p.d_norm;
            let bland = iterations >= BLAND_AFTER;
            let mut best: Option<(usize, f64)> = None;
            for j in 0..n {
                if self.in_p[j] || self.blocked[j] {
                    continue;
                }
                let cn = p.column_norm(j);
                let wj = self.w[j];
                if !(wj > tol * cn) {
                    continue;
                }
                let score = wj / cn;
                if best.is_none_or(|(_, b)| score > b) {
                    best = Some((j, score));
                    if bland {
                        break;
                    }
                }
            }
            let Some((t, _)) = best else { break };
            if !self.append(p, t)? {
                // c_t is in span(C_P) (e.g. the same edge at the 4th corner of a rectangle:
                // c_3 = c_0 − c_1 + c_2): its dual is 0 in exact arithmetic, so a dual at the
                // round-off level (within the acceptance bound) is ignored. A larger one means
                // the factorisation is off.
                if self.k < self.m && self.w[t] <= accept * p.column_norm(t) {
                    self.blocked[t] = true;
                    continue;
                }
                return Err(ActiveSetFailure::SingularWorkingSet);
            }
            let mut first = true;
            loop {
                count(&mut iterations)?;
                if !self.ls() {
                    return Err(ActiveSetFailure::NonFinite);
                }
                let k = self.k;
                if first && !(self.zp[k - 1] > 0.0) {
                    // Round-off made the entering column useless: out again, blocked.
                    self.delete(p, k - 1)?;
                    self.blocked[t] = true;
                    break;
                }
                first = false;
                if self.zp[..k].iter().all(|&z| z > 0.0) {
                    for c in 0..k {
                        self.x[self.passive[c] as usize] = self.zp[c];
                    }
                    self.blocked[..n].fill(false);
                    break;
                }
                // Move from x towards z until the first λ reaches 0.
                let mut alpha = 1.0f64;
                let mut at = 0;
                for c in 0..k {
                    let z = self.zp[c];
                    if !(z > 0.0) {
                        let xj = self.x[self.passive[c] as usize];
                        let a = xj / (xj - z);
                        if a < alpha {
                            alpha = a;
                            at = c;
                        }
                    }
                }
                for c in 0..k {
                    let j = self.passive[c] as usize;
                    self.x[j] += alpha * (self.zp[c] - self.x[j]);
                }
                self.x[self.passive[at] as usize] = 0.0;
                for c in (0..k).rev() {
                    if !(self.x[self.passive[c] as usize] > 0.0) {
                        self.delete(p, c)?;
                    }
                }
                if self.k == 0 {
                    break;
                }
            }
        }
        // Acceptance: KKT residual recomputed from the final iterate.
        let rn = self.dual(p);
        let accept = (KKT_TOL_R * rn + KKT_TOL_D * p.d_norm).max(f64::MIN_POSITIVE);
        let mut kkt = 0.0f64;
        for j in 0..n {
            let wj = self.w[j];
            let v = if self.in_p[j] { wj.abs() } else { wj.max(0.0) };
            if !v.is_finite() || !self.x[j].is_finite() {
                return Err(ActiveSetFailure::NonFinite);
            }
            kkt = kkt.max(v / (p.column_norm(j) * accept));
        }
        if !(kkt <= 1.0) {
            return Err(ActiveSetFailure::KktResidual);
        }
        // A diagnostic, saturated: an overflow to +inf would make the state unserializable.
        let objective = self.r[..p.m].iter().map(|v| v * v).sum::<f64>().min(f64::MAX);
        Ok(Report {
            iterations,
            kkt,
            objective,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::contact::pyramid_edges;
    use super::super::settings::DistributionSettings;
    use super::*;
    use crate::generator::plan::Contact;
    use crate::generator::wrench::{distribute, Wrench};
    use nalgebra::{DMatrix, DVector, Vector2, Vector3};

    /// Two soles and two finger triangles, a desired wrench with the ZMP beyond the toes.
    fn problem() -> Problem {
        let sole = [[0.12, 0.07], [-0.12, 0.07], [-0.12, -0.07], [0.12, -0.07]];
        let hand = [[0.05, 0.0], [-0.03, 0.04], [-0.03, -0.04]];
        let c = |x: f64, y: f64, z: f64, v: &[[f64; 2]], n: Vector3<f64>| {
            let v: Vec<Vector2<f64>> = v.iter().map(|&[a, b]| Vector2::new(a, b)).collect();
            Contact::new(Vector3::new(x, y, z), n, &v, Vector3::repeat(0.25)).unwrap()
        };
        let cs = [
            c(0.0, 0.1, 0.0, &sole, Vector3::z()),
            c(0.0, -0.1, 0.0, &sole, Vector3::z()),
            c(0.5, 0.25, 0.3, &hand, Vector3::new(-0.3, 0.1, 1.0)),
            c(0.5, -0.25, 0.3, &hand, Vector3::new(-0.3, -0.1, 1.0)),
        ];
        let set = [Some(&cs[0]), Some(&cs[1]), Some(&cs[2]), Some(&cs[3])];
        let s = DistributionSettings::default();
        let mut p = Problem::new();
        p.load_geometry(&set, &pyramid_edges(s.friction));
        let f = Vector3::new(80.0, -30.0, 500.0);
        let zmp = Vector3::new(0.4, 0.05, 0.1);
        let w = Wrench {
            force: f,
            moment: zmp.cross(&f),
        };
        let alpha = [Vector3::repeat(0.25); 4];
        let split = distribute(&w, &alpha, &cs.each_ref().map(|c| c.position));
        p.load_cycle(&w, &split, 0.1, Vector3::zeros(), &s);
        p
    }

    /// The passive columns as a dense matrix, and d.
    fn dense(p: &Problem, cols: &[u8]) -> (DMatrix<f64>, DVector<f64>) {
        let mut c = [0.0; MAX_ROWS];
        let mut a = DMatrix::zeros(p.m, cols.len());
        for (k, &j) in cols.iter().enumerate() {
            p.column(j as usize, &mut c);
            for r in 0..p.m {
                a[(r, k)] = c[r];
            }
        }
        (a, DVector::from_column_slice(&p.d[..p.m]))
    }

    #[test]
    fn updated_factorisation_solves_as_accurately_as_a_fresh_qr_through_log_overflows() {
        let p = problem();
        let mut s = ActiveSet::new();
        s.reset(&p);
        s.in_p[..p.n].fill(false);
        let mut seed = 12345u64;
        let mut next = |n: usize| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 33) as usize) % n
        };
        let (mut appends, mut deletes, mut worst) = (0, 0, 0.0f64);
        for op in 0..3000 {
            // Keep between 4 and 20 columns: grow when small, shrink when large.
            let grow = s.k < 4 || (s.k < 20 && next(2) == 0);
            if grow {
                let j = next(p.n);
                if s.in_p[j] {
                    continue;
                }
                if s.append(&p, j).unwrap() {
                    appends += 1;
                }
            } else {
                let pos = next(s.k);
                s.delete(&p, pos).unwrap();
                deletes += 1;
            }
            assert!(s.ls(), "op {op}");
            // Reference: nalgebra's Householder QR of the same columns. Random column sets
            // can be nearly dependent (κ up to ≈ 1e10), so the solutions are compared by
            // what least squares guarantees: the normal-equation residual Cᵀ (d − C z) and
            // the residual norm.
            let (a, d) = dense(&p, s.passive());
            let qr = a.clone().qr();
            let want = qr.r().solve_upper_triangular(&(qr.q().transpose() * &d)).unwrap();
            let got = DVector::from_column_slice(&s.zp[..s.k]);
            let (rg, rw) = (&d - &a * &got, &d - &a * &want);
            let (gg, gw) = ((a.transpose() * &rg).amax(), (a.transpose() * &rw).amax());
            let floor = 1e-14 * a.norm() * d.norm();
            assert!(gg <= 10.0 * gw + floor, "op {op}: Cᵀ r {gg:e} vs fresh QR {gw:e}");
            assert!((rg.norm() - rw.norm()).abs() <= 1e-12 * d.norm(), "op {op}: ‖r‖");
            worst = worst.max(gg / (a.norm() * d.norm()));
        }
        // The logs overflowed many times (refactorisations) and both updates ran often.
        assert!(
            appends > 1000 && deletes > 1000,
            "{appends} appends, {deletes} deletes"
        );
        assert!(appends > 2 * MAX_HOUSE && deletes * 8 > MAX_GIVENS);
        println!("{appends} appends, {deletes} deletes; largest ‖Cᵀ r‖ / (‖C‖ ‖d‖) {worst:e}");
    }

    #[test]
    fn objective_saturates() {
        // A desired wrench of 1e200 (a forged FMU state once made one): ‖C λ − d‖² overflows
        // to +inf unless saturated, and a state holding +inf can no longer be loaded.
        let mut p = problem();
        for v in p.d[..p.m].iter_mut() {
            *v = 1e200;
        }
        let mut s = ActiveSet::new();
        match s.solve(&p, &[], 200) {
            Ok(r) => assert_eq!(r.objective, f64::MAX),
            Err(e) => panic!("{e:?}"),
        }
    }

    #[test]
    fn solution_satisfies_the_kkt_conditions_warm_and_cold() {
        let p = problem();
        let mut s = ActiveSet::new();
        let cold = s.solve(&p, &[], 200).unwrap();
        let mut warm_set = [0u8; MAX_PASSIVE];
        let k = s.passive().len();
        warm_set[..k].copy_from_slice(s.passive());
        let x_cold = s.x;
        // Warm from the optimal set: one least-squares solve, same solution.
        let warm = s.solve(&p, &warm_set[..k], 200).unwrap();
        assert_eq!(warm.iterations, 1);
        assert!(cold.iterations > 5);
        for j in 0..p.n {
            assert!((s.x[j] - x_cold[j]).abs() <= 1e-12, "λ_{j}");
        }
        // A warm start from a poor guess (every other column) still converges.
        let guess: Vec<u8> = (0..p.n as u8).step_by(2).collect();
        let r = s.solve(&p, &guess, 200).unwrap();
        assert!(r.kkt <= 1.0 && (r.objective - cold.objective).abs() <= 1e-12 * cold.objective);
        // Dual feasibility and complementarity, from scratch.
        let y = p.limb_wrenches_dense(&s.x);
        let (mut res, mut w) = ([0.0; MAX_ROWS], [0.0; MAX_LAMBDA]);
        p.residual(&y, &mut res);
        p.dual(&res, &mut w);
        let rn = res[..p.m].iter().map(|v| v * v).sum::<f64>().sqrt();
        for j in 0..p.n {
            let bound = p.column_norm(j) * (KKT_TOL_R * rn + KKT_TOL_D * p.d_norm);
            assert!(s.x[j] >= 0.0);
            if s.x[j] > 0.0 {
                assert!(w[j].abs() <= bound, "passive λ_{j}: dual {}", w[j]);
            } else {
                assert!(w[j] <= bound, "λ_{j} = 0: dual {}", w[j]);
            }
        }
        // An iteration cap below the need is reported, not hidden.
        assert_eq!(s.solve(&p, &[], 3), Err(ActiveSetFailure::IterationLimit));
    }
}
