//! Limb orientation references (issue 12; the whole-body controller needs them to execute a
//! turn). An orientation is held as a *tilt* times a *yaw* about the tilted z axis,
//! R = T · R_z(ψ) — for a contact T is the frame of its normal ([`rotation_from_normal`])
//! and ψ its `yaw`, so R is the contact's R_ci of eq. 4 — which keeps the yaw an unwrapped
//! scalar through any number of turns (the base yaw is made of the feet's yaws).
//!
//! * In contact: the contact's orientation, zero angular velocity.
//! * Swing: from the orientation at lift-off to the landing contact's, the tilt by slerp on
//!   the cubic time law s(τ) = 3τ² − 2τ³ and the yaw by the cubic Hermite from its value and
//!   rate to the landing yaw with zero rate (at lift-off the rate is zero: the same cubic),
//!   over the transfer (lift-off → start of the approach); during the approach (§IV-B,
//!   the acceptable landing time) the landing orientation is held, aligned with the surface.
//!   So the angular velocity is zero at lift-off and landing.
//!
//! [`rotation_from_normal`]: super::plan::rotation_from_normal

use super::cubic::{cubic_step, Hermite};
use super::plan::{rotation_from_normal, Contact};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};

/// An orientation T · R_z(ψ): tilt T and yaw ψ \[rad\] (unwrapped).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Attitude {
    /// The tilt T (for a contact: the frame of its normal).
    pub tilt: UnitQuaternion<f64>,
    /// The yaw ψ about T's z axis \[rad\].
    pub yaw: f64,
}

impl Default for Attitude {
    fn default() -> Self {
        Attitude {
            tilt: UnitQuaternion::identity(),
            yaw: 0.0,
        }
    }
}

impl Attitude {
    /// The orientation of contact `c`: its normal's frame and its yaw (R_ci, eq. 4).
    pub fn of_contact(c: &Contact) -> Attitude {
        Attitude {
            tilt: tilt_of_normal(&c.normal),
            yaw: c.yaw,
        }
    }

    /// Upright (no tilt) with yaw `yaw`.
    pub fn upright(yaw: f64) -> Attitude {
        Attitude {
            tilt: UnitQuaternion::identity(),
            yaw,
        }
    }

    /// The orientation as a unit quaternion (limb frame to world).
    pub fn quaternion(&self) -> UnitQuaternion<f64> {
        self.tilt * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.yaw)
    }
}

/// The frame of a surface normal (identity for +z) as a quaternion.
pub fn tilt_of_normal(n: &Vector3<f64>) -> UnitQuaternion<f64> {
    match rotation_from_normal(n) {
        Some(m) => UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)),
        None => UnitQuaternion::identity(),
    }
}

/// A limb's orientation reference: orientation, angular velocity (world) and yaw rate.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LimbAttitude {
    /// Orientation.
    pub attitude: Attitude,
    /// Angular velocity in the world frame \[rad/s\].
    pub angular_velocity: Vector3<f64>,
    /// Rate of the yaw ψ \[rad/s\].
    pub yaw_rate: f64,
}

impl LimbAttitude {
    /// At rest in `attitude`.
    pub fn at_rest(attitude: Attitude) -> LimbAttitude {
        LimbAttitude {
            attitude,
            angular_velocity: Vector3::zeros(),
            yaw_rate: 0.0,
        }
    }
}

/// A smooth change of orientation over `[t0, t1]` (module doc): tilt by slerp on s(τ), yaw
/// by a cubic Hermite from (`from.yaw`, `yaw_rate0`) to (`to.yaw`, 0). Held at `to` after.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AttitudeSwing {
    /// Start time \[s\].
    pub t0: f64,
    /// Arrival time \[s\].
    pub t1: f64,
    /// Orientation at `t0`.
    pub from: Attitude,
    /// Yaw rate at `t0` \[rad/s\].
    pub yaw_rate0: f64,
    /// Orientation from `t1` on.
    pub to: Attitude,
}

impl AttitudeSwing {
    /// Holding `a` at all times.
    pub fn hold(a: Attitude) -> AttitudeSwing {
        AttitudeSwing {
            t0: 0.0,
            t1: 0.0,
            from: a,
            yaw_rate0: 0.0,
            to: a,
        }
    }

    /// From the reference `now` (at `t0`) to `to` at `t1`.
    pub fn between(now: &LimbAttitude, t0: f64, to: Attitude, t1: f64) -> AttitudeSwing {
        AttitudeSwing {
            t0,
            t1,
            from: now.attitude,
            yaw_rate0: now.yaw_rate,
            to,
        }
    }

    /// The orientation reference at time `t`.
    pub fn at(&self, t: f64) -> LimbAttitude {
        let d = self.t1 - self.t0;
        if t >= self.t1 || !(d > 1e-9) {
            return LimbAttitude::at_rest(self.to);
        }
        let tau = ((t - self.t0) / d).max(0.0);
        // Tilt: slerp on the cubic law (the shortest rotation between the two tilts).
        let [s, ds, _] = cubic_step(tau);
        let (tilt, w_tilt) = match (self.from.tilt.inverse() * self.to.tilt).axis_angle() {
            Some((axis, angle)) => (
                self.from.tilt * UnitQuaternion::from_axis_angle(&axis, s * angle),
                self.from.tilt * (axis.into_inner() * (angle * ds / d)),
            ),
            None => (self.from.tilt, Vector3::zeros()),
        };
        // Yaw: cubic Hermite (value and rate at t0, zero rate at t1).
        let Hermite { h, d: dh, .. } = Hermite::at(tau);
        let (a, v, b) = (self.from.yaw, self.yaw_rate0 * d, self.to.yaw);
        let yaw = h[0] * a + h[1] * v + h[2] * b;
        let yaw_rate = (dh[0] * a + dh[1] * v + dh[2] * b) / d;
        LimbAttitude {
            attitude: Attitude { tilt, yaw },
            angular_velocity: w_tilt + tilt * (Vector3::z() * yaw_rate),
            yaw_rate,
        }
    }
}

/// The rotation R_z(ψ) as a quaternion.
pub fn yaw_quaternion(psi: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), psi)
}

/// `v` turned by ψ about the world z axis.
pub fn rotate_z(psi: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let (s, c) = psi.sin_cos();
    Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
}

/// `q` as `[w, x, y, z]` in the hemisphere of `last` (so the output never flips sign).
pub fn continuous_wxyz(q: &UnitQuaternion<f64>, last: &[f64; 4]) -> [f64; 4] {
    let c = q.coords; // (x, y, z, w)
    let out = [c.w, c.x, c.y, c.z];
    let dot: f64 = out.iter().zip(last).map(|(a, b)| a * b).sum();
    if dot < 0.0 {
        out.map(|x| -x)
    } else {
        out
    }
}
