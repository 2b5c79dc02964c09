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
    let (files, truth, _) = flown(heading, with_uv);
    (files, truth)
}

/// [`deployment`], and the whole deployment as one trajectory file with its currents along
/// time (each at its dive's middle sample).
fn flown(heading: Option<&Heading>, with_uv: bool) -> (Vec<NamedFile>, Vec<Segment>, NamedFile) {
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
        let flown = replay(&seg, &g, Forcing::Uniform(CURRENTS[k.saturating_sub(1)]), kinematic()).unwrap();
        seg.end.lat_deg = flown.predicted.lat_deg;
        seg.end.lon_deg = flown.predicted.lon_deg;
        let n = (DIVE_S / STEP_S) as usize;
        let samples: Vec<Sample> = (0..=n)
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
        let uv = with_uv.then_some((start.t_unix_s + DIVE_S / 2.0, CURRENTS[k]));
        for (p, chunk) in samples.chunks(n / 4 + 1).enumerate() {
            files.push(profile(&format!("synth-{k}-{p}.nc"), chunk, heading, uv));
        }
        along.extend((0..=n).map(|j| match uv {
            Some(uv) if j == n / 2 => uv,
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

#[test]
fn an_engine_flown_deployment_in_profile_files_is_cut_steered_and_recovered() {
    let (files, truth) = deployment(Some(&RAD), true);
    let deployments = read_dac_deployments(files).unwrap();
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
    let (files, _, trajectory) = flown(Some(&RAD), true);
    let profiles = read_dac_deployments(files).unwrap();
    let one = read_dac_deployments(vec![trajectory]).unwrap();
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
    let d = &read_dac_deployments(deployment(Some(&deg), true).0).unwrap()[0];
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
    let d = &read_dac_deployments(deployment(Some(&mislabelled), true).0).unwrap()[0];
    assert!(d.notes.iter().any(|n| n.contains("read as radians")), "{:?}", d.notes);
    assert!((heading(d) - HEADINGS_DEG[1]).abs() < 1e-9);
}

#[test]
fn without_heading_a_dive_is_steered_by_the_previous_course_and_without_uv_has_no_persistence() {
    let (files, truth) = deployment(None, false);
    let d = &read_dac_deployments(files).unwrap()[0];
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
    let ds = read_dac_deployments(files).unwrap();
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
    let err = read_dac_deployments(vec![("grid.nc".into(), bytes)]).unwrap_err();
    assert!(err.to_string().contains("grid.nc"), "{err}");
    let (mut files, _) = deployment(Some(&RAD), true);
    let (name, bytes) = files.swap_remove(3);
    let cut = bytes[..bytes.len() / 2].to_vec();
    let err = read_dac_deployments(vec![(name.clone(), cut)]).unwrap_err();
    assert!(err.to_string().contains(&name), "{err}");
}
