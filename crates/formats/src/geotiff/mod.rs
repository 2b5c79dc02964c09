//! GeoTIFF and Cloud-Optimized GeoTIFF: Int8..Float64 bands, stripped or tiled,
//! deflate/LZW/JPEG with predictors, `GDAL_NODATA`, georeferencing from tiepoint + pixel
//! scale or ModelTransformation, the CRS from GeoKeys, and overviews.
//!
//! **Reader choice.** `tiff-reader` 0.10 (pinned) decodes the TIFF through a
//! random-access source, so a COG window costs its header and the tiles it touches, from
//! bytes, a file, or HTTP range requests alike. `geotiff-reader` builds its GeoTIFF view
//! only from a path or whole bytes (its source constructor is crate-private) and reaches
//! HTTP through `reqwest`, which does not build for wasm32; so the GeoTIFF layer here
//! reads the tags itself and leaves the key and transform arithmetic to `geotiff-core`.

pub mod crs;

use std::sync::Arc;

use geotiff_core::GeoKeyDirectory;
use geotiff_core::crs::CrsInfo;
use geotiff_core::tags::{
    TAG_GDAL_NODATA, TAG_GEO_ASCII_PARAMS, TAG_GEO_DOUBLE_PARAMS, TAG_GEO_KEY_DIRECTORY, TAG_MODEL_PIXEL_SCALE,
    TAG_MODEL_TIEPOINT, TAG_MODEL_TRANSFORMATION, TAG_NEW_SUBFILE_TYPE,
};
use geotiff_core::transform::GeoTransform;
use tiff_reader::{Ifd, TiffFile};

/// GDAL's XML metadata tag.
const TAG_GDAL_METADATA: u16 = 42112;

pub use crs::Crs;

use crate::Limits;
use crate::source::{Source, TiffAdapter};

/// Errors opening or reading a GeoTIFF.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeoTiffError {
    /// Not a TIFF the reader can open (magic, IFD chain, truncated header).
    #[error("{file}: not a readable TIFF: {reason}")]
    Open {
        /// File name.
        file: String,
        /// What is wrong.
        reason: String,
    },
    /// Decoding pixels failed (truncated tile, unsupported compression).
    #[error("{file}: cannot read pixels: {reason}")]
    Read {
        /// File name.
        file: String,
        /// What is wrong.
        reason: String,
    },
    /// A read would exceed the cell limit.
    #[error("{file}: reading {cells} pixels is over the limit of {limit}")]
    TooLarge {
        /// File name.
        file: String,
        /// Pixels asked for.
        cells: u128,
        /// Configured limit.
        limit: u64,
    },
    /// A window or band outside the raster.
    #[error("{file}: {reason}")]
    BadWindow {
        /// File name.
        file: String,
        /// What is wrong.
        reason: String,
    },
}

/// One resolution level: the base image or an overview.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Level {
    /// IFD index in the file.
    #[serde(skip)]
    pub ifd: usize,
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
}

/// An open GeoTIFF.
pub struct GeoTiff {
    name: String,
    tiff: TiffFile,
    source: Source,
    levels: Vec<Level>,
    transform: Option<GeoTransform>,
    crs: Crs,
    nodata: Option<f64>,
    metadata: Vec<(String, String)>,
    cog: bool,
    limits: Limits,
}

/// `<Item name="..">value</Item>` pairs of GDAL's metadata tag (42112), in order.
fn gdal_metadata(xml: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for item in xml.split("<Item ").skip(1) {
        let Some(name) = item.split("name=\"").nth(1).and_then(|r| r.split('"').next()) else {
            continue;
        };
        let Some(value) = item.split_once('>').and_then(|(_, r)| r.split("</Item>").next()) else {
            continue;
        };
        out.push((name.to_owned(), value.trim().to_owned()));
    }
    out
}

impl std::fmt::Debug for GeoTiff {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GeoTiff")
            .field("name", &self.name)
            .field("crs", &self.crs)
            .finish()
    }
}

fn doubles(ifd: &Ifd, tag: u16) -> Option<Vec<f64>> {
    use tiff_reader::TagValue;
    Some(match &ifd.tag(tag)?.value {
        TagValue::Double(v) => v.clone(),
        TagValue::Float(v) => v.iter().map(|&x| f64::from(x)).collect(),
        _ => return None,
    })
}

fn shorts(ifd: &Ifd, tag: u16) -> Option<Vec<u16>> {
    match &ifd.tag(tag)?.value {
        tiff_reader::TagValue::Short(v) => Some(v.clone()),
        _ => None,
    }
}

fn ascii(ifd: &Ifd, tag: u16) -> Option<String> {
    match &ifd.tag(tag)?.value {
        tiff_reader::TagValue::Ascii(s) => Some(s.trim_end_matches('\0').trim().to_owned()),
        _ => None,
    }
}

fn subfile_type(ifd: &Ifd) -> u64 {
    ifd.tag(TAG_NEW_SUBFILE_TYPE)
        .and_then(|t| t.value.as_u64())
        .unwrap_or(0)
}

/// GDAL's checksum of one band, as `gdalinfo -checksum` prints it: the 16-bit running
/// sum of each pixel (floats rounded half up to Int32, NaN and infinities as `i32::MIN`)
/// modulo a cycle of eleven primes, over the pixels in row order.
#[derive(Debug, Clone, Copy)]
pub struct Checksum {
    float: bool,
    sum: i64,
    k: usize,
}

impl Checksum {
    /// A checksum for an integer (`float == false`) or floating-point band.
    pub fn new(float: bool) -> Self {
        Self { float, sum: 0, k: 0 }
    }

    /// Adds pixels, in row order.
    pub fn add(&mut self, values: &[f64]) {
        const PRIMES: [i64; 11] = [7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43];
        for &v in values {
            let n: i64 = if self.float && !v.is_finite() {
                i64::from(i32::MIN)
            } else if self.float {
                (v + 0.5).floor().clamp(-2_147_483_647.0, 2_147_483_647.0) as i64
            } else {
                v.clamp(f64::from(i32::MIN), f64::from(i32::MAX)) as i64
            };
            // C's `%` keeps the dividend's sign, as Rust's does.
            self.sum = (self.sum + n % PRIMES[self.k]) & 0xffff;
            self.k = (self.k + 1) % 11;
        }
    }

    /// The checksum so far.
    pub fn value(&self) -> u32 {
        self.sum as u32
    }
}

impl GeoTiff {
    /// Opens a GeoTIFF from a source.
    pub fn open(name: &str, source: Source, limits: Limits) -> Result<Self, GeoTiffError> {
        let open_err = |reason: String| GeoTiffError::Open {
            file: name.to_owned(),
            reason,
        };
        let options = tiff_reader::OpenOptions {
            block_cache_bytes: 8 << 20,
            decode_output_bytes: usize::try_from(limits.max_cells.saturating_mul(8)).unwrap_or(usize::MAX),
            ..tiff_reader::OpenOptions::default()
        };
        let tiff = TiffFile::from_source_with_options(Arc::new(TiffAdapter(Arc::clone(&source))), options)
            .map_err(|e| open_err(e.to_string()))?;
        let ifds = tiff.ifds();
        // The base image is the first full-resolution, non-mask image; overviews are the
        // reduced-resolution images with the same bands, largest first.
        let base = ifds
            .iter()
            .position(|i| subfile_type(i) & 0b101 == 0)
            .ok_or_else(|| open_err("no full-resolution image".into()))?;
        let spp = ifds[base].samples_per_pixel();
        let level = |ifd: usize| Level {
            ifd,
            width: ifds[ifd].width() as usize,
            height: ifds[ifd].height() as usize,
        };
        let mut levels = vec![level(base)];
        let mut overviews: Vec<Level> = (0..ifds.len())
            .filter(|&i| i != base && subfile_type(&ifds[i]) & 0b101 == 1 && ifds[i].samples_per_pixel() == spp)
            .map(level)
            .collect();
        overviews.sort_by_key(|l| std::cmp::Reverse(l.width));
        levels.extend(overviews);
        let meta = &ifds[base];
        let geokeys = shorts(meta, TAG_GEO_KEY_DIRECTORY).and_then(|dir| {
            GeoKeyDirectory::parse(
                &dir,
                &doubles(meta, TAG_GEO_DOUBLE_PARAMS).unwrap_or_default(),
                &ascii(meta, TAG_GEO_ASCII_PARAMS).unwrap_or_default(),
            )
        });
        let info = geokeys.as_ref().map(CrsInfo::from_geokeys);
        let raster_type = info
            .as_ref()
            .map_or(geotiff_core::RasterType::PixelIsArea, CrsInfo::raster_type_enum);
        let transform = if let Some(m) = doubles(meta, TAG_MODEL_TRANSFORMATION).filter(|m| m.len() == 16) {
            let m: [f64; 16] = m.try_into().unwrap_or([0.0; 16]);
            Some(GeoTransform::from_transformation_matrix_with_raster_type(
                &m,
                raster_type,
            ))
        } else {
            match (doubles(meta, TAG_MODEL_TIEPOINT), doubles(meta, TAG_MODEL_PIXEL_SCALE)) {
                (Some(t), Some(s)) if t.len() >= 6 && s.len() >= 3 => {
                    Some(GeoTransform::from_tiepoint_and_scale_with_raster_type(
                        &[t[0], t[1], t[2], t[3], t[4], t[5]],
                        &[s[0], s[1], s[2]],
                        raster_type,
                    ))
                }
                _ => None,
            }
        };
        let citation = info.as_ref().and_then(|i| {
            i.projection_citation()
                .or_else(|| i.geodetic_citation())
                .map(str::to_owned)
        });
        let crs = Crs::from_epsg(
            info.as_ref().and_then(CrsInfo::epsg),
            citation.as_deref(),
            info.as_ref().map_or(0, |i| i.model_type),
        );
        let nodata = ascii(meta, TAG_GDAL_NODATA).and_then(|s| s.parse::<f64>().ok());
        let metadata = ascii(meta, TAG_GDAL_METADATA)
            .map(|x| gdal_metadata(&x))
            .unwrap_or_default();
        let head = source.read_at(0, source.len().min(256) as usize).unwrap_or_default();
        let ghost = String::from_utf8_lossy(&head);
        let cog = meta.is_tiled() && (ghost.contains("LAYOUT=COG") || levels.len() > 1);
        Ok(Self {
            name: name.to_owned(),
            tiff,
            source,
            levels,
            transform,
            crs,
            nodata,
            metadata,
            cog,
            limits,
        })
    }

    /// File name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// `COG` for a tiled file with overviews or GDAL's COG layout, else `GeoTIFF`.
    pub fn kind(&self) -> &'static str {
        if self.cog { "COG" } else { "GeoTIFF" }
    }

    /// Base image and overviews, finest first.
    pub fn levels(&self) -> &[Level] {
        &self.levels
    }

    /// Bands per pixel.
    pub fn band_count(&self) -> usize {
        usize::from(self.tiff.ifds()[self.levels[0].ifd].samples_per_pixel())
    }

    /// Pixel to map transform of the base image (corner convention, as GDAL's).
    pub fn transform(&self) -> Option<&GeoTransform> {
        self.transform.as_ref()
    }

    /// GDAL's six-number geotransform.
    pub fn geotransform(&self) -> Option<[f64; 6]> {
        self.transform.map(|t| {
            [
                t.origin_x,
                t.pixel_width,
                t.skew_x,
                t.origin_y,
                t.skew_y,
                t.pixel_height,
            ]
        })
    }

    /// The coordinate reference system.
    pub fn crs(&self) -> &Crs {
        &self.crs
    }

    /// `GDAL_NODATA`, parsed.
    pub fn nodata(&self) -> Option<f64> {
        self.nodata
    }

    /// A GDAL metadata item whose name is `key` or ends in `#key` (NetCDF-derived files
    /// write `elevation#positive`).
    pub fn metadata_item(&self, key: &str) -> Option<&str> {
        let suffix = format!("#{key}");
        self.metadata
            .iter()
            .find(|(n, _)| n == key || n.ends_with(&suffix))
            .map(|(_, v)| v.as_str())
    }

    /// The source, for checksums and byte counts.
    pub fn source(&self) -> &Source {
        &self.source
    }

    fn layout(&self, level: usize) -> Result<tiff_reader::RasterLayout, GeoTiffError> {
        self.tiff.ifds()[self.levels[level].ifd]
            .raster_layout()
            .map_err(|e| GeoTiffError::Read {
                file: self.name.clone(),
                reason: e.to_string(),
            })
    }

    /// Type name as GDAL prints it (`Byte`, `Int16`, `Float32`, ...).
    pub fn dtype(&self) -> String {
        self.layout(0).map_or_else(
            |_| "unknown".into(),
            |l| match (l.sample_format, l.bytes_per_sample) {
                (3, 4) => "Float32".into(),
                (3, 8) => "Float64".into(),
                (2, 1) => "Int8".into(),
                (1, 1) => "Byte".into(),
                (2, b) => format!("Int{}", b * 8),
                (_, b) => format!("UInt{}", b * 8),
            },
        )
    }

    /// Whether bands hold floating-point samples.
    pub fn is_float(&self) -> bool {
        self.layout(0).is_ok_and(|l| l.sample_format == 3)
    }

    /// Reads a window of one band at one level as f64, row-major; nodata and NaN become
    /// NaN unless `raw`.
    pub fn read_window(
        &self,
        level: usize,
        band: usize,
        rows: std::ops::Range<usize>,
        cols: std::ops::Range<usize>,
        raw: bool,
    ) -> Result<Vec<f64>, GeoTiffError> {
        let bad = |reason: String| GeoTiffError::BadWindow {
            file: self.name.clone(),
            reason,
        };
        let lv = *self.levels.get(level).ok_or_else(|| bad(format!("no level {level}")))?;
        if band >= self.band_count() {
            return Err(bad(format!("band {} of {}", band + 1, self.band_count())));
        }
        if rows.start >= rows.end || cols.start >= cols.end || rows.end > lv.height || cols.end > lv.width {
            return Err(bad(format!(
                "window rows {rows:?} cols {cols:?} outside the {}x{} image",
                lv.width, lv.height
            )));
        }
        let cells = (rows.len() as u128) * (cols.len() as u128);
        if cells > u128::from(self.limits.max_cells) {
            return Err(GeoTiffError::TooLarge {
                file: self.name.clone(),
                cells,
                limit: self.limits.max_cells,
            });
        }
        let ifd = &self.tiff.ifds()[lv.ifd];
        let layout = self.layout(level)?;
        let read_err = |e: tiff_reader::TiffError| GeoTiffError::Read {
            file: self.name.clone(),
            reason: e.to_string(),
        };
        // JPEG-compressed YCbCr is decoded to RGB as GDAL does; every other layout is read
        // in its storage domain (palette indices stay indices, as gdalinfo reports them).
        let ycbcr = ifd.photometric_interpretation() == Some(6);
        let (bytes, stride, offset) = if ycbcr {
            let b = self
                .tiff
                .read_decoded_window_bytes_from_ifd(ifd, rows.start, cols.start, rows.len(), cols.len())
                .map_err(read_err)?;
            (b, self.band_count(), band)
        } else {
            let b = self
                .tiff
                .read_band_window_bytes_from_ifd(ifd, band, rows.start, cols.start, rows.len(), cols.len())
                .map_err(read_err)?;
            (b, 1, 0)
        };
        let size = layout.bytes_per_sample.max(1);
        let sample = |c: &[u8]| -> f64 {
            match (layout.sample_format, size) {
                (3, 4) => f64::from(f32::from_ne_bytes([c[0], c[1], c[2], c[3]])),
                (3, 8) => f64::from_ne_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]),
                (2, 1) => f64::from(c[0] as i8),
                (2, 2) => f64::from(i16::from_ne_bytes([c[0], c[1]])),
                (2, 4) => f64::from(i32::from_ne_bytes([c[0], c[1], c[2], c[3]])),
                (2, 8) => i64::from_ne_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]) as f64,
                (_, 2) => f64::from(u16::from_ne_bytes([c[0], c[1]])),
                (_, 4) => f64::from(u32::from_ne_bytes([c[0], c[1], c[2], c[3]])),
                (_, 8) => u64::from_ne_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]) as f64,
                _ => f64::from(c[0]),
            }
        };
        let float32 = layout.sample_format == 3 && size == 4;
        #[allow(clippy::cast_possible_truncation)]
        let nodata = self.nodata.map(|n| if float32 { f64::from(n as f32) } else { n });
        let out = bytes
            .chunks_exact(size)
            .skip(offset)
            .step_by(stride)
            .map(|c| {
                let v = sample(c);
                if !raw && (v.is_nan() || nodata.is_some_and(|n| n == v || (n.is_nan() && v.is_nan()))) {
                    f64::NAN
                } else {
                    v
                }
            })
            .collect::<Vec<f64>>();
        if out.len() != rows.len() * cols.len() {
            return Err(GeoTiffError::Read {
                file: self.name.clone(),
                reason: format!(
                    "decoded {} samples for a {}x{} window",
                    out.len(),
                    cols.len(),
                    rows.len()
                ),
            });
        }
        Ok(out)
    }

    /// Streams a whole band at one level in row bands of at most a million pixels.
    pub fn stream_band(
        &self,
        level: usize,
        band: usize,
        raw: bool,
        sink: &mut dyn FnMut(&[f64]),
    ) -> Result<(), GeoTiffError> {
        let lv = self.levels[level];
        let step = (1 << 20) / lv.width.max(1);
        let mut r = 0;
        while r < lv.height {
            let end = (r + step.max(1)).min(lv.height);
            sink(&self.read_window(level, band, r..end, 0..lv.width, raw)?);
            r = end;
        }
        Ok(())
    }

    /// The coarsest level whose pixels are no larger than `pixel_size` map units (the
    /// base image if none is), as GDAL picks overviews.
    pub fn level_for_resolution(&self, pixel_size: f64) -> usize {
        let Some(t) = self.transform else { return 0 };
        let base = t.pixel_width.abs().max(t.pixel_height.abs());
        let full = self.levels[0].width as f64;
        self.levels
            .iter()
            .enumerate()
            .filter(|(_, l)| base * full / l.width as f64 <= pixel_size * (1.0 + 1e-9))
            .map(|(i, _)| i)
            .next_back()
            .unwrap_or(0)
    }
}
