//! Fuzz target `robot_file`: see `kin_fuzz::robot_file` for what it checks.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| kin_fuzz::robot_file::check(data));
