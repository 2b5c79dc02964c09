//! Files the page is given, read where they are: a dropped `File` through a Web Worker's
//! `FileReaderSync` on `blob.slice`, a Cloud-Optimized GeoTIFF on a static host through
//! synchronous HTTP range requests, or plain bytes. JS passes a reader function
//! `(offset, length) => Uint8Array`; only the header and the windows asked for are read.
//!
//! The reader functions live in a thread-local table keyed by a small id, so the source
//! handed to `glider_formats` is plain data (`Send + Sync`, as the HDF5 storage trait
//! requires) without any `unsafe`; the entry is removed when the last reader of the file
//! is dropped. A page is single-threaded per worker, so the table is never shared.

use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;
use std::sync::Arc;

use glider_core::foundation::geo::BoundingBox;
use glider_formats::Limits;
use glider_formats::geotiff::GeoTiff;
use glider_formats::import::Overrides;
use glider_formats::import::raster::{Target, import_geotiff_bathymetry};
use glider_formats::inspect::{inspect_bytes, inspect_source, variable_stats};
use glider_formats::netcdf::NetCdf;
use glider_formats::source::{CountingSource, RangeSource, Source};
use wasm_bindgen::prelude::*;

use crate::js;

thread_local! {
    static READERS: RefCell<BTreeMap<u32, js_sys::Function>> = const { RefCell::new(BTreeMap::new()) };
    static NEXT_ID: Cell<u32> = const { Cell::new(0) };
}

/// A byte source backed by a JS reader function.
pub(crate) struct JsRangeSource {
    id: u32,
    len: u64,
    remote: bool,
}

impl JsRangeSource {
    pub(crate) fn source(len: f64, read: js_sys::Function, remote: bool) -> Result<Source, JsError> {
        if !(len.is_finite() && len >= 0.0 && len <= 2f64.powi(53)) {
            return Err(js(format!("file length {len} is not a byte count")));
        }
        let id = NEXT_ID.with(|n| {
            let id = n.get();
            n.set(id.wrapping_add(1));
            id
        });
        READERS.with(|r| r.borrow_mut().insert(id, read));
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        Ok(Arc::new(Self {
            id,
            len: len as u64,
            remote,
        }))
    }
}

impl Drop for JsRangeSource {
    fn drop(&mut self) {
        READERS.with(|r| r.borrow_mut().remove(&self.id));
    }
}

impl RangeSource for JsRangeSource {
    fn len(&self) -> u64 {
        self.len
    }

    fn is_remote(&self) -> bool {
        self.remote
    }

    fn read_at(&self, offset: u64, len: usize) -> Result<Vec<u8>, String> {
        if offset.checked_add(len as u64).is_none_or(|end| end > self.len) {
            return Err(format!(
                "read of {len} bytes at offset {offset} runs past the end ({} bytes): the file is truncated",
                self.len
            ));
        }
        let read = READERS
            .with(|r| r.borrow().get(&self.id).cloned())
            .ok_or("the file's reader was released")?;
        #[allow(clippy::cast_precision_loss)]
        let got = read
            .call2(
                &JsValue::NULL,
                &JsValue::from_f64(offset as f64),
                &JsValue::from_f64(len as f64),
            )
            .map_err(|e| {
                format!(
                    "the reader failed: {}",
                    e.as_string().unwrap_or_else(|| format!("{e:?}"))
                )
            })?;
        let bytes = js_sys::Uint8Array::new(&got);
        if bytes.length() as usize != len {
            return Err(format!(
                "the reader returned {} bytes for a read of {len} at offset {offset}",
                bytes.length()
            ));
        }
        Ok(bytes.to_vec())
    }
}

fn limits(max_cells: Option<f64>) -> Limits {
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    max_cells
        .filter(|m| m.is_finite() && *m >= 1.0)
        .map_or_else(Limits::default, |m| Limits { max_cells: m as u64 })
}

/// `glider-range inspect --json` of a file held in memory.
#[wasm_bindgen(js_name = inspectBytes)]
pub fn inspect_file_bytes(name: &str, bytes: Vec<u8>, max_cells: Option<f64>) -> Result<String, JsError> {
    let report = inspect_bytes(name, bytes, limits(max_cells)).map_err(js)?;
    serde_json::to_string(&report).map_err(js)
}

/// `glider-range inspect --json` of a Slocum `.sbd/.tbd/.dbd/.ebd` file held in memory,
/// with the sensor-list caches (`<crc>.cac`) dropped beside it: `cache_names[i]` names
/// the text `cache_texts[i]`.
#[wasm_bindgen(js_name = inspectSlocum)]
pub fn inspect_slocum(
    name: &str,
    bytes: Vec<u8>,
    cache_names: Vec<String>,
    cache_texts: Vec<String>,
) -> Result<String, JsError> {
    let cache = |crc: &str| {
        crate::find_cache(
            cache_names
                .iter()
                .map(String::as_str)
                .zip(cache_texts.iter().map(String::as_str)),
            crc,
        )
    };
    let file = glider_formats::slocum::read_dbd(name, &bytes, &cache).map_err(js)?;
    serde_json::to_string(&glider_formats::slocum::report(name, &bytes, &file)).map_err(js)
}

/// `glider-range inspect --json` of a file read through `read(offset, length)`.
#[wasm_bindgen(js_name = inspectRange)]
pub fn inspect_file_range(
    name: &str,
    len: f64,
    read: js_sys::Function,
    max_cells: Option<f64>,
) -> Result<String, JsError> {
    let source = JsRangeSource::source(len, read, false)?;
    let report = inspect_source(name, source, limits(max_cells)).map_err(js)?;
    serde_json::to_string(&report).map_err(js)
}

/// An open NetCDF file read through a range reader.
#[wasm_bindgen]
pub struct WebNetCdf(NetCdf);

#[wasm_bindgen]
impl WebNetCdf {
    /// Opens a NetCDF file (any kind) through `read(offset, length)`.
    #[wasm_bindgen(js_name = openRange)]
    pub fn open_range(
        name: &str,
        len: f64,
        read: js_sys::Function,
        max_cells: Option<f64>,
    ) -> Result<WebNetCdf, JsError> {
        let source = JsRangeSource::source(len, read, false)?;
        NetCdf::open(name, source, limits(max_cells)).map(Self).map_err(js)
    }

    /// The file's kind (`classic`, `64-bit offset`, `CDF-5`, `NetCDF-4`, ...).
    pub fn kind(&self) -> String {
        self.0.kind().label().to_owned()
    }

    /// Streams a variable through CF decoding and returns its `inspect` statistics as
    /// JSON (`shape`, `dtype`, `valid`, `min`, `max`, `mean`).
    pub fn stats(&self, variable: &str) -> Result<String, JsError> {
        let r = variable_stats(&self.0, variable).map_err(js)?;
        serde_json::to_string(&r).map_err(js)
    }
}

/// An open GeoTIFF or Cloud-Optimized GeoTIFF, read through a range reader: for a COG on
/// a static host, `read` issues synchronous HTTP `Range` requests from the worker, and a
/// mission window reads only the header and the tiles it covers, at the overview its
/// resolution needs.
#[wasm_bindgen]
pub struct WebGeoTiff {
    tiff: GeoTiff,
    counted: Arc<CountingSource>,
}

#[wasm_bindgen]
impl WebGeoTiff {
    /// Opens a GeoTIFF through `read(offset, length)`; `remote` marks a file behind HTTP,
    /// which imports then do not hash whole.
    #[wasm_bindgen(js_name = openRange)]
    pub fn open_range(
        name: &str,
        len: f64,
        read: js_sys::Function,
        remote: bool,
        max_cells: Option<f64>,
    ) -> Result<WebGeoTiff, JsError> {
        let counted = Arc::new(CountingSource::new(JsRangeSource::source(len, read, remote)?));
        let source: Source = counted.clone();
        let tiff = GeoTiff::open(name, source, limits(max_cells)).map_err(js)?;
        Ok(Self { tiff, counted })
    }

    /// Kind, levels (full resolution, then overviews), geotransform, CRS and nodata, as JSON.
    pub fn info(&self) -> Result<String, JsError> {
        let t = &self.tiff;
        let info = serde_json::json!({
            "kind": t.kind(),
            "levels": t.levels(),
            "geotransform": t.geotransform(),
            "crs": t.crs(),
            "nodata": t.nodata(),
            "dtype": t.dtype(),
        });
        serde_json::to_string(&info).map_err(js)
    }

    /// Imports the relief in a lon/lat box at the coarsest overview no coarser than
    /// `resolution_deg`, and returns the grid's size, depth range, provenance and the bytes
    /// fetched so far, as JSON.
    #[wasm_bindgen(js_name = readWindow)]
    pub fn read_window(
        &self,
        west_deg: f64,
        south_deg: f64,
        east_deg: f64,
        north_deg: f64,
        resolution_deg: Option<f64>,
    ) -> Result<String, JsError> {
        let bbox = BoundingBox::new(west_deg, south_deg, east_deg, north_deg).map_err(js)?;
        let target = Target::Native {
            bbox: Some(bbox),
            resolution_deg,
        };
        let imported = import_geotiff_bathymetry(&self.tiff, target, &Overrides::default(), "").map_err(js)?;
        let grid = &imported.bathymetry.depth_m;
        let finite = grid.values.iter().copied().filter(|v| v.is_finite());
        let (lo, hi) = finite.fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        let summary = serde_json::json!({
            "cols": grid.geometry.lon.len,
            "rows": grid.geometry.lat.len,
            "step_deg": grid.geometry.lon.step,
            "min_depth_m": lo,
            "max_depth_m": hi,
            "provenance": imported.bathymetry.provenance,
            "bytes_fetched": self.counted.bytes_read(),
            "requests": self.counted.requests(),
            "file_bytes": self.counted.len(),
        });
        serde_json::to_string(&summary).map_err(js)
    }
}
