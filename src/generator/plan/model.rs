//! The plan model: phases, contacts (eq. 4: position, rotation R_ci, polygon), force
//! distribution ratios (eq. 12) and CoM height waypoints.

use super::super::limb::{Limb, LIMB_COUNT};
use nalgebra::{Matrix3, Vector2, Vector3};

/// Most contact-polygon vertices a limb may have.
pub const MAX_VERTICES: usize = 8;

/// Tolerance on the per-axis sum of force distribution ratios (eq. 13).
pub const RATIO_SUM_TOLERANCE: f64 = 1e-9;

/// Smallest accepted contact-polygon area \[m²\] (strictly greater is required).
pub const MIN_POLYGON_AREA: f64 = 1e-6;

/// Swing height used when the plan does not give `step_height` \[m\].
pub const DEFAULT_STEP_HEIGHT: f64 = 0.05;

/// Timing margin used when the plan does not give `default_margin` \[s\] (paper §IV-B: ±0.2 s).
pub const DEFAULT_MARGIN: f64 = 0.2;

/// Built-in foot polygon (limb frame, counter-clockwise): a 0.24 m × 0.14 m sole.
pub const DEFAULT_FOOT_VERTICES: [[f64; 2]; 4] = [[0.12, 0.07], [-0.12, 0.07], [-0.12, -0.07], [0.12, -0.07]];

/// Built-in hand polygon (limb frame, counter-clockwise): the finger triangle (paper Fig. 11).
pub const DEFAULT_HAND_VERTICES: [[f64; 2]; 3] = [[0.05, 0.0], [-0.03, 0.04], [-0.03, -0.04]];

// ---- physical ranges of the plan fields (checked by `Plan::validate`) ------------------

/// Most phases a plan may have (plan loading, validation and the dynamics check are O(phases)).
pub const MAX_PHASES: usize = 10_000;
/// Longest phase (nominal and maximum duration) \[s\].
pub const MAX_PHASE_DURATION: f64 = 3600.0;
/// Largest |x| and |y| of a contact position \[m\].
pub const MAX_HORIZONTAL_POSITION: f64 = 1000.0;
/// Largest |z| of a contact position, and largest CoM height \[m\].
pub const MAX_VERTICAL_POSITION: f64 = 100.0;
/// Largest horizontal distance of a new contact from the nearest contact of the previous
/// phase (the support it steps from) \[m\].
pub const MAX_STEP_LENGTH: f64 = 1.5;
/// Largest height difference of a new contact to the nearest contact of the previous phase \[m\].
pub const MAX_STEP_RISE: f64 = 1.0;
/// Largest swing height `step_height` \[m\].
pub const MAX_SWING_HEIGHT: f64 = 0.5;
/// Largest `default_margin` \[s\].
pub const MAX_DEFAULT_MARGIN: f64 = 2.0;
/// Largest distance of a contact-polygon vertex from the contact origin \[m\].
pub const MAX_POLYGON_RADIUS: f64 = 1.0;
/// Largest |yaw| of a contact \[rad\] (yaw is not wrapped, so that a walk can turn many times
/// with a continuous base yaw; 10⁵ rad keeps yaw resolution below 2·10⁻¹¹ rad).
pub const MAX_CONTACT_YAW: f64 = 1.0e5;

/// One limb's contact during a phase.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Contact {
    /// Contact frame origin p_i in world coordinates \[m\].
    pub position: Vector3<f64>,
    /// Unit surface normal in world coordinates.
    pub normal: Vector3<f64>,
    /// R_ci: limb (contact) frame to world; its z column is `normal` (eq. 4), its x axis the
    /// surface direction of [`rotation_from_normal`] turned by `yaw` about the normal.
    pub rotation: Matrix3<f64>,
    /// Contact-polygon vertices in the limb frame \[m\] (only the first `n_vertices` are used).
    pub vertices: [Vector2<f64>; MAX_VERTICES],
    /// Number of valid entries in `vertices` (3..=MAX_VERTICES).
    pub n_vertices: usize,
    /// Target force distribution ratio (α_x, α_y, α_z) of this limb in this phase (eq. 12).
    pub ratio: Vector3<f64>,
    /// Rotation of the contact frame about its normal \[rad\] (the heading of a flat sole;
    /// 0: the x axis of [`rotation_from_normal`]). Not wrapped: |yaw| ≤ [`MAX_CONTACT_YAW`].
    pub yaw: f64,
}

impl Contact {
    /// Build a contact from its position, (not necessarily unit) normal, limb-frame polygon
    /// (either winding; stored counter-clockwise) and target ratio (eq. 12).
    ///
    /// The rotation `R_ci` of eq. 4 comes from [`rotation_from_normal`]. Returns `None` when
    /// the normal cannot be normalised (zero or non-finite) or there are more than
    /// [`MAX_VERTICES`] vertices. Everything else is checked by [`Plan::validate`].
    pub fn new(
        position: Vector3<f64>,
        normal: Vector3<f64>,
        vertices: &[Vector2<f64>],
        ratio: Vector3<f64>,
    ) -> Option<Contact> {
        Contact::with_yaw(position, normal, 0.0, vertices, ratio)
    }

    /// [`Contact::new`] turned by `yaw` \[rad\] about its normal: `R_ci` from
    /// [`rotation_from_normal_yaw`]. Also `None` for a non-finite yaw.
    pub fn with_yaw(
        position: Vector3<f64>,
        normal: Vector3<f64>,
        yaw: f64,
        vertices: &[Vector2<f64>],
        ratio: Vector3<f64>,
    ) -> Option<Contact> {
        let rotation = rotation_from_normal_yaw(&normal, yaw)?;
        let (vertices, n_vertices) = polygon_ccw(vertices)?;
        Some(Contact {
            position,
            normal: rotation.column(2).into_owned(),
            rotation,
            vertices,
            n_vertices,
            ratio,
            yaw,
        })
    }

    /// The valid contact-polygon vertices (limb frame, counter-clockwise), the `c_i p_j` of
    /// eq. 4.
    pub fn polygon(&self) -> &[Vector2<f64>] {
        &self.vertices[..self.n_vertices.min(MAX_VERTICES)]
    }

    /// Whether the horizontal projections of the two contact polygons (eq. 4, world vertices)
    /// share a point (a separating line with a gap of at least 1 nm proves they do not).
    pub fn overlaps(&self, other: &Contact) -> bool {
        let a = world_polygon_xy(self);
        let b = world_polygon_xy(other);
        let (a, b) = (&a.0[..a.1], &b.0[..b.1]);
        // Separating axis theorem for convex polygons: the edge normals of both.
        for poly in [a, b] {
            for k in 0..poly.len() {
                let e = poly[(k + 1) % poly.len()] - poly[k];
                let axis = Vector2::new(-e.y, e.x);
                let span = |p: &[Vector2<f64>]| {
                    p.iter()
                        .map(|v| v.dot(&axis))
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                            (lo.min(x), hi.max(x))
                        })
                };
                let (a0, a1) = span(a);
                let (b0, b1) = span(b);
                let tol = 1e-9 * axis.norm();
                if a1 + tol <= b0 || b1 + tol <= a0 {
                    return false;
                }
            }
        }
        true
    }

    /// Contact-polygon vertex `k` in world coordinates, `p_ij = p_i + R_ci c_i p_j` (eq. 4).
    /// Returns `None` when `k >= n_vertices`.
    pub fn world_vertex(&self, k: usize) -> Option<Vector3<f64>> {
        let v = self.polygon().get(k)?;
        Some(self.position + self.rotation * Vector3::new(v.x, v.y, 0.0))
    }
}

/// The world vertices of a contact polygon projected on the horizontal plane.
fn world_polygon_xy(c: &Contact) -> ([Vector2<f64>; MAX_VERTICES], usize) {
    let mut out = [Vector2::zeros(); MAX_VERTICES];
    let n = c.n_vertices.min(MAX_VERTICES);
    for (k, o) in out.iter_mut().enumerate().take(n) {
        let v = c.vertices[k];
        *o = (c.position + c.rotation * Vector3::new(v.x, v.y, 0.0)).xy();
    }
    (out, n)
}

/// Rotation `R_ci` (limb frame to world, eq. 4) of a contact with surface normal `normal`:
/// the z column is the normalised normal, the x column is the world x axis projected onto
/// the surface (world y when the normal is nearly parallel to world x), y = z × x.
///
/// Returns `None` when the normal is zero or not finite.
pub fn rotation_from_normal(normal: &Vector3<f64>) -> Option<Matrix3<f64>> {
    let norm = normal.norm();
    if !norm.is_finite() || norm < 1e-12 {
        return None;
    }
    let z = normal / norm;
    let project = |axis: Vector3<f64>| axis - z * z.dot(&axis);
    let mut x = project(Vector3::x());
    if x.norm() < 1e-6 {
        x = project(Vector3::y());
    }
    let x = x.normalize();
    let y = z.cross(&x);
    Some(Matrix3::from_columns(&[x, y, z]))
}

/// Rotation `R_ci` (eq. 4) of a contact with surface normal `normal` turned by `yaw` \[rad\]
/// about it: `rotation_from_normal(normal) · R_z(yaw)`, so the z column stays the normal and
/// the x axis turns by `yaw` in the surface. `yaw = 0` gives [`rotation_from_normal`] exactly.
///
/// Returns `None` when the normal is zero or not finite, or the yaw is not finite.
pub fn rotation_from_normal_yaw(normal: &Vector3<f64>, yaw: f64) -> Option<Matrix3<f64>> {
    let r = rotation_from_normal(normal)?;
    if yaw == 0.0 {
        return Some(r);
    }
    if !yaw.is_finite() {
        return None;
    }
    let (s, c) = yaw.sin_cos();
    let x = r.column(0) * c + r.column(1) * s;
    let y = r.column(1) * c - r.column(0) * s;
    Some(Matrix3::from_columns(&[x, y, r.column(2).into_owned()]))
}

/// The built-in contact polygon of `limb` (limb frame, counter-clockwise, \[m\]).
pub fn default_vertices(limb: Limb) -> &'static [[f64; 2]] {
    match limb {
        Limb::LeftFoot | Limb::RightFoot => &DEFAULT_FOOT_VERTICES,
        Limb::LeftHand | Limb::RightHand => &DEFAULT_HAND_VERTICES,
    }
}

/// One support phase of the plan.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Phase {
    /// Nominal duration \[s\].
    pub duration: f64,
    /// Shortest duration the timing adjustment may shorten it to \[s\].
    pub min_duration: f64,
    /// Longest duration the timing adjustment may extend it to \[s\].
    pub max_duration: f64,
    /// Contacts of the limbs in support during this phase (index = `Limb::index`).
    pub contacts: [Option<Contact>; LIMB_COUNT],
    /// CoM height waypoint reached at the end of this phase \[m\], if any.
    pub com_height: Option<f64>,
    /// Line of the phase's `[[phase]]` header in the TOML source (0 if built in code).
    pub line: usize,
}

/// A validated contact plan.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Plan {
    /// Support phases in order.
    pub phases: Vec<Phase>,
    /// CoM height at the start of the plan \[m\].
    pub initial_com_height: f64,
    /// Swing-limb step height above the straight lift-off/landing line \[m\].
    pub step_height: f64,
}

impl Plan {
    /// The bundled default plan: the paper's §IV-B walk on flat ground (biped walking with a
    /// 0.2 m waist drop, transition to a quadruped trot with a lowered CoM, back to biped),
    /// read from `resources/default_plan.toml`.
    ///
    /// # Panics
    ///
    /// Never in practice: the bundled text is a compile-time constant and the test
    /// `default_plan_parses_and_validates` in `tests/plan.rs` proves it parses and validates.
    pub fn default_plan() -> Plan {
        match Plan::from_toml_str(DEFAULT_PLAN_TOML) {
            Ok(plan) => plan,
            Err(e) => panic!("bundled resources/default_plan.toml is invalid: {e}"),
        }
    }

    /// Limbs in contact during phase `j` (all `false` when `j` is out of range).
    pub fn in_contact(&self, j: usize) -> [bool; LIMB_COUNT] {
        let mut c = [false; LIMB_COUNT];
        if let Some(phase) = self.phases.get(j) {
            for l in Limb::ALL {
                c[l.index()] = phase.contacts[l.index()].is_some();
            }
        }
        c
    }

    /// Total nominal duration of the plan \[s\].
    pub fn nominal_duration(&self) -> f64 {
        self.phases.iter().map(|p| p.duration).sum()
    }
}

/// The bundled default plan text (`resources/default_plan.toml`).
pub const DEFAULT_PLAN_TOML: &str = include_str!("../../../resources/default_plan.toml");

/// True when every limb in contact in `a` is also in contact in `b` (`a ⊆ b`).
pub fn is_subset(a: &[bool; LIMB_COUNT], b: &[bool; LIMB_COUNT]) -> bool {
    a.iter().zip(b).all(|(&x, &y)| !x || y)
}

/// Signed area of a polygon (positive when counter-clockwise) \[m²\].
pub(super) fn signed_area(v: &[Vector2<f64>]) -> f64 {
    let n = v.len();
    let mut a = 0.0;
    for i in 0..n {
        let (p, q) = (v[i], v[(i + 1) % n]);
        a += p.x * q.y - q.x * p.y;
    }
    0.5 * a
}

/// Copy a polygon into the fixed array, reversed when clockwise.
fn polygon_ccw(v: &[Vector2<f64>]) -> Option<([Vector2<f64>; MAX_VERTICES], usize)> {
    if v.len() > MAX_VERTICES {
        return None;
    }
    let mut out = [Vector2::zeros(); MAX_VERTICES];
    let reverse = signed_area(v) < 0.0;
    for (i, p) in v.iter().enumerate() {
        out[if reverse { v.len() - 1 - i } else { i }] = *p;
    }
    Some((out, v.len()))
}
