//! Plan loading and replanning at 10, 100, 1000 and 10 000 phases (issue 11 §2: O(phases),
//! target 10 000 phases ≤ 50 ms): parsing and validating the TOML text (and, for
//! comparison, the toml crate alone reading the same text), building the generator (the
//! dynamics check of eq. 18 and the first window), and replanning a running generator with
//! an already parsed plan.

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion};
use multicontact_com::{Generator, Params, Plan};
use std::hint::black_box;
use std::time::Duration;

/// A biped walk of `n` phases (standing, then alternating single and double supports of
/// 0.8 s and 0.2 s, 0.2 m steps), as TOML text.
fn walk(n: usize) -> String {
    let mut s = String::from("initial_com_height = 0.8\ndefault_margin = 0.1\n");
    let foot = |s: &mut String, name: &str, x: f64, y: f64, r: f64| {
        s.push_str(&format!(
            "[phase.contacts.{name}]\nposition = [{x}, {y}, 0.0]\nratio = {r}\n"
        ));
    };
    s.push_str("[[phase]]\nduration = 1.0\n");
    foot(&mut s, "left_foot", 0.0, 0.1, 0.5);
    foot(&mut s, "right_foot", 0.0, -0.1, 0.5);
    let (mut xl, mut xr) = (0.0, 0.0);
    for k in 1..n {
        if k % 2 == 1 {
            s.push_str("[[phase]]\nduration = 0.8\n");
            if (k / 2) % 2 == 0 {
                foot(&mut s, "left_foot", xl, 0.1, 1.0);
                xr = xl + 0.2;
            } else {
                foot(&mut s, "right_foot", xr, -0.1, 1.0);
                xl = xr + 0.2;
            }
        } else {
            s.push_str("[[phase]]\nduration = 0.2\n");
            foot(&mut s, "left_foot", xl, 0.1, 0.5);
            foot(&mut s, "right_foot", xr, -0.1, 0.5);
        }
    }
    s
}

fn plans(c: &mut Criterion) {
    let mut group = c.benchmark_group("plan");
    group.sample_size(10).measurement_time(Duration::from_secs(3));
    for n in [11, 101, 1001, 9999] {
        let text = walk(n);
        let plan = Plan::from_toml_str(&text).unwrap();
        assert_eq!(plan.phases.len(), n);
        group.bench_with_input(BenchmarkId::new("parse", n), &text, |b, t| {
            b.iter(|| black_box(Plan::from_toml_str(t).unwrap().phases.len()))
        });
        // The floor: the toml crate reading the same text into a plain table.
        group.bench_with_input(BenchmarkId::new("toml_crate_alone", n), &text, |b, t| {
            b.iter(|| black_box(toml::from_str::<toml::Table>(t).unwrap().len()))
        });
        group.bench_with_input(BenchmarkId::new("new", n), &plan, |b, p| {
            b.iter_batched(
                || p.clone(),
                |p| black_box(Generator::new(Params::default(), p).unwrap()),
                BatchSize::LargeInput,
            )
        });
        let g = Generator::new(Params::default(), Plan::default_plan()).unwrap();
        group.bench_with_input(BenchmarkId::new("replan", n), &plan, |b, p| {
            b.iter_batched(
                || (g.clone(), p.clone()),
                |(mut g, p)| {
                    g.replan(p).unwrap();
                    black_box(g.output().com.x)
                },
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, plans);
criterion_main!(benches);
