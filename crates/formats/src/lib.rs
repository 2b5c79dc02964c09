//! # glider_formats
//!
//! Turns researchers' files into the core's types, with provenance:
//!
//! * [`source`]: the random-access byte sources every reader opens through;
//! * [`netcdf`]: NetCDF classic (CDF-1/2/5) and NetCDF-4/HDF5, read by window;
//! * [`cf`]: CF conventions (axes, units, `positive`, time units and calendars);
//! * [`geotiff`]: GeoTIFF and Cloud-Optimized GeoTIFF, overviews, CRS to lon/lat;
//! * [`import`]: bathymetry, currents and scalar environment fields under CF,
//!   HYCOM/RTOFS, Copernicus, GlobCurrent, ROMS/CROCO, NEMO and relief (ETOPO/GEBCO/GMT)
//!   conventions, and IOOS glider DAC files, detected and overridable, with provenance;
//! * [`inspect`]: the report `glider-range inspect` prints and the page shows;
//! * [`plan_import`]: plans from plan.json, GeoJSON and CSV;
//! * [`builtin`]: the frozen episode packs and the ETOPO5 relief compiled into the CLI and the page;
//! * [`compact`]: the compact relief encoding the built-in relief is carried in;
//! * [`bundle`]: the artifact bundle (zip), byte-identical natively and in wasm;
//! * [`flight_csv`]: flight-model records and results as CSV;
//! * [`sniff`]: what a file is, from its first bytes;
//! * [`slocum`]: Slocum glider binary data (`.sbd/.tbd/.dbd/.ebd`, compressed `.scd/.tcd`) with `.cac` caches.
//!
//! Everything reads through a random-access storage: bytes in memory (the page), a file
//! natively, or range requests. Every read is held to [`Limits`] before it allocates.
//! The user guide is `docs/data-import.md`.

pub mod builtin;
pub mod bundle;
pub mod cf;
pub mod compact;
pub mod comparison;
pub mod deployment;
pub mod flight_csv;
pub mod geotiff;
pub mod import;
pub mod inspect;
pub mod netcdf;
pub mod pilot;
pub mod plan_import;
pub mod slocum;
pub mod sniff;
pub mod source;
#[cfg(feature = "netcdf-write")]
pub mod trajectory_netcdf;

pub use cf::ConventionError;
pub use netcdf::NetCdfError;

/// Bounds on what a read may allocate, checked before allocating.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Most values one read may produce.
    pub max_cells: u64,
}

impl Default for Limits {
    /// 64 Mi values: 256 MiB as f32, which a browser tab can hold twice over.
    fn default() -> Self {
        Self { max_cells: 64 << 20 }
    }
}

/// Errors reading files.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FormatError {
    /// A NetCDF file could not be opened or read.
    #[error(transparent)]
    NetCdf(#[from] NetCdfError),
    /// A GeoTIFF could not be opened or read.
    #[error(transparent)]
    GeoTiff(#[from] geotiff::GeoTiffError),
    /// A file's conventions could not be applied.
    #[error(transparent)]
    Convention(#[from] ConventionError),
    /// A Slocum glider binary could not be read.
    #[error(transparent)]
    Slocum(#[from] slocum::SlocumError),
    /// A file could not be read from disk.
    #[error("{0}")]
    Io(String),
    /// The bytes are no format this crate reads.
    #[error(
        "{file}: unknown format ({}); expected NetCDF (classic, or NetCDF-4/HDF5), GeoTIFF or a Slocum binary (.sbd, .tbd, .dbd, .ebd)",
        if magic.is_empty() { "the file is empty".to_owned() } else { format!("first bytes {magic}") }
    )]
    UnknownFormat {
        /// File name.
        file: String,
        /// The first bytes, in hex (empty for an empty file).
        magic: String,
    },
    /// A plan file is malformed.
    #[error("plan {file}: {reason}")]
    Plan {
        /// File name.
        file: String,
        /// What is wrong, and where.
        reason: String,
    },
}

/// `sha256:<hex>` of everything a source holds, read in 4 MiB pieces.
pub(crate) fn storage_sha256(storage: &dyn source::RangeSource) -> Result<String, String> {
    const PIECE: u64 = 4 << 20;
    let mut h = glider_core::foundation::canonical::Sha256Stream::new();
    let mut at = 0u64;
    while at < storage.len() {
        let n = PIECE.min(storage.len() - at) as usize;
        h.update(&storage.read_at(at, n)?);
        at += n as u64;
    }
    Ok(h.finish())
}

/// Opens a NetCDF file held in memory and imports its whole bathymetry grid.
pub fn read_bathymetry(
    name: &str,
    bytes: Vec<u8>,
    overrides: &import::Overrides,
    notes: &str,
) -> Result<import::bathymetry::ImportedBathymetry, FormatError> {
    let nc = netcdf::NetCdf::from_bytes(name, bytes, Limits::default())?;
    Ok(import::bathymetry::import_bathymetry(&nc, None, overrides, notes)?)
}
