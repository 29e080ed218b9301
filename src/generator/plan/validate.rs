//! The validation rules of the plan format (module doc of [`super`]), each error naming the
//! phase, the TOML line and the field path.

use super::super::limb::{Limb, LIMB_COUNT};
use super::model::{
    is_subset, rotation_from_normal_yaw, signed_area, Contact, Phase, Plan, MAX_CONTACT_YAW,
    MAX_HORIZONTAL_POSITION, MAX_PHASES, MAX_PHASE_DURATION, MAX_POLYGON_RADIUS, MAX_STEP_LENGTH,
    MAX_STEP_RISE, MAX_SWING_HEIGHT, MAX_VERTICAL_POSITION, MAX_VERTICES, MIN_POLYGON_AREA,
    RATIO_SUM_TOLERANCE,
};
use nalgebra::{Matrix3, Vector2};
use std::fmt::Write as _;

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
    #[error("{}", invalid_text(*phase, *line, field, message))]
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

/// `plan phase 3 (line 41), field `…`: …`; a plan-level field names no phase, an unknown
/// line (0) is left out.
fn invalid_text(phase: usize, line: usize, field: &str, message: &str) -> String {
    let mut s = String::from("plan");
    if phase != PLAN_LEVEL {
        let _ = write!(s, " phase {phase}");
    }
    if line > 0 {
        let _ = write!(s, " (line {line})");
    }
    let _ = write!(s, ", field `{field}`: {message}");
    s
}

impl Plan {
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

    pub(super) fn validate_with(&self, loc: &dyn Fn(Field) -> usize) -> Result<(), PlanError> {
        let fail = |f: Field, message: String| Err(f.error(loc(f), message));

        // Plan-level fields.
        let z0 = self.initial_com_height;
        if !z0.is_finite() || z0 <= 0.0 || z0 > MAX_VERTICAL_POSITION {
            return fail(
                Field::InitialComHeight,
                format!("CoM height must be finite, > 0 and <= {MAX_VERTICAL_POSITION} m, got {z0:?}"),
            );
        }
        let h = self.step_height;
        if !h.is_finite() || !(0.0..=MAX_SWING_HEIGHT).contains(&h) {
            return fail(
                Field::StepHeight,
                format!("step height must be finite, >= 0 and <= {MAX_SWING_HEIGHT} m, got {h:?}"),
            );
        }
        if self.phases.is_empty() {
            return fail(
                Field::Phases,
                "the plan has no phases; add at least one `[[phase]]` table".to_string(),
            );
        }
        if self.phases.len() > MAX_PHASES {
            return fail(
                Field::Phases,
                format!(
                    "the plan has {} phases; at most {MAX_PHASES} are accepted",
                    self.phases.len()
                ),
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

impl Plan {
    /// Every contact from phase `from` on carries a vertical reaction within friction: the
    /// angle between its normal and the vertical is at most the friction cone's angle
    /// atan(μ). The method (force distribution ratio of the vertical force, eq. 10-12) needs
    /// such surfaces (paper §V); a steeper one is an error naming the contact and the angles.
    pub fn check_slopes(&self, friction: f64, from: usize) -> Result<(), PlanError> {
        let limit = friction.atan();
        for (j, phase) in self.phases.iter().enumerate().skip(from) {
            for limb in Limb::ALL {
                let Some(c) = &phase.contacts[limb.index()] else {
                    continue;
                };
                let slope = c.normal.z.clamp(-1.0, 1.0).acos();
                if slope > limit + 1e-12 {
                    return Err(Field::Contact(j, limb, ContactField::Normal).error(
                        phase.line,
                        format!(
                            "the surface under {limb} slopes {:.1}° (normal {}), more than the friction \
                             cone angle atan(μ = {friction}) = {:.1}°: the method needs surfaces that \
                             carry a vertical reaction (paper §V)",
                            slope.to_degrees(),
                            fmt_vec(c.normal.as_slice()),
                            limit.to_degrees()
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

type Fail<'a> = dyn Fn(Field, String) -> Result<(), PlanError> + 'a;

fn validate_phase(j: usize, phase: &Phase, fail: &Fail<'_>) -> Result<(), PlanError> {
    let (d, lo, hi) = (phase.duration, phase.min_duration, phase.max_duration);
    if !d.is_finite() || d <= 0.0 || d > MAX_PHASE_DURATION {
        return fail(
            Field::Duration(j),
            format!("duration must be finite, > 0 and <= {MAX_PHASE_DURATION} s, got {d:?}"),
        );
    }
    if !lo.is_finite() || lo <= 0.0 {
        return fail(
            Field::Min(j),
            format!("minimum duration must be finite and > 0 s, got {lo:?}"),
        );
    }
    if !hi.is_finite() || hi > MAX_PHASE_DURATION {
        return fail(
            Field::Max(j),
            format!("maximum duration must be finite and at most {MAX_PHASE_DURATION} s, got {hi:?}"),
        );
    }
    if lo > d {
        return fail(
            Field::Min(j),
            format!("minimum duration {lo:?} s exceeds the duration {d:?} s (need min <= duration <= max)"),
        );
    }
    if hi < d {
        return fail(
            Field::Max(j),
            format!("maximum duration {hi:?} s is below the duration {d:?} s (need min <= duration <= max)"),
        );
    }
    if let Some(z) = phase.com_height {
        if !z.is_finite() || z <= 0.0 || z > MAX_VERTICAL_POSITION {
            return fail(
                Field::ComHeight(j),
                format!(
                    "CoM height waypoint must be finite, > 0 and <= {MAX_VERTICAL_POSITION} m, got {z:?}"
                ),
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
    // Two feet standing at once may not overlap (their soles, turned by their yaw).
    if let (Some(l), Some(r)) = (
        &phase.contacts[Limb::LeftFoot.index()],
        &phase.contacts[Limb::RightFoot.index()],
    ) {
        if l.overlaps(r) {
            return fail(
                Field::Contacts(j),
                format!(
                    "left_foot at {} (yaw {} rad) and right_foot at {} (yaw {} rad) overlap in phase {j}: \
                     the soles of two feet in contact at once must be disjoint",
                    fmt_vec(l.position.as_slice()),
                    l.yaw,
                    fmt_vec(r.position.as_slice()),
                    r.yaw
                ),
            );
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
                    let _ = write!(parts, "{l} {:?}", c.ratio[axis]);
                }
            }
            return fail(
                Field::Contact(j, last, ContactField::Ratio),
                format!(
                    "force distribution ratios of the limbs in contact must sum to 1 on every \
                     axis (eq. 13), but α_{} sums to {sum:?} ({parts})",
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
    let p = c.position;
    if p.x.abs() > MAX_HORIZONTAL_POSITION
        || p.y.abs() > MAX_HORIZONTAL_POSITION
        || p.z.abs() > MAX_VERTICAL_POSITION
    {
        return fail(
            f(ContactField::Position),
            format!(
                "position {} is outside the world box |x|, |y| <= {MAX_HORIZONTAL_POSITION} m, \
                 |z| <= {MAX_VERTICAL_POSITION} m",
                fmt_vec(p.as_slice())
            ),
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
                "normal must be a unit vector, got {} (norm {:?})",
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
    let yaw = c.yaw;
    if !yaw.is_finite() || yaw.abs() > MAX_CONTACT_YAW {
        return fail(
            f(ContactField::Yaw),
            format!("yaw must be finite with |yaw| <= {MAX_CONTACT_YAW} rad, got {yaw:?}"),
        );
    }
    if rotation_from_normal_yaw(&n, yaw).is_none_or(|want| (r - want).amax() > 1e-9) {
        return fail(
            f(ContactField::Rotation),
            format!(
                "the rotation must be the normal's frame turned by yaw = {yaw} rad about the normal \
                 (rotation_from_normal_yaw, eq. 4)"
            ),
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
                format!("force distribution ratio α_{} must be finite, got {a:?}", name),
            );
        }
        if !(0.0..=1.0).contains(&a) {
            return fail(
                f(ContactField::Ratio),
                format!(
                    "force distribution ratio α_{} = {a:?} is outside [0, 1] (eq. 12)",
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
        // A new contact steps from the previous phase's support: within reach of it.
        if let (None, Some(c)) = (&prev.contacts[limb.index()], &cur.contacts[limb.index()]) {
            let nearest = Limb::ALL
                .iter()
                .filter_map(|&l| prev.contacts[l.index()].as_ref().map(|p| (l, p)))
                .min_by(|a, b| {
                    let da = (a.1.position - c.position).xy().norm();
                    let db = (b.1.position - c.position).xy().norm();
                    da.total_cmp(&db)
                });
            if let Some((from, p)) = nearest {
                let d = (p.position - c.position).xy().norm();
                let rise = (p.position.z - c.position.z).abs();
                if d > MAX_STEP_LENGTH || rise > MAX_STEP_RISE {
                    return fail(
                        Field::Contact(j, limb, ContactField::Position),
                        format!(
                            "{limb} lands at {} in phase {j}, {d:.3} m horizontally and {rise:.3} m \
                             vertically from the nearest support of phase {} ({from} at {}); a step \
                             may be at most {MAX_STEP_LENGTH} m long and {MAX_STEP_RISE} m high",
                            fmt_vec(c.position.as_slice()),
                            j - 1,
                            fmt_vec(p.position.as_slice())
                        ),
                    );
                }
            }
        }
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

pub(super) fn all_finite<'a>(mut it: impl Iterator<Item = &'a f64>) -> bool {
    it.all(|x| x.is_finite())
}

pub(super) fn fmt_vec(v: &[f64]) -> String {
    let mut s = String::from("[");
    for (i, x) in v.iter().enumerate() {
        if i > 0 {
            s.push_str(", ");
        }
        let _ = write!(s, "{x:?}");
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

/// Check that `v` is a strictly convex, simple polygon with area > [`MIN_POLYGON_AREA`].
pub(super) fn check_polygon(v: &[Vector2<f64>], require_ccw: bool) -> Result<(), String> {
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
        return Err(format!(
            "vertex {i} must be finite, got [{:?}, {:?}]",
            v[i].x, v[i].y
        ));
    }
    let area = signed_area(v);
    if area.abs() <= MIN_POLYGON_AREA {
        return Err(format!(
            "polygon area {:?} m² must be > {MIN_POLYGON_AREA} m² (degenerate or collinear \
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
    if let Some(i) = v.iter().position(|p| p.norm() > MAX_POLYGON_RADIUS) {
        return Err(format!(
            "vertex {i} [{:?}, {:?}] is {:?} m from the contact origin; at most {MAX_POLYGON_RADIUS} m",
            v[i].x,
            v[i].y,
            v[i].norm()
        ));
    }
    Ok(())
}

/// 1-based line of byte `offset` in `text`.
#[derive(Clone, Copy, Debug)]
pub(super) enum ContactField {
    Position,
    Normal,
    Rotation,
    Ratio,
    Vertices,
    Yaw,
}

impl ContactField {
    fn name(self) -> &'static str {
        match self {
            ContactField::Position => "position",
            ContactField::Normal => "normal",
            ContactField::Rotation => "rotation",
            ContactField::Ratio => "ratio",
            ContactField::Vertices => "vertices",
            ContactField::Yaw => "yaw",
        }
    }
}

#[derive(Clone, Copy, Debug)]
pub(super) enum Field {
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
    pub(super) fn phase(self) -> Option<usize> {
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

    pub(super) fn error(self, line: usize, message: String) -> PlanError {
        PlanError::Invalid {
            phase: self.phase().unwrap_or(PLAN_LEVEL),
            line,
            field: self.path(),
            message,
        }
    }
}
