//! The coupled system: instances and connections from an SSP's `SystemStructure.ssd` or
//! from the command line and a connection table (CSV).

use crate::args::Args;
use fmu_host::model_description::attributes;
use quick_xml::events::Event;
use std::path::{Path, PathBuf};

pub struct Connection {
    /// (instance, output variable).
    pub from: (String, String),
    /// (instance, input variable).
    pub to: (String, String),
}

pub struct System {
    /// (instance name, FMU path) in instance order.
    pub components: Vec<(String, PathBuf)>,
    pub connections: Vec<Connection>,
    /// (instance, variable, value as text): SSP parameters, then `--set`.
    pub params: Vec<(String, String, String)>,
    _ssp_dir: Option<TempDir>,
}

struct TempDir(PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The system of the command line: `--ssp`, or the generator and plant FMUs coupled by
/// `--connections`; `--set` values after the SSP's parameters.
pub fn from_args(args: &Args) -> Result<System, String> {
    let mut system = match &args.ssp {
        Some(ssp) => read_ssp(ssp)?,
        None => System {
            components: vec![
                ("generator".into(), args.generator.clone()),
                ("plant".into(), args.plant.clone()),
            ],
            connections: read_connections_csv(&args.connections)?,
            params: Vec::new(),
            _ssp_dir: None,
        },
    };
    system.params.extend(args.sets.iter().cloned());
    Ok(system)
}

fn read_connections_csv(path: &Path) -> Result<Vec<Connection>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines().enumerate();
    let header = lines.next().map(|(_, l)| l.trim()).unwrap_or("");
    if header != "source,source_variable,target,target_variable,type" {
        return Err(format!(
            "{}: the first line must be `source,source_variable,target,target_variable,type`",
            path.display()
        ));
    }
    let mut out = Vec::new();
    for (n, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        if f.len() != 5 {
            return Err(format!(
                "{} line {}: expected 5 fields, got {}",
                path.display(),
                n + 1,
                f.len()
            ));
        }
        out.push(Connection {
            from: (f[0].into(), f[1].into()),
            to: (f[2].into(), f[3].into()),
        });
    }
    Ok(out)
}

fn read_ssp(path: &Path) -> Result<System, String> {
    let dir = TempDir(fmu_host::temp_dir("rust_master", "ssp")?);
    fmu_host::unzip(path, &dir.0)?;
    let ssd = dir.0.join("SystemStructure.ssd");
    let xml = std::fs::read_to_string(&ssd)
        .map_err(|e| format!("{}: no SystemStructure.ssd ({e})", path.display()))?;
    let err = |m: String| format!("{}: SystemStructure.ssd: {m}", path.display());
    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut components = Vec::new();
    let mut connections = Vec::new();
    let mut params = Vec::new();
    let mut component: Option<String> = None;
    let mut parameter: Option<String> = None;
    loop {
        let ev = reader.read_event().map_err(|e| err(format!("XML error: {e}")))?;
        match &ev {
            Event::Start(e) | Event::Empty(e) => {
                let a = attributes(e).map_err(err)?;
                let empty = matches!(ev, Event::Empty(_));
                match e.local_name().as_ref() {
                    b"Component" => {
                        let name = a
                            .get("name")
                            .cloned()
                            .ok_or_else(|| err("a Component has no name".into()))?;
                        let source = a
                            .get("source")
                            .ok_or_else(|| err(format!("component {name} has no source")))?;
                        let fmu = dir.0.join(source);
                        if !fmu.is_file() {
                            return Err(err(format!(
                                "component {name}: source {source} is not in the SSP"
                            )));
                        }
                        components.push((name.clone(), fmu));
                        if !empty {
                            component = Some(name);
                        }
                    }
                    b"Connection" => {
                        let get = |k: &str| {
                            a.get(k)
                                .cloned()
                                .ok_or_else(|| err(format!("a Connection has no {k}")))
                        };
                        connections.push(Connection {
                            from: (get("startElement")?, get("startConnector")?),
                            to: (get("endElement")?, get("endConnector")?),
                        });
                    }
                    b"Parameter" => parameter = a.get("name").cloned(),
                    b"Real" | b"Integer" | b"Boolean" | b"String" | b"Enumeration" => {
                        if let (Some(c), Some(p), Some(v)) = (&component, &parameter, a.get("value")) {
                            params.push((c.clone(), p.clone(), v.clone()));
                        }
                    }
                    _ => {}
                }
            }
            Event::End(e) => match e.local_name().as_ref() {
                b"Component" => component = None,
                b"Parameter" => parameter = None,
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    if components.is_empty() {
        return Err(err("no Component".into()));
    }
    Ok(System {
        components,
        connections,
        params,
        _ssp_dir: Some(dir),
    })
}
