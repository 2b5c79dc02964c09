//! libFuzzer target: `glider_tests::fuzzing::geotiff_read` on arbitrary bytes (one parser only).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| glider_tests::fuzzing::geotiff_read(data));
