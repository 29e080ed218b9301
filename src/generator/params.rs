//! Generator settings: every parameter with unit and default, `validate()` for
//! initialization and `validate_change()` for what may change during a run.

/// Why a parameter set was rejected; each variant names the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// A parameter is NaN, infinite or outside its range.
    #[error("parameter `{field}` = {value:?}: {message}")]
    OutOfRange {
        /// Field name as in [`Params`].
        field: &'static str,
        /// Offending value.
        value: f64,
        /// Allowed range or rule.
        message: &'static str,
    },
    /// A preview time T_p that is not a whole number F of control periods ΔT in
    /// 2..=100000 ([`Params::preview_steps_for`]).
    #[error(
        "preview time {value:?} s for parameter `{field}` ({periods:?} control periods of `dt` = {dt:?} s): {message}"
    )]
    PreviewTime {
        /// Field name (`preview_steps`).
        field: &'static str,
        /// Offending preview time \[s\].
        value: f64,
        /// Control period ΔT \[s\].
        dt: f64,
        /// `value / dt`.
        periods: f64,
        /// The rule.
        message: &'static str,
    },
    /// A fixed parameter was changed during a run.
    #[error("parameter `{field}` is fixed after initialization (was {old:?}, got {new:?})")]
    Fixed {
        /// Field name.
        field: &'static str,
        /// Value in force.
        old: f64,
        /// Rejected value.
        new: f64,
    },
}

/// Generator settings. Defaults follow the paper (HRP-2KAI-like robot, §III-D, §IV).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Params {
    /// Total robot mass m \[kg\], in [1, 1000]. Default 65. Fixed.
    pub mass: f64,
    /// Gravity g [m/s²]. Default 9.8 (the paper's value). Fixed.
    pub gravity: f64,
    /// Control period ΔT \[s\]. Default 0.005. Fixed.
    pub dt: f64,
    /// Preview steps F (window P = −F … F, preview time T_p = F·ΔT). Default 320 (1.6 s). Fixed.
    pub preview_steps: usize,
    /// Closed-loop eigenvalues of the short-term tracking (eq. 26), each in [0, 1), the two
    /// larger ones in [exp(−ΔT / 0.05 s), exp(−ΔT / 2 s)] (a tracking time constant of 50 ms to
    /// 2 s).
    /// Default (0.015, 0.985, 0.985). Tunable.
    pub short_term_poles: [f64; 3],
    /// The moment term σ = (σ_x, σ_y) of eq. 14-16 \[N·m\], constant: σ = −L̇ + the moments of
    /// the internal forces and the contact moments (eq. 15). It shifts the representative
    /// point u (eq. 17) by (−σ_y, σ_x)/(m(g + z̈)); the limb wrenches are those of eq. 3 with
    /// L̇ = 0, so σ is not distributed to them. Default 0. Tunable.
    pub sigma: [f64; 2],
    /// Smallest virtual pendulum height z_G − Σ α p_z accepted \[m\]. Default 0.05. Fixed.
    pub min_pendulum_height: f64,
    /// Normal force above which a limb counts as in contact \[N\]. Default 5 % of m·g shared by
    /// four limbs: 0.05·65·9.8/4 ≈ 7.96 N. Tunable.
    pub contact_threshold: f64,
    /// Consecutive cycles above the threshold before a contact is accepted. Default 2. Tunable.
    pub contact_debounce: u32,
    /// Largest shortening or extension of any phase by the timing adjustment \[s\], on top of
    /// the phase's own min/max. Default 0.2 (§IV-B). Tunable.
    pub timing_margin: f64,
    /// Speed of the swing limb along the surface normal during the acceptable landing time
    /// [m/s]. Default 0.2 (§IV-B). Tunable.
    pub landing_speed: f64,
    /// Friction coefficient μ of the friction pyramids (eq. 6-7). Default 0.7. Tunable.
    pub friction: f64,
    /// The footstep generator of the velocity commands and the idle-limb poses
    /// ([`FootstepParams`]). Tunable.
    pub footsteps: FootstepParams,
}

/// Gait of the footsteps generated from velocity commands.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Gait {
    /// Biped walking: single support (one foot swings) and double support (code 0).
    #[default]
    Biped,
    /// Quadruped trot: two-limb support on a diagonal pair (foot and the opposite hand) while
    /// the other pair swings, then four-limb support (code 1), with the plan's hand contacts.
    Trot,
}

impl Gait {
    /// The gait of an FMU code (0 biped, 1 trot); the error names `footsteps.gait`.
    pub fn from_code(code: i64) -> Result<Gait, ParamError> {
        match code {
            0 => Ok(Gait::Biped),
            1 => Ok(Gait::Trot),
            other => Err(ParamError::OutOfRange {
                field: "footsteps.gait",
                value: other as f64,
                message: "must be 0 (biped) or 1 (quadruped trot)",
            }),
        }
    }

    /// The FMU code of this gait.
    pub fn code(self) -> i32 {
        match self {
            Gait::Biped => 0,
            Gait::Trot => 1,
        }
    }
}

/// Settings of the footstep generator (velocity commands, README "Velocity commands") and
/// of the limbs without a pending landing. All tunable; ranges are checked by
/// [`Params::validate`].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FootstepParams {
    /// Gait of the generated steps. Default biped.
    pub gait: Gait,
    /// Nominal single-support duration of a biped step \[s\], in [0.2, 3]. Default 0.9 (§IV-B).
    pub single_support: f64,
    /// Nominal double-support duration of a biped step \[s\], in [0.05, 3]. Default 0.35 (§IV-B).
    pub double_support: f64,
    /// Nominal two-limb support duration of a trot step \[s\], in [0.2, 3]. Default 0.9 (§IV-B).
    pub trot_two_limb: f64,
    /// Nominal four-limb support duration of a trot step \[s\], in [0.05, 3]. Default 0.25 (§IV-B).
    pub trot_four_limb: f64,
    /// Nominal step width: lateral distance of the two feet's centres \[m\], in [0.05, 1].
    /// Default 0.2 (the bundled plan's ±0.1 m).
    pub step_width: f64,
    /// Largest forward displacement of the base per step \[m\], in [0, 1]. Default 0.3.
    pub max_forward: f64,
    /// Largest backward displacement of the base per step \[m\], in [0, 1]. Default 0.2.
    pub max_backward: f64,
    /// Largest sideways displacement of the base per step \[m\], in [0, 0.5]. Default 0.15.
    pub max_sideways: f64,
    /// Largest turn of the base per step \[rad\], in [0, 1.5]. Default 0.4.
    pub max_turn: f64,
    /// Smallest lateral distance of a landing foot's centre from the standing foot's, in the
    /// standing foot's frame \[m\], in [0, 1] (above `step_width` it widens every stance).
    /// Default 0.16 (a 2 cm gap between the built-in 0.14 m wide soles). The soles are also
    /// kept disjoint.
    pub min_separation: f64,
    /// Limbs without a pending landing follow their [`Self::idle_pose`] relative to the base
    /// in plan mode too (in command modes they always do). Default false: plan mode parks
    /// them 0.1 m above their last (or next) contact, as before this option existed.
    pub idle_follow_base: bool,
    /// Per limb (index = `Limb::index`): its pose relative to the base when idle, in the base
    /// frame (origin at the CoM, x forward along the base yaw, z up) \[m\], each component in
    /// [−2, 2]. Default: feet (0, ±0.1, −0.7), hands beside the hips (0, ±0.25, −0.2).
    pub idle_pose: [[f64; 3]; 4],
}

impl Default for FootstepParams {
    fn default() -> Self {
        FootstepParams {
            gait: Gait::Biped,
            single_support: 0.9,
            double_support: 0.35,
            trot_two_limb: 0.9,
            trot_four_limb: 0.25,
            step_width: 0.2,
            max_forward: 0.3,
            max_backward: 0.2,
            max_sideways: 0.15,
            max_turn: 0.4,
            min_separation: 0.16,
            idle_follow_base: false,
            idle_pose: [
                [0.0, 0.1, -0.7],
                [0.0, -0.1, -0.7],
                [0.0, 0.25, -0.2],
                [0.0, -0.25, -0.2],
            ],
        }
    }
}

/// Core names of the idle-pose components (for errors), `[limb][axis]`.
pub const IDLE_POSE_FIELDS: [[&str; 3]; 4] = [
    [
        "footsteps.idle_pose.left_foot.x",
        "footsteps.idle_pose.left_foot.y",
        "footsteps.idle_pose.left_foot.z",
    ],
    [
        "footsteps.idle_pose.right_foot.x",
        "footsteps.idle_pose.right_foot.y",
        "footsteps.idle_pose.right_foot.z",
    ],
    [
        "footsteps.idle_pose.left_hand.x",
        "footsteps.idle_pose.left_hand.y",
        "footsteps.idle_pose.left_hand.z",
    ],
    [
        "footsteps.idle_pose.right_hand.x",
        "footsteps.idle_pose.right_hand.y",
        "footsteps.idle_pose.right_hand.z",
    ],
];

impl FootstepParams {
    /// Nominal duration of one step of `gait` (swing phase + support phase) \[s\].
    pub fn step_duration(&self, gait: Gait) -> f64 {
        match gait {
            Gait::Biped => self.single_support + self.double_support,
            Gait::Trot => self.trot_two_limb + self.trot_four_limb,
        }
    }

    /// Check every field; errors name the field and its range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let f = self;
        let ranges: [(&'static str, f64, f64, f64, &'static str); 10] = [
            (
                "footsteps.single_support",
                f.single_support,
                0.2,
                3.0,
                "must be in [0.2, 3] s",
            ),
            (
                "footsteps.double_support",
                f.double_support,
                0.05,
                3.0,
                "must be in [0.05, 3] s",
            ),
            (
                "footsteps.trot_two_limb",
                f.trot_two_limb,
                0.2,
                3.0,
                "must be in [0.2, 3] s",
            ),
            (
                "footsteps.trot_four_limb",
                f.trot_four_limb,
                0.05,
                3.0,
                "must be in [0.05, 3] s",
            ),
            (
                "footsteps.step_width",
                f.step_width,
                0.05,
                1.0,
                "must be in [0.05, 1] m",
            ),
            (
                "footsteps.max_forward",
                f.max_forward,
                0.0,
                1.0,
                "must be in [0, 1] m",
            ),
            (
                "footsteps.max_backward",
                f.max_backward,
                0.0,
                1.0,
                "must be in [0, 1] m",
            ),
            (
                "footsteps.max_sideways",
                f.max_sideways,
                0.0,
                0.5,
                "must be in [0, 0.5] m",
            ),
            (
                "footsteps.max_turn",
                f.max_turn,
                0.0,
                1.5,
                "must be in [0, 1.5] rad",
            ),
            (
                "footsteps.min_separation",
                f.min_separation,
                0.0,
                1.0,
                "must be in [0, 1] m",
            ),
        ];
        for (field, v, lo, hi, msg) in ranges {
            check(field, v, (lo..=hi).contains(&v), msg)?;
        }
        for (l, pose) in f.idle_pose.iter().enumerate() {
            for (a, &v) in pose.iter().enumerate() {
                check(
                    IDLE_POSE_FIELDS[l][a],
                    v,
                    (-2.0..=2.0).contains(&v),
                    "must be in [-2, 2] m (base frame)",
                )?;
            }
        }
        Ok(())
    }
}

impl Default for Params {
    fn default() -> Self {
        Params {
            mass: 65.0,
            gravity: 9.8,
            dt: 0.005,
            preview_steps: 320,
            short_term_poles: [0.015, 0.985, 0.985],
            sigma: [0.0, 0.0],
            min_pendulum_height: 0.05,
            contact_threshold: 0.05 * 65.0 * 9.8 / 4.0,
            contact_debounce: 2,
            timing_margin: 0.2,
            landing_speed: 0.2,
            friction: 0.7,
            footsteps: FootstepParams::default(),
        }
    }
}

const CONTACT_DEBOUNCE_RANGE: &str = "must be in 0..=1000 cycles";

/// The constant range of a parameter (one that depends on no other): `min` to `max`, each
/// end closed or open. [`Params::validate`] checks these, and the FMU writes the closed ends
/// as the `min`/`max` attributes of its variables, so the two cannot disagree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Lower end.
    pub min: f64,
    /// Whether `min` itself is accepted.
    pub min_closed: bool,
    /// Upper end.
    pub max: f64,
    /// Whether `max` itself is accepted.
    pub max_closed: bool,
}

impl Range {
    /// [min, max].
    pub const fn closed(min: f64, max: f64) -> Range {
        Range {
            min,
            min_closed: true,
            max,
            max_closed: true,
        }
    }

    /// Whether `v` lies in the range (never for NaN).
    pub fn contains(&self, v: f64) -> bool {
        let lo = if self.min_closed {
            v >= self.min
        } else {
            v > self.min
        };
        let hi = if self.max_closed {
            v <= self.max
        } else {
            v < self.max
        };
        lo && hi
    }
}

/// Range of `mass` \[kg\].
pub const MASS_RANGE: Range = Range::closed(1.0, 1000.0);
/// Range of `gravity` [m/s²].
pub const GRAVITY_RANGE: Range = Range::closed(1.0, 30.0);
/// Range of `dt` \[s\]: (0, 0.1].
pub const DT_RANGE: Range = Range {
    min_closed: false,
    ..Range::closed(0.0, 0.1)
};
/// Range of each of `short_term_poles`: [0, 1) (see [`Params::validate`] for the rule on the
/// two larger ones).
pub const POLE_RANGE: Range = Range {
    max_closed: false,
    ..Range::closed(0.0, 1.0)
};
/// Range of `min_pendulum_height` \[m\].
pub const MIN_PENDULUM_HEIGHT_RANGE: Range = Range::closed(0.01, 1.0);
/// Largest `contact_debounce` \[cycles\] (the smallest is 0).
pub const CONTACT_DEBOUNCE_MAX: u32 = 1000;
/// Range of `timing_margin` \[s\].
pub const TIMING_MARGIN_RANGE: Range = Range::closed(0.0, 2.0);
/// Range of `landing_speed` \[m/s\].
pub const LANDING_SPEED_RANGE: Range = Range::closed(0.01, 2.0);
/// Range of `friction`.
pub const FRICTION_RANGE: Range = Range::closed(0.05, 2.0);

/// Shortest time constant −ΔT/ln λ of the two slower short-term poles (eq. 26) \[s\].
pub const MIN_TRACKING_TIME_CONSTANT: f64 = 0.05;
/// Longest time constant −ΔT/ln λ of the two slower short-term poles (eq. 26) \[s\]: a slower
/// tracking lets the CoM fall metres behind or ahead of the plan (a property test found the
/// CoM 2.0 m from its support with time constants of 14-16 s and every landing missed).
pub const MAX_TRACKING_TIME_CONSTANT: f64 = 2.0;

/// Largest shift of the representative point by σ (eq. 16-17) \[m\]: |σ| ≤ this × m·g.
pub const MAX_SIGMA_SHIFT: f64 = 0.5;

fn check(field: &'static str, value: f64, ok: bool, message: &'static str) -> Result<(), ParamError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ParamError::OutOfRange {
            field,
            value,
            message,
        })
    }
}

fn check_dt(dt: f64) -> Result<(), ParamError> {
    check("dt", dt, DT_RANGE.contains(dt), "must be in (0, 0.1] s")
}

impl Params {
    /// Preview steps F of a preview time T_p = F·ΔT \[s\] (how the FMU takes F): `dt` must
    /// be valid and `preview_time` a whole number of control periods (within 10⁻⁶ of a
    /// period) in 2..=100000. Errors name `dt` or `preview_steps`.
    pub fn preview_steps_for(preview_time: f64, dt: f64) -> Result<usize, ParamError> {
        check_dt(dt)?;
        let periods = preview_time / dt;
        let n = periods.round();
        let whole = periods.is_finite() && (periods - n).abs() <= 1e-6 * n.abs().max(1.0);
        if !whole || !(2.0..=100_000.0).contains(&n) {
            return Err(ParamError::PreviewTime {
                field: "preview_steps",
                value: preview_time,
                dt,
                periods,
                message: "must be an integer multiple of `dt`, 2 to 100000 control periods",
            });
        }
        Ok(n as usize)
    }

    /// Contact debounce from a signed cycle count (how the FMU's Integer parameter is
    /// taken); the range is the one [`Params::validate`] checks.
    pub fn contact_debounce_for(cycles: i64) -> Result<u32, ParamError> {
        u32::try_from(cycles).map_err(|_| ParamError::OutOfRange {
            field: "contact_debounce",
            value: cycles as f64,
            message: CONTACT_DEBOUNCE_RANGE,
        })
    }

    /// The fields fixed after initialization, with their values: the one list
    /// [`Params::validate_change`] checks (and the FMU takes its variabilities from).
    fn fixed(&self) -> [(&'static str, f64); 5] {
        [
            ("mass", self.mass),
            ("gravity", self.gravity),
            ("dt", self.dt),
            ("preview_steps", self.preview_steps as f64),
            ("min_pendulum_height", self.min_pendulum_height),
        ]
    }

    /// Whether the field the errors call `field` (an index suffix `[i]` ignored) is fixed
    /// after initialization, i.e. refused by [`Params::validate_change`] when changed.
    pub fn is_fixed(field: &str) -> bool {
        let base = field.split('[').next().unwrap_or(field);
        Params::default().fixed().iter().any(|(f, _)| *f == base)
    }

    /// Preview time T_p = F·ΔT \[s\].
    pub fn preview_time(&self) -> f64 {
        self.preview_steps as f64 * self.dt
    }

    /// Check every parameter (at initialization). The ranges (README, parameter table):
    /// mass [1, 1000] kg, gravity [1, 30] m/s², ΔT (0, 0.1] s, F 2..=100000, poles in [0, 1)
    /// with the two larger ones in [exp(−ΔT / 0.05 s), exp(−ΔT / 2 s)],
    /// |σ| ≤ 0.5 m·m·g, min pendulum height [0.01, 1] m, contact threshold (0, m·g] N,
    /// debounce 0..=1000 cycles, timing margin [0, 2] s, landing speed [0.01, 2] m/s,
    /// friction [0.05, 2].
    pub fn validate(&self) -> Result<(), ParamError> {
        check(
            "mass",
            self.mass,
            MASS_RANGE.contains(self.mass),
            "must be in [1, 1000] kg",
        )?;
        check(
            "gravity",
            self.gravity,
            GRAVITY_RANGE.contains(self.gravity),
            "must be in [1, 30] m/s²",
        )?;
        check_dt(self.dt)?;
        let f = self.preview_steps as f64;
        check(
            "preview_steps",
            f,
            self.preview_steps >= 2 && self.preview_steps <= 100_000,
            "must be in 2..=100000",
        )?;
        for (i, &p) in self.short_term_poles.iter().enumerate() {
            const NAMES: [&str; 3] = [
                "short_term_poles[0]",
                "short_term_poles[1]",
                "short_term_poles[2]",
            ];
            check(
                NAMES[i],
                p,
                POLE_RANGE.contains(p),
                "must be in [0, 1): inside the unit circle, and not negative (a negative pole alternates its sign every cycle, which turns a change of the long-term trajectory into a ZMP oscillating at the control rate)",
            )?;
        }
        // The two slower poles set how fast the short-term trajectory converges to the
        // long-term one (eq. 26): faster than 50 ms turns every change of the long-term
        // trajectory into a ZMP jump far outside any support.
        let mut sorted = self.short_term_poles;
        sorted.sort_by(f64::total_cmp);
        let slowest = [sorted[1], sorted[2]];
        let fastest_allowed = (-self.dt / MIN_TRACKING_TIME_CONSTANT).exp();
        let slowest_allowed = (-self.dt / MAX_TRACKING_TIME_CONSTANT).exp();
        for (k, &p) in slowest.iter().enumerate() {
            if p < fastest_allowed || p > slowest_allowed {
                let i = self
                    .short_term_poles
                    .iter()
                    .position(|&x| x.to_bits() == p.to_bits())
                    .unwrap_or(k + 1);
                return Err(ParamError::OutOfRange {
                    field: ["short_term_poles[0]", "short_term_poles[1]", "short_term_poles[2]"][i],
                    value: p,
                    message: "the two larger poles must be in [exp(−dt / 0.05 s), exp(−dt / 2 s)]: a tracking time constant −dt/ln λ of 50 ms to 2 s (the paper's 0.985 at 5 ms is 0.33 s; faster turns a long-term change into a ZMP jump, slower lets the CoM leave the plan by metres)",
                });
            }
        }
        // σ shifts the representative point by σ/(m(g + z̈)) (eq. 16-17): at most 0.5 m.
        let sigma_max = MAX_SIGMA_SHIFT * self.mass * self.gravity;
        for (i, field) in ["sigma[0]", "sigma[1]"].into_iter().enumerate() {
            check(
                field,
                self.sigma[i],
                self.sigma[i].abs() <= sigma_max,
                "must be finite with |σ| <= 0.5 m × mass × gravity (a shift of the representative point of at most 0.5 m, eq. 16-17)",
            )?;
        }
        check(
            "min_pendulum_height",
            self.min_pendulum_height,
            MIN_PENDULUM_HEIGHT_RANGE.contains(self.min_pendulum_height),
            "must be in [0.01, 1] m",
        )?;
        check(
            "contact_threshold",
            self.contact_threshold,
            self.contact_threshold > 0.0 && self.contact_threshold <= self.mass * self.gravity,
            "must be > 0 N and at most the robot's weight mass × gravity",
        )?;
        let db = self.contact_debounce as f64;
        check(
            "contact_debounce",
            db,
            self.contact_debounce <= CONTACT_DEBOUNCE_MAX,
            CONTACT_DEBOUNCE_RANGE,
        )?;
        check(
            "timing_margin",
            self.timing_margin,
            TIMING_MARGIN_RANGE.contains(self.timing_margin),
            "must be in [0, 2] s",
        )?;
        check(
            "landing_speed",
            self.landing_speed,
            LANDING_SPEED_RANGE.contains(self.landing_speed),
            "must be in [0.01, 2] m/s",
        )?;
        check(
            "friction",
            self.friction,
            FRICTION_RANGE.contains(self.friction),
            "must be in [0.05, 2]",
        )?;
        self.footsteps.validate()?;
        Ok(())
    }

    /// Check a change during a run: `new` must be valid and equal `self` in every fixed field.
    pub fn validate_change(&self, new: &Params) -> Result<(), ParamError> {
        new.validate()?;
        for ((field, old), (_, new)) in self.fixed().into_iter().zip(new.fixed()) {
            if old.to_bits() != new.to_bits() {
                return Err(ParamError::Fixed { field, old, new });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preview_time_must_be_whole_periods_in_range() {
        assert_eq!(Params::preview_steps_for(1.6, 0.005), Ok(320));
        assert_eq!(Params::preview_steps_for(0.01, 0.005), Ok(2));
        assert_eq!(Params::preview_steps_for(500.0, 0.005), Ok(100_000));
        for (t, dt) in [
            (1.6012, 0.005),
            (0.005, 0.005),
            (500.005, 0.005),
            (f64::NAN, 0.005),
        ] {
            match Params::preview_steps_for(t, dt) {
                Err(ParamError::PreviewTime {
                    field: "preview_steps",
                    value,
                    ..
                }) => assert!(value.to_bits() == t.to_bits()),
                other => panic!("{t} s / {dt} s: {other:?}"),
            }
        }
        for dt in [0.0, -0.005, 0.2, f64::INFINITY] {
            assert!(matches!(
                Params::preview_steps_for(1.6, dt),
                Err(ParamError::OutOfRange { field: "dt", .. })
            ));
        }
    }

    #[test]
    fn contact_debounce_from_a_signed_count() {
        assert_eq!(Params::contact_debounce_for(0), Ok(0));
        assert_eq!(Params::contact_debounce_for(7), Ok(7));
        assert!(matches!(
            Params::contact_debounce_for(-1),
            Err(ParamError::OutOfRange {
                field: "contact_debounce",
                value,
                ..
            }) if value == -1.0
        ));
    }

    #[test]
    fn fixed_fields_are_the_ones_validate_change_refuses() {
        let p = Params::default();
        let fixed = ["mass", "gravity", "dt", "preview_steps", "min_pendulum_height"];
        for f in fixed {
            assert!(Params::is_fixed(f), "{f}");
        }
        for f in [
            "short_term_poles[0]",
            "friction",
            "contact_debounce",
            "timing_margin",
        ] {
            assert!(!Params::is_fixed(f), "{f}");
        }
        let mut q = p.clone();
        q.dt = 0.004;
        assert!(matches!(
            p.validate_change(&q),
            Err(ParamError::Fixed { field: "dt", .. })
        ));
        let mut q = p.clone();
        q.friction = 0.5;
        assert_eq!(p.validate_change(&q), Ok(()));
    }
}
