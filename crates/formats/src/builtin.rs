//! The data compiled into the CLI and the page: the frozen episode packs (CSF, DSE) and
//! the ETOPO5 Gulf relief that the packs and every new mission window are cut from. They
//! live here once because both enter the pack digest: a second copy, or a second wording
//! of the relief's provenance notes, would break the page/CLI parity of fingerprints.
//!
//! The relief is ETOPO5 from Debian's `ferret-datasets` (public domain; see
//! `tests/data/PROVENANCE.md`), so it may be embedded; nothing from a public repository is.
//! It is carried as [`crate::compact`] relief (`episodes/relief/gom_etopo5.glrelief`, the
//! NetCDF import of `tests/data/gom_etopo5.nc` re-encoded bit for bit), so reading it needs
//! no NetCDF reader: the page's science worker rebuilds the packs from it with
//! `glider_core::pipeline::frozen::build` instead of shipping their JSON.
//! `GLIDER_BLESS=1 cargo test -p glider_formats --test builtin` rewrites it after the
//! NetCDF or its import changes.
//!
//! ```
//! let csf = glider_formats::builtin::episode_json("csf").unwrap();
//! assert!(csf.contains("\"id\":\"csf\""));
//! assert!(glider_formats::builtin::episode_json("atlantis").is_err());
//! ```

use glider_core::world::bathymetry::Bathymetry;

use crate::FormatError;

/// The frozen episodes, the default (CSF) first: (id, canonical `episode.json`).
/// `static`, not `const`: a const's bytes are copied into every crate that uses it, which
/// put a second 2.2 MB of episodes into the page's wasm.
pub static EPISODES: [(&str, &str); 2] = [
    ("csf", include_str!("../../../episodes/csf/episode.json")),
    ("dse", include_str!("../../../episodes/dse/episode.json")),
];

/// File name the embedded relief is recorded under.
pub const RELIEF_NAME: &str = "gom_etopo5.nc";

/// Provenance notes of the relief, recorded in every pack cut from it.
pub const RELIEF_NOTES: &str = "ETOPO5 5-arc-minute relief, Gulf of Mexico cut of Debian ferret-datasets 7.6.0-5 etopo5.cdf (NOAA/NGDC, public domain)";

/// The ETOPO5 Gulf grid as imported from `tests/data/gom_etopo5.nc`, in compact form.
pub static RELIEF_COMPACT: &[u8] = include_bytes!("../../../episodes/relief/gom_etopo5.glrelief");

/// No built-in episode has this id.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{id}` is not a built-in episode ({available})")]
pub struct UnknownEpisode {
    /// The id asked for.
    pub id: String,
    /// The built-in ids, comma-separated.
    pub available: String,
}

/// Ids of the built-in episodes, the default first.
pub fn ids() -> Vec<&'static str> {
    EPISODES.iter().map(|(id, _)| *id).collect()
}

/// The canonical `episode.json` of built-in episode `id`.
pub fn episode_json(id: &str) -> Result<&'static str, UnknownEpisode> {
    EPISODES
        .iter()
        .find(|(e, _)| *e == id)
        .map(|(_, text)| *text)
        .ok_or_else(|| UnknownEpisode {
            id: id.to_owned(),
            available: ids().join(", "),
        })
}

/// The source relief the frozen episodes are cut from, imported from a copy of the ETOPO5
/// Gulf grid (`name`, `bytes`) with the notes every pack records. [`source_relief`] is the
/// embedded copy; `glider-range episode build --source` passes another.
pub fn relief_from(name: &str, bytes: Vec<u8>) -> Result<Bathymetry, FormatError> {
    Ok(crate::read_bathymetry(name, bytes, &Default::default(), RELIEF_NOTES)?.bathymetry)
}

/// The embedded source relief.
pub fn source_relief() -> Result<Bathymetry, crate::compact::CompactError> {
    crate::compact::decode(RELIEF_COMPACT)
}
