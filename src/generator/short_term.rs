//! Short-term CoM trajectory, eq. 23-26: the output follows the long-term trajectory by
//! state feedback on the extended system x_t = [x, ẋ, u] with input u̇ (eq. 23-24), gain by
//! pole placement (eq. 26, Ackermann's formula), recomputed whenever ω changes.
//!
//! The paper takes the *deviation* from the long-term trajectory as the state. We propagate
//! the output state itself with the exact discretization (eq. 24), choosing
//! u̇ = (u₁ − u₀)/ΔT − F(x_t − x₀^lg): then the deviation obeys e_{t+1} = (A − BF) e_t
//! exactly, while position, velocity and ZMP of the output are continuous by construction
//! (a jump of the long-term trajectory becomes a deviation that decays with the chosen poles).

use super::long_term::LongTermState;
use nalgebra::{Matrix3, RowVector3, Vector3};

/// Zero-order-hold pendulum with ZMP state, eq. 24.
pub fn extended_a(omega: f64, e: f64) -> Matrix3<f64> {
    let (c, s) = (0.5 * (e + 1.0 / e), 0.5 * (e - 1.0 / e));
    Matrix3::new(c, s / omega, 1.0 - c, omega * s, c, -omega * s, 0.0, 0.0, 1.0)
}

/// Pole-placement gain F of eq. 25-26 for eigenvalues `poles` (Ackermann's formula).
/// `None` only if the system is not controllable (ω ≤ 0 or ΔT ≤ 0, excluded by validation).
pub fn gain(a: &Matrix3<f64>, dt: f64, poles: [f64; 3]) -> Option<RowVector3<f64>> {
    let b = Vector3::new(0.0, 0.0, dt);
    let ab = a * b;
    let c = Matrix3::from_columns(&[b, ab, a * ab]);
    let ci = c.try_inverse()?;
    let [l1, l2, l3] = poles;
    // Characteristic polynomial (z − λ1)(z − λ2)(z − λ3) = z³ + c2 z² + c1 z + c0.
    let c2 = -(l1 + l2 + l3);
    let c1 = l1 * l2 + l1 * l3 + l2 * l3;
    let c0 = -l1 * l2 * l3;
    let a2 = a * a;
    let phi = a2 * a + a2 * c2 + a * c1 + Matrix3::identity() * c0;
    let k = ci.row(2) * phi;
    k.iter().all(|v| v.is_finite()).then_some(k)
}

/// Short-term tracking of one horizontal axis.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShortTermAxis {
    /// Output state [x, ẋ, u].
    pub state: Vector3<f64>,
    omega: f64,
    a: Matrix3<f64>,
    k: RowVector3<f64>,
}

/// Long-term reference of one axis for one cycle.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Reference {
    /// Long-term [x₀, ẋ₀] at the current time.
    pub x0: [f64; 2],
    /// u₀ and u₁ (ZMP of the current and next interval).
    pub u: [f64; 2],
    /// ω₀ and E₀ = e^{ω₀ΔT}.
    pub omega: f64,
    /// E₀.
    pub e: f64,
}

impl ShortTermAxis {
    /// Start at rest at `x` with ZMP `x`.
    pub fn new(x: f64) -> Self {
        ShortTermAxis {
            state: Vector3::new(x, 0.0, x),
            omega: f64::NAN,
            a: Matrix3::zeros(),
            k: RowVector3::zeros(),
        }
    }

    /// Current feedback gain F.
    pub fn gain(&self) -> RowVector3<f64> {
        self.k
    }

    /// Advance one control cycle towards the long-term reference. A and F are recomputed
    /// only when ω changed. The generator guarantees 0 < ω·ΔT ≤ 1, for which the system is
    /// controllable and the gain always exists; should it not, the previous A and F are kept.
    pub fn step(&mut self, r: &Reference, dt: f64, poles: [f64; 3]) {
        if r.omega.to_bits() != self.omega.to_bits() {
            let a = extended_a(r.omega, r.e);
            if let Some(k) = gain(&a, dt, poles) {
                self.a = a;
                self.k = k;
                self.omega = r.omega;
            }
        }
        let lg = Vector3::new(r.x0[0], r.x0[1], r.u[0]);
        let udot = (r.u[1] - r.u[0]) / dt - (self.k * (self.state - lg))[0];
        self.state = self.a * self.state + Vector3::new(0.0, 0.0, dt * udot);
    }

    /// Force the gain to be recomputed on the next step (after a change of poles).
    pub fn invalidate_gain(&mut self) {
        self.omega = f64::NAN;
    }
}

/// One cycle of both horizontal axes toward the long-term solution `lt` of the current window
/// (node 0 and node 1, eq. 22).
pub fn track(axes: &mut [ShortTermAxis; 2], lt: &LongTermState, dt: f64, poles: [f64; 3]) {
    for (a, axis) in axes.iter_mut().enumerate() {
        let r = Reference {
            x0: lt.x0[a],
            u: [lt.u0[a], lt.u1[a]],
            omega: lt.omega0[a],
            e: lt.e0[a],
        };
        axis.step(&r, dt, poles);
    }
}
