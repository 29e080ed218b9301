//! Benchmarks of the control cycle through the FMU: cycles with contact sensing and timing
//! adjustment, `fmi2DoStep` through the C API against the core `Generator::step`, and the
//! worst case of every `fmi2DoStep` of whole walks (issue 10). The feasible-ZMP QP alone is
//! `benches/qp.rs`.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use multicontact_com::fmi::qp_status_code;
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Generator, StepInput};
use std::hint::black_box;
use std::time::Duration;

#[path = "../tests/common/mod.rs"]
#[allow(missing_docs)]
mod common;
use common::scripted_input;

#[path = "../tests/fmu_support/mod.rs"]
#[allow(unused_imports, missing_docs)]
mod fmu_support;

/// Input of an ideal sensor: the planned contacts report 200 N, landing limbs from the
/// nominal landing time on (the landing limb is known from the output's contact flags of
/// the next phase only through the generator, so report it when its reference is down).
fn sensed(g: &Generator) -> StepInput {
    let o = g.output();
    let mut input = StepInput {
        contact_sensing: true,
        ..StepInput::default()
    };
    for i in 0..4 {
        let l = &o.limbs[i];
        let down = l.in_contact || (l.position.z <= 1e-9 && l.velocity.z < 0.0);
        input.wrench[i].force.z = if down { 200.0 } else { 0.0 };
    }
    input
}

fn timing(c: &mut Criterion) {
    let mut group = c.benchmark_group("timing");
    group.measurement_time(Duration::from_secs(4)).sample_size(40);
    // A typical cycle with sensing, timing adjustment and swing references (no QP, no
    // timeline change): warmed-up walk, clone restarted before the plan ends.
    let mut g0 = Generator::new(Params::default(), Plan::default_plan()).unwrap();
    for _ in 0..400 {
        let i = sensed(&g0);
        g0.step(&i).unwrap();
    }
    let mut g = g0.clone();
    let (mut cycles, mut qp_cycles) = (0u64, 0u64);
    group.bench_function("sensing_cycle", |b| {
        b.iter(|| {
            if g.time() > 20.0 {
                g = g0.clone();
            }
            let i = sensed(&g);
            let o = g.step(&i).unwrap();
            cycles += 1;
            qp_cycles += (qp_status_code(&o.qp_status) != 0) as u64;
            black_box(o.com.x)
        })
    });
    println!(
        "planned_contact_walk: QP ran in {qp_cycles} of {cycles} cycles ({:.2} %)",
        100.0 * qp_cycles as f64 / cycles.max(1) as f64
    );
    // Cycles in which the timeline changes without a QP: a late contact extends the phase
    // by ΔT. The walk runs with contact sensing and no landing ever reported; only those
    // cycles are timed: all of them, those on a flat CoM-height segment (window shifted by a
    // node) and those inside a height ramp (stretched pendulums recomputed too), told apart
    // by the CoM height rate of the output (exactly 0 on a flat segment).
    for (name, kind) in [
        ("extension_cycle", None),
        ("extension_cycle_flat_height", Some(false)),
        ("extension_cycle_height_ramp", Some(true)),
    ] {
        let mut late = Generator::new(Params::default(), Plan::default_plan()).unwrap();
        group.bench_function(name, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                let mut n = 0;
                while n < iters {
                    if late.time() > 25.0 {
                        late = Generator::new(Params::default(), Plan::default_plan()).unwrap();
                    }
                    let before = late.output().timing_shift;
                    let input = scripted_input(&late, |_, _, _| false);
                    let start = std::time::Instant::now();
                    let r = *late.step(&input).unwrap();
                    let dt = start.elapsed();
                    let extended =
                        (r.timing_shift - before - 0.005).abs() < 1e-12 && qp_status_code(&r.qp_status) == 0;
                    if extended && kind.is_none_or(|ramp| (r.com_vel.z != 0.0) == ramp) {
                        total += dt;
                        n += 1;
                    }
                }
                total
            })
        });
    }
    // Every cycle of a walk in which each landing arrives 0.1 s after the planned one (paper
    // Fig. 8 c, on the default plan): ordinary, extension and landing cycles together, the
    // QP cycles excluded (counted and printed: how often the QP runs on this walk).
    let mut walk = Generator::new(Params::default(), Plan::default_plan()).unwrap();
    let (mut cycles, mut qp_cycles, mut qp_time) = (0u64, 0u64, Duration::ZERO);
    group.bench_function("late_contact_walk_cycle", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            let mut n = 0;
            while n < iters {
                if walk.time() > 25.0 {
                    walk = Generator::new(Params::default(), Plan::default_plan()).unwrap();
                }
                let ph = &walk.plan().phases;
                let input = scripted_input(&walk, |_, j, t_in| t_in >= ph[j].duration + 0.1 - 1e-9);
                let start = std::time::Instant::now();
                let r = *walk.step(&input).unwrap();
                let dt = start.elapsed();
                cycles += 1;
                if qp_status_code(&r.qp_status) == 0 {
                    total += dt;
                    n += 1;
                } else {
                    qp_cycles += 1;
                    qp_time += dt;
                }
            }
            total
        })
    });
    println!(
        "late_contact_walk: QP ran in {qp_cycles} of {cycles} cycles ({:.2} %), mean QP cycle {:.1} µs",
        100.0 * qp_cycles as f64 / cycles.max(1) as f64,
        qp_time.as_secs_f64() * 1e6 / qp_cycles.max(1) as f64
    );
    group.finish();
}

fn fmu(c: &mut Criterion) {
    use fmu_support::{vr, Fmu, Slave, OK};
    let mut group = c.benchmark_group("fmi");
    group.measurement_time(Duration::from_secs(4)).sample_size(40);
    let fmu = Fmu::get();
    let new_slave = || {
        let mut s = Slave::new(fmu, "bench", false);
        assert_eq!(s.setup(0.0), OK);
        assert_eq!(s.enter_init(), OK);
        assert_eq!(s.set_bool("contactSensing", false), OK);
        assert_eq!(s.exit_init(), OK);
        s
    };
    // One control cycle through fmi2DoStep vs the core step on the same (planned) inputs.
    let mut s = new_slave();
    let mut t = 0.0;
    group.bench_function("do_step_one_cycle", |b| {
        b.iter(|| {
            if t > 20.0 {
                s = new_slave();
                t = 0.0;
            }
            assert_eq!(black_box(s.do_step_at(t, 0.005)), OK);
            t += 0.005;
        })
    });
    let mut g = Generator::new(Params::default(), Plan::default_plan()).unwrap();
    let input = StepInput::default();
    group.bench_function("core_step_one_cycle", |b| {
        b.iter(|| {
            if g.time() > 20.0 {
                g = Generator::new(Params::default(), Plan::default_plan()).unwrap();
            }
            black_box(g.step(&input).unwrap().com.x)
        })
    });
    // A 60 s walk (the 28.85 s default plan, then standing) at 5 ms communication steps,
    // setting the 24 wrench inputs and reading 6 outputs every step as a master would.
    let ins = fmu_support::wrench_vrs().0;
    let outs: Vec<u32> = ["com.x", "com.y", "com.z", "zmp.x", "zmp.y", "feasibleZmp.x"]
        .iter()
        .map(|n| vr(n))
        .collect();
    let zeros = vec![0.0; ins.len()];
    group.sample_size(10).measurement_time(Duration::from_secs(15));
    group.bench_function("walk_60s", |b| {
        b.iter_batched(
            new_slave,
            |s| {
                for k in 0..12_000 {
                    assert_eq!(s.set_reals(&ins, &zeros), OK);
                    assert_eq!(s.do_step_at(k as f64 * 0.005, 0.005), OK);
                    black_box(s.get_reals(&outs));
                }
            },
            BatchSize::PerIteration,
        )
    });
    group.finish();
}

/// Every `fmi2DoStep` of whole walks of the default plan (5 ms steps, three repetitions),
/// timed one by one: mean, p99 and max, for the worst-case budget of issue 10. Three runs:
/// contacts as planned (sensing off); sensing on with every landing reported 0.1 s late (each
/// landing limb's measured force from its phase's nominal duration + 0.1 s on, every planned
/// stance 200 N); sensing on with no contact force at all (every landing missed, the QP runs
/// often). Not a criterion statistic: the tail of the distribution is the point.
fn worst_case(_: &mut Criterion) {
    use fmu_support::{vr, Fmu, Slave, OK};
    use multicontact_com::generator::limb::Limb;
    let plan = Plan::default_plan();
    let end = plan.nominal_duration() + 2.0;
    let lands = |j: usize, i: usize| {
        j + 1 < plan.phases.len()
            && plan.phases[j].contacts[i].is_none()
            && plan.phases[j + 1].contacts[i].is_some()
    };
    let force_vrs: Vec<u32> = Limb::ALL
        .iter()
        .map(|l| vr(&format!("{}.measured.force.z", l.fmi_name())))
        .collect();
    let contact_vrs: Vec<u32> = Limb::ALL
        .iter()
        .map(|l| vr(&format!("{}.inContact", l.fmi_name())))
        .collect();
    let (phase_vr, start_vr, qp_vr) = (vr("phase"), vr("phaseStart"), vr("qpStatus"));
    for run in ["planned", "late_0.1s", "no_contact_force"] {
        let mut times = Vec::with_capacity(3 * (end / 0.005) as usize + 3);
        let mut qp_cycles = 0usize;
        for rep in 0..3 {
            let mut s = Slave::new(Fmu::get(), &format!("worst{rep}"), false);
            assert_eq!(s.set_bool("contactSensing", run != "planned"), OK);
            s.init(0.0);
            let mut t = 0.0;
            while t < end {
                if run == "late_0.1s" {
                    let (_, ph) = s.get_ints(&[phase_vr]);
                    let (_, st) = s.get_reals(&[start_vr]);
                    let (_, on) = s.get_bools(&contact_vrs);
                    let j = ph[0] as usize;
                    let forces: Vec<f64> = (0..4)
                        .map(|i| {
                            let late = lands(j, i) && t - st[0] >= plan.phases[j].duration + 0.1 - 1e-9;
                            if on[i] != 0 || late {
                                200.0
                            } else {
                                0.0
                            }
                        })
                        .collect();
                    assert_eq!(s.set_reals(&force_vrs, &forces), OK);
                }
                let t0 = std::time::Instant::now();
                let status = s.do_step_at(t, 0.005);
                times.push(t0.elapsed().as_secs_f64() * 1e6);
                assert_eq!(status, OK);
                qp_cycles += (s.get_ints(&[qp_vr]).1[0] == 1) as usize;
                t += 0.005;
            }
        }
        times.sort_by(f64::total_cmp);
        let n = times.len();
        let mean = times.iter().sum::<f64>() / n as f64;
        let p99 = times[(0.99 * (n - 1) as f64).round() as usize];
        println!(
            "worst/{run}: {n} doSteps, mean {mean:.2} us, p99 {p99:.2} us, max {:.2} us, QP in {:.1} % of the cycles",
            times[n - 1],
            100.0 * qp_cycles as f64 / n as f64
        );
    }
}

criterion_group!(benches, timing, fmu, worst_case);
criterion_main!(benches);
