//! Regression (issue 11 §3; the fuzz targets check every message, tests/fuzz): refused reals
//! are printed with Rust's `{}`, which writes 1e300 as a 1 and 300 zeros, so a message about
//! `communicationStepSize = 1e300` or a plan height of 1e300 carries a 301-digit number.
//! Print them in shortest round-trip form with an exponent (`{:e}` above 1e16, or `{:?}`).
//!
//! Fixed: reals in messages are printed in shortest round-trip form (`{:?}`).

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

/// Found again by the `plan` fuzz target once the first fix was in: the ratio-sum, the
/// min/max duration and the polygon messages of plan validation printed
/// their reals with `{}` (a ratio of 1e-300 as 300 digits).
#[test]
fn every_plan_validation_message_prints_reals_short() {
    let base = |contacts: &str, phase: &str| {
        format!("initial_com_height = 0.8\n[[phase]]\nduration = 1.0\n{phase}\n{contacts}")
    };
    let two = |l: &str, r: &str| {
        format!(
            "[phase.contacts.left_foot]\nposition = [0.0, 0.1, 0.0]\nratio = {l}\n\
             [phase.contacts.right_foot]\nposition = [0.0, -0.1, 0.0]\nratio = {r}\n"
        )
    };
    let one =
        |extra: &str| format!("[phase.contacts.left_foot]\nposition = [0.0, 0.1, 0.0]\nratio = 1.0\n{extra}");
    let cases = [
        ("ratio sum", base(&two("0.5", "1e-300"), "")),
        ("min", base(&one(""), "min = 1e-300\nmax = 1e300")),
        ("max", base(&one(""), "min = 0.5\nmax = 1e300")),
        (
            "area",
            base(&one("vertices = [[0.0, 0.0], [1e-300, 0.0], [0.0, 1e-300]]"), ""),
        ),
        // Found again once the fmu_state corpus held states with contact yaws.
        ("yaw", base(&one("yaw = 1.0000000000000001e130"), "")),
    ];
    for (what, text) in cases {
        let msg = Plan::from_toml_str(&text).unwrap_err().to_string();
        assert!(
            longest_digit_run(&msg) <= 17,
            "{what}: {} digits in: {}",
            longest_digit_run(&msg),
            &msg[..300.min(msg.len())]
        );
    }
}

/// Found by the `fmi_calls` fuzz target: the event and warning messages printed times with
/// `{}` (a start time of 1e-300 as 319 digits in "generator ready, …, t = …").
#[test]
fn event_messages_print_times_short() {
    let mut s = Slave::new(Fmu::get(), "times", true);
    s.init(1e-300);
    let logs = s.logs();
    assert!(
        logs.iter().any(|e| e.message.contains("generator ready")),
        "{logs:?}"
    );
    for e in logs {
        assert!(
            longest_digit_run(&e.message) <= 17,
            "{} digits in: {}",
            longest_digit_run(&e.message),
            &e.message[..200.min(e.message.len())]
        );
    }
}
