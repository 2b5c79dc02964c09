//! The OSSE generators through the whole pipeline: every generator builds an environment
//! whose prior differs from its reference, and the harder options make the evaluator's
//! job harder, as they promise.

use glider_core::foundation::geo::GeoPoint;
use glider_core::foundation::provenance::Provenance;
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners::Direct;
use glider_core::science::environment::osse::{
    BathyLinkedGenerator, BathyLinkedParams, EddyGenerator, EddyParams, Generators, MultiscaleGenerator,
    MultiscaleParams, OsseOptions, OsseSpec, PlumeGenerator, PlumeParams, Roughness, environment,
};

/// The CSF episode with its environment rebuilt from `spec` and `options`.
fn csf_with(spec: &OsseSpec, options: &OsseOptions) -> Episode {
    let ep = glider_tests::csf();
    let env = ep.environment();
    let rebuilt = environment(
        &Generators::built_in(),
        spec,
        options,
        ep.bathymetry(),
        env.prior.field.axes.clone(),
        env.objective.clone(),
        env.qc,
        &env.variable,
        &env.units,
    )
    .unwrap();
    ep.with_environment(rebuilt).unwrap()
}

/// The generator spec CSF was built with, read back from its provenance.
fn csf_spec() -> OsseSpec {
    let ep = glider_tests::csf();
    let Provenance::Generator { params, .. } = &ep.environment().provenance else {
        panic!("generator provenance")
    };
    serde_json::from_value(params["spec"].clone()).unwrap()
}

#[test]
fn the_csf_environment_rebuilds_from_its_provenance() {
    let again = csf_with(&csf_spec(), &OsseOptions::default());
    assert_eq!(again.digest(), glider_tests::csf().digest());
}

#[test]
fn roughness_and_noise_lower_the_skill() {
    let smooth = run_planner(&glider_tests::csf(), &Direct, 1, RunOptions::default()).unwrap();
    let rough = OsseOptions {
        roughness: Some(Roughness {
            std: 0.3,
            min_wavelength_m: 3000.0,
            max_wavelength_m: 15_000.0,
            modes: 16,
            seed: 5,
        }),
    };
    let hard = run_planner(&csf_with(&csf_spec(), &rough), &Direct, 1, RunOptions::default()).unwrap();
    let (s, h) = (
        smooth.metrics.science.skill.unwrap(),
        hard.metrics.science.skill.unwrap(),
    );
    assert!(hard.metrics.science.rmse_prior > smooth.metrics.science.rmse_prior);
    assert!(h < s, "rough {h} vs smooth {s}");
    // The plan and trajectory do not change: roughness is in the truth only.
    assert_eq!(hard.runs[0].track, smooth.runs[0].track);
    let mut pack = glider_tests::csf().pack().clone();
    pack.mission.observation.noise_std = 0.3;
    let noisy = run_planner(&Episode::from_pack(pack).unwrap(), &Direct, 1, RunOptions::default()).unwrap();
    assert!(noisy.metrics.science.skill.unwrap() < s);
}

#[test]
fn every_generator_builds_an_environment_the_pipeline_scores() {
    let c = GeoPoint::new(-87.45, 29.62);
    let specs = [
        OsseSpec::of::<EddyGenerator>(&EddyParams {
            center: c,
            radius_m: 15_000.0,
            amplitude: 1.5,
            mean: 27.0,
            vertical_gradient_per_m: -0.04,
            efold_depth_m: 80.0,
            drift_u_mps: -0.03,
            drift_v_mps: 0.0,
            sigma_floor: 0.1,
            seed: 1,
        }),
        OsseSpec::of::<PlumeGenerator>(&PlumeParams {
            source: GeoPoint::new(-87.30, 30.30),
            direction_deg: 200.0,
            turn_deg_per_h: 0.2,
            length_m: 40_000.0,
            width_m: 6000.0,
            spread: 0.2,
            amplitude: -2.5,
            mean: 28.0,
            vertical_gradient_per_m: -0.03,
            thickness_m: 8.0,
            sigma_floor: 0.1,
            seed: 2,
        }),
        OsseSpec::of::<MultiscaleGenerator>(&MultiscaleParams {
            center: c,
            mean: 27.0,
            vertical_gradient_per_m: -0.04,
            efold_depth_m: 80.0,
            std: 0.5,
            min_wavelength_m: 5000.0,
            max_wavelength_m: 80_000.0,
            modes: 24,
            spectral_slope: 1.0,
            prior_cut_m: 30_000.0,
            drift_u_mps: 0.02,
            drift_v_mps: 0.0,
            sigma_floor: 0.05,
            seed: 3,
        }),
        OsseSpec::of::<BathyLinkedGenerator>(&BathyLinkedParams {
            isobath_m: 60.0,
            width_depth_m: 15.0,
            delta: 2.0,
            mean: 27.0,
            vertical_gradient_per_m: -0.04,
            efold_depth_m: 60.0,
            sigma_floor: 0.1,
            seed: 4,
        }),
    ];
    for spec in &specs {
        let ep = csf_with(spec, &OsseOptions::default());
        let r = run_planner(&ep, &Direct, 1, RunOptions::default()).unwrap();
        let s = &r.metrics.science;
        assert!(s.rmse_prior > 0.0, "{spec:?}: the prior should err");
        let skill = s.skill.unwrap();
        println!("{}: S_rec {skill:.4}", serde_json::to_value(spec).unwrap()["generator"]);
        if spec.generator == "multiscale" {
            // Unresolved scales shorter than the 6 km kernel, drifting 2 km between the
            // observations and the analysis time: the update can hurt, and that is a
            // finding, not a failure. It must still move the estimate.
            assert!(skill.abs() > 1e-4, "{skill}");
        } else {
            assert!(skill > 0.0, "{spec:?}: observations of a smooth feature should help");
        }
        assert!(r.metrics.dive.accepted_observations > 100);
        // Sampling value is σ scaled to [0, 1].
        let v = &ep.environment().sampling_value.field.values;
        assert!(v.iter().all(|x| (0.0..=1.0).contains(x)) && v.contains(&1.0));
    }
}
