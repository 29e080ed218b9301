//! Idle limbs stay with the body (issue 12): a limb without a pending landing follows a
//! nominal pose relative to the base ([`FootstepParams::idle_pose`], e.g. the hands beside
//! the hips) instead of parking above a contact that may be metres away.
//!
//! The **base frame** has its origin at the CoM and the base yaw ψ_b (the mean of the feet's
//! yaws, `limb_refs.rs`). The limb's path is planned *in* the base frame: a cubic
//! Hermite from its state relative to the base when it became idle (at lift-off, or when the
//! plan changed) to the nominal pose at rest, with the swing's lift bump when it lifts off a
//! contact, and its orientation from its relative orientation to upright with yaw ψ_b
//! ([`AttitudeSwing`]). Mapped to the world with the base's motion, position and velocity
//! stay continuous however the base moves and turns; a landing swing toward the next contact
//! starts from this moving reference ([`super::swing`]).
//!
//! [`FootstepParams::idle_pose`]: super::params::FootstepParams::idle_pose

use super::cubic::Hermite;
use super::orientation::{rotate_z, yaw_quaternion, Attitude, AttitudeSwing, LimbAttitude};
use super::swing::LimbRef;
use nalgebra::Vector3;

/// The frame idle limbs follow: origin at the CoM, yaw ψ_b, with their rates.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BaseFrame {
    /// Origin (the CoM) \[m\].
    pub origin: Vector3<f64>,
    /// Its velocity \[m/s\].
    pub velocity: Vector3<f64>,
    /// Base yaw ψ_b \[rad\].
    pub yaw: f64,
    /// Its rate \[rad/s\].
    pub yaw_rate: f64,
}

/// ẑ × r.
fn z_cross(r: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(-r.y, r.x, 0.0)
}

/// `a` wrapped into (−π, π].
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}

impl BaseFrame {
    /// A world reference seen from the base frame (relative position and velocity).
    pub fn to_local(&self, r: &LimbRef) -> LimbRef {
        let d = r.position - self.origin;
        LimbRef {
            position: rotate_z(-self.yaw, &d),
            velocity: rotate_z(
                -self.yaw,
                &(r.velocity - self.velocity - z_cross(&d) * self.yaw_rate),
            ),
        }
    }

    /// A reference relative to the base frame in the world.
    pub fn to_world(&self, rel: &LimbRef) -> LimbRef {
        let d = rotate_z(self.yaw, &rel.position);
        LimbRef {
            position: self.origin + d,
            velocity: self.velocity + z_cross(&d) * self.yaw_rate + rotate_z(self.yaw, &rel.velocity),
        }
    }

    /// A world orientation reference relative to the base frame (yaw wrapped to (−π, π]).
    pub fn attitude_to_local(&self, a: &LimbAttitude) -> LimbAttitude {
        let q = yaw_quaternion(self.yaw);
        LimbAttitude {
            attitude: Attitude {
                tilt: q.inverse() * a.attitude.tilt * q,
                yaw: wrap(a.attitude.yaw - self.yaw),
            },
            angular_velocity: rotate_z(-self.yaw, &(a.angular_velocity - Vector3::z() * self.yaw_rate)),
            yaw_rate: a.yaw_rate - self.yaw_rate,
        }
    }

    /// An orientation reference relative to the base frame in the world.
    pub fn attitude_to_world(&self, rel: &LimbAttitude) -> LimbAttitude {
        let q = yaw_quaternion(self.yaw);
        LimbAttitude {
            attitude: Attitude {
                tilt: q * rel.attitude.tilt * q.inverse(),
                yaw: self.yaw + rel.attitude.yaw,
            },
            angular_velocity: Vector3::z() * self.yaw_rate + rotate_z(self.yaw, &rel.angular_velocity),
            yaw_rate: self.yaw_rate + rel.yaw_rate,
        }
    }
}

/// An idle limb's path in the base frame (module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IdleSwing {
    /// Relative state at `t0`.
    pub anchor: LimbRef,
    /// Start \[s\].
    pub t0: f64,
    /// Arrival at the nominal pose \[s\].
    pub t1: f64,
    /// Lift bump height along the base z \[m\] (the step height when lifting off a contact).
    pub lift: f64,
    /// Nominal pose in the base frame \[m\].
    pub pose: Vector3<f64>,
    /// Relative orientation: from the limb's at `t0` to upright.
    pub attitude: AttitudeSwing,
}

impl IdleSwing {
    /// A path from the world reference `now` (and its orientation) at `t0`, seen from the
    /// base frame `base` of that instant, to `pose` at `t1`.
    pub fn plan(
        now: &LimbRef,
        attitude: &LimbAttitude,
        base: &BaseFrame,
        t0: f64,
        t1: f64,
        lift: f64,
        pose: Vector3<f64>,
    ) -> IdleSwing {
        IdleSwing {
            anchor: base.to_local(now),
            t0,
            t1,
            lift,
            pose,
            attitude: AttitudeSwing::between(&base.attitude_to_local(attitude), t0, Attitude::default(), t1),
        }
    }

    /// The world reference and orientation at time `t` with the base frame `base` of `t`.
    pub fn at(&self, t: f64, base: &BaseFrame) -> (LimbRef, LimbAttitude) {
        let d = self.t1 - self.t0;
        let rel = if t >= self.t1 || !(d > 1e-9) {
            LimbRef {
                position: self.pose,
                velocity: Vector3::zeros(),
            }
        } else {
            let s = ((t - self.t0) / d).clamp(0.0, 1.0);
            let Hermite { h, d: dh, .. } = Hermite::at(s);
            let a = &self.anchor;
            let mut position = a.position * h[0] + a.velocity * (d * h[1]) + self.pose * h[2];
            let mut velocity = (a.position * dh[0] + self.pose * dh[2]) / d + a.velocity * dh[1];
            let bump = 16.0 * (s * s) * (1.0 - s) * (1.0 - s);
            let dbump = 32.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / d;
            position.z += self.lift * bump;
            velocity.z += self.lift * dbump;
            LimbRef { position, velocity }
        };
        (base.to_world(&rel), base.attitude_to_world(&self.attitude.at(t)))
    }
}
