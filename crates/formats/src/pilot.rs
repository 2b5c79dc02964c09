//! Plans in the files a glider pilot loads: a Slocum `goto_l10.ma` waypoint list and a
//! Seaglider `targets` file, written from a [`Plan`] and read back (so a round trip, and a
//! pilot's hand-edited list, can be checked).
//!
//! Both formats write positions as degrees and decimal minutes run together, `DDDMM.MMMM`,
//! negative for south and west (−87.5° is `-8730.0000`). The Slocum list (`behavior_name=
//! goto_list`) runs its waypoints once in order, starts immediately, begins with the first,
//! and counts a waypoint as reached within `list_when_wpt_dist` (the plan's acceptance
//! radius); a line is `LON LAT` with an optional `#` comment. The Seaglider file has one
//! target per line, `NAME lat=DDMM.MMMM lon=DDDMM.MMMM radius=R goto=NEXT`, the last target
//! going to itself, and `/` comment lines. Written by hand: each is a few lines of text
//! with no maintained Rust crate.

use glider_core::vehicle::plan::Plan;

/// Why a pilot file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PilotError {
    /// A line does not have the expected fields.
    #[error("{file}, line {line}: {reason}")]
    Line {
        /// File kind (`goto list`, `targets`).
        file: &'static str,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// The list says it has a number of waypoints that it does not have.
    #[error("goto list: num_waypoints says {declared} but {found} waypoint lines follow")]
    Count {
        /// What `num_waypoints` says.
        declared: usize,
        /// Lines found.
        found: usize,
    },
}

/// Degrees to `DDDMM.MMMM` (four decimals of a minute: about 0.2 m).
///
/// ```
/// use glider_formats::pilot::{ddmm, from_ddmm};
/// assert_eq!(ddmm(-87.5), "-8730.0000");
/// assert_eq!(ddmm(29.76), "2945.6000");
/// assert!((from_ddmm(-7411.587) - -(74.0 + 11.587 / 60.0)).abs() < 1e-12);
/// ```
pub fn ddmm(deg: f64) -> String {
    let sign = if deg < 0.0 { "-" } else { "" };
    let total_min = (deg.abs() * 60.0 * 1e4).round() / 1e4;
    let d = (total_min / 60.0).floor();
    let m = total_min - d * 60.0;
    format!("{sign}{}{:07.4}", d as u32, m)
}

/// `DDDMM.MMMM` to degrees.
pub fn from_ddmm(v: f64) -> f64 {
    let a = v.abs();
    let d = (a / 100.0).floor();
    let deg = d + (a - d * 100.0) / 60.0;
    if v < 0.0 { -deg } else { deg }
}

/// The plan as a Slocum `goto_l10.ma`.
pub fn write_slocum_goto(plan: &Plan) -> String {
    let radius = plan.waypoints.first().map_or(100.0, |w| w.acceptance_radius_m);
    let mut out = String::from("behavior_name=goto_list\n");
    out.push_str(&format!(
        "# goto_l10.ma written by glider-range: plan for glider {} by {} {} (seed {})\n",
        plan.glider_id, plan.provenance.planner, plan.provenance.version, plan.provenance.seed
    ));
    out.push_str("<start:b_arg>\n");
    out.push_str(&format!(
        "b_arg: num_legs_to_run(nodim) {}  # each waypoint once\n",
        plan.waypoints.len()
    ));
    out.push_str("b_arg: start_when(enum) 0  # BAW_IMMEDIATELY\n");
    out.push_str("b_arg: list_stop_when(enum) 7  # BAW_WHEN_WPT_DIST\n");
    out.push_str("b_arg: initial_wpt(enum) 0  # the first waypoint\n");
    out.push_str(&format!("b_arg: num_waypoints(nodim) {}\n", plan.waypoints.len()));
    out.push_str(&format!("b_arg: list_when_wpt_dist(m) {radius}\n"));
    out.push_str("<end:b_arg>\n<start:waypoints>\n");
    for (k, w) in plan.waypoints.iter().enumerate() {
        out.push_str(&format!(
            "{} {}  # waypoint {}\n",
            ddmm(w.lon_deg),
            ddmm(w.lat_deg),
            k + 1
        ));
    }
    out.push_str("<end:waypoints>\n");
    out
}

/// The waypoints (lon, lat in degrees) of a Slocum goto list.
pub fn read_slocum_goto(text: &str) -> Result<Vec<(f64, f64)>, PilotError> {
    let err = |line: usize, reason: String| PilotError::Line {
        file: "goto list",
        line,
        reason,
    };
    let (mut declared, mut inside, mut out) = (None, false, Vec::new());
    for (k, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.starts_with("b_arg: num_waypoints(nodim)") {
            let v = line.trim_start_matches("b_arg: num_waypoints(nodim)").trim();
            declared = Some(
                v.parse::<usize>()
                    .map_err(|_| err(k + 1, format!("num_waypoints `{v}` is not a count")))?,
            );
        } else if line == "<start:waypoints>" {
            inside = true;
        } else if line == "<end:waypoints>" {
            inside = false;
        } else if inside && !line.is_empty() {
            let f: Vec<&str> = line.split_whitespace().collect();
            let num = |s: &str| {
                s.parse::<f64>()
                    .map_err(|_| err(k + 1, format!("`{s}` is not DDMM.MMMM")))
            };
            match f.as_slice() {
                [lon, lat, ..] => out.push((from_ddmm(num(lon)?), from_ddmm(num(lat)?))),
                _ => return Err(err(k + 1, "a waypoint line needs a longitude and a latitude".into())),
            }
        }
    }
    match declared {
        Some(n) if n != out.len() => Err(PilotError::Count {
            declared: n,
            found: out.len(),
        }),
        _ => Ok(out),
    }
}

/// The plan as a Seaglider `targets` file (targets `A1`, `A2`, …).
pub fn write_seaglider_targets(plan: &Plan) -> String {
    let mut out = format!(
        "/ targets written by glider-range: plan for glider {} by {} {} (seed {})\n",
        plan.glider_id, plan.provenance.planner, plan.provenance.version, plan.provenance.seed
    );
    let n = plan.waypoints.len();
    for (k, w) in plan.waypoints.iter().enumerate() {
        let next = if k + 1 < n { k + 2 } else { k + 1 };
        out.push_str(&format!(
            "A{} lat={} lon={} radius={} goto=A{next}\n",
            k + 1,
            ddmm(w.lat_deg),
            ddmm(w.lon_deg),
            w.acceptance_radius_m.round()
        ));
    }
    out
}

/// One target of a Seaglider targets file.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// Its name.
    pub name: String,
    /// Longitude (degrees).
    pub lon_deg: f64,
    /// Latitude (degrees).
    pub lat_deg: f64,
    /// Radius (m).
    pub radius_m: f64,
    /// The target to head for once this one is reached.
    pub goto: String,
}

/// The targets of a Seaglider targets file, in file order.
pub fn read_seaglider_targets(text: &str) -> Result<Vec<Target>, PilotError> {
    let mut out = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('/') {
            continue;
        }
        let err = |reason: String| PilotError::Line {
            file: "targets",
            line: k + 1,
            reason,
        };
        let mut words = line.split_whitespace();
        let name = words.next().unwrap_or_default().to_owned();
        let (mut lat, mut lon, mut radius, mut goto) = (None, None, None, None);
        for w in words {
            let (key, value) = w
                .split_once('=')
                .ok_or_else(|| err(format!("`{w}` is not key=value")))?;
            let num = || {
                value
                    .parse::<f64>()
                    .map_err(|_| err(format!("{key}=`{value}` is not a number")))
            };
            match key {
                "lat" => lat = Some(from_ddmm(num()?)),
                "lon" => lon = Some(from_ddmm(num()?)),
                "radius" => radius = Some(num()?),
                "goto" => goto = Some(value.to_owned()),
                _ => {}
            }
        }
        let need = |v: Option<f64>, what: &str| v.ok_or_else(|| err(format!("target `{name}` has no {what}")));
        out.push(Target {
            lat_deg: need(lat, "lat")?,
            lon_deg: need(lon, "lon")?,
            radius_m: need(radius, "radius")?,
            goto: goto.ok_or_else(|| err(format!("target `{name}` has no goto")))?,
            name,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glider_core::vehicle::plan::{PlanProvenance, Waypoint};

    fn plan() -> Plan {
        let w = |lon_deg, lat_deg| Waypoint {
            lon_deg,
            lat_deg,
            acceptance_radius_m: 500.0,
            dwell_s: 0.0,
        };
        Plan {
            glider_id: "g1".into(),
            waypoints: vec![w(-87.29, 29.82), w(-87.4512345, 29.7), w(-87.63, 29.35)],
            provenance: PlanProvenance {
                planner: "greedy-uncertainty".into(),
                version: "0.1".into(),
                seed: 1,
                params: serde_json::Value::Null,
            },
        }
    }

    #[test]
    fn a_goto_list_round_trips_to_a_fifth_of_a_metre() {
        let text = write_slocum_goto(&plan());
        assert!(text.starts_with("behavior_name=goto_list\n") && text.contains("b_arg: num_waypoints(nodim) 3"));
        assert!(text.contains("-8717.4000 2949.2000  # waypoint 1"), "{text}");
        let back = read_slocum_goto(&text).unwrap();
        for ((lon, lat), w) in back.iter().zip(&plan().waypoints) {
            // 1e-4 minute is 1.7e-6 degrees.
            assert!((lon - w.lon_deg).abs() < 1e-6 && (lat - w.lat_deg).abs() < 1e-6);
        }
    }

    #[test]
    fn a_pilots_goto_list_reads_with_tabs_comments_and_a_miscount_is_refused() {
        // The layout of lists in service: tabs, trailing comments, a header comment.
        let text = "behavior_name=goto_list\n# mission list\n<start:b_arg>\n\tb_arg: num_waypoints(nodim) 2\n<end:b_arg>\n<start:waypoints>\n-7411.587\t3927.123 # wpt 1\n  -7400.000    3930.000\n<end:waypoints>\n";
        let w = read_slocum_goto(text).unwrap();
        assert!((w[0].0 - -(74.0 + 11.587 / 60.0)).abs() < 1e-12 && (w[0].1 - (39.0 + 27.123 / 60.0)).abs() < 1e-12);
        assert_eq!(w[1], (-74.0, 39.5));
        let e = read_slocum_goto(&text.replace("(nodim) 2", "(nodim) 3")).unwrap_err();
        assert_eq!(e, PilotError::Count { declared: 3, found: 2 });
        let e = read_slocum_goto(&text.replace("3930.000", "north"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 8") && e.contains("`north`"), "{e}");
    }

    #[test]
    fn targets_round_trip_and_the_last_one_goes_to_itself() {
        let text = write_seaglider_targets(&plan());
        assert!(
            text.contains("A1 lat=2949.2000 lon=-8717.4000 radius=500 goto=A2"),
            "{text}"
        );
        let t = read_seaglider_targets(&text).unwrap();
        assert_eq!((t.len(), t[2].goto.as_str()), (3, "A3"));
        assert!((t[1].lon_deg - -87.4512345).abs() < 2e-6 && t[1].radius_m == 500.0);
        let e = read_seaglider_targets("B lat=4735.5 radius=100 goto=B\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1") && e.contains("has no lon"), "{e}");
    }
}
