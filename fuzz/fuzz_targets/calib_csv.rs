//! Fuzz target `calib_csv`: see `kin_fuzz::calib_csv` for what it checks.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| kin_fuzz::calib_csv::check(data));
