//! Feasible ZMP by optimization-based force distribution (paper §IV-A, eq. 4-9):
//! cheap check, QP (warm-started active-set method; clarabel as reference and fallback),
//! warm start, failure path, allocations, deterministic state, the tie-break.

use multicontact_com::fmi::qp_status_code;
use multicontact_com::generator::distribution::{
    zmp_on_plane, ActiveSetFailure, DistributionError, DistributionResult, DistributionSettings, Distributor,
    InputField, QpSolver, QpStatus, ACTIVE_SET_MAX_ITER_DEFAULT,
};
use multicontact_com::generator::limb::LIMB_COUNT;
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::{Contact, Plan, MAX_VERTICES};
use multicontact_com::generator::wrench::{centroidal_wrench, distribute, Wrench};
use multicontact_com::generator::{Generator, Output, StepInput};
use nalgebra::{Matrix3, Rotation3, Vector2, Vector3};

mod common;
use common::counting::{allocated, Counting};
use common::{rng, uniform};

// Per thread, so that parallel tests do not disturb each other.
#[global_allocator]
static A: Counting = Counting;

// ---------------------------------------------------------------------------------------------
// Scenario helpers.

const MASS: f64 = 50.0;
const G: f64 = 9.81;
const MU: f64 = 0.7;
/// Sole: 0.24 m × 0.14 m, counter-clockwise (limb frame).
const SOLE: [[f64; 2]; 4] = [[0.12, 0.07], [-0.12, 0.07], [-0.12, -0.07], [0.12, -0.07]];
/// Finger triangle (limb frame, counter-clockwise).
const HAND: [[f64; 2]; 3] = [[0.05, 0.0], [-0.03, 0.04], [-0.03, -0.04]];

fn contact(position: Vector3<f64>, rotation: Matrix3<f64>, verts: &[[f64; 2]]) -> Contact {
    let mut vertices = [Vector2::zeros(); MAX_VERTICES];
    for (v, p) in vertices.iter_mut().zip(verts) {
        *v = Vector2::new(p[0], p[1]);
    }
    Contact {
        position,
        normal: rotation.column(2).into_owned(),
        rotation,
        vertices,
        n_vertices: verts.len(),
        ratio: Vector3::zeros(),
        yaw: 0.0,
    }
}

fn sole(x: f64, y: f64) -> Contact {
    contact(Vector3::new(x, y, 0.0), Matrix3::identity(), &SOLE)
}

fn ratio(a: f64) -> Vector3<f64> {
    Vector3::new(a, a, a)
}

/// Vertical force m g with its ZMP at `zmp` (moment about the world origin).
fn vertical_wrench(zmp: Vector3<f64>) -> Wrench {
    let f = Vector3::new(0.0, 0.0, MASS * G);
    Wrench {
        force: f,
        moment: zmp.cross(&f),
    }
}

fn distributor() -> Distributor {
    Distributor::new(DistributionSettings {
        friction: MU,
        ..Default::default()
    })
    .unwrap()
}

/// Σ [f_i; p_i × f_i + n_i] recomputed from the per-limb output (eq. 9).
fn recompute_total(r: &DistributionResult, contacts: &[Option<&Contact>; LIMB_COUNT]) -> Wrench {
    let mut t = Wrench::default();
    for (w, c) in r.limbs.iter().zip(contacts) {
        let p = c.map_or(Vector3::zeros(), |c| c.position);
        t.force += w.force;
        t.moment += p.cross(&w.force) + w.moment;
    }
    t
}

fn assert_close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64, what: &str) {
    assert!(
        (a - b).norm() <= tol,
        "{what}: {a:?} vs {b:?} (|Δ| = {:e} > {tol:e})",
        (a - b).norm()
    );
}

/// Every vertex force of the last QP is inside its friction pyramid (limb frame) and the
/// vertex forces add up to the per-limb wrenches (eq. 6-8). Returns the smallest friction slack
/// μ f_n − |f_t1| − |f_t2| over vertices, relative to `scale`.
fn check_vertex_forces(
    d: &Distributor,
    r: &DistributionResult,
    contacts: &[Option<&Contact>; LIMB_COUNT],
    mu: f64,
    scale: f64,
) -> f64 {
    let tol = 1e-9 * scale;
    let mut min_slack = f64::INFINITY;
    for (i, c) in contacts.iter().enumerate() {
        let vf = d.vertex_forces(i);
        let Some(c) = c else {
            assert!(vf.is_empty());
            assert_eq!(
                r.limbs[i],
                Wrench::default(),
                "limb {i} not in contact must carry nothing"
            );
            continue;
        };
        assert_eq!(vf.len(), c.n_vertices);
        let mut f = Vector3::zeros();
        let mut n = Vector3::zeros();
        for (j, fw) in vf.iter().enumerate() {
            let fl = c.rotation.transpose() * fw;
            assert!(fl.z >= -1e-9, "limb {i} vertex {j}: normal force {}", fl.z);
            assert!(
                fl.x.abs() <= mu * fl.z + tol,
                "limb {i} vertex {j}: |f_t1| {} > μ f_n {}",
                fl.x,
                mu * fl.z
            );
            assert!(
                fl.y.abs() <= mu * fl.z + tol,
                "limb {i} vertex {j}: |f_t2| {} > μ f_n {}",
                fl.y,
                mu * fl.z
            );
            // The 4-edge pyramid of eq. 6 is the inscribed one: |f_t1| + |f_t2| ≤ μ f_n.
            assert!(
                fl.x.abs() + fl.y.abs() <= mu * fl.z + tol,
                "limb {i} vertex {j} outside the pyramid"
            );
            min_slack = min_slack.min((mu * fl.z - fl.x.abs() - fl.y.abs()) / scale);
            let v = c.vertices[j];
            f += fw;
            n += (c.rotation * Vector3::new(v.x, v.y, 0.0)).cross(fw);
        }
        assert_close(
            &f,
            &r.limbs[i].force,
            1e-9 * scale,
            "Σ vertex forces = limb force",
        );
        assert_close(
            &n,
            &r.limbs[i].moment,
            1e-9 * scale,
            "Σ vertex moments = limb moment",
        );
    }
    min_slack
}

// ---------------------------------------------------------------------------------------------
// 1. Cheap path.

#[test]
fn single_support_zmp_inside_sole_is_returned_unchanged() {
    let left = sole(0.0, 0.1);
    let contacts = [Some(&left), None, None, None];
    let alpha = [ratio(1.0), ratio(0.0), ratio(0.0), ratio(0.0)];
    let com = Vector3::new(0.03, 0.11, 0.8);
    let acc = Vector3::new(0.4, -0.2, 0.3);
    let desired = centroidal_wrench(MASS, G, &com, &acc);
    let mut d = distributor();
    let r = d.solve(&contacts, &desired, &alpha);

    let mut pos = [Vector3::zeros(); LIMB_COUNT];
    pos[0] = left.position;
    let split = distribute(&desired, &alpha, &pos);
    assert_eq!(r.status, QpStatus::NotNeeded);
    assert_eq!(qp_status_code(&r.status), 0);
    assert!(r.feasible_input);
    assert_eq!(r.limbs, split, "α-split must be returned exactly");
    assert_eq!(d.qp_solves(), 0);
    assert_eq!(d.rebuilds(), 0);
    // The QP (forced) agrees that this wrench is realisable.
    let mut v = Distributor::new(DistributionSettings {
        always_solve: true,
        ..Default::default()
    })
    .unwrap();
    let q = v.solve(&contacts, &desired, &alpha);
    assert_eq!(q.status, QpStatus::Solved);
    assert!(q.feasible_input);
    assert_close(
        &q.total.force,
        &desired.force,
        1e-6 * desired.force.norm(),
        "QP force",
    );
    assert_close(&q.zmp, &r.zmp, 1e-6, "QP zmp");
    assert_close(&r.total.force, &desired.force, 1e-9, "total force");
    assert_close(&r.total.moment, &desired.moment, 1e-9, "total moment");
    // ZMP of the desired wrench on the ground: com − z (p̈_xy)/(g + z̈).
    let expect = Vector3::new(
        com.x - 0.8 * acc.x / (G + acc.z),
        com.y - 0.8 * acc.y / (G + acc.z),
        0.0,
    );
    assert_close(&r.zmp, &expect, 1e-12, "zmp");
}

#[test]
fn double_support_inside_both_soles_needs_no_qp() {
    let (l, rr) = (sole(0.0, 0.1), sole(0.0, -0.1));
    let contacts = [Some(&l), Some(&rr), None, None];
    let alpha = [ratio(0.6), ratio(0.4), ratio(0.0), ratio(0.0)];
    // Representative point y = 0.02; ZMP 3 cm from it: every CoP moves by the same 3 cm.
    let desired = vertical_wrench(Vector3::new(0.05, 0.05, 0.0));
    let mut d = distributor();
    let r = d.solve(&contacts, &desired, &alpha);
    assert_eq!(r.status, QpStatus::NotNeeded);
    assert_close(&r.zmp, &Vector3::new(0.05, 0.05, 0.0), 1e-12, "zmp");
}

// ---------------------------------------------------------------------------------------------
// 2. ZMP beyond the toe.

#[test]
fn zmp_beyond_the_toe_is_moved_to_the_sole_boundary() {
    let left = sole(0.0, 0.1);
    let contacts = [Some(&left), None, None, None];
    let alpha = [ratio(1.0), ratio(0.0), ratio(0.0), ratio(0.0)];
    let mut d = distributor();
    // 5 cm beyond the toe (x = 0.12), straight ahead, and beyond the corner.
    for (want, expect) in [
        (Vector3::new(0.17, 0.1, 0.0), Vector3::new(0.12, 0.1, 0.0)),
        (Vector3::new(0.17, 0.2, 0.0), Vector3::new(0.12, 0.17, 0.0)),
        (Vector3::new(-0.20, 0.05, 0.0), Vector3::new(-0.12, 0.05, 0.0)),
    ] {
        let desired = vertical_wrench(want);
        let r = d.solve(&contacts, &desired, &alpha);
        assert_eq!(r.status, QpStatus::Solved, "{}", r.status);
        assert_eq!(qp_status_code(&r.status), 1);
        assert!(!r.feasible_input);
        assert_close(
            &r.zmp,
            &expect,
            1e-3,
            "zmp on the boundary, closest to the desired one",
        );
        let fz = desired.force.z;
        assert!(
            ((r.total.force.z - fz) / fz).abs() <= 1e-6,
            "f_z {} vs {fz}",
            r.total.force.z
        );
        assert!(
            r.total.force.xy().norm() <= 1e-6 * fz,
            "no tangential force asked: {:?}",
            r.total.force
        );
        let again = recompute_total(&r, &contacts);
        assert_close(&again.force, &r.total.force, 1e-9 * fz, "recomputed total force");
        assert_close(
            &again.moment,
            &r.total.moment,
            1e-9 * fz,
            "recomputed total moment",
        );
        assert_eq!(zmp_on_plane(&r.total, 0.0), Some(r.zmp));
        check_vertex_forces(&d, &r, &contacts, MU, fz);
    }
}

#[test]
fn zmp_beyond_the_toe_of_a_yawed_foot_with_acceleration() {
    let yaw = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.5).into_inner();
    let foot = contact(Vector3::new(0.3, -0.2, 0.0), yaw, &SOLE);
    let contacts = [None, Some(&foot), None, None];
    let alpha = [ratio(0.0), ratio(1.0), ratio(0.0), ratio(0.0)];
    // Desired ZMP 5 cm beyond the toe along the foot axis; CoM accelerating.
    let zmp_local = Vector3::new(0.17, 0.0, 0.0);
    let zmp = foot.position + yaw * zmp_local;
    let acc = Vector3::new(0.8, 0.3, -0.5);
    let com = zmp + Vector3::new(0.0, 0.0, 0.8) + 0.8 * Vector3::new(acc.x, acc.y, 0.0) / (G + acc.z);
    let desired = centroidal_wrench(MASS, G, &com, &acc);
    assert_close(&zmp_on_plane(&desired, 0.0).unwrap(), &zmp, 1e-12, "desired zmp");
    let mut d = distributor();
    let r = d.solve(&contacts, &desired, &alpha);
    assert_eq!(r.status, QpStatus::Solved, "{}", r.status);
    let local = yaw.transpose() * (r.zmp - foot.position);
    assert!(
        (local.x - 0.12).abs() <= 1e-3 && local.y.abs() <= 1e-3,
        "zmp in the foot frame {local:?}"
    );
    let f = desired.force;
    assert_close(
        &r.total.force,
        &f,
        1e-6 * f.norm(),
        "force reproduced (inside the friction pyramid)",
    );
    let again = recompute_total(&r, &contacts);
    assert_close(
        &again.moment,
        &r.total.moment,
        1e-9 * f.norm(),
        "recomputed total moment",
    );
    check_vertex_forces(&d, &r, &contacts, MU, f.norm());
}

// ---------------------------------------------------------------------------------------------
// 3. Double support: between the feet is feasible (convex hull) although outside both soles.

#[test]
fn double_support_zmp_between_the_feet_is_reproduced() {
    let (l, rr) = (sole(0.0, 0.1), sole(0.0, -0.1));
    let contacts = [Some(&l), Some(&rr), None, None];
    let alpha = [ratio(0.9), ratio(0.1), ratio(0.0), ratio(0.0)];
    let want = Vector3::new(0.05, 0.0, 0.0);
    let desired = vertical_wrench(want);
    let mut d = distributor();
    let r = d.solve(&contacts, &desired, &alpha);
    // The α-split would put each CoP 8 cm beside its foot centre: outside the 7 cm half-width.
    assert!(!r.feasible_input);
    assert_eq!(r.status, QpStatus::Solved, "{}", r.status);
    assert_close(&r.zmp, &want, 1e-4, "zmp");
    assert_close(
        &r.total.force,
        &desired.force,
        1e-6 * desired.force.norm(),
        "force",
    );
    let again = recompute_total(&r, &contacts);
    assert_close(
        &again.moment,
        &r.total.moment,
        1e-9 * desired.force.norm(),
        "recomputed moment",
    );
    check_vertex_forces(&d, &r, &contacts, MU, desired.force.z);
    // Both feet push, the left one still more (ratio term).
    assert!(r.limbs[0].force.z > r.limbs[1].force.z && r.limbs[1].force.z > 0.0);
}

// ---------------------------------------------------------------------------------------------
// 4. Quadruped, tangential force beyond μ.

fn quadruped() -> [Contact; LIMB_COUNT] {
    [
        sole(0.0, 0.1),
        sole(0.0, -0.1),
        contact(Vector3::new(0.55, 0.2, 0.1), Matrix3::identity(), &HAND),
        contact(Vector3::new(0.55, -0.2, 0.1), Matrix3::identity(), &HAND),
    ]
}

#[test]
fn quadruped_friction_beyond_mu_saturates_the_pyramids() {
    let q = quadruped();
    let contacts = [Some(&q[0]), Some(&q[1]), Some(&q[2]), Some(&q[3])];
    let alpha = [ratio(0.3), ratio(0.3), ratio(0.2), ratio(0.2)];
    let fz = MASS * G;
    let f = Vector3::new(1.0 * fz, 0.0, fz); // needs μ = 1 > 0.7
    let zmp = Vector3::new(0.2, 0.0, 0.04);
    let desired = Wrench {
        force: f,
        moment: zmp.cross(&f),
    };
    let mut d = distributor();
    let r = d.solve(&contacts, &desired, &alpha);
    assert!(!r.feasible_input);
    assert_eq!(r.status, QpStatus::Solved, "{}", r.status);
    let t = r.total.force;
    // All contacts are flat: the realisable forces are |f_x| + |f_y| ≤ μ f_z. Saturated:
    assert!(
        ((MU * t.z - t.x.abs() - t.y.abs()) / t.norm()).abs() <= 1e-6,
        "total force {t:?} not on the cone"
    );
    // ... at the point of the cone closest to the desired force (projection on f_x = μ f_z).
    let u = Vector3::new(MU, 0.0, 1.0).normalize();
    let proj = u * f.dot(&u);
    assert_close(&t, &proj, 1e-4 * f.norm(), "closest realisable force");
    // Every loaded vertex is on its pyramid boundary.
    let min_slack = check_vertex_forces(&d, &r, &contacts, MU, f.norm());
    assert!(min_slack.abs() <= 1e-6, "slack {min_slack}");
    for i in 0..LIMB_COUNT {
        for fv in d.vertex_forces(i) {
            assert!(
                (MU * fv.z - fv.x.abs() - fv.y.abs()).abs() <= 1e-6 * f.norm(),
                "vertex force {fv:?}"
            );
        }
    }
    let again = recompute_total(&r, &contacts);
    assert_close(&again.force, &t, 1e-9 * f.norm(), "recomputed force");
    assert_close(
        &again.moment,
        &r.total.moment,
        1e-9 * f.norm(),
        "recomputed moment",
    );
    // The ZMP stays where it was asked (the support polygon is large).
    assert_close(&r.zmp, &Vector3::new(zmp.x, zmp.y, r.zmp.z), 1e-3, "zmp");
    assert!(
        (r.zmp.z - (0.6 * 0.0 + 0.4 * 0.1)).abs() < 1e-12,
        "z_ref = Σ α_z p_z"
    );
}

#[test]
fn tilted_hand_contacts_are_handled_in_their_frames() {
    let q = quadruped();
    // Hands on 30° slopes facing the robot (normals tilted towards −x, ±y rolled).
    let tilt_l = (Rotation3::from_axis_angle(&Vector3::y_axis(), -0.5)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), 0.2))
    .into_inner();
    let tilt_r = (Rotation3::from_axis_angle(&Vector3::y_axis(), -0.5)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), -0.2))
    .into_inner();
    let hl = contact(
        Vector3::new(0.5, 0.25, 0.6),
        tilt_l,
        &[[0.04, 0.04], [-0.04, 0.04], [-0.04, -0.04], [0.04, -0.04]],
    );
    let hr = contact(
        Vector3::new(0.5, -0.25, 0.6),
        tilt_r,
        &[[0.04, 0.04], [-0.04, 0.04], [-0.04, -0.04], [0.04, -0.04]],
    );
    let contacts = [Some(&q[0]), Some(&q[1]), Some(&hl), Some(&hr)];
    let alpha = [ratio(0.3), ratio(0.3), ratio(0.2), ratio(0.2)];
    let com = Vector3::new(0.4, 0.0, 0.7);
    let acc = Vector3::new(0.5, 0.0, 0.0);
    let desired = centroidal_wrench(MASS, G, &com, &acc);
    let mut d = distributor();
    let r = d.solve(&contacts, &desired, &alpha);
    assert_eq!(r.status, QpStatus::Solved, "{}", r.status);
    // The α-split puts the feet CoPs beyond the toes, but the wrench is realisable.
    assert_close(
        &r.total.force,
        &desired.force,
        1e-5 * desired.force.norm(),
        "force",
    );
    assert_close(
        &r.total.moment,
        &desired.moment,
        1e-4 * desired.force.norm(),
        "moment",
    );
    check_vertex_forces(&d, &r, &contacts, MU, desired.force.norm());
    let zref = 0.6 * 0.0 + 0.4 * 0.6;
    assert_eq!(
        Some(r.zmp),
        zmp_on_plane(&r.total, zref),
        "pseudo-ZMP on z = Σ α_z p_z"
    );
}

// ---------------------------------------------------------------------------------------------
// 5. Warm start and geometry reuse.

#[test]
fn warm_start_is_kept_per_shape_and_matches_a_cold_solve() {
    let (l, rr) = (sole(0.0, 0.1), sole(0.0, -0.1));
    let contacts = [Some(&l), Some(&rr), None, None];
    let alpha = [ratio(0.9), ratio(0.1), ratio(0.0), ratio(0.0)];
    let mut d = distributor();
    let r = d.solve(&contacts, &vertical_wrench(Vector3::new(0.0, 0.0, 0.0)), &alpha);
    assert_eq!(r.status, QpStatus::Solved);
    let cold = d.last_iterations();
    assert_eq!((d.rebuilds(), d.fallbacks(), d.geometry_updates()), (0, 0, 1));
    let mut warm_iterations = 0;
    for k in 0..100 {
        let s = k as f64 / 99.0;
        // ZMP between the feet (feasible hull), moving around; the α-split CoPs are ≥ 8 cm
        // beside the foot centres (outside the soles), so every cycle needs the QP.
        let want = Vector3::new(-0.1 + 0.2 * s, -0.01 + 0.01 * (6.0 * s).sin(), 0.0);
        let desired = vertical_wrench(want);
        let a = 0.9 + 0.05 * s;
        let alpha = [ratio(a), ratio(1.0 - a), ratio(0.0), ratio(0.0)];
        let r = d.solve(&contacts, &desired, &alpha);
        assert_eq!(r.status, QpStatus::Solved, "cycle {k}: {}", r.status);
        assert_close(&r.zmp, &want, 1e-4, "zmp");
        assert!(((r.total.force.z - desired.force.z) / desired.force.z).abs() <= 1e-6);
        warm_iterations += d.last_iterations();
        if k % 25 == 0 {
            // Same answer as a cold solve (no warm start) of the same problem.
            let mut fresh = distributor();
            let f = fresh.solve(&contacts, &desired, &alpha);
            for i in 0..2 {
                assert_close(&r.limbs[i].force, &f.limbs[i].force, 1e-9, "warm vs cold force");
                assert_close(
                    &r.limbs[i].moment,
                    &f.limbs[i].moment,
                    1e-9,
                    "warm vs cold moment",
                );
            }
        }
    }
    println!("cold solve: {cold} least-squares solves; 100 warm cycles: {warm_iterations}");
    // The warm start carries the working set from cycle to cycle: about one least-squares
    // solve per cycle instead of a cold build-up of the whole set.
    assert!(cold >= 8, "cold solve took {cold} least-squares solves");
    assert!(
        warm_iterations <= 200,
        "{warm_iterations} least-squares solves in 100 warm cycles"
    );
    assert_eq!(
        d.geometry_updates(),
        1,
        "geometry loaded once while only the desired wrench / ratios change"
    );
    assert_eq!((d.qp_solves(), d.rebuilds(), d.fallbacks()), (101, 0, 0));
    // A cheap-path cycle in between keeps the warm start: the next QP is the first one
    // again, solved from its own optimal working set in one least-squares solve.
    let r = d.solve(
        &contacts,
        &vertical_wrench(Vector3::new(0.0, 0.05, 0.0)),
        &[ratio(0.5), ratio(0.5), ratio(0.0), ratio(0.0)],
    );
    assert_eq!(r.status, QpStatus::NotNeeded);
    let first = d.solve(&contacts, &vertical_wrench(Vector3::zeros()), &alpha);
    let again = d.solve(&contacts, &vertical_wrench(Vector3::zeros()), &alpha);
    assert_eq!(d.last_iterations(), 1, "optimal working set reused");
    for i in 0..2 {
        // Equal to round-off: the factorisation order differs from the first solve's.
        assert_close(&again.limbs[i].force, &first.limbs[i].force, 1e-9, "again");
        assert_close(&again.limbs[i].moment, &first.limbs[i].moment, 1e-9, "again");
    }
    assert_eq!(d.geometry_updates(), 1);
    // Moving a foot keeps the shape (the working set stays meaningful); new geometry loaded.
    let moved = sole(0.25, -0.1);
    let step = [Some(&l), Some(&moved), None, None];
    let want = vertical_wrench(Vector3::new(0.12, 0.0, 0.0));
    let r = d.solve(&step, &want, &alpha);
    assert_eq!(r.status, QpStatus::Solved);
    assert_eq!(d.geometry_updates(), 2);
    let mut fresh = distributor();
    let f = fresh.solve(&step, &want, &alpha);
    assert_close(&r.zmp, &f.zmp, 1e-7, "updated geometry vs fresh distributor");
    assert_close(
        &r.zmp,
        &Vector3::new(0.12, 0.0, 0.0),
        1e-4,
        "zmp in the hull of the moved feet",
    );
    for i in 0..2 {
        assert_close(
            &r.limbs[i].force,
            &f.limbs[i].force,
            1e-9,
            "updated geometry vs fresh force",
        );
    }
    // Single support is another shape with its own warm start; coming back to double
    // support starts from the double-support working set (one least-squares solve, as the
    // problem is the same as before).
    let single = [Some(&l), None, None, None];
    let one = [ratio(1.0), ratio(0.0), ratio(0.0), ratio(0.0)];
    for k in 0..3 {
        assert_eq!(
            d.solve(&single, &vertical_wrench(Vector3::new(0.3, 0.1, 0.0)), &one)
                .status,
            QpStatus::Solved
        );
        let back = d.solve(&step, &want, &alpha);
        assert_eq!(d.last_iterations(), 1, "cycle {k}");
        assert_close(
            &back.limbs[1].force,
            &r.limbs[1].force,
            1e-9,
            "back to double support",
        );
    }
    assert_eq!(d.geometry_updates(), 8);
    // A clone continues with the same warm starts: the same bits.
    let mut c = d.clone();
    let w = vertical_wrench(Vector3::new(0.2, 0.05, 0.0));
    assert_eq!(c.solve(&step, &w, &alpha), d.solve(&step, &w, &alpha), "clone");
    assert_eq!(c.last_qp(), d.last_qp());
    assert_eq!((d.rebuilds(), d.fallbacks(), d.failures()), (0, 0, 0));
}

// ---------------------------------------------------------------------------------------------
// 6. Failure path.

#[test]
fn non_finite_input_is_rejected_and_the_previous_result_kept() {
    let left = sole(0.0, 0.1);
    let contacts = [Some(&left), None, None, None];
    let alpha = [ratio(1.0), ratio(0.0), ratio(0.0), ratio(0.0)];
    let mut d = distributor();
    let good = d.solve(&contacts, &vertical_wrench(Vector3::new(0.2, 0.1, 0.0)), &alpha);
    assert_eq!(good.status, QpStatus::Solved);

    let mut bad = vertical_wrench(Vector3::new(0.0, 0.1, 0.0));
    bad.force.x = f64::NAN;
    let r = d.solve(&contacts, &bad, &alpha);
    assert_eq!(
        r.status,
        QpStatus::InvalidInput {
            limb: None,
            field: InputField::DesiredForce
        }
    );
    assert_eq!(qp_status_code(&r.status), 2);
    assert!(!r.status.is_feasible());
    assert_eq!(
        (r.limbs, r.total, r.zmp),
        (good.limbs, good.total, good.zmp),
        "previous feasible result kept"
    );
    assert!(r.zmp.iter().all(|v| v.is_finite()));
    assert_eq!(d.failures(), 1);
    assert_eq!(d.last_failure(), Some(r.status));
    assert!(r.status.to_string().contains("desired.force"), "{}", r.status);

    let mut bad = vertical_wrench(Vector3::zeros());
    bad.moment.y = f64::INFINITY;
    assert_eq!(qp_status_code(&d.solve(&contacts, &bad, &alpha).status), 2);
    let nan_alpha = [
        Vector3::new(1.0, f64::NAN, 1.0),
        ratio(0.0),
        ratio(0.0),
        ratio(0.0),
    ];
    let r = d.solve(&contacts, &vertical_wrench(Vector3::zeros()), &nan_alpha);
    assert_eq!(
        r.status,
        QpStatus::InvalidInput {
            limb: Some(0),
            field: InputField::Alpha
        }
    );
    let mut broken = left.clone();
    broken.position.z = f64::NAN;
    let r = d.solve(
        &[Some(&broken), None, None, None],
        &vertical_wrench(Vector3::zeros()),
        &alpha,
    );
    assert_eq!(
        r.status,
        QpStatus::InvalidInput {
            limb: Some(0),
            field: InputField::ContactPosition
        }
    );
    let mut cw = left.clone();
    cw.vertices[..4].reverse(); // clockwise
    let r = d.solve(
        &[Some(&cw), None, None, None],
        &vertical_wrench(Vector3::zeros()),
        &alpha,
    );
    assert_eq!(
        r.status,
        QpStatus::InvalidInput {
            limb: Some(0),
            field: InputField::ContactVertices
        }
    );
    assert_eq!(r.limbs, good.limbs);
    assert_eq!(d.failures(), 5);

    // No contact but a non-zero wrench.
    let r = d.solve(&[None; LIMB_COUNT], &vertical_wrench(Vector3::zeros()), &alpha);
    assert_eq!(r.status, QpStatus::NoContact);
    assert_eq!(qp_status_code(&r.status), 3);
    assert_eq!(r.limbs, good.limbs);

    // Recovery: the next valid input is solved normally.
    let r = d.solve(&contacts, &vertical_wrench(Vector3::new(0.2, 0.1, 0.0)), &alpha);
    assert_eq!(r.status, QpStatus::Solved);
    assert_close(&r.zmp, &good.zmp, 1e-9, "same as before");
}

#[test]
fn clarabel_failure_is_reported_and_the_previous_result_kept() {
    let left = sole(0.0, 0.1);
    let contacts = [Some(&left), None, None, None];
    let alpha = [ratio(1.0), ratio(0.0), ratio(0.0), ratio(0.0)];
    // The active-set method may make one least-squares solve (not enough for this QP), so
    // the cycle falls back to clarabel, which may make one iteration (not enough either).
    let settings = DistributionSettings {
        max_iter: 1,
        active_set_max_iter: 1,
        ..Default::default()
    };
    let mut d = Distributor::new(settings).unwrap();
    let ok = d.solve(&contacts, &vertical_wrench(Vector3::new(0.05, 0.1, 0.0)), &alpha);
    assert_eq!(ok.status, QpStatus::NotNeeded);
    let r = d.solve(&contacts, &vertical_wrench(Vector3::new(0.3, 0.1, 0.0)), &alpha);
    assert_eq!(
        r.status,
        QpStatus::Failed(clarabel::solver::SolverStatus::MaxIterations),
        "{}",
        r.status
    );
    assert_eq!(qp_status_code(&r.status), 17);
    assert!(qp_status_code(&r.status) >= 2 && !r.status.is_feasible());
    assert_eq!((r.limbs, r.total, r.zmp), (ok.limbs, ok.total, ok.zmp));
    assert_eq!(*d.last_feasible(), ok);
    assert_eq!((d.failures(), d.fallbacks(), d.rebuilds()), (1, 1, 1));
    assert_eq!(d.last_qp().fallback, Some(ActiveSetFailure::IterationLimit));
    assert_eq!(d.last_qp().solver, QpSolver::Clarabel);
    assert!(r.status.to_string().contains("MaxIterations"));
    // clarabel alone (the reference solver) reports its own failure, no fallback counted.
    let mut c = Distributor::new(DistributionSettings {
        solver: QpSolver::Clarabel,
        ..settings
    })
    .unwrap();
    let rc = c.solve(&contacts, &vertical_wrench(Vector3::new(0.3, 0.1, 0.0)), &alpha);
    assert_eq!(rc.status, r.status);
    assert_eq!((c.failures(), c.fallbacks(), c.rebuilds()), (1, 0, 1));
    assert_eq!(c.last_qp().fallback, None);
    // Raising the limits: the active-set method solves it, no clarabel involved.
    d.set_settings(DistributionSettings::default()).unwrap();
    let r = d.solve(&contacts, &vertical_wrench(Vector3::new(0.3, 0.1, 0.0)), &alpha);
    assert_eq!(r.status, QpStatus::Solved);
    assert_eq!(d.last_qp().solver, QpSolver::ActiveSet);
    assert_eq!((d.fallbacks(), d.rebuilds()), (1, 1));
    // ... and clarabel with its default limit agrees (fresh clarabel solve, 1e-8).
    c.set_settings(DistributionSettings {
        solver: QpSolver::Clarabel,
        ..Default::default()
    })
    .unwrap();
    let rc = c.solve(&contacts, &vertical_wrench(Vector3::new(0.3, 0.1, 0.0)), &alpha);
    assert_eq!(rc.status, QpStatus::Solved);
    assert_close(&rc.zmp, &r.zmp, 1e-6, "clarabel vs active set");
}

#[test]
fn settings_are_validated_field_by_field() {
    let base = DistributionSettings::default();
    assert_eq!(base.friction, 0.7);
    assert_eq!(base.ratio_weight, 1e-3);
    base.validate().unwrap();
    let field = |s: DistributionSettings| match s.validate() {
        Err(DistributionError::Invalid { field, .. }) => field,
        Ok(()) => "ok",
    };
    assert_eq!(
        field(DistributionSettings {
            friction: 0.0,
            ..base
        }),
        "friction"
    );
    assert_eq!(
        field(DistributionSettings {
            friction: f64::NAN,
            ..base
        }),
        "friction"
    );
    assert_eq!(
        field(DistributionSettings {
            ratio_weight: -1.0,
            ..base
        }),
        "ratio_weight"
    );
    let mut w = base.wrench_weight;
    w[4] = 0.0;
    assert_eq!(
        field(DistributionSettings {
            wrench_weight: w,
            ..base
        }),
        "wrench_weight[4]"
    );
    assert_eq!(
        field(DistributionSettings {
            regularization: 0.0,
            ..base
        }),
        "regularization"
    );
    assert_eq!(field(DistributionSettings { max_iter: 0, ..base }), "max_iter");
    // The tie-break weights must be positive: with a zero weight the optimum is no longer
    // unique (the split between limbs would be decided by round-off).
    assert_eq!(base.moment_ratio_weight, 0.1);
    assert_eq!(
        field(DistributionSettings {
            ratio_weight: 0.0,
            ..base
        }),
        "ratio_weight"
    );
    for bad in [0.0, -1.0, f64::INFINITY, f64::NAN] {
        assert_eq!(
            field(DistributionSettings {
                moment_ratio_weight: bad,
                ..base
            }),
            "moment_ratio_weight"
        );
    }
    assert_eq!(
        field(DistributionSettings {
            active_set_max_iter: 0,
            ..base
        }),
        "active_set_max_iter"
    );
    for bad in [0.0, 1.0, f64::NAN] {
        assert_eq!(
            field(DistributionSettings {
                clarabel_tolerance: bad,
                ..base
            }),
            "clarabel_tolerance"
        );
    }
    assert_eq!(base.solver, QpSolver::ActiveSet);
    let e = Distributor::new(DistributionSettings {
        friction: -1.0,
        ..base
    })
    .unwrap_err();
    assert!(e.to_string().contains("friction"));
    assert_eq!(e.static_message(), "must be finite and > 0");
    let mut d = Distributor::new(base).unwrap();
    assert!(d.set_friction(f64::INFINITY).is_err());
    assert_eq!(d.settings().friction, 0.7);
    d.set_friction(0.5).unwrap();
    assert_eq!(d.settings().friction, 0.5);
}

#[test]
fn status_codes_are_stable() {
    use clarabel::solver::SolverStatus as S;
    let codes = [
        (QpStatus::NotNeeded, 0),
        (QpStatus::Solved, 1),
        (
            QpStatus::InvalidInput {
                limb: None,
                field: InputField::Alpha,
            },
            2,
        ),
        (QpStatus::NoContact, 3),
        (QpStatus::SetupFailed, 4),
        (QpStatus::Panicked, 5),
        (QpStatus::NonFiniteSolution, 6),
        (QpStatus::Failed(S::PrimalInfeasible), 12),
        (QpStatus::Failed(S::AlmostSolved), 14),
        (QpStatus::Failed(S::MaxIterations), 17),
        (QpStatus::Failed(S::NumericalError), 19),
    ];
    for (s, c) in codes {
        assert_eq!(qp_status_code(&s), c, "{s}");
        assert_eq!(s.is_feasible(), c <= 1);
        assert!(!s.to_string().is_empty());
    }
}

// ---------------------------------------------------------------------------------------------
// 7. Allocations.

#[test]
fn no_cycle_allocates_including_the_first_qp_of_every_contact_shape() {
    let q = quadruped();
    let contacts = [Some(&q[0]), Some(&q[1]), Some(&q[2]), Some(&q[3])];
    let alpha = [ratio(0.3), ratio(0.3), ratio(0.2), ratio(0.2)];
    let c0 = allocated();
    let mut d = distributor();
    let built = allocated();
    // At the representative point Σ α_z p_i: every CoP at its contact origin.
    let inside = vertical_wrench(Vector3::new(0.22, 0.0, 0.04));
    assert_eq!(d.solve(&contacts, &inside, &alpha).status, QpStatus::NotNeeded);
    let before = allocated();
    for k in 0..1000 {
        let w = vertical_wrench(Vector3::new(0.22 + 1e-5 * k as f64, 0.0, 0.04));
        let r = d.solve(&contacts, &w, &alpha);
        assert_eq!(r.status, QpStatus::NotNeeded);
    }
    let after = allocated();
    assert_eq!(
        (after.0 - before.0, after.1 - before.1),
        (0, 0),
        "cheap path allocated"
    );

    // QP path: the first QP of this shape, re-solves, and new geometries of the shape.
    let outside = |k: usize| vertical_wrench(Vector3::new(0.9 + 0.001 * k as f64, 0.0, 0.04));
    let b0 = allocated();
    assert_eq!(d.solve(&contacts, &outside(0), &alpha).status, QpStatus::Solved);
    assert_eq!(d.last_qp().solver, QpSolver::ActiveSet);
    for k in 1..=20 {
        assert_eq!(d.solve(&contacts, &outside(k), &alpha).status, QpStatus::Solved);
    }
    let mut moved = q[2].clone();
    for k in 0..10 {
        moved.position.x = 0.55 + 0.01 * (k + 1) as f64;
        let contacts = [Some(&q[0]), Some(&q[1]), Some(&moved), Some(&q[3])];
        assert_eq!(d.solve(&contacts, &outside(k), &alpha).status, QpStatus::Solved);
    }
    assert_eq!(allocated(), b0, "QP cycles allocated");

    // The first QP of every other shape: single supports, hands only, three limbs, the
    // largest polygons (8 vertices, 4 limbs: 128 λ) and tilted contacts.
    let tilt = (Rotation3::from_axis_angle(&Vector3::y_axis(), -0.4)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), 0.2))
    .into_inner();
    let octagon: Vec<[f64; 2]> = (0..MAX_VERTICES)
        .map(|k| {
            let a = 2.0 * std::f64::consts::PI * k as f64 / MAX_VERTICES as f64;
            [0.1 * a.cos(), 0.06 * a.sin()]
        })
        .collect();
    let big = [
        contact(Vector3::new(0.0, 0.1, 0.0), Matrix3::identity(), &octagon),
        contact(Vector3::new(0.0, -0.1, 0.0), Matrix3::identity(), &octagon),
        contact(Vector3::new(0.5, 0.25, 0.4), tilt, &octagon),
        contact(Vector3::new(0.5, -0.25, 0.4), tilt, &octagon),
    ];
    let shapes: [[Option<&Contact>; LIMB_COUNT]; 7] = [
        [Some(&q[0]), None, None, None],
        [None, Some(&q[1]), None, None],
        [None, None, Some(&q[2]), Some(&q[3])],
        [Some(&q[0]), Some(&q[1]), Some(&q[2]), None],
        [Some(&big[0]), Some(&big[1]), Some(&big[2]), Some(&big[3])],
        [Some(&big[0]), None, Some(&big[2]), None],
        [Some(&q[0]), Some(&q[1]), None, None],
    ];
    let b0 = allocated();
    let mut cold_max = 0;
    for (n, set) in shapes.iter().enumerate() {
        let mut a = [Vector3::zeros(); LIMB_COUNT];
        let k = set.iter().flatten().count() as f64;
        for (ai, c) in a.iter_mut().zip(set) {
            if c.is_some() {
                *ai = ratio(1.0 / k);
            }
        }
        // Tangential force, yaw moment and a ZMP just outside the feet: many edges active.
        let f = Vector3::new(0.3 * MASS * G, -0.2 * MASS * G, MASS * G);
        let zmp = Vector3::new(0.15, 0.05, 0.0);
        let w = Wrench {
            force: f,
            moment: zmp.cross(&f) + Vector3::new(0.0, 0.0, 8.0),
        };
        let r = d.solve(set, &w, &a);
        assert_eq!(r.status, QpStatus::Solved, "shape {n}");
        cold_max = cold_max.max(d.last_iterations());
    }
    let b1 = allocated();
    println!(
        "Distributor::new: {} allocations / {} bytes; QP cycles: {} allocations; largest cold \
         solve {cold_max} least-squares solves",
        built.0 - c0.0,
        built.1 - c0.1,
        b1.0 - b0.0
    );
    assert_eq!(b1, b0, "the first QP of a new contact shape allocated");
    assert_eq!((d.fallbacks(), d.rebuilds()), (0, 0));

    // Failure path with invalid input does not allocate either.
    let mut bad = inside;
    bad.force.z = f64::NAN;
    let c0 = allocated();
    let r = d.solve(&contacts, &bad, &alpha);
    assert_eq!(allocated(), c0);
    assert_eq!(qp_status_code(&r.status), 2);

    // A clarabel fallback allocates (documented): the counters tell such cycles apart.
    let mut f = Distributor::new(DistributionSettings {
        active_set_max_iter: 1,
        ..*d.settings()
    })
    .unwrap();
    let c0 = allocated();
    assert_eq!(f.solve(&contacts, &outside(50), &alpha).status, QpStatus::Solved);
    let c1 = allocated();
    println!(
        "clarabel fallback (4 limbs, 56 λ): {} allocations / {} bytes",
        c1.0 - c0.0,
        c1.1 - c0.1
    );
    assert!(c1.0 > c0.0, "the clarabel fallback is expected to allocate");
    assert_eq!((f.fallbacks(), f.rebuilds()), (1, 1));
}

// ---------------------------------------------------------------------------------------------
// Timing report (not asserted): `cargo test --release --test distribution -- --ignored --nocapture`.

/// CPU time of this thread [s] (Linux: CLOCK_THREAD_CPUTIME_ID, so that time spent waiting
/// for the CPU on a loaded machine is not counted); wall-clock time elsewhere.
fn thread_time() -> f64 {
    #[cfg(all(target_os = "linux", target_pointer_width = "64"))]
    {
        #[repr(C)]
        struct Timespec {
            sec: i64,
            nsec: i64,
        }
        unsafe extern "C" {
            fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
        }
        const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
        let mut ts = Timespec { sec: 0, nsec: 0 };
        // SAFETY: valid pointer to a timespec-layout struct.
        if unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) } == 0 {
            return ts.sec as f64 + ts.nsec as f64 * 1e-9;
        }
    }
    use std::sync::OnceLock;
    static T0: OnceLock<std::time::Instant> = OnceLock::new();
    T0.get_or_init(std::time::Instant::now).elapsed().as_secs_f64()
}

#[test]
#[ignore = "timing report, run with --release --ignored --nocapture"]
fn report_qp_timing() {
    let square = [[0.04, 0.04], [-0.04, 0.04], [-0.04, -0.04], [0.04, -0.04]];
    let q = quadruped();
    let hl = contact(Vector3::new(0.55, 0.2, 0.1), Matrix3::identity(), &square);
    let hr = contact(Vector3::new(0.55, -0.2, 0.1), Matrix3::identity(), &square);
    type Case<'a> = (
        &'a str,
        [Option<&'a Contact>; LIMB_COUNT],
        [Vector3<f64>; LIMB_COUNT],
        f64,
    );
    let cases: [Case; 2] = [
        (
            "2 limbs x 4 vertices (32 λ)",
            [Some(&q[0]), Some(&q[1]), None, None],
            [ratio(0.9), ratio(0.1), ratio(0.0), ratio(0.0)],
            0.0,
        ),
        (
            "4 limbs x 4 vertices (64 λ)",
            [Some(&q[0]), Some(&q[1]), Some(&hl), Some(&hr)],
            [ratio(0.3), ratio(0.3), ratio(0.2), ratio(0.2)],
            0.9,
        ),
    ];
    const BATCH: usize = 50;
    for (name, contacts, alpha, x0) in cases {
        let mut d = distributor();
        let w = |k: usize| {
            let s = (k % 200) as f64 / 200.0;
            vertical_wrench(Vector3::new(x0 + 0.3 * s, -0.02 + 0.02 * (7.0 * s).sin(), 0.0))
        };
        assert_eq!(d.solve(&contacts, &w(0), &alpha).status, QpStatus::Solved);
        let mut batches = Vec::with_capacity(40);
        let mut iters = 0u64;
        for b in 0..40 {
            let t = thread_time();
            for k in 0..BATCH {
                let r = d.solve(&contacts, &w(b * BATCH + k), &alpha);
                assert_eq!(r.status, QpStatus::Solved, "{name}");
                iters += d.last_iterations() as u64;
            }
            batches.push((thread_time() - t) * 1e6 / BATCH as f64);
        }
        batches.sort_by(|a, b| a.total_cmp(b));
        println!(
            "{name}: thread CPU time per QP cycle: best batch {:.1} µs, median batch {:.1} µs, worst batch {:.1} µs; \
             {:.1} active-set least-squares solves (benches/qp.rs times them properly)",
            batches[0],
            batches[batches.len() / 2],
            batches[batches.len() - 1],
            iters as f64 / (40 * BATCH) as f64
        );
        // Cheap path.
        let w = vertical_wrench(Vector3::new(0.0, 0.0, 0.0));
        let alpha = [ratio(0.5), ratio(0.5), ratio(0.0), ratio(0.0)];
        let both = [contacts[0], contacts[1], None, None];
        let t = thread_time();
        for _ in 0..100_000 {
            std::hint::black_box(d.solve(std::hint::black_box(&both), &w, &alpha));
        }
        println!(
            "  cheap check (2 limbs): {:.3} µs per call",
            (thread_time() - t) * 1e6 / 100_000.0
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Randomised sweep: realisable wrenches are reproduced, every result satisfies eq. 6-9.

#[test]
fn random_sweep_reproduces_realisable_wrenches_and_keeps_every_invariant() {
    let q = quadruped();
    let tilt = (Rotation3::from_axis_angle(&Vector3::y_axis(), -0.4)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), 0.3))
    .into_inner();
    let slope_hand = contact(Vector3::new(0.5, 0.25, 0.5), tilt, &HAND);
    let yawed = contact(
        Vector3::new(0.2, -0.15, 0.03),
        Rotation3::from_axis_angle(&Vector3::z_axis(), -0.4).into_inner(),
        &SOLE,
    );
    let configs: [[Option<&Contact>; LIMB_COUNT]; 4] = [
        [Some(&q[0]), None, None, None],
        [Some(&q[0]), Some(&yawed), None, None],
        [Some(&q[0]), Some(&q[1]), Some(&q[2]), Some(&q[3])],
        [Some(&q[0]), Some(&yawed), Some(&slope_hand), Some(&q[3])],
    ];
    let mut rng = rng(12345);
    let mut d = distributor();
    // Verifier: always solves the QP, so that every split the cheap check accepted is shown
    // realisable by vertex forces (eq. 6-8) independently of the check's reasoning.
    let mut verify = Distributor::new(DistributionSettings {
        friction: MU,
        always_solve: true,
        ..Default::default()
    })
    .unwrap();
    let (mut solved, mut cheap) = (0, 0);
    let mut worst = (0.0f64, 0.0f64);
    for case in 0..240 {
        let contacts = configs[case % configs.len()];
        let mut alpha = [Vector3::zeros(); LIMB_COUNT];
        let mut sum = 0.0;
        for i in 0..LIMB_COUNT {
            if contacts[i].is_some() {
                alpha[i] = ratio(uniform(&mut rng, 0.05, 1.0));
                sum += alpha[i].x;
            }
        }
        for a in &mut alpha {
            *a /= sum;
        }
        let realisable = case % 2 == 0;
        let desired = if realisable {
            // A random non-negative combination of the pyramid edges (eq. 6-7): realisable.
            let mut w = Wrench::default();
            for c in contacts.iter().flatten() {
                let scale = uniform(&mut rng, 0.0, 400.0);
                for j in 0..c.n_vertices {
                    let v = c.vertices[j];
                    let p = c.position + c.rotation * Vector3::new(v.x, v.y, 0.0);
                    let t = Vector3::new(uniform(&mut rng, -1.0, 1.0), uniform(&mut rng, -1.0, 1.0), 0.0);
                    let t = t * (MU * rng.f64() / (t.x.abs() + t.y.abs()).max(1e-9));
                    let f = c.rotation * (Vector3::new(t.x, t.y, 1.0) * scale * rng.f64());
                    w.force += f;
                    w.moment += p.cross(&f);
                }
            }
            w
        } else {
            let f = Vector3::new(uniform(&mut rng, -0.9, 0.9), uniform(&mut rng, -0.9, 0.9), 1.0)
                * MASS
                * G
                * uniform(&mut rng, 0.5, 1.5);
            let zmp = Vector3::new(uniform(&mut rng, -0.4, 0.9), uniform(&mut rng, -0.4, 0.4), 0.0);
            Wrench {
                force: f,
                moment: zmp.cross(&f) + Vector3::new(0.0, 0.0, uniform(&mut rng, -5.0, 5.0)),
            }
        };
        let r = d.solve(&contacts, &desired, &alpha);
        let scale = desired.force.norm();
        match r.status {
            QpStatus::NotNeeded => {
                cheap += 1;
                assert_close(&r.total.force, &desired.force, 1e-9 * scale, "cheap path force");
                assert_close(
                    &r.total.moment,
                    &desired.moment,
                    1e-9 * scale,
                    "cheap path moment",
                );
                let v = verify.solve(&contacts, &desired, &alpha);
                assert_eq!(v.status, QpStatus::Solved);
                assert!(v.feasible_input);
                check_vertex_forces(&verify, &v, &contacts, MU, scale);
                assert_close(
                    &v.total.force,
                    &desired.force,
                    1e-6 * scale,
                    "accepted split realisable: force",
                );
                // The optimum is unique and a realisable α-split has zero cost: the forced QP
                // returns the α-split itself, limb by limb (moments included).
                for i in 0..LIMB_COUNT {
                    assert_close(&v.limbs[i].force, &r.limbs[i].force, 1e-6 * scale, "QP = α-split");
                    assert_close(
                        &v.limbs[i].moment,
                        &r.limbs[i].moment,
                        1e-6 * scale,
                        "QP = α-split",
                    );
                }
                assert_close(
                    &v.total.moment,
                    &desired.moment,
                    1e-4 * scale,
                    "accepted split realisable: moment",
                );
                // Per limb too: each accepted limb wrench is realisable on its own contact.
                for (i, c) in contacts.iter().enumerate() {
                    let Some(c) = c else { continue };
                    let mut one = [None; LIMB_COUNT];
                    one[i] = Some(*c);
                    let mut a1 = [Vector3::zeros(); LIMB_COUNT];
                    a1[i] = ratio(1.0);
                    let f = r.limbs[i].force;
                    let w = Wrench {
                        force: f,
                        moment: c.position.cross(&f) + r.limbs[i].moment,
                    };
                    let v = verify.solve(&one, &w, &a1);
                    assert_eq!(v.status, QpStatus::Solved);
                    let s1 = f.norm().max(1e-9);
                    assert_close(
                        &v.total.force,
                        &f,
                        1e-6 * s1,
                        "accepted limb wrench realisable: force",
                    );
                    assert_close(
                        &v.total.moment,
                        &w.moment,
                        1e-4 * s1,
                        "accepted limb wrench realisable: moment",
                    );
                }
            }
            QpStatus::Solved => {
                solved += 1;
                check_vertex_forces(&d, &r, &contacts, MU, scale);
            }
            s => panic!("case {case}: {s}"),
        }
        let again = recompute_total(&r, &contacts);
        assert_close(&again.force, &r.total.force, 1e-9 * scale, "recomputed force");
        assert_close(&again.moment, &r.total.moment, 1e-9 * scale, "recomputed moment");
        if realisable && scale > 1.0 {
            let ef = (r.total.force - desired.force).norm() / scale;
            let en = (r.total.moment - desired.moment).norm() / scale;
            worst = (worst.0.max(ef), worst.1.max(en));
            assert!(
                ef <= 1e-6,
                "case {case}: realisable force not reproduced, relative error {ef:e}"
            );
            assert!(
                en <= 1e-4,
                "case {case}: realisable moment not reproduced, error {en:e} m"
            );
        }
    }
    println!(
        "sweep: {solved} QPs, {cheap} cheap, {} fallbacks, {} geometry updates; \
         worst realisable errors: force {:.1e} (relative), moment {:.1e} m",
        d.fallbacks(),
        d.geometry_updates(),
        worst.0,
        worst.1
    );
    assert!(
        solved > 60 && cheap > 0,
        "sweep must exercise both paths ({solved} QPs, {cheap} cheap)"
    );
    // Every QP solved by the active-set method (no clarabel fallback); the configurations
    // change from case to case, so the geometry is reloaded often.
    assert_eq!((d.rebuilds(), d.fallbacks()), (0, 0));
    assert_eq!((verify.rebuilds(), verify.fallbacks()), (0, 0));
    assert!(d.geometry_updates() > 20);
}

// ---------------------------------------------------------------------------------------------
// State save/restore (FMU): serde keeps everything but the solvers.

#[test]
fn serde_round_trip_keeps_the_last_feasible_result() {
    let (l, rr) = (sole(0.0, 0.1), sole(0.0, -0.1));
    let contacts = [Some(&l), Some(&rr), None, None];
    let alpha = [ratio(0.9), ratio(0.1), ratio(0.0), ratio(0.0)];
    let mut d = distributor();
    let r = d.solve(&contacts, &vertical_wrench(Vector3::new(0.02, 0.0, 0.0)), &alpha);
    assert_eq!(r.status, QpStatus::Solved);
    let mut bad = vertical_wrench(Vector3::zeros());
    bad.moment.x = f64::NAN;
    let failed = d.solve(&contacts, &bad, &alpha);
    let bytes = postcard::to_allocvec(&d).unwrap();
    let mut back: Distributor = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(back.last_feasible(), d.last_feasible());
    assert_eq!(back.last_failure(), Some(failed.status));
    assert_eq!(back.settings(), d.settings());
    assert_eq!((back.rebuilds(), back.qp_solves(), back.failures()), (0, 1, 1));
    assert_eq!(back.vertex_forces(0), d.vertex_forces(0));
    assert_eq!(back.last_qp(), d.last_qp());
    // The restored distributor (warm start included) answers bit for bit the same.
    let w = vertical_wrench(Vector3::new(0.05, -0.01, 0.0));
    let (a, b) = (d.solve(&contacts, &w, &alpha), back.solve(&contacts, &w, &alpha));
    assert_eq!(a, b, "restored");
    assert_eq!(back.vertex_forces(1), d.vertex_forces(1));
    // A clarabel status survives the round trip too.
    let s = QpStatus::Failed(clarabel::solver::SolverStatus::InsufficientProgress);
    let t: QpStatus = postcard::from_bytes(&postcard::to_allocvec(&s).unwrap()).unwrap();
    assert_eq!(t, s);
    // Invalid settings are refused on restore.
    let mut broken = distributor();
    broken.set_friction(0.5).unwrap();
    let mut bytes = postcard::to_allocvec(&broken).unwrap();
    let mu = 0.5f64.to_le_bytes();
    let at = bytes.windows(8).position(|w| w == mu).unwrap();
    bytes[at..at + 8].copy_from_slice(&(-1.0f64).to_le_bytes());
    assert!(postcard::from_bytes::<Distributor>(&bytes).is_err());
}

// ---------------------------------------------------------------------------------------------
// The active-set method against clarabel (issue 10): random contact configurations and the
// QPs of the generator's scenarios; KKT conditions checked from the limb wrenches alone.

/// Optimality of limb wrenches for the QP of the module docs, evaluated here from the
/// documented objective (independently of the solver code), in normalised units:
/// J = Σ w_f² (F − f_d)² + Σ w_n² (N_δ − n_δ)² + ρ Σ ‖f_i − α_i f_d‖² + ρ_n Σ ‖n_i − n_i^α‖²
/// (everything divided by the scale s). With g_i = ∂J/∂(f_i, n_i), the gradient with respect
/// to a pyramid edge magnitude is ∂J/∂λ = e · (g_f + g_n × R v), and the complementarity
/// Σ λ ∂J/∂λ = Σ_i g_i · (f_i, n_i) needs no λ.
#[derive(Debug)]
struct Kkt {
    objective: f64,
    /// min over all edges of ∂J/∂λ (dual feasibility: ≥ 0 up to round-off).
    min_gradient: f64,
    /// Σ λ ∂J/∂λ (0 at the optimum).
    complementarity: f64,
}

fn kkt(
    s: &DistributionSettings,
    contacts: &[Option<&Contact>; LIMB_COUNT],
    desired: &Wrench,
    alpha: &[Vector3<f64>; LIMB_COUNT],
    limbs: &[Wrench; LIMB_COUNT],
) -> Kkt {
    let mut position = [Vector3::zeros(); LIMB_COUNT];
    let (mut c, mut n_points) = (Vector3::zeros(), 0.0);
    let (mut num, mut den) = (Vector3::zeros(), 0.0);
    for (i, ct) in contacts.iter().enumerate() {
        let Some(ct) = ct else { continue };
        position[i] = ct.position;
        num += ct.position * alpha[i].z;
        den += alpha[i].z;
        for v in &ct.vertices[..ct.n_vertices] {
            c += ct.position + ct.rotation * Vector3::new(v.x, v.y, 0.0);
            n_points += 1.0;
        }
    }
    c /= n_points;
    let mut radius = 0.0f64;
    for ct in contacts.iter().flatten() {
        for v in &ct.vertices[..ct.n_vertices] {
            radius = radius.max((ct.position + ct.rotation * Vector3::new(v.x, v.y, 0.0) - c).norm());
        }
    }
    let rep = num / den;
    let f_d = desired.force;
    let n_c = desired.moment - c.cross(&f_d);
    let scale = f_d.norm().max(n_c.norm());
    let mut delta = zmp_on_plane(desired, rep.z).unwrap_or(rep) - c;
    if delta.norm() > radius + 1.0 {
        delta *= (radius + 1.0) / delta.norm();
    }
    let split = distribute(desired, alpha, &position);
    let w = &s.wrench_weight;
    let (wf, wn) = (Vector3::new(w[0], w[1], w[2]), Vector3::new(w[3], w[4], w[5]));
    let (mut f, mut n) = (Vector3::zeros(), Vector3::zeros());
    for i in 0..LIMB_COUNT {
        if contacts[i].is_some() {
            f += limbs[i].force / scale;
            n += (position[i] - c - delta).cross(&(limbs[i].force / scale)) + limbs[i].moment / scale;
        }
    }
    let ef = f - f_d / scale;
    let en = n - (n_c - delta.cross(&f_d)) / scale;
    let mut objective = wf.component_mul(&ef).norm_squared() + wn.component_mul(&en).norm_squared();
    let a = 2.0 * wf.component_mul(&wf).component_mul(&ef);
    let b = 2.0 * wn.component_mul(&wn).component_mul(&en);
    let (mut min_gradient, mut complementarity) = (f64::INFINITY, 0.0);
    let mu = s.friction;
    let k = 1.0 / (1.0 + mu * mu).sqrt();
    let edges = [
        Vector3::new(mu, 0.0, 1.0) * k,
        Vector3::new(-mu, 0.0, 1.0) * k,
        Vector3::new(0.0, mu, 1.0) * k,
        Vector3::new(0.0, -mu, 1.0) * k,
    ];
    for (i, ct) in contacts.iter().enumerate() {
        let Some(ct) = ct else { continue };
        let (fi, ni) = (limbs[i].force / scale, limbs[i].moment / scale);
        let (df, dn) = (fi - split[i].force / scale, ni - split[i].moment / scale);
        objective += s.ratio_weight * df.norm_squared() + s.moment_ratio_weight * dn.norm_squared();
        let gf = a + b.cross(&(position[i] - c - delta)) + 2.0 * s.ratio_weight * df;
        let gn = b + 2.0 * s.moment_ratio_weight * dn;
        complementarity += gf.dot(&fi) + gn.dot(&ni);
        for v in &ct.vertices[..ct.n_vertices] {
            let arm = ct.rotation * Vector3::new(v.x, v.y, 0.0);
            for e in &edges {
                let e = ct.rotation * e;
                min_gradient = min_gradient.min(e.dot(&(gf + gn.cross(&arm))));
            }
        }
    }
    Kkt {
        objective,
        min_gradient,
        complementarity,
    }
}

/// The clarabel reference of the comparisons: fresh solver per QP, tolerances 1e-12.
fn reference(s: DistributionSettings) -> Distributor {
    Distributor::new(DistributionSettings {
        solver: QpSolver::Clarabel,
        clarabel_tolerance: 1e-12,
        max_iter: 200,
        ..s
    })
    .unwrap()
}

/// Largest differences between two results: (limb force [N], limb moment [N m], total
/// force [N], total moment [N m], ZMP [m]).
fn differences(a: &DistributionResult, b: &DistributionResult) -> [f64; 5] {
    let mut d = [0.0f64; 5];
    for i in 0..LIMB_COUNT {
        d[0] = d[0].max((a.limbs[i].force - b.limbs[i].force).norm());
        d[1] = d[1].max((a.limbs[i].moment - b.limbs[i].moment).norm());
    }
    d[2] = (a.total.force - b.total.force).norm();
    d[3] = (a.total.moment - b.total.moment).norm();
    d[4] = (a.zmp - b.zmp).norm();
    d
}

/// Accuracy targets of issue 10: limb and total wrenches within 1e-3 N (N m), ZMP within
/// 1e-6 m of clarabel's solution.
const TARGETS: [f64; 5] = [1e-3, 1e-3, 1e-3, 1e-3, 1e-6];

/// Compare one active-set solution with the reference; returns the differences.
#[allow(clippy::too_many_arguments)]
fn compare(
    what: &str,
    d: &Distributor,
    a: &DistributionResult,
    c: &Distributor,
    b: &DistributionResult,
    contacts: &[Option<&Contact>; LIMB_COUNT],
    desired: &Wrench,
    alpha: &[Vector3<f64>; LIMB_COUNT],
    kkt_worst: &mut [f64; 2],
) -> [f64; 5] {
    assert_eq!(a.status, QpStatus::Solved, "{what}");
    let info = d.last_qp();
    assert_eq!(
        (info.solver, info.fallback),
        (QpSolver::ActiveSet, None),
        "{what}"
    );
    let kkt_res = info.kkt_residual.unwrap();
    assert!(
        kkt_res <= 1.0,
        "{what}: KKT residual {kkt_res} of the acceptance bound"
    );
    let diff = differences(a, b);
    for (k, (x, t)) in diff.iter().zip(TARGETS).enumerate() {
        assert!(
            *x <= t,
            "{what}: difference {k} to clarabel {x:e} > {t:e} ({diff:?})"
        );
    }
    // Objective: the active-set solution is at least as good as clarabel's (up to the
    // evaluation round-off of ‖C λ − d‖², ≈ 1e-16 ‖d‖ ‖r‖).
    let (ja, jc) = (info.objective, c.last_qp().objective);
    assert!(
        ja <= jc + 1e-12 * (1.0 + jc),
        "{what}: objective {ja:e} > clarabel's {jc:e}"
    );
    // Independent KKT check from the limb wrenches: ∂J/∂λ ≥ 0 and Σ λ ∂J/∂λ = 0, at the
    // round-off level of the gradient (≈ 1e-16 ‖C‖ ‖d‖ ≈ 1e-10).
    let k = kkt(d.settings(), contacts, desired, alpha, &a.limbs);
    assert!(
        (k.objective - ja).abs() <= 1e-9 * (1.0 + ja),
        "{what}: objective {k:?} vs {ja:e}"
    );
    assert!(k.min_gradient >= -1e-7, "{what}: dual infeasible {k:?}");
    assert!(k.complementarity.abs() <= 1e-7, "{what}: complementarity {k:?}");
    kkt_worst[0] = kkt_worst[0].min(k.min_gradient);
    kkt_worst[1] = kkt_worst[1].max(k.complementarity.abs());
    diff
}

/// A random contact polygon (limb frame): sole, finger triangle, square or a regular
/// 3..8-gon.
fn random_polygon(rng: &mut fastrand::Rng) -> Vec<[f64; 2]> {
    match (rng.f64() * 4.0) as usize {
        0 => SOLE.to_vec(),
        1 => HAND.to_vec(),
        2 => vec![[0.04, 0.04], [-0.04, 0.04], [-0.04, -0.04], [0.04, -0.04]],
        _ => {
            let n = 3 + (rng.f64() * 6.0) as usize;
            let r = uniform(rng, 0.03, 0.12);
            (0..n)
                .map(|k| {
                    let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                    [r * a.cos(), 0.7 * r * a.sin()]
                })
                .collect()
        }
    }
}

#[test]
fn active_set_equals_clarabel_on_random_contact_configurations() {
    let settings = DistributionSettings {
        always_solve: true,
        ..Default::default()
    };
    let mut rng = rng(7);
    let (mut n, mut skipped, mut worst, mut kkt_worst) = (0, 0, [0.0f64; 5], [0.0f64; 2]);
    let (mut iterations, mut iterations_max) = (0u64, 0u32);
    for case in 0..500 {
        // 1-4 limbs: feet near the origin, hands ahead, tilted up to 0.6 rad, yawed.
        let limbs = 1 + (rng.f64() * 4.0) as usize;
        let mut cs = Vec::new();
        for i in 0..limbs {
            let tilt = if i >= 2 {
                uniform(&mut rng, 0.0, 0.6)
            } else {
                uniform(&mut rng, 0.0, 0.15)
            };
            let r = (Rotation3::from_axis_angle(&Vector3::z_axis(), uniform(&mut rng, -0.5, 0.5))
                * Rotation3::from_axis_angle(&Vector3::y_axis(), -tilt)
                * Rotation3::from_axis_angle(&Vector3::x_axis(), uniform(&mut rng, -0.1, 0.1)))
            .into_inner();
            let side = if i % 2 == 0 { 1.0 } else { -1.0 };
            let p = if i < 2 {
                Vector3::new(
                    uniform(&mut rng, -0.2, 0.3),
                    side * 0.1 + uniform(&mut rng, -0.05, 0.05),
                    uniform(&mut rng, -0.02, 0.05),
                )
            } else {
                Vector3::new(
                    uniform(&mut rng, 0.3, 0.6),
                    side * 0.25,
                    uniform(&mut rng, 0.0, 0.8),
                )
            };
            cs.push(contact(p, r, &random_polygon(&mut rng)));
        }
        let set: [Option<&Contact>; LIMB_COUNT] = std::array::from_fn(|i| cs.get(i));
        let mut alpha = [Vector3::zeros(); LIMB_COUNT];
        let mut sum = 0.0;
        for a in alpha.iter_mut().take(limbs) {
            *a = ratio(uniform(&mut rng, 0.05, 1.0));
            sum += a.x;
        }
        for a in &mut alpha {
            *a /= sum;
        }
        let mut d = Distributor::new(settings).unwrap();
        let mut c = reference(settings);
        // 6 consecutive cycles (warm starts) with a drifting CoM acceleration.
        let com0 = Vector3::new(
            uniform(&mut rng, -0.1, 0.5),
            uniform(&mut rng, -0.15, 0.15),
            uniform(&mut rng, 0.5, 0.9),
        );
        let acc0 = Vector3::new(
            uniform(&mut rng, -6.0, 6.0),
            uniform(&mut rng, -4.0, 4.0),
            uniform(&mut rng, -3.0, 3.0),
        );
        for k in 0..6 {
            let com = com0 + Vector3::new(0.003 * k as f64, 0.0, 0.0);
            let acc = acc0 + Vector3::new(0.05 * k as f64, -0.03 * k as f64, 0.0);
            let w = centroidal_wrench(MASS, G, &com, &acc);
            let a = d.solve(&set, &w, &alpha);
            let b = c.solve(&set, &w, &alpha);
            if b.status != QpStatus::Solved {
                // The reference did not reach 1e-12 (≈ 1 in 10 000 of these problems).
                skipped += 1;
                continue;
            }
            n += 1;
            iterations += d.last_iterations() as u64;
            iterations_max = iterations_max.max(d.last_iterations());
            let what = format!("case {case} cycle {k} ({limbs} limbs)");
            let diff = compare(&what, &d, &a, &c, &b, &set, &w, &alpha, &mut kkt_worst);
            for (x, y) in worst.iter_mut().zip(diff) {
                *x = x.max(y);
            }
        }
        assert_eq!(d.fallbacks(), 0, "case {case}");
    }
    println!(
        "random: {n} QPs compared ({skipped} without a clarabel reference); largest differences \
         to clarabel: limb force {:.1e} N, limb moment {:.1e} N m, total force {:.1e} N, total \
         moment {:.1e} N m, ZMP {:.1e} m; KKT: min ∂J/∂λ {:.1e}, max |Σ λ ∂J/∂λ| {:.1e}; \
         least-squares solves: mean {:.2}, max {iterations_max}",
        worst[0],
        worst[1],
        worst[2],
        worst[3],
        worst[4],
        kkt_worst[0],
        kkt_worst[1],
        iterations as f64 / n as f64
    );
    assert!(n >= 2900 && skipped <= 3, "{n} compared, {skipped} skipped");
}

/// One cycle's QP input as the generator posed it, with the generator's output.
struct CycleQp {
    contacts: [Option<Contact>; LIMB_COUNT],
    desired: Wrench,
    alpha: [Vector3<f64>; LIMB_COUNT],
    out: Output,
}

/// Run the generator to the end of the plan (+1 s) and record every cycle's distribution
/// input: the phase's contacts, the centroidal wrench of the output's CoM and acceleration
/// (eq. 3) and the ratios, exactly as `Generator::step` passes them to its distributor.
fn record_run(mut g: Generator, mut input: impl FnMut(&Generator) -> StepInput) -> Vec<CycleQp> {
    let (m, gravity) = (g.params().mass, g.params().gravity);
    let mut v = Vec::new();
    while g.time() < g.plan_origin() + g.timeline().plan_end() + 1.0 {
        let i = input(&g);
        let o = *g.step(&i).unwrap();
        v.push(CycleQp {
            contacts: g.plan().phases[o.phase].contacts.clone(),
            desired: centroidal_wrench(m, gravity, &o.com, &o.com_acc),
            alpha: std::array::from_fn(|i| o.limbs[i].ratio),
            out: o,
        });
    }
    v
}

#[test]
fn scenario_qps_equal_clarabel_without_fallback() {
    let plan = Plan::default_plan();
    let biped = Plan::from_toml_str(&common::biped_toml(0.8, 0.2, 6, 0.2)).unwrap();
    let debounce = Params {
        contact_debounce: 1,
        ..Params::default()
    };
    let gen = |p: &Params, plan: &Plan| Generator::new(p.clone(), plan.clone()).unwrap();
    let runs = [
        (
            "default plan, every landing 0.1 s late",
            record_run(gen(&Params::default(), &plan), |g| {
                common::scripted_input(g, |_, j, t| t >= g.plan().phases[j].duration + 0.1 - 1e-9)
            }),
        ),
        (
            "default plan, no contact forces (every landing missed)",
            record_run(gen(&Params::default(), &plan), |_| StepInput {
                contact_sensing: true,
                ..StepInput::default()
            }),
        ),
        (
            "biped, early contacts (Fig. 8 b)",
            record_run(gen(&debounce, &biped), |g| {
                common::scripted_input(g, |_, j, t| j % 2 == 0 || t >= 0.6 - 1e-9)
            }),
        ),
        (
            "biped, late contacts (Fig. 8 c)",
            record_run(gen(&debounce, &biped), |g| {
                common::scripted_input(g, |_, j, t| j % 2 == 0 || t >= 1.0 - 1e-9)
            }),
        ),
    ];
    let mut total = 0;
    for (name, run) in &runs {
        let settings = DistributionSettings {
            friction: Params::default().friction,
            ..Default::default()
        };
        // Replaying every cycle (cheap ones too) gives the distributor the generator's
        // history: the results are the generator's outputs bit for bit, so these QPs are the
        // generator's own.
        let mut d = Distributor::new(settings).unwrap();
        let mut c = reference(settings);
        let (mut qps, mut worst, mut kkt_worst, mut max_iter) = (0, [0.0f64; 5], [0.0f64; 2], 0);
        for (k, q) in run.iter().enumerate() {
            let set: [Option<&Contact>; LIMB_COUNT] = std::array::from_fn(|i| q.contacts[i].as_ref());
            let a = d.solve(&set, &q.desired, &q.alpha);
            assert_eq!(a.status, q.out.qp_status, "{name} cycle {k}");
            assert_eq!(a.zmp, q.out.feasible_zmp, "{name} cycle {k}");
            for i in 0..LIMB_COUNT {
                assert_eq!(a.limbs[i], q.out.limbs[i].wrench, "{name} cycle {k}");
            }
            if a.status == QpStatus::NotNeeded {
                continue;
            }
            qps += 1;
            max_iter = max_iter.max(d.last_iterations());
            let b = c.solve(&set, &q.desired, &q.alpha);
            assert_eq!(b.status, QpStatus::Solved, "{name} cycle {k}: reference");
            let what = format!("{name} cycle {k}");
            let diff = compare(&what, &d, &a, &c, &b, &set, &q.desired, &q.alpha, &mut kkt_worst);
            for (x, y) in worst.iter_mut().zip(diff) {
                *x = x.max(y);
            }
        }
        println!(
            "{name}: {qps} QPs in {} cycles, {} fallbacks, ≤ {max_iter} least-squares solves; \
             largest differences to clarabel: limb force {:.1e} N, limb moment {:.1e} N m, ZMP \
             {:.1e} m; KKT: min ∂J/∂λ {:.1e}, max |Σ λ ∂J/∂λ| {:.1e}",
            run.len(),
            d.fallbacks(),
            worst[0],
            worst[1],
            worst[4],
            kkt_worst[0],
            kkt_worst[1]
        );
        assert_eq!((d.fallbacks(), d.rebuilds(), d.failures()), (0, 0, 0), "{name}");
        assert!(qps > 200, "{name}: only {qps} QPs");
        total += qps;
    }
    assert!(total > 2500, "{total} scenario QPs");
}

// ---------------------------------------------------------------------------------------------
// Deterministic state (issue 10): everything that influences later results is in the state.

/// Bits of everything a cycle reports (results, diagnostics, vertex forces).
fn bits(d: &Distributor, r: &DistributionResult) -> Vec<u64> {
    let mut v = vec![qp_status_code(&r.status) as u64, r.feasible_input as u64];
    let mut vec3 = |x: &Vector3<f64>| v.extend(x.iter().map(|c| c.to_bits()));
    for w in &r.limbs {
        vec3(&w.force);
        vec3(&w.moment);
    }
    vec3(&r.total.force);
    vec3(&r.total.moment);
    vec3(&r.zmp);
    for i in 0..LIMB_COUNT {
        for f in d.vertex_forces(i) {
            vec3(f);
        }
    }
    let q = d.last_qp();
    v.extend([
        q.iterations as u64,
        q.passive as u64,
        q.objective.to_bits(),
        q.kkt_residual.map_or(0, f64::to_bits),
        q.fallback.is_some() as u64,
    ]);
    v.extend([
        d.qp_solves(),
        d.fallbacks(),
        d.failures(),
        d.rebuilds(),
        d.geometry_updates(),
    ]);
    v
}

/// A walk-like sequence of QPs over changing shapes: double support with the ZMP circling
/// beyond the feet, single supports, four limbs.
fn sequence(k: usize) -> (Vec<Contact>, Wrench, [Vector3<f64>; LIMB_COUNT]) {
    let q = quadruped();
    let t = k as f64 * 0.005;
    let zmp = Vector3::new(0.2 * (7.0 * t).cos(), 0.25 * (5.0 * t).sin(), 0.0);
    let f = Vector3::new(30.0 * (3.0 * t).sin(), 10.0, MASS * G);
    let w = Wrench {
        force: f,
        moment: zmp.cross(&f) + Vector3::new(0.0, 0.0, 3.0 * (11.0 * t).sin()),
    };
    match (k / 40) % 4 {
        0 => (
            vec![q[0].clone(), q[1].clone()],
            w,
            [ratio(0.7), ratio(0.3), ratio(0.0), ratio(0.0)],
        ),
        1 => (
            vec![q[0].clone()],
            w,
            [ratio(1.0), ratio(0.0), ratio(0.0), ratio(0.0)],
        ),
        2 => (q.to_vec(), w, [ratio(0.3), ratio(0.3), ratio(0.2), ratio(0.2)]),
        _ => {
            let mut c = vec![q[0].clone(), q[1].clone()];
            c[1].position.x += 0.2;
            (c, w, [ratio(0.4), ratio(0.6), ratio(0.0), ratio(0.0)])
        }
    }
}

fn step_seq(d: &mut Distributor, k: usize) -> Vec<u64> {
    let (cs, w, alpha) = sequence(k);
    let set: [Option<&Contact>; LIMB_COUNT] = std::array::from_fn(|i| cs.get(i));
    let r = d.solve(&set, &w, &alpha);
    assert!(r.status.is_feasible(), "cycle {k}: {}", r.status);
    bits(d, &r)
}

#[test]
fn clone_and_postcard_restore_mid_sequence_continue_bit_identically() {
    // Default settings, and a low iteration cap so that some cycles fall back to clarabel
    // (the fallback must not depend on history either).
    for cap in [ACTIVE_SET_MAX_ITER_DEFAULT, 4] {
        let settings = DistributionSettings {
            active_set_max_iter: cap,
            ..Default::default()
        };
        let mut d = Distributor::new(settings).unwrap();
        for k in 0..150 {
            step_seq(&mut d, k);
        }
        let bytes = postcard::to_allocvec(&d).unwrap();
        assert_eq!(
            bytes,
            postcard::to_allocvec(&d.clone()).unwrap(),
            "clone serializes alike"
        );
        let mut restored: Distributor = postcard::from_bytes(&bytes).unwrap();
        let mut cloned = d.clone();
        // A distributor without the history (same settings) shows that the state matters.
        let mut fresh = Distributor::new(settings).unwrap();
        let mut differs = 0;
        for k in 150..320 {
            let a = step_seq(&mut d, k);
            assert_eq!(
                step_seq(&mut cloned, k),
                a,
                "cap {cap}: clone differs at cycle {k}"
            );
            assert_eq!(
                step_seq(&mut restored, k),
                a,
                "cap {cap}: restored differs at cycle {k}"
            );
            let f = step_seq(&mut fresh, k);
            differs += (f[..f.len() - 5] != a[..a.len() - 5]) as usize;
        }
        assert_eq!(
            postcard::to_allocvec(&restored).unwrap(),
            postcard::to_allocvec(&d).unwrap(),
            "cap {cap}: states after the continuation"
        );
        println!(
            "cap {cap}: {} fallbacks in 320 cycles; a distributor without the history differs in \
             {differs} of 170 cycles",
            d.fallbacks()
        );
        assert!(differs > 0, "cap {cap}: the warm start made no difference");
        if cap == 4 {
            assert!(d.fallbacks() > 10, "cap {cap}: {} fallbacks", d.fallbacks());
        } else {
            assert_eq!(d.fallbacks(), 0);
        }
        // Two identical runs serialize byte-identical states.
        let mut again = Distributor::new(settings).unwrap();
        for k in 0..320 {
            step_seq(&mut again, k);
        }
        assert_eq!(
            postcard::to_allocvec(&again).unwrap(),
            postcard::to_allocvec(&d).unwrap()
        );
    }
}

#[test]
fn a_fallback_answer_depends_on_the_problem_only() {
    // Every QP falls back (one least-squares solve allowed): clarabel, fresh each time.
    let settings = DistributionSettings {
        active_set_max_iter: 1,
        ..Default::default()
    };
    let mut d = Distributor::new(settings).unwrap();
    let mut results = Vec::new();
    for k in 0..40 {
        let before = d.fallbacks();
        let r = step_seq(&mut d, 100 + k);
        if d.fallbacks() > before {
            assert_eq!(d.last_qp().fallback, Some(ActiveSetFailure::IterationLimit));
            results.push((k, r));
        }
    }
    // Some warm starts are optimal right away (one least-squares solve): no fallback then.
    assert!(results.len() >= 30, "{} fallbacks", results.len());
    for (k, want) in &results {
        let mut fresh = Distributor::new(settings).unwrap();
        let got = step_seq(&mut fresh, 100 + k);
        assert_eq!(fresh.fallbacks(), 1);
        // Counters aside (the last 5 entries), the same bits as after the history.
        assert_eq!(got[..got.len() - 5], want[..want.len() - 5], "cycle {k}");
    }
}

// ---------------------------------------------------------------------------------------------
// The tie-break (issue 10): the split of the moments between limbs is decided on purpose.

#[test]
fn limbs_keep_the_moment_split_of_the_ratios_when_the_zmp_is_beyond_the_toes() {
    // Feet side by side, 50 % / 50 %: the α-split puts each foot's CoP 0.2 m ahead (beyond
    // the toe at 0.12 m) and 0.03 m to the left of its centre. The realisable optimum keeps
    // the shares and the lateral offsets of the α-split and clamps both CoPs to the toe line:
    // the moment of each foot deviates least from its α-split moment. (With the ε‖λ‖²
    // tie-break alone the lateral offsets of the two feet were decided by round-off: any
    // pair with the same sum.)
    let (l, rr) = (sole(0.0, 0.1), sole(0.0, -0.1));
    let contacts = [Some(&l), Some(&rr), None, None];
    let alpha = [ratio(0.5), ratio(0.5), ratio(0.0), ratio(0.0)];
    let desired = vertical_wrench(Vector3::new(0.2, 0.03, 0.0));
    for solver in [QpSolver::ActiveSet, QpSolver::Clarabel] {
        let mut d = reference(DistributionSettings::default());
        d.set_settings(DistributionSettings {
            solver,
            ..*d.settings()
        })
        .unwrap();
        let r = d.solve(&contacts, &desired, &alpha);
        assert_eq!(r.status, QpStatus::Solved);
        for (i, c) in [l.position, rr.position].iter().enumerate() {
            let f = r.limbs[i].force;
            let cop = Vector3::new(-r.limbs[i].moment.y / f.z, r.limbs[i].moment.x / f.z, 0.0);
            assert!(
                (f.z - desired.force.z / 2.0).abs() <= 1e-3,
                "{solver:?} foot {i}: {f:?}"
            );
            assert_close(&cop, &Vector3::new(0.12, 0.03, 0.0), 1e-6, "CoP offset");
            assert!(r.limbs[i].moment.z.abs() <= 1e-6, "{solver:?} foot {i}: yaw");
            let _ = c;
        }
        assert_close(&r.zmp, &Vector3::new(0.12, 0.03, 0.0), 1e-6, "feasible ZMP");
    }
}
