//! libFuzzer target: `glider_tests::fuzzing::bundle` on arbitrary bytes.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| glider_tests::fuzzing::bundle(data));
