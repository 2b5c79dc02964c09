//! CSV encodings of trajectories and observations, and their exact inverses, and of the
//! plan-versus-track series (derived from the track and the plan, so only written).
//!
//! Floats are written with Rust's shortest round-trip decimal (no exponent), missing
//! values as empty fields, enums in snake_case. Glider ids are restricted to
//! `[A-Za-z0-9_.-]`, so no field needs quoting. `time_utc` is derived from the epoch and
//! ignored on reading.

use super::ArtifactError;
use crate::science::observe::{Observation, QcReason};
use crate::vehicle::deviation::PlanTrackSample;
use crate::vehicle::engine::{DivePhase, State, VehicleStatus};
use crate::vehicle::mission::format_utc;

/// Header of `trajectory.csv` and `track.csv`.
pub const STATE_HEADER: &str = "glider_id,t_s,time_utc,lon_deg,lat_deg,depth_m,heading_deg,altitude_m,current_u_mps,current_v_mps,phase,status,waypoint,in_shallow";
/// Header of `plan_track.csv`.
pub const PLAN_TRACK_HEADER: &str =
    "glider_id,t_s,time_utc,leg,along_track_m,cross_track_m,along_current_mps,cross_current_mps";
/// Header of `observations.csv`.
pub const OBSERVATION_HEADER: &str = "glider_id,t_s,time_utc,lon_deg,lat_deg,depth_m,value,qc_flag,qc";

fn opt(v: Option<f64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

fn enum_name<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|v| v.as_str().map(str::to_owned))
        .unwrap_or_default()
}

fn enum_parse<T: serde::de::DeserializeOwned>(s: &str, line: usize, column: &'static str) -> Result<T, ArtifactError> {
    serde_json::from_value(serde_json::Value::String(s.to_owned())).map_err(|_| ArtifactError::Csv {
        line,
        column,
        value: s.to_owned(),
    })
}

/// A header line, then one line per row of fields joined by commas.
fn table<const N: usize>(header: &str, rows: impl Iterator<Item = [String; N]>) -> String {
    let mut out = String::from(header);
    out.push('\n');
    for fields in rows {
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}

/// Writes states of several gliders.
pub fn write_states<'a>(epoch_unix_s: i64, rows: impl Iterator<Item = (&'a str, &'a State)>) -> String {
    table(
        STATE_HEADER,
        rows.map(|(id, s)| {
            [
                id.to_owned(),
                s.t_s.to_string(),
                format_utc(epoch_unix_s, s.t_s),
                s.lon_deg.to_string(),
                s.lat_deg.to_string(),
                s.depth_m.to_string(),
                s.heading_deg.to_string(),
                opt(s.altitude_m),
                opt(s.current_u_mps),
                opt(s.current_v_mps),
                enum_name(&s.phase),
                enum_name(&s.status),
                s.waypoint.to_string(),
                s.in_shallow.to_string(),
            ]
        }),
    )
}

/// Writes plan-versus-track samples of several gliders.
pub fn write_plan_track<'a>(epoch_unix_s: i64, rows: impl Iterator<Item = (&'a str, &'a PlanTrackSample)>) -> String {
    table(
        PLAN_TRACK_HEADER,
        rows.map(|(id, s)| {
            [
                id.to_owned(),
                s.t_s.to_string(),
                format_utc(epoch_unix_s, s.t_s),
                s.leg.to_string(),
                s.along_track_m.to_string(),
                s.cross_track_m.to_string(),
                opt(s.along_current_mps),
                opt(s.cross_current_mps),
            ]
        }),
    )
}

/// Writes observations.
pub fn write_observations(epoch_unix_s: i64, obs: &[Observation]) -> String {
    table(
        OBSERVATION_HEADER,
        obs.iter().map(|o| {
            [
                o.glider_id.clone(),
                o.t_s.to_string(),
                format_utc(epoch_unix_s, o.t_s),
                o.lon_deg.to_string(),
                o.lat_deg.to_string(),
                o.depth_m.to_string(),
                opt(o.value),
                o.qc_flag.to_string(),
                enum_name(&o.qc),
            ]
        }),
    )
}

struct Rows<'a> {
    lines: core::iter::Enumerate<core::str::Lines<'a>>,
    width: usize,
}

fn rows<'a>(text: &'a str, header: &str) -> Result<Rows<'a>, ArtifactError> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h == header => Ok(Rows {
            lines,
            width: header.split(',').count(),
        }),
        other => Err(ArtifactError::Csv {
            line: 1,
            column: "header",
            value: other.map(|(_, h)| h.to_owned()).unwrap_or_default(),
        }),
    }
}

impl<'a> Iterator for Rows<'a> {
    type Item = Result<(usize, Vec<&'a str>), ArtifactError>;
    fn next(&mut self) -> Option<Self::Item> {
        let (k, line) = self.lines.next()?;
        let f: Vec<&str> = line.split(',').collect();
        Some(if f.len() == self.width {
            Ok((k + 1, f))
        } else {
            Err(ArtifactError::Csv {
                line: k + 1,
                column: "row",
                value: format!("{} fields, expected {}", f.len(), self.width),
            })
        })
    }
}

fn num<T: core::str::FromStr>(s: &str, line: usize, column: &'static str) -> Result<T, ArtifactError> {
    s.parse().map_err(|_| ArtifactError::Csv {
        line,
        column,
        value: s.to_owned(),
    })
}

fn opt_num(s: &str, line: usize, column: &'static str) -> Result<Option<f64>, ArtifactError> {
    if s.is_empty() {
        Ok(None)
    } else {
        num(s, line, column).map(Some)
    }
}

/// Reads `trajectory.csv` or `track.csv` back into (glider id, state) rows.
pub fn read_states(text: &str) -> Result<Vec<(String, State)>, ArtifactError> {
    rows(text, STATE_HEADER)?
        .map(|r| {
            let (n, f) = r?;
            Ok((
                f[0].to_owned(),
                State {
                    t_s: num(f[1], n, "t_s")?,
                    lon_deg: num(f[3], n, "lon_deg")?,
                    lat_deg: num(f[4], n, "lat_deg")?,
                    depth_m: num(f[5], n, "depth_m")?,
                    heading_deg: num(f[6], n, "heading_deg")?,
                    altitude_m: opt_num(f[7], n, "altitude_m")?,
                    current_u_mps: opt_num(f[8], n, "current_u_mps")?,
                    current_v_mps: opt_num(f[9], n, "current_v_mps")?,
                    phase: enum_parse::<DivePhase>(f[10], n, "phase")?,
                    status: enum_parse::<VehicleStatus>(f[11], n, "status")?,
                    waypoint: num(f[12], n, "waypoint")?,
                    in_shallow: num(f[13], n, "in_shallow")?,
                },
            ))
        })
        .collect()
}

/// Reads `observations.csv` back.
pub fn read_observations(text: &str) -> Result<Vec<Observation>, ArtifactError> {
    rows(text, OBSERVATION_HEADER)?
        .map(|r| {
            let (n, f) = r?;
            Ok(Observation {
                glider_id: f[0].to_owned(),
                t_s: num(f[1], n, "t_s")?,
                lon_deg: num(f[3], n, "lon_deg")?,
                lat_deg: num(f[4], n, "lat_deg")?,
                depth_m: num(f[5], n, "depth_m")?,
                value: opt_num(f[6], n, "value")?,
                qc_flag: num(f[7], n, "qc_flag")?,
                qc: enum_parse::<QcReason>(f[8], n, "qc")?,
            })
        })
        .collect()
}
