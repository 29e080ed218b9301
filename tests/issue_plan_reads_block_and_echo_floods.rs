//! Regressions (issue 11 §2, §3): `plan` naming a FIFO blocked forever and `/dev/zero` read
//! until memory ran out; a refused 10 MB value was echoed whole into one log message;
//! `fmuType = -1` printed as 4294967295 and 1e308 with 309 digits; a plan-level field error
//! named phase 18446744073709551615; a bad resource URI or a negative tolerance passed
//! silently.

mod fmu_support;
use fmu_support::{Fmu, Slave, ERROR, OK};
use multicontact_com::{Plan, PlanError};

fn configured(name: &str) -> Slave {
    let mut s = Slave::new(Fmu::get(), name, true);
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    s
}

/// Setting `plan` to `value` and leaving initialization is refused with a message
/// containing every needle, within a bounded time, and the log stays small.
fn refused(value: &str, needles: &[&str]) {
    let s = configured("plan");
    assert_eq!(s.set_string("plan", value), OK);
    assert_eq!(s.exit_init(), ERROR);
    let msg = s.take_error().expect("logged");
    for n in needles {
        assert!(msg.contains(n), "{msg:.300} lacks {n}");
    }
    assert!(msg.len() <= 4096 + 32, "a {} byte message", msg.len());
}

#[test]
fn a_fifo_is_refused_without_blocking() {
    let dir = std::env::temp_dir().join(format!("mcc-fifo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("plan.toml");
    let st = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo");
    assert!(st.success());
    // Nobody ever writes: opening it for reading would block forever, so the call runs in a
    // thread watched for 20 s.
    let path = fifo.to_str().unwrap().to_string();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        refused(&path, &["not a regular file", "plan.toml"]);
        tx.send(()).unwrap();
    });
    rx.recv_timeout(std::time::Duration::from_secs(20))
        .expect("fmi2ExitInitializationMode with a FIFO as plan did not return within 20 s");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_device_and_an_oversized_file_are_refused() {
    refused("/dev/zero", &["not a regular file", "/dev/zero"]);
    let dir = std::env::temp_dir().join(format!("mcc-big-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let big = dir.join("big.toml");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len((16 << 20) + 1).unwrap();
    refused(
        big.to_str().unwrap(),
        &["more than the 16777216 bytes", "big.toml"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_huge_value_is_echoed_with_its_length_only() {
    let path = format!("/nonexistent/{}", "x".repeat(10 << 20));
    let s = configured("huge");
    assert_eq!(s.set_string("plan", &path), OK);
    assert_eq!(s.exit_init(), ERROR);
    let msg = s.take_error().unwrap();
    assert!(msg.len() < 1000, "{} bytes logged", msg.len());
    assert!(msg.contains(&format!("({} bytes)", path.len())), "{msg}");
}

#[test]
fn numbers_are_printed_as_they_were_given() {
    let fmu = Fmu::get();
    let r = Slave::try_new(
        fmu,
        "type",
        &fmu.md.guid,
        Some(&fmu.resources_uri()),
        -1i32 as _,
        true,
    );
    let logs = r.err().expect("fmuType -1 is refused").1;
    let msg = &logs.last().unwrap().message;
    assert!(msg.contains("fmuType = -1 "), "{msg}");
    let s = configured("big");
    assert_eq!(s.set_real("mass", 1e308), OK);
    assert_eq!(s.exit_init(), ERROR);
    let msg = s.take_error().unwrap();
    assert!(msg.contains("`mass` = 1e308"), "{msg}");
}

#[test]
fn plan_level_errors_name_no_phase() {
    for text in ["initial_com_height = nan\n[[phase]]\nduration = 1\n[phase.contacts.left_foot]\nposition = [0, 0, 0]\nratio = 1\n",
                 "initial_com_height = 0.8\n"] {
        let e = Plan::from_toml_str(text).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, PlanError::Invalid { .. }), "{msg}");
        assert!(!msg.contains("18446744073709551615") && !msg.contains("phase 1"), "{msg}");
        assert!(msg.starts_with("plan (line") || msg.starts_with("plan, field"), "{msg}");
    }
}

#[test]
fn a_foreign_resource_uri_and_a_negative_tolerance_are_warned_about() {
    let fmu = Fmu::get();
    for uri in ["http://example.com/resources", "file://otherhost/x", "garbage"] {
        let s = Slave::try_new(
            fmu,
            "uri",
            &fmu.md.guid,
            Some(uri),
            fmu_host::fmi2::fmi2Type_fmi2CoSimulation,
            true,
        )
        .unwrap_or_else(|_| panic!("{uri}: instantiation still works"));
        let w: Vec<_> = s
            .logs()
            .into_iter()
            .filter(|e| e.category == "logStatusWarning")
            .collect();
        assert!(
            w.iter()
                .any(|e| e.message.contains(uri) && e.message.contains("built-in")),
            "{uri}: {w:?}"
        );
    }
    let mut s = Slave::new(fmu, "tol", true);
    assert_eq!(s.setup_experiment_with_tolerance(-1.0, 0.0), OK);
    assert!(s
        .logs()
        .iter()
        .any(|e| e.category == "logStatusWarning" && e.message.contains("tolerance = -1.0")));
}
