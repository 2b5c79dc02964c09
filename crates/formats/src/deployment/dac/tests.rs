//! Known answers for DAC profile files: a deployment the engine flew, written as profile
//! files the way a DAC writer interpolates positions, is cut into the dives it was made
//! of, steered by the heading written, given the previous dive's current (never its own)
//! and, replayed under it, recovered exactly; heading units, a missing heading, surfacing
//! samples, deployment gaps and bad files.

use glider_core::foundation::geo::BoundingBox;
use glider_core::pipeline::field_audit::{Forcing, Ground, Hypothesis, Vehicle, replay};
use glider_core::vehicle::flight::vehicle::FlightTier;
use netcdf_writer::{NcAttrValue, NcFileBuilder, NcWriteOptions};

use super::*;
use crate::deployment::audit_deployments;
use crate::netcdf::{Decode, NetCdf};

const T0: f64 = 1_655_231_400.0;
const DIVE_S: f64 = 4800.0;
const SURFACING_S: f64 = 1200.0;
const STEP_S: f64 = 30.0;
const HEADINGS_DEG: [f64; 4] = [200.0, 20.0, 290.0, 110.0];
/// Each dive's own depth-averaged current; dive k was flown under dive k-1's.
const CURRENTS: [[f64; 2]; 4] = [[0.10, -0.05], [0.12, -0.07], [-0.04, 0.09], [0.02, 0.15]];

/// A heading variable: values (radians or degrees as stored) and units.
struct Heading<'a> {
    var: &'a str,
    units: &'a str,
    scale: f64,
}

const RAD: Heading = Heading {
    var: "m_heading",
    units: "rad",
    scale: 1.0,
};

/// A file's name and bytes, as the reader takes them.
type NamedFile = (String, Vec<u8>);

struct Sample {
    t: f64,
    lat: f64,
    lon: f64,
    depth: f64,
    heading_rad: f64,
}

/// The depth-averaged current a file reports: one for the profile (scalars), or one value
/// per sample along time, fill where none (a trajectory file).
enum Uv {
    Profile(Option<(f64, [f64; 2])>),
    AlongTime(Vec<(f64, [f64; 2])>),
}

/// One profile file in DAC layout (NetCDF classic).
fn profile(
    name: &str,
    samples: &[Sample],
    heading: Option<&Heading>,
    uv: Option<(f64, [f64; 2])>,
) -> (String, Vec<u8>) {
    dac_file(name, samples, heading, Uv::Profile(uv))
}

/// A DAC file (NetCDF classic) of these samples.
fn dac_file(name: &str, samples: &[Sample], heading: Option<&Heading>, uv: Uv) -> (String, Vec<u8>) {
    let mut b = NcFileBuilder::new();
    b.add_attribute("id", NcAttrValue::Chars("synth-20220614T1830".into()))
        .unwrap();
    let time = b.add_dimension("time", samples.len() as u64).unwrap();
    let columns: [(&str, &str, Vec<f64>); 4] = [
        (
            "time",
            "seconds since 1970-01-01T00:00:00Z",
            samples.iter().map(|s| s.t).collect(),
        ),
        ("lat", "degrees_north", samples.iter().map(|s| s.lat).collect()),
        ("lon", "degrees_east", samples.iter().map(|s| s.lon).collect()),
        ("depth", "m", samples.iter().map(|s| s.depth).collect()),
    ];
    for (var, units, values) in columns {
        let v = b.add_variable::<f64>(var, &[time]).unwrap();
        b.add_variable_attribute(v, "units", NcAttrValue::Chars(units.into()))
            .unwrap();
        b.write_variable(v, &values).unwrap();
    }
    if let Some(h) = heading {
        let v = b.add_variable::<f64>(h.var, &[time]).unwrap();
        b.add_variable_attribute(v, "units", NcAttrValue::Chars(h.units.into()))
            .unwrap();
        let values: Vec<f64> = samples.iter().map(|s| s.heading_rad * h.scale).collect();
        b.write_variable(v, &values).unwrap();
    }
    let (dims, rows): (Vec<_>, Vec<(f64, [f64; 2])>) = match uv {
        Uv::Profile(uv) => (vec![], vec![uv.unwrap_or((f64::NAN, [f64::NAN; 2]))]),
        Uv::AlongTime(rows) => (vec![time], rows),
    };
    let columns: [(&str, Vec<f64>); 3] = [
        ("u", rows.iter().map(|r| r.1[0]).collect()),
        ("v", rows.iter().map(|r| r.1[1]).collect()),
        ("time_uv", rows.iter().map(|r| r.0).collect()),
    ];
    for (var, values) in columns {
        let id = b.add_variable::<f64>(var, &dims).unwrap();
        if var == "time_uv" {
            b.add_variable_attribute(
                id,
                "units",
                NcAttrValue::Chars("seconds since 1970-01-01T00:00:00Z".into()),
            )
            .unwrap();
        }
        b.write_variable(id, &values).unwrap();
    }
    (name.to_string(), b.to_vec(NcWriteOptions::classic()).unwrap().1)
}

fn ground() -> Ground {
    Ground::open_water(BoundingBox::new(-123.8, 48.3, -123.1, 49.0).unwrap(), 400.0).unwrap()
}

/// The audit's reference kinematic vehicle (its first variant).
fn kinematic() -> Vehicle {
    Vehicle {
        tier: FlightTier::Kinematic,
        speed_mps: None,
    }
}

/// A yo from 3 m to 150 m and back, twice, over [`DIVE_S`].
fn depth_at(t_in_dive_s: f64) -> f64 {
    let half = DIVE_S / 4.0;
    let phase = (t_in_dive_s % (2.0 * half)) / half;
    3.0 + 147.0 * if phase <= 1.0 { phase } else { 2.0 - phase }
}

/// The deployment: dive k starts where dive k-1 ended, flown by the engine under
/// `CURRENTS[k-1]` (`CURRENTS[0]` for the first), positions in between interpolated
/// linearly in time as a DAC writer does between GPS fixes; four profile files per dive.
fn deployment(heading: Option<&Heading>, with_uv: bool) -> (Vec<NamedFile>, Vec<Segment>) {
    let uv = if with_uv { UvMode::Own } else { UvMode::None };
    let (files, truth, _) = flown(heading, uv, CURRENTS, &|_, _| true);
    (files, truth)
}

/// Which current a dive's profiles carry.
#[derive(Clone, Copy, PartialEq)]
enum UvMode {
    /// None.
    None,
    /// The dive's own (delayed-mode files).
    Own,
    /// The previous dive's (real-time files: the latest the glider had).
    Previous,
}

/// [`deployment`] with the currents given, and the whole deployment as one trajectory file
/// with its currents along time (each at its dive's middle sample).
/// `keep(k, t_in_dive_s)` says which samples of dive k are written.
fn flown(
    heading: Option<&Heading>,
    mode: UvMode,
    currents: [[f64; 2]; 4],
    keep: &dyn Fn(usize, f64) -> bool,
) -> (Vec<NamedFile>, Vec<Segment>, NamedFile) {
    let g = ground();
    let mut start = Fix {
        t_unix_s: T0,
        lat_deg: 48.65,
        lon_deg: -123.47,
    };
    let (mut files, mut truth) = (Vec::new(), Vec::new());
    let (mut all, mut along): (Vec<Sample>, Vec<(f64, [f64; 2])>) = (Vec::new(), Vec::new());
    for (k, heading_deg) in HEADINGS_DEG.into_iter().enumerate() {
        let mut seg = Segment {
            deployment: "synth".into(),
            index: k,
            start,
            end: Fix {
                t_unix_s: start.t_unix_s + DIVE_S,
                ..start
            },
            dive_start_unix_s: start.t_unix_s,
            max_depth_m: 150.0,
            steering: Steering::Heading {
                heading_deg,
                source: SteeringSource::MeasuredHeading,
            },
            persistence_mps: None,
        };
        let flown = replay(&seg, &g, Forcing::Uniform(currents[k.saturating_sub(1)]), kinematic()).unwrap();
        seg.end.lat_deg = flown.predicted.lat_deg;
        seg.end.lon_deg = flown.predicted.lon_deg;
        let n = (DIVE_S / STEP_S) as usize;
        let samples: Vec<Sample> = (0..=n)
            .filter(|&j| keep(k, j as f64 * STEP_S))
            .map(|j| {
                let f = j as f64 / n as f64;
                Sample {
                    t: start.t_unix_s + j as f64 * STEP_S,
                    lat: start.lat_deg + f * (seg.end.lat_deg - start.lat_deg),
                    lon: start.lon_deg + f * (seg.end.lon_deg - start.lon_deg),
                    depth: depth_at(j as f64 * STEP_S),
                    heading_rad: heading_deg.to_radians(),
                }
            })
            .collect();
        let carried = match mode {
            UvMode::None => None,
            UvMode::Own => Some(currents[k]),
            UvMode::Previous => k.checked_sub(1).map(|j| currents[j]),
        };
        let uv = carried.map(|c| (start.t_unix_s + DIVE_S / 2.0, c));
        for (p, chunk) in samples.chunks(samples.len() / 4 + 1).enumerate() {
            files.push(profile(&format!("synth-{k}-{p}.nc"), chunk, heading, uv));
        }
        along.extend((0..samples.len()).map(|j| match uv {
            Some(uv) if j == samples.len() / 2 => uv,
            _ => (f64::NAN, [f64::NAN; 2]),
        }));
        all.extend(samples);
        start = Fix {
            t_unix_s: seg.end.t_unix_s + SURFACING_S,
            ..seg.end
        };
        truth.push(seg);
    }
    let trajectory = dac_file("synth-trajectory.nc", &all, heading, Uv::AlongTime(along));
    (files, truth, trajectory)
}

/// Reads named files (each required to be DAC).
fn read(files: Vec<NamedFile>) -> Vec<Deployment> {
    read_dac_deployments(required(files)).unwrap().deployments
}

fn required(files: Vec<NamedFile>) -> Vec<DacFile> {
    files
        .into_iter()
        .map(|(name, bytes)| DacFile {
            name,
            bytes,
            required: true,
        })
        .collect()
}

#[test]
fn an_engine_flown_deployment_in_profile_files_is_cut_steered_and_recovered() {
    let (files, truth) = deployment(Some(&RAD), true);
    let deployments = read(files);
    assert_eq!(deployments.len(), 1);
    let d = &deployments[0];
    assert_eq!(d.name, "synth-20220614T1830");
    assert_eq!(d.fix_source, FixSource::FilePositions);
    assert_eq!(d.files.len(), 16);
    assert_eq!(d.segments.len(), 4);
    for (s, t) in d.segments.iter().zip(&truth) {
        assert_eq!((s.start, s.end), (t.start, t.end), "{}", s.label());
        let Steering::Heading { heading_deg, source } = s.steering else {
            panic!("heading steering expected");
        };
        assert_eq!(source, SteeringSource::MeasuredHeading);
        let Steering::Heading { heading_deg: want, .. } = t.steering else {
            unreachable!()
        };
        assert!((heading_deg - want).abs() < 1e-9, "{heading_deg} vs {want}");
        assert!((s.max_depth_m - 150.0).abs() < 1e-9);
    }
    // The previous dive's current, never the dive's own.
    let got: Vec<Option<[f64; 2]>> = d.segments.iter().map(|s| s.persistence_mps).collect();
    assert_eq!(got, vec![None, Some(CURRENTS[0]), Some(CURRENTS[1]), Some(CURRENTS[2])]);
    let audited = audit_deployments(&deployments, &[ground()], &|_| None, &mut |_, _| {}).unwrap();
    for a in &audited[0].segments {
        let k = a.segment.index;
        let drift_m = libm::hypot(CURRENTS[k.saturating_sub(1)][0], CURRENTS[k.saturating_sub(1)][1]) * DIVE_S;
        let still = a.error_m(0, Hypothesis::NoCurrent).unwrap();
        assert!(
            (still - drift_m).abs() < 0.05 * drift_m,
            "dive {k}: {still} vs drift {drift_m}"
        );
        if k > 0 {
            let p = a.error_m(0, Hypothesis::Persistence).unwrap();
            assert!(p < 1e-6, "dive {k}: persistence misses by {p} m");
        }
    }
}

#[test]
fn a_trajectory_file_with_currents_along_time_reads_as_its_profiles_do() {
    let (files, _, trajectory) = flown(Some(&RAD), UvMode::Own, CURRENTS, &|_, _| true);
    let profiles = read(files);
    let one = read(vec![trajectory]);
    assert_eq!(one[0].segments, profiles[0].segments);
    assert_eq!(one[0].files, vec!["synth-trajectory.nc".to_string()]);
}

#[test]
fn heading_units_are_read_and_radians_labelled_degrees_are_caught() {
    let deg = Heading {
        var: "heading",
        units: "degrees",
        scale: 180.0 / std::f64::consts::PI,
    };
    let d = &read(deployment(Some(&deg), true).0)[0];
    assert!(d.notes.iter().all(|n| !n.contains("radians")), "{:?}", d.notes);
    let heading = |d: &Deployment| match d.segments[1].steering {
        Steering::Heading { heading_deg, .. } => heading_deg,
        _ => f64::NAN,
    };
    assert!((heading(d) - HEADINGS_DEG[1]).abs() < 1e-9);
    // pyglider writes radians under "degrees": every value in [0, 2π] over many samples.
    let mislabelled = Heading {
        var: "heading",
        units: "degrees",
        scale: 1.0,
    };
    let d = &read(deployment(Some(&mislabelled), true).0)[0];
    assert!(d.notes.iter().any(|n| n.contains("read as radians")), "{:?}", d.notes);
    assert!((heading(d) - HEADINGS_DEG[1]).abs() < 1e-9);
}

#[test]
fn without_heading_a_dive_is_steered_by_the_previous_course_and_without_uv_has_no_persistence() {
    let (files, truth) = deployment(None, false);
    let d = &read(files)[0];
    // The first dive has no previous course and is not replayed.
    assert_eq!(d.segments.len(), 3);
    assert!(d.notes.iter().any(|n| n.contains("previous dive's course")));
    assert!(d.notes.iter().any(|n| n.contains("no persistence")));
    for (s, prev) in d.segments.iter().zip(&truth) {
        assert_eq!(s.start, truth[s.index + 1].start);
        assert_eq!(s.persistence_mps, None);
        let Steering::Heading { heading_deg, source } = s.steering else {
            panic!()
        };
        assert_eq!(source, SteeringSource::PreviousCourse);
        let g = inverse(
            prev.start.point().to_lonlat("a").unwrap(),
            prev.end.point().to_lonlat("b").unwrap(),
        )
        .unwrap();
        assert!((heading_deg - g.azimuth1_rad.to_degrees().rem_euclid(360.0)).abs() < 1e-9);
    }
}

#[test]
fn surface_samples_and_long_gaps_cut_dives_and_deployments() {
    let sample = |t: f64, depth: f64, lon: f64| Sample {
        t,
        lat: 48.6,
        lon,
        depth,
        heading_rad: 1.0,
    };
    // Two dives joined by a surface sample with no gap, then a day's silence.
    let mut a: Vec<Sample> = (0..40).map(|j| sample(T0 + 60.0 * j as f64, 50.0, -123.5)).collect();
    a.push(sample(T0 + 2400.0, 0.5, -123.49));
    a.extend((41..80).map(|j| sample(T0 + 60.0 * j as f64, 50.0, -123.48)));
    let b: Vec<Sample> = (0..40)
        .map(|j| sample(T0 + 86_400.0 + 60.0 * j as f64, 50.0, -123.4))
        .collect();
    // A run that never goes below the dive depth is no dive.
    let c: Vec<Sample> = (0..10)
        .map(|j| sample(T0 + 90_000.0 + 60.0 * j as f64, 4.0, -123.4))
        .collect();
    let files = vec![
        profile("a.nc", &a, Some(&RAD), None),
        profile("b.nc", &b, Some(&RAD), None),
        profile("c.nc", &c, Some(&RAD), None),
    ];
    let ds = read(files);
    assert_eq!(ds.len(), 2, "{:?}", ds.iter().map(|d| &d.name).collect::<Vec<_>>());
    assert_eq!(ds[0].segments.len(), 2);
    assert_eq!(ds[0].segments[0].end.t_unix_s, T0 + 39.0 * 60.0);
    assert_eq!(ds[0].segments[1].start.t_unix_s, T0 + 41.0 * 60.0);
    assert_eq!(ds[1].segments.len(), 1);
    assert_eq!(ds[1].files, vec!["b.nc".to_string()]);
}

#[test]
fn a_file_that_is_not_dac_or_is_cut_short_is_named() {
    let mut b = NcFileBuilder::new();
    let d = b.add_dimension("x", 3).unwrap();
    let v = b.add_variable::<f64>("temperature", &[d]).unwrap();
    b.write_variable(v, &[1.0, 2.0, 3.0]).unwrap();
    let bytes = b.to_vec(NcWriteOptions::classic()).unwrap().1;
    let err = read_dac_deployments(required(vec![("grid.nc".into(), bytes.clone())])).unwrap_err();
    assert!(err.to_string().contains("grid.nc"), "{err}");
    let (mut files, _) = deployment(Some(&RAD), true);
    let (name, bytes) = files.swap_remove(3);
    let cut = bytes[..bytes.len() / 2].to_vec();
    let err = read_dac_deployments(required(vec![(name.clone(), cut)])).unwrap_err();
    assert!(err.to_string().contains(&name), "{err}");
}

/// Real-time files carry the previous dive's current in this dive's profiles: first seen
/// in dive k, it may be dive k's own, so dive k gets the one seen before it (dive k-2's).
#[test]
fn real_time_currents_are_used_only_from_before_the_dive() {
    let (files, _, _) = flown(Some(&RAD), UvMode::Previous, CURRENTS, &|_, _| true);
    let d = &read(files)[0];
    let got: Vec<Option<[f64; 2]>> = d.segments.iter().map(|s| s.persistence_mps).collect();
    assert_eq!(got, vec![None, None, Some(CURRENTS[0]), Some(CURRENTS[1])]);
}

/// A gap of several minutes at depth (thinned or QC-dropped samples) is no surfacing: the
/// dive stays whole, and its own current cannot reach its second half. A gap the glider
/// could have surfaced in splits it.
#[test]
fn a_gap_at_depth_does_not_split_a_dive() {
    // 540 s missing in dive 1, from 76 m down to 140 m: too short to climb out and back.
    let deep = |k: usize, t: f64| !(k == 1 && t > 600.0 && t < 1140.0);
    let (files, truth, _) = flown(Some(&RAD), UvMode::Own, CURRENTS, &deep);
    let d = &read(files)[0];
    assert_eq!(d.segments.len(), 4);
    assert_eq!((d.segments[1].start, d.segments[1].end), (truth[1].start, truth[1].end));
    assert_eq!(d.segments[2].persistence_mps, Some(CURRENTS[1]));
    // 40 minutes missing around the yo's shallow turn (3 m): it could have surfaced.
    let turn = |k: usize, t: f64| !(k == 1 && t > 1230.0 && t < 3630.0);
    let (files, _, _) = flown(Some(&RAD), UvMode::Own, CURRENTS, &turn);
    assert_eq!(read(files)[0].segments.len(), 5);
}

/// A placeholder u = v = 0 and currents flagged bad are no currents; `c_heading` steers
/// before `m_heading`.
#[test]
fn placeholder_and_flagged_currents_are_dropped_and_commanded_heading_wins() {
    let sample = |t: f64, depth: f64| Sample {
        t,
        lat: 48.6,
        lon: -123.5 + 1e-5 * (t - T0),
        depth,
        heading_rad: 0.5,
    };
    let dive = |k: usize| -> Vec<Sample> {
        let t0 = T0 + 5000.0 * k as f64;
        (0..60).map(|j| sample(t0 + 60.0 * j as f64, 40.0)).collect()
    };
    let mut b = profile("a.nc", &dive(0), Some(&RAD), Some((T0, [0.0, 0.0])));
    let flagged = profile("b.nc", &dive(1), Some(&RAD), Some((T0 + 5000.0, [0.2, 0.1])));
    let c = profile("c.nc", &dive(2), Some(&RAD), None);
    let commanded = Heading {
        var: "c_heading",
        units: "rad",
        scale: 2.0,
    };
    let d = profile("d.nc", &dive(3), Some(&commanded), None);
    // b's u is flagged 4 (fail): written as a second file with the flag variable added.
    b.0 = "a.nc".into();
    let flagged = with_flag(flagged);
    let ds = read(vec![b, flagged, c, d]);
    let d0 = &ds[0];
    assert!(
        d0.segments.iter().all(|s| s.persistence_mps.is_none()),
        "{:?}",
        d0.segments
    );
    assert!(d0.notes.iter().any(|n| n.contains("placeholders")), "{:?}", d0.notes);
    let Steering::Heading { heading_deg, source } = d0.segments[3].steering else {
        panic!()
    };
    assert_eq!(source, SteeringSource::CommandedHeading);
    assert!((heading_deg - 1.0f64.to_degrees()).abs() < 1e-9);
}

/// The same profile file with `u_qc` = `v_qc` = 4 (fail).
fn with_flag((name, bytes): NamedFile) -> NamedFile {
    let nc = NetCdf::from_bytes(&name, bytes, Limits::default()).unwrap();
    let time = nc.read("time", None, Decode::Cf).unwrap();
    let mut b = NcFileBuilder::new();
    b.add_attribute("id", NcAttrValue::Chars("synth-20220614T1830".into()))
        .unwrap();
    let dim = b.add_dimension("time", time.len() as u64).unwrap();
    for var in ["time", "lat", "lon", "depth", "m_heading"] {
        let v = b.add_variable::<f64>(var, &[dim]).unwrap();
        if let Some(u) = nc.attr_text(var, "units") {
            b.add_variable_attribute(v, "units", NcAttrValue::Chars(u)).unwrap();
        }
        b.write_variable(v, &nc.read(var, None, Decode::Cf).unwrap()).unwrap();
    }
    for var in ["u", "v", "time_uv"] {
        let v = b.add_variable::<f64>(var, &[]).unwrap();
        b.write_variable(v, &nc.read(var, None, Decode::Cf).unwrap()).unwrap();
    }
    for var in ["u_qc", "v_qc"] {
        let v = b.add_variable::<i8>(var, &[]).unwrap();
        b.write_variable(v, &[4i8]).unwrap();
    }
    (name, b.to_vec(NcWriteOptions::classic()).unwrap().1)
}

/// Without a heading the previous dive's course *through the water* steers: its
/// displacement less the current it reported, so under one uniform current the glider's
/// own heading comes back, not its course over ground.
#[test]
fn the_previous_course_is_taken_through_the_water() {
    let uniform = [CURRENTS[1]; 4];
    let (files, truth, _) = flown(None, UvMode::Own, uniform, &|_, _| true);
    let d = &read(files)[0];
    assert_eq!(d.segments.len(), 3);
    for s in &d.segments {
        let Steering::Heading { heading_deg, source } = s.steering else {
            panic!()
        };
        assert_eq!(source, SteeringSource::PreviousCourse);
        let want = HEADINGS_DEG[s.index];
        let prev = &truth[s.index];
        let over_ground = inverse(
            prev.start.point().to_lonlat("a").unwrap(),
            prev.end.point().to_lonlat("b").unwrap(),
        )
        .unwrap()
        .azimuth1_rad
        .to_degrees()
        .rem_euclid(360.0);
        let off = |a: f64| (a - want + 540.0).rem_euclid(360.0) - 180.0;
        assert!(
            off(heading_deg).abs() < 0.05,
            "dive {}: {heading_deg} vs {want}",
            s.index
        );
        assert!(
            off(over_ground).abs() > 3.0,
            "the course over ground differs: {over_ground}"
        );
    }
}

/// Two gliders, a file given twice, a file with no good sample, a non-ASCII trajectory and
/// degrees labelled radians.
#[test]
fn odd_collections_of_files_are_read_without_harm() {
    let (files, _) = deployment(Some(&RAD), true);
    let once = read(files.clone());
    let mut twice = files.clone();
    twice.push(files[5].clone());
    assert_eq!(read(twice)[0].segments, once[0].segments);
    let nan: Vec<Sample> = (0..10)
        .map(|j| Sample {
            t: T0 + j as f64,
            lat: f64::NAN,
            lon: f64::NAN,
            depth: 50.0,
            heading_rad: 0.0,
        })
        .collect();
    let mut all = files.clone();
    all.push(profile("empty.nc", &nan, Some(&RAD), None));
    let mut other = profile("other.nc", &nan, Some(&RAD), None);
    other.1 = rename(other.1, "gliderø-1234567é");
    all.push(other);
    assert_eq!(read(all).len(), 1);
    let degrees = Heading {
        var: "m_heading",
        units: "rad",
        scale: 180.0 / std::f64::consts::PI,
    };
    let d = &read(deployment(Some(&degrees), true).0)[0];
    assert!(d.notes.iter().any(|n| n.contains("read as degrees")), "{:?}", d.notes);
    let Steering::Heading { heading_deg, .. } = d.segments[0].steering else {
        panic!()
    };
    assert!((heading_deg - HEADINGS_DEG[0]).abs() < 1e-9);
}

/// The file with its global `id` replaced.
fn rename(bytes: Vec<u8>, id: &str) -> Vec<u8> {
    let old = b"synth-20220614T1830";
    let at = bytes.windows(old.len()).position(|w| w == old).unwrap();
    let mut out = bytes[..at].to_vec();
    // Same byte length keeps the classic header's offsets valid.
    let mut new = id.as_bytes().to_vec();
    new.resize(old.len(), b'x');
    out.extend(new);
    out.extend(&bytes[at + old.len()..]);
    out
}
