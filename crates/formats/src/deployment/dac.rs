//! IOOS Glider DAC profile files as deployments for the field audit. A DAC file carries
//! the glider's samples (time, position, depth) and the depth-averaged current of the
//! dive it belongs to (`u`, `v` at `time_uv`), but no raw GPS fix and, as a rule, no
//! commanded heading or waypoint. The rules, in docs/field-audit.md:
//!
//! * every file is read by the DAC importer ([`import_glider_dac`]); its good samples
//!   (QARTOD, position and depth present) are merged per glider (`trajectory` less its
//!   trailing date) in time order;
//! * a **dive** is a run of samples deeper than [`SURFACE_M`] with no two consecutive
//!   samples more than [`SURFACING_GAP_S`] apart (profile files leave the surface out, so
//!   a surfacing shows as a gap) that reaches below [`DIVE_M`]; its endpoints are the
//!   file's positions at its first and last samples ([`FixSource::FilePositions`]:
//!   interpolated between GPS fixes or dead reckoned by whoever wrote the file, and timed
//!   at those samples, not at a fix). Dives split into deployments as Slocum fixes do;
//! * **steering**: the circular mean of `c_heading` samples in the dive, else of
//!   `m_heading` or `heading`, else the previous dive's course over ground (never this
//!   dive's, which is the displacement being predicted). Headings are radians where the
//!   units say so or say nothing; labelled degrees but all within [0, 2π] over at least
//!   [`RADIAN_EVIDENCE`] samples they are read as radians, with a note (pyglider writes
//!   radians under "degrees");
//! * **persistence**: the last depth-averaged current whose `time_uv` lies from the
//!   previous dive's start to this dive's start: the previous dive's own, or one reported
//!   at the surfacing between. This dive's own has its `time_uv` inside it and is never
//!   used.

use glider_core::foundation::geo::inverse;
use glider_core::pipeline::field_audit::{Fix, FixSource, Segment, Steering, SteeringSource};

use super::{DIVE_M, Deployment, DeploymentError, SURFACE_M, circular_mean_deg, stamp, starts_deployment};
use crate::Limits;
use crate::cf::ConventionError;
use crate::import::glider_dac::{GliderSample, import_glider_dac, time_units};
use crate::netcdf::{Decode, NetCdf};

/// Consecutive samples further apart than this (s) have a surfacing between them.
pub const SURFACING_GAP_S: f64 = 300.0;
/// Heading samples labelled degrees needed, all within [0, 2π], to read them as radians.
pub const RADIAN_EVIDENCE: usize = 50;
/// A previous dive shorter than this over ground (m) gives no course to steer by.
const MIN_COURSE_M: f64 = 20.0;

/// Heading samples of one variable: (Unix s, value as stored, whether its units say degrees).
#[derive(Default)]
struct Headings(Vec<(f64, f64, bool)>);

impl Headings {
    /// Radians, and whether degree-labelled values were taken as radians.
    fn radians(mut self) -> (Vec<(f64, f64)>, bool) {
        self.0.sort_by(|a, b| a.0.total_cmp(&b.0));
        let labelled: Vec<f64> = self.0.iter().filter(|h| h.2).map(|h| h.1).collect();
        let mislabelled = labelled.len() >= RADIAN_EVIDENCE
            && labelled
                .iter()
                .all(|&h| (0.0..=std::f64::consts::TAU + 1e-9).contains(&h));
        let out = self
            .0
            .into_iter()
            .map(|(t, h, deg)| (t, if deg && !mislabelled { h.to_radians() } else { h }))
            .collect();
        (out, mislabelled)
    }

    /// Circular mean (degrees) of the samples in `[from, to]`.
    fn mean_deg(samples: &[(f64, f64)], from: f64, to: f64) -> Option<f64> {
        circular_mean_deg(samples.iter().filter(|h| h.0 >= from && h.0 <= to).map(|h| (h.1, 1.0)))
    }
}

/// A depth-averaged current the file reports, at its `time_uv`.
struct Reported {
    t_unix_s: f64,
    u_mps: f64,
    v_mps: f64,
}

/// One glider's samples over its files.
#[derive(Default)]
struct Glider {
    name: String,
    files: Vec<(String, f64, f64)>,
    samples: Vec<GliderSample>,
    currents: Vec<Reported>,
    commanded: Headings,
    measured: Headings,
}

/// `dfo-rosie713-20190615` → `dfo-rosie713`: the trajectory less a trailing date.
fn glider_of(trajectory: &str) -> String {
    match trajectory.rsplit_once('-') {
        Some((g, date)) if !g.is_empty() && date.len() >= 8 && date[..8].chars().all(|c| c.is_ascii_digit()) => {
            g.to_string()
        }
        _ => trajectory.to_string(),
    }
}

/// A heading variable's samples, if the file has it on the time axis.
fn headings(nc: &NetCdf, var: &str) -> Result<Option<Headings>, ConventionError> {
    if !nc.has_variable(var) {
        return Ok(None);
    }
    let time = nc.read("time", None, Decode::Cf)?;
    let values = nc.read(var, None, Decode::Cf)?;
    if values.len() != time.len() {
        return Ok(None);
    }
    let units = nc.attr_text(var, "units").unwrap_or_default().to_ascii_lowercase();
    let degrees = units.starts_with("deg");
    let tu = time_units(nc, "time")?;
    Ok(Some(Headings(
        time.iter()
            .zip(values)
            .filter_map(|(&t, h)| Some((tu.to_unix_s(t).ok()?, h, degrees)))
            .filter(|h| h.0.is_finite() && h.1.is_finite())
            .collect(),
    )))
}

/// Every depth-averaged current in a file: `u`, `v`, `time_uv` are scalars in a profile
/// file and arrays along time (mostly fill) in a trajectory file.
fn currents(nc: &NetCdf) -> Result<Vec<Reported>, ConventionError> {
    if !["u", "v", "time_uv"].iter().all(|v| nc.has_variable(v)) {
        return Ok(Vec::new());
    }
    let read = |v: &str| nc.read(v, None, Decode::Cf);
    let (u, v, t) = (read("u")?, read("v")?, read("time_uv")?);
    let tu = time_units(nc, "time_uv")?;
    Ok(u.iter()
        .zip(&v)
        .zip(&t)
        .filter(|((u, v), t)| u.is_finite() && v.is_finite() && t.is_finite())
        .filter_map(|((&u_mps, &v_mps), &t)| {
            Some(Reported {
                t_unix_s: tu.to_unix_s(t).ok()?,
                u_mps,
                v_mps,
            })
        })
        .collect())
}

/// Reads IOOS DAC profile files, or a trajectory file holding a whole deployment, into
/// deployments.
pub fn read_dac_deployments(files: Vec<(String, Vec<u8>)>) -> Result<Vec<Deployment>, DeploymentError> {
    let mut gliders: Vec<Glider> = Vec::new();
    for (name, bytes) in files {
        let nc = NetCdf::from_bytes(&name, bytes, Limits::default()).map_err(ConventionError::from)?;
        let dac = import_glider_dac(&nc)?;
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
            .filter(|s| s.is_good() && s.depth_m.is_finite() && s.t_unix_s.is_finite())
            .collect();
        let (t0, t1) = good.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
            (a.min(s.t_unix_s), b.max(s.t_unix_s))
        });
        g.files.push((name.clone(), t0, t1));
        g.samples.extend(good);
        g.currents.extend(currents(&nc)?);
        if let Some(h) = headings(&nc, "c_heading")? {
            g.commanded.0.extend(h.0);
        }
        let measured = match headings(&nc, "m_heading")? {
            Some(h) if !h.0.is_empty() => Some(h),
            _ => headings(&nc, "heading")?,
        };
        g.measured.0.extend(measured.into_iter().flat_map(|h| h.0));
    }
    let mut out: Vec<Deployment> = gliders.into_iter().flat_map(deployments).collect();
    out.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(out)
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
        if run.last().is_some_and(|p| s.t_unix_s - p.t_unix_s > SURFACING_GAP_S) {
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
    g.currents.retain(|c| {
        c.t_unix_s.is_finite() && c.u_mps.is_finite() && c.v_mps.is_finite() && libm::hypot(c.u_mps, c.v_mps) < 3.0
    });
    g.currents.sort_by(|a, b| a.t_unix_s.total_cmp(&b.t_unix_s));
    let (commanded, commanded_rad) = std::mem::take(&mut g.commanded).radians();
    let (measured, measured_rad) = std::mem::take(&mut g.measured).radians();
    let mut groups: Vec<Vec<Dive>> = Vec::new();
    for d in dives(&g.samples) {
        match groups.last_mut() {
            Some(v) if v.last().is_some_and(|p| !starts_deployment(&p.end, &d.start)) => v.push(d),
            _ => groups.push(vec![d]),
        }
    }
    let mut notes = vec![
        "segment endpoints are the file's positions at each dive's first and last samples (interpolated between GPS fixes, or dead reckoned, by the file's writer), not GPS fixes".to_string(),
    ];
    if commanded_rad || measured_rad {
        notes.push(format!(
            "heading read as radians though its units say degrees: every value lies within [0, 2π] (at least {RADIAN_EVIDENCE} samples)"
        ));
    }
    if commanded.is_empty() && measured.is_empty() {
        notes.push("no heading in the files: each dive is steered by the previous dive's course over ground".into());
    }
    if g.currents.is_empty() {
        notes.push("no valid depth-averaged current (u, v) in the files: no persistence".into());
    }
    groups
        .into_iter()
        .map(|dives| {
            let name = format!("{}-{}", g.name, stamp(dives[0].start.t_unix_s));
            let (t0, t1) = (dives[0].start.t_unix_s, dives[dives.len() - 1].end.t_unix_s);
            let mut segments: Vec<Segment> = Vec::new();
            for (k, d) in dives.iter().enumerate() {
                let prev = k.checked_sub(1).map(|j| dives[j]);
                let (from, to) = (d.start.t_unix_s, d.end.t_unix_s);
                let steering = if let Some(h) = Headings::mean_deg(&commanded, from, to) {
                    Some((h, SteeringSource::CommandedHeading))
                } else if let Some(h) = Headings::mean_deg(&measured, from, to) {
                    Some((h, SteeringSource::MeasuredHeading))
                } else {
                    prev.and_then(course_deg).map(|h| (h, SteeringSource::PreviousCourse))
                };
                let Some((heading_deg, source)) = steering else {
                    continue;
                };
                let persistence_mps = prev.and_then(|p| {
                    g.currents
                        .iter()
                        .rev()
                        .find(|c| c.t_unix_s >= p.start.t_unix_s && c.t_unix_s < from)
                        .map(|c| [c.u_mps, c.v_mps])
                });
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
                notes: notes.clone(),
            }
        })
        .collect()
}

/// A dive's course over ground (degrees), if it went far enough to have one.
fn course_deg(d: Dive) -> Option<f64> {
    let g = inverse(
        d.start.point().to_lonlat("start").ok()?,
        d.end.point().to_lonlat("end").ok()?,
    )
    .ok()?;
    (g.distance_m >= MIN_COURSE_M).then(|| g.azimuth1_rad.to_degrees().rem_euclid(360.0))
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
