//! Time per control cycle (ΔT = 5 ms) against the preview steps F, side by side with the
//! baselines (paper Fig. 5). Run with `cargo bench --bench cycle`; `.ci/bench` runs it and
//! writes the table of BENCHMARKS.md.
//!
//! Groups (criterion ids `cycle/<method>/<F>`):
//! * `generator`: one full `Generator::step` of the crate (plan sample at the window front,
//!   long-term trajectory of both axes, short-term tracking of both axes, CoM height, limb
//!   wrenches with the feasibility check, and the feasible-ZMP QP in the cycles where that
//!   check fails) on the bundled walk (`Plan::default_plan`).
//! * `long_term`: the core of the cycle alone, `LongTerm::push` + `LongTerm::solve` (both axes).
//! * `product_form`: the paper's straightforward eq. 19-22 with cached A_k (both axes),
//!   `benches/baselines/product_form.rs`.
//! * `preview_control`: Kajita's LTI preview control with precomputed gains, both axes
//!   (`benches/baselines/preview_control.rs`).
//! * `mpc_clarabel`: condensed linear MPC over the same horizon solved by clarabel, both axes
//!   (`benches/baselines/mpc_clarabel.rs`); F = 640 only if one cycle takes < 2 s.
//!
//! The baselines are checked for correctness by `tests/baselines.rs`.

// The numeric kernels index several parallel fixed-size arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

#[path = "baselines/mpc_clarabel.rs"]
mod mpc_clarabel;
#[path = "baselines/preview_control.rs"]
mod preview_control;
#[path = "baselines/product_form.rs"]
mod product_form;
#[path = "baselines/walk.rs"]
mod walk;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode};
use mpc_clarabel::CondensedMpc;
use multicontact_com::generator::distribution::QpStatus;
use multicontact_com::generator::long_term::{LongTerm, NodeDynamics};
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Generator, StepInput};
use preview_control::{PreviewControl, PreviewGains};
use product_form::ProductForm;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Preview steps F of the table.
const FS: [usize; 6] = [40, 80, 160, 320, 640, 1280];
/// MPC horizons always measured; 640 is added when one cycle takes less than [`MPC_LIMIT`].
const MPC_FS: [usize; 4] = [40, 80, 160, 320];
/// Largest time per cycle for which the MPC is still benchmarked.
const MPC_LIMIT: Duration = Duration::from_secs(2);
/// Jerk weight of the LTI baselines (Kajita 2003: R = 1e-6 with Q_e = 1).
const R: f64 = 1e-6;
/// Terminal DCM weight of the MPC (see `mpc_clarabel.rs`).
const WT: f64 = 100.0;
/// ZMP band of the MPC [m].
const BAND: f64 = 0.1;
/// Length of the precomputed input tables (cyclic) [cycles].
const TABLE: usize = 1 << 14;

fn fast_group<'a>(
    c: &'a mut Criterion,
    name: &str,
) -> criterion::BenchmarkGroup<'a, criterion::measurement::WallTime> {
    let mut g = c.benchmark_group(name);
    g.sample_size(40)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_millis(1500));
    g
}

/// `cycle/generator/F`: the crate's full control cycle on the bundled walk.
fn generator(c: &mut Criterion) {
    let plan = Plan::default_plan();
    let plan_end: f64 = plan.phases.iter().map(|p| p.duration).sum();
    let mut g = fast_group(c, "cycle/generator");
    for f in FS {
        let params = Params {
            preview_steps: f,
            ..Params::default()
        };
        let dt = params.dt;
        let mut gn = Generator::new(params, plan.clone()).expect("generator on the bundled walk");
        let input = StepInput::default();
        // Warm up past the initial standing phase, then step through the walk; near its end
        // start over from the warmed-up copy (outside the timed region).
        for _ in 0..(2.0 / dt) as usize {
            gn.step(&input).expect("step");
        }
        let warm = gn.clone();
        let last = ((plan_end - 1.0) / dt) as u64;
        // How often the feasible-ZMP QP runs on this walk (untimed pass; .ci/bench reports it).
        let mut probe = warm.clone();
        let (mut cycles, mut qp) = (0u64, 0u64);
        while probe.output().cycle < last {
            qp += (probe.step(&input).expect("step").qp_status != QpStatus::NotNeeded) as u64;
            cycles += 1;
        }
        println!(
            "generator/{f}: QP ran in {qp} of {cycles} cycles ({:.1} %)",
            100.0 * qp as f64 / cycles.max(1) as f64
        );
        g.bench_function(BenchmarkId::from_parameter(f), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                let mut left = iters;
                while left > 0 {
                    let room = last.saturating_sub(gn.output().cycle).max(1);
                    let n = left.min(room);
                    let t0 = Instant::now();
                    for _ in 0..n {
                        black_box(gn.step(black_box(&input)).expect("step"));
                    }
                    total += t0.elapsed();
                    left -= n;
                    if gn.output().cycle >= last {
                        gn = warm.clone();
                    }
                }
                total
            })
        });
    }
    g.finish();
}

/// Window nodes of the synthetic walk (varying height), cyclic.
fn node_table() -> Vec<NodeDynamics> {
    (0..TABLE as i64).map(walk::node).collect()
}

/// `cycle/long_term/F`: `LongTerm::push` + `solve`, both axes.
fn long_term(c: &mut Criterion) {
    let nodes = node_table();
    let mut g = fast_group(c, "cycle/long_term");
    for f in FS {
        let mut lt = LongTerm::new(f, walk::DT, nodes[0]);
        for i in 0..=2 * f {
            lt.set_node(i as isize - f as isize, nodes[i]);
        }
        let mut k = 2 * f + 1;
        g.bench_function(BenchmarkId::from_parameter(f), |b| {
            b.iter(|| {
                lt.push(nodes[k % TABLE]);
                k += 1;
                black_box(lt.solve())
            })
        });
    }
    g.finish();
}

/// `cycle/product_form/F`: the paper's eq. 19-22 with cached A_k, both axes.
fn product_form(c: &mut Criterion) {
    let nodes = node_table();
    let mut g = fast_group(c, "cycle/product_form");
    for f in FS {
        let mut pf = ProductForm::new(f, walk::DT, nodes[0]);
        for i in 0..=2 * f {
            pf.set_node(i as isize - f as isize, nodes[i]);
        }
        let mut k = 2 * f + 1;
        g.bench_function(BenchmarkId::from_parameter(f), |b| {
            b.iter(|| {
                pf.push(nodes[k % TABLE]);
                k += 1;
                black_box(pf.solve())
            })
        });
    }
    g.finish();
}

/// `cycle/preview_control/F`: Kajita preview control, N = F, both axes.
fn preview_control(c: &mut Criterion) {
    let refs: Vec<[f64; 2]> = (0..TABLE as i64).map(walk::zmp_ref).collect();
    let mut g = fast_group(c, "cycle/preview_control");
    for f in FS {
        let gains = PreviewGains::new(f, walk::DT, walk::ZC, walk::G, 1.0, R);
        eprintln!(
            "preview_control/{f}: DARE converged in {} iterations",
            gains.dare_iterations
        );
        let mut pc = PreviewControl::new(gains, [0.0, 0.0]);
        for j in 0..=f {
            pc.set_reference(j, refs[j]);
        }
        let mut k = f + 1;
        g.bench_function(BenchmarkId::from_parameter(f), |b| {
            b.iter(|| {
                let z = pc.step(refs[k % TABLE]);
                k += 1;
                black_box(z)
            })
        });
    }
    g.finish();
}

/// Measured CoM states for the MPC: a preview-controlled robot on the same walk. The MPC's
/// own receding-horizon loop is not stable on this walk at F = 40 (a 0.2 s horizon against
/// 0.8 s steps), so every method sees the same bounded states.
struct Robot {
    refs: Vec<[f64; 2]>,
    states: Vec<[[f64; 3]; 2]>,
}

impl Robot {
    const START: usize = 200; // 1 s: the first step is in every horizon
    const LEN: usize = 2400; // 12 s of walking

    fn new() -> Self {
        let n = 320;
        let total = Self::START + Self::LEN + 1280 + 2;
        let refs: Vec<[f64; 2]> = (0..total as i64).map(walk::zmp_ref).collect();
        let mut pc = PreviewControl::new(
            PreviewGains::new(n, walk::DT, walk::ZC, walk::G, 1.0, R),
            [0.0, 0.0],
        );
        for j in 0..=n {
            pc.set_reference(j, refs[j]);
        }
        let mut states = Vec::with_capacity(Self::START + Self::LEN);
        for k in 0..Self::START + Self::LEN {
            states.push([pc.state(0), pc.state(1)]);
            pc.step(walk::zmp_ref((k + n + 1) as i64));
        }
        Robot { refs, states }
    }

    /// MPC positioned at cycle START: reference window p_ref,START+1..=START+F.
    fn mpc(&self, f: usize) -> CondensedMpc {
        let mut m = CondensedMpc::new(f, walk::DT, walk::ZC, walk::G, R, WT, BAND, [0.0, 0.0]);
        for i in 1..=f {
            m.set_reference(i, self.refs[Self::START + i]);
        }
        m
    }

    /// One MPC cycle at cycle k.
    fn cycle(&self, m: &mut CondensedMpc, f: usize, k: usize) -> [f64; 2] {
        for a in 0..2 {
            m.set_state(a, self.states[k][a]);
        }
        m.step(self.refs[k + f + 1])
    }
}

/// Positional arguments (criterion's benchmark filters) of the bench binary.
fn filters() -> Vec<String> {
    const WITH_VALUE: [&str; 15] = [
        "--save-baseline",
        "--baseline",
        "--baseline-lenient",
        "--load-baseline",
        "--profile-time",
        "--sample-size",
        "--warm-up-time",
        "--measurement-time",
        "--nresamples",
        "--noise-threshold",
        "--confidence-level",
        "--significance-level",
        "--output-format",
        "--plotting-backend",
        "--color",
    ];
    let mut out = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a.starts_with('-') {
            if WITH_VALUE.contains(&a.as_str()) {
                args.next();
            }
        } else {
            out.push(a);
        }
    }
    out
}

/// `cycle/mpc_clarabel/F`: condensed MPC solved by clarabel, both axes.
fn mpc(c: &mut Criterion) {
    // The MPC's setup (measured states, the F = 640 probe) takes seconds: skip it when the
    // benchmark filter cannot select an MPC benchmark.
    let f = filters();
    if !f.is_empty() && !f.iter().any(|s| s.contains("mpc")) {
        return;
    }
    // `cargo test --benches` runs every benchmark once (no `--bench` argument): no probing.
    let measuring = std::env::args().any(|a| a == "--bench");
    let robot = Robot::new();
    let mut fs: Vec<usize> = MPC_FS.to_vec();
    // Probe F = 640: one cycle (both axes).
    if measuring {
        let f = 640;
        let mut m = robot.mpc(f);
        let t0 = Instant::now();
        black_box(robot.cycle(&mut m, f, Robot::START));
        let t = t0.elapsed();
        if t < MPC_LIMIT {
            fs.push(f);
            eprintln!(
                "mpc_clarabel/{f}: one cycle took {:.2} s (< {} s): benchmarked",
                t.as_secs_f64(),
                MPC_LIMIT.as_secs()
            );
        } else {
            eprintln!(
                "mpc_clarabel/{f}: one cycle took {:.2} s (>= {} s): skipped",
                t.as_secs_f64(),
                MPC_LIMIT.as_secs()
            );
        }
    }
    let mut g = c.benchmark_group("cycle/mpc_clarabel");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(100));
    for f in fs {
        // Size the measurement for 10 samples of at least one cycle each.
        if measuring {
            let mut m = robot.mpc(f);
            let t0 = Instant::now();
            robot.cycle(&mut m, f, Robot::START);
            let one = t0.elapsed();
            g.measurement_time((one * 12).max(Duration::from_secs(2)));
        }
        let mut m = robot.mpc(f);
        let mut k = Robot::START;
        let mut iters_total = 0u64;
        let mut solves = 0u64;
        g.bench_function(BenchmarkId::from_parameter(f), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    if k >= Robot::START + Robot::LEN {
                        k = Robot::START;
                        m = robot.mpc(f);
                    }
                    let t0 = Instant::now();
                    black_box(robot.cycle(&mut m, f, k));
                    total += t0.elapsed();
                    iters_total += (m.last_iterations[0] + m.last_iterations[1]) as u64;
                    solves += 2;
                    k += 1;
                }
                total
            })
        });
        eprintln!(
            "mpc_clarabel/{f}: {:.1} clarabel iterations per QP",
            iters_total as f64 / solves.max(1) as f64
        );
    }
    g.finish();
}

criterion_group!(benches, generator, long_term, product_form, preview_control, mpc);
criterion_main!(benches);
