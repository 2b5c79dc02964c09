//! Conventions and bad input on small files written for the purpose (netcdf-writer):
//! axes found by units alone, GEBCO's positive-up relief, 0..360 longitudes read west of
//! Greenwich, windows across the seam of a global grid and across the antimeridian,
//! descending latitude, packed shorts, depth-positive-down relief, model calendars and
//! speed units; and the typed errors for non-monotonic, duplicated, missing and all-fill
//! coordinates and data, unknown variables and reads over the cell limit.

use glider_core::foundation::geo::BoundingBox;
use glider_formats::import::bathymetry::import_bathymetry;
use glider_formats::import::currents::import_currents;
use glider_formats::import::request::ImportRequest;
use glider_formats::import::{Convention, Overrides};
use glider_formats::netcdf::NetCdf;
use glider_formats::{ConventionError, Limits, NetCdfError};
use netcdf_writer::{NcAttrValue, NcFileBuilder, NcWriteOptions};

fn text(s: &str) -> NcAttrValue {
    NcAttrValue::Chars(s.to_owned())
}

/// A relief file: `lons` × `lats` with coordinate names and attributes, and values
/// f(lon, lat).
struct Relief<'a> {
    lon_name: &'a str,
    lat_name: &'a str,
    lon_units: Option<&'a str>,
    lat_units: Option<&'a str>,
    var: &'a str,
    var_attrs: Vec<(&'a str, NcAttrValue)>,
    lons: Vec<f64>,
    lats: Vec<f64>,
    f: fn(f64, f64) -> f64,
    packed: bool,
}

impl Relief<'_> {
    fn bytes(&self) -> Vec<u8> {
        let mut b = NcFileBuilder::new();
        let y = b.add_dimension(self.lat_name, self.lats.len() as u64).unwrap();
        let x = b.add_dimension(self.lon_name, self.lons.len() as u64).unwrap();
        let lon = b.add_variable::<f64>(self.lon_name, &[x]).unwrap();
        let lat = b.add_variable::<f64>(self.lat_name, &[y]).unwrap();
        if let Some(u) = self.lon_units {
            b.add_variable_attribute(lon, "units", text(u)).unwrap();
        }
        if let Some(u) = self.lat_units {
            b.add_variable_attribute(lat, "units", text(u)).unwrap();
        }
        b.write_variable(lon, &self.lons).unwrap();
        b.write_variable(lat, &self.lats).unwrap();
        let values: Vec<f64> = self
            .lats
            .iter()
            .flat_map(|&la| self.lons.iter().map(move |&lo| (la, lo)))
            .map(|(la, lo)| (self.f)(lo, la))
            .collect();
        if self.packed {
            let v = b.add_variable::<i16>(self.var, &[y, x]).unwrap();
            b.add_variable_attribute(v, "scale_factor", NcAttrValue::Doubles(vec![0.5]))
                .unwrap();
            b.add_variable_attribute(v, "add_offset", NcAttrValue::Doubles(vec![-1000.0]))
                .unwrap();
            b.add_variable_attribute(v, "_FillValue", NcAttrValue::Shorts(vec![-32768]))
                .unwrap();
            for (k, val) in &self.var_attrs {
                b.add_variable_attribute(v, *k, val.clone()).unwrap();
            }
            let raw: Vec<i16> = values
                .iter()
                .map(|&x| {
                    if x.is_nan() {
                        -32768
                    } else {
                        ((x + 1000.0) / 0.5).round() as i16
                    }
                })
                .collect();
            b.write_variable(v, &raw).unwrap();
        } else {
            let v = b.add_variable::<f32>(self.var, &[y, x]).unwrap();
            for (k, val) in &self.var_attrs {
                b.add_variable_attribute(v, *k, val.clone()).unwrap();
            }
            b.write_variable(v, &values.iter().map(|&x| x as f32).collect::<Vec<_>>())
                .unwrap();
        }
        b.to_vec(NcWriteOptions::classic()).unwrap().1
    }
}

fn relief(lons: Vec<f64>, lats: Vec<f64>, f: fn(f64, f64) -> f64) -> Relief<'static> {
    Relief {
        lon_name: "lon",
        lat_name: "lat",
        lon_units: Some("degrees_east"),
        lat_units: Some("degrees_north"),
        var: "elevation",
        var_attrs: vec![("units", text("m")), ("positive", text("up"))],
        lons,
        lats,
        f,
        packed: false,
    }
}

fn range(start: f64, step: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| start + i as f64 * step).collect()
}

fn open(name: &str, bytes: Vec<u8>) -> NetCdf {
    NetCdf::from_bytes(name, bytes, Limits::default()).unwrap()
}

/// Smooth across every seam: depends on longitude only through its cosine and sine.
fn wave(lon: f64, lat: f64) -> f64 {
    -1000.0 - 200.0 * lon.to_radians().cos() - 100.0 * lon.to_radians().sin() - lat
}

#[test]
fn axes_found_by_units_alone_are_used_and_reported() {
    let mut r = relief(range(-98.0, 0.5, 20), range(18.0, 0.5, 10), |lo, la| -lo - la);
    r.lon_name = "XAXLEVITR";
    r.lat_name = "YAXLEVITR";
    r.var = "ROSE";
    let b = import_bathymetry(&open("ferret.nc", r.bytes()), None, &Overrides::default(), "").unwrap();
    let reasons: Vec<&str> = b.detected.choices.iter().map(|c| c.reason.as_str()).collect();
    assert!(
        reasons.contains(&"units degrees_east") && reasons.contains(&"units degrees_north"),
        "{reasons:?}"
    );
    assert_eq!(b.detected.choices[0].chosen, "ROSE");
    let g = &b.bathymetry.depth_m;
    // Height -lon-lat positive up is depth lon+lat.
    assert_eq!(g.at(3, 2), (-98.0 + 1.5 + 18.0 + 1.0) as f32);
}

#[test]
fn a_0_to_360_file_reads_west_of_greenwich_in_minus_180_to_180() {
    let r = relief(range(260.0, 0.25, 80), range(20.0, 0.25, 20), wave);
    let nc = open("east360.nc", r.bytes());
    let bbox = BoundingBox::new(-95.0, 22.0, -90.0, 24.0).unwrap();
    let b = import_bathymetry(&nc, Some(&bbox), &Overrides::default(), "").unwrap();
    let g = &b.bathymetry.depth_m;
    assert!(
        g.geometry.lon.start < -95.0 && g.geometry.lon.end() > -90.0,
        "{:?}",
        g.geometry.lon
    );
    for i in 0..g.geometry.lon.len {
        let lon = g.geometry.lon.value(i);
        assert!(
            (f64::from(g.at(i, 3)) + wave(lon, g.geometry.lat.value(3))).abs() < 1e-3,
            "lon {lon}"
        );
    }
    let glider_core::foundation::provenance::Provenance::Source { conversions, .. } = &b.bathymetry.provenance else {
        panic!()
    };
    assert!(
        conversions.iter().any(|c| c.contains("shifted by -360")),
        "{conversions:?}"
    );
}

#[test]
fn windows_across_the_seam_of_a_global_grid_and_across_the_antimeridian_are_continuous() {
    for (lons, bbox) in [
        (range(0.0, 1.0, 360), BoundingBox::new(-5.0, 10.0, 5.0, 20.0).unwrap()),
        (
            range(-180.0, 1.0, 360),
            BoundingBox::new(170.0, 10.0, 190.0, 20.0).unwrap(),
        ),
    ] {
        let first = lons[0];
        let nc = open("global.nc", relief(lons, range(0.0, 1.0, 40), wave).bytes());
        let b = import_bathymetry(&nc, Some(&bbox), &Overrides::default(), "").unwrap();
        let g = &b.bathymetry.depth_m;
        assert!(
            g.geometry.lon.start <= bbox.west_deg && g.geometry.lon.end() >= bbox.east_deg,
            "{first}: {:?}",
            g.geometry.lon
        );
        for i in 0..g.geometry.lon.len {
            let (lon, lat) = (g.geometry.lon.value(i), g.geometry.lat.value(2));
            assert!(
                (f64::from(g.at(i, 2)) + wave(lon, lat)).abs() < 1e-3,
                "{first}: lon {lon}"
            );
        }
    }
}

#[test]
fn descending_latitude_packed_shorts_and_depth_positive_down_decode() {
    let mut r = relief(range(-90.0, 0.1, 30), range(30.0, -0.1, 20), |lo, la| {
        if lo > -88.0 { f64::NAN } else { 500.0 + lo + la }
    });
    r.packed = true;
    r.var = "depth";
    r.var_attrs = vec![
        ("units", text("m")),
        ("standard_name", text("sea_floor_depth_below_sea_level")),
    ];
    let b = import_bathymetry(&open("packed.nc", r.bytes()), None, &Overrides::default(), "").unwrap();
    let g = &b.bathymetry.depth_m;
    assert!((g.geometry.lat.start - 28.1).abs() < 1e-9, "south to north");
    let expected = 500.0 + g.geometry.lon.value(4) + g.geometry.lat.value(5);
    assert!(
        (f64::from(g.at(4, 5)) - expected).abs() <= 0.25 + 1e-6,
        "packed to half a metre"
    );
    assert!(g.at(25, 5).is_nan(), "fill is missing");
    assert!(
        b.detected
            .choices
            .iter()
            .any(|c| c.role == "positive" && c.chosen == "down")
    );
}

#[test]
fn bad_coordinates_and_data_get_typed_errors_that_name_them() {
    let check = |lons: Vec<f64>, lats: Vec<f64>, f: fn(f64, f64) -> f64, needle: &str| {
        let e = import_bathymetry(
            &open("bad.nc", relief(lons, lats, f).bytes()),
            None,
            &Overrides::default(),
            "",
        )
        .unwrap_err();
        assert!(e.to_string().contains(needle), "{e}");
        e
    };
    let mut lons = range(0.0, 1.0, 10);
    lons.swap(4, 5);
    assert!(matches!(
        check(lons, range(0.0, 1.0, 5), wave, "direction changes at value 5"),
        ConventionError::NonMonotonic { .. }
    ));
    let mut lats = range(0.0, 1.0, 5);
    lats[3] = lats[2];
    assert!(matches!(
        check(range(0.0, 1.0, 10), lats, wave, "both 2"),
        ConventionError::NonMonotonic { .. }
    ));
    let mut lons = range(0.0, 1.0, 10);
    lons[6] += 0.4;
    assert!(matches!(
        check(lons, range(0.0, 1.0, 5), wave, "not evenly spaced"),
        ConventionError::Irregular { .. }
    ));
    assert!(matches!(
        check(
            range(0.0, 1.0, 10),
            range(0.0, 1.0, 5),
            |_, _| f64::NAN,
            "no valid values"
        ),
        ConventionError::AllFill { .. }
    ));
    // No coordinate variables at all: the dimensions are bare.
    let mut r = relief(range(0.0, 1.0, 10), range(0.0, 1.0, 5), wave);
    (r.lon_name, r.lat_name, r.lon_units, r.lat_units) = ("i", "j", None, None);
    let e = import_bathymetry(&open("bare.nc", r.bytes()), None, &Overrides::default(), "").unwrap_err();
    assert!(
        e.to_string().contains("relief or depth variable") || e.to_string().contains("latitude"),
        "{e}"
    );
    // An unknown variable names what the file has.
    let ov = Overrides {
        variable: Some("salinity".into()),
        ..Overrides::default()
    };
    let e = import_bathymetry(
        &open("g.nc", relief(range(0.0, 1.0, 10), range(0.0, 1.0, 5), wave).bytes()),
        None,
        &ov,
        "",
    )
    .unwrap_err();
    assert!(
        matches!(e, ConventionError::NetCdf(NetCdfError::UnknownVariable { .. }))
            && e.to_string().contains("elevation"),
        "{e}"
    );
    // Over the cell limit: refused before the read allocates.
    let nc = NetCdf::from_bytes(
        "g.nc",
        relief(range(0.0, 1.0, 100), range(0.0, 1.0, 50), wave).bytes(),
        Limits { max_cells: 1000 },
    )
    .unwrap();
    let e = import_bathymetry(&nc, None, &Overrides::default(), "").unwrap_err();
    assert!(
        matches!(
            e,
            ConventionError::NetCdf(NetCdfError::TooLarge {
                cells: 5000,
                limit: 1000,
                ..
            })
        ),
        "{e}"
    );
}

/// A (time, depth, lat, lon) current with the given time units/calendar, depth axis
/// attributes and speed units.
fn current_file(
    time_units: Option<&str>,
    calendar: Option<&str>,
    positive: &str,
    depths: &[f64],
    speed_units: &str,
) -> Vec<u8> {
    let mut b = NcFileBuilder::new();
    let (t, z, y, x) = (
        b.add_dimension("time", 3).unwrap(),
        b.add_dimension("depth", depths.len() as u64).unwrap(),
        b.add_dimension("lat", 4).unwrap(),
        b.add_dimension("lon", 5).unwrap(),
    );
    let tv = b.add_variable::<f64>("time", &[t]).unwrap();
    if let Some(u) = time_units {
        b.add_variable_attribute(tv, "units", text(u)).unwrap();
    }
    if let Some(c) = calendar {
        b.add_variable_attribute(tv, "calendar", text(c)).unwrap();
    }
    b.write_variable(tv, &[0.0, 1.0, 2.0]).unwrap();
    let zv = b.add_variable::<f64>("depth", &[z]).unwrap();
    b.add_variable_attribute(zv, "units", text("m")).unwrap();
    b.add_variable_attribute(zv, "positive", text(positive)).unwrap();
    b.write_variable(zv, depths).unwrap();
    for (name, n, u) in [("lat", y, "degrees_north"), ("lon", x, "degrees_east")] {
        let v = b.add_variable::<f64>(name, &[n]).unwrap();
        b.add_variable_attribute(v, "units", text(u)).unwrap();
        b.write_variable(
            v,
            &range(
                if name == "lat" { 10.0 } else { -80.0 },
                0.5,
                if name == "lat" { 4 } else { 5 },
            ),
        )
        .unwrap();
    }
    for (name, sn) in [
        ("uo", "eastward_sea_water_velocity"),
        ("vo", "northward_sea_water_velocity"),
    ] {
        let v = b.add_variable::<f32>(name, &[t, z, y, x]).unwrap();
        b.add_variable_attribute(v, "units", text(speed_units)).unwrap();
        b.add_variable_attribute(v, "standard_name", text(sn)).unwrap();
        let vals: Vec<f32> = (0..3 * depths.len() * 20)
            .map(|k| ((k / 20) % depths.len()) as f32 * 10.0)
            .collect();
        b.write_variable(v, &vals).unwrap();
    }
    b.to_vec(NcWriteOptions::classic()).unwrap().1
}

#[test]
fn model_calendars_height_axes_and_speed_units_convert() {
    let epoch = glider_core::vehicle::mission::parse_utc("2001-02-01T00:00:00Z").unwrap();
    // 360_day: day 1 after 2001-02-01 is 2001-02-02.
    let bytes = current_file(
        Some("days since 2001-02-01"),
        Some("360_day"),
        "up",
        &[0.0, -10.0, -50.0],
        "cm/s",
    );
    let c = import_currents(
        &open("model.nc", bytes),
        &ImportRequest::whole(epoch),
        &Overrides::default(),
    )
    .unwrap();
    assert_eq!(c.detected.convention, Convention::Copernicus);
    assert_eq!(c.current.axes.time_s.values, vec![0.0, 86_400.0, 172_800.0]);
    assert_eq!(c.current.axes.depth_m.values, vec![0.0, 10.0, 50.0]);
    // Level k holds 10·k cm/s in the file: 0.1·k m/s here.
    assert!((c.current.u_mps[c.current.axes.index(1, 2, 1, 1)] - 0.2).abs() < 1e-6);
    // A time axis without units names what to supply.
    let e = import_currents(
        &open("nounits.nc", current_file(None, None, "down", &[0.0, 10.0], "m/s")),
        &ImportRequest::whole(epoch),
        &Overrides::default(),
    )
    .unwrap_err();
    assert!(
        matches!(e, ConventionError::Time { .. }) && e.to_string().contains("time_units"),
        "{e}"
    );
    // Speeds in degrees Celsius are not speeds.
    let e = import_currents(
        &open(
            "degc.nc",
            current_file(Some("hours since 2001-02-01"), None, "down", &[0.0, 10.0], "degC"),
        ),
        &ImportRequest::whole(epoch),
        &Overrides::default(),
    )
    .unwrap_err();
    assert!(
        matches!(e, ConventionError::Units { .. }) && e.to_string().contains("degC"),
        "{e}"
    );
}
