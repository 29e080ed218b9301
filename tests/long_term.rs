//! Long-term trajectory (eq. 17-22): accuracy of the stable two-sweep formulation against
//! an independent oracle, the §III-D preview-time table (eq. 28) and Fig. 6.

mod common;

use multicontact_com::generator::long_term::{LongTerm, NodeDynamics};
use multicontact_com::generator::short_term::{Reference, ShortTermAxis};

const G: f64 = 9.8;

/// Independent oracle: the same discrete system (ZOH u, piecewise-constant ω) written as
/// the tridiagonal velocity-continuity system over the node positions, solved by the Thomas
/// algorithm. The matrix is symmetric and diagonally dominant, so this is backward stable.
/// Returns (x, ẋ) at window index `at`.
fn oracle(u: &[f64], omega: &[f64], dt: f64, at: usize) -> (f64, f64) {
    let n = u.len() - 1; // nodes 0..=n, intervals 0..n
    let w: Vec<f64> = (0..n).map(|i| omega[i] / (omega[i] * dt).sinh()).collect(); // ω/s
    let c: Vec<f64> = (0..n).map(|i| (omega[i] * dt).cosh()).collect();
    let cm1: Vec<f64> = (0..n)
        .map(|i| 2.0 * (0.5 * omega[i] * dt).sinh().powi(2))
        .collect(); // c − 1
    let m = n - 1; // unknowns x_1..x_{n−1}
    let (mut a, mut b, mut cc, mut d) = (vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    for j in 1..n {
        let r = j - 1;
        a[r] = -w[j - 1];
        b[r] = w[j - 1] * c[j - 1] + w[j] * c[j];
        cc[r] = -w[j];
        d[r] = u[j - 1] * w[j - 1] * cm1[j - 1] + u[j] * w[j] * cm1[j];
    }
    d[0] -= a[0] * u[0];
    d[m - 1] -= cc[m - 1] * u[n];
    for r in 1..m {
        let k = a[r] / b[r - 1];
        b[r] -= k * cc[r - 1];
        d[r] -= k * d[r - 1];
    }
    let mut x = vec![0.0; n + 1];
    x[0] = u[0];
    x[n] = u[n];
    x[m] = d[m - 1] / b[m - 1];
    for r in (0..m - 1).rev() {
        x[r + 1] = (d[r] - cc[r] * x[r + 2]) / b[r];
    }
    let i = at;
    let v = omega[i] * (x[i + 1] - u[i] - c[i] * (x[i] - u[i])) / (omega[i] * dt).sinh();
    (x[i], v)
}

/// A walking-like ZMP profile (steps of ±0.1 m in y, 0.25 m forward in x) with heights
/// varying smoothly between `h0` and `h1`.
fn profile(f: usize, dt: f64, h0: f64, h1: f64, seed: u64) -> Vec<NodeDynamics> {
    let mut rng = common::rng(seed);
    let n = 2 * f + 1;
    let mut out = Vec::with_capacity(n);
    let step = 0.6 + 0.6 * rng.f64();
    let phase = rng.f64();
    for k in 0..n {
        let t = k as f64 * dt;
        let s = ((t / step) + phase).floor();
        let ux = 0.25 * s + 0.02 * (rng.f64() - 0.5);
        let uy = if s as i64 % 2 == 0 { 0.1 } else { -0.1 };
        let hx = h0 + (h1 - h0) * (0.5 - 0.5 * (t * 1.3).cos());
        let hy = hx + 0.01 * (t * 2.1).sin();
        out.push(NodeDynamics {
            u: [ux, uy],
            omega: [(G / hx).sqrt(), (G / hy).sqrt()],
        });
    }
    out
}

fn window(f: usize, dt: f64, nodes: &[NodeDynamics]) -> LongTerm {
    let mut lt = LongTerm::new(f, dt, nodes[0]);
    for (k, d) in nodes.iter().enumerate() {
        lt.set_node(k as isize - f as isize, *d);
    }
    lt
}

#[test]
fn matches_oracle_for_long_windows_and_all_heights() {
    let dt = 0.005;
    let mut worst = 0.0f64;
    for &f in &[40usize, 160, 320, 640, 1280, 2560] {
        for (seed, &(h0, h1)) in [(0.3, 0.3), (1.2, 1.2), (0.3, 1.2), (0.8, 0.6), (1.0, 0.4)]
            .iter()
            .enumerate()
        {
            let nodes = profile(f, dt, h0, h1, seed as u64 + 7 * f as u64);
            let sol = window(f, dt, &nodes).solve();
            for a in 0..2 {
                let u: Vec<f64> = nodes.iter().map(|d| d.u[a]).collect();
                let om: Vec<f64> = nodes.iter().map(|d| d.omega[a]).collect();
                let (x, v) = oracle(&u, &om, dt, f);
                let (x1, _) = oracle(&u, &om, dt, f + 1);
                let ex = (sol.x0[a][0] - x).abs();
                let ev = (sol.x0[a][1] - v).abs();
                let e1 = (sol.x1[a][0] - x1).abs();
                worst = worst.max(ex).max(e1);
                assert!(
                    ex < 1e-9 && e1 < 1e-9,
                    "F={f} h={h0}..{h1} axis {a}: CoM error {ex:e} / {e1:e} m"
                );
                assert!(
                    ev < 1e-8,
                    "F={f} h={h0}..{h1} axis {a}: velocity error {ev:e} m/s"
                );
            }
        }
    }
    eprintln!("worst CoM error against the oracle: {worst:e} m");
}

/// The product form of eq. 20-21 as written in the paper (cached A_k), for comparison.
fn product_form(nodes: &[NodeDynamics], dt: f64, a: usize, f: usize) -> f64 {
    let n = nodes.len() - 1;
    // Φ(F, P) and b by forward accumulation: state = Φ x_P + b.
    let mut phi = [[1.0, 0.0], [0.0, 1.0]];
    let mut b = [0.0, 0.0];
    let mut phi_mid = phi;
    let mut b_mid = b;
    for (k, d) in nodes.iter().enumerate().take(n) {
        let (om, u) = (d.omega[a], d.u[a]);
        let (c, s) = ((om * dt).cosh(), (om * dt).sinh());
        let am = [[c, s / om], [om * s, c]];
        let bm = [1.0 - c, -om * s];
        let mul = |m: [[f64; 2]; 2], v: [f64; 2]| {
            [m[0][0] * v[0] + m[0][1] * v[1], m[1][0] * v[0] + m[1][1] * v[1]]
        };
        let p0 = mul(am, [phi[0][0], phi[1][0]]);
        let p1 = mul(am, [phi[0][1], phi[1][1]]);
        phi = [[p0[0], p1[0]], [p0[1], p1[1]]];
        let bb = mul(am, b);
        b = [bb[0] + bm[0] * u, bb[1] + bm[1] * u];
        if k + 1 == f {
            phi_mid = phi;
            b_mid = b;
        }
    }
    let (xp, xf) = (nodes[0].u[a], nodes[n].u[a]);
    // eq. 21: ẋ_P from x_F = a11 x_P + a12 ẋ_P + b1.
    let vp = (xf - phi[0][0] * xp - b[0]) / phi[0][1];
    phi_mid[0][0] * xp + phi_mid[0][1] * vp + b_mid[0]
}

#[test]
fn agrees_with_paper_product_form_where_that_is_accurate() {
    let dt = 0.005;
    let f = 80;
    let nodes = profile(f, dt, 0.8, 0.7, 3);
    let sol = window(f, dt, &nodes).solve();
    for a in 0..2 {
        let x = product_form(&nodes, dt, a, f);
        assert!(
            (sol.x0[a][0] - x).abs() < 1e-10,
            "axis {a}: {} vs {}",
            sol.x0[a][0],
            x
        );
    }
}

#[test]
// `!(e < tol)` on purpose: a NaN/inf product form also counts as inaccurate.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn product_form_loses_accuracy_at_long_windows_but_ours_does_not() {
    // The motivation of the stable formulation: at F = 1280 the product form is far off.
    let dt = 0.005;
    let f = 1280;
    let nodes = profile(f, dt, 0.5, 0.5, 11);
    let sol = window(f, dt, &nodes).solve();
    let u: Vec<f64> = nodes.iter().map(|d| d.u[0]).collect();
    let om: Vec<f64> = nodes.iter().map(|d| d.omega[0]).collect();
    let (x, _) = oracle(&u, &om, dt, f);
    let naive = product_form(&nodes, dt, 0, f);
    assert!((sol.x0[0][0] - x).abs() < 1e-9);
    assert!(
        !((naive - x).abs() < 1e-6),
        "product form error {:e} unexpectedly small",
        (naive - x).abs()
    );
}

/// Eq. 28: CoM error ratio of the symmetric boundary motion (= 1/cosh(ωT_p)).
fn eq28(omega: f64, tp: f64) -> f64 {
    let a = omega * tp;
    a.cosh() - a.sinh() * (2.0 * a).sinh() / (1.0 + (2.0 * a).cosh())
}

/// Smallest preview time on the 1 ms grid with ratio < 0.01.
fn smallest_preview(ratio: impl Fn(usize) -> f64) -> f64 {
    let k = (1..5000)
        .find(|&k| ratio(k) < 0.01)
        .expect("ratio never below 0.01");
    k as f64 * 0.001
}

#[test]
fn section_3d_preview_time_table_from_eq28_and_from_the_generator() {
    let table = [(0.4, 1.071), (0.6, 1.311), (0.8, 1.514), (1.0, 1.693)];
    for (h, expected) in table {
        let omega = (G / h).sqrt();
        let t28 = smallest_preview(|k| eq28(omega, k as f64 * 0.001));
        assert!(
            (t28 - expected).abs() < 1e-9,
            "h={h}: eq. 28 gives {t28} s, paper {expected} s"
        );
        // The generator's long-term solver on a 1 ms grid, Fig. 6 setting: u = 0 except
        // x_P = x_F = A (symmetric boundary); the CoM at 0 s over A is the error ratio.
        let dt = 0.001;
        let amp = 0.5;
        let ratio_gen = |f: usize| {
            let mut nodes = vec![
                NodeDynamics {
                    u: [0.0, 0.0],
                    omega: [omega, omega]
                };
                2 * f + 1
            ];
            nodes[0].u = [amp, amp];
            nodes[2 * f].u = [amp, amp];
            let sol = window(f, dt, &nodes).solve();
            sol.x0[0][0].abs() / amp
        };
        let tgen = smallest_preview(ratio_gen);
        assert!(
            (tgen - expected).abs() <= 0.001 + 1e-9,
            "h={h}: generator gives {tgen} s, paper {expected} s"
        );
    }
}

#[test]
fn fig6_boundary_zmp_gives_generated_zmp_below_1cm_at_0s() {
    // ZMP only at the window boundaries (−a at −1.6 s → ±a at +1.6 s), 0 elsewhere,
    // height 0.8 m, T_p = 1.6 s. A robot at rest at the origin runs one short-term cycle:
    // the generated ZMP and the long-term CoM at 0 s stay below 1 cm.
    let (dt, f) = (0.005, 320);
    let omega = (G / 0.8).sqrt();
    let e = (omega * dt).exp();
    for a in [0.1, 0.3, 0.5, 0.7] {
        for sign in [1.0, -1.0] {
            let mut nodes = vec![
                NodeDynamics {
                    u: [0.0, 0.0],
                    omega: [omega, omega]
                };
                2 * f + 1
            ];
            nodes[0].u = [-a, -a];
            nodes[2 * f].u = [sign * a, sign * a];
            let sol = window(f, dt, &nodes).solve();
            assert!(
                sol.x0[0][0].abs() < 0.01,
                "a={a} sign={sign}: long-term CoM at 0 s {}",
                sol.x0[0][0]
            );
            let mut st = ShortTermAxis::new(0.0);
            let r = Reference {
                x0: sol.x0[0],
                u: [0.0, 0.0],
                omega,
                e,
            };
            st.step(&r, dt, [0.015, 0.985, 0.985]);
            assert!(
                st.state[2].abs() < 0.01,
                "a={a} sign={sign}: generated ZMP {}",
                st.state[2]
            );
        }
    }
}
