//! libFuzzer target: `glider_tests::fuzzing::dac` on arbitrary bytes (the DAC reader only).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| glider_tests::fuzzing::dac(data));
