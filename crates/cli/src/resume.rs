//! Resuming a killed `bench --out DIR`: each mission flown by an outside planner is kept
//! as it finishes, as a verified artifact bundle in `DIR/.bench-partial/`, and a rerun of
//! the same command takes it from there instead of asking the planner again. Built-in
//! planners' missions are not kept: they are pure and deterministic (the same case gives
//! the same fingerprint), take milliseconds, and re-flying them costs less than writing
//! them (a bundle takes about three missions' time), so a rerun flies them again to the
//! same bytes. Either way `summary.csv` and every other output of the resumed batch equal
//! an uninterrupted run's (tested by killing the process, crates/cli/tests/cli.rs).
//!
//! The folder is keyed by the command's arguments and the outside planners' commands and
//! code digests: a rerun with anything changed starts afresh. A kept bundle that does not
//! verify (a file cut short by the kill) is flown again. A batch that finishes removes
//! the folder; a mission whose planner failed is not kept and is asked again.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use glider_core::foundation::canonical::sha256_hex;
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::episode::Episode;

/// The folder of finished missions, under the batch's output directory.
pub const PARTIAL_DIR: &str = ".bench-partial";
const KEY_FILE: &str = "batch-key.txt";

/// The finished missions of one batch.
pub struct Checkpoints {
    dir: PathBuf,
}

impl Checkpoints {
    /// Opens `out/.bench-partial` for the batch `key` (the command's arguments): kept
    /// missions of the same batch stay, those of another are removed.
    pub fn open(out: &Path, key: &str) -> Result<Self> {
        let dir = out.join(PARTIAL_DIR);
        let key = sha256_hex(key.as_bytes());
        let same = std::fs::read_to_string(dir.join(KEY_FILE)).is_ok_and(|k| k.trim() == key);
        if !same && dir.exists() {
            std::fs::remove_dir_all(&dir).with_context(|| format!("clearing {}", dir.display()))?;
        }
        crate::exit::create_out_dir(&dir)?;
        std::fs::write(dir.join(KEY_FILE), format!("{key}\n"))
            .with_context(|| format!("writing {}", dir.join(KEY_FILE).display()))?;
        Ok(Self { dir })
    }

    fn path(&self, label: &str) -> PathBuf {
        let name: String = label
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '_' })
            .collect();
        self.dir.join(format!("{name}.zip"))
    }

    /// The kept result of the mission `label`, if one was kept and verifies.
    pub fn load(&self, label: &str) -> Option<MissionResult> {
        let path = self.path(label);
        let bytes = std::fs::read(&path).ok()?;
        glider_formats::bundle::read_bundle(&path.to_string_lossy(), &bytes)
            .ok()
            .map(|b| b.result)
    }

    /// Keeps the result of mission `label` (written whole, then renamed into place, so a
    /// kill leaves no half-written bundle under the final name).
    pub fn store(&self, label: &str, episode: &Episode, result: &MissionResult) -> Result<()> {
        let path = self.path(label);
        let bytes = glider_formats::bundle::write_bundle(episode, result)?;
        let part = path.with_extension("zip.part");
        std::fs::write(&part, bytes).with_context(|| format!("writing {}", part.display()))?;
        std::fs::rename(&part, &path).with_context(|| format!("writing {}", path.display()))?;
        Ok(())
    }

    /// The batch is complete: the kept missions are no longer needed.
    pub fn finish(self) -> Result<()> {
        std::fs::remove_dir_all(&self.dir).with_context(|| format!("removing {}", self.dir.display()))
    }
}
