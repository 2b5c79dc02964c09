//! The JSON Schemas in docs/schemas are derived from the types that read the files, so
//! they cannot drift: each committed schema must equal a fresh derivation, and the
//! committed episode packs and a fresh plan.json must validate against them.
//! `GLIDER_BLESS=1 cargo test -p glider_tests --test schemas` rewrites the schemas.

use glider_core::pipeline::episode::EpisodePack;
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners::{AStar, AStarKind};
use glider_core::vehicle::plan::FleetPlan;

fn check(name: &str, schema: schemars::schema::RootSchema) -> serde_json::Value {
    let text = serde_json::to_string_pretty(&schema).unwrap() + "\n";
    glider_testdata::golden::check_file(glider_testdata::repo_root().join("docs/schemas").join(name), &text);
    serde_json::from_str(&text).unwrap()
}

fn validate(schema: &serde_json::Value, instance: &serde_json::Value, what: &str) {
    let compiled = jsonschema::JSONSchema::compile(schema).expect("the schema compiles");
    if let Err(errors) = compiled.validate(instance) {
        let list: Vec<String> = errors
            .take(5)
            .map(|e| format!("{} at {}", e, e.instance_path))
            .collect();
        panic!("{what} does not validate: {}", list.join("; "));
    }
}

#[test]
fn episode_schema_is_current_and_the_packs_validate() {
    let schema = check("episode.schema.json", schemars::schema_for!(EpisodePack));
    for pack in [glider_tests::CSF_PACK, glider_tests::DSE_PACK] {
        validate(
            &schema,
            &serde_json::from_str(pack).unwrap(),
            "a committed episode pack",
        );
    }
    // A pack missing its mission does not.
    let mut broken: serde_json::Value = serde_json::from_str(glider_tests::CSF_PACK).unwrap();
    broken.as_object_mut().unwrap().remove("mission");
    assert!(!jsonschema::JSONSchema::compile(&schema).unwrap().is_valid(&broken));
}

/// The paths of the object schemas under `node` that allow members they do not list.
fn open_objects(node: &serde_json::Value, path: &str, out: &mut Vec<String>) {
    match node {
        serde_json::Value::Object(map) => {
            if map.contains_key("properties") && map.get("additionalProperties") != Some(&false.into()) {
                out.push(path.to_owned());
            }
            for (key, value) in map {
                open_objects(value, &format!("{path}/{key}"), out);
            }
        }
        serde_json::Value::Array(items) => {
            for (k, value) in items.iter().enumerate() {
                open_objects(value, &format!("{path}[{k}]"), out);
            }
        }
        _ => {}
    }
}

/// Specs and packs are read strictly (`json_path::from_str_strict`) by
/// `deny_unknown_fields` on each of their types, which the schema shows as
/// `additionalProperties: false`; a type added without it would let a misspelt member
/// through. The one exception is a recorded answer, whose answer is `flatten`ed beside its
/// glider and time (`serde` cannot deny members there).
#[test]
fn spec_and_pack_schemas_allow_no_member_they_do_not_list() {
    let schemas = [
        (schemars::schema_for!(EpisodePack), &[][..]),
        (
            schemars::schema_for!(glider_core::pipeline::experiment::ExperimentSpec),
            &[
                "/definitions/RecordedAnswer",
                "/definitions/RecordedAnswer/oneOf[0]",
                "/definitions/RecordedAnswer/oneOf[1]",
            ][..],
        ),
    ];
    for (schema, allowed) in schemas {
        let mut open = Vec::new();
        open_objects(&serde_json::to_value(&schema).unwrap(), "", &mut open);
        assert_eq!(open, allowed);
    }
}

#[test]
fn plan_schema_is_current_and_plans_validate() {
    let schema = check("plan.schema.json", schemars::schema_for!(FleetPlan));
    let r = run_planner(
        &glider_tests::csf(),
        &AStar(AStarKind::Science),
        1,
        RunOptions::default(),
    )
    .unwrap();
    let plan = r.export().unwrap().into_iter().find(|f| f.name == "plan.json").unwrap();
    validate(&schema, &serde_json::from_slice(&plan.bytes).unwrap(), "plan.json");
    let wrong = serde_json::json!({ "plans": [{ "glider_id": "g1", "waypoints": [{ "lon_deg": "west" }] }] });
    assert!(!jsonschema::JSONSchema::compile(&schema).unwrap().is_valid(&wrong));
}

#[test]
fn experiment_schema_is_current_and_specs_validate() {
    use glider_core::pipeline::experiment::{CurrentsChoice, ExperimentSpec, ScienceChoice, science_preset};
    let schema = check("experiment.schema.json", schemars::schema_for!(ExperimentSpec));
    let pack: EpisodePack = serde_json::from_str(glider_tests::CSF_PACK).unwrap();
    let mut spec = ExperimentSpec::from_pack(&pack);
    validate(&schema, &serde_json::to_value(&spec).unwrap(), "the unchanged spec");
    spec.currents = CurrentsChoice::Off {};
    spec.science = ScienceChoice::Osse {
        spec: science_preset("plume", &spec.region.domain, 3).unwrap(),
        roughness: None,
    };
    validate(&schema, &serde_json::to_value(&spec).unwrap(), "an edited spec");
    let mut wrong = serde_json::to_value(&spec).unwrap();
    wrong["route"] = serde_json::json!({ "source": "teleport" });
    assert!(!jsonschema::JSONSchema::compile(&schema).unwrap().is_valid(&wrong));
}

#[test]
fn planner_view_schema_is_current_and_the_view_validates() {
    let schema = check(
        "planner-view.schema.json",
        schemars::schema_for!(glider_core::planning::sealed::SealedView),
    );
    let ep = glider_tests::csf();
    let view = glider_core::pipeline::run::sealed_view(&ep, ep.mission()).unwrap();
    let mut value = serde_json::to_value(&view).unwrap();
    validate(&schema, &value, "planner-view.json");
    value.as_object_mut().unwrap().remove("prior");
    assert!(!jsonschema::JSONSchema::compile(&schema).unwrap().is_valid(&value));
}
