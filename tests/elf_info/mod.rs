//! What the dynamic loader sees of a shared library, read with the `object` crate: the
//! symbols it exports, the libraries it needs (`DT_NEEDED`) and the symbol versions it needs
//! from them (`.gnu.version_r`, what `objdump -T` shows in parentheses).

#![allow(dead_code)]

use object::elf::DT_NEEDED;
use object::read::elf::{ElfFile64, FileHeader};
use object::{Endianness, Object, ObjectSymbol};
use std::collections::BTreeSet;
use std::path::Path;

/// The dynamic surface of one ELF shared library.
#[derive(Debug)]
pub struct DynamicInfo {
    /// Names of the defined, non-local symbols of `.dynsym`.
    pub exported: BTreeSet<String>,
    /// `DT_NEEDED` entries.
    pub needed_libs: BTreeSet<String>,
    /// (library, version) pairs of `.gnu.version_r`, e.g. ("libc.so.6", "GLIBC_2.17").
    pub needed_versions: BTreeSet<(String, String)>,
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Read the dynamic surface of the ELF file at `path` (panics with the cause when it is not
/// a readable x86-64 ELF file).
pub fn read(path: &Path) -> DynamicInfo {
    let data = std::fs::read(path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()));
    let file = ElfFile64::<Endianness>::parse(&*data)
        .unwrap_or_else(|e| panic!("{} is not a 64-bit ELF file: {e}", path.display()));
    let exported = file
        .dynamic_symbols()
        .filter(|s| !s.is_undefined() && s.is_global())
        .map(|s| s.name().expect("symbol name").to_string())
        .collect();

    let endian = file.elf_header().endian().expect("ELF endianness");
    let sections = file.elf_section_table();

    let mut needed_libs = BTreeSet::new();
    let dynamic = sections.dynamic_table(endian, &*data).expect("dynamic section");
    for d in dynamic.iter() {
        if d.tag == DT_NEEDED {
            needed_libs.insert(text(dynamic.string(d).expect("DT_NEEDED string")));
        }
    }

    let mut needed_versions = BTreeSet::new();
    if let Some((mut needs, link)) = sections.gnu_verneed(endian, &*data).expect(".gnu.version_r") {
        let strings = sections.strings(endian, &*data, link).expect("verneed strings");
        while let Some((need, mut aux)) = needs.next().expect("verneed entry") {
            let lib = text(need.file(endian, strings).expect("verneed file"));
            while let Some(a) = aux.next().expect("vernaux entry") {
                let version = text(a.name(endian, strings).expect("vernaux name"));
                needed_versions.insert((lib.clone(), version));
            }
        }
    }
    DynamicInfo {
        exported,
        needed_libs,
        needed_versions,
    }
}

/// `GLIBC_2.2.5` → `Some([2, 2, 5])`; `None` for other version names.
pub fn glibc_version(name: &str) -> Option<Vec<u32>> {
    let v = name.strip_prefix("GLIBC_")?;
    v.split('.').map(|p| p.parse().ok()).collect()
}

impl DynamicInfo {
    /// The `GLIBC_*` versions needed, highest last (numeric order, not text order).
    pub fn glibc_versions(&self) -> Vec<(Vec<u32>, String)> {
        let mut v: Vec<_> = self
            .needed_versions
            .iter()
            .filter_map(|(_, ver)| glibc_version(ver).map(|n| (n, ver.clone())))
            .collect();
        v.sort();
        v.dedup();
        v
    }

    /// The highest `GLIBC_*` version needed, e.g. "GLIBC_2.34".
    pub fn max_glibc(&self) -> Option<String> {
        self.glibc_versions().pop().map(|(_, s)| s)
    }
}
