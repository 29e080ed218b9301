//! The committed `modelDescription/modelDescription.xml` is what the table generates, and
//! the generated XML follows the FMI 2.0 structural rules.

use multicontact_com::fmi::model_description::{documentation_html, guid, model_description_xml};
use multicontact_com::fmi::variables::{build_variables, Table};
use quick_xml::events::Event;
use quick_xml::Reader;
use std::collections::{BTreeMap, HashSet};

const COMMITTED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/modelDescription/modelDescription.xml"
);
const REGENERATE: &str = "cargo run -p fmu-build -- --model-description-only";

#[test]
fn committed_model_description_is_up_to_date() {
    let generated = model_description_xml(Table::get()).unwrap();
    let committed = std::fs::read_to_string(COMMITTED)
        .unwrap_or_else(|e| panic!("cannot read {COMMITTED}: {e}; create it with `{REGENERATE}`"));
    if committed != generated {
        let line = committed
            .lines()
            .zip(generated.lines())
            .position(|(a, b)| a != b)
            .map_or_else(
                || committed.lines().count().min(generated.lines().count()) + 1,
                |i| i + 1,
            );
        let show = |s: &str| s.lines().nth(line - 1).unwrap_or("<end of file>").to_string();
        panic!(
            "{COMMITTED} differs from the variable table at line {line}:\n  committed: {}\n  generated: {}\nregenerate it with `{REGENERATE}` and commit it",
            show(&committed),
            show(&generated)
        );
    }
}

/// One parsed element: name and attributes.
#[derive(Debug, Clone)]
struct Elem {
    name: String,
    attrs: BTreeMap<String, String>,
    path: Vec<String>,
}

fn parse(xml: &str) -> Vec<Elem> {
    let mut r = Reader::from_str(xml);
    let mut out = Vec::new();
    let mut stack: Vec<String> = Vec::new();
    loop {
        match r.read_event().expect("well-formed XML") {
            Event::Start(e) => {
                out.push(elem(&e, &stack));
                stack.push(String::from_utf8_lossy(e.name().as_ref()).into_owned());
            }
            Event::Empty(e) => out.push(elem(&e, &stack)),
            Event::End(_) => {
                stack.pop();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    out
}

fn elem(e: &quick_xml::events::BytesStart<'_>, stack: &[String]) -> Elem {
    let attrs = e
        .attributes()
        .map(|a| {
            let a = a.expect("attribute");
            (
                String::from_utf8_lossy(a.key.as_ref()).into_owned(),
                a.unescape_value().expect("attribute value").into_owned(),
            )
        })
        .collect();
    Elem {
        name: String::from_utf8_lossy(e.name().as_ref()).into_owned(),
        attrs,
        path: stack.to_vec(),
    }
}

#[test]
fn structure_follows_the_fmi2_rules() {
    let xml = model_description_xml(Table::get()).unwrap();
    let elems = parse(&xml);
    let root = &elems[0];
    assert_eq!(root.name, "fmiModelDescription");
    assert_eq!(root.attrs["fmiVersion"], "2.0");
    assert_eq!(root.attrs["variableNamingConvention"], "structured");
    assert_eq!(root.attrs["guid"], guid(Table::get()));

    // Top-level element order (schema sequence).
    let top: Vec<&str> = elems
        .iter()
        .filter(|e| e.path.len() == 1)
        .map(|e| e.name.as_str())
        .collect();
    assert_eq!(
        top,
        [
            "CoSimulation",
            "UnitDefinitions",
            "LogCategories",
            "DefaultExperiment",
            "ModelVariables",
            "ModelStructure"
        ]
    );
    let cs = elems.iter().find(|e| e.name == "CoSimulation").unwrap();
    assert_eq!(cs.attrs["modelIdentifier"], "MultiContactCoM");
    for flag in [
        "canHandleVariableCommunicationStepSize",
        "canGetAndSetFMUstate",
        "canSerializeFMUstate",
    ] {
        assert_eq!(cs.attrs[flag], "true", "{flag}");
    }
    let cats: Vec<&str> = elems
        .iter()
        .filter(|e| e.name == "Category")
        .map(|e| e.attrs["name"].as_str())
        .collect();
    assert_eq!(
        cats,
        ["logStatusError", "logStatusWarning", "logEvents", "logAll"]
    );
    let units: HashSet<&str> = elems
        .iter()
        .filter(|e| e.name == "Unit")
        .map(|e| e.attrs["name"].as_str())
        .collect();

    // ModelVariables: unique names and value references, units defined, start rules.
    let vars: Vec<&Elem> = elems.iter().filter(|e| e.name == "ScalarVariable").collect();
    assert_eq!(vars.len(), Table::get().variables().len());
    let mut names = HashSet::new();
    let mut vrs = HashSet::new();
    for v in &vars {
        assert!(
            names.insert(v.attrs["name"].clone()),
            "duplicate name {}",
            v.attrs["name"]
        );
        assert!(
            vrs.insert(v.attrs["valueReference"].clone()),
            "duplicate VR {}",
            v.attrs["valueReference"]
        );
    }
    let types: Vec<&Elem> = elems
        .iter()
        .filter(|e| e.path.last().map(String::as_str) == Some("ScalarVariable"))
        .collect();
    assert_eq!(types.len(), vars.len(), "one type element per variable");
    for (v, t) in vars.iter().zip(&types) {
        let c = v.attrs["causality"].as_str();
        if let Some(u) = t.attrs.get("unit") {
            assert!(
                units.contains(u.as_str()),
                "unit {u} of {} not defined",
                v.attrs["name"]
            );
        }
        match c {
            "parameter" => {
                assert!(t.attrs.contains_key("start"), "{}", v.attrs["name"]);
                assert_eq!(v.attrs["initial"], "exact");
                assert!(["fixed", "tunable"].contains(&v.attrs["variability"].as_str()));
            }
            "input" => {
                assert!(t.attrs.contains_key("start"));
                assert!(!v.attrs.contains_key("initial"), "no initial for inputs");
                // FMI 2.0: only Real variables may be continuous (an Integer input once was).
                let want = if t.name == "Real" {
                    "continuous"
                } else {
                    "discrete"
                };
                assert_eq!(v.attrs["variability"], want, "{}", v.attrs["name"]);
            }
            "output" => {
                assert!(!t.attrs.contains_key("start"), "calculated outputs have no start");
                assert_eq!(v.attrs["initial"], "calculated");
                let want = if t.name == "Real" {
                    "continuous"
                } else {
                    "discrete"
                };
                assert_eq!(v.attrs["variability"], want, "{}", v.attrs["name"]);
            }
            other => panic!("unexpected causality {other}"),
        }
    }

    // ModelStructure: 1-based indices into ModelVariables.
    let causality = |i: usize| vars[i - 1].attrs["causality"].as_str();
    let unknowns = |section: &str| -> Vec<(usize, Vec<usize>)> {
        elems
            .iter()
            .filter(|e| e.name == "Unknown" && e.path.last().map(String::as_str) == Some(section))
            .map(|e| {
                let idx: usize = e.attrs["index"].parse().unwrap();
                let deps = e.attrs["dependencies"]
                    .split_whitespace()
                    .map(|d| d.parse::<usize>().unwrap())
                    .collect::<Vec<_>>();
                (idx, deps)
            })
            .collect()
    };
    let outputs = unknowns("Outputs");
    let expected: Vec<usize> = (1..=vars.len()).filter(|&i| causality(i) == "output").collect();
    assert_eq!(
        outputs.iter().map(|o| o.0).collect::<Vec<_>>(),
        expected,
        "every output once, in order"
    );
    assert!(outputs.iter().all(|o| o.1.is_empty()), "no direct feedthrough");
    assert_ne!(
        expected[0],
        Table::get().by_name("com.x").unwrap().vr as usize,
        "indices are not VRs"
    );
    let init = unknowns("InitialUnknowns");
    assert_eq!(
        init.iter().map(|o| o.0).collect::<Vec<_>>(),
        expected,
        "calculated outputs are initial unknowns"
    );
    for (i, deps) in &init {
        assert!(deps.windows(2).all(|w| w[0] < w[1]), "dependencies of {i} sorted");
        for d in deps {
            assert!(
                (1..=vars.len()).contains(d) && ["parameter", "input"].contains(&causality(*d)),
                "dependency {d} of {i} is not a known"
            );
        }
    }

    // The default experiment covers the default plan.
    let de = elems.iter().find(|e| e.name == "DefaultExperiment").unwrap();
    let stop: f64 = de.attrs["stopTime"].parse().unwrap();
    let plan = multicontact_com::generator::plan::Plan::default_plan();
    assert!(stop >= plan.nominal_duration() - 1e-9 && stop < plan.nominal_duration() + 0.005 + 1e-9);
    assert_eq!(de.attrs["stepSize"], "0.005");
}

#[test]
fn guid_changes_with_the_table() {
    let base = guid(Table::get());
    let changes: [fn(&mut Vec<multicontact_com::fmi::variables::Variable>); 4] = [
        |v| v[3].name.push('X'),
        |v| v[20].vr += 1000,
        |v| v[0].start = Some(multicontact_com::fmi::variables::Start::Real(66.0)),
        |v| {
            v.pop();
        },
    ];
    for change in changes {
        let mut v = build_variables();
        change(&mut v);
        assert_ne!(guid(&Table::from_variables(v).unwrap()), base);
    }
}

#[test]
fn documentation_lists_every_variable_with_its_unit() {
    let html = documentation_html(Table::get());
    for v in Table::get().variables() {
        let row = format!(
            "<tr><td><code>{}</code></td><td>{}</td>",
            v.name.replace('&', "&amp;"),
            v.vr
        );
        let at = html.find(&row).unwrap_or_else(|| panic!("{} missing", v.name));
        let line = &html[at..at + html[at..].find('\n').unwrap()];
        if let Some(u) = v.unit {
            assert!(line.contains(&format!("<td>{u}</td>")), "{line}");
        }
    }
    assert!(html.contains("fmi2DoStep") && html.contains("fmpy"));
}

/// The `min`/`max` attributes are the core's own ranges, not a copy: each end written is
/// accepted by the core and a value just beyond it refused, and every parameter whose range
/// depends on no other parameter has them.
#[test]
fn min_max_attributes_are_the_cores_ranges() {
    use multicontact_com::fmi::buffers::ParamValues;
    use multicontact_com::fmi::model_description::range_attributes;
    use multicontact_com::fmi::variables::Binding;
    let mut checked = Vec::new();
    for v in Table::get().variables() {
        let (min, max) = range_attributes(v);
        let accepts = |x: f64| {
            let mut p = ParamValues::initial();
            if v.name == "dt" {
                // F and the poles' time-constant rule follow dt: keep them valid for any dt
                // (a tracking time constant of 0.3 s).
                p.preview_time = 320.0 * x;
                let slow = (-x / 0.3).exp();
                p.short_term_poles = [0.0, slow, slow];
            }
            match v.binding {
                Binding::RealParam(slot) => *slot(&mut p, v.at) = x,
                Binding::IntegerParam(slot) => *slot(&mut p, v.at) = x as i32,
                _ => panic!("{}: a range on a variable that is not a number parameter", v.name),
            }
            p.to_params().is_ok()
        };
        if min.is_none() && max.is_none() {
            continue;
        }
        let step = |x: f64| {
            if v.ty == multicontact_com::fmi::variables::VarType::Integer {
                1.0
            } else {
                1e-9 * x.abs().max(1.0)
            }
        };
        if let Some(m) = &min {
            let m: f64 = m.parse().unwrap();
            assert!(accepts(m), "{}: min = {m} refused by the core", v.name);
            assert!(
                !accepts(m - step(m)),
                "{}: the core accepts below min = {m}",
                v.name
            );
        }
        if let Some(m) = &max {
            let m: f64 = m.parse().unwrap();
            assert!(accepts(m), "{}: max = {m} refused by the core", v.name);
            assert!(
                !accepts(m + step(m)),
                "{}: the core accepts above max = {m}",
                v.name
            );
        }
        // An open end is refused itself, and the range's inside next to it accepted.
        let r = v.range.unwrap();
        if !r.min_closed {
            assert!(
                !accepts(r.min) && accepts(r.min + step(r.min)),
                "{}: open min {}",
                v.name,
                r.min
            );
        }
        if !r.max_closed {
            assert!(
                !accepts(r.max) && accepts(r.max - step(r.max)),
                "{}: open max {}",
                v.name,
                r.max
            );
        }
        checked.push(v.name.clone());
    }
    let expected = [
        "mass",
        "gravity",
        "dt",
        "minPendulumHeight",
        "contactDebounce",
        "timingMargin",
        "landingSpeed",
        "friction",
    ];
    assert_eq!(checked, expected);
    let xml = model_description_xml(Table::get()).unwrap();
    assert!(
        xml.contains(r#"<Real unit="kg" min="1.0" max="1000.0" start="65.0"/>"#),
        "mass range not in the XML"
    );
    assert!(
        xml.contains(r#"<Integer min="0" max="1000" start="2"/>"#),
        "contactDebounce range not in the XML"
    );
}
