//! Reading a plan from TOML: the raw schema (unknown fields and limbs are errors), the
//! conversion to a [`Plan`] and the 1-based line of every field for error messages.

use super::super::limb::{Limb, LIMB_COUNT};
use super::model::{
    default_vertices, Contact, Phase, Plan, DEFAULT_MARGIN, DEFAULT_STEP_HEIGHT, MAX_CONTACT_YAW,
    MAX_DEFAULT_MARGIN, MAX_PHASE_DURATION, MAX_VERTICES,
};
use super::validate::{all_finite, check_polygon, fmt_vec, ContactField, Field, PlanError};
use nalgebra::{Vector2, Vector3};
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::Deserialize;
use std::collections::BTreeMap;
use toml::Spanned;

impl Plan {
    /// Parse and validate a plan from TOML text (format: see the module documentation).
    ///
    /// Syntax and schema errors give [`PlanError::Parse`], semantic errors
    /// [`PlanError::Invalid`], both with the 1-based line of the offending text.
    ///
    /// ```
    /// use multicontact_com::{Plan, PlanError};
    ///
    /// let bad = "initial_com_height = 0.8\n\
    ///            [[phase]]\n\
    ///            duration = 1.0\n\
    ///            [phase.contacts.left_foot]\n\
    ///            position = [0.0, 0.1, 0.0]\n\
    ///            ratio = 0.7\n";
    /// match Plan::from_toml_str(bad) {
    ///     Err(PlanError::Invalid { field, line, .. }) => {
    ///         // A single contact must carry the whole weight (eq. 13: ratios sum to 1).
    ///         assert_eq!(field, "phase[0].contacts.left_foot.ratio");
    ///         assert!(line > 0);
    ///     }
    ///     other => panic!("expected a validation error, got {other:?}"),
    /// }
    /// ```
    pub fn from_toml_str(text: &str) -> Result<Plan, PlanError> {
        let index = LineIndex::of(text);
        let raw: RawPlan = toml::from_str(text).map_err(|e| PlanError::Parse {
            line: e.span().map_or(0, |s| index.line(s.start)),
            message: crate::generator::echo_quoted(e.message()).into_owned(),
        })?;
        let (plan, lines) = convert(&index, raw)?;
        plan.validate_with(&|f| lines.line(f))?;
        Ok(plan)
    }
}

/// The 1-based line of a byte offset, by binary search over the line starts (a plan of N
/// phases has O(N) fields: looking each up by counting newlines would be O(N²)).
struct LineIndex {
    /// Byte offset of every '\n'.
    newlines: Vec<usize>,
}

impl LineIndex {
    fn of(text: &str) -> Self {
        LineIndex {
            newlines: text
                .bytes()
                .enumerate()
                .filter_map(|(i, b)| (b == b'\n').then_some(i))
                .collect(),
        }
    }

    fn line(&self, offset: usize) -> usize {
        1 + self.newlines.partition_point(|&n| n < offset)
    }
}

// ---------------------------------------------------------------------------------------
// Field identification for error messages.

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
    yaw: usize,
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
                    ContactField::Yaw => c.yaw,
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
    yaw: Option<Spanned<f64>>,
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
fn convert(index: &LineIndex, raw: RawPlan) -> Result<(Plan, Lines), PlanError> {
    let line = |s: std::ops::Range<usize>| index.line(s.start);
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
            if !v.is_finite() || !(0.0..=MAX_DEFAULT_MARGIN).contains(&v) {
                return Err(Field::DefaultMargin.error(
                    lines.default_margin,
                    format!("default margin must be finite, >= 0 and <= {MAX_DEFAULT_MARGIN} s, got {v:?}"),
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
                             = {duration:?} - {margin:?} = {derived:.6} s is not > 0; give `min` \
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
                (duration + margin).min(MAX_PHASE_DURATION.max(duration))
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
            cl.yaw = rc.yaw.as_ref().map_or(cl.table, |y| line(y.span()));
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
            let yaw = rc.yaw.as_ref().map_or(0.0, |y| *y.get_ref());
            if !yaw.is_finite() || yaw.abs() > MAX_CONTACT_YAW {
                return Err(field(ContactField::Yaw).error(
                    cl.yaw,
                    format!("yaw must be finite with |yaw| <= {MAX_CONTACT_YAW} rad, got {yaw:?}"),
                ));
            }
            let p = rc.position.get_ref();
            let contact = Contact::with_yaw(
                Vector3::new(p[0], p[1], p[2]),
                normal,
                yaw,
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
