//! Fuzz target `urdf_load`: see `kin_fuzz::urdf_load` for what it checks.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| kin_fuzz::urdf_load::check(data));
