//! Where the plan of the `plan` parameter comes from, and the FMU's resource directory.
//!
//! The value of `plan` is read by one explicit rule:
//!
//! * empty (or only white space): the default plan, `resources/default_plan.toml` of the
//!   FMU (the copy built into the binary when the master gave no resource directory);
//! * containing a line break (`\n` or `\r`): the plan TOML text itself;
//! * anything else: a plan file, as a path (absolute, relative to the working directory,
//!   or relative to the FMU's `resources/` when it does not exist in the working directory)
//!   or as a `file:` URI.
//!
//! A plan always has more than one line (TOML puts `initial_com_height` and each
//! `[[phase]]` on lines of their own), so inline plan text always qualifies, and a path may
//! contain any character but a line break (`=` included). A one-line value that cannot be
//! read as a file but looks like TOML is refused with a hint that inline text needs a line
//! break.

use super::logger::echo;
use crate::generator::plan::{Plan, DEFAULT_PLAN_TOML};
use std::path::{Path, PathBuf};

/// Name of the default plan file in the FMU's `resources/` directory.
pub const DEFAULT_PLAN_FILE: &str = "default_plan.toml";
/// The start value of `plan`: the default plan.
pub const START: &str = "";

/// What a value of `plan` names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanValue<'a> {
    /// The default plan.
    Default,
    /// Plan TOML text.
    Inline(&'a str),
    /// A path or `file:` URI of a plan file (trimmed).
    File(&'a str),
}

impl PlanValue<'_> {
    /// Apply the rule of the module doc.
    pub fn of(value: &str) -> PlanValue<'_> {
        if value.trim().is_empty() {
            PlanValue::Default
        } else if value.contains(['\n', '\r']) {
            PlanValue::Inline(value)
        } else {
            PlanValue::File(value.trim())
        }
    }
}

/// Parse `fmuResourceLocation` (a `file:` URI) into a directory path.
pub fn resource_dir(uri: &str) -> Option<PathBuf> {
    let rest = uri
        .strip_prefix("file://")
        .or_else(|| uri.strip_prefix("file:"))?;
    // `file://localhost/x`, `file:///x` and `file:/x` all name /x.
    let rest = rest.strip_prefix("localhost").unwrap_or(rest);
    if !rest.starts_with('/') {
        return None;
    }
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    let s = String::from_utf8(out).ok()?;
    Some(PathBuf::from(s))
}

/// The default plan file next to a resources directory (for tools).
pub fn default_plan_path(resources: &Path) -> PathBuf {
    resources.join(DEFAULT_PLAN_FILE)
}

/// The file a [`PlanValue::File`] names: `file:` URIs are accepted; a relative path is
/// taken from the working directory, or from `resources` when it does not exist there.
pub fn plan_path(value: &str, resources: Option<&Path>) -> PathBuf {
    let p = if value.starts_with("file:") {
        resource_dir(value).unwrap_or_else(|| PathBuf::from(value))
    } else {
        PathBuf::from(value)
    };
    if p.is_relative() && !p.exists() {
        if let Some(dir) = resources {
            let alt = dir.join(&p);
            if alt.exists() {
                return alt;
            }
        }
    }
    p
}

/// Largest plan file read \[bytes\] (16 MiB: a plan of the maximum 10 000 phases is ≈ 1.5 MB).
pub const MAX_PLAN_BYTES: u64 = 16 << 20;

/// Read a plan file: only a regular file (a FIFO would block the call forever, `/dev/zero`
/// would read until memory runs out) of at most [`MAX_PLAN_BYTES`].
fn read_plan_file(path: &Path) -> Result<String, String> {
    use std::io::Read;
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if !meta.is_file() {
        return Err("not a regular file (a directory, FIFO, socket or device is never read)".to_string());
    }
    if meta.len() > MAX_PLAN_BYTES {
        return Err(format!(
            "{} bytes, more than the {MAX_PLAN_BYTES} bytes a plan file may have",
            meta.len()
        ));
    }
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut text = String::new();
    file.take(MAX_PLAN_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(|e| e.to_string())?;
    if text.len() as u64 > MAX_PLAN_BYTES {
        return Err(format!(
            "more than the {MAX_PLAN_BYTES} bytes a plan file may have"
        ));
    }
    Ok(text)
}

/// Read and parse the plan `value` names. Returns the plan and where it came from;
/// errors name the parameter `name`.
pub fn load(value: &str, resources: Option<&Path>, name: &str) -> Result<(Plan, String), String> {
    let (text, source) = match PlanValue::of(value) {
        PlanValue::Default => match resources {
            Some(dir) => {
                let path = default_plan_path(dir);
                match read_plan_file(&path) {
                    Ok(t) => (t, format!("default plan `{}`", path.display())),
                    Err(e) => {
                        return Err(format!(
                            "parameter `{name}` is empty but the default plan `{}` cannot be read: {e}",
                            echo(&path.display().to_string())
                        ))
                    }
                }
            }
            None => (DEFAULT_PLAN_TOML.to_string(), "built-in default plan".to_string()),
        },
        PlanValue::Inline(text) => (text.to_string(), "inline TOML text".to_string()),
        PlanValue::File(file) => {
            let path = plan_path(file, resources);
            match read_plan_file(&path) {
                Ok(t) => (t, format!("file `{}`", echo(&path.display().to_string()))),
                Err(e) => {
                    let hint = if file.contains('=') || file.starts_with('[') {
                        " (a value without a line break is a file name; plan TOML text must contain a line break)"
                    } else {
                        ""
                    };
                    return Err(format!(
                        "parameter `{name}`: cannot read plan file `{}`: {e}{hint}",
                        echo(&path.display().to_string())
                    ));
                }
            }
        }
    };
    let plan = Plan::from_toml_str(&text).map_err(|e| format!("parameter `{name}` ({source}): {e}"))?;
    Ok((plan, source))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris() {
        assert_eq!(
            resource_dir("file:///tmp/a%20b/resources"),
            Some(PathBuf::from("/tmp/a b/resources"))
        );
        assert_eq!(
            resource_dir("file:/x/resources"),
            Some(PathBuf::from("/x/resources"))
        );
        assert_eq!(resource_dir("file://localhost/x"), Some(PathBuf::from("/x")));
        assert_eq!(resource_dir("file://otherhost/x"), None);
        assert_eq!(resource_dir("http://x/y"), None);
        assert_eq!(resource_dir("file:///bad%zz"), None);
    }

    #[test]
    fn a_line_break_makes_inline_text_everything_else_is_a_file() {
        assert_eq!(PlanValue::of(""), PlanValue::Default);
        assert_eq!(PlanValue::of(" \t"), PlanValue::Default);
        assert_eq!(PlanValue::of("a = 1\nb = 2"), PlanValue::Inline("a = 1\nb = 2"));
        assert_eq!(PlanValue::of("a = 1\r\n"), PlanValue::Inline("a = 1\r\n"));
        assert_eq!(PlanValue::of(" plans/x.toml "), PlanValue::File("plans/x.toml"));
        // A path containing '=' is a path.
        assert_eq!(
            PlanValue::of("/tmp/run=3/plan.toml"),
            PlanValue::File("/tmp/run=3/plan.toml")
        );
        assert_eq!(
            PlanValue::of("file:///tmp/p.toml"),
            PlanValue::File("file:///tmp/p.toml")
        );
    }

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("mcc-plan-source-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn plans_load_from_files_with_equals_signs_uris_and_resources() {
        let dir = temp_dir("files");
        let odd = dir.join("run=3");
        std::fs::create_dir_all(&odd).unwrap();
        let file = odd.join("plan.toml");
        std::fs::write(&file, DEFAULT_PLAN_TOML).unwrap();
        let phases = Plan::from_toml_str(DEFAULT_PLAN_TOML).unwrap().phases.len();
        let path = file.to_str().unwrap();
        let (plan, source) = load(path, None, "plan").unwrap();
        assert_eq!((plan.phases.len(), source), (phases, format!("file `{path}`")));
        let uri = format!("file://{}", path.replace('=', "%3D"));
        assert_eq!(load(&uri, None, "plan").unwrap().0.phases.len(), phases);
        // Relative to the resources directory; the empty value reads its default plan.
        std::fs::write(dir.join(DEFAULT_PLAN_FILE), DEFAULT_PLAN_TOML).unwrap();
        let (_, source) = load("run=3/plan.toml", Some(&dir), "plan").unwrap();
        assert_eq!(source, format!("file `{path}`"));
        let (_, source) = load("", Some(&dir), "plan").unwrap();
        assert!(source.starts_with("default plan"), "{source}");
        assert_eq!(load("", None, "plan").unwrap().1, "built-in default plan");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn one_line_toml_is_refused_with_a_hint() {
        let e = load("initial_com_height = 0.8", None, "plan").unwrap_err();
        assert!(e.contains("`plan`") && e.contains("cannot read plan file"), "{e}");
        assert!(e.contains("must contain a line break"), "{e}");
        let e = load("/does/not/exist.toml", None, "plan").unwrap_err();
        assert!(
            e.contains("cannot read plan file `/does/not/exist.toml`") && !e.contains("line break"),
            "{e}"
        );
        let e = load("initial_com_height = 0.8\n[[phase]\n", None, "plan").unwrap_err();
        assert!(e.contains("(inline TOML text)") && e.contains("line 2"), "{e}");
    }
}
