//! # glider_formats
//!
//! Turns files into the core's types, with provenance: NetCDF classic lon/lat grids
//! (GEBCO/ETOPO-style bathymetry) and imported plans (plan.json, GeoJSON, CSV). Everything reads from in-memory byte buffers,
//! because the page has no filesystem; native callers read the file first.

pub mod netcdf_classic;
pub mod plan_import;

use glider_core::bathymetry::{Bathymetry, BathymetryError};
use glider_core::grid::GridError;
use glider_core::provenance::Provenance;
use sha2::{Digest, Sha256};

/// Errors reading files.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FormatError {
    /// The NetCDF library rejected the file (corrupt, truncated, or not NetCDF classic).
    #[error("{file}: not a readable NetCDF classic file ({reason})")]
    NetCdf {
        /// File name.
        file: String,
        /// Library message.
        reason: String,
    },
    /// No coordinate variable for an axis.
    #[error("no {0} coordinate variable found (by standard_name, units or name)")]
    MissingCoordinate(&'static str),
    /// The requested variable does not exist.
    #[error("variable `{variable}` not found; the file has: {}", available.join(", "))]
    UnknownVariable {
        /// Requested name.
        variable: String,
        /// Names in the file.
        available: Vec<String>,
    },
    /// The variable has the wrong dimensions.
    #[error("variable `{variable}` has dimensions {dims:?}; expected {expected}")]
    Shape {
        /// Variable name.
        variable: String,
        /// Its dimensions.
        dims: Vec<String>,
        /// What was expected.
        expected: String,
    },
    /// A coordinate axis is not regular.
    #[error("{axis} axis is not regular: {reason}")]
    Irregular {
        /// Axis.
        axis: &'static str,
        /// Why.
        reason: String,
    },
    /// The grid is invalid.
    #[error(transparent)]
    Grid(GridError),
    /// Bathymetry could not be built.
    #[error(transparent)]
    Bathymetry(#[from] BathymetryError),
    /// A plan file is malformed.
    #[error("plan {file}: {reason}")]
    Plan {
        /// File name.
        file: String,
        /// What is wrong, and where.
        reason: String,
    },
}

/// `sha256:<hex>` of a buffer, for provenance.
pub fn sha256(bytes: &[u8]) -> String {
    format!("sha256:{}", hex::encode(Sha256::digest(bytes)))
}

/// Reads an elevation grid (m, positive up, as GEBCO and ETOPO store it) from a NetCDF
/// classic buffer and returns it with provenance naming the file, variable and checksum.
pub fn read_elevation(
    name: &str,
    bytes: &[u8],
    variable: &str,
    notes: &str,
) -> Result<(glider_core::grid::Grid2, Provenance), FormatError> {
    let g = netcdf_classic::read_lonlat_grid(name, bytes, variable)?;
    let provenance = Provenance::Source {
        source: name.to_owned(),
        variable: variable.to_owned(),
        window: None,
        sha256: Some(sha256(bytes)),
        notes: notes.to_owned(),
    };
    Ok((g.grid, provenance))
}

/// Reads bathymetry (depth positive down) from an elevation variable.
pub fn read_bathymetry(name: &str, bytes: &[u8], variable: &str, notes: &str) -> Result<Bathymetry, FormatError> {
    let (grid, provenance) = read_elevation(name, bytes, variable, notes)?;
    Ok(Bathymetry::from_elevation(grid, provenance)?)
}
