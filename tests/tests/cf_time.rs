//! CF time units and calendars decode as cftime decodes them (known answers in
//! tests/data/formats/oracle/cf_time.json, from scripts/oracles/time_oracle.py).

use glider_formats::cf::TimeUnits;
use serde_json::Value;

#[test]
fn time_units_and_calendars_agree_with_cftime() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/formats/oracle/cf_time.json");
    let oracle: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let cases = oracle["cases"].as_array().unwrap();
    assert!(cases.len() >= 40);
    let mut refused = 0;
    for c in cases {
        let units = c["units"].as_str().unwrap();
        let calendar = c["calendar"].as_str().unwrap();
        let value = c["value"].as_f64().unwrap();
        let t = TimeUnits::parse(units, Some(calendar)).unwrap_or_else(|e| panic!("{units} ({calendar}): {e}"));
        let d = t.to_date(value).unwrap();
        let micros = (d.seconds * 1e6).round() as i64;
        let ours = format!(
            "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:06}",
            d.year,
            d.month,
            d.day,
            micros / 3_600_000_000,
            micros / 60_000_000 % 60,
            micros / 1_000_000 % 60,
            micros % 1_000_000
        );
        assert_eq!(ours, c["date"].as_str().unwrap(), "{value} {units} ({calendar})");
        match c["unix"].as_f64() {
            Some(expected) => {
                let got = t.to_unix_s(value).unwrap();
                assert!(
                    (got - expected).abs() < 1e-3,
                    "{value} {units} ({calendar}): {got} vs {expected}"
                );
            }
            None => {
                let e = t.to_unix_s(value).unwrap_err();
                assert!(e.contains(&c["date"].as_str().unwrap()[..10]), "{e}");
                refused += 1;
            }
        }
    }
    assert_eq!(refused, 2, "the two dates the real calendar lacks");
}
