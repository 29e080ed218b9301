//! Swing-limb reference trajectories: fixed at the contact while in contact; in the phase
//! before a landing a smooth lift-off → transfer → approach path, the approach running
//! along the surface normal at the landing speed through the acceptable landing time
//! (§III-C, §IV-B: "the swing foot and hand approach the contact surface with a constant
//! velocity −0.2 m/s in the normal direction"); limbs with no landing at the end of the
//! current phase move to, and hold, a parking point above their last (or next) contact.

use super::cubic::Hermite;
use nalgebra::Vector3;

/// Reference position and velocity of one limb.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LimbRef {
    /// Position \[m\].
    pub position: Vector3<f64>,
    /// Velocity \[m/s\].
    pub velocity: Vector3<f64>,
}

/// Where a swing segment goes.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SwingTarget {
    /// Landing (or parking) point B \[m\].
    pub point: Vector3<f64>,
    /// Unit surface normal at B.
    pub normal: Vector3<f64>,
    /// `Some((t_a, t_nom))` for a landing: the approach starts at t_a and crosses B at the
    /// nominal landing time t_nom; `None` for parking (arrive at rest at `arrive`).
    pub landing: Option<(f64, f64)>,
    /// Arrival time at the approach start (landing) or at the parking point \[s\].
    pub arrive: f64,
    /// Lift height added mid-transfer along the normal \[m\].
    pub lift: f64,
}

/// One limb's swing segment: cubic Hermite from an anchor state to the target, plus a
/// lift bump 16τ²(1−τ)²·h·n (zero value and slope at both ends).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Swing {
    /// Anchor: state at `t0`.
    pub anchor: LimbRef,
    /// Anchor time \[s\].
    pub t0: f64,
    /// Target.
    pub target: SwingTarget,
}

impl Swing {
    /// Start of the approach line (landing) or the parking point.
    fn end_state(&self, speed: f64) -> LimbRef {
        match self.target.landing {
            Some((t_a, t_nom)) => LimbRef {
                position: self.target.point + self.target.normal * (speed * (t_nom - t_a)),
                velocity: -self.target.normal * speed,
            },
            None => LimbRef {
                position: self.target.point,
                velocity: Vector3::zeros(),
            },
        }
    }

    /// Reference at time `t` for approach speed `speed` \[m/s\].
    pub fn at(&self, t: f64, speed: f64) -> LimbRef {
        let t1 = self.target.arrive;
        if t >= t1 || t1 - self.t0 <= 1e-9 {
            return match self.target.landing {
                Some((_, t_nom)) => LimbRef {
                    position: self.target.point + self.target.normal * (speed * (t_nom - t)),
                    velocity: -self.target.normal * speed,
                },
                None => self.end_state(speed),
            };
        }
        let d = t1 - self.t0;
        let s = ((t - self.t0) / d).clamp(0.0, 1.0);
        let e = self.end_state(speed);
        let Hermite {
            h: [h00, h10, h01, h11],
            d: [d00, d10, d01, d11],
            ..
        } = Hermite::at(s);
        let a = &self.anchor;
        let mut position =
            a.position * h00 + a.velocity * (d * h10) + e.position * h01 + e.velocity * (d * h11);
        let mut velocity = (a.position * d00 + e.position * d01) / d + a.velocity * d10 + e.velocity * d11;
        let bump = 16.0 * (s * s) * (1.0 - s) * (1.0 - s);
        let dbump = 32.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / d;
        position += self.target.normal * (self.target.lift * bump);
        velocity += self.target.normal * (self.target.lift * dbump);
        LimbRef { position, velocity }
    }
}
