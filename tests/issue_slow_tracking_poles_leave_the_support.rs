//! Regression (found by the property test `short_term_poles` of `tests/ranges.rs`, which
//! draws the tracking time constants −ΔT/ln λ over the accepted range): the two slower
//! short-term poles (eq. 26) had a lower bound (time constant ≥ 50 ms) but none above, so
//! poles of 0.99965 and 0.99969 (time constants of 14.3 s and 16.0 s at 5 ms) were accepted;
//! with every landing missed the CoM then drifted 2.0 m from the centre of its contacts
//! (t = 5.665 s), outside the physical envelope (`Output::outside_envelope`).
//!
//! Fixed: the two larger poles must be at most exp(−ΔT / 2 s) (`MAX_TRACKING_TIME_CONSTANT`);
//! `tests/ranges.rs` now draws time constants over the accepted 50 ms … 2 s.

use multicontact_com::generator::params::{ParamError, MAX_TRACKING_TIME_CONSTANT};
use multicontact_com::{Generator, Params, Plan};

fn poles(fast: f64, tau: [f64; 2]) -> Params {
    let mut p = Params::default();
    p.short_term_poles = [fast, (-p.dt / tau[0]).exp(), (-p.dt / tau[1]).exp()];
    p
}

#[test]
fn the_found_poles_are_refused_naming_the_range() {
    let p = poles(0.9953612781543668, [14.30825710275371, 16.021688987514914]);
    match Generator::new(p, Plan::default_plan()) {
        Err(e) => {
            let m = e.to_string();
            assert!(
                m.contains("short_term_poles") && m.contains("exp(−dt / 2 s)"),
                "{m}"
            );
        }
        Ok(_) => panic!("poles with time constants of 14 and 16 s accepted"),
    }
}

#[test]
fn the_bound_is_a_time_constant_of_2_s() {
    let just_in = poles(0.015, [MAX_TRACKING_TIME_CONSTANT * 0.999, 0.33]);
    assert!(just_in.validate().is_ok());
    let just_out = poles(0.015, [MAX_TRACKING_TIME_CONSTANT * 1.001, 0.33]);
    assert!(matches!(just_out.validate(), Err(ParamError::OutOfRange { .. })));
}
