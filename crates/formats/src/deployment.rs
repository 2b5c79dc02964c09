//! Real glider deployments for the field audit: Slocum flight binaries (`.sbd`, `.dbd`)
//! turned into GPS fixes and dive segments ([`glider_core::pipeline::field_audit::Segment`]),
//! IOOS DAC profile files likewise ([`read_dac_deployments`], whose rules are its own), and
//! surfacing-fix CSV tracks that carry no heading.
//!
//! The rules, which tests/gliderflight/check_audit.py implements again on dbdreader's
//! decode:
//! * sensors are merged over every flight file, in time order, as dbdreader's `MultiDBD`;
//! * a **fix** is an `m_gps_lat`/`m_gps_lon` pair updated in the same cycle, inside
//!   [-90, 90] × [-180, 180], logged at the surface (the last `m_depth` at or before it
//!   shallower than [`SURFACE_M`]); a pair logged deeper is the same position repeated (no
//!   fix) or the surfacing's last fix logged late in the dive's first record (a new
//!   position), kept and timed at the last surface sample before it (`surface_fixes`);
//! * fixes more than [`DEPLOYMENT_GAP_S`] or [`DEPLOYMENT_JUMP_M`] apart start a new
//!   **deployment** (one folder may hold several, as the 2014 USF files do);
//! * a **segment** is a pair of consecutive fixes of one deployment between which
//!   `m_depth` went below [`DIVE_M`]; it starts at the first fix, its dive at the first
//!   sample below [`DIVE_M`];
//! * **steering**: the commanded waypoints (`c_wpt_lat/lon` in force when the dive began,
//!   then every change during it; (0, 0) is "none"), else the time-weighted circular mean
//!   of `c_heading` over the dive, else the circular mean of `m_heading` samples in it;
//! * **persistence**: the last `m_water_vx/vy` pair logged between the previous segment's
//!   end fix and this dive's last sample below [`DIVE_M`]. A glider computes it at a
//!   surfacing, from the dive before; logged during this dive (some gliders log it hourly)
//!   it is still the previous surfacing's. The segment's own value needs its end fix and is
//!   never used. None on a deployment's first segment.

use glider_core::foundation::geo::{BoundingBox, GeoError, GeoPoint};
use glider_core::pipeline::field_audit::report::{DeploymentAudit, audit_segments};
use glider_core::pipeline::field_audit::{
    AuditError, Fix, FixSource, Forcing, Ground, Segment, Steering, SteeringSource, distance_m,
};

use crate::slocum::{DbdFile, SlocumError, read_dbd};

/// A fix counts only when the glider was shallower than this (m).
pub const SURFACE_M: f64 = 2.0;
/// A segment is a dive when the glider went deeper than this (m).
pub const DIVE_M: f64 = 5.0;
/// Fixes this far apart in time (s) belong to different deployments.
pub const DEPLOYMENT_GAP_S: f64 = 12.0 * 3600.0;
/// Fixes this far apart in space (m) belong to different deployments.
pub const DEPLOYMENT_JUMP_M: f64 = 50_000.0;

/// The rules this module and the replay follow, for audit.json.
pub fn rules(boot: &glider_core::pipeline::stats::Bootstrap) -> serde_json::Value {
    serde_json::json!({
        "surface_m": SURFACE_M,
        "dive_m": DIVE_M,
        "deployment_gap_s": DEPLOYMENT_GAP_S,
        "deployment_jump_m": DEPLOYMENT_JUMP_M,
        "replay_dt_s": glider_core::pipeline::field_audit::REPLAY_DT_S,
        "fit": "the kinematic speed is fitted per deployment and hypothesis on the earlier half of its segments (role fit) and scored on the later half (role score)",
        "persistence": "the depth-averaged current reported at the surfacing before the dive (the previous dive's), never the segment's own",
        "bootstrap": {"resamples": boot.resamples, "level": boot.level, "seed": boot.seed},
        "dac": dac::rules(),
    })
}

/// Errors reading a deployment.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DeploymentError {
    /// A file could not be read (missing cache, truncated, not a Slocum file, ...).
    #[error(transparent)]
    Slocum(#[from] SlocumError),
    /// No flight file was given: science files (`.tbd`, `.ebd`) carry no GPS or steering.
    #[error("no Slocum flight file (.sbd or .dbd) among {0} files; science files carry no GPS fixes")]
    NoFlightFiles(usize),
    /// A NetCDF file is not a readable IOOS DAC profile or trajectory file.
    #[error(transparent)]
    Dac(#[from] crate::cf::ConventionError),
    /// A fix CSV row is malformed.
    #[error("{file} line {line}: {why}")]
    BadCsv {
        /// File name.
        file: String,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        why: String,
    },
}

/// One deployment's fixes and dive segments.
#[derive(Debug, Clone, PartialEq)]
pub struct Deployment {
    /// `<glider>-<first fix, YYYYMMDDTHHMM>`.
    pub name: String,
    /// The flight files it was read from.
    pub files: Vec<String>,
    /// Its GPS fixes, in time order.
    pub fixes: Vec<Fix>,
    /// Its dive segments, in time order.
    pub segments: Vec<Segment>,
    /// Deepest depth sampled (m).
    pub max_depth_m: f64,
    /// Where its fixes come from: the glider's GPS, or a data file's positions.
    pub fix_source: FixSource,
    /// What the reader noticed and assumed.
    pub notes: Vec<String>,
}

impl Deployment {
    /// The box around its fixes, a few hundred metres wider (a deployment of one fix
    /// still has one).
    pub fn bbox(&self) -> Result<BoundingBox, GeoError> {
        let (mut w, mut s, mut e, mut n) = (180.0f64, 90.0f64, -180.0f64, -90.0f64);
        for f in &self.fixes {
            (w, e) = (w.min(f.lon_deg), e.max(f.lon_deg));
            (s, n) = (s.min(f.lat_deg), n.max(f.lat_deg));
        }
        let pad = 0.005;
        BoundingBox::new(w - pad, s - pad, e + pad, n + pad)
    }

    /// Open water for its replays: a flat floor 100 m below its deepest sample.
    pub fn open_water(&self) -> Result<Ground, AuditError> {
        Ground::open_water(self.bbox()?, self.max_depth_m + 100.0)
    }
}

/// Audits deployments, each over its ground (`grounds[i]` for `deployments[i]`), with
/// `file` giving the file hypothesis's forcing where a file covers a segment;
/// `done(name, segments)` is told after each deployment (progress bars).
pub fn audit_deployments<'a>(
    deployments: &[Deployment],
    grounds: &[Ground],
    file: &dyn Fn(&Segment) -> Option<Forcing<'a>>,
    done: &mut dyn FnMut(&str, usize),
) -> Result<Vec<DeploymentAudit>, AuditError> {
    deployments
        .iter()
        .zip(grounds)
        .map(|(d, g)| {
            let (segments, fitted_speed_mps) = audit_segments(&d.segments, g, file)?;
            done(&d.name, segments.len());
            Ok(DeploymentAudit {
                name: d.name.clone(),
                files: d.files.len(),
                fixes: d.fixes.len(),
                max_depth_m: d.max_depth_m,
                segments,
                fitted_speed_mps,
                fix_source: d.fix_source,
                notes: d.notes.clone(),
            })
        })
        .collect()
}

/// A sensor merged over files: (time, value) in time order, one value per time.
#[derive(Debug, Clone, Default)]
struct Series(Vec<(f64, f64)>);

impl Series {
    fn merge(files: &[DbdFile], name: &str) -> Self {
        let mut v: Vec<(f64, f64)> = files
            .iter()
            .filter_map(|f| f.series(name))
            .flat_map(|(t, v)| t.into_iter().zip(v))
            .filter(|(t, v)| t.is_finite() && v.is_finite())
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v.dedup_by(|b, a| a.0 == b.0);
        Self(v)
    }

    /// The last value at or before `t`.
    fn at_or_before(&self, t: f64) -> Option<(f64, f64)> {
        let k = self.0.partition_point(|p| p.0 <= t);
        (k > 0).then(|| self.0[k - 1])
    }

    /// The time of the last sample at or before `t` whose value is below `limit`.
    fn last_below(&self, t: f64, limit: f64) -> Option<f64> {
        let k = self.0.partition_point(|p| p.0 <= t);
        self.0[..k].iter().rev().find(|p| p.1 < limit).map(|p| p.0)
    }

    /// Samples with `from < t < to`.
    fn between(&self, from: f64, to: f64) -> &[(f64, f64)] {
        let a = self.0.partition_point(|p| p.0 <= from);
        let b = self.0.partition_point(|p| p.0 < to);
        &self.0[a..b.max(a)]
    }

    /// Samples with `from <= t <= to`.
    fn within(&self, from: f64, to: f64) -> &[(f64, f64)] {
        let a = self.0.partition_point(|p| p.0 < from);
        let b = self.0.partition_point(|p| p.0 <= to);
        &self.0[a..b.max(a)]
    }
}

/// Two sensors updated in the same cycle, paired by time.
fn pairs(a: &Series, b: &Series) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    let mut j = 0;
    for &(t, x) in &a.0 {
        while j < b.0.len() && b.0[j].0 < t {
            j += 1;
        }
        if j < b.0.len() && b.0[j].0 == t {
            out.push((t, x, b.0[j].1));
        }
    }
    out
}

/// The circular mean of angles (radians) with weights, in degrees [0, 360).
fn circular_mean_deg(angles: impl Iterator<Item = (f64, f64)>) -> Option<f64> {
    let (mut s, mut c, mut w) = (0.0, 0.0, 0.0);
    for (a, weight) in angles {
        s += weight * libm::sin(a);
        c += weight * libm::cos(a);
        w += weight;
    }
    (w > 0.0 && libm::hypot(s, c) > 1e-9).then(|| libm::atan2(s, c).to_degrees().rem_euclid(360.0))
}

/// GPS fixes from the logged `m_gps_lat/lon` pairs. A pair logged at the surface is a fix at
/// its time. A pair logged at depth is either the last fix repeated (the same position: no
/// fix) or the surfacing's last fix logged late, in the dive's first record (a new
/// position): that one is kept, timed at the last surface sample before it, when the glider
/// was still at the fix.
fn surface_fixes(pairs: &[(f64, f64, f64)], depth: &Series) -> Vec<Fix> {
    let mut out: Vec<Fix> = Vec::new();
    for &(t, lat, lon) in pairs {
        if !((-90.0..=90.0).contains(&lat) && (-180.0..=180.0).contains(&lon)) {
            continue;
        }
        let fix = |t_unix_s| Fix {
            t_unix_s,
            lat_deg: lat,
            lon_deg: lon,
        };
        if depth.at_or_before(t).is_none_or(|(_, d)| d < SURFACE_M) {
            out.push(fix(t));
            continue;
        }
        if out.last().is_some_and(|p| p.lat_deg == lat && p.lon_deg == lon) {
            continue;
        }
        let surfaced = depth.last_below(t, SURFACE_M);
        if let Some(ts) = surfaced.filter(|&ts| out.last().is_none_or(|p| ts > p.t_unix_s)) {
            out.push(fix(ts));
        }
    }
    out
}

/// The navigation sensors of one glider, merged over its flight files.
struct Navigation {
    depth: Series,
    fixes: Vec<Fix>,
    waypoints: Vec<(f64, f64, f64)>,
    c_heading: Series,
    m_heading: Series,
    water: Vec<(f64, f64, f64)>,
}

impl Navigation {
    fn read(files: &[DbdFile]) -> Self {
        let depth = Series::merge(files, "m_depth");
        let fixes = surface_fixes(
            &pairs(&Series::merge(files, "m_gps_lat"), &Series::merge(files, "m_gps_lon")),
            &depth,
        );
        let waypoints = pairs(&Series::merge(files, "c_wpt_lat"), &Series::merge(files, "c_wpt_lon"))
            .into_iter()
            .filter(|&(_, lat, lon)| (-90.0..=90.0).contains(&lat) && !(lat == 0.0 && lon == 0.0))
            .collect();
        let water = pairs(&Series::merge(files, "m_water_vx"), &Series::merge(files, "m_water_vy"))
            .into_iter()
            .filter(|&(_, u, v)| libm::hypot(u, v) < 3.0)
            .collect();
        Self {
            depth,
            fixes,
            waypoints,
            c_heading: Series::merge(files, "c_heading"),
            m_heading: Series::merge(files, "m_heading"),
            water,
        }
    }

    /// What steered the glider during the dive `[from, to]`; a command logged before
    /// `since` belongs to another deployment and is not in force.
    fn steering(&self, from: f64, to: f64, since: f64) -> Option<Steering> {
        let first = self.waypoints.partition_point(|w| w.0 < since);
        let k = self.waypoints.partition_point(|w| w.0 <= from).max(first);
        let mut points: Vec<GeoPoint> = Vec::new();
        let in_force = k > first;
        let during = self.waypoints[if in_force { k - 1 } else { k }..]
            .iter()
            .take_while(|w| w.0 < to)
            .filter(|w| w.0 > from || in_force);
        for &(_, lat, lon) in during {
            let p = GeoPoint::new(lon, lat);
            if points.last() != Some(&p) {
                points.push(p);
            }
        }
        if !points.is_empty() {
            return Some(Steering::Waypoints { points });
        }
        if let Some((_, first)) = self.c_heading.at_or_before(from).filter(|c| c.0 >= since) {
            // Each commanded value holds until the next one.
            let mut times = vec![(from, first)];
            times.extend(self.c_heading.between(from, to).iter().copied());
            let held = times.iter().enumerate().map(|(i, &(t, a))| {
                let next = times.get(i + 1).map_or(to, |n| n.0);
                (a, next - t)
            });
            if let Some(heading_deg) = circular_mean_deg(held) {
                return Some(Steering::Heading {
                    heading_deg,
                    source: SteeringSource::CommandedHeading,
                });
            }
        }
        circular_mean_deg(self.m_heading.within(from, to).iter().map(|&(_, a)| (a, 1.0))).map(|heading_deg| {
            Steering::Heading {
                heading_deg,
                source: SteeringSource::MeasuredHeading,
            }
        })
    }

    /// The current reported in `[from, to]`, the last one.
    fn reported(&self, from: f64, to: f64) -> Option<[f64; 2]> {
        self.water
            .iter()
            .rev()
            .find(|w| w.0 >= from && w.0 <= to)
            .map(|w| [w.1, w.2])
    }
}

/// The glider's name from a file name (`usf-bass-2014-048-1-0.sbd` → `usf-bass`): the
/// part before the four-digit year.
fn glider_name(file: &str) -> String {
    let stem = file.rsplit(['/', '\\']).next().unwrap_or(file);
    let parts: Vec<&str> = stem.split(['-', '_']).collect();
    let year = parts
        .iter()
        .position(|p| p.len() == 4 && p.chars().all(|c| c.is_ascii_digit()))
        .unwrap_or(parts.len().min(1));
    let name = stem[..parts[..year]
        .iter()
        .map(|p| p.len() + 1)
        .sum::<usize>()
        .saturating_sub(1)]
        .to_string();
    if name.is_empty() { "glider".into() } else { name }
}

/// Reads Slocum files (any mix of flight and science; science files are not read) into
/// deployments. `cache(crc)` returns a sensor-list cache's text.
pub fn read_slocum_deployments(
    files: &[(String, Vec<u8>)],
    cache: &dyn Fn(&str) -> Option<String>,
) -> Result<Vec<Deployment>, DeploymentError> {
    let flight: Vec<&(String, Vec<u8>)> = files
        .iter()
        .filter(|(n, _)| {
            let n = n.to_ascii_lowercase();
            n.ends_with(".sbd") || n.ends_with(".dbd")
        })
        .collect();
    if flight.is_empty() {
        return Err(DeploymentError::NoFlightFiles(files.len()));
    }
    let mut by_glider: Vec<(String, Vec<(String, DbdFile)>)> = Vec::new();
    for (name, bytes) in flight {
        let decoded = read_dbd(name, bytes, cache)?;
        // The header's own name survives renaming (8.3 names such as 00410000.sbd).
        let glider = glider_name(decoded.tag("full_filename").unwrap_or(name));
        match by_glider.iter_mut().find(|(g, _)| *g == glider) {
            Some((_, v)) => v.push((name.clone(), decoded)),
            None => by_glider.push((glider, vec![(name.clone(), decoded)])),
        }
    }
    let mut out = Vec::new();
    for (glider, decoded) in by_glider {
        let names: Vec<String> = decoded.iter().map(|(n, _)| n.clone()).collect();
        let dbds: Vec<DbdFile> = decoded.into_iter().map(|(_, f)| f).collect();
        out.extend(split(&glider, &names, &Navigation::read(&dbds), &dbds));
    }
    out.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(out)
}

/// Whether `next` is too far from `prev`, in time or place, to be the same deployment.
fn starts_deployment(prev: &Fix, next: &Fix) -> bool {
    next.t_unix_s - prev.t_unix_s > DEPLOYMENT_GAP_S
        || distance_m(prev.point(), next.point()).is_ok_and(|d| d > DEPLOYMENT_JUMP_M)
}

/// Splits one glider's fixes into deployments and finds their segments.
fn split(glider: &str, names: &[String], nav: &Navigation, dbds: &[DbdFile]) -> Vec<Deployment> {
    let mut groups: Vec<Vec<Fix>> = Vec::new();
    for &f in &nav.fixes {
        if groups
            .last()
            .and_then(|g| g.last())
            .is_none_or(|p| starts_deployment(p, &f))
        {
            groups.push(vec![f]);
        } else if let Some(g) = groups.last_mut() {
            g.push(f);
        }
    }
    groups
        .into_iter()
        .map(|fixes| {
            let name = format!("{glider}-{}", stamp(fixes[0].t_unix_s));
            let (t0, t1) = (fixes[0].t_unix_s, fixes[fixes.len() - 1].t_unix_s);
            let files = names
                .iter()
                .zip(dbds)
                .filter(|(_, f)| {
                    f.series("m_present_time")
                        .is_some_and(|(t, _)| t.iter().any(|&t| t >= t0 - 3600.0 && t <= t1 + 3600.0))
                })
                .map(|(n, _)| n.clone())
                .collect();
            let max_depth_m = nav
                .depth
                .between(t0 - 1.0, t1 + 1.0)
                .iter()
                .map(|p| p.1)
                .fold(0.0, f64::max);
            let segments = segments(&name, &fixes, nav);
            Deployment {
                name,
                files,
                fixes,
                segments,
                max_depth_m,
                fix_source: FixSource::Gps,
                notes: Vec::new(),
            }
        })
        .collect()
}

fn segments(name: &str, fixes: &[Fix], nav: &Navigation) -> Vec<Segment> {
    // Commands logged this long before the first fix are another deployment's.
    let since = fixes[0].t_unix_s - DEPLOYMENT_GAP_S;
    let mut out: Vec<Segment> = Vec::new();
    for w in fixes.windows(2) {
        let (a, b) = (w[0], w[1]);
        let dive: Vec<&(f64, f64)> = nav
            .depth
            .between(a.t_unix_s, b.t_unix_s)
            .iter()
            .filter(|p| p.1 > DIVE_M)
            .collect();
        let (Some(first), Some(last)) = (dive.first(), dive.last()) else {
            continue;
        };
        let Some(steering) = nav.steering(first.0, last.0, since) else {
            continue;
        };
        let persistence_mps = out
            .last()
            .and_then(|prev: &Segment| nav.reported(prev.end.t_unix_s, last.0));
        out.push(Segment {
            deployment: name.to_string(),
            index: out.len(),
            start: a,
            end: b,
            dive_start_unix_s: first.0,
            max_depth_m: dive.iter().map(|p| p.1).fold(0.0, f64::max),
            steering,
            persistence_mps,
        });
    }
    out
}

/// `YYYYMMDDTHHMM` of a Unix time.
fn stamp(t_unix_s: f64) -> String {
    let s = glider_core::vehicle::mission::format_utc(libm::floor(t_unix_s) as i64, 0.0);
    format!("{}{}{}T{}{}", &s[0..4], &s[5..7], &s[8..10], &s[11..13], &s[14..16])
}

/// Reads a surfacing-fix CSV: either GCOOS/TAMU's layout (no header;
/// `inst,glider,"lon,lat,0",lon,lat,0,0,0,YYYY/MM/DD hh:mm:ss`) or a headed CSV with
/// `time` (ISO 8601 or Unix seconds), `lat`/`latitude` and `lon`/`longitude` columns.
pub fn read_fix_csv(file: &str, text: &str) -> Result<Vec<Fix>, DeploymentError> {
    let bad = |line: usize, why: String| DeploymentError::BadCsv {
        file: file.to_string(),
        line,
        why,
    };
    let mut columns: Option<(usize, usize, usize)> = None;
    let mut out = Vec::new();
    for (k, text_row) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let line = k + 1;
        let row = split_csv(text_row);
        // A header names its columns (TAMU's rows name none); ERDDAP's second row of units
        // (degrees_north, UTC) follows it and is skipped.
        let named = |c: &String| {
            ["time", "time_utc", "timestamp", "lat", "latitude", "lat_deg"].contains(&c.to_ascii_lowercase().as_str())
        };
        if let Some((_, lati, _)) = columns
            && out.is_empty()
            && row
                .get(lati)
                .is_some_and(|c| c.parse::<f64>().is_err() && !c.is_empty() && c.chars().any(char::is_alphabetic))
        {
            continue;
        }
        if out.is_empty() && columns.is_none() && row.iter().any(named) {
            let find = |names: &[&str]| {
                row.iter()
                    .position(|c| names.contains(&c.to_ascii_lowercase().as_str()))
                    .ok_or_else(|| bad(line, format!("no {} column", names.join("/"))))
            };
            columns = Some((
                find(&["time", "time_utc", "timestamp"])?,
                find(&["lat", "latitude", "lat_deg"])?,
                find(&["lon", "longitude", "lon_deg"])?,
            ));
            continue;
        }
        let (ti, lati, loni) = columns.unwrap_or((row.len().saturating_sub(1), 4, 3));
        let field = |i: usize| {
            row.get(i)
                .map(String::as_str)
                .ok_or_else(|| bad(line, format!("has no column {}", i + 1)))
        };
        let num = |i: usize| {
            field(i)?
                .parse::<f64>()
                .map_err(|_| bad(line, format!("column {} is not a number", i + 1)))
        };
        let (lat_deg, lon_deg) = (num(lati)?, num(loni)?);
        if !((-90.0..=90.0).contains(&lat_deg) && (-180.0..=180.0).contains(&lon_deg)) {
            return Err(bad(line, format!("position ({lat_deg}, {lon_deg}) is not on Earth")));
        }
        let t = field(ti)?;
        let t_unix_s = t
            .parse::<f64>()
            .ok()
            .or_else(|| parse_time(t))
            .filter(|t| t.is_finite())
            .ok_or_else(|| bad(line, format!("`{t}` is not a time")))?;
        out.push(Fix {
            t_unix_s,
            lat_deg,
            lon_deg,
        });
    }
    out.sort_by(|a, b| a.t_unix_s.total_cmp(&b.t_unix_s));
    Ok(out)
}

/// A CSV line's cells, trimmed; commas inside double quotes do not split (TAMU's
/// `"lon,lat,0"` cell). Written here because formats reads no other CSV of this kind.
fn split_csv(line: &str) -> Vec<String> {
    let mut cells = vec![String::new()];
    let mut quoted = false;
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => cells.push(String::new()),
            c => cells.last_mut().into_iter().for_each(|s| s.push(c)),
        }
    }
    cells.into_iter().map(|c| c.trim().to_string()).collect()
}

/// `YYYY/MM/DD hh:mm:ss` or ISO 8601 `YYYY-MM-DDThh:mm:ssZ` to Unix seconds.
fn parse_time(s: &str) -> Option<f64> {
    let iso = s.replace('/', "-").replace(' ', "T");
    let iso = if iso.ends_with('Z') { iso } else { format!("{iso}Z") };
    glider_core::vehicle::mission::parse_utc(&iso).map(|t| t as f64)
}

mod dac;
pub use dac::{DacFile, DacRead, read_dac_deployments, with_dac, without_repeats};

#[cfg(test)]
mod tests;
