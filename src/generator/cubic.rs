//! The cubic polynomials every smooth transition of the generator is made of: the step
//! s(τ) = 3τ² − 2τ³ of the CoM height waypoints (§III-B) and of the force distribution
//! ratios (§IV-A), and the cubic Hermite basis of the CoM-height offset blends and the swing
//! paths. One home, so that no transition carries a copy of its own.

/// The cubic `s(τ) = 3τ² − 2τ³` and its derivatives `[s, s', s'']` with respect to `τ`
/// on the closed interval `[0, 1]` (so `s''(0) = 6`, `s''(1) = −6`). Outside it the step
/// is held: `[0, 0, 0]` for `τ < 0` (and NaN), `[1, 0, 0]` for `τ > 1`.
pub fn cubic_step(tau: f64) -> [f64; 3] {
    if tau.is_nan() || tau < 0.0 {
        return [0.0, 0.0, 0.0];
    }
    if tau > 1.0 {
        return [1.0, 0.0, 0.0];
    }
    let s = (tau * tau * (3.0 - 2.0 * tau)).clamp(0.0, 1.0);
    [s, 6.0 * tau * (1.0 - tau), 6.0 - 12.0 * tau]
}

/// The cubic Hermite basis at normalised time `s` ∈ [0, 1]: a curve from value `a` with
/// slope `v` to value `b` with slope `w` (slopes per unit of `s`) is
/// `h[0]·a + h[1]·v + h[2]·b + h[3]·w`; `d` and `dd` are the first and second derivatives
/// of the basis with respect to `s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hermite {
    /// h00, h10, h01, h11.
    pub h: [f64; 4],
    /// Their first derivatives.
    pub d: [f64; 4],
    /// Their second derivatives.
    pub dd: [f64; 4],
}

impl Hermite {
    /// The basis at `s` (not clamped).
    pub fn at(s: f64) -> Hermite {
        let (s2, s3) = (s * s, s * s * s);
        Hermite {
            h: [
                2.0 * s3 - 3.0 * s2 + 1.0,
                s3 - 2.0 * s2 + s,
                -2.0 * s3 + 3.0 * s2,
                s3 - s2,
            ],
            d: [
                6.0 * s2 - 6.0 * s,
                3.0 * s2 - 4.0 * s + 1.0,
                -6.0 * s2 + 6.0 * s,
                3.0 * s2 - 2.0 * s,
            ],
            dd: [12.0 * s - 6.0, 6.0 * s - 4.0, -12.0 * s + 6.0, 6.0 * s - 2.0],
        }
    }
}
