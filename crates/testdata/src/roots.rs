// Where the shared folders are. The library uses this file as a module and the build
// scripts of glider_core and glider_formats `include!` it, so a file embedded at compile
// time and a file read at run time come from the same folder.

/// The shared data folder: `$GLIDER_SHARED_DATA`, else `<repo>/../shared/data`.
pub fn shared_data_root(repo: &std::path::Path) -> std::path::PathBuf {
    shared_root(repo, SHARED_DATA_VAR, "data")
}

/// The shared reference folder: `$GLIDER_SHARED_REFERENCE`, else `<repo>/../shared/reference`.
pub fn shared_reference_root(repo: &std::path::Path) -> std::path::PathBuf {
    shared_root(repo, SHARED_REFERENCE_VAR, "reference")
}

/// Overrides the shared data folder.
pub const SHARED_DATA_VAR: &str = "GLIDER_SHARED_DATA";
/// Overrides the shared reference folder.
pub const SHARED_REFERENCE_VAR: &str = "GLIDER_SHARED_REFERENCE";
/// `1` turns every skip for a missing shared file into a failure (CI sets it).
pub const REQUIRE_VAR: &str = "GLIDER_REQUIRE_SHARED_DATA";

/// Whether a missing shared file must fail rather than skip.
pub fn shared_data_required() -> bool {
    std::env::var_os(REQUIRE_VAR).is_some_and(|v| v == "1")
}

fn shared_root(repo: &std::path::Path, var: &str, leaf: &str) -> std::path::PathBuf {
    match std::env::var_os(var) {
        Some(dir) if !dir.is_empty() => std::path::PathBuf::from(dir),
        _ => repo.join("..").join("shared").join(leaf),
    }
}
