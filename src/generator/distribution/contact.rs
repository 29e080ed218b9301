//! The contact model of eq. 4-7: which contacts are active, their geometry (the cache key of a
//! solver), its validation, and the friction-pyramid edges.

use super::super::limb::LIMB_COUNT;
use super::super::plan::{Contact, MAX_VERTICES};
use super::status::InputField;
use nalgebra::{Matrix3, Vector2, Vector3};

/// Number of edges of the polyhedral friction cone at every contact vertex (N_j = 4, eq. 6).
pub const PYRAMID_EDGES: usize = 4;

/// The active contacts of one cycle: `Some(contact)` for each limb in contact
/// (index = `Limb::index`). Only `position`, `rotation`, `vertices` and `n_vertices` are used;
/// the surface normal is the z column of `rotation` (eq. 4).
pub type ContactSet<'a> = [Option<&'a Contact>; LIMB_COUNT];

/// The contact geometry that determines the QP structure (cache key of the solver).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct LimbGeom {
    position: Vector3<f64>,
    rotation: Matrix3<f64>,
    vertices: [Vector2<f64>; MAX_VERTICES],
    n_vertices: usize,
}

impl LimbGeom {
    pub(super) fn of(c: &Contact) -> Self {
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

pub(super) fn same_config(key: &[Option<LimbGeom>; LIMB_COUNT], contacts: &ContactSet) -> bool {
    key.iter().zip(contacts.iter()).all(|(k, c)| match (k, c) {
        (None, None) => true,
        (Some(k), Some(c)) => k.matches(c),
        _ => false,
    })
}

/// Check one contact is usable; `Err(field)` names the problem.
pub(super) fn validate_contact(c: &Contact) -> Result<(), InputField> {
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

pub(super) fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Pyramid edges ê_k in the limb frame: normalised (±μ, 0, 1), (0, ±μ, 1) (eq. 6).
pub(super) fn pyramid_edges(mu: f64) -> [Vector3<f64>; PYRAMID_EDGES] {
    let k = 1.0 / (1.0 + mu * mu).sqrt();
    [
        Vector3::new(mu, 0.0, 1.0) * k,
        Vector3::new(-mu, 0.0, 1.0) * k,
        Vector3::new(0.0, mu, 1.0) * k,
        Vector3::new(0.0, -mu, 1.0) * k,
    ]
}
