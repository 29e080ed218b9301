//! Build script of the `multicontact-com` package (`package.build` in the root Cargo.toml; it
//! lives here because the repository's top level is fixed). It only limits the dynamic symbol
//! table of the FMU's cdylib to the FMI 2.0 functions; `cargo:rustc-cdylib-link-arg` applies
//! to the cdylib alone (not to the rlib, tests or any dependency), so nothing else rebuilds.
//!
//! rustc links a cdylib with its own version script: `global:` every `#[no_mangle]` function of
//! the whole crate graph, which includes fmi-sys's `callback_log`; `local: *`. A second version
//! script cannot take a name out of that list (rust-lld merges the two, exact global names
//! win), so the two linkers get different, equivalent arguments:
//!
//! * zig (`cargo zigbuild`, the FMU's portable build; cargo-zigbuild sets
//!   `CARGO_ZIGBUILD_TARGET`): `zig cc` passes only the last `--version-script` to its linker,
//!   so `fmu-build/exports.map` replaces rustc's list. zig rejects `--exclude-libs`.
//! * any other linker (rust-lld by default, GNU ld): `--exclude-libs,ALL` keeps every symbol
//!   of a linked archive (all dependency rlibs, std and fmi-sys's C logger included) out of the
//!   dynamic table, so only this crate's own `#[no_mangle]` functions remain: the 44 of
//!   `src/fmi/functions.rs`.
//!
//! `tests/fmu_binary.rs` checks the exported names of both binaries.

use std::path::Path;

fn main() {
    println!("cargo:rerun-if-changed=fmu-build/exports.map");
    println!("cargo:rerun-if-env-changed=CARGO_ZIGBUILD_TARGET");
    if std::env::var_os("CARGO_ZIGBUILD_TARGET").is_some() {
        let dir = std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
        let map = Path::new(&dir).join("fmu-build").join("exports.map");
        println!(
            "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
            map.display()
        );
    } else {
        println!("cargo:rustc-cdylib-link-arg=-Wl,--exclude-libs,ALL");
    }
}
