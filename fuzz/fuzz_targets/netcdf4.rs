//! libFuzzer target: `glider_tests::fuzzing::netcdf4` on arbitrary bytes (one parser only).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| glider_tests::fuzzing::netcdf4(data));
