//! cargo-fuzz target `fmu_state`: see `mcc_fuzz::state`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| mcc_fuzz::state::run(data));
