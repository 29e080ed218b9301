//! Regression (issue 11 §3; found again by `cargo fuzz run fmi_calls` and `fmu_state`,
//! tests/fuzz): a refused value is echoed whole into one log message, so a 10 kB plan
//! path, TOML key, resource URI or FMU-state GUID makes a 10 kB message (a master's log
//! line, a dialog box). The fuzzer's cap is 4096 bytes per message
//! (`MAX_MESSAGE_BYTES` in tests/fuzz/src/host.rs); the issue asks for echoed values cut at
//! about 200 characters, then "… (N bytes)".
//!
//! Fixed: `generator::echo` (one helper, used by the FMI layer too) and `echo_quoted` for
//! the TOML parser's messages cap every echoed value at 200 characters.

mod fmu_support;
use fmu_support::{Fmu, Slave, ERROR, OK};

/// Longest acceptable message \[bytes\]: a sentence plus a few values of ≤ 200 characters.
const CAP: usize = 1024;
/// Length of the echoed values \[bytes\].
const LONG: usize = 10_000;

fn ready(name: &str) -> Slave {
    let mut s = Slave::new(Fmu::get(), name, true);
    s.init(0.0);
    s
}

fn longest(s: &Slave) -> (usize, String) {
    s.logs()
        .into_iter()
        .map(|e| (e.message.len(), e.message.chars().take(160).collect::<String>()))
        .max()
        .unwrap_or_default()
}

#[test]
fn a_long_plan_path_is_not_echoed_whole() {
    let s = ready("path");
    s.clear_logs();
    assert_eq!(s.set_string("plan", &"p".repeat(LONG)), ERROR);
    let (n, head) = longest(&s);
    assert!(n <= CAP, "message of {n} bytes: {head}…");
}

#[test]
fn a_long_unknown_toml_key_is_not_echoed_whole() {
    let s = ready("key");
    s.clear_logs();
    let plan = format!("{} = 1\n", "k".repeat(LONG));
    assert_eq!(s.set_string("plan", &plan), ERROR);
    let (n, head) = longest(&s);
    assert!(n <= CAP, "message of {n} bytes: {head}…");
}

#[test]
fn a_long_resource_uri_is_not_echoed_whole() {
    let fmu = Fmu::get();
    let uri = format!("http://{}", "r".repeat(LONG));
    let s = Slave::try_new(
        fmu,
        "uri",
        &fmu.md.guid,
        Some(&uri),
        fmi_sys::fmi2::fmi2Type_fmi2CoSimulation,
        true,
    )
    .unwrap_or_else(|(_, log)| panic!("{log:?}"));
    let (n, head) = longest(&s);
    assert!(n <= CAP, "message of {n} bytes: {head}…");
}

#[test]
fn a_long_guid_in_a_serialized_state_is_not_echoed_whole() {
    let mut s = ready("guid");
    assert_eq!(s.step(0.005), OK);
    let mut st = std::ptr::null_mut();
    assert_eq!(s.get_state(&mut st), OK);
    let b = s.serialize(st);
    assert_eq!(s.free_state(&mut st), OK);
    // Header: frame (8), magic (8), version (1), GUID length (1 byte for 38) and GUID.
    let g = usize::from(b[17]);
    assert_eq!(&b[18..18 + g], s.fmu.md.guid.as_bytes());
    let mut forged = b[..17].to_vec();
    forged.extend([(LONG as u8 & 0x7f) | 0x80, (LONG >> 7) as u8]);
    forged.extend("g".repeat(LONG).bytes());
    forged.extend(&b[18 + g..]);
    let n = (forged.len() - 8) as u32;
    forged[4..8].copy_from_slice(&n.to_le_bytes());
    let crc = crc32fast::hash(&forged[4..]);
    forged[..4].copy_from_slice(&crc.to_le_bytes());
    s.clear_logs();
    assert_eq!(s.deserialize(&forged).0, ERROR);
    let (n, head) = longest(&s);
    assert!(head.contains("GUID"), "{head}");
    assert!(n <= CAP, "message of {n} bytes: {head}…");
}
