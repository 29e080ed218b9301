//! cargo-fuzz target `fmi_calls`: see `mcc_fuzz::calls`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| mcc_fuzz::calls::run(data));
