//! IOOS Glider DAC profile files as deployments for the field audit. A DAC file carries
//! the glider's samples (time, position, depth) and the depth-averaged current of a dive
//! (`u`, `v`), but no raw GPS fix and, as a rule, no commanded heading or waypoint. The
//! rules, in docs/field-audit.md and audit.json's `rules.dac` ([`rules`]):
//!
//! * every file is read by the DAC importer ([`import_glider_dac`]); its good samples
//!   (QARTOD, position and depth present, a time between 1980 and 2100) are merged per
//!   glider (`trajectory` less its trailing date) in time order;
//! * a **dive** is a run of samples deeper than [`SURFACE_M`] that reaches below
//!   [`DIVE_M`], ended by a sample shallower than [`SURFACE_M`] or by a gap in which the
//!   glider could have surfaced: more than [`SURFACING_GAP_S`], and long enough to climb
//!   from the depth before it and dive back to the depth after it at
//!   [`MAX_VERTICAL_MPS`] with [`MIN_SURFACE_S`] at the top (profile files leave the
//!   surface out; a gap at depth, from thinned or QC-dropped samples, is no surfacing).
//!   Its endpoints are the file's positions at its first and last samples
//!   ([`FixSource::FilePositions`]: interpolated between GPS fixes or dead reckoned by
//!   whoever wrote the file, and timed at those samples, not at a fix). Dives split into
//!   deployments as Slocum fixes do;
//! * **persistence** is the last depth-averaged current that *first appears* before the
//!   dive began (in a profile file whose samples start earlier, or on an earlier row of a
//!   trajectory file), repeats dropped; `time_uv` is not trusted, since writers stamp it
//!   differently (GUTILS at a profile's second row). A dive's own current appears first in
//!   its own profiles and is never used; real-time files, which carry the previous dive's
//!   current in this dive's profiles, give one a dive older. Values flagged 3, 4 or 9 in
//!   `u_qc`/`v_qc`, and u = v = 0 exactly (a placeholder), are not currents;
//! * **steering**: the circular mean of `c_heading` samples in the dive, else of
//!   `m_heading` or `heading`, else the previous dive's course through the water (its
//!   displacement less the persistence current times its duration: the drift is not
//!   counted twice), never this dive's own. Headings labelled degrees but all within
//!   [−π, 2π] over at least [`RADIAN_EVIDENCE`] samples are read as radians (pyglider
//!   writes radians under "degrees"); labelled radians, or not labelled, but beyond 2π,
//!   as degrees; each with a note.

use glider_core::foundation::geo::inverse;
use glider_core::pipeline::field_audit::{Fix, FixSource, Segment, Steering, SteeringSource};

use super::{DIVE_M, Deployment, DeploymentError, SURFACE_M, Series, circular_mean_deg, stamp, starts_deployment};
use crate::Limits;
use crate::cf::ConventionError;
use crate::import::glider_dac::{GliderSample, import_glider_dac, time_units};
use crate::netcdf::{Decode, NetCdf};

/// A gap between samples shorter than this (s) is never a surfacing.
pub const SURFACING_GAP_S: f64 = 300.0;
/// The fastest a glider climbs or dives (m/s), for whether a gap could hold a surfacing.
pub const MAX_VERTICAL_MPS: f64 = 0.4;
/// The least time a surfacing takes (s): a GPS fix and the call home.
pub const MIN_SURFACE_S: f64 = 120.0;
/// Heading samples labelled degrees needed, all within [−π, 2π], to read them as radians.
pub const RADIAN_EVIDENCE: usize = 50;
/// A previous dive that moved less than this through the water (m) gives no course.
pub const MIN_COURSE_M: f64 = 20.0;
/// Sample times outside [1980, 2100) (Unix s) are not times.
const TIME_RANGE_S: (f64, f64) = (315_532_800.0, 4_102_444_800.0);

/// The DAC rules, for audit.json's `rules`.
pub(super) fn rules() -> serde_json::Value {
    serde_json::json!({
        "surfacing_gap_s": SURFACING_GAP_S,
        "max_vertical_mps": MAX_VERTICAL_MPS,
        "min_surface_s": MIN_SURFACE_S,
        "radian_evidence": RADIAN_EVIDENCE,
        "min_course_m": MIN_COURSE_M,
        "endpoints": "the file's positions at each dive's first and last samples, not GPS fixes",
        "persistence": "the last depth-averaged current first appearing in the files before the dive began (time_uv not trusted); a dive's own never",
        "steering": "c_heading, else m_heading or heading, else the previous dive's course through the water",
    })
}

/// A DAC file to read: `required` files fail the audit if they are not DAC files; the
/// others (found in a folder) are skipped and named.
#[derive(Debug, Clone)]
pub struct DacFile {
    /// Its name (a path).
    pub name: String,
    /// Its bytes.
    pub bytes: Vec<u8>,
    /// Whether it was named rather than found.
    pub required: bool,
}

/// DAC deployments and the files skipped as not DAC.
#[derive(Debug)]
pub struct DacRead {
    /// The deployments, by name.
    pub deployments: Vec<Deployment>,
    /// Files found in a folder that are NetCDF but not DAC files (a pyglider timeseries).
    pub skipped: Vec<String>,
}

/// Heading samples of one variable: (Unix s, value as stored, whether its units say degrees).
#[derive(Default)]
struct Headings(Vec<(f64, f64, bool)>);

impl Headings {
    /// Radians, and what was read against its label.
    fn radians(mut self) -> (Series, Option<&'static str>) {
        use std::f64::consts::{PI, TAU};
        self.0.sort_by(|a, b| a.0.total_cmp(&b.0));
        let labelled: Vec<f64> = self.0.iter().filter(|h| h.2).map(|h| h.1).collect();
        let radians_as_degrees =
            labelled.len() >= RADIAN_EVIDENCE && labelled.iter().all(|&h| (-PI - 1e-9..=TAU + 1e-9).contains(&h));
        let degrees_as_radians = self.0.iter().any(|h| !h.2 && h.1.abs() > TAU + 0.01);
        let out = self
            .0
            .into_iter()
            .map(|(t, h, deg)| {
                let deg = if deg { !radians_as_degrees } else { degrees_as_radians };
                (t, if deg { h.to_radians() } else { h })
            })
            .collect();
        let note = if radians_as_degrees {
            Some("heading read as radians though its units say degrees: every value lies within [−π, 2π]")
        } else if degrees_as_radians {
            Some("heading read as degrees though its units say radians or say nothing: values exceed 2π")
        } else {
            None
        };
        (Series(out), note)
    }
}

/// A depth-averaged current as the files report it: first seen at `seen_unix_s`.
#[derive(Clone, Copy)]
struct Reported {
    seen_unix_s: f64,
    mps: [f64; 2],
}

/// One glider's samples over its files.
#[derive(Default)]
struct Glider {
    name: String,
    files: Vec<(String, f64, f64)>,
    samples: Vec<GliderSample>,
    currents: Vec<Reported>,
    placeholders: usize,
    commanded: Headings,
    measured: Headings,
}

/// `dfo-rosie713-20190615` → `dfo-rosie713`: the trajectory less a trailing date.
fn glider_of(trajectory: &str) -> String {
    match trajectory.rsplit_once('-') {
        Some((g, date))
            if !g.is_empty()
                && date
                    .as_bytes()
                    .get(..8)
                    .is_some_and(|d| d.iter().all(u8::is_ascii_digit)) =>
        {
            g.to_string()
        }
        _ => trajectory.to_string(),
    }
}

fn is_time(t: f64) -> bool {
    (TIME_RANGE_S.0..TIME_RANGE_S.1).contains(&t)
}

/// The file's `time` axis in Unix seconds (NaN where a value is not a time), read once for
/// the headings and currents on it.
fn times(nc: &NetCdf) -> Result<Vec<f64>, ConventionError> {
    let tu = time_units(nc, "time")?;
    Ok(nc
        .read("time", None, Decode::Cf)?
        .iter()
        .map(|&t| tu.to_unix_s(t).unwrap_or(f64::NAN))
        .collect())
}

/// A heading variable's samples, if the file has it on the time axis (`time_unix_s`).
fn headings(nc: &NetCdf, var: &str, time_unix_s: &[f64]) -> Result<Option<Headings>, ConventionError> {
    if !nc.has_variable(var) {
        return Ok(None);
    }
    let values = nc.read(var, None, Decode::Cf)?;
    if values.len() != time_unix_s.len() {
        return Ok(None);
    }
    let units = nc.attr_text(var, "units").unwrap_or_default().to_ascii_lowercase();
    let degrees = units.starts_with("deg");
    Ok(Some(Headings(
        time_unix_s
            .iter()
            .zip(values)
            .map(|(&t, h)| (t, h, degrees))
            .filter(|h| is_time(h.0) && h.1.is_finite())
            .collect(),
    )))
}

/// Every depth-averaged current in a file, each seen at the file's first sample (a
/// profile file's scalars) or at its row's time (a trajectory file's arrays along
/// time), and how many were u = v = 0 placeholders.
fn currents(nc: &NetCdf, first_sample_s: f64, time_unix_s: &[f64]) -> Result<(Vec<Reported>, usize), ConventionError> {
    if !(nc.has_variable("u") && nc.has_variable("v")) {
        return Ok((Vec::new(), 0));
    }
    let read = |v: &str| nc.read(v, None, Decode::Cf);
    let (u, v) = (read("u")?, read("v")?);
    let flag = |var: &str| read(var).ok().filter(|f| f.len() == u.len());
    let (uq, vq) = (flag("u_qc"), flag("v_qc"));
    let bad = |f: &Option<Vec<f64>>, k: usize| f.as_ref().is_some_and(|f| matches!(f[k] as i64, 3 | 4 | 9));
    let seen: &[f64] = if u.len() > 1 {
        // u, v along some other dimension (per profile) have no row time to be seen at.
        if time_unix_s.len() != u.len() {
            return Ok((Vec::new(), 0));
        }
        time_unix_s
    } else {
        &[first_sample_s]
    };
    let mut placeholders = 0;
    let mut out = Vec::new();
    for k in 0..u.len().min(v.len()).min(seen.len()) {
        let mps = [u[k], v[k]];
        if !(mps[0].is_finite() && mps[1].is_finite() && is_time(seen[k])) || bad(&uq, k) || bad(&vq, k) {
            continue;
        }
        if mps == [0.0, 0.0] {
            placeholders += 1;
        } else if libm::hypot(mps[0], mps[1]) < 3.0 {
            out.push(Reported {
                seen_unix_s: seen[k],
                mps,
            });
        }
    }
    Ok((out, placeholders))
}

/// Reads IOOS DAC profile files, or a trajectory file holding a whole deployment, into
/// deployments.
pub fn read_dac_deployments(files: Vec<DacFile>) -> Result<DacRead, DeploymentError> {
    let mut gliders: Vec<Glider> = Vec::new();
    let mut skipped = Vec::new();
    let mut read = std::collections::BTreeSet::new();
    for DacFile { name, bytes, required } in files {
        // A file named twice is read once.
        if !read.insert(name.clone()) {
            continue;
        }
        let nc = NetCdf::from_bytes(&name, bytes, Limits::default()).map_err(ConventionError::from)?;
        let dac = match import_glider_dac(&nc) {
            Ok(d) => d,
            Err(ConventionError::NotFound { .. }) if !required => {
                skipped.push(name);
                continue;
            }
            Err(e) => return Err(e.into()),
        };
        let glider = glider_of(&dac.trajectory);
        let at = match gliders.iter().position(|g| g.name == glider) {
            Some(k) => k,
            None => {
                gliders.push(Glider {
                    name: glider,
                    ..Glider::default()
                });
                gliders.len() - 1
            }
        };
        let g = &mut gliders[at];
        let good: Vec<GliderSample> = dac
            .samples
            .into_iter()
            .filter(|s| s.is_good() && s.depth_m.is_finite() && is_time(s.t_unix_s))
            .collect();
        let (t0, t1) = good.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
            (a.min(s.t_unix_s), b.max(s.t_unix_s))
        });
        g.files.push((name, t0, t1));
        g.samples.extend(good);
        let time_unix_s = times(&nc)?;
        let (reported, placeholders) = currents(&nc, t0, &time_unix_s)?;
        g.currents.extend(reported);
        g.placeholders += placeholders;
        if let Some(h) = headings(&nc, "c_heading", &time_unix_s)? {
            g.commanded.0.extend(h.0);
        }
        let measured = match headings(&nc, "m_heading", &time_unix_s)? {
            Some(h) if !h.0.is_empty() => Some(h),
            _ => headings(&nc, "heading", &time_unix_s)?,
        };
        g.measured.0.extend(measured.into_iter().flat_map(|h| h.0));
    }
    let mut deployments: Vec<Deployment> = gliders.into_iter().flat_map(deployments).collect();
    deployments.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(DacRead { deployments, skipped })
}

/// An audit's deployments: the Slocum ones, then the DAC ones that do not repeat them
/// ([`without_repeats`]), with a note for each DAC deployment set aside and for the files
/// skipped as not DAC. The CLI and the page both join their readers here.
pub fn with_dac(mut slocum: Vec<Deployment>, dac: DacRead) -> (Vec<Deployment>, Vec<String>) {
    let mut notes = Vec::new();
    if !dac.skipped.is_empty() {
        notes.push(format!(
            "{} NetCDF files found are not IOOS DAC files and were skipped: {}",
            dac.skipped.len(),
            dac.skipped.join(", ")
        ));
    }
    let (kept, repeats) = without_repeats(&slocum, dac.deployments);
    notes.extend(repeats);
    slocum.extend(kept);
    (slocum, notes)
}

/// `dac` less the deployments that repeat one of `slocum` (overlapping in time, within
/// [`super::DEPLOYMENT_JUMP_M`] in place: profiles written from the same binaries), and a
/// note for each one dropped.
pub fn without_repeats(slocum: &[Deployment], dac: Vec<Deployment>) -> (Vec<Deployment>, Vec<String>) {
    let span = |d: &Deployment| {
        let t = d.fixes.iter().map(|f| f.t_unix_s);
        (
            t.clone().fold(f64::INFINITY, f64::min),
            t.fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let mut notes = Vec::new();
    let kept = dac
        .into_iter()
        .filter(|d| {
            let (a0, a1) = span(d);
            let same = slocum.iter().find(|s| {
                let (b0, b1) = span(s);
                let near = match (d.bbox(), s.bbox()) {
                    (Ok(x), Ok(y)) => super::distance_m(x.center(), y.center()).is_ok_and(|m| m <= super::DEPLOYMENT_JUMP_M),
                    _ => false,
                };
                a0 <= b1 && b0 <= a1 && near
            });
            if let Some(s) = same {
                notes.push(format!(
                    "{}: the same dives as the Slocum deployment {} (overlapping in time and place), audited from the binaries",
                    d.name, s.name
                ));
            }
            same.is_none()
        })
        .collect();
    (kept, notes)
}

/// A dive: its first and last samples and its deepest depth.
#[derive(Clone, Copy)]
struct Dive {
    start: Fix,
    end: Fix,
    max_depth_m: f64,
}

fn fix(s: &GliderSample) -> Fix {
    Fix {
        t_unix_s: s.t_unix_s,
        lat_deg: s.lat_deg,
        lon_deg: s.lon_deg,
    }
}

/// Whether the glider could have surfaced between two samples.
fn surfaced_between(a: &GliderSample, b: &GliderSample) -> bool {
    let gap_s = b.t_unix_s - a.t_unix_s;
    gap_s > SURFACING_GAP_S && gap_s >= (a.depth_m + b.depth_m) / MAX_VERTICAL_MPS + MIN_SURFACE_S
}

/// The dives in time-ordered samples.
fn dives(samples: &[GliderSample]) -> Vec<Dive> {
    let mut out = Vec::new();
    let mut run: Vec<&GliderSample> = Vec::new();
    let mut close = |run: &mut Vec<&GliderSample>| {
        let max_depth_m = run.iter().map(|s| s.depth_m).fold(0.0, f64::max);
        if let (Some(a), Some(b)) = (run.first(), run.last())
            && max_depth_m > DIVE_M
            && b.t_unix_s > a.t_unix_s
        {
            out.push(Dive {
                start: fix(a),
                end: fix(b),
                max_depth_m,
            });
        }
        run.clear();
    };
    for s in samples {
        if run.last().is_some_and(|p| surfaced_between(p, s)) {
            close(&mut run);
        }
        if s.depth_m < SURFACE_M {
            close(&mut run);
        } else {
            run.push(s);
        }
    }
    close(&mut run);
    out
}

/// One glider's deployments.
fn deployments(mut g: Glider) -> Vec<Deployment> {
    g.samples.sort_by(|a, b| a.t_unix_s.total_cmp(&b.t_unix_s));
    g.samples.dedup_by(|b, a| a.t_unix_s == b.t_unix_s);
    g.currents.sort_by(|a, b| a.seen_unix_s.total_cmp(&b.seen_unix_s));
    // A value repeated in every profile of a dive is one report, seen first where it was.
    g.currents.dedup_by(|b, a| a.mps == b.mps);
    let (commanded, commanded_note) = std::mem::take(&mut g.commanded).radians();
    let (measured, measured_note) = std::mem::take(&mut g.measured).radians();
    let mut groups: Vec<Vec<Dive>> = Vec::new();
    for d in dives(&g.samples) {
        match groups.last_mut() {
            Some(v) if v.last().is_some_and(|p| !starts_deployment(&p.end, &d.start)) => v.push(d),
            _ => groups.push(vec![d]),
        }
    }
    let mut notes = vec![
        "segment endpoints are the file's positions at each dive's first and last samples (interpolated between GPS fixes, or dead reckoned, by the file's writer), not GPS fixes; dead-reckoned positions already contain the glider's own current estimate, so persistence scored on them is circular".to_string(),
    ];
    notes.extend(commanded_note.or(measured_note).map(String::from));
    if commanded.0.is_empty() && measured.0.is_empty() {
        notes.push(
            "no heading in the files: each dive is steered by the previous dive's course through the water".into(),
        );
    }
    if g.placeholders > 0 {
        notes.push(format!(
            "{} depth-averaged currents of exactly u = v = 0 taken as placeholders, not currents",
            g.placeholders
        ));
    }
    if g.currents.is_empty() {
        notes.push("no valid depth-averaged current (u, v) in the files: no persistence".into());
    }
    groups
        .into_iter()
        .map(|dives| deployment(&g, &dives, &commanded, &measured, notes.clone()))
        .collect()
}

/// One deployment of `g`: its dives as segments.
fn deployment(g: &Glider, dives: &[Dive], commanded: &Series, measured: &Series, notes: Vec<String>) -> Deployment {
    let name = format!("{}-{}", g.name, stamp(dives[0].start.t_unix_s));
    let (t0, t1) = (dives[0].start.t_unix_s, dives[dives.len() - 1].end.t_unix_s);
    let mut segments: Vec<Segment> = Vec::new();
    for (k, d) in dives.iter().enumerate() {
        let prev = k.checked_sub(1).map(|j| dives[j]);
        let (from, to) = (d.start.t_unix_s, d.end.t_unix_s);
        // Reported within this deployment, before this dive began.
        let persistence_mps = prev.and_then(|_| {
            g.currents
                .iter()
                .rev()
                .find(|c| c.seen_unix_s < from && c.seen_unix_s >= t0)
                .map(|c| c.mps)
        });
        let mean = |h: &Series| circular_mean_deg(h.within(from, to).iter().map(|&(_, a)| (a, 1.0)));
        let steering = if let Some(h) = mean(commanded) {
            Some((h, SteeringSource::CommandedHeading))
        } else if let Some(h) = mean(measured) {
            Some((h, SteeringSource::MeasuredHeading))
        } else {
            prev.and_then(|p| course_through_water_deg(p, persistence_mps))
                .map(|h| (h, SteeringSource::PreviousCourse))
        };
        let Some((heading_deg, source)) = steering else {
            continue;
        };
        segments.push(Segment {
            deployment: name.clone(),
            index: segments.len(),
            start: d.start,
            end: d.end,
            dive_start_unix_s: from,
            max_depth_m: d.max_depth_m,
            steering: Steering::Heading { heading_deg, source },
            persistence_mps,
        });
    }
    Deployment {
        files: g
            .files
            .iter()
            .filter(|f| f.2 >= t0 && f.1 <= t1)
            .map(|f| f.0.clone())
            .collect(),
        fixes: dives.iter().flat_map(|d| [d.start, d.end]).collect(),
        max_depth_m: dives.iter().map(|d| d.max_depth_m).fold(0.0, f64::max),
        segments,
        name,
        fix_source: FixSource::FilePositions,
        notes,
    }
}

/// A dive's course through the water (degrees): its displacement less `current` times
/// its duration, if that moved far enough to have a direction.
fn course_through_water_deg(d: Dive, current: Option<[f64; 2]>) -> Option<f64> {
    let g = inverse(
        d.start.point().to_lonlat("start").ok()?,
        d.end.point().to_lonlat("end").ok()?,
    )
    .ok()?;
    let [u, v] = current.unwrap_or([0.0, 0.0]);
    let duration_s = d.end.t_unix_s - d.start.t_unix_s;
    let east_m = g.distance_m * libm::sin(g.azimuth1_rad) - u * duration_s;
    let north_m = g.distance_m * libm::cos(g.azimuth1_rad) - v * duration_s;
    (libm::hypot(east_m, north_m) >= MIN_COURSE_M).then(|| libm::atan2(east_m, north_m).to_degrees().rem_euclid(360.0))
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
