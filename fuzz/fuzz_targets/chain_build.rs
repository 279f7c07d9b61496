//! Fuzz target `chain_build`: see `kin_fuzz::chain_build` for what it checks.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| kin_fuzz::chain_build::check(data));
