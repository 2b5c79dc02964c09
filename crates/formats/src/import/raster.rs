//! GeoTIFF/COG relief to the core's [`Bathymetry`]. A north-up geographic raster is read
//! on its own lattice (nodes at pixel centres, as GDAL's geotransform places them), from
//! the overview that matches a requested resolution. A projected (UTM, Web Mercator) or
//! rotated raster is resampled onto a regular lon/lat grid: each node is projected into
//! the raster and sampled bilinearly between pixel centres, as `gdalwarp -r bilinear
//! -et 0` does. A CRS that cannot be converted is refused with its name.

use glider_core::foundation::geo::BoundingBox;
use glider_core::foundation::grid::{Grid2, GridGeometry, RegularAxis};
use glider_core::world::bathymetry::Bathymetry;

use super::bathymetry::ImportedBathymetry;
use super::{Convention, Detected, Overrides, SourceRecord};
use crate::cf::{self, ConventionError};
use crate::geotiff::{Crs, GeoTiff};

/// Where the imported grid's nodes go.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// The raster's own lattice (geographic rasters), cut to a box, at the overview whose
    /// pixels are no coarser than `resolution_deg`.
    Native {
        /// Box to cut (the whole raster if `None`).
        bbox: Option<BoundingBox>,
        /// Finest pixel size wanted (degrees); `None` reads full resolution.
        resolution_deg: Option<f64>,
    },
    /// These nodes, sampled bilinearly (any CRS this reader converts).
    Grid(GridGeometry),
}

fn unsupported(gt: &GeoTiff, construct: &str, reason: String) -> ConventionError {
    ConventionError::Unsupported {
        file: gt.name().to_owned(),
        construct: construct.to_owned(),
        reason,
    }
}

/// The regular lon/lat grid covering a raster's footprint at about its pixel size.
fn footprint_grid(gt: &GeoTiff) -> Result<GridGeometry, ConventionError> {
    let t = gt
        .transform()
        .ok_or_else(|| unsupported(gt, "raster", "it has no georeferencing".into()))?;
    let lv = gt.levels()[0];
    let (mut w, mut e, mut s, mut n) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..=16 {
        let f = f64::from(k) / 16.0;
        for (c, r) in [(f, 0.0), (f, 1.0), (0.0, f), (1.0, f)] {
            let (x, y) = t.pixel_to_geo(c * lv.width as f64, r * lv.height as f64);
            if let Some((lon, lat)) = gt.crs().to_lonlat(x, y) {
                (w, e, s, n) = (w.min(lon), e.max(lon), s.min(lat), n.max(lat));
            }
        }
    }
    let metres = t.pixel_width.abs().max(t.pixel_height.abs());
    let step = if gt.crs().is_geographic() {
        metres
    } else {
        metres / 111_320.0
    };
    let axis = |name: &'static str, lo: f64, hi: f64| {
        RegularAxis::new(
            name,
            lo + 0.5 * step,
            step,
            (((hi - lo) / step).floor() as usize).max(2),
        )
    };
    let grid_err = |e: glider_core::foundation::grid::GridError| unsupported(gt, "footprint grid", e.to_string());
    Ok(GridGeometry {
        lon: axis("lon", w, e).map_err(grid_err)?,
        lat: axis("lat", s, n.min(90.0)).map_err(grid_err)?,
    })
}

/// Reads the raster's own lattice over `bbox` at `level` (geographic, north-up only).
fn native(gt: &GeoTiff, bbox: Option<&BoundingBox>, level: usize) -> Result<(GridGeometry, Vec<f32>), ConventionError> {
    let t = *gt
        .transform()
        .ok_or_else(|| unsupported(gt, "raster", "it has no georeferencing".into()))?;
    let lv = gt.levels()[level];
    let base = gt.levels()[0];
    let dx = t.pixel_width * base.width as f64 / lv.width as f64;
    let dy = t.pixel_height * base.height as f64 / lv.height as f64;
    let centre = |i: usize, origin: f64, d: f64| origin + (i as f64 + 0.5) * d;
    let range = |n: usize, origin: f64, d: f64, lo: f64, hi: f64| -> Option<std::ops::Range<usize>> {
        let (a, b) = ((lo - origin) / d - 0.5, (hi - origin) / d - 0.5);
        let (a, b) = (a.min(b).floor() - 1.0, a.max(b).ceil() + 1.0);
        let (a, b) = (a.max(0.0), b.min(n as f64 - 1.0));
        (b > a).then(|| a as usize..b as usize + 1)
    };
    let (cols, rows) = match bbox {
        None => (0..lv.width, 0..lv.height),
        Some(b) => {
            let outside = || ConventionError::OutsideWindow {
                file: gt.name().to_owned(),
                window: format!("{}..{} E, {}..{} N", b.west_deg, b.east_deg, b.south_deg, b.north_deg),
                extent: format!("{:?}", t.bounds(base.width as u32, base.height as u32)),
            };
            (
                range(lv.width, t.origin_x, dx, b.west_deg, b.east_deg).ok_or_else(outside)?,
                range(lv.height, t.origin_y, dy, b.south_deg, b.north_deg).ok_or_else(outside)?,
            )
        }
    };
    let values = gt.read_window(level, 0, rows.clone(), cols.clone(), false)?;
    let (nx, ny) = (cols.len(), rows.len());
    let north_up = dy < 0.0;
    #[allow(clippy::cast_possible_truncation)]
    let out: Vec<f32> = (0..ny)
        .flat_map(|j| {
            let src = if north_up { ny - 1 - j } else { j };
            values[src * nx..(src + 1) * nx]
                .iter()
                .map(|&v| v as f32)
                .collect::<Vec<f32>>()
        })
        .collect();
    let lat0 = if north_up {
        centre(rows.end - 1, t.origin_y, dy)
    } else {
        centre(rows.start, t.origin_y, dy)
    };
    let geometry = GridGeometry {
        lon: RegularAxis {
            start: centre(cols.start, t.origin_x, dx),
            step: dx,
            len: nx,
        },
        lat: RegularAxis {
            start: lat0,
            step: dy.abs(),
            len: ny,
        },
    };
    Ok((geometry, out))
}

/// Samples the raster bilinearly between pixel centres at every node of `geometry`.
fn resample(gt: &GeoTiff, geometry: &GridGeometry, level: usize) -> Result<Vec<f32>, ConventionError> {
    let t = *gt
        .transform()
        .ok_or_else(|| unsupported(gt, "raster", "it has no georeferencing".into()))?;
    let lv = gt.levels()[level];
    let base = gt.levels()[0];
    let (sx, sy) = (
        lv.width as f64 / base.width as f64,
        lv.height as f64 / base.height as f64,
    );
    let mut pixel = Vec::with_capacity(geometry.cells());
    let (mut c0, mut c1, mut r0, mut r1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for j in 0..geometry.lat.len {
        for i in 0..geometry.lon.len {
            let p = gt
                .crs()
                .from_lonlat(geometry.lon.value(i), geometry.lat.value(j))
                .and_then(|(x, y)| t.geo_to_pixel(x, y))
                .map(|(c, r)| (c * sx - 0.5, r * sy - 0.5));
            if let Some((c, r)) = p {
                (c0, c1, r0, r1) = (c0.min(c), c1.max(c), r0.min(r), r1.max(r));
            }
            pixel.push(p);
        }
    }
    let col_lo = c0.floor().max(0.0) as usize;
    let row_lo = r0.floor().max(0.0) as usize;
    let col_hi = (c1.ceil() + 1.0).min(lv.width as f64) as usize;
    let row_hi = (r1.ceil() + 1.0).min(lv.height as f64) as usize;
    if col_hi <= col_lo || row_hi <= row_lo {
        return Err(ConventionError::OutsideWindow {
            file: gt.name().to_owned(),
            window: format!("{geometry:?}"),
            extent: format!("{:?}", t.bounds(base.width as u32, base.height as u32)),
        });
    }
    let w = col_hi - col_lo;
    let src = gt.read_window(level, 0, row_lo..row_hi, col_lo..col_hi, false)?;
    let at = |c: usize, r: usize| src[(r - row_lo) * w + (c - col_lo)];
    #[allow(clippy::cast_possible_truncation)]
    let out = pixel
        .into_iter()
        .map(|p| {
            let Some((c, r)) = p else { return f32::NAN };
            if c < col_lo as f64 || r < row_lo as f64 || c > (col_hi - 1) as f64 || r > (row_hi - 1) as f64 {
                return f32::NAN;
            }
            let (ci, ri) = (
                (c.floor() as usize).min(col_hi - 1),
                (r.floor() as usize).min(row_hi - 1),
            );
            let (ci1, ri1) = ((ci + 1).min(col_hi - 1), (ri + 1).min(row_hi - 1));
            let (fx, fy) = (c - ci as f64, r - ri as f64);
            let v = (1.0 - fy) * ((1.0 - fx) * at(ci, ri) + fx * at(ci1, ri))
                + fy * ((1.0 - fx) * at(ci, ri1) + fx * at(ci1, ri1));
            v as f32
        })
        .collect();
    Ok(out)
}

/// Reads relief from band 1 of a GeoTIFF into bathymetry.
pub fn import_geotiff_bathymetry(
    gt: &GeoTiff,
    target: Target,
    ov: &Overrides,
    notes: &str,
) -> Result<ImportedBathymetry, ConventionError> {
    let mut det = Detected::new(Convention::Relief);
    if let Crs::Unsupported { description, .. } = gt.crs() {
        return Err(unsupported(
            gt,
            "the raster's coordinate reference system",
            description.clone(),
        ));
    }
    let t = *gt
        .transform()
        .ok_or_else(|| unsupported(gt, "raster", "it has no georeferencing".into()))?;
    if gt.band_count() > 1 {
        det.warnings
            .push(format!("band 1 of {} read as relief", gt.band_count()));
    }
    det.choose("variable", "band_1", "first band");
    let rotated = t.skew_x != 0.0 || t.skew_y != 0.0;
    let mut rec = SourceRecord {
        source: gt.name().to_owned(),
        sha256: if gt.source().is_remote() {
            None
        } else {
            Some(crate::storage_sha256(gt.source().as_ref()).map_err(|reason| unsupported(gt, "file", reason))?)
        },
        variables: vec!["band_1".into()],
        notes: notes.to_owned(),
        ..SourceRecord::default()
    };
    if gt.source().is_remote() {
        rec.conversion(format!(
            "remote file of {} bytes read by range requests: not hashed, which would download it whole",
            gt.source().len()
        ));
    }
    rec.attribute(
        "raster",
        "crs",
        Some(serde_json::to_string(gt.crs()).unwrap_or_default()),
    );
    rec.attribute("raster", "geotransform", gt.geotransform().map(|g| format!("{g:?}")));
    rec.attribute("raster", "nodata", gt.nodata().map(|n| n.to_string()));
    let (geometry, mut values) = match target {
        Target::Native { bbox, resolution_deg } if gt.crs().is_geographic() && !rotated => {
            let level = resolution_deg.map_or(0, |r| gt.level_for_resolution(r));
            rec.window = bbox;
            if level > 0 {
                let lv = gt.levels()[level];
                rec.conversion(format!("read overview {level} ({}x{} pixels)", lv.width, lv.height));
            }
            native(gt, bbox.as_ref(), level)?
        }
        Target::Native { bbox, resolution_deg } => {
            let mut g = footprint_grid(gt)?;
            if let Some(b) = bbox {
                let step_lon = resolution_deg.unwrap_or(g.lon.step);
                let step_lat = resolution_deg.unwrap_or(g.lat.step);
                let n = |lo: f64, hi: f64, s: f64| ((hi - lo) / s).floor() as usize + 1;
                g = GridGeometry {
                    lon: RegularAxis {
                        start: b.west_deg,
                        step: step_lon,
                        len: n(b.west_deg, b.east_deg, step_lon),
                    },
                    lat: RegularAxis {
                        start: b.south_deg,
                        step: step_lat,
                        len: n(b.south_deg, b.north_deg, step_lat),
                    },
                };
                rec.window = Some(b);
            }
            rec.conversion(format!(
                "resampled from {} to a {}x{} lon/lat grid (bilinear between pixel centres)",
                serde_json::to_string(gt.crs()).unwrap_or_default(),
                g.lon.len,
                g.lat.len
            ));
            let v = resample(gt, &g, 0)?;
            (g, v)
        }
        Target::Grid(g) => {
            rec.conversion(format!("sampled bilinearly at {}x{} nodes", g.lon.len, g.lat.len));
            let v = resample(gt, &g, 0)?;
            (g, v)
        }
    };
    if values.iter().all(|v| v.is_nan()) {
        return Err(ConventionError::AllFill {
            file: gt.name().to_owned(),
            variable: "band_1".into(),
        });
    }
    let up = match (ov.positive_up, gt.metadata_item("positive")) {
        (Some(up), _) => {
            det.choose("positive", if up { "up" } else { "down" }, "override");
            up
        }
        (None, Some(p)) => {
            let up = !p.eq_ignore_ascii_case("down");
            det.choose("positive", p, "GDAL metadata item positive");
            up
        }
        (None, None) => {
            det.choose("positive", "up", "GeoTIFF relief is elevation by default");
            det.warnings.push("the raster does not say which way it points; read as elevation, positive up (override with positive_up)".into());
            true
        }
    };
    let scale = match gt.metadata_item("units") {
        Some(u) => cf::length_scale_m(u).ok_or_else(|| ConventionError::Units {
            file: gt.name().to_owned(),
            variable: "band_1".into(),
            units: u.to_owned(),
            expected: "a length (m, km, ft, fathoms)",
        })?,
        None => 1.0,
    };
    #[allow(clippy::cast_possible_truncation)]
    let factor = (if up { -scale } else { scale }) as f32;
    values.iter_mut().for_each(|v| *v *= factor);
    rec.conversion(if up {
        format!("height negated to depth (positive down), times {scale} m per unit")
    } else {
        format!("depth times {scale} m per unit")
    });
    let grid = Grid2::new("bathymetry", geometry, values).map_err(|e| unsupported(gt, "grid", e.to_string()))?;
    let bathymetry =
        Bathymetry::new(grid, rec.provenance()).map_err(|e| unsupported(gt, "bathymetry", e.to_string()))?;
    Ok(ImportedBathymetry {
        bathymetry,
        detected: det,
    })
}
