// The build-script half of glider_testdata, `include!`d by the build scripts of the crates
// whose tests embed shared files at compile time (glider_core, glider_formats). It finds
// the shared folder as the tests do (roots.rs), and for each folder found emits its
// absolute path as `cargo:rustc-env` and a `cargo:rustc-cfg`; for each one missing it
// names the tests compiled out in a `cargo:warning`, or fails the build when
// GLIDER_REQUIRE_SHARED_DATA=1.

include!("src/roots.rs");

/// One shared folder some tests of this crate embed from.
struct SharedFolder {
    /// `data` or `reference`.
    which: &'static str,
    /// cfg set when it is found (declared for the unexpected_cfgs lint either way).
    cfg: &'static str,
    /// rustc-env variable holding its absolute path.
    env: &'static str,
    /// What is compiled out without it.
    tests: &'static str,
}

fn emit_shared_folders(folders: &[SharedFolder]) {
    let manifest = std::path::PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap());
    let repo = manifest.join("../..");
    println!("cargo:rerun-if-env-changed={REQUIRE_VAR}");
    println!("cargo:rerun-if-changed=build.rs");
    for f in folders {
        println!("cargo::rustc-check-cfg=cfg({})", f.cfg);
        let (root, var) = match f.which {
            "data" => (shared_data_root(&repo), SHARED_DATA_VAR),
            _ => (shared_reference_root(&repo), SHARED_REFERENCE_VAR),
        };
        // Only this folder's variable: changing the other does not rebuild this crate.
        println!("cargo:rerun-if-env-changed={var}");
        match root.canonicalize() {
            Ok(abs) if abs.is_dir() => {
                // A folder: cargo reruns this when anything in it changes or it goes away.
                println!("cargo:rerun-if-changed={}", abs.display());
                println!("cargo:rustc-env={}={}", f.env, abs.display());
                println!("cargo:rustc-cfg={}", f.cfg);
            }
            _ if shared_data_required() => panic!(
                "{} is missing and {REQUIRE_VAR}=1: {} need it (set {var})",
                root.display(),
                f.tests
            ),
            // Missing: no rerun-if-changed on it (cargo would rerun every build); a folder
            // added later needs the variable set or `cargo clean -p` (DEVELOPERS.md).
            _ => println!(
                "cargo:warning=shared {} folder {} not found: compiled out {} (set {var})",
                f.which,
                root.display(),
                f.tests
            ),
        }
    }
}
