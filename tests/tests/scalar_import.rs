//! Scalar environment fields through the importer shared with currents: a real RTOFS
//! variable read as a scalar gives exactly the values the (oracle-checked) current importer
//! reads; units convert or are refused by name; curvilinear model fields are refused.
//! The files come from ../shared/data (glider_testdata), skipped with a message if absent.

use glider_formats::Limits;
use glider_formats::import::Overrides;
use glider_formats::import::currents::import_currents;
use glider_formats::import::request::ImportRequest;
use glider_formats::import::scalar::import_scalar;
use glider_formats::netcdf::NetCdf;

fn open(name: &str) -> Option<NetCdf> {
    glider_testdata::corpus(name).map(|p| NetCdf::open_path(&p, Limits::default()).unwrap())
}

#[test]
fn a_real_rtofs_variable_reads_as_a_scalar_exactly_as_the_current_importer_reads_it() {
    let nc = glider_testdata::or_skip!(open("currents/wa_RTOFS_global.nc"));
    let req = ImportRequest {
        missing_as_zero: false,
        ..ImportRequest::whole(0)
    };
    let ov = Overrides {
        variable: Some("water_u".into()),
        ..Overrides::default()
    };
    let s = import_scalar(&nc, &req, &ov, None).unwrap();
    let c = import_currents(&nc, &req, &Overrides::default()).unwrap().current;
    assert_eq!(s.field.axes, c.axes);
    assert_eq!(s.units, "m/s");
    let same = s
        .field
        .values
        .iter()
        .zip(&c.u_mps)
        .all(|(a, b)| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()));
    assert!(same, "scalar and current paths agree value for value");
    // m/s is not a temperature: asking for degC is refused with the units found.
    let err = import_scalar(&nc, &req, &ov, Some("degC")).unwrap_err().to_string();
    assert!(err.contains("water_u") && err.contains("m/s"), "{err}");
}

#[test]
fn a_temperature_on_a_croco_grid_is_refused_by_name() {
    let nc = glider_testdata::or_skip!(open("currents/opendrift_croco_his.nc"));
    let ov = Overrides {
        variable: Some("temp".into()),
        time_units: Some("seconds since 2000-01-01".into()),
        ..Overrides::default()
    };
    let err = import_scalar(&nc, &ImportRequest::whole(0), &ov, Some("degC"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("ROMS/CROCO staggered grid"), "{err}");
}
