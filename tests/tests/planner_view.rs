//! The sealed planner view keeps the information boundary: swapping the hidden reference
//! leaves the view byte-identical, no reference value appears in it, and neither does the
//! OSSE generator's specification (its parameters and seed are the reference). Its digest
//! is over its own content, and it holds what the in-process planners use.

use glider_core::foundation::canonical::digest;
use glider_core::foundation::provenance::Provenance;
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::sealed_view;
use glider_core::planning::sealed::{CELL_CLASSES, PLANNER_VIEW_FORMAT, SealedView};
use glider_core::science::reference::ReferenceField;

fn view_text(ep: &Episode) -> String {
    sealed_view(ep, ep.mission()).unwrap().to_file().unwrap()
}

/// CSF with its reference replaced by `values` (same axes and support as the prior).
fn with_reference(values: impl Fn(usize) -> f32) -> Episode {
    let ep = glider_tests::csf();
    let env = ep.environment().clone();
    let mut field = env.prior.field.clone();
    for (k, v) in field.values.iter_mut().enumerate() {
        *v = values(k);
    }
    let truth = ReferenceField::new(field, env.prior.policy, Provenance::generator("planted", &"test truth")).unwrap();
    ep.with_environment(env.with_reference(truth).unwrap()).unwrap()
}

#[test]
fn another_reference_gives_the_same_view() {
    let ep = glider_tests::csf();
    let swapped = with_reference(|k| 20.0 + (k % 97) as f32 * 0.01);
    assert_ne!(swapped.digest(), ep.digest(), "the episode did change");
    assert_eq!(view_text(&swapped), view_text(&ep), "the view cannot see the reference");
}

#[test]
fn no_reference_value_and_no_generator_spec_is_in_the_view() {
    // A planted truth of values no planner-visible quantity takes (−7777.25, −7777.5, …).
    let planted = with_reference(|k| -7777.0 - 0.25 * (k % 4000 + 1) as f32);
    let text = view_text(&planted);
    // The search finds them where they are: in the episode pack, which holds the reference.
    let pack = glider_core::foundation::canonical::to_canonical_json(planted.pack()).unwrap();
    assert!(pack.contains("-7777.25") && pack.contains("-8776.75"));
    let found: Vec<String> = (1..4000)
        .map(|k| (-7777.0 - 0.25 * k as f32).to_string())
        .filter(|v| text.contains(v.as_str()))
        .collect();
    assert!(found.is_empty(), "reference values in the view: {found:?}");
    let ep = glider_tests::csf();
    let text = view_text(&ep);
    // CSF's environment is an OSSE: its generator spec (with its seed) would regenerate it.
    let Provenance::Generator { params, .. } = &ep.environment().provenance else {
        panic!("CSF's environment is generated")
    };
    let spec = params["spec"].to_string();
    assert!(
        spec.len() > 40 && !text.contains(&spec),
        "the OSSE spec is not in the view"
    );
    for key in ["\"spec\"", "osse"] {
        assert!(!text.contains(key), "{key} appears in the view");
    }
}

#[test]
fn the_view_holds_what_planners_use_and_its_own_digest() {
    let ep = glider_tests::csf();
    let view: SealedView = serde_json::from_str(&view_text(&ep)).unwrap();
    assert_eq!(view.format, PLANNER_VIEW_FORMAT);
    let again = SealedView {
        digest: String::new(),
        ..view.clone()
    };
    assert_eq!(digest(&again).unwrap(), view.digest);
    let env = ep.environment();
    assert_eq!(view.prior, env.prior);
    assert_eq!(view.uncertainty, env.uncertainty);
    assert_eq!(view.sampling_value, env.sampling_value);
    assert_eq!(view.objective.lattice, env.objective.lattice);
    assert_eq!(&view.mission, ep.mission());
    assert_eq!(view.preflight, ep.preflight(ep.mission()).unwrap());
    assert_eq!(view.bathymetry.geometry(), ep.bathymetry().geometry());
    assert_eq!(view.cell_class.len(), ep.bathymetry().geometry().cells());
    // The CSF window has open water and land, and every code names a class.
    assert!(view.cell_class.contains(&0) && view.cell_class.contains(&2));
    assert!(view.cell_class.iter().all(|&c| (c as usize) < CELL_CLASSES.len()));
    assert_eq!(view.segments.allowed.len(), ep.mission().fleet.len());
}

#[test]
fn the_view_of_one_glider_holds_that_glider_alone() {
    let ep = glider_tests::csf();
    let mut mission = ep.mission().clone();
    let mut second = mission.fleet[0].clone();
    second.id = "g2".into();
    second.deployment.lat_deg -= 0.1;
    mission.fleet.push(second);
    let fleet = sealed_view(&ep, &mission).unwrap();
    let one = fleet.for_glider("g2").unwrap();
    assert_eq!(one.mission.fleet.len(), 1);
    assert_eq!(one.mission.fleet[0], mission.fleet[1]);
    assert_eq!(one.preflight.len(), 1);
    assert_eq!(one.preflight[0].glider_id, "g2");
    assert_eq!(one.segments.allowed.len(), 1);
    assert_eq!(one.prior, fleet.prior, "the fields are the fleet view's");
    assert_ne!(one.digest, fleet.digest);
    let mut check = one.clone();
    check.digest = String::new();
    assert_eq!(
        digest(&check).unwrap(),
        one.digest,
        "its digest is over its own content"
    );
    assert!(fleet.for_glider("g9").is_none());
}

/// Every generator's parameters anywhere in `v`, by JSON path.
fn generator_parameters(v: &serde_json::Value, at: &str, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Object(o) => {
            if o.get("kind").and_then(|k| k.as_str()) == Some("generator") && !o["params"].is_null() {
                out.push(at.to_owned());
            }
            for (k, x) in o {
                generator_parameters(x, &format!("{at}.{k}"), out);
            }
        }
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(k, x)| generator_parameters(x, &format!("{at}[{k}]"), out)),
        _ => {}
    }
}

/// A seeded family moves the current's jet with the hidden front it drew, so the
/// generators' parameters in the currents' provenance would tell the truth: the view (and
/// a forecast a surfacing delivers) names the generators and withholds their parameters.
#[test]
fn the_view_withholds_every_generators_parameters() {
    use glider_core::pipeline::families::build as family;
    let bathymetry = glider_tests::gom_bathymetry();
    for (name, seed) in [("csf-seeded", 3), ("dse-seeded", 2), ("csf-forecast", 1)] {
        let ep = Episode::from_pack(family(name, seed, 1.0, &bathymetry).unwrap()).unwrap();
        let pack = serde_json::to_value(ep.pack()).unwrap();
        let mut in_pack = Vec::new();
        generator_parameters(&pack["currents"], "currents", &mut in_pack);
        assert!(
            !in_pack.is_empty(),
            "{name}: the pack's currents name their generators' parameters"
        );
        let view: serde_json::Value = serde_json::from_str(&view_text(&ep)).unwrap();
        let mut found = Vec::new();
        generator_parameters(&view, "view", &mut found);
        assert!(
            found.is_empty(),
            "{name} seed {seed}: generator parameters in the view at {found:?}"
        );
        assert!(
            view_text(&ep).contains("\"name\":\"analytic_current\""),
            "{name}: the generators are named"
        );
        for f in ep.forecasts() {
            let mut found = Vec::new();
            generator_parameters(
                &serde_json::to_value(f.currents.spec().for_planners()).unwrap(),
                "forecast",
                &mut found,
            );
            assert!(
                found.is_empty(),
                "{name}: a forecast as delivered has parameters at {found:?}"
            );
        }
    }
}
