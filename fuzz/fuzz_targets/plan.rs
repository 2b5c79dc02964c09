//! libFuzzer target: `glider_tests::fuzzing::plan` on arbitrary bytes.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| glider_tests::fuzzing::plan(data));
