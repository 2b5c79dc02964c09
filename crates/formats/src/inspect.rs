//! `glider-range inspect`: what a file is and holds. The format kind, dimensions, and for
//! each numeric variable or band its shape, type, count of valid values after CF masking
//! and scaling, minimum, maximum and mean; for rasters the geotransform, EPSG and nodata.
//! The page shows the same report when a file is dropped on it.
//!
//! Statistics stream the variable block by block, so inspecting a large file holds one
//! block, not the variable.

use std::fmt::Write as _;
use std::sync::Arc;

use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

use crate::netcdf::{Decode, NetCdf, is_truncation};
use crate::sniff::FileKind;
use crate::source::{BytesSource, Source, StorageAdapter};
use crate::{FormatError, Limits};

/// Statistics and shape of one variable or band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariableReport {
    /// Dimension lengths.
    pub shape: Vec<u64>,
    /// Dimension names, in the order of `shape` (empty where the file names none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub dims: Vec<String>,
    /// The `units` attribute, as the file writes it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub units: Option<String>,
    /// The `long_name` attribute, else `standard_name`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub long_name: Option<String>,
    /// Type name (`float`, `short`, `compound {..}`).
    pub dtype: String,
    /// Values left after masking; `None` where the type holds no numbers.
    pub valid: Option<u64>,
    /// Smallest valid value.
    #[serde(serialize_with = "statistic")]
    pub min: Option<f64>,
    /// Largest valid value.
    #[serde(serialize_with = "statistic")]
    pub max: Option<f64>,
    /// Mean of the valid values.
    #[serde(serialize_with = "statistic")]
    pub mean: Option<f64>,
    /// Why there are no statistics, or what the importers make of it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// A statistic in JSON: a number when finite, `"inf"`, `"-inf"` or `"nan"` otherwise
/// (JSON has no such numbers, and `null` already means "no statistic").
///
/// ```
/// use glider_formats::inspect::VariableReport;
/// let r = VariableReport { shape: vec![2], dims: vec![], units: None, long_name: None, dtype: "float".into(), valid: Some(2), min: Some(f64::NEG_INFINITY), max: Some(1.5), mean: None, note: None };
/// let json = serde_json::to_string(&r).unwrap();
/// assert!(json.contains(r#""min":"-inf","max":1.5,"mean":null"#), "{json}");
/// ```
fn statistic<S: Serializer>(value: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match value {
        None => s.serialize_none(),
        Some(v) if v.is_finite() => s.serialize_f64(*v),
        Some(v) if v.is_nan() => s.serialize_str("nan"),
        Some(v) => s.serialize_str(if *v > 0.0 { "inf" } else { "-inf" }),
    }
}

/// Running statistics over streamed blocks.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Stats {
    count: u64,
    sum: f64,
    min: f64,
    max: f64,
}

impl Stats {
    pub(crate) fn add(&mut self, block: &[f64]) {
        for &v in block.iter().filter(|v| !v.is_nan()) {
            if self.count == 0 {
                (self.min, self.max) = (v, v);
            } else {
                self.min = self.min.min(v);
                self.max = self.max.max(v);
            }
            self.count += 1;
            self.sum += v;
        }
    }

    pub(crate) fn report(self, shape: Vec<u64>, dtype: String) -> VariableReport {
        let some = self.count > 0;
        VariableReport {
            shape,
            dims: Vec::new(),
            units: None,
            long_name: None,
            dtype,
            valid: Some(self.count),
            min: some.then_some(self.min),
            max: some.then_some(self.max),
            mean: some.then(|| self.sum / self.count as f64),
            note: None,
        }
    }
}

/// Serializes `(name, value)` pairs as a JSON object in their order.
fn as_map<S: Serializer, V: Serialize>(pairs: &[(String, V)], s: S) -> Result<S::Ok, S::Error> {
    let mut m = s.serialize_map(Some(pairs.len()))?;
    for (k, v) in pairs {
        m.serialize_entry(k, v)?;
    }
    m.end()
}

/// What `inspect` reports about one file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// File name.
    pub file: String,
    /// Size in bytes.
    pub bytes: u64,
    /// `sha256:<hex>` of the file.
    pub sha256: String,
    /// `classic`, `64-bit offset`, `cdf5`, `netCDF-4`, `netCDF-4 classic model`, `GeoTIFF`, `COG`.
    pub format: String,
    /// Dimension names and lengths, in file order.
    #[serde(serialize_with = "as_map")]
    pub dimensions: Vec<(String, u64)>,
    /// Variables (or `band_1`, ...), in file order.
    #[serde(serialize_with = "as_map")]
    pub variables: Vec<(String, VariableReport)>,
    /// Georeferencing of a raster.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub raster: Option<RasterInfo>,
    /// Things a reader should know (metadata fallbacks, refused constructs).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

/// What a raster's georeferencing says.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RasterInfo {
    /// GDAL's geotransform: origin x, pixel width, row rotation, origin y, column
    /// rotation, pixel height (negative for north-up).
    pub geotransform: Option<[f64; 6]>,
    /// EPSG code of the CRS, where the file gives one.
    pub epsg: Option<u32>,
    /// The CRS as this reader classifies it (geographic, UTM, Web Mercator, unsupported).
    pub crs: crate::geotiff::Crs,
    /// `GDAL_NODATA`.
    pub nodata: Option<f64>,
    /// Overview sizes, largest first.
    pub overviews: Vec<[usize; 2]>,
    /// GDAL's `gdalinfo -checksum` of each band.
    pub checksums: Vec<u32>,
}

impl Report {
    /// The report as aligned text for a terminal.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}  {}  {} bytes  {}",
            self.file, self.format, self.bytes, self.sha256
        );
        let dims: Vec<String> = self.dimensions.iter().map(|(n, l)| format!("{n}={l}")).collect();
        let _ = writeln!(
            s,
            "dimensions: {}",
            if dims.is_empty() {
                "none".into()
            } else {
                dims.join(", ")
            }
        );
        let width = self.variables.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
        let num = |x: Option<f64>| x.map_or_else(|| "-".to_owned(), |v| format!("{v:.6}"));
        for (name, v) in &self.variables {
            let shape: Vec<String> = v.shape.iter().map(u64::to_string).collect();
            let _ = write!(s, "  {name:<width$}  [{}] {}", shape.join("x"), v.dtype);
            if v.dims.len() == v.shape.len() && !v.dims.is_empty() {
                let _ = write!(s, " ({})", v.dims.join(", "));
            }
            if let Some(u) = &v.units {
                let _ = write!(s, "  {u}");
            }
            if let Some(valid) = v.valid {
                let _ = write!(
                    s,
                    "  valid {valid}  min {}  max {}  mean {}",
                    num(v.min),
                    num(v.max),
                    num(v.mean)
                );
            }
            if let Some(n) = &v.note {
                let _ = write!(s, "  ({n})");
            }
            if let Some(l) = &v.long_name {
                let _ = write!(s, "  \"{l}\"");
            }
            s.push('\n');
        }
        if let Some(r) = &self.raster {
            let gt = r.geotransform.map_or_else(|| "none".to_owned(), |g| format!("{g:?}"));
            let _ = writeln!(s, "geotransform: {gt}");
            let _ = writeln!(s, "crs: {}", serde_json::to_string(&r.crs).unwrap_or_default());
            if let Some(n) = r.nodata {
                let _ = writeln!(s, "nodata: {n}");
            }
            if !r.overviews.is_empty() {
                let o: Vec<String> = r.overviews.iter().map(|[w, h]| format!("{w}x{h}")).collect();
                let _ = writeln!(s, "overviews: {}", o.join(", "));
            }
            let c: Vec<String> = r.checksums.iter().map(u32::to_string).collect();
            let _ = writeln!(s, "checksums: {}", c.join(", "));
        }
        for n in &self.notes {
            let _ = writeln!(s, "note: {n}");
        }
        s
    }
}

fn outline_report(
    name: &str,
    datasets: Vec<crate::netcdf::Hdf5Dataset>,
    reason: String,
) -> (Vec<(String, VariableReport)>, Vec<String>) {
    let notes = vec![format!(
        "NetCDF metadata could not be rebuilt ({reason}); the HDF5 datasets of {name} are listed instead"
    )];
    let variables = datasets
        .into_iter()
        .map(|d| {
            let refused = ["compound", "vlen", "opaque", "enum", "array"]
                .iter()
                .any(|k| d.dtype.starts_with(k));
            let note = if refused {
                format!("{} type: the importers cannot use it", d.dtype)
            } else {
                "statistics need the NetCDF metadata".into()
            };
            let r = VariableReport {
                shape: d.shape,
                dims: Vec::new(),
                units: None,
                long_name: None,
                dtype: d.dtype,
                valid: None,
                min: None,
                max: None,
                mean: None,
                note: Some(note),
            };
            (d.path, r)
        })
        .collect();
    (variables, notes)
}

/// Objects whose headers the HDF5 reader cannot parse (hdf5-reader 0.12.1 lacks shared
/// datatypes in attributes, as a compound `_FillValue` has) are named with the
/// construct, so the user knows what to convert.
fn unlistable(reason: &str) -> (Vec<(String, VariableReport)>, Vec<String>) {
    (Vec::new(), vec![format!("HDF5 content cannot be listed: {reason}")])
}

/// Streams one numeric variable through CF decoding and returns its statistics: what
/// `inspect` reports per variable, and what the decode benchmark times.
///
/// ```
/// use glider_formats::{Limits, inspect::variable_stats, netcdf::NetCdf};
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/gom_etopo5.nc");
/// let nc = NetCdf::open_path(std::path::Path::new(path), Limits::default()).unwrap();
/// let r = variable_stats(&nc, "elevation").unwrap();
/// assert_eq!(r.shape, vec![157, 216]);
/// assert!(r.min.unwrap() < -3000.0 && r.max.unwrap() > 0.0);
/// ```
pub fn variable_stats(nc: &NetCdf, variable: &str) -> Result<VariableReport, crate::NetCdfError> {
    let v = nc.variable_info(variable)?;
    let mut st = Stats::default();
    nc.stream(variable, None, Decode::Cf, &mut |b| st.add(b))?;
    let mut r = st.report(v.shape(), v.dtype.clone());
    if r.valid == Some(0) {
        r.note = Some("all values are fill or missing".into());
    }
    Ok(r)
}

fn netcdf_report(nc: &NetCdf, bytes: u64) -> Result<Report, FormatError> {
    let mut notes = Vec::new();
    let mut variables = Vec::new();
    let dimensions = nc.dimensions().unwrap_or_default();
    match nc.variables() {
        Ok(vars) => {
            for v in vars {
                let r = if v.numeric {
                    match variable_stats(nc, &v.path) {
                        Ok(r) => r,
                        Err(e) if is_truncation(&e.to_string()) => return Err(truncated(nc.name(), bytes, &e)),
                        Err(e) => VariableReport {
                            note: Some(e.to_string()),
                            ..Stats::default().report(v.shape(), v.dtype.clone())
                        },
                    }
                } else {
                    VariableReport {
                        shape: v.shape(),
                        dims: Vec::new(),
                        units: None,
                        long_name: None,
                        dtype: v.dtype.clone(),
                        valid: None,
                        min: None,
                        max: None,
                        mean: None,
                        note: Some(format!("{}: not numeric; not imported", v.dtype)),
                    }
                };
                let named = |attr| nc.attr_text(&v.path, attr).filter(|t| !t.is_empty());
                let r = VariableReport {
                    dims: v.dims.iter().map(|(name, _)| name.clone()).collect(),
                    units: named("units"),
                    long_name: named("long_name").or_else(|| named("standard_name")),
                    ..r
                };
                variables.push((v.path, r));
            }
        }
        Err(e) => {
            (variables, notes) = match nc.hdf5_outline() {
                Ok(outline) => outline_report(nc.name(), outline, e.to_string()),
                Err(why) if is_truncation(&why) || is_truncation(&e.to_string()) => {
                    return Err(truncated(nc.name(), bytes, &e));
                }
                Err(_) => unlistable(&e.to_string()),
            };
        }
    }
    Ok(Report {
        file: nc.name().to_owned(),
        bytes,
        sha256: nc.sha256()?,
        format: nc.kind().label().to_owned(),
        dimensions,
        variables,
        raster: None,
        notes,
    })
}

fn geotiff_report(name: &str, source: Source, limits: Limits) -> Result<Report, FormatError> {
    let gt = crate::geotiff::GeoTiff::open(name, Arc::clone(&source), limits)?;
    let base = gt.levels()[0];
    let mut variables = Vec::new();
    let mut checksums = Vec::new();
    for band in 0..gt.band_count() {
        let mut st = Stats::default();
        let mut sum = crate::geotiff::Checksum::new(gt.is_float());
        gt.stream_band(0, band, true, &mut |b| sum.add(b))?;
        checksums.push(sum.value());
        gt.stream_band(0, band, false, &mut |b| st.add(b))?;
        variables.push((
            format!("band_{}", band + 1),
            st.report(vec![base.height as u64, base.width as u64], gt.dtype()),
        ));
    }
    Ok(Report {
        file: name.to_owned(),
        bytes: source.len(),
        sha256: crate::storage_sha256(source.as_ref()).map_err(|reason| crate::geotiff::GeoTiffError::Read {
            file: name.to_owned(),
            reason,
        })?,
        format: gt.kind().to_owned(),
        dimensions: vec![
            ("x".into(), base.width as u64),
            ("y".into(), base.height as u64),
            ("band".into(), gt.band_count() as u64),
        ],
        variables,
        raster: Some(RasterInfo {
            geotransform: gt.geotransform(),
            epsg: gt.crs().epsg(),
            crs: gt.crs().clone(),
            nodata: gt.nodata(),
            overviews: gt.levels()[1..].iter().map(|l| [l.width, l.height]).collect(),
            checksums,
        }),
        notes: Vec::new(),
    })
}

/// The error for a file that ran out of bytes, with the reader's own words.
fn truncated(file: &str, bytes: u64, why: &dyn std::fmt::Display) -> FormatError {
    crate::NetCdfError::Open {
        file: file.to_owned(),
        reason: format!("the file is truncated ({bytes} bytes): {why}"),
    }
    .into()
}

/// Inspects a file through any source.
pub fn inspect_source(name: &str, storage: Source, limits: Limits) -> Result<Report, FormatError> {
    let len = storage.len();
    let head = storage
        .read_at(0, len.min(crate::sniff::HEAD_BYTES as u64) as usize)
        .map_err(|reason| crate::NetCdfError::Open {
            file: name.to_owned(),
            reason,
        })?;
    match crate::sniff::sniff(&head) {
        FileKind::Hdf5 => match NetCdf::open(name, Arc::clone(&storage), limits) {
            Ok(nc) => netcdf_report(&nc, len),
            // netCDF-C opens HDF5 files whose metadata this reader cannot rebuild; they are
            // still described, dataset by dataset.
            Err(e) => {
                let (variables, notes) =
                    match crate::netcdf::hdf5_outline(Arc::new(StorageAdapter(Arc::clone(&storage)))) {
                        Ok(outline) => outline_report(name, outline, e.to_string()),
                        // A file cut short is an error, not a description: nothing in it
                        // can be trusted to be complete.
                        Err(why) if is_truncation(&why) || is_truncation(&e.to_string()) => {
                            return Err(truncated(name, len, &why));
                        }
                        Err(_) => unlistable(&e.to_string()),
                    };
                Ok(Report {
                    file: name.to_owned(),
                    bytes: len,
                    sha256: crate::storage_sha256(storage.as_ref()).map_err(|reason| crate::NetCdfError::Open {
                        file: name.to_owned(),
                        reason,
                    })?,
                    format: "netCDF-4".into(),
                    dimensions: Vec::new(),
                    variables,
                    raster: None,
                    notes,
                })
            }
        },
        FileKind::GeoTiff => geotiff_report(name, storage, limits),
        FileKind::NetCdfClassic => netcdf_report(&NetCdf::open(name, storage, limits)?, len),
        // netCDF-C also finds HDF5 signatures past a user block; the reader does the same.
        FileKind::Slocum | FileKind::Zip | FileKind::Unknown => {
            match NetCdf::open(name, Arc::clone(&storage), limits) {
                Ok(nc) => netcdf_report(&nc, len),
                Err(_) => Err(FormatError::UnknownFormat {
                    file: name.to_owned(),
                    magic: hex::encode(&head),
                }),
            }
        }
    }
}

/// Inspects a file held in memory.
pub fn inspect_bytes(name: &str, bytes: Vec<u8>, limits: Limits) -> Result<Report, FormatError> {
    inspect_source(name, Arc::new(BytesSource::new(bytes)), limits)
}

/// Inspects a file on disk without reading it whole.
#[cfg(not(target_arch = "wasm32"))]
pub fn inspect_path(path: &std::path::Path, limits: Limits) -> Result<Report, FormatError> {
    let (name, source) = crate::source::open_path(path).map_err(|reason| crate::NetCdfError::Open {
        file: path.display().to_string(),
        reason,
    })?;
    inspect_source(&name, source, limits)
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use netcdf_writer::{NcAttrValue, NcFileBuilder, NcWriteOptions};

    /// A file written by another library (`netcdf-writer`) with names and attributes known
    /// beforehand is described with them.
    #[test]
    fn variables_are_described_with_their_dimensions_units_and_names() {
        let mut b = NcFileBuilder::new();
        let (t, y) = (b.add_dimension("time", 2).unwrap(), b.add_dimension("lat", 3).unwrap());
        let u = b.add_variable::<f32>("u", &[t, y]).unwrap();
        for (k, v) in [("units", "m s-1"), ("standard_name", "eastward_sea_water_velocity")] {
            b.add_variable_attribute(u, k, NcAttrValue::Chars(v.into())).unwrap();
        }
        b.write_variable(u, &[0.5f32, -0.5, 1.0, 2.0, 0.0, 1.5]).unwrap();
        let d = b.add_variable::<f64>("depth", &[y]).unwrap();
        for (k, v) in [
            ("units", "m"),
            ("long_name", "seabed depth"),
            ("standard_name", "depth"),
        ] {
            b.add_variable_attribute(d, k, NcAttrValue::Chars(v.into())).unwrap();
        }
        b.write_variable(d, &[10.0, 20.0, 30.0]).unwrap();
        let bytes = b.to_vec(NcWriteOptions::classic()).unwrap().1;
        let report = super::inspect_bytes("synth.nc", bytes, crate::Limits::default()).unwrap();
        let u = &report.variables.iter().find(|(n, _)| n == "u").unwrap().1;
        assert_eq!(
            (u.dims.clone(), u.shape.clone()),
            (vec!["time".into(), "lat".into()], vec![2, 3])
        );
        assert_eq!(u.units.as_deref(), Some("m s-1"));
        assert_eq!(u.long_name.as_deref(), Some("eastward_sea_water_velocity"));
        let depth = &report.variables.iter().find(|(n, _)| n == "depth").unwrap().1;
        assert_eq!(
            (depth.units.as_deref(), depth.long_name.as_deref()),
            (Some("m"), Some("seabed depth"))
        );
        let text = report.to_text();
        assert!(text.contains("[2x3] float (time, lat)  m s-1  valid 6"), "{text}");
        assert!(text.contains("\"seabed depth\""), "{text}");
        let json = serde_json::to_value(&report).unwrap();
        assert_eq!(json["variables"]["u"]["units"], "m s-1");
        assert_eq!(json["variables"]["depth"]["dims"], serde_json::json!(["lat"]));
    }
}
