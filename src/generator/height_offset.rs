//! Online CoM-height offsets: what the `com_height_offset` modification, the landing-height
//! correction of §III-C and a replan add to the plan's CoM height, blended in smoothly
//! (a cubic Hermite from the current offset and rate to the target, zero rate at the end),
//! so that the CoM height stays C¹ through every change.

use super::cubic::Hermite;

/// Time over which a CoM height offset (input or replan) is blended in \[s\].
pub const HEIGHT_BLEND_TIME: f64 = 1.0;

/// Smooth CoM-height offset: cubic Hermite from (value, rate) at t0 to (target, 0) at t1.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct HeightOffset {
    from: f64,
    rate: f64,
    to: f64,
    t0: f64,
    t1: f64,
}

impl HeightOffset {
    /// An offset blended from `from` (rate `rate`) at `t0` to `to` at `t1`.
    pub fn blend(from: f64, rate: f64, to: f64, t0: f64, t1: f64) -> Self {
        HeightOffset {
            from,
            rate,
            to,
            t0,
            t1,
        }
    }

    /// Offset `[z, ż, z̈]` at time `t`.
    pub fn at(&self, t: f64) -> [f64; 3] {
        let d = self.t1 - self.t0;
        if t >= self.t1 || d <= 0.0 {
            return [self.to, 0.0, 0.0];
        }
        let s = ((t - self.t0) / d).max(0.0);
        let (a, v, b) = (self.from, self.rate * d, self.to);
        let Hermite { h, d: dh, dd } = Hermite::at(s);
        let z = h[0] * a + h[1] * v + h[2] * b;
        let dz = dh[0] * a + dh[1] * v + dh[2] * b;
        let ddz = dd[0] * a + dd[1] * v + dd[2] * b;
        [z, dz / d, ddz / (d * d)]
    }

    /// The offset the blend arrives at.
    pub fn target(&self) -> f64 {
        self.to
    }

    /// A blend is still running after `now` (the offset changes with time).
    pub fn running_after(&self, now: f64) -> bool {
        self.t1 > now
    }

    /// Re-target from the current value and rate at `t`, arriving at `to` at `t1`.
    pub fn retarget(&mut self, t: f64, to: f64, t1: f64) {
        let [z, dz, _] = self.at(t);
        *self = HeightOffset {
            from: z,
            rate: dz,
            to,
            t0: t,
            t1: t1.max(t + 1e-3),
        };
    }

    /// The plan's CoM height `[z, ż, z̈]` at time `t` plus this offset.
    pub fn add(&self, mut z: [f64; 3], t: f64) -> [f64; 3] {
        let h = self.at(t);
        for k in 0..3 {
            z[k] += h[k];
        }
        z
    }
}
