//! `modelDescription.xml` of an FMI 2.0 Co-Simulation FMU: GUID, model identifier and the
//! scalar variables (name → value reference, type, causality, variability, start).

use quick_xml::events::{BytesStart, Event};
use std::collections::HashMap;
use std::fmt;
use std::path::Path;

/// The value type of a variable (an `Enumeration` is an Integer through the C API).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ValueType {
    /// `fmi2Real`.
    Real,
    /// `fmi2Integer` (also `Enumeration`).
    Integer,
    /// `fmi2Boolean`.
    Boolean,
    /// `fmi2String`.
    String,
}

impl ValueType {
    fn parse(tag: &[u8]) -> Option<ValueType> {
        match tag {
            b"Real" => Some(ValueType::Real),
            b"Integer" | b"Enumeration" => Some(ValueType::Integer),
            b"Boolean" => Some(ValueType::Boolean),
            b"String" => Some(ValueType::String),
            _ => None,
        }
    }
}

/// An enumerated attribute of the standard: the enum, `parse` and Display (the value).
macro_rules! attribute_enum {
    ($(#[$doc:meta])* $ty:ident { $($(#[$vdoc:meta])* $v:ident = $s:literal),* $(,)? }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $ty {
            $($(#[$vdoc])* $v,)*
        }
        impl $ty {
            fn parse(s: &str) -> Option<$ty> {
                match s {
                    $($s => Some($ty::$v),)*
                    _ => None,
                }
            }
            /// The attribute value of the standard.
            pub fn as_str(self) -> &'static str {
                match self {
                    $($ty::$v => $s,)*
                }
            }
        }
        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

attribute_enum!(
    /// FMI 2.0 causality (default `local`).
    Causality {
        Parameter = "parameter",
        CalculatedParameter = "calculatedParameter",
        Input = "input",
        Output = "output",
        Local = "local",
        Independent = "independent",
    }
);

attribute_enum!(
    /// FMI 2.0 variability (default `continuous`).
    Variability {
        Constant = "constant",
        Fixed = "fixed",
        Tunable = "tunable",
        Discrete = "discrete",
        Continuous = "continuous",
    }
);

/// One `ScalarVariable`.
#[derive(Clone, Debug)]
pub struct Variable {
    /// Its name.
    pub name: String,
    /// Its value reference.
    pub vr: u32,
    /// Its type.
    pub ty: ValueType,
    /// Its causality.
    pub causality: Causality,
    /// Its variability.
    pub variability: Variability,
    /// The `start` attribute of its type element, as written.
    pub start: Option<String>,
}

/// What a host needs of a modelDescription.xml.
#[derive(Debug, Default)]
pub struct ModelDescription {
    /// `guid`.
    pub guid: String,
    /// `modelName`.
    pub model_name: String,
    /// `CoSimulation/@modelIdentifier`: the binary is `binaries/linux64/<it>.so`.
    pub model_identifier: String,
    /// `generationTool` (empty when absent).
    pub generation_tool: String,
    /// The variables in document order.
    pub variables: Vec<Variable>,
    by_name: HashMap<String, usize>,
}

impl ModelDescription {
    /// Parse the XML; errors name `origin` (the FMU) and the cause.
    pub fn parse(xml: &str, origin: &Path) -> Result<ModelDescription, String> {
        let err = |m: String| format!("{}: modelDescription.xml: {m}", origin.display());
        let mut md = ModelDescription::default();
        let mut reader = quick_xml::Reader::from_str(xml);
        // The ScalarVariable being read (its type element follows).
        let mut current: Option<Variable> = None;
        loop {
            let ev = reader.read_event().map_err(|e| err(format!("XML error: {e}")))?;
            let (e, empty) = match &ev {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(e) => {
                    if e.local_name().as_ref() == b"ScalarVariable" {
                        current = None;
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let name = e.local_name();
            match name.as_ref() {
                b"fmiModelDescription" => {
                    let a = attributes(e).map_err(err)?;
                    if a.get("fmiVersion").map(String::as_str) != Some("2.0") {
                        return Err(err(format!(
                            "fmiVersion is {:?}, this master runs FMI 2.0 only",
                            a.get("fmiVersion")
                        )));
                    }
                    md.guid = a.get("guid").cloned().ok_or_else(|| err("no guid".into()))?;
                    md.model_name = a.get("modelName").cloned().unwrap_or_default();
                    md.generation_tool = a.get("generationTool").cloned().unwrap_or_default();
                }
                b"CoSimulation" => {
                    let a = attributes(e).map_err(err)?;
                    md.model_identifier = a
                        .get("modelIdentifier")
                        .cloned()
                        .ok_or_else(|| err("CoSimulation has no modelIdentifier".into()))?;
                }
                b"ScalarVariable" => {
                    let a = attributes(e).map_err(err)?;
                    let vname = a
                        .get("name")
                        .cloned()
                        .ok_or_else(|| err("a ScalarVariable has no name".into()))?;
                    let vr = a
                        .get("valueReference")
                        .and_then(|v| v.parse().ok())
                        .ok_or_else(|| err(format!("variable {vname}: bad valueReference")))?;
                    let c = a.get("causality").map_or("local", String::as_str);
                    let causality = Causality::parse(c)
                        .ok_or_else(|| err(format!("variable {vname}: unknown causality {c:?}")))?;
                    let v = a.get("variability").map_or("continuous", String::as_str);
                    let variability = Variability::parse(v)
                        .ok_or_else(|| err(format!("variable {vname}: unknown variability {v:?}")))?;
                    if !empty {
                        current = Some(Variable {
                            name: vname,
                            vr,
                            ty: ValueType::Real,
                            causality,
                            variability,
                            start: None,
                        });
                    }
                }
                tag => {
                    let ty = ValueType::parse(tag);
                    if let (Some(ty), Some(v)) = (ty, ty.and_then(|_| current.take())) {
                        let a = attributes(e).map_err(err)?;
                        md.by_name.insert(v.name.clone(), md.variables.len());
                        md.variables.push(Variable {
                            ty,
                            start: a.get("start").cloned(),
                            ..v
                        });
                    }
                }
            }
        }
        if md.model_identifier.is_empty() {
            return Err(err("no CoSimulation element: not a co-simulation FMU".into()));
        }
        Ok(md)
    }

    /// The variable named `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }
}

/// The attributes of an XML element (local names, unescaped values).
pub fn attributes(e: &BytesStart) -> Result<HashMap<String, String>, String> {
    let mut out = HashMap::new();
    for a in e.attributes() {
        let a = a.map_err(|x| format!("bad XML attribute: {x}"))?;
        let key = String::from_utf8_lossy(a.key.local_name().as_ref()).into_owned();
        let value = a
            .unescape_value()
            .map_err(|x| format!("bad XML attribute value: {x}"))?;
        out.insert(key, value.into_owned());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g-1}" generationTool="pythonfmu 0.7">
  <CoSimulation modelIdentifier="Mid"/>
  <TypeDefinitions><SimpleType name="E"><Enumeration><Item name="a" value="1"/></Enumeration></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="7" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="k" valueReference="8" causality="parameter" variability="tunable"><Integer start="3"/></ScalarVariable>
    <ScalarVariable name="e" valueReference="9" causality="input"><Enumeration declaredType="E" start="1"/></ScalarVariable>
    <ScalarVariable name="s" valueReference="10" causality="parameter" variability="fixed"><String start="a&amp;b"/></ScalarVariable>
    <ScalarVariable name="b" valueReference="11"><Boolean/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn variables_with_their_attributes() {
        let md = ModelDescription::parse(XML, Path::new("m.fmu")).unwrap();
        assert_eq!((md.guid.as_str(), md.model_identifier.as_str()), ("{g-1}", "Mid"));
        assert_eq!(
            (md.model_name.as_str(), md.generation_tool.as_str()),
            ("M", "pythonfmu 0.7")
        );
        let names: Vec<_> = md.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["x", "k", "e", "s", "b"]);
        let x = md.variable("x").unwrap();
        assert_eq!(
            (x.vr, x.ty, x.causality, x.variability),
            (7, ValueType::Real, Causality::Output, Variability::Continuous)
        );
        assert_eq!(x.start, None);
        let k = md.variable("k").unwrap();
        assert_eq!(
            (k.ty, k.variability, k.start.as_deref()),
            (ValueType::Integer, Variability::Tunable, Some("3"))
        );
        assert_eq!(
            md.variable("e").unwrap().ty,
            ValueType::Integer,
            "an Enumeration is an Integer"
        );
        assert_eq!(
            md.variable("s").unwrap().start.as_deref(),
            Some("a&b"),
            "unescaped"
        );
        let b = md.variable("b").unwrap();
        assert_eq!((b.ty, b.causality), (ValueType::Boolean, Causality::Local));
        assert!(md.variable("nothing").is_none());
        assert_eq!(Causality::CalculatedParameter.to_string(), "calculatedParameter");
    }

    #[test]
    fn errors_name_the_fmu_and_the_cause() {
        let err = |xml: &str| ModelDescription::parse(xml, Path::new("m.fmu")).unwrap_err();
        let e = err(&XML.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0""#));
        assert!(
            e.starts_with("m.fmu: modelDescription.xml: fmiVersion is Some(\"3.0\")"),
            "{e}"
        );
        let e = err(&XML.replace(r#"<CoSimulation modelIdentifier="Mid"/>"#, ""));
        assert!(
            e.ends_with("no CoSimulation element: not a co-simulation FMU"),
            "{e}"
        );
        let e = err(&XML.replace(r#"valueReference="8""#, r#"valueReference="-8""#));
        assert!(e.ends_with("variable k: bad valueReference"), "{e}");
        let e = err(&XML.replace(r#"causality="input""#, r#"causality="inout""#));
        assert!(e.ends_with(r#"variable e: unknown causality "inout""#), "{e}");
        let e = err(&XML.replace(r#" guid="{g-1}""#, ""));
        assert!(e.ends_with("no guid"), "{e}");
        let e = err(&XML.replace("</ModelVariables>", "</ModelVariable>"));
        assert!(e.contains("XML error"), "{e}");
    }
}
