//! Plans from outside: the native `plan.json`, a GeoJSON LineString (or a
//! FeatureCollection of them, one per glider), or a CSV of waypoints — the way manual
//! routes and external classical or learned planners hand their decisions to the range.
//!
//! GeoJSON: each LineString feature is one glider's route, coordinates `[lon, lat]` in
//! order; `properties` may set `glider_id`, `acceptance_radius_m`, `dwell_s` (a number for
//! every waypoint, or an array with one per waypoint), `planner` and `version`.
//!
//! CSV: a header naming the longitude and latitude columns and optionally the glider,
//! acceptance radius and dwell; one row per waypoint, in visiting order. Column names are
//! matched in any case, quoted or not, in the spellings other tools write ([`COLUMNS`]):
//! `lon_deg`/`lat_deg`, `lon`/`lat`, `longitude`/`latitude`, `lng`, …
//!
//! A header cell a letter or two from one of those (`dwel_s`) is refused as a misspelling,
//! and so is a row with values past the header's columns or without a position; other
//! columns (a name, a time) are ignored. Parsing checks structure and finiteness; [`glider_core::vehicle::plan::FleetPlan::validate`]
//! then checks the plan against the episode (on the grid, in open water).

use glider_core::vehicle::mission::WaypointDefaults;
use glider_core::vehicle::plan::{FleetPlan, Plan, PlanProvenance, Waypoint, WaypointInput};
use serde_json::Value;

use crate::FormatError;
use glider_core::foundation::canonical::sha256_hex;

fn bad(file: &str, reason: impl Into<String>) -> FormatError {
    FormatError::Plan {
        file: file.to_owned(),
        reason: reason.into(),
    }
}

fn provenance(planner: &str, version: &str, file: &str, bytes: &[u8]) -> PlanProvenance {
    PlanProvenance {
        planner: planner.to_owned(),
        version: version.to_owned(),
        seed: 0,
        params: serde_json::json!({ "source": file, "sha256": sha256_hex(bytes) }),
    }
}

fn finite(file: &str, what: &str, v: f64) -> Result<f64, FormatError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(bad(file, format!("{what} is not a finite number")))
    }
}

/// Reads a plan by its file name's extension: `.json` (native, or GeoJSON by its `type`),
/// `.geojson`, or `.csv`. Waypoints without their own acceptance radius or dwell take
/// `defaults`; routes without a glider id go to `default_glider`.
pub fn read_plan(
    file: &str,
    bytes: &[u8],
    default_glider: &str,
    defaults: &WaypointDefaults,
) -> Result<FleetPlan, FormatError> {
    let text = core::str::from_utf8(bytes).map_err(|_| bad(file, "is not UTF-8 text"))?;
    let lower = file.to_ascii_lowercase();
    if lower.ends_with(".geojson") {
        read_geojson(file, text, default_glider, defaults)
    } else if lower.ends_with(".csv") {
        read_csv(file, text, default_glider, defaults)
    } else if lower.ends_with(".json") {
        // Tools save GeoJSON as `.json` too: its `type` member tells it from a plan.json.
        let mut value: Value = serde_json::from_str(text).map_err(|e| bad(file, format!("is not JSON: {e}")))?;
        match value.get("type").and_then(Value::as_str) {
            Some("LineString" | "Feature" | "FeatureCollection") => {
                geojson_plans(file, &value, bytes, default_glider, defaults)
            }
            // An outside planner's `plan` answer, saved as it was given.
            Some("plan") => {
                value.as_object_mut().map(|o| o.remove("type"));
                read_plan_json(file, value, bytes, default_glider, defaults)
            }
            Some(other) => Err(bad(
                file,
                format!(
                    "has type `{other}`: neither a plan (`plans`, or a `plan` answer) nor GeoJSON (a LineString, Feature or FeatureCollection)"
                ),
            )),
            None => read_plan_json(file, value, bytes, default_glider, defaults),
        }
    } else {
        Err(bad(file, "has no recognised extension (.json, .geojson, .csv)"))
    }
}

/// A `plan.json` as a person or another tool writes one: each waypoint's radius and dwell,
/// each plan's glider and provenance may be left out (the defaults, the first glider, the
/// file as an import), as in an outside planner's `plans` answer; a member the plan does
/// not have is refused, not ignored. A run's own plan.json reads back unchanged.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct LooseFleet {
    plans: Vec<LoosePlan>,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct LoosePlan {
    glider_id: Option<String>,
    waypoints: Vec<WaypointInput>,
    provenance: Option<PlanProvenance>,
}

fn read_plan_json(
    file: &str,
    value: Value,
    bytes: &[u8],
    default_glider: &str,
    defaults: &WaypointDefaults,
) -> Result<FleetPlan, FormatError> {
    let loose: LooseFleet = serde_json::from_value(value).map_err(|e| bad(file, format!("is not a plan.json: {e}")))?;
    let plans = loose
        .plans
        .into_iter()
        .map(|p| Plan {
            glider_id: p.glider_id.unwrap_or_else(|| default_glider.to_owned()),
            waypoints: p.waypoints.into_iter().map(|w| w.with_defaults(defaults)).collect(),
            provenance: p.provenance.unwrap_or_else(|| provenance("imported", "1", file, bytes)),
        })
        .collect();
    Ok(FleetPlan { plans })
}

/// Reads GeoJSON LineStrings as plans.
pub fn read_geojson(
    file: &str,
    text: &str,
    default_glider: &str,
    defaults: &WaypointDefaults,
) -> Result<FleetPlan, FormatError> {
    let root: Value = serde_json::from_str(text).map_err(|e| bad(file, format!("is not JSON: {e}")))?;
    geojson_plans(file, &root, text.as_bytes(), default_glider, defaults)
}

/// [`read_geojson`] of the parsed document `root`, whose file's bytes are `bytes`.
fn geojson_plans(
    file: &str,
    root: &Value,
    bytes: &[u8],
    default_glider: &str,
    defaults: &WaypointDefaults,
) -> Result<FleetPlan, FormatError> {
    let features: Vec<&Value> = match root.get("type").and_then(Value::as_str) {
        Some("FeatureCollection") => root
            .get("features")
            .and_then(Value::as_array)
            .map(|a| a.iter().collect())
            .unwrap_or_default(),
        Some("Feature") => vec![root],
        Some("LineString") => vec![root],
        other => {
            return Err(bad(
                file,
                match other {
                    Some(t) => format!("GeoJSON type `{t}` is not a LineString, Feature or FeatureCollection"),
                    None => "is GeoJSON without a `type` (a LineString, Feature or FeatureCollection)".to_owned(),
                },
            ));
        }
    };
    let mut plans = Vec::new();
    for (k, f) in features.iter().enumerate() {
        let geometry = if f.get("type").and_then(Value::as_str) == Some("LineString") {
            *f
        } else {
            f.get("geometry").unwrap_or(&Value::Null)
        };
        if geometry.get("type").and_then(Value::as_str) != Some("LineString") {
            return Err(bad(file, format!("feature {k} is not a LineString")));
        }
        let props = f.get("properties").unwrap_or(&Value::Null);
        let coords = geometry
            .get("coordinates")
            .and_then(Value::as_array)
            .ok_or_else(|| bad(file, format!("feature {k} has no coordinates")))?;
        let number = |v: &Value, what: &str| {
            v.as_f64()
                .ok_or_else(|| bad(file, format!("feature {k}: {what} is not a number")))
        };
        let per = |name: &str, i: usize, default: f64| -> Result<f64, FormatError> {
            match props.get(name) {
                None | Some(Value::Null) => Ok(default),
                Some(Value::Array(a)) => a.get(i).map_or(Ok(default), |v| number(v, name)),
                Some(v) => number(v, name),
            }
        };
        let mut waypoints = Vec::with_capacity(coords.len());
        for (i, c) in coords.iter().enumerate() {
            let pair = c
                .as_array()
                .filter(|a| a.len() >= 2)
                .ok_or_else(|| bad(file, format!("feature {k}, vertex {i} is not [lon, lat]")))?;
            let (lon_name, lat_name) = (format!("vertex {i} longitude"), format!("vertex {i} latitude"));
            let lon = finite(file, &format!("feature {k}, {lon_name}"), number(&pair[0], &lon_name)?)?;
            let lat = finite(file, &format!("feature {k}, {lat_name}"), number(&pair[1], &lat_name)?)?;
            waypoints.push(Waypoint {
                lon_deg: lon,
                lat_deg: lat,
                acceptance_radius_m: per("acceptance_radius_m", i, defaults.acceptance_radius_m)?,
                dwell_s: per("dwell_s", i, defaults.dwell_s)?,
            });
        }
        let text_prop =
            |name: &str, default: &str| props.get(name).and_then(Value::as_str).unwrap_or(default).to_owned();
        plans.push(Plan {
            glider_id: text_prop("glider_id", default_glider),
            waypoints,
            provenance: provenance(
                &text_prop("planner", "imported"),
                &text_prop("version", "1"),
                file,
                bytes,
            ),
        });
    }
    if plans.is_empty() {
        return Err(bad(file, "has no LineString features"));
    }
    Ok(FleetPlan { plans })
}

/// The CSV columns a plan is read from, each with the spellings accepted (compared in
/// lower case): the range's own name first.
pub const COLUMNS: [(&str, &[&str]); 5] = [
    (
        "lon_deg",
        &["lon_deg", "lon", "longitude", "long", "lng", "longitude_deg", "lon_dd"],
    ),
    ("lat_deg", &["lat_deg", "lat", "latitude", "latitude_deg", "lat_dd"]),
    ("glider_id", &["glider_id", "glider", "vehicle", "platform"]),
    (
        "acceptance_radius_m",
        &["acceptance_radius_m", "radius_m", "radius", "acceptance_radius"],
    ),
    ("dwell_s", &["dwell_s", "dwell", "loiter_s"]),
];

/// The CSV header's cell for a column: lower case, without quotes, spaces or a BOM.
fn column_name(cell: &str) -> String {
    cell.trim_start_matches('\u{feff}')
        .trim()
        .trim_matches('"')
        .trim()
        .to_lowercase()
}

/// Reads a CSV of waypoints as plans (one per glider id, in first-appearance order).
pub fn read_csv(
    file: &str,
    text: &str,
    default_glider: &str,
    defaults: &WaypointDefaults,
) -> Result<FleetPlan, FormatError> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or_else(|| bad(file, "is empty"))?;
    let columns: Vec<String> = header.split(',').map(column_name).collect();
    let col = |name: &str| {
        let (_, spellings) = COLUMNS.iter().find(|(n, _)| *n == name)?;
        spellings.iter().find_map(|s| columns.iter().position(|c| c == s))
    };
    let (Some(lon), Some(lat)) = (col("lon_deg"), col("lat_deg")) else {
        let names = |k: usize| COLUMNS[k].1.join(", ");
        return Err(bad(
            file,
            format!(
                "header `{header}` needs a longitude and a latitude column (longitude: {}; latitude: {}; any case)",
                names(0),
                names(1)
            ),
        ));
    };
    // Other tools' columns (a name, a time) are left alone; one a letter or two from a
    // column the plan reads is a misspelling that would drop its values, so it is refused.
    for c in &columns {
        let near = COLUMNS
            .iter()
            .flat_map(|(name, spellings)| spellings.iter().map(move |s| (*name, *s)))
            .find(|(_, s)| c != s && strsim::levenshtein(c, s) <= if s.len() >= 7 { 2 } else { 1 });
        if let Some((name, s)) = near
            && !COLUMNS.iter().any(|(_, spellings)| spellings.contains(&c.as_str()))
        {
            return Err(bad(
                file,
                format!("column `{c}` is not one the plan reads: did you mean `{s}` ({name})?"),
            ));
        }
    }
    let (glider, radius, dwell) = (col("glider_id"), col("acceptance_radius_m"), col("dwell_s"));
    let mut plans: Vec<Plan> = Vec::new();
    for (n, line) in lines {
        let fields: Vec<&str> = line.split(',').map(|f| f.trim().trim_matches('"').trim()).collect();
        // A value past the header's columns belongs to no column: the row is misread.
        if fields.len() > columns.len() && fields[columns.len()..].iter().any(|f| !f.is_empty()) {
            return Err(bad(
                file,
                format!(
                    "line {} has {} values under a header of {} columns",
                    n + 1,
                    fields.len(),
                    columns.len()
                ),
            ));
        }
        for (c, name) in [(lon, "longitude"), (lat, "latitude")] {
            if fields.get(c).is_none_or(|v| v.is_empty()) {
                return Err(bad(
                    file,
                    format!("line {} has no {name} (column `{}`)", n + 1, columns[c]),
                ));
            }
        }
        let at = |c: Option<usize>, name: &str, default: f64| -> Result<f64, FormatError> {
            match c.and_then(|c| fields.get(c)) {
                None | Some(&"") => Ok(default),
                Some(v) => finite(
                    file,
                    &format!("line {}, {name}", n + 1),
                    v.parse()
                        .map_err(|_| bad(file, format!("line {}: {name} `{v}` is not a number", n + 1)))?,
                ),
            }
        };
        let waypoint = Waypoint {
            lon_deg: at(Some(lon), "lon_deg", f64::NAN)?,
            lat_deg: at(Some(lat), "lat_deg", f64::NAN)?,
            acceptance_radius_m: at(radius, "acceptance_radius_m", defaults.acceptance_radius_m)?,
            dwell_s: at(dwell, "dwell_s", defaults.dwell_s)?,
        };
        let id = glider
            .and_then(|c| fields.get(c))
            .filter(|v| !v.is_empty())
            .copied()
            .unwrap_or(default_glider);
        match plans.iter_mut().find(|p| p.glider_id == id) {
            Some(p) => p.waypoints.push(waypoint),
            None => plans.push(Plan {
                glider_id: id.to_owned(),
                waypoints: vec![waypoint],
                provenance: provenance("imported", "1", file, text.as_bytes()),
            }),
        }
    }
    if plans.is_empty() {
        return Err(bad(file, "has a header but no waypoints"));
    }
    Ok(FleetPlan { plans })
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: WaypointDefaults = WaypointDefaults {
        acceptance_radius_m: 500.0,
        dwell_s: 0.0,
    };

    #[test]
    fn geojson_linestring_becomes_a_plan_with_per_waypoint_dwell() {
        let text = r#"{"type":"Feature","properties":{"planner":"rl-policy","version":"0.3","dwell_s":[0,1800,0]},
            "geometry":{"type":"LineString","coordinates":[[-87.25,29.93],[-87.4,29.7],[-87.63,29.35]]}}"#;
        let p = read_plan("route.geojson", text.as_bytes(), "g1", &D).unwrap();
        let plan = &p.plans[0];
        assert_eq!((plan.glider_id.as_str(), plan.waypoints.len()), ("g1", 3));
        assert_eq!(plan.waypoints[1].dwell_s, 1800.0);
        assert_eq!(plan.waypoints[2].acceptance_radius_m, 500.0);
        assert_eq!(plan.provenance.planner, "rl-policy");
        assert!(
            plan.provenance.params["sha256"]
                .as_str()
                .unwrap()
                .starts_with("sha256:")
        );
    }

    #[test]
    fn csv_rows_group_by_glider_in_order() {
        let text = "glider_id,lon_deg,lat_deg,dwell_s\ng1,-87.25,29.93,\ng2,-87.3,29.9,\ng1,-87.63,29.35,600\n";
        let p = read_plan("plan.csv", text.as_bytes(), "g1", &D).unwrap();
        assert_eq!(p.plans.len(), 2);
        assert_eq!(p.plans[0].waypoints.len(), 2);
        assert_eq!(p.plans[0].waypoints[1].dwell_s, 600.0);
    }

    #[test]
    fn other_tools_column_spellings_are_read() {
        let ours = read_plan("plan.csv", b"lon_deg,lat_deg\n-87.25,29.93\n-87.63,29.35\n", "g1", &D).unwrap();
        for text in [
            "lon,lat\n-87.25,29.93\n-87.63,29.35\n",
            "Latitude,Longitude\n29.93,-87.25\n29.35,-87.63\n",
            "\u{feff}\"LAT\",\"LNG\"\n\"29.93\",\"-87.25\"\n29.35,-87.63\n",
            "name,longitude_deg,latitude_deg,Dwell\nA,-87.25,29.93,\nB,-87.63,29.35,\n",
        ] {
            let p = read_plan("plan.csv", text.as_bytes(), "g1", &D).unwrap();
            assert_eq!(p.plans[0].waypoints, ours.plans[0].waypoints, "{text}");
        }
        let p = read_plan("plan.csv", b"Glider,LON,LAT,Radius_m\ng7,-87.25,29.93,250\n", "g1", &D).unwrap();
        assert_eq!(
            (
                p.plans[0].glider_id.as_str(),
                p.plans[0].waypoints[0].acceptance_radius_m
            ),
            ("g7", 250.0)
        );
    }

    #[test]
    fn bad_plans_say_where() {
        let e = read_plan("plan.csv", b"x,y\n1,2\n", "g1", &D).unwrap_err();
        assert!(e.to_string().contains("longitude: lon_deg, lon, longitude"), "{e}");
        let e = read_plan("plan.csv", b"lon_deg,lat_deg\n-87.2,north\n", "g1", &D).unwrap_err();
        assert!(
            e.to_string().contains("line 2") && e.to_string().contains("north"),
            "{e}"
        );
        let e = read_plan("r.geojson", br#"{"type":"Point","coordinates":[0,0]}"#, "g1", &D).unwrap_err();
        assert!(
            e.to_string().contains("GeoJSON type `Point` is not a LineString"),
            "{e}"
        );
        let e = read_plan(
            "r.geojson",
            br#"{"type":"LineString","coordinates":[[0,0],[1,"x"]]}"#,
            "g1",
            &D,
        )
        .unwrap_err();
        assert!(e.to_string().contains("vertex 1"), "{e}");
        assert!(read_plan("plan.txt", b"", "g1", &D).is_err());
    }

    #[test]
    fn a_misspelt_column_a_stray_value_or_a_missing_position_is_refused() {
        let e = read_plan(
            "p.csv",
            b"lon_deg,lat_deg,dwel_s
-87.4,29.7,600
",
            "g1",
            &D,
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .contains("column `dwel_s` is not one the plan reads: did you mean `dwell_s`"),
            "{e}"
        );
        let e = read_plan(
            "p.csv",
            b"lon,lat,radius_km
-87.4,29.7,1
",
            "g1",
            &D,
        )
        .unwrap_err();
        assert!(e.to_string().contains("did you mean `radius_m`"), "{e}");
        let e = read_plan(
            "p.csv",
            b"lon_deg,lat_deg
-87.4,29.7,5
",
            "g1",
            &D,
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .contains("line 2 has 3 values under a header of 2 columns"),
            "{e}"
        );
        let e = read_plan(
            "p.csv",
            b"lon_deg,lat_deg
-87.4,29.7
-87.5
",
            "g1",
            &D,
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("line 3 has no latitude (column `lat_deg`)"),
            "{e}"
        );
        // Other tools' own columns, and a trailing comma, are left alone.
        let p = read_plan(
            "p.csv",
            b"name,lon,lat,time
A,-87.4,29.7,2024-06-01T00:00Z,
",
            "g1",
            &D,
        )
        .unwrap();
        assert_eq!(
            (p.plans[0].waypoints[0].lon_deg, p.plans[0].waypoints[0].lat_deg),
            (-87.4, 29.7)
        );
    }

    #[test]
    fn geojson_saved_as_json_is_read_as_geojson() {
        let text = br#"{"type":"LineString","coordinates":[[-87.25,29.93],[-87.63,29.35]]}"#;
        let p = read_plan("g1.json", text, "g1", &D).unwrap();
        assert_eq!(p.plans[0].waypoints.len(), 2);
        // An outside planner's answer saved as a file is a plan too; another type is neither.
        let answer =
            br#"{"type":"plan","plans":[{"glider_id":"g1","waypoints":[{"lon_deg":-87.63,"lat_deg":29.35}]}]}"#;
        assert_eq!(
            read_plan("answer.json", answer, "g1", &D).unwrap().plans[0]
                .waypoints
                .len(),
            1
        );
        let e = read_plan("x.json", br#"{"type":"Point","coordinates":[0,0]}"#, "g1", &D).unwrap_err();
        assert!(e.to_string().contains("has type `Point`: neither a plan"), "{e}");
        let e = read_plan("plan.json", br#"{"plans": 3}"#, "g1", &D).unwrap_err();
        assert!(e.to_string().contains("is not a plan.json"), "{e}");
    }

    #[test]
    fn a_hand_written_plan_json_takes_the_defaults_and_a_runs_own_reads_back_unchanged() {
        let text = br#"{"plans":[{"waypoints":[{"lon_deg":-87.4,"lat_deg":29.7,"dwell_s":600},{"lon_deg":-87.63,"lat_deg":29.35}]}]}"#;
        let p = read_plan("mine.json", text, "g1", &D).unwrap();
        let plan = &p.plans[0];
        assert_eq!(
            (plan.glider_id.as_str(), plan.provenance.planner.as_str()),
            ("g1", "imported")
        );
        assert_eq!(
            (plan.waypoints[0].acceptance_radius_m, plan.waypoints[0].dwell_s),
            (500.0, 600.0)
        );
        assert_eq!(plan.waypoints[1].dwell_s, 0.0);
        let full = FleetPlan {
            plans: vec![Plan {
                glider_id: "g2".into(),
                waypoints: vec![Waypoint {
                    lon_deg: -87.5,
                    lat_deg: 29.5,
                    acceptance_radius_m: 250.0,
                    dwell_s: 60.0,
                }],
                provenance: provenance("science-astar", "0.1", "x", b"x"),
            }],
        };
        let text = serde_json::to_string(&full).unwrap();
        assert_eq!(read_plan("plan.json", text.as_bytes(), "g1", &D).unwrap(), full);
        let e = read_plan(
            "plan.json",
            br#"{"plans":[{"waypoints":[{"lon_deg":1,"lat_deg":2,"dwel_s":5}]}]}"#,
            "g1",
            &D,
        )
        .unwrap_err();
        assert!(e.to_string().contains("unknown field `dwel_s`"), "{e}");
    }
}
