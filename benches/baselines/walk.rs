//! Synthetic inputs shared by the benchmark and `tests/baselines.rs`: an endless walking ZMP
//! reference and the matching window nodes (with a varying CoM height) for the long-term
//! solvers.
//!
//! Bench-only code: not part of the library.

#![allow(dead_code)]

use multicontact_com::generator::long_term::NodeDynamics;

/// Gravity [m/s²] (the crate's default).
pub const G: f64 = 9.8;
/// Control period ΔT [s] (the crate's default).
pub const DT: f64 = 0.005;
/// Constant CoM height of the LTI baselines [m].
pub const ZC: f64 = 0.8;
/// Step period of the synthetic walk [s].
pub const STEP: f64 = 0.8;

/// Walking ZMP reference at cycle `k` (t = kΔT): stand at the origin for one step period,
/// then steps of 0.25 m forward, alternating ±0.1 m sideways, forever.
pub fn zmp_ref(k: i64) -> [f64; 2] {
    let t = k as f64 * DT;
    if t < STEP {
        return [0.0, 0.0];
    }
    let s = (t / STEP).floor();
    let y = if (s as i64) % 2 == 0 { 0.1 } else { -0.1 };
    [0.25 * (s - 1.0), y]
}

/// Window node at cycle `k` for the long-term solvers: u = [`zmp_ref`], ω from a CoM height
/// oscillating around 0.8 m (slightly different virtual heights per axis, so both axes pay
/// their own `exp`).
pub fn node(k: i64) -> NodeDynamics {
    let t = k as f64 * DT;
    let hx = ZC + 0.05 * (t * 1.3).sin();
    let hy = hx + 0.01 * (t * 2.1).cos();
    NodeDynamics {
        u: zmp_ref(k),
        omega: [(G / hx).sqrt(), (G / hy).sqrt()],
    }
}
