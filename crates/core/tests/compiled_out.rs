//! Names the tests build.rs compiled out because the shared reference folder was missing
//! (its `cargo:warning` says the same at build time), so a run without it says what it
//! skipped.
#![cfg(not(target_arch = "wasm32"))]

#[test]
fn tests_that_embed_the_shared_reference_are_compiled_in_or_reported() {
    if !cfg!(shared_reference) {
        glider_testdata::compiled_out(
            "flight_parity (all its tests)",
            "../shared/reference/gliderflight",
            glider_testdata::SHARED_REFERENCE_VAR,
        );
    }
}
