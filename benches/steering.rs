//! Time per control cycle walking by velocity command against following the plan, at
//! F = 320 (issue 12: command mode within 1.2× of plan mode). Run with
//! `cargo bench --bench steering`.
//!
//! Criterion ids:
//! * `steer/plan_mode/320`: `Generator::step` on the bundled walk (as `cycle/generator/320`);
//! * `steer/command_mode/320`: an endless walk by a constant command (0.2 m/s forward,
//!   0.2 rad/s turning): footsteps appended on the receding horizon, orientations, idle
//!   hands following the base, past phases dropped in place when the reserve runs short;
//! * `steer/command_changes/320`: the command changes every cycle (the generated steps are
//!   re-planned from the next boundary and the window re-sampled from there, every cycle):
//!   the worst case of a noisy joystick.
//!
//! Before the criterion groups an untimed-by-criterion pass prints mean, p99 and max of
//! 20 000 single cycles of each (wall clock, `Instant`), for the real-time budget.

use criterion::{criterion_group, criterion_main, Criterion};
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Command, CommandMode, Generator, StepInput};
use std::hint::black_box;
use std::time::{Duration, Instant};

const F: usize = 320;

fn params() -> Params {
    Params {
        preview_steps: F,
        ..Params::default()
    }
}

fn walk(vx: f64, w: f64) -> StepInput {
    StepInput {
        command: Command {
            mode: CommandMode::Walk,
            velocity: [vx, 0.0],
            yaw_rate: w,
        },
        ..StepInput::default()
    }
}

/// The input of cycle `k` of each case.
fn input(case: &str, k: u64) -> StepInput {
    match case {
        "plan_mode" => StepInput::default(),
        "command_mode" => walk(0.2, 0.2),
        // A different (small) change every cycle.
        _ => walk(0.2 + 0.01 * ((k % 7) as f64 / 7.0), 0.2),
    }
}

/// A generator of `case` 3 s into its walk, and the cycle after which a plan-mode walk
/// starts over (the bundled plan's end; never for the endless command walks).
fn warm(case: &str) -> (Generator, u64) {
    let plan = Plan::default_plan();
    let end = ((plan.nominal_duration() - 1.0) / params().dt) as u64;
    let mut g = Generator::new(params(), plan).expect("generator");
    for k in 0..600 {
        g.step(&input(case, k)).expect("step");
    }
    (g, if case == "plan_mode" { end } else { u64::MAX })
}

/// mean, p99, max of `n` single cycles \[µs\].
fn distribution(case: &str, n: usize) -> (f64, f64, f64) {
    let (w, last) = warm(case);
    let mut g = w.clone();
    let mut t = Vec::with_capacity(n);
    for k in 0..n as u64 {
        if g.output().cycle >= last {
            g = w.clone();
        }
        let i = input(case, k);
        let t0 = Instant::now();
        black_box(g.step(black_box(&i)).expect("step"));
        t.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    let mean = t.iter().sum::<f64>() / n as f64;
    t.sort_by(f64::total_cmp);
    (mean, t[(0.99 * n as f64) as usize], t[n - 1])
}

fn steering(c: &mut Criterion) {
    for case in ["plan_mode", "command_mode", "command_changes"] {
        let (mean, p99, max) = distribution(case, 20_000);
        println!(
            "steer/{case}/{F}: 20000 single cycles: mean {mean:.2} us, p99 {p99:.2} us, max {max:.1} us"
        );
    }
    let mut group = c.benchmark_group("steer");
    group
        .sample_size(40)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_millis(1500));
    for case in ["plan_mode", "command_mode", "command_changes"] {
        let (w, last) = warm(case);
        let mut g = w.clone();
        let mut k = 0u64;
        group.bench_function(format!("{case}/{F}"), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    if g.output().cycle >= last {
                        g = w.clone();
                    }
                    let i = input(case, k);
                    k += 1;
                    let t0 = Instant::now();
                    black_box(g.step(black_box(&i)).expect("step"));
                    total += t0.elapsed();
                }
                total
            })
        });
    }
    group.finish();
}

criterion_group!(benches, steering);
criterion_main!(benches);
