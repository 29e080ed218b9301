//! Regression: a plant whose foot still reads loaded just after lift-off (or touches briefly
//! early in the swing) must not end the swing: such a force was latched as the landing, the
//! phase ended at its minimum and the foot was placed at the planned x/y 0.5 m away.

mod common;
use common::*;
use multicontact_com::generator::limb::Limb;
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;

#[test]
fn transient_force_before_the_landing_window_is_not_a_landing() {
    let params = Params {
        contact_debounce: 1,
        ..Params::default()
    };
    let plan = Plan::from_toml_str(&biped_toml(0.8, 0.2, 4, 0.25)).unwrap();
    // Swing limb: loaded for 10 ms after lift-off, unloaded, a 20 ms bump at 0.1 s, then the
    // real contact at the nominal 0.8 s.
    let mut s = Scripted::new(plan, params, |_l, j, t| {
        j % 2 == 0 || t < 0.01 || (0.1..0.12).contains(&t) || t >= 0.8 - 1e-9
    });
    s.run_to_end(1.0);
    for j in [1, 3, 5] {
        let n = s.out.iter().filter(|o| o.phase == j).count();
        assert_eq!(n, 160, "single support {j} lasted {} cycles, expected 0.8 s", n);
    }
    let o = s.out.last().unwrap();
    assert_eq!(o.missed_contacts, 0);
    let lf = o.limbs[Limb::LeftFoot.index()].position;
    assert!(
        (lf.x - 1.0).abs() < 1e-9 && lf.z.abs() < 1e-9,
        "left foot ended at {lf:?}"
    );
}
