//! Names the tests build.rs compiled out because the shared data folder was missing (its
//! `cargo:warning` says the same at build time), so a run without it says what it skipped.
#![cfg(not(target_arch = "wasm32"))]

#[test]
fn tests_that_embed_shared_data_are_compiled_in_or_reported() {
    if !cfg!(shared_data) {
        let var = glider_testdata::SHARED_DATA_VAR;
        let needs = "../shared/data/glider/bass-20150407T1300 and bass-20160909T1733/cac";
        glider_testdata::compiled_out("slocum_real (all its tests)", needs, var);
        let needs = "../shared/data/currents/wa_RTOFS_global.nc";
        glider_testdata::compiled_out(
            "import_golden::the_rtofs_current_import_from_bytes_is_golden",
            needs,
            var,
        );
    }
}
