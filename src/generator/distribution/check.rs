//! The cheap feasibility check of the α-split (no QP) and the realised wrench and ZMP.

use super::super::limb::LIMB_COUNT;
use super::super::plan::Contact;
use super::super::wrench::Wrench;
use super::contact::{cross2, ContactSet};
use nalgebra::{Vector2, Vector3};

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

/// Length tolerance of the cheap check [m].
const GEOM_TOL: f64 = 1e-9;

/// Cheap sufficient test that wrench (f, n) (world, moment about p_i) is realisable by
/// pyramid forces at the vertices of contact `c` (eq. 6-8). See [`Distributor::solve`].
pub(super) fn limb_feasible(c: &Contact, w: &Wrench, mu: f64) -> bool {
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

/// Σ [f_i; p_i × f_i + n_i] (eq. 9).
pub(super) fn total_wrench(limbs: &[Wrench; LIMB_COUNT], position: &[Vector3<f64>; LIMB_COUNT]) -> Wrench {
    let mut t = Wrench::default();
    for (w, p) in limbs.iter().zip(position.iter()) {
        t.force += w.force;
        t.moment += p.cross(&w.force) + w.moment;
    }
    t
}

/// Representative point Σ α_zi p_i / Σ α_zi over the limbs in contact (mean contact position
/// if the ratios do not sum to a positive value; origin without contact) and its height z_ref.
pub(super) fn representative_point(
    contacts: &ContactSet,
    alpha: &[Vector3<f64>; LIMB_COUNT],
) -> (Vector3<f64>, f64) {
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
