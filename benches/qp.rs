//! The feasible-ZMP force distribution QP (paper §IV-A, eq. 4-7) of issue 10: the warm-started
//! active-set method, the same method cold (no warm start), and clarabel on the same problems.
//!
//! Cases (240 consecutive 5 ms cycles each, every cycle a QP: `always_solve`, and the desired
//! ZMP circles the support region 3 cm beyond its edge with a 7 Hz wobble, the CoM height
//! and vertical acceleration varying):
//! - `2_soles`: double support, feet at y = ±0.1 m, CoM height 0.8 m;
//! - `2_soles_2_hands`: the default plan's four-limb support (feet at x = 1.25 m, finger
//!   triangles at x = 1.7 m, y = ±0.25 m), CoM height 0.55 m;
//! - `4_soles`: feet and two sole-shaped hand contacts at x = 0.45 m, y = ±0.25 m.
//!
//! Besides criterion's estimate (`qp/<case>/warm`, `.../cold`, `.../clarabel`), each case is
//! timed solve by solve (`Instant` around `Distributor::solve`) and the median, p95, p99 and
//! max are printed, with the active-set iteration counts and the fallback count (must be 0).
//!
//! `cargo bench --bench qp` (quick check: `-- --warm-up-time 1 --measurement-time 3`).

use criterion::{criterion_group, criterion_main, Criterion};
use multicontact_com::generator::distribution::{DistributionSettings, Distributor, QpSolver, QpStatus};
use multicontact_com::generator::plan::Contact;
use multicontact_com::generator::wrench::{centroidal_wrench, Wrench};
use nalgebra::{Vector2, Vector3};
use std::hint::black_box;
use std::time::{Duration, Instant};

const CYCLES: usize = 240;
const DT: f64 = 0.005;
const MASS: f64 = 65.0;
const G: f64 = 9.81;

fn contact(x: f64, y: f64, v: &[[f64; 2]], ratio: f64) -> Contact {
    let v: Vec<Vector2<f64>> = v.iter().map(|&[a, b]| Vector2::new(a, b)).collect();
    Contact::new(Vector3::new(x, y, 0.0), Vector3::z(), &v, Vector3::repeat(ratio)).unwrap()
}

const SOLE: [[f64; 2]; 4] = [[0.12, 0.07], [-0.12, 0.07], [-0.12, -0.07], [0.12, -0.07]];
const HAND: [[f64; 2]; 3] = [[0.05, 0.0], [-0.03, 0.04], [-0.03, -0.04]];

struct Case {
    name: &'static str,
    contacts: Vec<Contact>,
    height: f64,
}

impl Case {
    fn set(&self) -> [Option<&Contact>; 4] {
        std::array::from_fn(|i| self.contacts.get(i))
    }

    fn alpha(&self) -> [Vector3<f64>; 4] {
        std::array::from_fn(|i| self.contacts.get(i).map_or(Vector3::zeros(), |c| c.ratio))
    }

    /// Desired wrench of cycle k: ZMP on an ellipse 3 cm outside the bounding box of the
    /// contact vertices, wobbling, CoM above it by the pendulum relation.
    fn wrench(&self, k: usize) -> Wrench {
        let (mut lo, mut hi) = (Vector2::repeat(f64::INFINITY), Vector2::repeat(f64::NEG_INFINITY));
        for c in &self.contacts {
            for v in &c.vertices[..c.n_vertices] {
                let p = c.position.xy() + v;
                lo = lo.inf(&p);
                hi = hi.sup(&p);
            }
        }
        let (mid, half) = ((lo + hi) / 2.0, (hi - lo) / 2.0);
        let t = k as f64 * DT;
        let phase = 2.0 * std::f64::consts::PI * t / (CYCLES as f64 * DT);
        let wobble = 0.02 * (2.0 * std::f64::consts::PI * 7.0 * t).sin();
        let zmp = mid
            + Vector2::new(
                (half.x + 0.03 + wobble) * phase.cos(),
                (half.y + 0.03 - wobble) * phase.sin(),
            );
        let h = self.height + 0.02 * phase.sin();
        let az = 0.8 * (2.0 * phase).sin();
        let com = Vector3::new(mid.x + 0.3 * (zmp.x - mid.x), mid.y + 0.3 * (zmp.y - mid.y), h);
        let acc_xy = (com.xy() - zmp) * (G + az) / h;
        centroidal_wrench(MASS, G, &com, &Vector3::new(acc_xy.x, acc_xy.y, az))
    }
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "2_soles",
            contacts: vec![contact(0.0, 0.1, &SOLE, 0.5), contact(0.0, -0.1, &SOLE, 0.5)],
            height: 0.8,
        },
        Case {
            name: "2_soles_2_hands",
            contacts: vec![
                contact(1.25, 0.1, &SOLE, 0.3),
                contact(1.25, -0.1, &SOLE, 0.3),
                contact(1.7, 0.25, &HAND, 0.2),
                contact(1.7, -0.25, &HAND, 0.2),
            ],
            height: 0.55,
        },
        Case {
            name: "4_soles",
            contacts: vec![
                contact(0.0, 0.1, &SOLE, 0.3),
                contact(0.0, -0.1, &SOLE, 0.3),
                contact(0.45, 0.25, &SOLE, 0.2),
                contact(0.45, -0.25, &SOLE, 0.2),
            ],
            height: 0.8,
        },
    ]
}

fn settings(solver: QpSolver) -> DistributionSettings {
    DistributionSettings {
        always_solve: true,
        solver,
        ..DistributionSettings::default()
    }
}

/// Median, p95, p99, max [µs] of `t` (sorted in place).
fn stats(t: &mut [f64]) -> [f64; 4] {
    t.sort_by(f64::total_cmp);
    let q = |p: f64| t[((t.len() - 1) as f64 * p).round() as usize];
    [q(0.5), q(0.95), q(0.99), t[t.len() - 1]]
}

/// One solve, timed; the status is checked.
fn timed(d: &mut Distributor, case: &Case, w: &Wrench) -> f64 {
    let (set, alpha) = (case.set(), case.alpha());
    let start = Instant::now();
    let r = d.solve(black_box(&set), black_box(w), black_box(&alpha));
    let dt = start.elapsed().as_secs_f64() * 1e6;
    assert_eq!(r.status, QpStatus::Solved, "{}", case.name);
    black_box(r.zmp);
    dt
}

fn report(c: &mut Criterion) {
    let mut group = c.benchmark_group("qp");
    for case in cases() {
        let wrenches: Vec<Wrench> = (0..CYCLES).map(|k| case.wrench(k)).collect();
        // Own per-solve timing: warm (one distributor through the cycles, 40 passes), cold
        // (a fresh distributor per solve, 10 passes), clarabel (2 passes).
        let mut warm = Distributor::new(settings(QpSolver::ActiveSet)).unwrap();
        let (mut t_warm, mut iters, mut iters_max) = (Vec::new(), 0u64, 0u32);
        for pass in 0..41 {
            for w in &wrenches {
                let dt = timed(&mut warm, &case, w);
                if pass > 0 {
                    t_warm.push(dt);
                    iters += warm.last_iterations() as u64;
                    iters_max = iters_max.max(warm.last_iterations());
                }
            }
        }
        let fresh = Distributor::new(settings(QpSolver::ActiveSet)).unwrap();
        let (mut t_cold, mut cold_iters_max, mut cold_fallbacks) = (Vec::new(), 0u32, 0u64);
        for _ in 0..10 {
            for w in &wrenches {
                let mut d = fresh.clone();
                t_cold.push(timed(&mut d, &case, w));
                cold_iters_max = cold_iters_max.max(d.last_iterations());
                cold_fallbacks += d.fallbacks();
            }
        }
        let mut cla = Distributor::new(settings(QpSolver::Clarabel)).unwrap();
        let mut t_cla = Vec::new();
        for _ in 0..2 {
            for w in &wrenches {
                t_cla.push(timed(&mut cla, &case, w));
            }
        }
        let n = case.contacts.len();
        for (what, t) in [
            ("warm", &mut t_warm),
            ("cold", &mut t_cold),
            ("clarabel", &mut t_cla),
        ] {
            let [med, p95, p99, max] = stats(t);
            println!(
                "qp/{}/{what} ({n} limbs, {} solves): median {med:.2} µs, p95 {p95:.2} µs, p99 {p99:.2} µs, max {max:.2} µs",
                case.name,
                t.len()
            );
        }
        println!(
            "qp/{}: active-set least-squares solves per QP: warm mean {:.2}, max {iters_max}; cold max {cold_iters_max}; \
             fallbacks warm {}, cold {cold_fallbacks}",
            case.name,
            iters as f64 / t_warm.len() as f64,
            warm.fallbacks()
        );
        assert_eq!(warm.fallbacks() + cold_fallbacks, 0, "{}: fallbacks", case.name);

        // criterion estimates of the same three.
        let mut k = 0usize;
        group.bench_function(format!("{}/warm", case.name), |b| {
            b.iter(|| {
                k = (k + 1) % CYCLES;
                black_box(timed(&mut warm, &case, &wrenches[k]))
            })
        });
        group.bench_function(format!("{}/cold", case.name), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    k = (k + 1) % CYCLES;
                    let mut d = fresh.clone();
                    total += Duration::from_secs_f64(timed(&mut d, &case, &wrenches[k]) * 1e-6);
                }
                total
            })
        });
        group.bench_function(format!("{}/clarabel", case.name), |b| {
            b.iter(|| {
                k = (k + 1) % CYCLES;
                black_box(timed(&mut cla, &case, &wrenches[k]))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, report);
criterion_main!(benches);
