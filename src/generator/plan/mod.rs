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

mod from_toml;
mod model;
mod validate;

pub use model::{
    default_vertices, is_subset, rotation_from_normal, rotation_from_normal_yaw, Contact, Phase, Plan,
    DEFAULT_FOOT_VERTICES, DEFAULT_HAND_VERTICES, DEFAULT_MARGIN, DEFAULT_PLAN_TOML, DEFAULT_STEP_HEIGHT,
    MAX_CONTACT_YAW, MAX_DEFAULT_MARGIN, MAX_HORIZONTAL_POSITION, MAX_PHASES, MAX_PHASE_DURATION,
    MAX_POLYGON_RADIUS, MAX_STEP_LENGTH, MAX_STEP_RISE, MAX_SWING_HEIGHT, MAX_VERTICAL_POSITION,
    MAX_VERTICES, MIN_POLYGON_AREA, RATIO_SUM_TOLERANCE,
};
pub use validate::{PlanError, PLAN_LEVEL};
