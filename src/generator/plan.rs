//! Contact plan: limbs, support phases, contacts, force distribution ratios (eq. 12-13)
//! and CoM height waypoints, parsed from TOML and validated.
//!
//! # Plan file format
//!
//! A plan is a TOML document. Phases are listed in order as an array of tables
//! (`[[phase]]`); phase `j` starts when phase `j-1` ends, so phases are sequential and
//! *overlapping durations cannot happen* in this format. Every float may be written as a
//! TOML integer (`1` = `1.0`); `nan` and `inf` are valid TOML but rejected by validation.
//!
//! ```toml
//! initial_com_height = 0.8      # [m] CoM height at t = 0 (required, > 0)
//! step_height = 0.05            # [m] swing height, optional, default 0.05, >= 0
//! default_margin = 0.2          # [s] optional, default 0.2 (the paper's ±0.2 s, §IV-B):
//!                               #     min = duration - margin, max = duration + margin
//!                               #     for phases that do not give them
//!
//! [limbs.left_foot]             # optional per-limb defaults; every limb has built-in ones
//! vertices = [[0.12, 0.07], [-0.12, 0.07], [-0.12, -0.07], [0.12, -0.07]]
//!                               # contact polygon in the limb frame [m] (eq. 4: the c_i p_j).
//!                               # Built-in: feet a 0.24 x 0.14 sole rectangle (as above),
//!                               # hands the finger triangle
//!                               # [[0.05, 0], [-0.03, 0.04], [-0.03, -0.04]]
//!
//! [[phase]]
//! duration = 0.35               # [s] required: nominal duration, > 0
//! min = 0.15                    # [s] optional; shortest duration for the contact-timing
//! max = 0.55                    # [s] optional; longest one (§III-C). 0 < min <= duration <= max
//! com_height = 0.8              # [m] optional waypoint: CoM height reached at the END of
//!                               #     this phase (> 0)
//! [phase.contacts.left_foot]    # one table per limb in contact during the phase
//! position = [0.0, 0.1, 0.0]    # [m] required: contact frame origin p_i in world coordinates
//! normal = [0.0, 0.0, 1.0]      # optional, default +z; normalised; must be non-zero with a
//!                               # positive z (the method needs a vertical reaction force, §V)
//! ratio = 0.5                   # required: force distribution ratio α_i (eq. 12), all axes,
//!                               # or ratio = [ax, ay, az]; each in [0, 1]
//! vertices = [[0.1, 0.05], ...] # optional override of the limb's polygon
//! [phase.contacts.right_foot]
//! position = [0.0, -0.1, 0.0]
//! ratio = 0.5
//! ```
//!
//! Limb names are `left_foot`, `right_foot`, `left_hand`, `right_hand`. Unknown limbs,
//! unknown fields, wrong types and TOML syntax errors are reported as [`PlanError::Parse`]
//! with the 1-based line of the offending text.
//!
//! # Validation rules
//!
//! [`Plan::validate`] (also run by [`Plan::from_toml_str`]) rejects, with a
//! [`PlanError::Invalid`] naming the phase, the TOML line and the field path (e.g.
//! `phase[3].contacts.left_foot.ratio`):
//!
//! * a plan without phases;
//! * any NaN or infinite number;
//! * `initial_com_height <= 0`, `com_height <= 0`, `step_height < 0`, `default_margin < 0`;
//! * `duration <= 0`, `min <= 0` (also when derived as `duration - default_margin`), or
//!   not `min <= duration <= max`;
//! * a phase without any contact;
//! * a ratio component outside `[0, 1]`, or ratios of the limbs in contact that do not sum
//!   to 1 on every axis within [`RATIO_SUM_TOLERANCE`] (eq. 13);
//! * a contact polygon with fewer than 3 or more than [`MAX_VERTICES`] vertices, that is not
//!   strictly convex, is self-intersecting, or has an area not above [`MIN_POLYGON_AREA`].
//!   Either winding is accepted in TOML; polygons are stored counter-clockwise;
//! * a normal that is zero or does not point up (`z <= 0`);
//! * consecutive phases `j-1`, `j` whose contact sets are not nested
//!   (`contacts(j-1) ⊆ contacts(j)` or `contacts(j) ⊆ contacts(j-1)` is required: force can
//!   only be handed over through a common support);
//! * a limb that stays in contact over consecutive phases but changes position (a limb in
//!   contact cannot slide).
//!
//! The contact rotation `R_ci` (eq. 4) is built from the normal: its z column is the
//! normal and its x column is the world x axis projected onto the contact surface (world y
//! when the normal is nearly parallel to world x), see [`rotation_from_normal`].

use super::limb::{Limb, LIMB_COUNT};
use nalgebra::{Matrix3, Vector2, Vector3};
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use toml::Spanned;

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

/// One limb's contact during a phase.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Contact {
    /// Contact frame origin p_i in world coordinates \[m\].
    pub position: Vector3<f64>,
    /// Unit surface normal in world coordinates.
    pub normal: Vector3<f64>,
    /// R_ci: limb (contact) frame to world; its z column is `normal` (eq. 4).
    pub rotation: Matrix3<f64>,
    /// Contact-polygon vertices in the limb frame \[m\] (only the first `n_vertices` are used).
    pub vertices: [Vector2<f64>; MAX_VERTICES],
    /// Number of valid entries in `vertices` (3..=MAX_VERTICES).
    pub n_vertices: usize,
    /// Target force distribution ratio (α_x, α_y, α_z) of this limb in this phase (eq. 12).
    pub ratio: Vector3<f64>,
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
        let rotation = rotation_from_normal(&normal)?;
        let (vertices, n_vertices) = polygon_ccw(vertices)?;
        Some(Contact {
            position,
            normal: rotation.column(2).into_owned(),
            rotation,
            vertices,
            n_vertices,
            ratio,
        })
    }

    /// The valid contact-polygon vertices (limb frame, counter-clockwise), the `c_i p_j` of
    /// eq. 4.
    pub fn polygon(&self) -> &[Vector2<f64>] {
        &self.vertices[..self.n_vertices.min(MAX_VERTICES)]
    }

    /// Contact-polygon vertex `k` in world coordinates, `p_ij = p_i + R_ci c_i p_j` (eq. 4).
    /// Returns `None` when `k >= n_vertices`.
    pub fn world_vertex(&self, k: usize) -> Option<Vector3<f64>> {
        let v = self.polygon().get(k)?;
        Some(self.position + self.rotation * Vector3::new(v.x, v.y, 0.0))
    }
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

/// Why a plan was rejected. Every variant names the phase and field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// TOML syntax or schema error (unknown limb, unknown field, wrong type).
    #[error("plan TOML, line {line}: {message}")]
    Parse {
        /// 1-based line (0 if unknown).
        line: usize,
        /// Parser's message.
        message: String,
    },
    /// A semantic check failed.
    #[error("plan phase {phase} (line {line}), field `{field}`: {message}")]
    Invalid {
        /// 0-based phase index (usize::MAX for plan-level fields).
        phase: usize,
        /// 1-based TOML line where known, else 0.
        line: usize,
        /// Full field path, e.g. `phase[3].contacts.left_foot.ratio`, `initial_com_height`
        /// or `limbs.left_hand.vertices`.
        field: String,
        /// What is wrong.
        message: String,
    },
}

/// Phase index used in [`PlanError::Invalid`] for plan-level fields.
pub const PLAN_LEVEL: usize = usize::MAX;

impl Plan {
    /// Parse and validate a plan from TOML text (format: see the module documentation).
    ///
    /// Syntax and schema errors give [`PlanError::Parse`], semantic errors
    /// [`PlanError::Invalid`], both with the 1-based line of the offending text.
    pub fn from_toml_str(text: &str) -> Result<Plan, PlanError> {
        let raw: RawPlan = toml::from_str(text).map_err(|e| PlanError::Parse {
            line: e.span().map_or(0, |s| line_of(text, s.start)),
            message: e.message().to_string(),
        })?;
        let (plan, lines) = convert(text, raw)?;
        plan.validate_with(&|f| lines.line(f))?;
        Ok(plan)
    }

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

    /// Check every rule of the plan format (see the module documentation).
    ///
    /// For plans built in code, the reported line is the phase's `line` (0 for plan-level
    /// fields).
    pub fn validate(&self) -> Result<(), PlanError> {
        self.validate_with(&|f| match f.phase() {
            Some(j) => self.phases.get(j).map_or(0, |p| p.line),
            None => 0,
        })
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

    fn validate_with(&self, loc: &dyn Fn(Field) -> usize) -> Result<(), PlanError> {
        let fail = |f: Field, message: String| Err(f.error(loc(f), message));

        // Plan-level fields.
        let z0 = self.initial_com_height;
        if !z0.is_finite() || z0 <= 0.0 {
            return fail(
                Field::InitialComHeight,
                format!("CoM height must be finite and > 0 m, got {z0}"),
            );
        }
        let h = self.step_height;
        if !h.is_finite() || h < 0.0 {
            return fail(
                Field::StepHeight,
                format!("step height must be finite and >= 0 m, got {h}"),
            );
        }
        if self.phases.is_empty() {
            return fail(
                Field::Phases,
                "the plan has no phases; add at least one `[[phase]]` table".to_string(),
            );
        }

        for (j, phase) in self.phases.iter().enumerate() {
            validate_phase(j, phase, &fail)?;
            if j > 0 {
                validate_transition(j, &self.phases[j - 1], phase, &fail)?;
            }
        }
        Ok(())
    }
}

/// The bundled default plan text (`resources/default_plan.toml`).
pub const DEFAULT_PLAN_TOML: &str = include_str!("../../resources/default_plan.toml");

type Fail<'a> = dyn Fn(Field, String) -> Result<(), PlanError> + 'a;

fn validate_phase(j: usize, phase: &Phase, fail: &Fail<'_>) -> Result<(), PlanError> {
    let (d, lo, hi) = (phase.duration, phase.min_duration, phase.max_duration);
    if !d.is_finite() || d <= 0.0 {
        return fail(
            Field::Duration(j),
            format!("duration must be finite and > 0 s, got {d}"),
        );
    }
    if !lo.is_finite() || lo <= 0.0 {
        return fail(
            Field::Min(j),
            format!("minimum duration must be finite and > 0 s, got {lo}"),
        );
    }
    if !hi.is_finite() {
        return fail(
            Field::Max(j),
            format!("maximum duration must be finite, got {hi}"),
        );
    }
    if lo > d {
        return fail(
            Field::Min(j),
            format!("minimum duration {lo} s exceeds the duration {d} s (need min <= duration <= max)"),
        );
    }
    if hi < d {
        return fail(
            Field::Max(j),
            format!("maximum duration {hi} s is below the duration {d} s (need min <= duration <= max)"),
        );
    }
    if let Some(z) = phase.com_height {
        if !z.is_finite() || z <= 0.0 {
            return fail(
                Field::ComHeight(j),
                format!("CoM height waypoint must be finite and > 0 m, got {z}"),
            );
        }
    }
    if phase.contacts.iter().all(Option::is_none) {
        return fail(
            Field::Contacts(j),
            "phase has no contact; at least one limb must support the robot".to_string(),
        );
    }
    for limb in Limb::ALL {
        if let Some(c) = &phase.contacts[limb.index()] {
            validate_contact(j, limb, c, fail)?;
        }
    }
    // Eq. 13: per-axis sum of the ratios of the limbs in contact is 1.
    for (axis, name) in AXES.iter().enumerate() {
        let sum: f64 = phase.contacts.iter().flatten().map(|c| c.ratio[axis]).sum();
        if (sum - 1.0).abs() > RATIO_SUM_TOLERANCE {
            let last = Limb::ALL
                .iter()
                .rev()
                .copied()
                .find(|l| phase.contacts[l.index()].is_some())
                .unwrap_or(Limb::LeftFoot);
            let mut parts = String::new();
            for l in Limb::ALL {
                if let Some(c) = &phase.contacts[l.index()] {
                    if !parts.is_empty() {
                        parts.push_str(", ");
                    }
                    let _ = write!(parts, "{l} {}", c.ratio[axis]);
                }
            }
            return fail(
                Field::Contact(j, last, ContactField::Ratio),
                format!(
                    "force distribution ratios of the limbs in contact must sum to 1 on every \
                     axis (eq. 13), but α_{} sums to {sum} ({parts})",
                    name
                ),
            );
        }
    }
    Ok(())
}

const AXES: [char; 3] = ['x', 'y', 'z'];

fn validate_contact(j: usize, limb: Limb, c: &Contact, fail: &Fail<'_>) -> Result<(), PlanError> {
    let f = |cf| Field::Contact(j, limb, cf);
    if !all_finite(c.position.iter()) {
        return fail(
            f(ContactField::Position),
            format!("position must be finite, got {}", fmt_vec(c.position.as_slice())),
        );
    }
    let n = c.normal;
    if !all_finite(n.iter()) {
        return fail(
            f(ContactField::Normal),
            format!("normal must be finite, got {}", fmt_vec(n.as_slice())),
        );
    }
    if (n.norm() - 1.0).abs() > 1e-9 {
        return fail(
            f(ContactField::Normal),
            format!(
                "normal must be a unit vector, got {} (norm {})",
                fmt_vec(n.as_slice()),
                n.norm()
            ),
        );
    }
    if n.z <= 0.0 {
        return fail(
            f(ContactField::Normal),
            format!(
                "normal {} must point up (z > 0): the method needs a vertical reaction force \
                 (paper §V)",
                fmt_vec(n.as_slice())
            ),
        );
    }
    let r = c.rotation;
    let orthonormal = (r.transpose() * r - Matrix3::identity()).amax() <= 1e-9;
    if !all_finite(r.iter()) || !orthonormal || r.determinant() <= 0.0 {
        return fail(
            f(ContactField::Rotation),
            "rotation must be a proper rotation matrix (orthonormal, det = +1)".to_string(),
        );
    }
    if (r.column(2) - n).amax() > 1e-9 {
        return fail(
            f(ContactField::Rotation),
            "the z column of the rotation must equal the normal (eq. 4)".to_string(),
        );
    }
    if c.n_vertices > MAX_VERTICES {
        return fail(
            f(ContactField::Vertices),
            format!(
                "at most {MAX_VERTICES} polygon vertices are supported, got {}",
                c.n_vertices
            ),
        );
    }
    if let Err(msg) = check_polygon(c.polygon(), true) {
        return fail(f(ContactField::Vertices), msg);
    }
    for (axis, name) in AXES.iter().enumerate() {
        let a = c.ratio[axis];
        if !a.is_finite() {
            return fail(
                f(ContactField::Ratio),
                format!("force distribution ratio α_{} must be finite, got {a}", name),
            );
        }
        if !(0.0..=1.0).contains(&a) {
            return fail(
                f(ContactField::Ratio),
                format!(
                    "force distribution ratio α_{} = {a} is outside [0, 1] (eq. 12)",
                    name
                ),
            );
        }
    }
    Ok(())
}

fn validate_transition(j: usize, prev: &Phase, cur: &Phase, fail: &Fail<'_>) -> Result<(), PlanError> {
    let a: [bool; LIMB_COUNT] = std::array::from_fn(|i| prev.contacts[i].is_some());
    let b: [bool; LIMB_COUNT] = std::array::from_fn(|i| cur.contacts[i].is_some());
    if !is_subset(&a, &b) && !is_subset(&b, &a) {
        return fail(
            Field::Contacts(j),
            format!(
                "contacts change from {} in phase {} to {} in phase {j}: one set must contain \
                 the other, because force can only be handed over through a common support \
                 (insert a phase in contact with {} in between)",
                fmt_limbs(&a),
                j - 1,
                fmt_limbs(&b),
                fmt_limbs(&std::array::from_fn(|i| a[i] || b[i]))
            ),
        );
    }
    for limb in Limb::ALL {
        if let (Some(p), Some(c)) = (&prev.contacts[limb.index()], &cur.contacts[limb.index()]) {
            if (p.position - c.position).norm() > 1e-9 {
                return fail(
                    Field::Contact(j, limb, ContactField::Position),
                    format!(
                        "{limb} stays in contact from phase {} to phase {j} but moves from {} to \
                         {}; a limb in contact cannot slide (lift it off in a phase without it \
                         before placing it elsewhere)",
                        j - 1,
                        fmt_vec(p.position.as_slice()),
                        fmt_vec(c.position.as_slice())
                    ),
                );
            }
        }
    }
    Ok(())
}

/// True when every limb in contact in `a` is also in contact in `b` (`a ⊆ b`).
pub fn is_subset(a: &[bool; LIMB_COUNT], b: &[bool; LIMB_COUNT]) -> bool {
    a.iter().zip(b).all(|(&x, &y)| !x || y)
}

fn all_finite<'a>(mut it: impl Iterator<Item = &'a f64>) -> bool {
    it.all(|x| x.is_finite())
}

fn fmt_vec(v: &[f64]) -> String {
    let mut s = String::from("[");
    for (i, x) in v.iter().enumerate() {
        if i > 0 {
            s.push_str(", ");
        }
        let _ = write!(s, "{x}");
    }
    s.push(']');
    s
}

fn fmt_limbs(c: &[bool; LIMB_COUNT]) -> String {
    let names: Vec<&str> = Limb::ALL
        .iter()
        .filter(|l| c[l.index()])
        .map(|l| l.plan_name())
        .collect();
    format!("{{{}}}", names.join(", "))
}

/// Signed area of a polygon (positive when counter-clockwise) \[m²\].
fn signed_area(v: &[Vector2<f64>]) -> f64 {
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

/// Check that `v` is a strictly convex, simple polygon with area > [`MIN_POLYGON_AREA`].
fn check_polygon(v: &[Vector2<f64>], require_ccw: bool) -> Result<(), String> {
    let n = v.len();
    if n < 3 {
        return Err(format!("a contact polygon needs at least 3 vertices, got {n}"));
    }
    if n > MAX_VERTICES {
        return Err(format!(
            "at most {MAX_VERTICES} polygon vertices are supported, got {n}"
        ));
    }
    if let Some(i) = v.iter().position(|p| !p.x.is_finite() || !p.y.is_finite()) {
        return Err(format!("vertex {i} must be finite, got [{}, {}]", v[i].x, v[i].y));
    }
    let area = signed_area(v);
    if area.abs() <= MIN_POLYGON_AREA {
        return Err(format!(
            "polygon area {} m² must be > {MIN_POLYGON_AREA} m² (degenerate or collinear \
             vertices)",
            area.abs()
        ));
    }
    let sign = area.signum();
    let mut turning = 0.0;
    for i in 0..n {
        let e0 = v[(i + 1) % n] - v[i];
        let e1 = v[(i + 2) % n] - v[(i + 1) % n];
        let cross = e0.x * e1.y - e0.y * e1.x;
        if cross * sign <= 1e-12 {
            return Err(format!(
                "polygon is not strictly convex at vertex {} (reflex, collinear or repeated \
                 vertex, or vertices out of order)",
                (i + 1) % n
            ));
        }
        turning += cross.atan2(e0.dot(&e1));
    }
    if turning.abs() > 3.0 * std::f64::consts::PI {
        return Err("polygon is self-intersecting (its boundary winds around more than once)".to_string());
    }
    if require_ccw && area < 0.0 {
        return Err("polygon vertices are clockwise; plans store them counter-clockwise".to_string());
    }
    Ok(())
}

/// 1-based line of byte `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    1 + text.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count()
}

// ---------------------------------------------------------------------------------------
// Field identification for error messages.

#[derive(Clone, Copy, Debug)]
enum ContactField {
    Position,
    Normal,
    Rotation,
    Ratio,
    Vertices,
}

impl ContactField {
    fn name(self) -> &'static str {
        match self {
            ContactField::Position => "position",
            ContactField::Normal => "normal",
            ContactField::Rotation => "rotation",
            ContactField::Ratio => "ratio",
            ContactField::Vertices => "vertices",
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum Field {
    InitialComHeight,
    StepHeight,
    DefaultMargin,
    Phases,
    LimbVertices(Limb),
    Duration(usize),
    Min(usize),
    Max(usize),
    ComHeight(usize),
    Contacts(usize),
    Contact(usize, Limb, ContactField),
}

impl Field {
    fn phase(self) -> Option<usize> {
        match self {
            Field::InitialComHeight
            | Field::StepHeight
            | Field::DefaultMargin
            | Field::Phases
            | Field::LimbVertices(_) => None,
            Field::Duration(j)
            | Field::Min(j)
            | Field::Max(j)
            | Field::ComHeight(j)
            | Field::Contacts(j)
            | Field::Contact(j, _, _) => Some(j),
        }
    }

    fn path(self) -> String {
        match self {
            Field::InitialComHeight => "initial_com_height".to_string(),
            Field::StepHeight => "step_height".to_string(),
            Field::DefaultMargin => "default_margin".to_string(),
            Field::Phases => "phase".to_string(),
            Field::LimbVertices(l) => format!("limbs.{l}.vertices"),
            Field::Duration(j) => format!("phase[{j}].duration"),
            Field::Min(j) => format!("phase[{j}].min"),
            Field::Max(j) => format!("phase[{j}].max"),
            Field::ComHeight(j) => format!("phase[{j}].com_height"),
            Field::Contacts(j) => format!("phase[{j}].contacts"),
            Field::Contact(j, l, cf) => format!("phase[{j}].contacts.{l}.{}", cf.name()),
        }
    }

    fn error(self, line: usize, message: String) -> PlanError {
        PlanError::Invalid {
            phase: self.phase().unwrap_or(PLAN_LEVEL),
            line,
            field: self.path(),
            message,
        }
    }
}

/// TOML lines of every field, for error messages (0 = unknown).
#[derive(Default)]
struct Lines {
    initial_com_height: usize,
    step_height: usize,
    default_margin: usize,
    limb_vertices: [usize; LIMB_COUNT],
    phases: Vec<PhaseLines>,
}

#[derive(Default, Clone, Copy)]
struct PhaseLines {
    header: usize,
    duration: usize,
    min: usize,
    max: usize,
    com_height: usize,
    contacts: [ContactLines; LIMB_COUNT],
}

#[derive(Default, Clone, Copy)]
struct ContactLines {
    table: usize,
    position: usize,
    normal: usize,
    ratio: usize,
    vertices: usize,
}

impl Lines {
    fn line(&self, f: Field) -> usize {
        let phase = |j: usize| self.phases.get(j).copied().unwrap_or_default();
        match f {
            Field::InitialComHeight => self.initial_com_height,
            Field::StepHeight => self.step_height,
            Field::DefaultMargin => self.default_margin,
            Field::Phases => 0,
            Field::LimbVertices(l) => self.limb_vertices[l.index()],
            Field::Duration(j) => phase(j).duration,
            Field::Min(j) => phase(j).min,
            Field::Max(j) => phase(j).max,
            Field::ComHeight(j) => phase(j).com_height,
            Field::Contacts(j) => phase(j).header,
            Field::Contact(j, l, cf) => {
                let c = phase(j).contacts[l.index()];
                match cf {
                    ContactField::Rotation => c.table,
                    ContactField::Position => c.position,
                    ContactField::Normal => c.normal,
                    ContactField::Ratio => c.ratio,
                    ContactField::Vertices => c.vertices,
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Raw (serde) representation.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlan {
    initial_com_height: Spanned<f64>,
    step_height: Option<Spanned<f64>>,
    default_margin: Option<Spanned<f64>>,
    #[serde(default)]
    limbs: BTreeMap<LimbKey, Spanned<RawLimb>>,
    #[serde(default)]
    phase: Vec<Spanned<RawPhase>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLimb {
    vertices: Option<Spanned<Vec<[f64; 2]>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPhase {
    duration: Spanned<f64>,
    min: Option<Spanned<f64>>,
    max: Option<Spanned<f64>>,
    com_height: Option<Spanned<f64>>,
    #[serde(default)]
    contacts: BTreeMap<LimbKey, Spanned<RawContact>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawContact {
    position: Spanned<[f64; 3]>,
    normal: Option<Spanned<[f64; 3]>>,
    ratio: Spanned<RawRatio>,
    vertices: Option<Spanned<Vec<[f64; 2]>>>,
}

/// A limb name used as a TOML key.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct LimbKey(Limb);

impl<'de> Deserialize<'de> for LimbKey {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        Limb::ALL
            .iter()
            .find(|l| l.plan_name() == name)
            .map(|&l| LimbKey(l))
            .ok_or_else(|| {
                de::Error::custom(format!(
                    "unknown limb `{name}`, expected one of `left_foot`, `right_foot`, \
                     `left_hand`, `right_hand`"
                ))
            })
    }
}

/// `ratio = a` or `ratio = [ax, ay, az]`.
struct RawRatio(Vector3<f64>);

impl<'de> Deserialize<'de> for RawRatio {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawRatio;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a force distribution ratio: a number or an array [ax, ay, az]")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawRatio, E> {
                Ok(RawRatio(Vector3::repeat(v)))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawRatio, E> {
                Ok(RawRatio(Vector3::repeat(v as f64)))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawRatio, E> {
                Ok(RawRatio(Vector3::repeat(v as f64)))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<RawRatio, A::Error> {
                let mut out = Vector3::zeros();
                let mut n = 0usize;
                while let Some(x) = seq.next_element::<f64>()? {
                    if n < 3 {
                        out[n] = x;
                    }
                    n += 1;
                }
                if n != 3 {
                    return Err(de::Error::custom(format!(
                        "ratio array must have exactly 3 entries [ax, ay, az], got {n}"
                    )));
                }
                Ok(RawRatio(out))
            }
        }
        d.deserialize_any(V)
    }
}

fn to_polygon(v: &[[f64; 2]]) -> Vec<Vector2<f64>> {
    v.iter().map(|p| Vector2::new(p[0], p[1])).collect()
}

/// Turn the raw TOML into a `Plan` plus the line of every field. Checks only what is needed
/// to build the plan (normals, vertex counts, derived min); the rest is `validate_with`.
fn convert(text: &str, raw: RawPlan) -> Result<(Plan, Lines), PlanError> {
    let line = |s: std::ops::Range<usize>| line_of(text, s.start);
    let mut lines = Lines {
        initial_com_height: line(raw.initial_com_height.span()),
        ..Lines::default()
    };
    if let Some(s) = &raw.step_height {
        lines.step_height = line(s.span());
    }
    let margin = match &raw.default_margin {
        Some(m) => {
            lines.default_margin = line(m.span());
            let v = *m.get_ref();
            if !v.is_finite() || v < 0.0 {
                return Err(Field::DefaultMargin.error(
                    lines.default_margin,
                    format!("default margin must be finite and >= 0 s, got {v}"),
                ));
            }
            v
        }
        None => DEFAULT_MARGIN,
    };

    // Per-limb default polygons.
    let mut limb_polygons: [Vec<Vector2<f64>>; LIMB_COUNT] =
        std::array::from_fn(|i| to_polygon(default_vertices(Limb::ALL[i])));
    for (key, limb) in &raw.limbs {
        let l = key.0;
        if let Some(v) = &limb.get_ref().vertices {
            let ln = line(v.span());
            lines.limb_vertices[l.index()] = ln;
            let poly = to_polygon(v.get_ref());
            if let Err(msg) = check_polygon(&poly, false) {
                return Err(Field::LimbVertices(l).error(ln, msg));
            }
            limb_polygons[l.index()] = poly;
        }
    }

    let mut phases = Vec::with_capacity(raw.phase.len());
    for (j, sp) in raw.phase.iter().enumerate() {
        let rp = sp.get_ref();
        let mut pl = PhaseLines {
            header: line(sp.span()),
            duration: line(rp.duration.span()),
            ..PhaseLines::default()
        };
        let duration = *rp.duration.get_ref();
        let min_duration = match &rp.min {
            Some(m) => {
                pl.min = line(m.span());
                *m.get_ref()
            }
            None => {
                pl.min = pl.duration;
                let derived = duration - margin;
                if duration.is_finite() && duration > 0.0 && derived <= 0.0 {
                    return Err(Field::Min(j).error(
                        pl.min,
                        format!(
                            "no `min` given and the derived minimum duration - default_margin \
                             = {duration} - {margin} = {derived:.6} s is not > 0; give `min` \
                             explicitly or lower `default_margin`"
                        ),
                    ));
                }
                derived
            }
        };
        let max_duration = match &rp.max {
            Some(m) => {
                pl.max = line(m.span());
                *m.get_ref()
            }
            None => {
                pl.max = pl.duration;
                duration + margin
            }
        };
        let com_height = rp.com_height.as_ref().map(|z| {
            pl.com_height = line(z.span());
            *z.get_ref()
        });

        let mut contacts: [Option<Contact>; LIMB_COUNT] = Default::default();
        for (key, sc) in &rp.contacts {
            let l = key.0;
            let rc = sc.get_ref();
            let cl = &mut pl.contacts[l.index()];
            cl.table = line(sc.span());
            cl.position = line(rc.position.span());
            cl.ratio = line(rc.ratio.span());
            cl.normal = rc.normal.as_ref().map_or(cl.table, |n| line(n.span()));
            let field = |cf| Field::Contact(j, l, cf);

            let normal = rc.normal.as_ref().map_or(Vector3::z(), |n| {
                let n = n.get_ref();
                Vector3::new(n[0], n[1], n[2])
            });
            if !all_finite(normal.iter()) {
                return Err(field(ContactField::Normal).error(
                    cl.normal,
                    format!("normal must be finite, got {}", fmt_vec(normal.as_slice())),
                ));
            }
            if normal.norm() < 1e-12 {
                return Err(
                    field(ContactField::Normal).error(cl.normal, "normal must be non-zero".to_string())
                );
            }
            if normal.z <= 0.0 {
                return Err(field(ContactField::Normal).error(
                    cl.normal,
                    format!(
                        "normal {} must point up (z > 0): the method needs a vertical \
                         reaction force (paper §V)",
                        fmt_vec(normal.as_slice())
                    ),
                ));
            }

            let polygon = match &rc.vertices {
                Some(v) => {
                    cl.vertices = line(v.span());
                    to_polygon(v.get_ref())
                }
                None => {
                    cl.vertices = match lines.limb_vertices[l.index()] {
                        0 => cl.table,
                        n => n,
                    };
                    limb_polygons[l.index()].clone()
                }
            };
            if polygon.len() > MAX_VERTICES {
                return Err(field(ContactField::Vertices).error(
                    cl.vertices,
                    format!(
                        "at most {MAX_VERTICES} polygon vertices are supported, got {}",
                        polygon.len()
                    ),
                ));
            }
            let p = rc.position.get_ref();
            let contact = Contact::new(
                Vector3::new(p[0], p[1], p[2]),
                normal,
                &polygon,
                rc.ratio.get_ref().0,
            );
            match contact {
                Some(c) => contacts[l.index()] = Some(c),
                None => {
                    return Err(field(ContactField::Normal)
                        .error(cl.normal, "normal cannot be normalised".to_string()))
                }
            }
        }
        lines.phases.push(pl);
        phases.push(Phase {
            duration,
            min_duration,
            max_duration,
            contacts,
            com_height,
            line: pl.header,
        });
    }

    let plan = Plan {
        phases,
        initial_com_height: *raw.initial_com_height.get_ref(),
        step_height: raw
            .step_height
            .as_ref()
            .map_or(DEFAULT_STEP_HEIGHT, |s| *s.get_ref()),
    };
    Ok((plan, lines))
}
