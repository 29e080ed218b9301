//! The fuzz harness of the FMU and its plan reader (issue 11 §7), shared by the three
//! cargo-fuzz targets in `fuzz_targets/` and the seed writer (`src/bin/seeds.rs`):
//!
//! * `plan` ([`plans`]): `Plan::from_toml_str` on arbitrary text and on structured edits of
//!   the seed plans and the bundled default plan; every accepted plan runs a `Generator`;
//! * `fmu_state` ([`state`]): `fmi2DeSerializeFMUstate` on mutated real serialized states,
//!   then set and step;
//! * `fmi_calls` ([`calls`]): a byte-driven sequence of FMI calls on one instance.
//!
//! The FMU is the crate linked into the fuzz binary (`multicontact_com::fmi::functions`,
//! the same code as the FMU's shared library), driven through its C API by [`host`].
//! Commands: `tests/fuzz/README.md`.

pub mod calls;
pub mod findings;
pub mod host;
pub mod input;
pub mod plans;
pub mod state;
