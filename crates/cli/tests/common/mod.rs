//! What every CLI integration test needs: the built binary, and a scratch folder of its own.
//! Each test file is its own crate and uses a part of this, so the rest is unused there.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `glider-range` binary this test build made.
pub fn glider_range(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glider-range"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Runs it and returns its standard output, failing the test (with both outputs) unless
/// it succeeded.
pub fn succeeds(args: &[&str]) -> String {
    let out = glider_range(args);
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{args:?}: {}{}",
        text,
        String::from_utf8_lossy(&out.stderr)
    );
    text
}

/// A path for `name` under the test build's scratch folder, emptied: absent, for a
/// command that must create it.
pub fn fresh(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// [`fresh`], created.
pub fn scratch(name: &str) -> PathBuf {
    let dir = fresh(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
