//! The benchmark's baselines (`benches/baselines/`) are correct, so that `benches/cycle.rs`
//! compares working methods: Kajita preview control tracks the ZMP, the clarabel MPC keeps
//! its ZMP constraints and tracks, and the paper's product form of eq. 19-22 agrees with the
//! crate's `LongTerm` where the product form is accurate.

#[path = "../benches/baselines/mpc_clarabel.rs"]
mod mpc_clarabel;
#[path = "../benches/baselines/preview_control.rs"]
mod preview_control;
#[path = "../benches/baselines/product_form.rs"]
mod product_form;
#[path = "../benches/baselines/walk.rs"]
mod walk;

use mpc_clarabel::CondensedMpc;
use multicontact_com::generator::long_term::{LongTerm, LongTermState, NodeDynamics};
use preview_control::{PreviewControl, PreviewGains};
use product_form::ProductForm;
use walk::{DT, G, ZC};

/// Step reference: rest at the origin, at t = 1 s the ZMP steps to (0.1, −0.05) m.
fn step_ref(k: i64) -> [f64; 2] {
    if k as f64 * DT >= 1.0 { [0.1, -0.05] } else { [0.0, 0.0] }
}

#[test]
fn preview_gains_solve_the_riccati_equation() {
    let g = PreviewGains::new(320, DT, ZC, G, 1.0, 1e-6);
    assert_eq!(g.gp.len(), 320);
    assert!(g.gi > 0.0 && g.gi.is_finite(), "G_i = {}", g.gi);
    // The preview gains decay: the far future matters little (1.6 s preview is enough).
    let first = g.gp[0].abs();
    assert!(g.gp[319].abs() < 1e-3 * first, "G_p(N) = {} vs G_p(1) = {}", g.gp[319], g.gp[0]);
    // Static consistency: for a constant reference r held forever, the CoM rests over it;
    // the steady-state jerk is zero, so G_x [r, 0, 0] + Σ G_p r = 0 (the integral term is 0
    // at rest): Σ_j G_p(j) ≈ −G_x[0].
    let sum: f64 = g.gp.iter().sum();
    assert!((sum + g.gx[0]).abs() < 1e-6 * g.gx[0].abs(), "Σ G_p = {sum}, G_x[0] = {}", g.gx[0]);
}

#[test]
fn preview_control_tracks_a_step_zmp_reference() {
    let n = 320;
    let mut pc = PreviewControl::new(PreviewGains::new(n, DT, ZC, G, 1.0, 1e-6), [0.0, 0.0]);
    for j in 0..=n {
        pc.set_reference(j, step_ref(j as i64));
    }
    let target = step_ref(1_000);
    let mut worst_after = 0.0f64;
    let mut moved_before = 0.0f64;
    for k in 0..(5.0 / DT) as i64 {
        let zmp = pc.step(step_ref(k + n as i64 + 1));
        let t = k as f64 * DT;
        let r = step_ref(k);
        for a in 0..2 {
            let err = (zmp[a] - r[a]).abs();
            if t >= 2.0 {
                worst_after = worst_after.max(err);
            }
            if t < 1.0 {
                moved_before = moved_before.max(pc.state(a)[0].abs());
            }
        }
    }
    assert!(worst_after < 0.01, "ZMP error after the transient {worst_after} m");
    // Preview: the CoM starts moving before the ZMP step.
    assert!(moved_before > 1e-3, "CoM did not anticipate the step ({moved_before} m)");
    for a in 0..2 {
        let x = pc.state(a);
        assert!((x[0] - target[a]).abs() < 1e-3, "axis {a}: CoM {} m, target {} m", x[0], target[a]);
        assert!(x[1].abs() < 1e-2, "axis {a}: CoM still moving at {} m/s", x[1]);
    }
}

#[test]
fn preview_control_follows_the_walking_reference() {
    let n = 320;
    let mut pc = PreviewControl::new(PreviewGains::new(n, DT, ZC, G, 1.0, 1e-6), [0.0, 0.0]);
    for j in 0..=n {
        pc.set_reference(j, walk::zmp_ref(j as i64));
    }
    let mut sq = [0.0; 2];
    let mut cnt = 0.0;
    for k in 0..(8.0 / DT) as i64 {
        let zmp = pc.step(walk::zmp_ref(k + n as i64 + 1));
        let r = walk::zmp_ref(k);
        if k as f64 * DT > 2.0 {
            for a in 0..2 {
                sq[a] += (zmp[a] - r[a]).powi(2);
            }
            cnt += 1.0;
        }
    }
    for a in 0..2 {
        let rms = (sq[a] / cnt).sqrt();
        assert!(rms < 0.03, "axis {a}: RMS ZMP error {rms} m while walking");
    }
    let x = pc.state(0)[0];
    assert!((x - walk::zmp_ref((8.0 / DT) as i64)[0]).abs() < 0.25, "CoM {x} m is not walking along");
}

#[test]
fn mpc_satisfies_its_zmp_constraints_and_tracks_the_reference() {
    let f = 80;
    let mut mpc = CondensedMpc::new(f, DT, ZC, G, 1e-6, 0.1, [0.0, 0.0]);
    for i in 1..=f {
        mpc.set_reference(i, step_ref(i as i64));
    }
    let beta = mpc.bound();
    let tol = 1e-6;
    let mut worst_after = 0.0f64;
    let mut moved_before = 0.0f64;
    for k in 0..(3.0 / DT) as i64 {
        let zmp = mpc.step(step_ref(k + f as i64 + 1));
        // zmp is p_{k+1}.
        let r = step_ref(k + 1);
        for a in 0..2 {
            // The whole predicted ZMP of this cycle's QP keeps the band.
            for (i, (p, w)) in mpc.last_prediction[a].iter().zip(&mpc.last_reference[a]).enumerate() {
                assert!((p - w).abs() <= beta + tol, "cycle {k} axis {a} i {i}: predicted ZMP {p} vs ref {w}");
            }
            // So does the applied one.
            assert!((zmp[a] - r[a]).abs() <= beta + tol, "cycle {k} axis {a}: ZMP {} vs ref {}", zmp[a], r[a]);
            let t = (k + 1) as f64 * DT;
            if t >= 2.0 {
                worst_after = worst_after.max((zmp[a] - r[a]).abs());
            }
            if t < 1.0 {
                moved_before = moved_before.max(mpc.state(a)[0].abs());
            }
        }
    }
    assert!(worst_after < 0.01, "MPC ZMP error after the transient {worst_after} m");
    assert!(moved_before > 1e-3, "MPC CoM did not anticipate the step ({moved_before} m)");
    let target = step_ref(1_000);
    for a in 0..2 {
        let x = mpc.state(a);
        assert!((x[0] - target[a]).abs() < 5e-3, "axis {a}: CoM {} m, target {} m", x[0], target[a]);
    }
}

#[test]
fn mpc_constraints_are_active_on_a_large_step() {
    // A 0.5 m ZMP jump with only a ±0.1 m band: the unconstrained optimum would leave the
    // band (anticipation), so the solver has real inequality constraints to handle.
    let f = 80;
    let jump = |k: i64| if k as f64 * DT >= 0.5 { [0.5, 0.0] } else { [0.0, 0.0] };
    let mut mpc = CondensedMpc::new(f, DT, ZC, G, 1e-6, 0.1, [0.0, 0.0]);
    for i in 1..=f {
        mpc.set_reference(i, jump(i as i64));
    }
    let mut active = 0;
    for k in 0..(1.5 / DT) as i64 {
        let zmp = mpc.step(jump(k + f as i64 + 1));
        let r = jump(k + 1);
        assert!((zmp[0] - r[0]).abs() <= 0.1 + 1e-6, "cycle {k}: ZMP {} vs ref {}", zmp[0], r[0]);
        if mpc.last_prediction[0].iter().zip(&mpc.last_reference[0]).any(|(p, w)| (p - w).abs() > 0.1 - 1e-4) {
            active += 1;
        }
    }
    assert!(active > 10, "band active in only {active} cycles");
}

fn assert_same(a: &LongTermState, b: &LongTermState, tol: f64, what: &str) {
    for ax in 0..2 {
        for i in 0..2 {
            let (p, q) = (a.x0[ax][i], b.x0[ax][i]);
            assert!((p - q).abs() < tol, "{what}: x0[{ax}][{i}] {p} vs {q}");
            let (p, q) = (a.x1[ax][i], b.x1[ax][i]);
            assert!((p - q).abs() < tol, "{what}: x1[{ax}][{i}] {p} vs {q}");
        }
        assert_eq!(a.u0[ax], b.u0[ax], "{what}: u0");
        assert_eq!(a.u1[ax], b.u1[ax], "{what}: u1");
        assert_eq!(a.omega0[ax], b.omega0[ax], "{what}: omega0");
        assert!((a.e0[ax] - b.e0[ax]).abs() < 1e-14, "{what}: e0 {} vs {}", a.e0[ax], b.e0[ax]);
    }
}

#[test]
fn product_form_agrees_with_long_term_at_f80() {
    let f = 80usize;
    let init = walk::node(0);
    let mut lt = LongTerm::new(f, DT, init);
    let mut pf = ProductForm::new(f, DT, init);
    // Fill the window with the walk (moving and changing height), then slide it.
    let start = 150i64;
    for i in -(f as isize)..=f as isize {
        let d = walk::node(start + i as i64);
        lt.set_node(i, d);
        pf.set_node(i, d);
    }
    assert_same(&lt.solve(), &pf.solve(), 1e-9, "filled window");
    for c in 1..=600i64 {
        let d = walk::node(start + f as i64 + c);
        lt.push(d);
        pf.push(d);
        let (a, b) = (lt.solve(), pf.solve());
        assert_same(&a, &b, 1e-9, &format!("after {c} pushes"));
    }
    // And on a standing window with a constant ZMP the answer is exact: x = u, ẋ = 0.
    let rest = NodeDynamics { u: [0.3, -0.1], omega: [(G / ZC).sqrt(), (G / ZC).sqrt()] };
    let s = ProductForm::new(f, DT, rest).solve();
    for a in 0..2 {
        assert!((s.x0[a][0] - rest.u[a]).abs() < 1e-12 && s.x0[a][1].abs() < 1e-11, "rest: {:?}", s.x0[a]);
    }
}
