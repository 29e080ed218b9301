//! Eq. 16-18 checked independently of the walking tests: contacts above the ground at
//! different heights and force distribution ratios that differ per axis (α_x ≠ α_y ≠ α_z),
//! so that a pendulum built with the wrong ratio on any axis — α_z for the height, or α_x
//! for the representative point — is caught.

mod common;
use common::PlanText;
use multicontact_com::{Generator, Params, StepInput};

#[test]
fn representative_point_and_pendulum_heights_use_the_ratio_of_their_own_axis() {
    // Standing on two contacts 0.25 m and 0.05 m high with per-axis ratios; the CoM at
    // 1.0 m. Eq. 17: u = Σ α_z p (x, y); eq. 18: ω_a = √(g / (z_G − Σ α_a p_z)), a = x, y.
    let (pl, pr) = ([0.10, 0.15, 0.25], [-0.05, -0.12, 0.05]);
    let (al, ar) = ([0.2, 0.6, 0.7], [0.8, 0.4, 0.3]);
    let mut p = PlanText::new(1.0);
    p.phase(4.0)
        .contact("left_foot", pl, format!("[{}, {}, {}]", al[0], al[1], al[2]))
        .contact("right_foot", pr, format!("[{}, {}, {}]", ar[0], ar[1], ar[2]));
    let params = Params::default();
    let mut g = Generator::new(params.clone(), p.plan()).unwrap();
    for _ in 0..200 {
        g.step(&StepInput::default()).unwrap();
    }
    let node = g.window_node(0);
    let u = [al[2] * pl[0] + ar[2] * pr[0], al[2] * pl[1] + ar[2] * pr[1]];
    let h = [
        1.0 - (al[0] * pl[2] + ar[0] * pr[2]),
        1.0 - (al[1] * pl[2] + ar[1] * pr[2]),
    ];
    for a in 0..2 {
        assert!(
            (node.u[a] - u[a]).abs() < 1e-12,
            "u[{a}] = {} vs {}",
            node.u[a],
            u[a]
        );
        let omega = (params.gravity / h[a]).sqrt();
        assert!(
            (node.omega[a] - omega).abs() < 1e-12,
            "ω[{a}] = {} vs {omega}",
            node.omega[a]
        );
    }
    // The two axes really differ (a swapped ratio would give the other value).
    assert!((node.omega[0] - node.omega[1]).abs() > 0.05);
    // Eq. 16 in the outputs: p̈ = ω²(p − u) with the generated ZMP, per axis, every cycle.
    for _ in 0..400 {
        let o = *g.step(&StepInput::default()).unwrap();
        for a in 0..2 {
            let want = o.omega[a] * o.omega[a] * (o.com[a] - o.zmp[a]);
            assert!((o.com_acc[a] - want).abs() < 1e-12);
        }
        // Standing still converges to the representative point of eq. 17.
        let _ = o;
    }
    let o = g.output();
    assert!(
        (o.com.x - u[0]).abs() < 1e-6 && (o.com.y - u[1]).abs() < 1e-6,
        "{:?} vs {u:?}",
        o.com
    );
}
