//! Contact yaw (issue 12): R_ci of eq. 4 built from the normal and the yaw, the plan field
//! and its validation (finite, bounded; two feet standing at once must not overlap, their
//! soles turned by their yaws), and the force distribution on the rotated contact.

use multicontact_com::generator::distribution::{DistributionSettings, Distributor, QpStatus};
use multicontact_com::generator::plan::{
    rotation_from_normal, rotation_from_normal_yaw, Contact, Plan, PlanError,
};
use multicontact_com::generator::wrench::Wrench;
use nalgebra::{Vector2, Vector3};

const SOLE: [[f64; 2]; 4] = [[0.12, 0.07], [-0.12, 0.07], [-0.12, -0.07], [0.12, -0.07]];

fn two_feet(left: [f64; 2], left_yaw: f64, right: [f64; 2], right_yaw: f64) -> String {
    format!(
        "initial_com_height = 0.8\n[[phase]]\nduration = 1.0\n\
         [phase.contacts.left_foot]\nposition = [{}, {}, 0.0]\nyaw = {left_yaw}\nratio = 0.5\n\
         [phase.contacts.right_foot]\nposition = [{}, {}, 0.0]\nyaw = {right_yaw}\nratio = 0.5\n",
        left[0], left[1], right[0], right[1]
    )
}

#[test]
fn the_rotation_turns_the_sole_about_the_normal() {
    let plan = Plan::from_toml_str(&two_feet([0.0, 0.15], 0.5, [0.0, -0.15], -0.25)).unwrap();
    let c = plan.phases[0].contacts[0].as_ref().unwrap();
    assert_eq!(c.yaw, 0.5);
    let x = c.rotation.column(0);
    assert!((x - Vector3::new(0.5f64.cos(), 0.5f64.sin(), 0.0)).norm() < 1e-15);
    // The sole's front-left corner in the world (eq. 4: p_ij = p_i + R_ci c_i p_j).
    let v = c.world_vertex(0).unwrap();
    let want = Vector3::new(
        0.12 * 0.5f64.cos() - 0.07 * 0.5f64.sin(),
        0.15 + 0.12 * 0.5f64.sin() + 0.07 * 0.5f64.cos(),
        0.0,
    );
    assert!((v - want).norm() < 1e-15, "{v:?} vs {want:?}");
    // On a tilted surface the z column stays the normal and the yaw turns within the surface.
    let n = Vector3::new(0.2, -0.1, 1.0).normalize();
    let r0 = rotation_from_normal(&n).unwrap();
    let r = rotation_from_normal_yaw(&n, 1.0).unwrap();
    assert!((r.column(2) - n).norm() < 1e-15);
    assert!((r.column(0).dot(&r0.column(0)) - 1.0f64.cos()).abs() < 1e-15);
    assert!((r.column(0).dot(&r0.column(1)) - 1.0f64.sin()).abs() < 1e-15);
    assert!((r.transpose() * r - nalgebra::Matrix3::identity()).amax() < 1e-15);
    // Yaw 0 is today's rotation bit for bit.
    assert_eq!(rotation_from_normal_yaw(&n, 0.0), Some(r0));
}

#[test]
fn bad_yaws_are_rejected_naming_the_field_and_line() {
    for (yaw, needle) in [
        ("nan", "must be finite"),
        ("inf", "must be finite"),
        ("2e5", "|yaw| <= 100000 rad"),
    ] {
        let text =
            two_feet([0.0, 0.1], 0.0, [0.0, -0.1], 0.0).replacen("yaw = 0", &format!("yaw = {yaw}"), 1);
        match Plan::from_toml_str(&text) {
            Err(PlanError::Invalid {
                phase: 0,
                line: 6,
                field,
                message,
            }) => {
                assert_eq!(field, "phase[0].contacts.left_foot.yaw");
                assert!(message.contains(needle), "{message}");
            }
            other => panic!("yaw = {yaw}: {other:?}"),
        }
    }
    // A plan built in code: the rotation must be the one of its normal and yaw.
    let mut plan = Plan::from_toml_str(&two_feet([0.0, 0.1], 0.0, [0.0, -0.1], 0.0)).unwrap();
    plan.phases[0].contacts[1].as_mut().unwrap().yaw = 0.3;
    match plan.validate() {
        Err(PlanError::Invalid { field, message, .. }) => {
            assert_eq!(field, "phase[0].contacts.right_foot.rotation");
            assert!(message.contains("yaw = 0.3"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn overlapping_feet_are_rejected_naming_both_limbs_and_the_phase() {
    // Side by side 0.2 m apart the soles (0.14 m wide) are 6 cm apart; turned by 1.2 rad the
    // left sole reaches 0.137 m across and overlaps the right one.
    assert!(Plan::from_toml_str(&two_feet([0.0, 0.1], 0.0, [0.0, -0.1], 0.0)).is_ok());
    for (left, yaw) in [([0.0, 0.0], 0.0), ([0.0, 0.1], 1.2)] {
        match Plan::from_toml_str(&two_feet(left, yaw, [0.0, -0.1], 0.0)) {
            Err(PlanError::Invalid {
                phase: 0,
                field,
                message,
                ..
            }) => {
                assert_eq!(field, "phase[0].contacts");
                assert!(
                    message.contains("left_foot")
                        && message.contains("right_foot")
                        && message.contains("overlap in phase 0"),
                    "{message}"
                );
            }
            other => panic!("{left:?} yaw {yaw}: {other:?}"),
        }
    }
    // Just apart (a 1 mm gap across the turned soles) is accepted.
    let c = |x: f64, y: f64, yaw: f64| {
        let v: Vec<Vector2<f64>> = SOLE.iter().map(|p| Vector2::new(p[0], p[1])).collect();
        Contact::with_yaw(
            Vector3::new(x, y, 0.0),
            Vector3::z(),
            yaw,
            &v,
            Vector3::repeat(0.5),
        )
        .unwrap()
    };
    let q = std::f64::consts::FRAC_PI_2;
    assert!(!c(0.0, 0.0, q).overlaps(&c(0.0, -0.121 - 0.07, 0.0)));
    assert!(c(0.0, 0.0, q).overlaps(&c(0.0, -0.119 - 0.07, 0.0)));
}

#[test]
fn the_force_distribution_uses_the_rotated_sole() {
    // One foot turned by 90°: its sole is 0.14 m long along world x. A ZMP 0.1 m ahead is
    // inside the unturned sole (0.12) but not the turned one (0.07): the feasible ZMP stops
    // at the turned sole's edge.
    let v: Vec<Vector2<f64>> = SOLE.iter().map(|p| Vector2::new(p[0], p[1])).collect();
    let mg = 65.0 * 9.8;
    let f = Vector3::new(0.0, 0.0, mg);
    let desired = Wrench {
        force: f,
        moment: Vector3::new(0.1, 0.0, 0.0).cross(&f),
    };
    let alpha = [
        Vector3::repeat(1.0),
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
    ];
    for (yaw, want_x, status) in [
        (0.0, 0.1, QpStatus::NotNeeded),
        (std::f64::consts::FRAC_PI_2, 0.07, QpStatus::Solved),
    ] {
        let foot = Contact::with_yaw(Vector3::zeros(), Vector3::z(), yaw, &v, Vector3::repeat(1.0)).unwrap();
        let mut d = Distributor::new(DistributionSettings {
            friction: 0.7,
            ..Default::default()
        })
        .unwrap();
        let r = d.solve(&[Some(&foot), None, None, None], &desired, &alpha);
        assert_eq!(r.status, status, "yaw {yaw}");
        assert!(
            (r.zmp.x - want_x).abs() < 1e-6 && r.zmp.y.abs() < 1e-6,
            "yaw {yaw}: feasible ZMP {:?}",
            r.zmp
        );
    }
}
