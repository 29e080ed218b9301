//! Feasible ZMP by optimization-based force distribution (§IV-A) in the closed loop: with
//! the adjusted timing of Fig. 8(b)/(c) the generated ZMP leaves the support region, the
//! output (feasible) ZMP never does, and limb forces stay inside their friction pyramids.

mod common;
use common::*;
use multicontact_com::fmi::qp_status_code;
use multicontact_com::generator::limb::{Limb, LIMB_COUNT};
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Generator, Output, StepInput};
use multicontact_com::QpStatus;
use nalgebra::{Vector2, Vector3};

/// Convex hull (counter-clockwise) by Andrew's monotone chain.
fn hull(mut p: Vec<Vector2<f64>>) -> Vec<Vector2<f64>> {
    p.sort_by(|a, b| {
        a.x.partial_cmp(&b.x)
            .unwrap()
            .then(a.y.partial_cmp(&b.y).unwrap())
    });
    let cross = |o: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>| (a - o).perp(&(b - o));
    let mut h: Vec<Vector2<f64>> = Vec::new();
    for pass in 0..2 {
        let start = h.len();
        let it: Box<dyn Iterator<Item = &Vector2<f64>>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for q in it {
            while h.len() >= start + 2 && cross(&h[h.len() - 2], &h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(*q);
        }
        h.pop();
    }
    h
}

/// Signed distance of `q` inside the convex polygon `h` (positive inside).
fn inside_margin(h: &[Vector2<f64>], q: &Vector2<f64>) -> f64 {
    (0..h.len())
        .map(|k| {
            let (a, b) = (h[k], h[(k + 1) % h.len()]);
            (b - a).perp(&(q - a)) / (b - a).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Support polygon of the limbs in contact (plan) at output `o`.
fn support(plan: &Plan, o: &Output) -> Vec<Vector2<f64>> {
    let mut pts = Vec::new();
    for l in Limb::ALL {
        if let Some(c) = &plan.phases[o.phase].contacts[l.index()] {
            for v in &c.vertices[..c.n_vertices] {
                let w = c.position + c.rotation * Vector3::new(v.x, v.y, 0.0);
                pts.push(w.xy());
            }
        }
    }
    hull(pts)
}

fn check_run(landing_at: f64) -> (usize, usize) {
    let params = Params {
        contact_debounce: 1,
        ..Params::default()
    };
    let mu = params.friction;
    let (m, g) = (params.mass, params.gravity);
    let plan = Plan::from_toml_str(&biped_toml(0.8, 0.2, 6, 0.2)).unwrap();
    let mut s = Scripted::new(plan, params, move |_l, j, t_in| {
        j % 2 == 0 || t_in >= landing_at - 1e-9
    });
    s.run_to_end(1.0);
    let (mut outside, mut solved) = (0, 0);
    for o in &s.out {
        let poly = support(s.gen.plan(), o);
        let generated = inside_margin(&poly, &o.zmp.xy());
        if generated < -1e-6 {
            outside += 1;
        }
        let feasible = inside_margin(&poly, &o.feasible_zmp.xy());
        assert!(
            feasible > -1e-6,
            "t={}: feasible ZMP {:?} outside the support polygon by {}",
            o.time,
            o.feasible_zmp,
            -feasible
        );
        assert!(
            qp_status_code(&o.qp_status) == 0 || qp_status_code(&o.qp_status) == 1,
            "t={}: QP status {}",
            o.time,
            qp_status_code(&o.qp_status)
        );
        solved += (qp_status_code(&o.qp_status) == 1) as usize;
        // Independent check of the realised wrench: its centre of pressure on the ground is
        // the reported feasible ZMP, and each limb force is inside its friction pyramid.
        let (mut f, mut n) = (Vector3::zeros(), Vector3::zeros());
        for i in 0..LIMB_COUNT {
            let w = &o.limbs[i].wrench;
            let p = o.limbs[i].position;
            f += w.force;
            n += p.cross(&w.force) + w.moment;
            if o.limbs[i].in_contact {
                let fz = w.force.z;
                assert!(fz >= -1e-9, "t={}: limb {i} pulls ({fz} N)", o.time);
                assert!(
                    w.force.x.abs() + w.force.y.abs() <= mu * fz + 1e-6 * (m * g),
                    "t={}: limb {i} slips",
                    o.time
                );
            } else {
                assert!(
                    w.force.norm() < 1e-9,
                    "t={}: force on limb {i} not in contact",
                    o.time
                );
            }
        }
        let z = o.feasible_zmp.z;
        let cop = Vector2::new((z * f.x - n.y) / f.z, (z * f.y + n.x) / f.z);
        assert!(
            (cop - o.feasible_zmp.xy()).norm() < 1e-6,
            "t={}: CoP {:?} vs feasible ZMP {:?}",
            o.time,
            cop,
            o.feasible_zmp
        );
        assert!(
            (f.z - m * (g + o.com_acc.z)).abs() < 1e-6 * m * g,
            "t={}: vertical force {} not reproduced",
            o.time,
            f.z
        );
        if qp_status_code(&o.qp_status) == 0 {
            assert!(
                (o.feasible_zmp.xy() - o.zmp.xy()).norm() < 1e-9,
                "t={}: no QP but ZMP changed",
                o.time
            );
        }
    }
    (outside, solved)
}

#[test]
fn early_contact_fig8b_output_zmp_stays_feasible() {
    let (outside, solved) = check_run(0.6);
    assert!(
        outside > 0,
        "the generated ZMP never left the support polygon: the test exercises nothing"
    );
    assert!(
        solved >= outside,
        "QP solved {solved} times for {outside} infeasible cycles"
    );
}

#[test]
fn late_contact_fig8c_output_zmp_stays_feasible() {
    let (outside, solved) = check_run(1.0);
    assert!(
        outside > 0,
        "the generated ZMP never left the support polygon: the test exercises nothing"
    );
    assert!(solved >= outside);
}

#[test]
fn qp_runs_rarely_on_the_default_plan() {
    let plan = Plan::default_plan();
    let durations: Vec<f64> = plan.phases.iter().map(|p| p.duration).collect();
    let mut s = Scripted::new(plan, Params::default(), move |_l, j, t_in| {
        t_in >= durations[j] - 1e-9
    });
    s.run_to_end(1.0);
    let solved = s.out.iter().filter(|o| qp_status_code(&o.qp_status) == 1).count();
    let failed = s.out.iter().filter(|o| qp_status_code(&o.qp_status) >= 2).count();
    eprintln!("default plan: QP solved in {solved} of {} cycles", s.out.len());
    assert_eq!(failed, 0);
    assert!(
        solved * 10 < s.out.len(),
        "QP in {solved} of {} cycles",
        s.out.len()
    );
}

/// The two ZMPs the generator reports are the same point when the contacts are coplanar (or
/// when α_x = α_z, α_y = α_z): `zmp` is eq. 16's representative point, with the pendulum
/// height of each axis, and `feasibleZmp` the centre of pressure of the realised total
/// wrench on the plane z = Σ α_z p_z. Otherwise they differ, by exactly
/// p̈ (Σ α_z p_z − Σ α_a p_z)/(g + z̈) on axis a when no QP was needed (README).
#[test]
fn zmp_and_feasible_zmp_agree_on_coplanar_contacts_and_differ_as_documented_otherwise() {
    use common::PlanText;
    let walk = |zr: f64, ratio_l: &str, ratio_r: &str| {
        let mut p = PlanText::new(0.8);
        p.phase(1.0)
            .contact("left_foot", [0.0, 0.1, 0.0], ratio_l)
            .contact("right_foot", [0.05, -0.1, zr], ratio_r);
        p.phase(1.0)
            .field("min", 0.5)
            .contact("left_foot", [0.0, 0.1, 0.0], 1.0);
        p.phase(2.0)
            .contact("left_foot", [0.0, 0.1, 0.0], 0.5)
            .contact("right_foot", [0.2, -0.1, zr], 0.5);
        let mut g = Generator::new(Params::default(), p.plan()).unwrap();
        let mut out = Vec::new();
        while g.time() < 0.9 {
            out.push(*g.step(&StepInput::default()).unwrap());
        }
        out
    };
    // Coplanar: the same point whenever the α-split was realisable.
    let flat = walk(0.0, "[0.3, 0.6, 0.5]", "[0.7, 0.4, 0.5]");
    let mut compared = 0;
    for o in flat.iter().filter(|o| o.qp_status == QpStatus::NotNeeded) {
        assert!(
            (o.zmp.xy() - o.feasible_zmp.xy()).norm() < 1e-9,
            "t = {}: {:?} vs {:?}",
            o.time,
            o.zmp,
            o.feasible_zmp
        );
        compared += 1;
    }
    assert!(compared > 150);
    // The right foot 10 cm up, α_x ≠ α_z: the documented difference, to rounding.
    let step = walk(0.1, "[0.3, 0.6, 0.5]", "[0.7, 0.4, 0.5]");
    let (mut compared, mut largest) = (0, 0.0f64);
    for o in step.iter().filter(|o| o.qp_status == QpStatus::NotNeeded) {
        let pz = |a: usize| {
            (0..4)
                .map(|i| o.limbs[i].ratio[a] * o.limbs[i].position.z)
                .sum::<f64>()
        };
        for a in 0..2 {
            let want = o.com_acc[a] * (pz(2) - pz(a)) / (9.8 + o.com_acc.z);
            let got = o.feasible_zmp[a] - o.zmp[a];
            assert!(
                (got - want).abs() < 1e-9,
                "t = {} axis {a}: {got} vs {want}",
                o.time
            );
            largest = largest.max(got.abs());
        }
        compared += 1;
    }
    assert!(
        compared > 150 && largest > 1e-4,
        "{compared} cycles, largest difference {largest}"
    );
}
