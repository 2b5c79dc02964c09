//! Finds the shared reference folder for the tests that embed it (crates/testdata).
include!("../testdata/build_support.rs");

fn main() {
    emit_shared_folders(&[SharedFolder {
        which: "reference",
        cfg: "shared_reference",
        env: "GLIDER_SHARED_REFERENCE_DIR",
        tests: "tests/flight_parity.rs (needs ../shared/reference/gliderflight)",
    }]);
}
