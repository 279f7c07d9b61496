//! Fuzz target `ik_solve`: see `kin_fuzz::ik_solve` for what it checks.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| kin_fuzz::ik_solve::check(data));
