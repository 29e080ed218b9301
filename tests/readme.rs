//! The README is the user's door: its FMU variable table names every variable of the table
//! (so a new variable cannot ship undocumented), and its parameter table lists every core
//! parameter with the range the core checks.

use multicontact_com::fmi::variables::Table;
use multicontact_com::generator::limb::Limb;

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap()
}

fn section<'a>(text: &'a str, heading: &str) -> &'a str {
    let start = text
        .find(heading)
        .unwrap_or_else(|| panic!("README has no `{heading}`"));
    let rest = &text[start + heading.len()..];
    &rest[..rest.find("\n#").unwrap_or(rest.len())]
}

/// A variable's name parts as the README writes them: the limb prefix and the axis
/// suffix dropped (`leftFoot.measured.force.x` → `measured`, `force`), `[n]` dropped.
fn parts(name: &str) -> Vec<String> {
    let mut p: Vec<&str> = name.split('.').collect();
    if Limb::ALL.iter().any(|l| l.fmi_name() == p[0]) && p.len() > 1 {
        p.remove(0);
    }
    if p.len() > 1 && ["x", "y", "z"].contains(p.last().unwrap()) {
        p.pop();
    }
    p.iter()
        .map(|s| s.split('[').next().unwrap().to_string())
        .collect()
}

#[test]
fn every_fmu_variable_is_in_the_readme_table() {
    let text = readme();
    let table = section(&text, "### Variables (structured names, SI units)");
    let mut missing = Vec::new();
    for v in Table::get().variables() {
        for part in parts(&v.name) {
            // As a whole word of a backticked name: `qpStatus` must not match `qpStatusX`.
            let found = table.match_indices(part.as_str()).any(|(i, _)| {
                let before = table[..i].chars().next_back().unwrap_or(' ');
                let after = table[i + part.len()..].chars().next().unwrap_or(' ');
                !before.is_alphanumeric() && !after.is_alphanumeric()
            });
            if !found && !missing.contains(&part) {
                missing.push(part);
            }
        }
    }
    assert!(missing.is_empty(), "README variable table misses {missing:?}");
}

#[test]
fn every_core_parameter_is_in_the_readme_parameter_table() {
    let text = readme();
    let table = section(&text, "## Parameters (`generator::params::Params`)");
    let fields = param_fields();
    assert_eq!(fields.len(), 13, "{fields:?}");
    for f in fields {
        assert!(
            table.contains(&format!("| `{f}`")),
            "README parameter table has no row `{f}`"
        );
    }
}

/// The field names of `Params`, from its `Debug` form (so a new field is found).
fn param_fields() -> Vec<String> {
    let p = multicontact_com::Params::default();
    let debug = format!("{p:?}");
    // `Params { mass: 65.0, gravity: 9.8, … }`
    let inner = debug.trim_start_matches("Params {").trim_end_matches('}');
    let mut out = Vec::new();
    let mut depth = 0;
    let mut token = String::new();
    for c in inner.chars() {
        match c {
            '[' | '(' | '{' => depth += 1,
            ']' | ')' | '}' => depth -= 1,
            ':' if depth == 0 => {
                out.push(token.trim().trim_start_matches(',').trim().to_string());
                token.clear();
                continue;
            }
            ',' if depth == 0 => token.clear(),
            _ => {}
        }
        if depth == 0 && c != ',' {
            token.push(c);
        }
    }
    out
}
