//! The plan-to-observation contract: the information boundary, artifact round trips,
//! and fleets.

use glider_core::foundation::geo::GeoPoint;
use glider_core::foundation::grid::{Field4, SupportPolicy};
use glider_core::foundation::provenance::Provenance;
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners::Direct;
use glider_core::science::reference::ReferenceField;

fn file<'a>(files: &'a [glider_core::pipeline::artifact::ArtifactFile], name: &str) -> &'a [u8] {
    &files.iter().find(|f| f.name == name).unwrap().bytes
}

/// A warm anomaly (°C): 0.5 everywhere plus a 1.5 °C Gaussian bump of 15 km radius at
/// `center`, so that it has structure a planner could follow if it ever saw it.
fn anomaly_c(lon_deg: f64, lat_deg: f64, center: GeoPoint) -> f64 {
    0.5 + 1.5 * bump(lon_deg, lat_deg, center)
}

/// 1 at `center`, falling off over about 15 km.
fn bump(lon_deg: f64, lat_deg: f64, center: GeoPoint) -> f64 {
    let dx_km = (lon_deg - center.lon_deg) * 111.32 * center.lat_deg.to_radians().cos();
    let dy_km = (lat_deg - center.lat_deg) * 110.57;
    (-(dx_km * dx_km + dy_km * dy_km) / (2.0 * 15.0 * 15.0)).exp()
}

/// `field` with `f(old value, lon, lat)` applied at every node.
fn map_field(field: &Field4, f: impl Fn(f64, f64, f64) -> f64) -> Field4 {
    let mut out = field.clone();
    let a = &field.axes;
    for it in 0..a.time_s.len() {
        for iz in 0..a.depth_m.len() {
            for j in 0..a.geometry.lat.len {
                for i in 0..a.geometry.lon.len {
                    let k = a.index(it, iz, j, i);
                    let v = f(
                        f64::from(field.values[k]),
                        a.geometry.lon.value(i),
                        a.geometry.lat.value(j),
                    );
                    out.values[k] = v as f32;
                }
            }
        }
    }
    out
}

/// Planners that read a scalar field of their view (prior, uncertainty, sampling value):
/// the only way a leaked reference could reach a plan. Every registered planner is
/// classified by the test below.
const FIELD_READERS: [&str; 1] = ["science-astar"];

/// The information boundary, for every registered planner: swapping the hidden reference
/// for another (the prior plus a structured warm anomaly) changes what the evaluator
/// scores (observations, result, fingerprint) and never the plan or the trajectory.
///
/// The plan half can only fail for a planner that reads something a leaked reference
/// would show up in, so each planner also flies an episode where the same anomaly is put
/// into the fields its view does hold (prior, uncertainty, sampling value): a simulated
/// leak. science-astar routes by sampling value and uncertainty, and its plan must change
/// under that leak, so its unchanged plan under the real swap is evidence the boundary
/// held. The other planners read only bathymetry, masks, currents and the mission, so for
/// them the plan half holds by construction and the swap tests their trajectories and the
/// scoring; the test asserts that they ignore the leak too, so a planner that starts
/// reading a field (or a new one) must be added to `FIELD_READERS` and so checked.
#[test]
fn changing_the_reference_changes_scores_but_never_plans_or_trajectories_for_every_planner() {
    let ep = glider_tests::csf();
    let env = ep.environment().clone();
    // 0.12° east of the middle of the deployment-recovery line, in water a science route
    // can bend to.
    let g = &ep.mission().fleet[0];
    let center = GeoPoint::new(
        0.5 * (g.deployment.lon_deg + g.recovery.lon_deg) + 0.12,
        0.5 * (g.deployment.lat_deg + g.recovery.lat_deg),
    );
    let reference = ReferenceField::new(
        map_field(&env.prior.field, |v, lon, lat| v + anomaly_c(lon, lat, center)),
        SupportPolicy::default(),
        Provenance::generator("prior_plus_warm_anomaly", &()),
    )
    .unwrap();
    let swapped = ep
        .with_environment(env.clone().with_reference(reference).unwrap())
        .unwrap();
    let mut leak = env.clone();
    leak.prior.field = map_field(&env.prior.field, |v, lon, lat| v + anomaly_c(lon, lat, center));
    leak.uncertainty.field = map_field(&env.uncertainty.field, |v, lon, lat| v * (1.0 + bump(lon, lat, center)));
    leak.sampling_value.field = map_field(&env.sampling_value.field, |v, lon, lat| {
        v + (1.0 - v) * bump(lon, lat, center)
    });
    let leaky = ep.with_environment(leak).unwrap();

    let ids = glider_core::planning::planners::ids();
    assert!(ids.len() >= 6, "{ids:?}");
    for id in ids {
        let planner = glider_core::planning::planners::by_id(id).unwrap();
        let fly = |episode: &Episode| run_planner(episode, planner.as_ref(), 1, RunOptions::default()).unwrap();
        let (base, other) = (fly(&ep), fly(&swapped));
        let (a, b) = (base.export().unwrap(), other.export().unwrap());
        for name in ["plan.json", "trajectory.csv", "track.csv"] {
            assert_eq!(
                file(&a, name),
                file(&b, name),
                "{id}: {name} depends on the hidden reference"
            );
        }
        assert_ne!(file(&a, "observations.csv"), file(&b, "observations.csv"), "{id}");
        assert_ne!(file(&a, "result.json"), file(&b, "result.json"), "{id}");
        assert_ne!(base.metrics.science.skill, other.metrics.science.skill, "{id}");
        assert_ne!(base.fingerprint, other.fingerprint, "{id}");
        let leaked = fly(&leaky);
        assert_eq!(
            leaked.plan != base.plan,
            FIELD_READERS.contains(&id),
            "{id}: its plan {} when the anomaly is in the fields it may see",
            if leaked.plan != base.plan {
                "changes"
            } else {
                "does not change"
            }
        );
    }
}

#[test]
fn artifacts_re_read_and_re_exported_give_the_same_bytes_and_checksums() {
    let ep = glider_tests::csf();
    let r = run_planner(&ep, &Direct, 3, RunOptions::default()).unwrap();
    let files = r.export().unwrap();
    let refs: Vec<(&str, &[u8])> = files.iter().map(|f| (f.name, f.bytes.as_slice())).collect();
    let back = MissionResult::from_artifacts(&refs).unwrap();
    assert_eq!(back, r);
    assert_eq!(back.export().unwrap(), files);
}

#[test]
fn a_tampered_artifact_is_detected() {
    let ep = glider_tests::csf();
    let files = run_planner(&ep, &Direct, 1, RunOptions::default())
        .unwrap()
        .export()
        .unwrap();
    let mut track = file(&files, "track.csv").to_vec();
    let at = track.iter().rposition(|b| b.is_ascii_digit()).unwrap();
    track[at] = if track[at] == b'1' { b'2' } else { b'1' };
    let refs: Vec<(&str, &[u8])> = files
        .iter()
        .map(|f| {
            (
                f.name,
                if f.name == "track.csv" {
                    track.as_slice()
                } else {
                    f.bytes.as_slice()
                },
            )
        })
        .collect();
    let err = MissionResult::from_artifacts(&refs).unwrap_err();
    assert!(err.to_string().contains("track.csv"), "{err}");
}

#[test]
fn a_fleet_pools_observations_and_reports_each_glider() {
    let ep = glider_tests::csf();
    let mut pack = ep.pack().clone();
    let mut second = pack.mission.fleet[0].clone();
    second.id = "g2".into();
    second.deployment = GeoPoint::new(-87.35, 29.95);
    second.recovery = GeoPoint::new(-87.75, 29.40);
    pack.mission.fleet.push(second);
    let fleet = Episode::from_pack(pack).unwrap();
    let r = run_planner(&fleet, &Direct, 1, RunOptions::default()).unwrap();
    assert_eq!(r.runs.len(), 2);
    assert_eq!(r.per_glider.len(), 2);
    let per: usize = r.per_glider.iter().map(|g| g.dive.accepted_observations).sum();
    assert_eq!(per, r.metrics.dive.accepted_observations);
    assert!(r.observations.iter().any(|o| o.glider_id == "g2"));
    let distance: f64 = r.per_glider.iter().map(|g| g.operational.executed_distance_km).sum();
    assert!((distance - r.metrics.operational.executed_distance_km).abs() < 1e-9);
    // Two gliders see more than one: the pooled reconstruction beats the single glider's.
    let single = run_planner(&ep, &Direct, 1, RunOptions::default()).unwrap();
    assert!(r.metrics.science.rmse_post < single.metrics.science.rmse_post);
}

#[test]
fn same_inputs_and_seed_give_the_same_fingerprint() {
    let ep = glider_tests::csf();
    let a = run_planner(&ep, &Direct, 9, RunOptions::default()).unwrap();
    let b = run_planner(&glider_tests::csf(), &Direct, 9, RunOptions::default()).unwrap();
    assert_eq!(a.fingerprint, b.fingerprint);
    assert_eq!(a.export().unwrap(), b.export().unwrap());
}
