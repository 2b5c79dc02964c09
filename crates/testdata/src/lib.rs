//! Dev-only helper of the tests: where their data lives and how a golden file is checked.
//!
//! **Data.** Files the project may commit (the Debian-derived ETOPO5 grid and its
//! rewrites, files the project generates, small synthetic fixtures) live in `tests/data`.
//! Files from public repositories are never committed: they are read from the shared data
//! folder beside the project, `$GLIDER_SHARED_DATA` or else `<repo>/../shared/data`
//! (and `$GLIDER_SHARED_REFERENCE` or `<repo>/../shared/reference`). A file is named by
//! its path under `../shared/data` (`currents/wa_RTOFS_global.nc`,
//! `bathymetry/other/bathy_1m.nc`); [`corpus`] maps such a name to the committed copy
//! when there is one and to the shared folder otherwise. When a shared file is missing the
//! lookups print `skipped: <test>: needs <folder>/<name> (set GLIDER_SHARED_DATA)` and
//! return `None`; with `GLIDER_REQUIRE_SHARED_DATA=1` (CI) they fail the test instead.
//! Tests that embed shared files at compile time find the folder through the build scripts
//! of `glider_core` and `glider_formats`, which include `roots.rs` from this crate.
//!
//! **Goldens.** [`golden`] compares a result with its committed golden file and fails
//! with a readable diff, or writes the file when the bless variable is set.
//!
//! DEVELOPERS.md at the repository root says all of this for people.

pub mod golden;
mod roots;

use std::io::Write;
use std::path::{Path, PathBuf};

pub use roots::{REQUIRE_VAR, SHARED_DATA_VAR, SHARED_REFERENCE_VAR, shared_data_required};

/// Committed files whose name (their path under `../shared/data`) is not their path under
/// `tests/data/formats`.
const COMMITTED_ELSEWHERE: &[(&str, &str)] = &[("bathymetry/gom_etopo5.nc", "gom_etopo5.nc")];

/// The repository root.
pub fn repo_root() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.canonicalize().unwrap_or(root)
}

/// A committed file or folder under `tests/data` (it must be there).
pub fn committed(rel: &str) -> PathBuf {
    let p = repo_root().join("tests/data").join(rel);
    assert!(p.exists(), "{} is committed but missing", p.display());
    p
}

/// The shared data folder (it may be missing).
pub fn shared_data_root() -> PathBuf {
    roots::shared_data_root(&repo_root())
}

/// The shared reference folder (it may be missing).
pub fn shared_reference_root() -> PathBuf {
    roots::shared_reference_root(&repo_root())
}

/// A file of the format corpus by its name, its path under `../shared/data`: the
/// committed copy under `tests/data/formats` (Debian-derived and generated files), else
/// the shared folder's file. `None`, after printing why, when neither exists.
pub fn corpus(name: &str) -> Option<PathBuf> {
    resolve(name).or_else(|| shared(name))
}

/// [`corpus`] without the message.
fn resolve(name: &str) -> Option<PathBuf> {
    let tree = repo_root().join("tests/data");
    if let Some((_, rel)) = COMMITTED_ELSEWHERE.iter().find(|(n, _)| *n == name) {
        return Some(tree.join(rel));
    }
    let committed = tree.join("formats").join(name);
    if committed.is_file() {
        return Some(committed);
    }
    Some(shared_data_root().join(name)).filter(|p| p.is_file())
}

/// The files of `names` that are here (see [`corpus`]), with one line for the running test
/// naming those that are not (or a failure under `GLIDER_REQUIRE_SHARED_DATA=1`): for
/// tests that loop over the corpus.
pub fn corpus_each(names: &[String]) -> Vec<(String, PathBuf)> {
    let (mut here, mut missing) = (Vec::new(), Vec::new());
    for name in names {
        match resolve(name) {
            Some(p) => here.push((name.clone(), p)),
            None => missing.push(name.as_str()),
        }
    }
    if !missing.is_empty() {
        let (shown, hint) = shown_root(SHARED_DATA_VAR, "../shared/data");
        let list: Vec<String> = missing.iter().take(3).map(|n| format!("{shown}/{n}")).collect();
        let more = match missing.len() {
            n if n > 3 => format!(" and {} more", n - 3),
            _ => String::new(),
        };
        let part = format!(" ({} of its {} files)", missing.len(), names.len());
        skip_part(&part, &format!("{}{more}", list.join(", ")), &hint);
    }
    here
}

/// A file of the shared data folder by its name, or `None` after printing why.
pub fn shared(name: &str) -> Option<PathBuf> {
    found(shared_data_root(), SHARED_DATA_VAR, "../shared/data", name)
}

/// A file or folder of the shared reference folder, or `None` after printing why.
pub fn reference(name: &str) -> Option<PathBuf> {
    found(
        shared_reference_root(),
        SHARED_REFERENCE_VAR,
        "../shared/reference",
        name,
    )
}

/// The names of the format corpus: one per known answer in `tests/data/formats/oracle`
/// (`<name with / as __>.json` for NetCDF, `.gdalinfo.json` for GeoTIFF), sorted.
pub fn corpus_names() -> Vec<String> {
    let dir = repo_root().join("tests/data/formats/oracle");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| {
            let file = e.ok()?.file_name().to_string_lossy().into_owned();
            let key = file
                .strip_suffix(".tif.gdalinfo.json")
                .map(|k| format!("{k}.tif"))
                .or_else(|| file.strip_suffix(".nc.json").map(|k| format!("{k}.nc")))?;
            Some(key.replace("__", "/"))
        })
        .collect();
    names.sort();
    names
}

/// The oracle key of a corpus name (`currents/x.nc` → `currents__x.nc`).
pub fn oracle_key(name: &str) -> String {
    name.replace('/', "__")
}

/// Prints (bypassing the test harness's capture, so a passing run shows it) that the
/// running test skips what needs `needs`, with a hint on how to provide it, or fails the
/// test when `GLIDER_REQUIRE_SHARED_DATA=1`.
pub fn skip(needs: &str, hint: &str) {
    skip_part("", needs, hint);
}

/// [`skip`] for a part of the test (`part` says which, e.g. ` (6 of its 14 files)`).
fn skip_part(part: &str, needs: &str, hint: &str) {
    let test = current_test();
    if shared_data_required() {
        panic!("{test}{part}: needs {needs}, which is missing, and {REQUIRE_VAR}=1 forbids skipping ({hint})");
    }
    let _ = writeln!(std::io::stderr(), "skipped: {test}{part}: needs {needs} ({hint})");
}

/// Reports tests that a build script compiled out because the shared folder was missing
/// (`tests` names them, `needs` is what they need). Their crate's build fails instead when
/// `GLIDER_REQUIRE_SHARED_DATA=1`, so this only ever prints.
pub fn compiled_out(tests: &str, needs: &str, var: &str) {
    let _ = writeln!(
        std::io::stderr(),
        "skipped: {tests}: compiled out, needs {needs} (set {var}, then rebuild)"
    );
}

/// The running test's name: the harness names each test's thread after it.
fn current_test() -> String {
    let thread = std::thread::current();
    match thread.name() {
        Some(name) if name != "main" => name.to_owned(),
        _ => "this test".to_owned(),
    }
}

fn found(root: PathBuf, var: &str, default: &str, name: &str) -> Option<PathBuf> {
    let p = root.join(name);
    if p.exists() {
        return Some(p);
    }
    let (shown, hint) = shown_root(var, default);
    skip(&format!("{shown}/{name}"), &hint);
    None
}

/// How to name a shared folder in a message, and the hint to give.
fn shown_root(var: &str, default: &str) -> (String, String) {
    match std::env::var_os(var) {
        Some(dir) if !dir.is_empty() => (dir.to_string_lossy().into_owned(), format!("{var} points there")),
        _ => (default.to_owned(), format!("set {var}")),
    }
}

/// `let p = or_skip!(glider_testdata::corpus("currents/x.nc"));`: the path, or return from
/// the test (after the lookup printed why).
#[macro_export]
macro_rules! or_skip {
    ($lookup:expr) => {
        match $lookup {
            Some(path) => path,
            None => return,
        }
    };
}
