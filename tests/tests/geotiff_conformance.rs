//! Every GeoTIFF under tests/data/formats agrees with GDAL 3.6 (`gdalinfo -json -stats
//! -checksum`, `gdaltransform`, `gdalwarp -et 0 -r bilinear`; known answers in
//! tests/data/formats/oracle from scripts/regen-oracles.sh): sizes, types, geotransforms,
//! EPSG codes, nodata, overviews, per-band checksums and statistics, projections, and
//! resampling to lon/lat. COG windows are read by range without the whole file. The
//! committed (Debian-derived and generated) GeoTIFFs are always checked; the others are
//! read from ../shared/data (glider_testdata), skipped with a message when it is absent.
use std::sync::Arc;

use glider_core::foundation::grid::{GridGeometry, RegularAxis};
use glider_formats::Limits;
use glider_formats::geotiff::{Checksum, Crs, GeoTiff};
use glider_formats::import::Overrides;
use glider_formats::import::raster::{Target, import_geotiff_bathymetry};
use glider_formats::netcdf::NetCdf;
use glider_formats::source::{BytesSource, CountingSource, RangeSource, Source, open_path};
use serde_json::Value;

/// The corpus file `name` opened, or `None` (printed as skipped) when it is absent.
fn open(name: &str) -> Option<GeoTiff> {
    let (name, src) = open_path(&glider_testdata::corpus(name)?).unwrap();
    Some(GeoTiff::open(&name, src, Limits::default()).unwrap())
}

fn oracle(rel: &str) -> Value {
    let key = glider_testdata::oracle_key(rel);
    let text = std::fs::read_to_string(glider_testdata::committed(&format!(
        "formats/oracle/{key}.gdalinfo.json"
    )))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

const ALL: [&str; 14] = [
    "bathymetry/gom_etopo5.tif",
    "conformance/rasterio_byte.tif",
    "conformance/rasterio_float_nan.tif",
    "conformance/rasterio_world.byte.tif",
    "geotiff/gmt_earth_day_HD.tif",
    "geotiff/rasterio_RGB.byte.tif",
    "geotiff/rasterio_cogeo.tif",
    "geotiff-derived/gom_cog.tif",
    "geotiff-derived/gom_cog_large.tif",
    "geotiff-derived/gom_float32_deflate_pred3.tif",
    "geotiff-derived/gom_int16_lzw_strips.tif",
    "geotiff-derived/gom_int32_deflate_tiles.tif",
    "geotiff-derived/gom_rotated_modeltransformation.tif",
    "geotiff-derived/gom_utm16n.tif",
];

/// The top-level EPSG code at the end of GDAL's WKT.
fn wkt_epsg(o: &Value) -> Option<u32> {
    let wkt = o["coordinateSystem"]["wkt"].as_str()?;
    let tail = &wkt[wkt.rfind("ID[\"EPSG\",")? + 10..];
    tail.split(']').next()?.parse().ok()
}

#[test]
fn every_geotiff_agrees_with_gdalinfo() {
    let names: Vec<String> = ALL.iter().map(|n| n.to_string()).collect();
    for (rel, path) in glider_testdata::corpus_each(&names) {
        let rel = rel.as_str();
        let (name, src) = open_path(&path).unwrap();
        let gt = GeoTiff::open(&name, src, Limits::default()).unwrap();
        let o = oracle(rel);
        let base = gt.levels()[0];
        assert_eq!(
            [base.width as u64, base.height as u64],
            [o["size"][0].as_u64().unwrap(), o["size"][1].as_u64().unwrap()],
            "{rel}"
        );
        let bands = o["bands"].as_array().unwrap();
        assert_eq!(gt.band_count(), bands.len(), "{rel}");
        assert_eq!(gt.dtype(), bands[0]["type"].as_str().unwrap(), "{rel}");
        match (gt.geotransform(), o["geoTransform"].as_array()) {
            (Some(ours), Some(g)) => {
                for (a, b) in ours.iter().zip(g) {
                    let b = b.as_f64().unwrap();
                    assert!(
                        (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                        "{rel}: geotransform {ours:?} vs {g:?}"
                    );
                }
            }
            (ours, theirs) => assert_eq!(ours.is_some(), theirs.is_some(), "{rel}: geotransform"),
        }
        assert_eq!(gt.crs().epsg(), wkt_epsg(&o), "{rel}: EPSG");
        match bands[0]["noDataValue"]
            .as_f64()
            .or_else(|| bands[0]["noDataValue"].as_str().map(|_| f64::NAN))
        {
            Some(n) if n.is_nan() => assert!(gt.nodata().unwrap().is_nan(), "{rel}"),
            Some(n) => assert!((gt.nodata().unwrap() - n).abs() <= 1e-6 * n.abs(), "{rel}: nodata"),
            None => assert!(gt.nodata().is_none(), "{rel}: nodata"),
        }
        let overviews: Vec<[u64; 2]> = bands[0]["overviews"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|v| [v["size"][0].as_u64().unwrap(), v["size"][1].as_u64().unwrap()])
            .collect();
        let ours: Vec<[u64; 2]> = gt.levels()[1..]
            .iter()
            .map(|l| [l.width as u64, l.height as u64])
            .collect();
        assert_eq!(ours, overviews, "{rel}: overviews");
        // JPEG decoders differ in their last bit, so JPEG files are compared by mean.
        let jpeg = o["metadata"]["IMAGE_STRUCTURE"]["COMPRESSION"]
            .as_str()
            .is_some_and(|c| c.contains("JPEG"));
        for (b, ob) in bands.iter().enumerate() {
            let mut levels = vec![(0, ob["checksum"].as_u64().unwrap())];
            for (k, ov) in ob["overviews"].as_array().into_iter().flatten().enumerate() {
                levels.push((k + 1, ov["checksum"].as_u64().unwrap()));
            }
            for (level, expected) in levels {
                let mut sum = Checksum::new(gt.is_float());
                gt.stream_band(level, b, true, &mut |v| sum.add(v)).unwrap();
                if !jpeg {
                    assert_eq!(
                        u64::from(sum.value()),
                        expected,
                        "{rel}: band {} level {level} checksum",
                        b + 1
                    );
                }
            }
            let md = &ob["metadata"][""];
            let Some(pct) = md["STATISTICS_VALID_PERCENT"].as_str() else {
                continue;
            };
            let num = |k: &str| md[k].as_str().unwrap().parse::<f64>().unwrap();
            let (mut n, mut sum, mut lo, mut hi) = (0u64, 0.0, f64::INFINITY, f64::NEG_INFINITY);
            gt.stream_band(0, b, false, &mut |v| {
                for &x in v.iter().filter(|x| !x.is_nan()) {
                    (n, sum, lo, hi) = (n + 1, sum + x, lo.min(x), hi.max(x));
                }
            })
            .unwrap();
            let total = (base.width * base.height) as f64;
            let pct: f64 = pct.parse().unwrap();
            assert!(
                (100.0 * n as f64 / total - pct).abs() < 0.006,
                "{rel}: valid {n} vs {pct}%"
            );
            let mean_tol = if jpeg {
                1.0
            } else {
                1e-6 * num("STATISTICS_MEAN").abs().max(1.0)
            };
            assert!(
                (sum / n as f64 - num("STATISTICS_MEAN")).abs() < mean_tol,
                "{rel}: mean"
            );
            if !jpeg {
                assert!(
                    (lo - num("STATISTICS_MINIMUM")).abs() < 1e-6 && (hi - num("STATISTICS_MAXIMUM")).abs() < 1e-6,
                    "{rel}: range"
                );
            }
        }
    }
}

#[test]
fn projections_agree_with_gdaltransform() {
    let text = std::fs::read_to_string(glider_testdata::committed("formats/oracle/projections.json")).unwrap();
    let o: Value = serde_json::from_str(&text).unwrap();
    let cases = o["cases"].as_array().unwrap();
    assert!(cases.len() >= 14);
    for c in cases {
        let epsg = c["epsg"].as_u64().unwrap() as u32;
        let crs = Crs::from_epsg(Some(epsg), None, 1);
        let (lon, lat) = (c["lonlat"][0].as_f64().unwrap(), c["lonlat"][1].as_f64().unwrap());
        let (x, y) = (c["xy"][0].as_f64().unwrap(), c["xy"][1].as_f64().unwrap());
        let (ox, oy) = crs.from_lonlat(lon, lat).unwrap();
        assert!(
            (ox - x).abs() < 1e-3 && (oy - y).abs() < 1e-3,
            "EPSG:{epsg} {lon},{lat}: {ox},{oy} vs {x},{y}"
        );
        let (ilon, ilat) = crs.to_lonlat(x, y).unwrap();
        assert!(
            (ilon - lon).abs() < 1e-8 && (ilat - lat).abs() < 1e-8,
            "EPSG:{epsg} inverse {ilon},{ilat}"
        );
    }
}

#[test]
fn unconvertible_crs_are_refused_by_name() {
    for (rel, needle) in [
        ("conformance/rasterio_byte.tif", "NAD27"),
        ("conformance/rasterio_float_nan.tif", "no CRS"),
    ] {
        let Some(gt) = open(rel) else {
            continue;
        };
        let e = import_geotiff_bathymetry(
            &gt,
            Target::Native {
                bbox: None,
                resolution_deg: None,
            },
            &Overrides::default(),
            "",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains(needle) && e.contains("gdal"), "{rel}: {e}");
    }
}

#[test]
fn the_gulf_grid_reads_the_same_from_geotiff_and_netcdf() {
    let nc = NetCdf::open_path(&glider_testdata::committed("gom_etopo5.nc"), Limits::default()).unwrap();
    let from_nc = glider_formats::import::bathymetry::import_bathymetry(&nc, None, &Overrides::default(), "").unwrap();
    let reference = &from_nc.bathymetry.depth_m;
    for rel in [
        "bathymetry/gom_etopo5.tif",
        "geotiff-derived/gom_cog.tif",
        "geotiff-derived/gom_float32_deflate_pred3.tif",
        "geotiff-derived/gom_int32_deflate_tiles.tif",
        "geotiff-derived/gom_int16_lzw_strips.tif",
    ] {
        let ov = Overrides {
            positive_up: Some(true),
            ..Overrides::default()
        };
        let b = import_geotiff_bathymetry(
            &open(rel).expect("committed"),
            Target::Native {
                bbox: None,
                resolution_deg: None,
            },
            &ov,
            "",
        )
        .unwrap();
        let g = &b.bathymetry.depth_m;
        for (a, r) in [
            (g.geometry.lon, reference.geometry.lon),
            (g.geometry.lat, reference.geometry.lat),
        ] {
            assert_eq!(a.len, r.len, "{rel}");
            assert!(
                (a.start - r.start).abs() < 1e-6 && (a.step - r.step).abs() < 1e-9,
                "{rel}: {a:?} vs {r:?}"
            );
        }
        let int16 = rel.contains("int16");
        for (k, (&a, &r)) in g.values.iter().zip(&reference.values).enumerate() {
            // The Int16 copy declares 0 m (the coastline) as nodata.
            if int16 && r == 0.0 {
                assert!(a.is_nan(), "{rel}[{k}]");
            } else {
                assert_eq!(a, r, "{rel}[{k}]");
            }
        }
    }
}

#[test]
fn projected_and_rotated_rasters_resample_as_gdalwarp_does() {
    for (rel, warp, (w, s, e, n), (nx, ny)) in [
        (
            "geotiff-derived/gom_utm16n.tif",
            "oracle/warp_utm16n_to_4326.tif",
            (-96.0, 19.0, -82.0, 30.0),
            (280, 220),
        ),
        (
            "geotiff-derived/gom_rotated_modeltransformation.tif",
            "oracle/warp_rotated_to_4326.tif",
            (-97.0, 19.0, -81.0, 30.0),
            (320, 220),
        ),
    ] {
        let (sx, sy) = ((e - w) / nx as f64, (n - s) / ny as f64);
        let geometry = GridGeometry {
            lon: RegularAxis::new("lon", w + 0.5 * sx, sx, nx).unwrap(),
            lat: RegularAxis::new("lat", s + 0.5 * sy, sy, ny).unwrap(),
        };
        let ov = Overrides {
            positive_up: Some(false),
            ..Overrides::default()
        };
        let ours = import_geotiff_bathymetry(&open(rel).expect("committed"), Target::Grid(geometry), &ov, "").unwrap();
        let gdal = open(warp).expect("committed");
        let reference = gdal.read_window(0, 0, 0..ny, 0..nx, false).unwrap();
        let (mut compared, mut gdal_valid) = (0, 0);
        for j in 0..ny {
            for i in 0..nx {
                let theirs = reference[(ny - 1 - j) * nx + i];
                let mine = f64::from(ours.bathymetry.depth_m.at(i, j));
                gdal_valid += usize::from(theirs.is_finite());
                if mine.is_finite() {
                    assert!(theirs.is_finite(), "{rel} ({i},{j}): ours {mine}, GDAL nodata");
                    assert!(
                        (mine - theirs).abs() <= 1e-3 * theirs.abs().max(1.0),
                        "{rel} ({i},{j}): {mine} vs {theirs}"
                    );
                    compared += 1;
                }
            }
        }
        assert!(
            compared * 10 >= gdal_valid * 9,
            "{rel}: only {compared} of {gdal_valid} nodes compared"
        );
    }
}

#[test]
fn a_cog_window_is_read_by_range_without_the_whole_file() {
    let bytes = std::fs::read(glider_testdata::committed("formats/geotiff-derived/gom_cog.tif")).unwrap();
    let total = bytes.len() as u64;
    let counting = Arc::new(CountingSource::new(Arc::new(BytesSource::new(bytes))));
    let src: Source = counting.clone();
    let gt = GeoTiff::open("gom_cog.tif", src, Limits::default()).unwrap();
    let after_open = counting.bytes_read();
    // A mission box of about 2 x 1.5 degrees near the Mississippi delta.
    let bbox = glider_core::foundation::geo::BoundingBox::new(-89.5, 28.5, -87.5, 30.0).unwrap();
    let b = import_geotiff_bathymetry(
        &gt,
        Target::Native {
            bbox: Some(bbox),
            resolution_deg: None,
        },
        &Overrides::default(),
        "",
    )
    .unwrap();
    assert!(b.bathymetry.depth_m.geometry.lon.len >= 24);
    // The import hashes the whole file for provenance; the pixels come from one tile.
    let window_bytes = counting.bytes_read() - after_open - total;
    assert!(
        window_bytes * 4 < total,
        "read {window_bytes} of {total} bytes for the window"
    );
    // Asking for ~0.17 degree pixels picks the first overview; 0.5 degrees the coarsest.
    assert_eq!(gt.level_for_resolution(0.1), 0);
    assert_eq!(gt.level_for_resolution(0.17), 1);
    assert_eq!(gt.level_for_resolution(0.5), 2);
    let coarse = import_geotiff_bathymetry(
        &gt,
        Target::Native {
            bbox: Some(bbox),
            resolution_deg: Some(0.5),
        },
        &Overrides::default(),
        "",
    )
    .unwrap();
    assert!((coarse.bathymetry.depth_m.geometry.lon.step - 4.0 * b.bathymetry.depth_m.geometry.lon.step).abs() < 1e-3);
    assert!(counting.requests() > 2 && counting.len() == total);
}
