//! The FMU's binary as the dynamic loader sees it: built for glibc 2.17 (no symbol version
//! above GLIBC_2.17, only glibc's own libraries needed), and its dynamic symbol table holds
//! exactly the 44 functions of the FMI 2.0 standard, nothing else (before: also fmi-sys's
//! `callback_log`). The exported list is checked three ways: against the standard's list
//! below, against the `#[no_mangle]` functions of `src/fmi/functions.rs`, and against
//! `fmu-build/exports.map` (the version script of the zig link).

mod elf_info;
mod fmu_support;

use std::collections::BTreeSet;
use std::path::PathBuf;

/// The libraries of glibc itself: present wherever glibc is.
const GLIBC_LIBRARIES: [&str; 7] = [
    "libc.so.6",
    "libm.so.6",
    "libdl.so.2",
    "libpthread.so.0",
    "librt.so.1",
    "libutil.so.1",
    "ld-linux-x86-64.so.2",
];

fn standard() -> BTreeSet<String> {
    fmu_host::FMI2_FUNCTIONS.iter().map(|s| s.to_string()).collect()
}

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `binaries/linux64/MultiContactCoM.so` of the FMU under test (built by fmu-build).
fn fmu_binary() -> PathBuf {
    fmu_support::Fmu::get()
        .dir
        .join("binaries/linux64/MultiContactCoM.so")
}

fn diff(what: &str, got: &BTreeSet<String>, want: &BTreeSet<String>) -> String {
    let extra: Vec<_> = got.difference(want).collect();
    let missing: Vec<_> = want.difference(got).collect();
    format!(
        "{what}: {} names; not in the FMI 2.0 list: {extra:?}; missing: {missing:?}",
        got.len()
    )
}

#[test]
fn fmu_binary_needs_no_glibc_symbol_version_above_2_17() {
    let info = elf_info::read(&fmu_binary());
    let versions = info.glibc_versions();
    // A binary that calls into glibc needs at least its base version (GLIBC_2.2.5 on x86-64):
    // an empty list would mean the versions were not read.
    assert!(
        versions.iter().any(|(_, v)| v == "GLIBC_2.2.5"),
        "no GLIBC_2.2.5 among the needed versions {versions:?}"
    );
    let too_new: Vec<_> = versions
        .iter()
        .filter(|(n, _)| n.as_slice() > [2, 17].as_slice())
        .map(|(_, v)| v)
        .collect();
    assert!(
        too_new.is_empty(),
        "the FMU binary needs {too_new:?} (above GLIBC_2.17; `objdump -T` names the symbols): \
         was it built with --native?"
    );
    // Every needed version comes from a glibc library.
    for (lib, v) in &info.needed_versions {
        assert!(
            GLIBC_LIBRARIES.contains(&lib.as_str()),
            "version {v} needed from {lib}, not a glibc library"
        );
    }
}

#[test]
fn fmu_binary_needs_only_glibc_libraries() {
    let info = elf_info::read(&fmu_binary());
    assert!(
        info.needed_libs.contains("libc.so.6"),
        "DT_NEEDED {:?} without libc.so.6: not read?",
        info.needed_libs
    );
    let others: Vec<_> = info
        .needed_libs
        .iter()
        .filter(|l| !GLIBC_LIBRARIES.contains(&l.as_str()))
        .collect();
    assert!(others.is_empty(), "the FMU binary needs {others:?} besides glibc");
}

#[test]
fn fmu_binary_exports_exactly_the_fmi2_functions() {
    let exported = elf_info::read(&fmu_binary()).exported;
    assert_eq!(
        exported,
        standard(),
        "{}",
        diff("FMU binary exports", &exported, &standard())
    );
}

/// The host-linked cdylib (rust-lld, `--exclude-libs,ALL`; `cargo run -p fmu-build -- --native`)
/// has the same surface.
#[test]
fn native_cdylib_exports_exactly_the_fmi2_functions() {
    let exported = elf_info::read(&fmu_support::native_cdylib()).exported;
    assert_eq!(
        exported,
        standard(),
        "{}",
        diff("native cdylib exports", &exported, &standard())
    );
}

/// Every `#[no_mangle]` function of `src/`, by name (a `#[no_mangle]` item of this crate is
/// exported by the host link whatever the version script says).
fn no_mangle_functions() -> BTreeSet<String> {
    fn walk(dir: &std::path::Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("read {}: {e}", dir.display())) {
            let p = e.expect("dir entry").path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(&workspace().join("src"), &mut files);
    let mut names = BTreeSet::new();
    for f in files {
        let text = std::fs::read_to_string(&f).expect("read source");
        assert!(
            !text.contains("#[export_name") && !text.contains("#[unsafe(export_name"),
            "{}: export_name is not covered by this test",
            f.display()
        );
        let lines: Vec<&str> = text.lines().collect();
        for (i, l) in lines.iter().enumerate() {
            let t = l.trim();
            if t == "#[no_mangle]" || t == "#[unsafe(no_mangle)]" {
                let next = lines.get(i + 1).map_or("", |n| n.trim());
                let name = next
                    .split("fn ")
                    .nth(1)
                    .and_then(|r| r.split('(').next())
                    .unwrap_or_else(|| {
                        panic!(
                            "{}:{}: #[no_mangle] not followed by a function: `{next}`",
                            f.display(),
                            i + 2
                        )
                    });
                assert!(names.insert(name.trim().to_string()), "{name} defined twice");
            }
        }
    }
    names
}

#[test]
fn source_exports_exactly_the_fmi2_functions() {
    let names = no_mangle_functions();
    assert_eq!(
        names,
        standard(),
        "{}",
        diff("#[no_mangle] functions in src/", &names, &standard())
    );
}

#[test]
fn version_script_lists_exactly_the_fmi2_functions() {
    let path = workspace().join("fmu-build/exports.map");
    let text = std::fs::read_to_string(&path).expect("read fmu-build/exports.map");
    // Drop the /* ... */ comment, then read `global: a; b; ... local: *;`.
    let body = text.split("*/").last().expect("text after the comment");
    let global = body
        .split("global:")
        .nth(1)
        .and_then(|g| g.split("local:").next())
        .expect("a `global:` part before `local:`");
    let local = body.split("local:").nth(1).expect("a `local:` part");
    assert_eq!(
        local.split(';').next().map(str::trim),
        Some("*"),
        "`local: *;` keeps everything else out"
    );
    let names: BTreeSet<String> = global
        .split(';')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(String::from)
        .collect();
    assert_eq!(
        names,
        standard(),
        "{}",
        diff("exports.map global", &names, &standard())
    );
}
