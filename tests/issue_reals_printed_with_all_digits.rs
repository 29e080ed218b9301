//! Regression (issue 11 §3; the fuzz targets check every message, tests/fuzz): refused reals
//! are printed with Rust's `{}`, which writes 1e300 as a 1 and 300 zeros, so a message about
//! `communicationStepSize = 1e300` or a plan height of 1e300 carries a 301-digit number.
//! Print them in shortest round-trip form with an exponent (`{:e}` above 1e16, or `{:?}`).
//!
//! Fix (product): one formatting helper for reals in messages (FMI layer and plan/params
//! validation).

mod fmu_support;
use fmu_support::{Fmu, Slave, ERROR};
use multicontact_com::Plan;

/// Longest run of decimal digits in `s`.
fn longest_digit_run(s: &str) -> usize {
    s.split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0)
}

#[test]
#[ignore = "open: issue 11 §3, reals are printed with all their digits"]
fn a_huge_step_size_is_printed_short() {
    let mut s = Slave::new(Fmu::get(), "digits", false);
    s.init(0.0);
    assert_eq!(s.do_step_at(0.0, 1e300), ERROR);
    let msg = s.take_error().expect("logged");
    assert!(msg.contains("communicationStepSize"), "{msg}");
    assert!(
        longest_digit_run(&msg) <= 17,
        "{} digits in: {}",
        longest_digit_run(&msg),
        &msg[..200.min(msg.len())]
    );
}

#[test]
#[ignore = "open: issue 11 §3, reals are printed with all their digits"]
fn a_huge_plan_value_is_printed_short() {
    let text = "initial_com_height = 1e300\n[[phase]]\nduration = 1.0\n\
                [phase.contacts.left_foot]\nposition = [0.0, 0.1, 0.0]\nratio = 1.0\n";
    let msg = Plan::from_toml_str(text).unwrap_err().to_string();
    assert!(msg.contains("initial_com_height"), "{msg}");
    assert!(
        longest_digit_run(&msg) <= 17,
        "{} digits in: {}",
        longest_digit_run(&msg),
        &msg[..200.min(msg.len())]
    );
}
