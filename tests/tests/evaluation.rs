//! The evaluator against its closed forms: prior-only skill 0, perfect posterior skill
//! 1, and the kernel update at and near a single observation.

use glider_core::foundation::geo::{GeoPoint, LocalFrame};
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners::Direct;
use glider_core::science::evaluate::{LatticeTruth, evaluate, posterior, skill};
use glider_core::science::observe::{Observation, QcReason};

#[test]
fn prior_only_control_scores_exactly_zero() {
    let ep = glider_tests::csf();
    let s = evaluate(ep.environment(), ep.bathymetry(), &[]);
    assert_eq!(s.skill, Some(0.0));
    assert_eq!(s.rmse_post, s.rmse_prior);
    assert!(s.rmse_prior > 0.0);
    // Rejected observations carry no information either.
    let rejected = Observation {
        glider_id: "g1".into(),
        t_s: 0.0,
        lon_deg: -87.5,
        lat_deg: 29.6,
        depth_m: 0.0,
        value: None,
        qc_flag: 4,
        qc: QcReason::AboveSensorDepth,
    };
    assert_eq!(
        evaluate(ep.environment(), ep.bathymetry(), &[rejected]).skill,
        Some(0.0)
    );
}

#[test]
fn perfect_posterior_scores_exactly_one() {
    let ep = glider_tests::csf();
    let lattice = LatticeTruth::new(ep.environment(), ep.bathymetry());
    let rmse_prior = lattice.rmse_of(lattice.prior());
    let rmse_post = lattice.rmse_of(&lattice.perfect_posterior());
    assert_eq!(rmse_post, 0.0);
    assert_eq!(skill(rmse_prior, rmse_post), Some(1.0));
}

#[test]
fn kernel_update_matches_its_formula_at_and_beside_one_observation() {
    let ep = glider_tests::csf();
    let env = ep.environment();
    let l = &env.objective.lattice;
    let k = env.objective.kernel;
    let lattice = LatticeTruth::new(env, ep.bathymetry());
    // An observation one unit above the prior, exactly on lattice node (ix, iy, depth 0).
    let (ix, iy) = (20, 5);
    let (lon, lat, z) = (l.lon.value(ix), l.lat.value(iy), l.depths_m[0]);
    let node = |i: usize, j: usize| (j * l.lon.len) + i;
    let prior_here = lattice.prior()[node(ix, iy)];
    assert!(prior_here.is_finite(), "the chosen node is in water");
    let obs = Observation {
        glider_id: "g1".into(),
        t_s: l.time_s,
        lon_deg: lon,
        lat_deg: lat,
        depth_m: z,
        value: Some(prior_here + 1.0),
        qc_flag: 1,
        qc: QcReason::Pass,
    };
    let (post, used) = posterior(env, &lattice, &[obs]);
    assert_eq!(used, 1);
    // At the observation w = 1: the correction is d / (λ + 1).
    let at = post[node(ix, iy)] - prior_here;
    assert!((at - 1.0 / (k.prior_weight + 1.0)).abs() < 1e-5, "{at}");
    // One lattice step east: w = exp(-½(Δx/Lh)²) in the lattice's local frame.
    let centre = GeoPoint::new(0.5 * (l.lon.start + l.lon.end()), 0.5 * (l.lat.start + l.lat.end()));
    let frame = LocalFrame::new(centre.to_lonlat("c").unwrap());
    let x = |lon: f64| frame.to_local(GeoPoint::new(lon, lat).to_lonlat("p").unwrap()).0;
    let dx = x(l.lon.value(ix + 1)) - x(lon);
    let w = (-0.5 * (dx / k.horizontal_scale_m).powi(2)).exp();
    let beside = post[node(ix + 1, iy)] - lattice.prior()[node(ix + 1, iy)];
    assert!(
        (beside - w / (k.prior_weight + w)).abs() < 1e-5,
        "{beside} vs {}",
        w / (k.prior_weight + w)
    );
}

#[test]
fn observations_along_the_executed_track_improve_on_the_prior() {
    let ep = glider_tests::csf();
    let r = run_planner(&ep, &Direct, 1, RunOptions::default()).unwrap();
    let s = &r.metrics.science;
    assert!(s.rmse_post < s.rmse_prior);
    assert!(s.skill.unwrap() > 0.05 && s.skill.unwrap() < 1.0, "{:?}", s.skill);
    assert_eq!(s.observations_used, r.metrics.dive.accepted_observations);
}

#[test]
fn observation_noise_is_seeded() {
    let ep = glider_tests::csf();
    let mut pack = ep.pack().clone();
    pack.mission.observation.noise_std = 0.2;
    let noisy = glider_core::pipeline::episode::Episode::from_pack(pack.clone()).unwrap();
    let a = run_planner(&noisy, &Direct, 1, RunOptions::default()).unwrap();
    let b = run_planner(&noisy, &Direct, 1, RunOptions::default()).unwrap();
    assert_eq!(a.fingerprint, b.fingerprint);
    pack.mission.observation.noise_seed = 7;
    let c = run_planner(
        &glider_core::pipeline::episode::Episode::from_pack(pack).unwrap(),
        &Direct,
        1,
        RunOptions::default(),
    )
    .unwrap();
    let clean = run_planner(&ep, &Direct, 1, RunOptions::default()).unwrap();
    let diffs: Vec<f64> = a
        .observations
        .iter()
        .zip(&clean.observations)
        .filter_map(|(n, c)| Some(n.value? - c.value?))
        .collect();
    let rms = (diffs.iter().map(|d| d * d).sum::<f64>() / diffs.len() as f64).sqrt();
    assert!((rms - 0.2).abs() < 0.03, "noise rms {rms}");
    assert_ne!(a.observations, c.observations);
}

/// The paper's saturated regime is a calibration to the paper's own numbers (its Table: every
/// fixed-dive planner's mean skill 0.9655–0.9669, "near saturated"): over the 18 missions of seed 1
/// each skill lies within 0.01 of the paper's band and the mean within 0.001 of its middle,
/// and the planners' fixed-dive means spread by a tenth of what the same missions spread in
/// the frozen regime, which is how saturation hides the differences.
#[test]
fn the_saturated_regime_reproduces_the_papers_skill_and_hides_the_spread() {
    use glider_core::pipeline::benchmark::{matrix_with, run_case};
    use glider_core::pipeline::episode::Episode;
    use glider_core::pipeline::saturated::saturate;
    use glider_core::vehicle::mission::DivePreset;
    let spread = |episode: &Episode, id: &str| {
        let cases = matrix_with(&[id], &[1], &[]);
        let skills: Vec<(bool, f64)> = cases
            .iter()
            .map(|c| {
                let r = run_case(episode, c).unwrap();
                (c.dive == DivePreset::Fixed, r.metrics.science.skill.unwrap())
            })
            .collect();
        let fixed: Vec<f64> = skills.iter().filter(|s| s.0).map(|s| s.1).collect();
        let hi = fixed.iter().copied().fold(f64::MIN, f64::max);
        let lo = fixed.iter().copied().fold(f64::MAX, f64::min);
        (skills.into_iter().map(|s| s.1).collect::<Vec<_>>(), hi - lo)
    };
    let mut all = Vec::new();
    for frozen in [glider_tests::csf(), glider_tests::dse()] {
        let id = frozen.id().to_owned();
        let saturated = Episode::from_pack(saturate(frozen.pack()).unwrap()).unwrap();
        let (skills, saturated_spread) = spread(&saturated, &format!("{id}-saturated"));
        let (_, frozen_spread) = spread(&frozen, &id);
        for s in &skills {
            assert!(
                (0.9555..=0.9769).contains(s),
                "{id}: skill {s} is far from the paper's 0.9655–0.9669"
            );
        }
        assert!(
            saturated_spread < 0.1 * frozen_spread,
            "{id}: planners spread {saturated_spread:.4} saturated against {frozen_spread:.4} frozen"
        );
        all.extend(skills);
    }
    #[allow(clippy::cast_precision_loss)]
    let mean = all.iter().sum::<f64>() / all.len() as f64;
    assert!((mean - 0.9662).abs() < 0.001, "mean skill {mean}");
}
