//! Importers: files to the core's bathymetry, currents and environment types, each with
//! what was detected (convention, variables, axes, and why) and a provenance record
//! (file, SHA-256, variables, attributes, window, conversions) that travels into the
//! episode and every artifact.
//!
//! Detection is automatic; [`Overrides`] names what a file does not say or says wrongly,
//! and every choice, detected or overridden, is reported in [`Detected`].

pub mod bathymetry;
mod checks;
pub mod currents;
pub mod curvilinear;
pub mod glider_dac;
mod gridded;
pub mod nemo;
pub mod raster;
mod regrid;
pub mod request;
pub mod roms;
pub mod scalar;
pub mod window;

use std::collections::BTreeMap;

use glider_core::foundation::geo::BoundingBox;
use glider_core::foundation::provenance::Provenance;
use serde::{Deserialize, Serialize};

use crate::cf::ConventionError;
use crate::netcdf::NetCdf;
use crate::sniff::{FileKind, HEAD_BYTES, sniff};
use crate::source::Source;
use crate::{FormatError, Limits};

/// The convention a file was read under.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Convention {
    /// CF standard names and attributes.
    Cf,
    /// HYCOM / RTOFS (`water_u`, `water_v`, `depth`, `MT` or `time`).
    Hycom,
    /// Copernicus Marine (`uo`, `vo`).
    Copernicus,
    /// GlobCurrent (`eastward_eulerian_current_velocity`).
    GlobCurrent,
    /// ROMS / CROCO on staggered grids with s-coordinates.
    Roms,
    /// NEMO on a curvilinear grid (`nav_lon`, `nav_lat`).
    Nemo,
    /// A relief grid (ETOPO, GEBCO, GMT).
    Relief,
    /// IOOS Glider DAC profile or trajectory file.
    GliderDac,
    /// Axes found by units alone.
    UnitsOnly,
}

/// Choices the caller makes instead of detection. `None` means detect.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Overrides {
    /// The relief or scalar variable.
    pub variable: Option<String>,
    /// Eastward current variable.
    pub u: Option<String>,
    /// Northward current variable.
    pub v: Option<String>,
    /// Whether the relief variable or the vertical axis points up (`true`) or down.
    pub positive_up: Option<bool>,
    /// Time units to use where the file's are missing or wrong (`hours since ...`).
    pub time_units: Option<String>,
    /// Calendar to use instead of the file's.
    pub calendar: Option<String>,
    /// The convention, instead of detecting it.
    pub convention: Option<Convention>,
}

/// One decision the importer made.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Choice {
    /// What was decided (`u`, `lon`, `sign`, ...).
    pub role: String,
    /// The variable or value chosen.
    pub chosen: String,
    /// Why (`standard_name eastward_sea_water_velocity`, `override`, ...).
    pub reason: String,
}

/// What an importer detected and assumed, for the page and the CLI to show.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Detected {
    /// The convention.
    pub convention: Convention,
    /// Decisions, in the order they were made.
    pub choices: Vec<Choice>,
    /// Assumptions worth a second look (no units, a guessed sign).
    pub warnings: Vec<String>,
}

impl Detected {
    pub(crate) fn new(convention: Convention) -> Self {
        Self {
            convention,
            choices: Vec::new(),
            warnings: Vec::new(),
        }
    }

    pub(crate) fn choose(&mut self, role: &str, chosen: impl Into<String>, reason: impl Into<String>) {
        self.choices.push(Choice {
            role: role.to_owned(),
            chosen: chosen.into(),
            reason: reason.into(),
        });
    }
}

/// Currents from any gridded model file, the importer chosen by what the file holds (or
/// by `ov.convention`): ROMS/CROCO staggered grids (`lon_rho`), NEMO curvilinear grids
/// (`nav_lon`; `v_file` is the V-point file where u and v are in separate files, else `nc`
/// holds both), and otherwise the regular-grid importer (CF, HYCOM/RTOFS, Copernicus,
/// GlobCurrent). `glider-range episode import` and the page's Currents tab both call this.
pub fn import_currents_any(
    nc: &NetCdf,
    v_file: Option<&NetCdf>,
    req: &request::ImportRequest,
    ov: &Overrides,
) -> Result<currents::ImportedCurrent, ConventionError> {
    let roms = nc.has_variable("lon_rho");
    let nemo = nc.has_variable("nav_lon");
    match ov.convention {
        Some(Convention::Roms) => roms::import_roms(nc, req, ov),
        Some(Convention::Nemo) => nemo::import_nemo(nc, v_file.unwrap_or(nc), req, ov),
        None if roms => roms::import_roms(nc, req, ov),
        None if nemo => nemo::import_nemo(nc, v_file.unwrap_or(nc), req, ov),
        _ => currents::import_currents(nc, req, ov),
    }
}

/// Relief (elevation or seabed depth) from a NetCDF (any kind) or GeoTIFF/COG source,
/// told apart by its first bytes, cut to `bbox` (the whole grid if `None`) at the file's
/// own resolution. `glider-range episode import --bathymetry` and the page's Bathymetry
/// tab both call this.
pub fn import_relief_any(
    name: &str,
    source: Source,
    bbox: Option<BoundingBox>,
    ov: &Overrides,
    notes: &str,
    limits: Limits,
) -> Result<bathymetry::ImportedBathymetry, FormatError> {
    let head = source
        .read_at(0, (source.len() as usize).min(HEAD_BYTES))
        .map_err(FormatError::Io)?;
    if sniff(&head) == FileKind::GeoTiff {
        let gt = crate::geotiff::GeoTiff::open(name, source, limits)?;
        let target = raster::Target::Native {
            bbox,
            resolution_deg: None,
        };
        return Ok(raster::import_geotiff_bathymetry(&gt, target, ov, notes)?);
    }
    let nc = NetCdf::open(name, source, limits)?;
    Ok(bathymetry::import_bathymetry(&nc, bbox.as_ref(), ov, notes)?)
}

/// Builds the provenance of an import.
#[derive(Debug, Clone, Default)]
pub(crate) struct SourceRecord {
    pub source: String,
    pub sha256: Option<String>,
    pub variables: Vec<String>,
    pub window: Option<BoundingBox>,
    pub notes: String,
    pub attributes: BTreeMap<String, String>,
    pub conversions: Vec<String>,
}

impl SourceRecord {
    pub(crate) fn attribute(&mut self, variable: &str, attr: &str, value: Option<String>) {
        if let Some(v) = value {
            self.attributes.insert(format!("{variable}:{attr}"), v);
        }
    }

    /// Records the CF attributes of `variable` that decoding reads (units, `positive`,
    /// standard name, fills, packing), text or numbers, where present.
    pub(crate) fn cf_attributes(&mut self, nc: &NetCdf, variable: &str) {
        for attr in [
            "units",
            "positive",
            "standard_name",
            "_FillValue",
            "missing_value",
            "scale_factor",
            "add_offset",
        ] {
            let text = nc
                .attr_text(variable, attr)
                .or_else(|| nc.attr_numbers(variable, attr).map(|n| format!("{n:?}")));
            self.attribute(variable, attr, text);
        }
    }

    pub(crate) fn conversion(&mut self, text: impl Into<String>) {
        self.conversions.push(text.into());
    }

    pub(crate) fn provenance(self) -> Provenance {
        Provenance::Source {
            source: self.source,
            variable: self.variables.join(","),
            window: self.window,
            sha256: self.sha256,
            notes: self.notes,
            attributes: self.attributes,
            conversions: self.conversions,
        }
    }
}
