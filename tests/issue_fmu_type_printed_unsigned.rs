//! Regression (issue 11 §3; the fuzz target `fmi_calls` checks it, tests/fuzz):
//! `fmi2Instantiate(fmuType = -1)` is refused with "fmuType = 4294967295": `fmi2Type` is a C
//! enum (an `int`), which the bindings hand over as `u32`, and the message prints the
//! unsigned value. A master that passed -1 should read -1.
//!
//! Fixed: `fmuType` is printed as the signed number the master passed.

mod fmu_support;
use fmu_support::{Fmu, Slave};

#[test]
fn a_negative_fmu_type_is_printed_as_given() {
    let fmu = Fmu::get();
    let res = fmu.resources_uri();
    let Err((_, log)) = Slave::try_new(fmu, "type", &fmu.md.guid, Some(&res), -1i32 as u32, true) else {
        panic!("fmuType -1 was accepted");
    };
    let msg = &log.last().expect("the refusal is logged").message;
    assert!(msg.contains("fmuType = -1 "), "{msg}");
}
