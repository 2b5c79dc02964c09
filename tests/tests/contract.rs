//! The plan-to-observation contract: the information boundary, artifact round trips,
//! and fleets.

use glider_core::foundation::geo::GeoPoint;
use glider_core::foundation::grid::SupportPolicy;
use glider_core::foundation::provenance::Provenance;
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners::Direct;
use glider_core::science::reference::ReferenceField;

fn file<'a>(files: &'a [glider_core::pipeline::artifact::ArtifactFile], name: &str) -> &'a [u8] {
    &files.iter().find(|f| f.name == name).unwrap().bytes
}

#[test]
fn changing_the_reference_changes_scores_but_never_plans_or_trajectories() {
    let ep = glider_tests::csf();
    // A different truth: the prior plus a warm anomaly of 0.5 °C everywhere.
    let env = ep.environment().clone();
    let mut field = env.prior.field.clone();
    field.values.iter_mut().for_each(|v| *v += 0.5);
    let reference = ReferenceField::new(
        field,
        SupportPolicy::default(),
        Provenance::generator("prior_plus_0.5", &()),
    )
    .unwrap();
    let other = ep.with_environment(env.with_reference(reference).unwrap()).unwrap();
    let a = run_planner(&ep, &Direct, 1, RunOptions::default())
        .unwrap()
        .export()
        .unwrap();
    let b = run_planner(&other, &Direct, 1, RunOptions::default())
        .unwrap()
        .export()
        .unwrap();
    for name in ["plan.json", "trajectory.csv", "track.csv"] {
        assert_eq!(file(&a, name), file(&b, name), "{name} depends on the hidden reference");
    }
    assert_ne!(file(&a, "observations.csv"), file(&b, "observations.csv"));
    assert_ne!(file(&a, "result.json"), file(&b, "result.json"));
    let (ra, rb) = (
        run_planner(&ep, &Direct, 1, RunOptions::default()).unwrap(),
        run_planner(&other, &Direct, 1, RunOptions::default()).unwrap(),
    );
    assert_ne!(ra.metrics.science.skill, rb.metrics.science.skill);
    assert_ne!(ra.fingerprint, rb.fingerprint);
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
