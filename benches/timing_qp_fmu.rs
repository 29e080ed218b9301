//! Benchmarks of issues 3 and 4: control cycles with contact sensing and timing adjustment,
//! the feasible-ZMP QP with 2 and 4 limbs, and `fmi2DoStep` through the C API against the
//! core `Generator::step`.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use multicontact_com::fmi::qp_status_code;
use multicontact_com::generator::distribution::{DistributionSettings, Distributor};
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::{Contact, Plan};
use multicontact_com::generator::wrench::{centroidal_wrench, Wrench};
use multicontact_com::generator::{Generator, StepInput};
use nalgebra::{Vector2, Vector3};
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

fn sole(x: f64, y: f64, ratio: f64) -> Contact {
    let v = [[0.12, 0.07], [-0.12, 0.07], [-0.12, -0.07], [0.12, -0.07]].map(|[a, b]| Vector2::new(a, b));
    Contact::new(Vector3::new(x, y, 0.0), Vector3::z(), &v, Vector3::repeat(ratio)).unwrap()
}

fn qp(c: &mut Criterion) {
    let mut group = c.benchmark_group("qp");
    group.measurement_time(Duration::from_secs(4)).sample_size(30);
    let (m, g) = (65.0, 9.8);
    // Desired CoM acceleration pushing the ZMP 6 cm beyond the toes: infeasible, so every
    // call runs the QP (re-using the solver, only the right-hand side changes).
    let cases: [(&str, Vec<Contact>); 2] = [
        ("2_limbs", vec![sole(0.0, 0.1, 0.5), sole(0.0, -0.1, 0.5)]),
        (
            "4_limbs_4_vertices",
            vec![
                sole(0.0, 0.1, 0.3),
                sole(0.0, -0.1, 0.3),
                sole(0.45, 0.25, 0.2),
                sole(0.45, -0.25, 0.2),
            ],
        ),
    ];
    for (name, contacts) in cases {
        let mut d = Distributor::new(DistributionSettings::default()).unwrap();
        let set: [Option<&Contact>; 4] = std::array::from_fn(|i| contacts.get(i));
        let alpha: [Vector3<f64>; 4] =
            std::array::from_fn(|i| contacts.get(i).map_or(Vector3::zeros(), |c| c.ratio));
        let mut k = 0u32;
        group.bench_function(name, |b| {
            b.iter(|| {
                k = k.wrapping_add(1);
                let acc = Vector3::new(-0.6 * g / 0.8 - 0.01 * (k % 7) as f64, 0.1, 0.0);
                let com = Vector3::new(0.25, 0.0, 0.8);
                let w: Wrench = centroidal_wrench(m, g, &com, &acc);
                let r = d.solve(&set, &w, &alpha);
                assert_eq!(qp_status_code(&r.status), 1, "the QP must run and solve");
                black_box(r.zmp.x)
            })
        });
        println!("qp/{name}: {} interior-point iterations", d.last_iterations());
    }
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

criterion_group!(benches, timing, qp, fmu);
criterion_main!(benches);
