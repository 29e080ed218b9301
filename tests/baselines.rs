//! The benchmark's baselines (`benches/baselines/`) are correct, so that `benches/cycle.rs`
//! compares working methods: Kajita preview control tracks the ZMP, the clarabel MPC keeps
//! its ZMP constraints and tracks, and the paper's product form of eq. 19-22 agrees with the
//! crate's `LongTerm` where the product form is accurate.

// The numeric kernels index several parallel fixed-size arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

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

/// Step reference (ΔT grid): rest at the origin, at t = 1 s the ZMP steps to (0.1, −0.05) m.
fn step_ref(k: i64) -> [f64; 2] {
    if k as f64 * DT >= 1.0 {
        [0.1, -0.05]
    } else {
        [0.0, 0.0]
    }
}

#[test]
fn preview_gains_are_those_of_the_riccati_solution() {
    let n = 320;
    let g = PreviewGains::new(n, DT, ZC, G, 1.0, 1e-6);
    assert_eq!(g.gp.len(), n);
    assert!(g.gi > 0.0 && g.gi.is_finite(), "G_i = {}", g.gi);
    assert_eq!(g.gp[0], -g.gi, "G_p(1) = −G_i");
    // P solves the DARE of the augmented system ...
    let (a, b, p) = (g.a_aug, g.b_aug, g.p_aug);
    let s = g.r + (b.transpose() * p * b)[0];
    let bpa = b.transpose() * p * a;
    let residual = g.q_aug + a.transpose() * p * a - bpa.transpose() * bpa / s - p;
    assert!(
        residual.abs().max() < 1e-9 * p.abs().max(),
        "DARE residual {:e}",
        residual.abs().max()
    );
    // ... and the closed loop Ã − B̃K̃ is stable.
    let k = bpa / s;
    let ac = a - b * k;
    let rho = ac
        .complex_eigenvalues()
        .iter()
        .fold(0.0f64, |m, e| m.max(e.norm()));
    assert!(rho < 1.0, "closed-loop spectral radius {rho}");
    assert!(
        (k[0] - g.gi).abs() < 1e-9 * g.gi,
        "K̃[0] = {} vs G_i = {}",
        k[0],
        g.gi
    );
    // The preview gains decay geometrically: 1.6 s of preview is enough (Kajita 2003, Fig. 5).
    let peak = g.gp.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(
        g.gp[n - 1].abs() < 1e-2 * peak,
        "G_p(N) = {} vs peak {peak}",
        g.gp[n - 1]
    );
    let tail_ratio = g.gp[n - 1] / g.gp[n - 2];
    assert!(
        tail_ratio > 0.0 && tail_ratio < 1.0,
        "G_p not decaying at the end ({tail_ratio})"
    );
    // Standing still over a constant reference r is an equilibrium (zero jerk, zero error
    // integral) only if G_x·[r, 0, 0] + Σ_j G_p(j) r = 0; with N finite the missing tail is
    // the geometric rest of G_p, Σ_{j>N} G_p(j) ≈ G_p(N) ρ/(1−ρ).
    let sum: f64 = g.gp.iter().sum();
    let tail = g.gp[n - 1] * tail_ratio / (1.0 - tail_ratio);
    let gap = sum + tail + g.gx[0];
    assert!(
        gap.abs() < 1e-3 * g.gx[0].abs(),
        "Σ G_p + tail = {}, G_x[0] = {}",
        sum + tail,
        g.gx[0]
    );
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
    assert!(
        worst_after < 0.01,
        "ZMP error after the transient {worst_after} m"
    );
    // Preview: the CoM starts moving before the ZMP step.
    assert!(
        moved_before > 1e-3,
        "CoM did not anticipate the step ({moved_before} m)"
    );
    for a in 0..2 {
        let x = pc.state(a);
        assert!(
            (x[0] - target[a]).abs() < 1e-3,
            "axis {a}: CoM {} m, target {} m",
            x[0],
            target[a]
        );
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
    assert!(
        (x - walk::zmp_ref((8.0 / DT) as i64)[0]).abs() < 0.25,
        "CoM {x} m is not walking along"
    );
}

/// MPC tests run on a coarser grid (ΔT = 20 ms, F = 25: a 0.5 s horizon) so that they stay
/// fast in debug builds; the QP code is the one the benchmark times at ΔT = 5 ms.
const MPC_DT: f64 = 0.02;
const MPC_F: usize = 25;
const MPC_WT: f64 = 100.0;

fn mpc_step_ref(k: i64) -> [f64; 2] {
    if k as f64 * MPC_DT >= 1.0 {
        [0.1, -0.05]
    } else {
        [0.0, 0.0]
    }
}

#[test]
fn mpc_satisfies_its_zmp_constraints_and_tracks_the_reference() {
    let f = MPC_F;
    let mut mpc = CondensedMpc::new(f, MPC_DT, ZC, G, 1e-6, MPC_WT, 0.1, [0.0, 0.0]);
    for i in 1..=f {
        mpc.set_reference(i, mpc_step_ref(i as i64));
    }
    let beta = mpc.bound();
    let tol = 1e-6;
    let mut worst_after = 0.0f64;
    let mut moved_before = 0.0f64;
    for k in 0..(3.0 / MPC_DT) as i64 {
        let zmp = mpc.step(mpc_step_ref(k + f as i64 + 1));
        // zmp is p_{k+1}.
        let r = mpc_step_ref(k + 1);
        for a in 0..2 {
            // The whole predicted ZMP of this cycle's QP keeps the band ...
            for (i, (p, w)) in mpc.last_prediction[a]
                .iter()
                .zip(&mpc.last_reference[a])
                .enumerate()
            {
                assert!(
                    (p - w).abs() <= beta + tol,
                    "cycle {k} axis {a} i {i}: predicted ZMP {p} vs ref {w}"
                );
            }
            // ... and so does the applied one.
            assert!(
                (zmp[a] - r[a]).abs() <= beta + tol,
                "cycle {k} axis {a}: ZMP {} vs ref {}",
                zmp[a],
                r[a]
            );
            let t = (k + 1) as f64 * MPC_DT;
            if t >= 2.0 {
                worst_after = worst_after.max((zmp[a] - r[a]).abs());
            }
            if t < 1.0 {
                moved_before = moved_before.max(mpc.state(a)[0].abs());
            }
        }
    }
    assert!(
        worst_after < 0.01,
        "MPC ZMP error after the transient {worst_after} m"
    );
    assert!(
        moved_before > 1e-3,
        "MPC CoM did not anticipate the step ({moved_before} m)"
    );
    let target = mpc_step_ref(1_000);
    for a in 0..2 {
        let x = mpc.state(a);
        assert!(
            (x[0] - target[a]).abs() < 1e-3,
            "axis {a}: CoM {} m, target {} m",
            x[0],
            target[a]
        );
        assert!(x[1].abs() < 1e-2, "axis {a}: CoM still moving at {} m/s", x[1]);
    }
}

#[test]
fn mpc_walks_along_the_walking_reference() {
    let f = MPC_F;
    // The benchmark's walk (0.8 s steps of 0.25 m, ±0.1 m sideways) on the MPC's grid.
    let walk_ref = |k: i64| walk::zmp_ref((k as f64 * MPC_DT / DT).round() as i64);
    let mut mpc = CondensedMpc::new(f, MPC_DT, ZC, G, 1e-6, MPC_WT, 0.1, [0.0, 0.0]);
    for i in 1..=f {
        mpc.set_reference(i, walk_ref(i as i64));
    }
    let cycles = (4.0 / MPC_DT) as i64;
    let mut sq = [0.0; 2];
    let mut cnt = 0.0;
    for k in 0..cycles {
        let zmp = mpc.step(walk_ref(k + f as i64 + 1));
        let r = walk_ref(k + 1);
        for a in 0..2 {
            assert!(
                (zmp[a] - r[a]).abs() <= mpc.bound() + 1e-6,
                "cycle {k} axis {a}: ZMP {} vs ref {}",
                zmp[a],
                r[a]
            );
            if (k + 1) as f64 * MPC_DT >= 1.6 {
                sq[a] += (zmp[a] - r[a]).powi(2);
            }
        }
        if (k + 1) as f64 * MPC_DT >= 1.6 {
            cnt += 1.0;
        }
    }
    for a in 0..2 {
        let rms = (sq[a] / cnt).sqrt();
        assert!(rms < 0.06, "axis {a}: RMS ZMP error {rms} m while walking");
    }
    let x = mpc.state(0)[0];
    let end = walk_ref(cycles)[0];
    assert!(
        x > end - 0.25 && x < end + 0.25,
        "CoM {x} m is not walking along (ZMP ref {end} m)"
    );
    assert!(mpc.state(1)[0].abs() < 0.1, "lateral CoM {} m", mpc.state(1)[0]);
}

#[test]
fn mpc_constraints_are_active_on_a_large_step() {
    // A 0.5 m ZMP jump with only a ±0.1 m band: the optimum wants the ZMP outside the band,
    // so the solver has real inequality constraints to handle.
    let f = MPC_F;
    let jump = |k: i64| {
        if k as f64 * MPC_DT >= 1.0 {
            [0.5, 0.0]
        } else {
            [0.0, 0.0]
        }
    };
    let mut mpc = CondensedMpc::new(f, MPC_DT, ZC, G, 1e-6, MPC_WT, 0.1, [0.0, 0.0]);
    for i in 1..=f {
        mpc.set_reference(i, jump(i as i64));
    }
    let mut active = 0;
    for k in 0..(2.0 / MPC_DT) as i64 {
        let zmp = mpc.step(jump(k + f as i64 + 1));
        let r = jump(k + 1);
        assert!(
            (zmp[0] - r[0]).abs() <= 0.1 + 1e-6,
            "cycle {k}: ZMP {} vs ref {}",
            zmp[0],
            r[0]
        );
        if mpc.last_prediction[0]
            .iter()
            .zip(&mpc.last_reference[0])
            .any(|(p, w)| (p - w).abs() > 0.1 - 1e-4)
        {
            active += 1;
        }
    }
    assert!(active >= 5, "band active in only {active} cycles");
    assert!(
        (mpc.state(0)[0] - 0.5).abs() < 0.05,
        "CoM {} m after the jump",
        mpc.state(0)[0]
    );
}

#[test]
fn mpc_on_the_bench_grid_with_a_measured_state() {
    // What the benchmark runs: ΔT = 5 ms, the walk, the state measured from a
    // preview-controlled robot (here a few cycles at F = 40 around a step change).
    let f = 40;
    let n = 320;
    let mut robot = PreviewControl::new(PreviewGains::new(n, DT, ZC, G, 1.0, 1e-6), [0.0, 0.0]);
    let mut mpc = CondensedMpc::new(f, DT, ZC, G, 1e-6, MPC_WT, 0.1, [0.0, 0.0]);
    for j in 0..=n {
        robot.set_reference(j, walk::zmp_ref(j as i64));
    }
    let k0 = 300i64; // 1.5 s: the step at 1.6 s is inside the horizon
    for k in 0..k0 {
        robot.step(walk::zmp_ref(k + n as i64 + 1));
    }
    for i in 1..=f {
        mpc.set_reference(i, walk::zmp_ref(k0 + i as i64));
    }
    for k in k0..k0 + 40 {
        for a in 0..2 {
            mpc.set_state(a, robot.state(a));
        }
        mpc.step(walk::zmp_ref(k + f as i64 + 1));
        for a in 0..2 {
            for (p, w) in mpc.last_prediction[a].iter().zip(&mpc.last_reference[a]) {
                assert!(
                    (p - w).abs() <= 0.1 + 1e-6,
                    "cycle {k} axis {a}: predicted ZMP {p} vs ref {w}"
                );
            }
            assert!(mpc.last_iterations[a] > 0 && mpc.last_iterations[a] < 50);
        }
        robot.step(walk::zmp_ref(k + n as i64 + 1));
    }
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
        assert!(
            (a.e0[ax] - b.e0[ax]).abs() < 1e-14,
            "{what}: e0 {} vs {}",
            a.e0[ax],
            b.e0[ax]
        );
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
    let rest = NodeDynamics {
        u: [0.3, -0.1],
        omega: [(G / ZC).sqrt(), (G / ZC).sqrt()],
    };
    let s = ProductForm::new(f, DT, rest).solve();
    for a in 0..2 {
        assert!(
            (s.x0[a][0] - rest.u[a]).abs() < 1e-12 && s.x0[a][1].abs() < 1e-11,
            "rest: {:?}",
            s.x0[a]
        );
    }
}
