//! Short-term trajectory (eq. 23-26): pole placement and continuity under a jump of the
//! long-term reference.

use multicontact_com::generator::short_term::{extended_a, gain, Reference, ShortTermAxis};
use nalgebra::{Matrix3, Vector3};

/// Coefficients (c2, c1, c0) of det(zI − M) = z³ + c2 z² + c1 z + c0 (Faddeev–LeVerrier).
fn char_poly(m: &Matrix3<f64>) -> [f64; 3] {
    let c2 = -m.trace();
    let m2 = m * m;
    let c1 = 0.5 * (m.trace().powi(2) - m2.trace());
    let c0 = -m.determinant();
    [c2, c1, c0]
}

#[test]
fn closed_loop_eigenvalues_are_the_requested_poles() {
    let dt = 0.005;
    for &h in &[0.3, 0.55, 0.8, 1.2] {
        let omega = (9.8f64 / h).sqrt();
        let a = extended_a(omega, (omega * dt).exp());
        for poles in [[0.015, 0.985, 0.985], [0.0, 0.9, 0.95], [-0.2, 0.5, 0.99]] {
            let k = gain(&a, dt, poles).unwrap();
            let b = Vector3::new(0.0, 0.0, dt);
            let cl = a - b * k;
            let [l1, l2, l3] = poles;
            let want = [-(l1 + l2 + l3), l1 * l2 + l1 * l3 + l2 * l3, -l1 * l2 * l3];
            let got = char_poly(&cl);
            for i in 0..3 {
                assert!(
                    (got[i] - want[i]).abs() < 1e-9,
                    "h={h} poles={poles:?}: coefficient {i} {} vs {}",
                    got[i],
                    want[i]
                );
            }
        }
    }
}

#[test]
fn a_jump_of_the_long_term_reference_is_tracked_continuously() {
    let (dt, omega) = (0.005, (9.8f64 / 0.8).sqrt());
    let e = (omega * dt).exp();
    let poles = [0.015, 0.985, 0.985];
    let mut st = ShortTermAxis::new(0.0);
    // At rest at 0, then the long-term trajectory jumps to a standing state at 0.05 m.
    let r = Reference {
        x0: [0.05, 0.0],
        u: [0.05, 0.05],
        omega,
        e,
    };
    let mut prev = st.state;
    let mut max_dv = 0.0f64;
    for _ in 0..2000 {
        st.step(&r, dt, poles);
        max_dv = max_dv.max((st.state[1] - prev[1]).abs());
        assert!(
            (st.state[0] - prev[0]).abs() < 0.5 * dt,
            "position jump (faster than 0.5 m/s)"
        );
        prev = st.state;
    }
    // Continuous velocity: bounded acceleration (ω² · 5 cm · a few) per cycle.
    assert!(max_dv < omega * omega * 0.2 * dt, "velocity jump {max_dv}");
    // Converges onto the new reference.
    assert!(
        (st.state - Vector3::new(0.05, 0.0, 0.05)).norm() < 1e-6,
        "{:?}",
        st.state
    );
}
