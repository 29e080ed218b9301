//! cargo-fuzz target `plan`: see `mcc_fuzz::plans`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| mcc_fuzz::plans::run(data));
