//! Finds the shared data folder for the tests that embed it (crates/testdata).
include!("../testdata/build_support.rs");

fn main() {
    emit_shared_folders(&[SharedFolder {
        which: "data",
        cfg: "shared_data",
        env: "GLIDER_SHARED_DATA_DIR",
        tests: "tests/slocum_real.rs and import_golden's RTOFS current digest (need ../shared/data)",
    }]);
}
