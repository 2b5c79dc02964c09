//! Shared fixtures for the cross-crate tests: the real ETOPO5 Gulf grid, the committed
//! episode packs, and small synthetic worlds for known-answer cases.

use glider_core::episode::Episode;
use glider_core::grid::Grid2;
use glider_core::provenance::Provenance;

/// The ETOPO5 Gulf of Mexico cut (see `tests/data/PROVENANCE.md`).
pub const GOM_ETOPO5: &[u8] = include_bytes!("../data/gom_etopo5.nc");

/// Provenance note recorded for the ETOPO5 grid.
pub const GOM_ETOPO5_NOTES: &str = "ETOPO5 5-arc-minute relief, Gulf of Mexico cut of Debian ferret-datasets 7.6.0-5 etopo5.cdf (NOAA/NGDC, public domain)";

/// The Gulf elevation grid and its provenance.
pub fn gom_elevation() -> (Grid2, Provenance) {
    glider_formats::read_elevation("gom_etopo5.nc", GOM_ETOPO5, "elevation", GOM_ETOPO5_NOTES)
        .expect("the committed ETOPO5 file reads")
}

/// The committed CSF pack text.
pub const CSF_PACK: &str = include_str!("../../episodes/csf/episode.json");

/// The committed CSF episode.
pub fn csf() -> Episode {
    Episode::from_json(CSF_PACK).expect("the committed CSF pack loads")
}
