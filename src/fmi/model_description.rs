//! `modelDescription.xml`, `documentation/index.html` and the GUID, all generated from the
//! variable table ([`Table`]).
//!
//! Element order of the XML follows the FMI 2.0 schema: UnitDefinitions, LogCategories,
//! DefaultExperiment, ModelVariables, ModelStructure (no TypeDefinitions). `ModelStructure`
//! indices are 1-based positions in ModelVariables. Outputs have no direct feedthrough
//! (`dependencies=""`: an input changes the outputs only through `fmi2DoStep`); each
//! initial unknown depends on the parameters (the generator is built from all of them),
//! `computeTime` on nothing.

use super::constants::{MODEL_IDENTIFIER, TIME_TOLERANCE};
use super::logger::Category;
use super::variables::{Binding, Causality, Initial, Start, Table, VarType, Variable, UNITS};
use crate::generator::plan::{Plan, DEFAULT_PLAN_TOML};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::Writer;
use std::io;
use std::sync::OnceLock;

/// `DefaultExperiment` of the model description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    /// Start time \[s\].
    pub start: f64,
    /// Stop time \[s\].
    pub stop: f64,
    /// Communication step \[s\].
    pub step: f64,
}

impl Experiment {
    /// Start 0, stop at the end of the default plan (on the dt grid), step = dt.
    pub fn default_for(table: &Table) -> Experiment {
        let dt = match table.by_name("dt").and_then(|v| v.start.clone()) {
            Some(Start::Real(dt)) => dt,
            _ => 0.005,
        };
        let end = Plan::from_toml_str(DEFAULT_PLAN_TOML).map_or(10.0, |p| p.nominal_duration());
        let stop = ((end / dt).ceil() * dt * 1e9).round() / 1e9;
        Experiment {
            start: 0.0,
            stop,
            step: dt,
        }
    }
}

const FNV128_OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
const FNV128_PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;

fn fnv1a_128(bytes: &[u8]) -> u128 {
    bytes.iter().fold(FNV128_OFFSET, |h, &b| {
        (h ^ u128::from(b)).wrapping_mul(FNV128_PRIME)
    })
}

/// The canonical text of everything that makes the interface (hashed into the GUID).
pub fn interface_text(table: &Table) -> String {
    let mut s = format!("fmi2 cs {MODEL_IDENTIFIER}\n");
    for u in UNITS {
        s.push_str(&format!(
            "unit {} {} {} {} {:016x}\n",
            u.name,
            u.kg,
            u.m,
            u.s,
            u.factor.to_bits()
        ));
    }
    for c in Category::ALL {
        s.push_str(&format!("category {}\n", c.name()));
    }
    for v in table.variables() {
        let start = match &v.start {
            Some(Start::Real(x)) => format!("r{:016x}", x.to_bits()),
            Some(other) => other.xml(),
            None => "-".to_string(),
        };
        s.push_str(&format!(
            "var {}|{}|{:?}|{:?}|{:?}|{:?}|{start}|{:?}|{:?}|{}\n",
            v.name,
            v.vr,
            v.ty,
            v.causality,
            v.variability,
            v.initial,
            v.unit,
            range_attributes(v),
            v.description
        ));
    }
    s
}

/// GUID derived from the table contents: any interface change changes it.
pub fn guid(table: &Table) -> String {
    let h = fnv1a_128(interface_text(table).as_bytes());
    let x = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &x[0..8],
        &x[8..12],
        &x[12..16],
        &x[16..20],
        &x[20..32]
    )
}

/// GUID of the built-in table (computed once).
pub fn guid_of_built_in() -> &'static str {
    static GUID: OnceLock<String> = OnceLock::new();
    GUID.get_or_init(|| guid(Table::get()))
}

/// 1-based ModelVariables index of every output, in order.
pub fn output_indices(table: &Table) -> Vec<usize> {
    table
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect()
}

/// Initial unknowns (1-based index) with the 1-based indices they depend on.
pub fn initial_unknowns(table: &Table) -> Vec<(usize, Vec<usize>)> {
    let params: Vec<usize> = table
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Parameter)
        .map(|(i, _)| i + 1)
        .collect();
    table
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output && v.initial == Some(Initial::Calculated))
        .map(|(i, v)| {
            let deps = if matches!(v.binding, Binding::ComputeTime | Binding::ComputeTimeMax) {
                Vec::new()
            } else {
                params.clone()
            };
            (i + 1, deps)
        })
        .collect()
}

fn join(v: &[usize]) -> String {
    v.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")
}

fn fmt_real(x: f64) -> String {
    format!("{x:?}")
}

/// The complete `modelDescription.xml` text.
pub fn model_description_xml(table: &Table) -> io::Result<String> {
    model_description_xml_with(table, &Experiment::default_for(table))
}

/// `modelDescription.xml` with a given default experiment.
pub fn model_description_xml_with(table: &Table, exp: &Experiment) -> io::Result<String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let guid = guid(table);
    let version = env!("CARGO_PKG_VERSION");
    let tool = format!("fmu-build (multicontact-com {version})");
    let root = BytesStart::new("fmiModelDescription").with_attributes([
        ("fmiVersion", "2.0"),
        ("modelName", MODEL_IDENTIFIER),
        ("guid", guid.as_str()),
        (
            "description",
            "Online multi-contact 3D CoM trajectory generator (Morisawa et al.): CoM, ZMP and limb wrench references from a contact plan and measured contact wrenches.",
        ),
        ("version", version),
        ("generationTool", tool.as_str()),
        ("variableNamingConvention", "structured"),
        ("numberOfEventIndicators", "0"),
    ]);
    w.write_event(Event::Start(root))?;

    w.write_event(Event::Empty(BytesStart::new("CoSimulation").with_attributes([
        ("modelIdentifier", MODEL_IDENTIFIER),
        ("needsExecutionTool", "false"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canInterpolateInputs", "false"),
        ("maxOutputDerivativeOrder", "0"),
        ("canRunAsynchronuously", "false"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canNotUseMemoryManagementFunctions", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        ("providesDirectionalDerivative", "false"),
    ])))?;

    w.write_event(Event::Start(BytesStart::new("UnitDefinitions")))?;
    for u in UNITS {
        w.write_event(Event::Start(
            BytesStart::new("Unit").with_attributes([("name", u.name)]),
        ))?;
        let (kg, m, s, f) = (
            u.kg.to_string(),
            u.m.to_string(),
            u.s.to_string(),
            fmt_real(u.factor),
        );
        let mut base = BytesStart::new("BaseUnit");
        for (k, v) in [("kg", &kg), ("m", &m), ("s", &s)] {
            if v != "0" {
                base.push_attribute((k, v.as_str()));
            }
        }
        if u.factor != 1.0 {
            base.push_attribute(("factor", f.as_str()));
        }
        w.write_event(Event::Empty(base))?;
        w.write_event(Event::End(BytesEnd::new("Unit")))?;
    }
    w.write_event(Event::End(BytesEnd::new("UnitDefinitions")))?;

    w.write_event(Event::Start(BytesStart::new("LogCategories")))?;
    for c in Category::ALL {
        w.write_event(Event::Empty(
            BytesStart::new("Category")
                .with_attributes([("name", c.name()), ("description", c.description())]),
        ))?;
    }
    w.write_event(Event::End(BytesEnd::new("LogCategories")))?;

    let (start, stop, step) = (fmt_real(exp.start), fmt_real(exp.stop), fmt_real(exp.step));
    w.write_event(Event::Empty(
        BytesStart::new("DefaultExperiment").with_attributes([
            ("startTime", start.as_str()),
            ("stopTime", stop.as_str()),
            ("stepSize", step.as_str()),
        ]),
    ))?;

    w.write_event(Event::Start(BytesStart::new("ModelVariables")))?;
    for (i, v) in table.variables().iter().enumerate() {
        w.write_event(Event::Comment(BytesText::new(&format!(" index {} ", i + 1))))?;
        write_variable(&mut w, v)?;
    }
    w.write_event(Event::End(BytesEnd::new("ModelVariables")))?;

    w.write_event(Event::Start(BytesStart::new("ModelStructure")))?;
    w.write_event(Event::Start(BytesStart::new("Outputs")))?;
    for i in output_indices(table) {
        let idx = i.to_string();
        w.write_event(Event::Empty(
            BytesStart::new("Unknown").with_attributes([("index", idx.as_str()), ("dependencies", "")]),
        ))?;
    }
    w.write_event(Event::End(BytesEnd::new("Outputs")))?;
    w.write_event(Event::Start(BytesStart::new("InitialUnknowns")))?;
    for (i, deps) in initial_unknowns(table) {
        let (idx, deps) = (i.to_string(), join(&deps));
        w.write_event(Event::Empty(BytesStart::new("Unknown").with_attributes([
            ("index", idx.as_str()),
            ("dependencies", deps.as_str()),
        ])))?;
    }
    w.write_event(Event::End(BytesEnd::new("InitialUnknowns")))?;
    w.write_event(Event::End(BytesEnd::new("ModelStructure")))?;

    w.write_event(Event::End(BytesEnd::new("fmiModelDescription")))?;
    let mut out =
        String::from_utf8(w.into_inner()).map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))?;
    out.push('\n');
    Ok(out)
}

fn write_variable(w: &mut Writer<Vec<u8>>, v: &Variable) -> io::Result<()> {
    let vr = v.vr.to_string();
    let mut sv = BytesStart::new("ScalarVariable").with_attributes([
        ("name", v.name.as_str()),
        ("valueReference", vr.as_str()),
        ("description", v.description.as_str()),
        ("causality", v.causality.xml()),
        ("variability", v.variability.xml()),
    ]);
    if let Some(i) = v.initial {
        sv.push_attribute(("initial", i.xml()));
    }
    w.write_event(Event::Start(sv))?;
    let mut ty = BytesStart::new(v.ty.xml());
    if let Some(u) = v.unit {
        ty.push_attribute(("unit", u));
    }
    let (min, max) = range_attributes(v);
    if let Some(m) = &min {
        ty.push_attribute(("min", m.as_str()));
    }
    if let Some(m) = &max {
        ty.push_attribute(("max", m.as_str()));
    }
    let start = v.start.as_ref().map(Start::xml);
    if let Some(s) = &start {
        ty.push_attribute(("start", s.as_str()));
    }
    w.write_event(Event::Empty(ty))?;
    w.write_event(Event::End(BytesEnd::new("ScalarVariable")))?;
    Ok(())
}

/// The `min`/`max` attributes of a variable: the closed ends of the core's range (an open
/// end has no FMI attribute: `min`/`max` are inclusive).
pub fn range_attributes(v: &Variable) -> (Option<String>, Option<String>) {
    let Some(r) = v.range else {
        return (None, None);
    };
    let text = |x: f64| match v.ty {
        VarType::Integer => format!("{}", x as i64),
        _ => format!("{x:?}"),
    };
    (
        r.min_closed.then(|| text(r.min)),
        r.max_closed.then(|| text(r.max)),
    )
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `documentation/index.html`: every variable with unit and description, and how to use
/// the FMU.
pub fn documentation_html(table: &Table) -> String {
    let exp = Experiment::default_for(table);
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    h.push_str(&format!("<title>{MODEL_IDENTIFIER} FMU</title>\n"));
    h.push_str("<style>body{font-family:sans-serif;max-width:75em;margin:auto;padding:1em}table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px;text-align:left;vertical-align:top}code,pre{background:#f4f4f4}</style>\n");
    h.push_str("</head>\n<body>\n");
    h.push_str(&format!(
        "<h1>{MODEL_IDENTIFIER}: FMI 2.0 Co-Simulation FMU</h1>\n"
    ));
    h.push_str(&format!(
        "<p>GUID <code>{}</code>, version {}.</p>\n",
        guid(table),
        env!("CARGO_PKG_VERSION")
    ));
    h.push_str(
        "<p>Online multi-contact 3D CoM trajectory generator after Morisawa et al.: from a contact plan \
         (support phases, contact positions, force distribution ratios, CoM height waypoints) and the \
         measured contact wrenches it generates, every control period <code>dt</code>, the CoM \
         trajectory, the feasible ZMP and the reference position and wrench of each limb.</p>\n",
    );
    h.push_str("<h2>Using the FMU</h2>\n<ul>\n");
    h.push_str(&format!(
        "<li>Control cycles run on the grid <code>startTime + k&middot;dt</code>. <code>fmi2DoStep(t, h)</code> runs every cycle whose grid point lies in <code>(t, t+h]</code> with the inputs held constant over the step; any positive <code>h</code> is accepted (a step shorter than <code>dt</code> may run no cycle). Between cycles the outputs hold the values of the last cycle at or before the communication point. <code>t</code> must equal the FMU time within {}&middot;dt.</li>\n",
        TIME_TOLERANCE
    ));
    h.push_str(&format!(
        "<li>Default experiment: start {} s, stop {} s (end of the default plan), step {} s.</li>\n",
        exp.start, exp.stop, exp.step
    ));
    h.push_str("<li><code>plan</code>: empty = <code>resources/default_plan.toml</code>; a value containing a line break is the TOML text itself; any other value is a path to a plan file (absolute, relative to the working directory, or relative to the FMU's <code>resources/</code>) or a <code>file:</code> URI. Setting <code>plan</code> during the simulation replans online; a plan that cannot be read, parsed or accepted is refused with fmi2Error and the old plan keeps running.</li>\n");
    h.push_str("<li>Parameters are checked at <code>fmi2ExitInitializationMode</code>; a bad value returns fmi2Error with a log message naming the variable, and the instance stays in initialization mode. Tunable parameters set during the run are checked at once and refused (old values kept) when invalid.</li>\n");
    h.push_str("<li>Non-finite inputs make the next <code>fmi2DoStep</code> that runs a control cycle return fmi2Error without advancing (the generator checks its inputs in the cycle). Every error is logged through the logger callback (category <code>logStatusError</code>, always delivered).</li>\n");
    h.push_str("<li>FMU state: get/set/free/serialize/deserialize are supported; restoring a state and stepping reproduces the original run bit for bit. <code>computeTime</code> (wall clock) is the only non-deterministic output.</li>\n");
    h.push_str("</ul>\n<h3>fmpy example</h3>\n<pre>\nfrom fmpy import simulate_fmu\nres = simulate_fmu('MultiContactCoM.fmu', output_interval=0.005,\n                   output=['com.x', 'com.y', 'com.z', 'zmp.x', 'phase'])\nprint(res['time'][-1], res['com.x'][-1])\n</pre>\n");
    h.push_str("<h2>Log categories</h2>\n<ul>\n");
    for c in Category::ALL {
        h.push_str(&format!(
            "<li><code>{}</code>: {}</li>\n",
            c.name(),
            html_escape(c.description())
        ));
    }
    h.push_str("</ul>\n");
    for (title, causality) in [
        ("Parameters", Causality::Parameter),
        ("Inputs", Causality::Input),
        ("Outputs", Causality::Output),
    ] {
        h.push_str(&format!("<h2>{title}</h2>\n<table>\n<tr><th>name</th><th>VR</th><th>type</th><th>variability</th><th>start</th><th>unit</th><th>description</th></tr>\n"));
        for v in table.variables().iter().filter(|v| v.causality == causality) {
            let start = v.start.as_ref().map_or(String::new(), |s| match s {
                Start::String(x) if x.is_empty() => "\"\"".to_string(),
                other => other.xml(),
            });
            h.push_str(&format!(
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                html_escape(&v.name),
                v.vr,
                v.ty.xml(),
                v.variability.xml(),
                html_escape(&start),
                v.unit.map_or(String::new(), html_escape),
                html_escape(&v.description)
            ));
        }
        h.push_str("</table>\n");
    }
    h.push_str("</body>\n</html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::variables::build_variables;

    #[test]
    fn guid_depends_on_the_table() {
        let t = Table::get();
        let g = guid(t);
        assert_eq!(g.len(), 38);
        assert!(g.starts_with('{') && g.ends_with('}'));
        let mut v = build_variables();
        v[0].description.push('!');
        assert_ne!(guid(&Table::from_variables(v).unwrap()), g);
        let mut v = build_variables();
        v[0].vr = 999;
        assert_ne!(guid(&Table::from_variables(v).unwrap()), g);
        assert_eq!(guid(&Table::from_variables(build_variables()).unwrap()), g);
    }

    #[test]
    fn fnv_reference_value() {
        // FNV-1a 128 of the empty string is the offset basis.
        assert_eq!(fnv1a_128(b""), FNV128_OFFSET);
        assert_ne!(fnv1a_128(b"a"), fnv1a_128(b"b"));
    }
}
