//! Limb wrenches from the force distribution ratio, eq. 3 and 10-12.
//!
//! f_i = α_i m (p̈_G + g e_z) (eq. 10-11 with f_int = 0). The total moment about the world
//! origin required by eq. 3 (with L̇ = 0) is n_o = m p_G × (p̈_G + g e_z); the part not produced
//! by the limb forces at their contact points, n_o − Σ p_i × f_i, is shared by the same
//! ratios: n_i = α_i (n_o − Σ p_j × f_j). It is the centre-of-pressure offset inside each
//! contact (zero when the generated ZMP equals the planned representative point, apart from
//! the yaw row, which eq. 16 leaves free). By construction Σ f_i and Σ (p_i × f_i + n_i)
//! reproduce eq. 3 to round-off.

use super::limb::LIMB_COUNT;
use nalgebra::Vector3;

/// Force and moment of one limb (world frame; moment about the contact position p_i).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Wrench {
    /// Force f_i \[N\].
    pub force: Vector3<f64>,
    /// Moment n_i \[N·m\].
    pub moment: Vector3<f64>,
}

/// Total centroidal wrench of eq. 3 about the world origin, with L̇ = 0.
pub fn centroidal_wrench(mass: f64, gravity: f64, com: &Vector3<f64>, acc: &Vector3<f64>) -> Wrench {
    let f = mass * (acc + Vector3::new(0.0, 0.0, gravity));
    Wrench {
        force: f,
        moment: com.cross(&f),
    }
}

/// Distribute the centroidal wrench over the limbs by the ratios `alpha` (eq. 10-12).
pub fn distribute(
    total: &Wrench,
    alpha: &[Vector3<f64>; LIMB_COUNT],
    position: &[Vector3<f64>; LIMB_COUNT],
) -> [Wrench; LIMB_COUNT] {
    let mut out = [Wrench::default(); LIMB_COUNT];
    let mut residual = total.moment;
    for i in 0..LIMB_COUNT {
        out[i].force = alpha[i].component_mul(&total.force);
        residual -= position[i].cross(&out[i].force);
    }
    for i in 0..LIMB_COUNT {
        out[i].moment = alpha[i].component_mul(&residual);
    }
    out
}
