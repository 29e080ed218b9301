//! Regression (issue 11 §3): stepped alone (sensing on, no measured forces, as a new
//! user's first run is), every landing was missed with status OK and nothing in the log but
//! phase changes. A phase that ends without its contact now logs a warning naming the limb,
//! the phase and its planned and extended end; the first one also says that the
//! `measured.*` inputs may be unconnected and that `contactSensing = false` runs the plan
//! open-loop.

mod fmu_support;
use fmu_support::{Fmu, Slave, OK};

#[test]
fn every_missed_contact_is_a_warning_and_the_first_says_why() {
    let mut s = Slave::new(Fmu::get(), "alone", true);
    s.init(0.0);
    for _ in 0..1600 {
        assert_eq!(s.step(0.005), OK);
    }
    let warnings: Vec<_> = s
        .logs()
        .into_iter()
        .filter(|e| e.category == "logStatusWarning")
        .map(|e| e.message)
        .collect();
    let (st, missed) = s.get_int("missedContacts");
    assert_eq!(st, OK);
    assert!(missed >= 5, "the first 8 s miss every landing: {missed}");
    let misses: Vec<_> = warnings
        .iter()
        .filter(|m| m.contains("without the contact of"))
        .collect();
    assert_eq!(misses.len(), missed as usize, "{warnings:#?}");
    assert!(
        misses[0].contains("contactSensing = false") && misses[0].contains("unconnected"),
        "{}",
        misses[0]
    );
    assert!(
        misses[1..].iter().all(|m| !m.contains("unconnected")),
        "the hint is given once"
    );
    assert!(
        misses[0].contains("rightFoot") || misses[0].contains("leftFoot"),
        "{}",
        misses[0]
    );
    assert!(
        misses[0].contains("planned end") && misses[0].contains("extended to"),
        "{}",
        misses[0]
    );
}
