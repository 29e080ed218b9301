//! Regression: the `plan` parameter was taken as inline TOML text whenever its value
//! contained `=` (or a line break), so a plan file in a directory such as `run=3/` could
//! not be used: its path was parsed as TOML. The rule is now explicit: a value with a line
//! break is the TOML text, any other value a path or `file:` URI; a one-line value that
//! looks like TOML but is no readable file is refused with a hint.

mod fmu_support;
use fmu_support::{Fmu, Slave, ERROR, OK};

const PLAN: &str = "initial_com_height = 0.7
[[phase]]
duration = 2.0
[phase.contacts.left_foot]
position = [0.0, 0.1, 0.0]
ratio = 0.5
[phase.contacts.right_foot]
position = [0.0, -0.1, 0.0]
ratio = 0.5
";

#[test]
fn a_plan_file_whose_path_contains_an_equals_sign_is_read() {
    let dir = std::env::temp_dir().join(format!("mcc-issue-plan-path-{}", std::process::id()));
    let file = dir.join("run=3").join("plan.toml");
    std::fs::create_dir_all(file.parent().unwrap()).unwrap();
    std::fs::write(&file, PLAN).unwrap();
    let path = file.to_str().unwrap();
    for value in [path.to_string(), format!("file://{path}")] {
        let mut s = Slave::new(Fmu::get(), "eq", false);
        assert_eq!(s.setup(0.0), OK);
        assert_eq!(s.enter_init(), OK);
        assert_eq!(s.set_string("plan", &value), OK);
        assert_eq!(s.exit_init(), OK, "{value}: {:?}", s.take_error());
        // The file's plan, not the default one (whose CoM starts at 0.8 m).
        assert_eq!(s.real("com.z"), 0.7, "{value}");
        assert_eq!(s.step(0.005), OK);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn one_line_toml_is_refused_with_a_hint_and_text_with_a_line_break_is_read() {
    let mut s = Slave::new(Fmu::get(), "one-line", false);
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    assert_eq!(s.set_string("plan", "initial_com_height = 0.7"), OK);
    assert_eq!(s.exit_init(), ERROR);
    let msg = s.take_error().unwrap();
    assert!(
        msg.contains("`plan`") && msg.contains("must contain a line break"),
        "{msg}"
    );
    assert_eq!(s.set_string("plan", PLAN), OK);
    assert_eq!(s.exit_init(), OK, "{:?}", s.take_error());
    assert_eq!(s.real("com.z"), 0.7);
}
