//! Regression (found by `cargo fuzz run fmu_state`, tests/fuzz): forged states whose reals
//! were all finite, whose plan, parameters and indices were valid, and whose trial cycle
//! stepped to finite outputs were accepted, but they diverged within the fuzzer's eight
//! cycles, and the FMU's own state then failed its load check:
//!
//! * one cached sweep coefficient g = u(E − 1) of a long-term window node (eq. 19-21) set to
//!   −6.6e7: the second cycle's right-foot force was −6.4e9 N;
//! * magnitudes far outside anything a run produces: the planned ZMP beyond 1e9 m after one
//!   cycle, the CoM acceleration infinite a few cycles later.
//!
//! Fixed: `check_restored` checks what the window caches against what it is derived from
//! (`LongTerm::cache_mismatch`: E = e^{ωΔT}, g = u(E − 1), the mixing q, ring mirrors; and
//! the nodes 0..=F against the plan re-sampled, the invariant of `window.rs`), the output
//! against the physical envelope before and after the trial cycle
//! (`Output::outside_envelope`), and every output of the trial cycle against
//! `MAX_OUTPUT_MAGNITUDE` (1e9 in SI units).

mod fmu_support;
use fmu_support::{assert_state_refused, forged_state, walked_10, Fmu, Slave, OK};

const DT: f64 = 0.005;

#[test]
fn a_state_with_a_window_coefficient_not_of_its_node_is_refused() {
    let mut s = walked_10("window-coefficient");
    // Ring slot 7 and its mirror 7 + (2F + 1) (F = 320): the ring stays self-consistent.
    let g = -65754257.98684573;
    let b = forged_state(
        &s,
        &[
            ("generator.long.coefs[7].g[0]", g),
            ("generator.long.coefs[648].g[0]", g),
        ],
    );
    assert_state_refused(&mut s, &b, &["long-term window", "sweep coefficients"]);
}

#[test]
fn a_state_with_a_window_node_not_of_the_plan_is_refused() {
    let mut s = walked_10("window-node");
    // A node's u moved by 1 cm in both ring copies: its coefficients no longer match it.
    let u = s.real("plannedZmp.x") + 0.01;
    let b = forged_state(
        &s,
        &[
            ("generator.long.nodes[340].u[0]", u),
            ("generator.long.nodes[981].u[0]", u),
        ],
    );
    assert_state_refused(&mut s, &b, &["long-term window", "window node"]);
}

#[test]
fn a_state_with_the_com_far_from_its_support_is_refused() {
    let mut s = walked_10("com-far");
    let b = forged_state(&s, &[("generator.output.com[0]", 900.0)]);
    assert_state_refused(&mut s, &b, &["not physical", "from the centre"]);
}

#[test]
fn the_envelope_and_the_bound_are_far_above_what_a_default_walk_outputs() {
    // Every real output of a 20 s default walk with an ideal plant stays below 1e9 / 1e4,
    // and inside the envelope with room.
    let mut s = Slave::new(Fmu::get(), "bound", false);
    s.init(0.0);
    let t = multicontact_com::fmi::variables::Table::get();
    use multicontact_com::fmi::variables::{Causality, VarType};
    let vrs: Vec<u32> = t
        .variables()
        .iter()
        .filter(|v| {
            v.causality == Causality::Output && v.ty == VarType::Real && !v.name.starts_with("computeTime")
        })
        .map(|v| v.vr)
        .collect();
    let (mut largest, mut farthest) = (0.0f64, 0.0f64);
    for _ in 0..4000 {
        s.feed_back_wrench();
        assert_eq!(s.step(DT), OK);
        let (st, vals) = s.get_reals(&vrs);
        assert_eq!(st, OK);
        largest = vals.iter().fold(largest, |m, v| m.max(v.abs()));
        let com = [s.real("com.x"), s.real("com.y")];
        let feet = ["leftFoot", "rightFoot"].map(|l| {
            [
                s.real(&format!("{l}.position.x")),
                s.real(&format!("{l}.position.y")),
            ]
        });
        let c = [(feet[0][0] + feet[1][0]) / 2.0, (feet[0][1] + feet[1][1]) / 2.0];
        farthest = farthest.max(((com[0] - c[0]).powi(2) + (com[1] - c[1]).powi(2)).sqrt());
    }
    assert!(largest < 1e5, "largest output magnitude {largest}");
    assert!(
        farthest < 0.5 * multicontact_com::generator::MAX_COM_DISTANCE,
        "CoM {farthest} m from the feet's centre"
    );
}
