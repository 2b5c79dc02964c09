//! The `glider-range` binary end to end: a run writes the seven artifacts with the
//! documented metrics and the bundle, `verify` accepts them and rejects a tampered file,
//! and bad input fails with a message that names the problem.

mod common;
use common::{fresh as temp_dir, glider_range};

use std::path::Path;
use std::process::{Command, Output};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn run_writes_the_artifacts_and_verify_accepts_them() {
    let out = temp_dir("run");
    let o = glider_range(&[
        "run",
        "--episode",
        "csf",
        "--planner",
        "direct",
        "--seed",
        "1",
        "--dive",
        "fixed",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "result.json",
        "plan.json",
        "trajectory.csv",
        "track.csv",
        "observations.csv",
        "plan_track.csv",
        "report.md",
        "manifest.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let result: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("result.json")).unwrap()).unwrap();
    let m = &result["metrics"];
    for key in [
        "executed_distance_km",
        "duration_h",
        "completed",
        "recovered",
        "recovery_time_h",
        "hard_violations",
        "max_sampled_depth_m",
        "mean_observation_depth_m",
        "accepted_observations",
        "states",
        "skill",
        "rmse_prior",
        "rmse_post",
        "planned_distance_km",
        "max_cross_track_km",
        "mean_cross_track_km",
        "mean_along_track_current_mps",
        "mean_cross_track_current_mps",
        "still_water_duration_h",
        "still_water_recovery_time_h",
        "current_time_gain_h",
    ] {
        assert!(!m[key].is_null(), "metrics.{key} missing or null");
    }
    // The time gained is the still-water recovery time less this one, as printed.
    let gain = m["current_time_gain_h"].as_f64().unwrap();
    let (still, now) = (
        m["still_water_recovery_time_h"].as_f64().unwrap(),
        m["recovery_time_h"].as_f64().unwrap(),
    );
    assert!((gain - (still - now)).abs() < 1e-12, "{gain} vs {still} - {now}");
    assert!(String::from_utf8_lossy(&o.stdout).contains("plan vs track: planned"));
    assert_eq!(m["states"], 121);
    let golden = include_str!("../../core/tests/golden/csf-direct-seed1-fixed.txt");
    let fingerprint = result["fingerprint"].as_str().unwrap();
    assert!(
        golden.contains(fingerprint),
        "CLI fingerprint {fingerprint} is not the golden one"
    );
    let rows = std::fs::read_to_string(out.join("trajectory.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 122, "header + 121 states");

    let v = glider_range(&["verify", out.to_str().unwrap()]);
    assert!(v.status.success(), "{}", stderr(&v));
    tamper(&out.join("observations.csv"));
    let v = glider_range(&["verify", out.to_str().unwrap()]);
    assert!(!v.status.success());
    assert!(stderr(&v).contains("observations.csv"), "{}", stderr(&v));
}

fn tamper(path: &Path) {
    let mut bytes = std::fs::read(path).unwrap();
    let at = bytes.iter().rposition(|b| b.is_ascii_digit()).unwrap();
    bytes[at] = if bytes[at] == b'7' { b'8' } else { b'7' };
    std::fs::write(path, bytes).unwrap();
}

#[test]
fn preflight_prints_separation_and_lower_bound() {
    let o = glider_range(&["preflight", "--episode", "csf"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("separation 74.076 km") && text.contains("lower bound 48.992 h"),
        "{text}"
    );
}

#[test]
fn bad_input_fails_with_a_named_problem() {
    let out = temp_dir("bad");
    let out = out.to_str().unwrap();
    let cases: [(&[&str], &str); 4] = [
        (
            &["run", "--dive", "abyssal", "--out", out],
            "invalid value 'abyssal' for '--dive <DIVE>'\n  [possible values: fixed, shallow, deep]",
        ),
        (
            &["run", "--planner", "teleport", "--out", out],
            "invalid value 'teleport' for '--planner <PLANNER>'",
        ),
        (
            &["run", "--episode", "/nonexistent/pack", "--out", out],
            "/nonexistent/pack",
        ),
        (
            &[
                "run",
                "--episode",
                "csf",
                "--plan",
                "/nonexistent/plan.json",
                "--out",
                out,
            ],
            "/nonexistent/plan.json",
        ),
    ];
    for (args, expected) in cases {
        let o = glider_range(args);
        assert!(!o.status.success(), "{args:?} should fail");
        assert!(stderr(&o).contains(expected), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{args:?} panicked");
    }
}

#[test]
fn a_plan_across_land_is_refused_then_flown_on_request() {
    let dir = temp_dir("land");
    std::fs::create_dir_all(&dir).unwrap();
    let plan = dir.join("plan.json");
    std::fs::write(
        &plan,
        r#"{"plans":[{"glider_id":"g1","waypoints":[
            {"lon_deg":-87.25,"lat_deg":29.93,"acceptance_radius_m":500,"dwell_s":0},
            {"lon_deg":-87.70,"lat_deg":30.50,"acceptance_radius_m":500,"dwell_s":0}],
          "provenance":{"planner":"manual","version":"1","seed":0,"params":null}}]}"#,
    )
    .unwrap();
    let out = dir.join("out");
    let args = [
        "run",
        "--episode",
        "csf",
        "--plan",
        plan.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    let o = glider_range(&args);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("waypoint 2 at") && stderr(&o).contains("on land"),
        "{}",
        stderr(&o)
    );
    let mut forced = args.to_vec();
    forced.push("--no-plan-check");
    let o = glider_range(&forced);
    assert!(o.status.success(), "{}", stderr(&o));
    let result: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("result.json")).unwrap()).unwrap();
    assert_eq!(result["metrics"]["hard_violations"], 1);
    assert_eq!(result["runs"][0]["summary"]["status"], "stranded");
}

#[test]
fn the_benchmark_reruns_to_a_byte_identical_summary_at_any_thread_count() {
    let (a, b) = (temp_dir("bench-a"), temp_dir("bench-b"));
    for (dir, threads) in [(&a, "1"), (&b, "3")] {
        let o = glider_range(&[
            "bench",
            "--preset",
            "paper",
            "--threads",
            threads,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            text.contains("54/54 completed and recovered with zero hard violations"),
            "{text}"
        );
    }
    for file in [
        "dataset.jsonl",
        "stats.json",
        "batch.json",
        "parquet/missions.parquet",
        "parquet/trajectories.parquet",
        "parquet/observations.parquet",
    ] {
        assert_eq!(
            std::fs::read(a.join(file)).unwrap(),
            std::fs::read(b.join(file)).unwrap(),
            "{file}"
        );
    }
    let summary = std::fs::read(a.join("summary.csv")).unwrap();
    assert_eq!(summary, std::fs::read(b.join("summary.csv")).unwrap());
    let text = String::from_utf8(summary).unwrap();
    assert_eq!(text.lines().count(), 55, "header + 54 missions");
    // The same fingerprints the core's golden list holds (and wasm reproduces).
    let golden = include_str!("../../core/tests/golden/benchmark-54.txt");
    for (row, line) in text.lines().skip(1).zip(golden.lines()) {
        assert_eq!(row.rsplit(',').next(), line.rsplit(' ').next());
    }
    let dataset = std::fs::read_to_string(a.join("dataset.jsonl")).unwrap();
    assert_eq!(dataset.lines().count(), 54);
    let first: serde_json::Value = serde_json::from_str(dataset.lines().next().unwrap()).unwrap();
    for key in [
        "episode",
        "plan",
        "labels",
        "fingerprint",
        "mission_digest",
        "planner",
        "dive",
    ] {
        assert!(!first[key].is_null(), "dataset record lacks {key}");
    }
}

#[test]
fn imported_geojson_and_csv_plans_fly() {
    let dir = temp_dir("import");
    std::fs::create_dir_all(&dir).unwrap();
    let geojson = dir.join("route.geojson");
    std::fs::write(
        &geojson,
        r#"{"type":"Feature","properties":{"planner":"external-rl","dwell_s":[0,1800,0]},
            "geometry":{"type":"LineString","coordinates":[[-87.25,29.93],[-87.40,29.70],[-87.63,29.35]]}}"#,
    )
    .unwrap();
    let csv = dir.join("route.csv");
    std::fs::write(&csv, "lon_deg,lat_deg\n-87.25,29.93\n-87.40,29.70\n-87.63,29.35\n").unwrap();
    for (plan, planner) in [(&geojson, "external-rl"), (&csv, "imported")] {
        let out = dir.join(planner);
        let o = glider_range(&[
            "run",
            "--episode",
            "csf",
            "--plan",
            plan.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let result: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("result.json")).unwrap()).unwrap();
        assert_eq!(result["planner"]["id"], planner);
        assert_eq!(result["metrics"]["recovered"], true);
    }
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "lon_deg,lat_deg\n-87.25,29.93\n-87.40,NaN\n").unwrap();
    let o = glider_range(&[
        "run",
        "--episode",
        "csf",
        "--plan",
        bad.to_str().unwrap(),
        "--out",
        dir.join("bad").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("line 3"), "{}", stderr(&o));
}

#[test]
fn run_bundle_is_the_golden_zip_and_verifies() {
    let dir = temp_dir("bundle");
    let zip = dir.join("csf.zip");
    let o = glider_range(&[
        "run",
        "--episode",
        "csf",
        "--planner",
        "direct",
        "--seed",
        "1",
        "--dive",
        "fixed",
        "--out",
        dir.join("out").to_str().unwrap(),
        "--bundle",
        zip.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let golden = include_str!("../../formats/tests/golden/bundle-csf-direct-seed1-fixed.txt");
    let said = String::from_utf8_lossy(&o.stdout);
    let digest = golden.split(' ').nth(1).unwrap();
    assert!(
        said.contains(digest),
        "the CLI's bundle is the golden one ({digest}): {said}"
    );
    let o = glider_range(&["verify", zip.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // A bundle compared with itself: every numeric difference is zero.
    let cmp = dir.join("cmp.zip");
    let o = glider_range(&[
        "compare",
        zip.to_str().unwrap(),
        zip.to_str().unwrap(),
        "--out",
        cmp.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.starts_with("metric,a,b,b_minus_a\n"), "{table}");
    assert!(
        table
            .lines()
            .any(|l| l == "current_time_gain_h,8.466666666666667,8.466666666666667,0"),
        "{table}"
    );
    assert!(cmp.is_file());
    let mut bytes = std::fs::read(&zip).unwrap();
    let at = bytes.len() / 3;
    bytes[at] ^= 1;
    std::fs::write(&zip, bytes).unwrap();
    let o = glider_range(&["verify", zip.to_str().unwrap()]);
    assert!(!o.status.success() && stderr(&o).contains("csf.zip"), "{}", stderr(&o));
    let o = glider_range(&[
        "compare",
        cmp.to_str().unwrap(),
        zip.to_str().unwrap(),
        "--out",
        dir.join("no.zip").to_str().unwrap(),
    ]);
    assert!(
        !o.status.success() && !dir.join("no.zip").exists(),
        "a comparison of unverified bundles is refused"
    );
}

#[test]
fn an_unchanged_spec_runs_to_the_golden_bundle_and_an_edited_one_differs() {
    let dir = temp_dir("spec");
    std::fs::create_dir_all(&dir).unwrap();
    let o = glider_range(&["spec", "--base", "csf", "--dive", "fixed"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let spec_path = dir.join("spec.json");
    std::fs::write(&spec_path, &o.stdout).unwrap();
    let run = |spec: &Path, name: &str| {
        glider_range(&[
            "run",
            "--spec",
            spec.to_str().unwrap(),
            "--out",
            dir.join(name).to_str().unwrap(),
            "--bundle",
            dir.join(format!("{name}.zip")).to_str().unwrap(),
        ])
    };
    let o = run(&spec_path, "same");
    assert!(o.status.success(), "{}", stderr(&o));
    let golden = include_str!("../../formats/tests/golden/bundle-csf-direct-seed1-fixed.txt");
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(said.contains(golden.split(' ').nth(1).unwrap()), "{said}");
    // Change one thing (the currents off): a different, verifiable result.
    let mut spec: serde_json::Value = serde_json::from_slice(&std::fs::read(&spec_path).unwrap()).unwrap();
    spec["currents"] = serde_json::json!({ "source": "off" });
    let edited = dir.join("still.json");
    std::fs::write(&edited, spec.to_string()).unwrap();
    let o = run(&edited, "still");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!String::from_utf8_lossy(&o.stdout).contains(golden.split(' ').nth(1).unwrap()));
    let o = glider_range(&["verify", dir.join("still.zip").to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // A window off the relief is refused by name.
    spec["region"]["domain"] =
        serde_json::json!({"west_deg": -70.0, "south_deg": 40.0, "east_deg": -69.0, "north_deg": 41.0});
    std::fs::write(&edited, spec.to_string()).unwrap();
    let o = run(&edited, "off");
    assert!(
        !o.status.success() && stderr(&o).contains("does not cover the mission window"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn planner_view_writes_the_sealed_view_with_its_digest() {
    let dir = temp_dir("planner-view");
    let o = glider_range(&["planner-view", "--episode", "csf", "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.join("planner-view.json")).unwrap();
    let view: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(view["format"], "glider-range-planner-view/1");
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(said.contains(view["digest"].as_str().unwrap()), "{said}");
    // What the evaluator holds is not there.
    assert!(
        !text.contains("\"reference\"") && !text.contains("osse"),
        "the view holds no reference"
    );
    let o = glider_range(&[
        "planner-view",
        "--spec",
        "/nonexistent/spec.json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        !o.status.success() && stderr(&o).contains("/nonexistent/spec.json"),
        "{}",
        stderr(&o)
    );
}

/// An outside planner in Python that answers `hello`, then `plan` with `plans` (JSON).
fn python_planner(plans: &str) -> String {
    format!(
        "python3 -c 'import sys, json\nfor line in sys.stdin:\n    m = json.loads(line)\n    print(json.dumps({{\"type\": \"hello\", \"name\": \"t\", \"version\": \"1\"}}) if m[\"type\"] == \"hello\" else {plans}, flush=True)'"
    )
}

#[test]
fn an_outside_planner_process_plans_through_the_sealed_view() {
    let root = glider_testdata::repo_root();
    let example = format!(
        "python3 {}",
        root.join("examples/planners/greedy_uncertainty.py").display()
    );
    let (a, b) = (temp_dir("outside-a"), temp_dir("outside-b"));
    let fingerprint = |dir: &Path| -> String {
        let r: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join("result.json")).unwrap()).unwrap();
        r["fingerprint"].as_str().unwrap().to_owned()
    };
    for dir in [&a, &b] {
        let o = glider_range(&[
            "run",
            "--episode",
            "csf",
            "--planner-cmd",
            &example,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(String::from_utf8_lossy(&o.stdout).contains("outside planner greedy-uncertainty 0.2 (closed loop"));
        assert!(
            dir.join("planner-view.json").is_file(),
            "the view it was given is kept with the run"
        );
    }
    assert_eq!(fingerprint(&a), fingerprint(&b), "the same answers give the same run");
    // Its plan.json flown as a plan file is its first plan without the re-planning.
    let c = temp_dir("outside-c");
    let plan = a.join("plan.json");
    let o = glider_range(&[
        "run",
        "--episode",
        "csf",
        "--plan",
        plan.to_str().unwrap(),
        "--out",
        c.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(fingerprint(&c), fingerprint(&a));
    let p: serde_json::Value = serde_json::from_slice(&std::fs::read(&plan).unwrap()).unwrap();
    let prov = &p["plans"][0]["provenance"];
    assert_eq!(
        (prov["planner"].as_str(), prov["params"]["protocol"].as_str()),
        (Some("greedy-uncertainty"), Some("glider-range-planner/1"))
    );
    // The code that made it, by content: the same file gives the same plan from any door.
    let script = std::fs::read(root.join("examples/planners/greedy_uncertainty.py")).unwrap();
    assert_eq!(
        prov["params"]["code"],
        serde_json::json!([glider_core::foundation::canonical::sha256_hex(&script)])
    );
    // A closed-loop planner's answers are in the run; --replay flies them again.
    let d = temp_dir("outside-d");
    let o = glider_range(&[
        "run",
        "--episode",
        "csf",
        "--replay",
        a.to_str().unwrap(),
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(fingerprint(&d), fingerprint(&a));
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(a.join("result.json")).unwrap()).unwrap();
    let replans = r["runs"][0]["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["event"] == "replanned")
        .count();
    assert!(replans >= 3, "the example re-plans at surfacings: {replans}");
    // Without --episode a replay flies on the episode its run names: a DSE run too.
    let (e, f) = (temp_dir("replay-dse"), temp_dir("replay-dse-again"));
    let o = glider_range(&["run", "--episode", "dse", "--out", e.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = glider_range(&["run", "--replay", e.to_str().unwrap(), "--out", f.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(fingerprint(&f), fingerprint(&e));
    let o = glider_range(&[
        "run",
        "--replay",
        e.to_str().unwrap(),
        "--episode",
        "csf",
        "--out",
        f.to_str().unwrap(),
    ]);
    assert!(
        stderr(&o).contains("was flown on episode dse") && stderr(&o).contains("with --episode"),
        "{}",
        stderr(&o)
    );
    // A built-in run into the outside planner's directory leaves no view that is not its own.
    assert!(a.join("planner-view.json").exists());
    let o = glider_range(&["run", "--out", a.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !a.join("planner-view.json").exists(),
        "the earlier planner's view is gone"
    );
}

#[test]
fn a_misbehaving_outside_planner_gets_a_typed_error_naming_the_call() {
    let dir = temp_dir("outside-bad");
    let run = |cmd: &str, extra: &[&str]| {
        let mut args = vec![
            "run",
            "--episode",
            "csf",
            "--planner-cmd",
            cmd,
            "--out",
            dir.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let o = glider_range(&args);
        assert!(!o.status.success(), "{cmd} was accepted");
        stderr(&o)
    };
    let e = run(&python_planner("\"not json\""), &[]);
    assert!(e.contains("answer to `plan` is not valid"), "{e}");
    let e = run(
        &python_planner(r#"json.dumps({"type": "plan", "plans": [{"glider_id": "g7", "waypoints": []}]})"#),
        &[],
    );
    assert!(e.contains("plans[0].glider_id") && e.contains("g7"), "{e}");
    // A waypoint on land (north of the shelf) is refused like any plan's.
    let e = run(
        &python_planner(
            r#"json.dumps({"type": "plan", "plans": [{"glider_id": "g1", "waypoints": [{"lon_deg": -87.6, "lat_deg": 30.46}]}]})"#,
        ),
        &[],
    );
    assert!(
        e.contains("flying the plan of outside planner `t` 1")
            && e.contains("plan for glider `g1`, waypoint 1 at (-87.60000, 30.46000) is on land")
            && !e.contains("plan: plan"),
        "{e}"
    );
    let e = run(
        "python3 -c 'import sys, json\nfor line in sys.stdin:\n    print(json.dumps({\"type\": \"hello\", \"name\": \"t\", \"version\": \"1\", \"capabilities\": [\"plan\", \"surface\"]}), flush=True)'",
        &[],
    );
    assert!(e.contains("`capabilities[1]` is `surface`"), "{e}");
    // A timeout that is not a positive number of seconds is a usage error, however it is wrong.
    for t in ["-1", "0", "abc", "1e300"] {
        let o = glider_range(&[
            "run",
            "--planner-cmd",
            "true",
            "--planner-timeout",
            t,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{t}");
        assert!(
            stderr(&o).contains("must be a positive number of seconds"),
            "{t}: {}",
            stderr(&o)
        );
    }
    let e = run("sleep 5", &["--planner-timeout", "0.5"]);
    assert!(e.contains("did not answer `hello` within 0.5 s"), "{e}");
    let e = run("exit 3", &[]);
    assert!(e.contains("exited before answering `hello` (exit status: 3)"), "{e}");
}

#[test]
fn outside_planners_join_the_benchmark_and_a_broken_one_stops_nothing() {
    let root = glider_testdata::repo_root();
    let script = root.join("examples/planners/greedy_uncertainty.py");
    let dir = temp_dir("bench-outside");
    let greedy = format!("greedy=python3 {}", script.display());
    // Plans direct transit, then sleeps through its first surfacing call.
    std::fs::create_dir_all(&dir).unwrap();
    let sleepy_py = dir.join("sleepy.py");
    std::fs::write(
        &sleepy_py,
        "import json, sys, time\n\
         for line in sys.stdin:\n    m = json.loads(line)\n\
         \x20   if m['type'] == 'hello':\n        a = {'type': 'hello', 'name': 'sleepy', 'version': '3', 'capabilities': ['plan', 'surfacing']}\n\
         \x20   elif m['type'] == 'plan':\n        f = json.load(open(m['view_path']))['mission']['fleet']\n\
         \x20       a = {'type': 'plan', 'plans': [{'glider_id': g['id'], 'waypoints': [g['deployment'], g['recovery']]} for g in f]}\n\
         \x20   else:\n        time.sleep(5)\n\
         \x20   print(json.dumps(a), flush=True)\n",
    )
    .unwrap();
    let sleepy = format!("sleepy=python3 {}", sleepy_py.display());
    let o = glider_range(&[
        "bench",
        "--preset",
        "paper",
        "--episodes",
        "csf",
        "--seeds",
        "1,2",
        "--planner",
        &greedy,
        "--planner",
        "broken=exit 3",
        "--planner",
        &sleepy,
        "--planner-timeout",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        !o.status.success(),
        "a planner that failed is reported in the exit status"
    );
    let summary = std::fs::read_to_string(dir.join("summary.csv")).unwrap();
    let header: Vec<&str> = summary.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = summary.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let of = |planner: &str| -> Vec<&Vec<&str>> { rows.iter().filter(|r| r[col("planner")] == planner).collect() };
    let greedy_rows = of("greedy");
    assert_eq!(
        greedy_rows.len(),
        2,
        "one row per seed for the outside planner: {summary}"
    );
    for r in &greedy_rows {
        assert_eq!(r[col("planner_version")], "0.2", "{summary}");
        assert!(r[col("replans")].parse::<usize>().unwrap() > 0, "{summary}");
        assert_eq!((r[col("replan_failures")], r[col("planner_timed_out")]), ("0", "false"));
    }
    let sleepy_rows = of("sleepy");
    assert_eq!(
        sleepy_rows.len(),
        2,
        "a planner that times out mid-mission still has its rows: {summary}"
    );
    for r in &sleepy_rows {
        assert_eq!(r[col("planner_version")], "3");
        assert_eq!(
            (r[col("replans")], r[col("planner_timed_out")]),
            ("0", "true"),
            "marked: wall time shaped it"
        );
        assert!(r[col("replan_failures")].parse::<usize>().unwrap() >= 1);
    }
    assert_eq!(of("direct").len(), 6, "the built-ins all ran");
    let failures = std::fs::read_to_string(dir.join("planner-failures.txt")).unwrap();
    assert_eq!(failures.lines().count(), 2, "{failures}");
    assert!(
        failures.contains("csf broken seed 1") && failures.contains("exited before answering `hello`"),
        "{failures}"
    );
    // The dataset records which code made the plan.
    let dataset = std::fs::read_to_string(dir.join("dataset.jsonl")).unwrap();
    let line = dataset
        .lines()
        .find(|l| l.contains("greedy-uncertainty"))
        .expect("a greedy record");
    let sha = glider_core::foundation::canonical::sha256_hex(&std::fs::read(&script).unwrap());
    assert!(line.contains(&sha), "the planner file's SHA-256 is in its record");
    let record: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("outside-planners.json")).unwrap()).unwrap();
    let greedy_record = record
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == "greedy")
        .unwrap();
    assert_eq!(
        greedy_record["command_sha256"].as_str().unwrap(),
        glider_core::foundation::canonical::sha256_hex(greedy.trim_start_matches("greedy=").as_bytes())
    );
    // The built-in rows are the golden ones: an outside planner changes nothing of theirs.
    let golden = include_str!("../../core/tests/golden/benchmark-54.txt");
    let direct_1_fixed: Vec<_> = of("direct")
        .into_iter()
        .filter(|r| r[col("seed")] == "1" && r[col("dive")] == "fixed")
        .collect();
    assert_eq!(direct_1_fixed.len(), 1);
    let fp = direct_1_fixed[0][col("fingerprint")];
    assert!(golden.contains(&format!("csf direct 1 fixed {fp}")), "{fp}");
}

#[test]
fn a_plan_becomes_a_slocum_goto_list_and_seaglider_targets() {
    let dir = temp_dir("pilot");
    let run = dir.join("run");
    let o = glider_range(&[
        "run",
        "--episode",
        "csf",
        "--planner",
        "science-astar",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.join("pilot");
    let plan = run.join("plan.json");
    let o = glider_range(&[
        "pilot-files",
        "--plan",
        plan.to_str().unwrap(),
        "--episode",
        "csf",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let p: serde_json::Value = serde_json::from_slice(&std::fs::read(&plan).unwrap()).unwrap();
    let w = &p["plans"][0]["waypoints"];
    // DDMM.MMMM by hand: degrees, then the minutes to four decimals, the sign in front.
    let ddmm = |deg: f64| {
        let m = (deg.abs() * 60.0 * 1e4).round() / 1e4;
        format!(
            "{}{}{:07.4}",
            if deg < 0.0 { "-" } else { "" },
            (m / 60.0).floor(),
            m - 60.0 * (m / 60.0).floor()
        )
    };
    let (lon, lat) = (w[0]["lon_deg"].as_f64().unwrap(), w[0]["lat_deg"].as_f64().unwrap());
    let goto = std::fs::read_to_string(out.join("g1_goto_l10.ma")).unwrap();
    let n = w.as_array().unwrap().len();
    assert!(
        goto.contains(&format!("{} {}  # waypoint 1", ddmm(lon), ddmm(lat))),
        "{goto}"
    );
    // The recovery point (-87.63, 29.35 in CSF) closes the list unless the plan ends there.
    let lines = goto.lines().filter(|l| l.contains("# waypoint")).count();
    assert!(lines == n || lines == n + 1, "{lines} lines for {n} waypoints");
    assert!(goto.contains(&format!("b_arg: num_waypoints(nodim) {lines}")));
    let targets = std::fs::read_to_string(out.join("g1_targets")).unwrap();
    assert!(
        targets.contains(&format!("A1 lat={} lon={} radius=", ddmm(lat), ddmm(lon))),
        "{targets}"
    );
    assert!(
        targets.trim_end().ends_with(&format!("goto=A{lines}")),
        "the last target holds: {targets}"
    );
    // Neither file holds a dwell: each one in the plan is named for the pilot.
    let said = String::from_utf8_lossy(&o.stdout);
    let dwells: Vec<(usize, f64)> = w
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .filter_map(|(k, w)| w["dwell_s"].as_f64().filter(|&d| d > 0.0).map(|d| (k + 1, d)))
        .collect();
    assert!(!dwells.is_empty(), "science-astar dwells at its targets");
    for (k, d) in dwells {
        assert!(said.contains(&format!("g1 waypoint {k} has a {d} s dwell")), "{said}");
    }
    // A plan made for another episode is refused, not closed with this one's recovery point.
    let dse = dir.join("dse");
    let o = glider_range(&["run", "--episode", "dse", "--out", dse.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = glider_range(&[
        "pilot-files",
        "--plan",
        dse.join("plan.json").to_str().unwrap(),
        "--episode",
        "csf",
        "--out",
        dir.join("wrong").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("is not a plan that can be flown in episode csf"),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("outside the mission grid"), "{}", stderr(&o));
    assert!(!dir.join("wrong").exists(), "nothing is written");
}

#[test]
fn report_names_what_a_folder_lacks() {
    let dir = temp_dir("report-empty");
    std::fs::create_dir_all(&dir).unwrap();
    let o = glider_range(&[
        "report",
        dir.to_str().unwrap(),
        "--out",
        dir.join("r.html").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("batch.json") && e.contains("bench output folder"), "{e}");
    // A summary.csv cut short is refused by line.
    for (name, text) in [
        ("batch.json", "{\"planners\": []}"),
        ("stats.json", "{\"families\": []}"),
    ] {
        std::fs::write(dir.join(name), text).unwrap();
    }
    std::fs::write(dir.join("summary.csv"), "episode,planner,dive\ncsf,direct\n").unwrap();
    let o = glider_range(&[
        "report",
        dir.to_str().unwrap(),
        "--out",
        dir.join("r.html").to_str().unwrap(),
    ]);
    assert!(
        stderr(&o).contains("summary.csv line 2 has 2 fields, the header 3"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn the_robust_preset_flies_seeded_oceans_and_a_failed_mission_is_an_outcome() {
    let dir = temp_dir("bench-robust");
    let args = |out: &str| -> Vec<String> {
        [
            "bench",
            "--preset",
            "robust",
            "--episodes",
            "dse-seeded",
            "--seeds",
            "1..3",
            "--out",
            out,
        ]
        .map(String::from)
        .to_vec()
    };
    let out = dir.to_str().unwrap();
    let o = glider_range(&args(out).iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "a robust batch exits 0: {}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("did not complete and recover cleanly (outcomes"),
        "{text}"
    );
    let batch: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join("batch.json")).unwrap()).unwrap();
    let planners = glider_core::planning::planners::built_in().len() as u64;
    assert_eq!(
        (batch["preset"].as_str(), batch["missions"].as_u64()),
        (Some("robust"), Some(3 * planners))
    );
    let summary = std::fs::read_to_string(dir.join("summary.csv")).unwrap();
    let header: Vec<&str> = summary.lines().next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<&str>> = summary.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert!(
        rows.iter().any(|r| r[col("planner")] == "adaptive-science"),
        "every built-in planner flies"
    );
    // Each seed draws its own ocean: direct's skill differs from seed to seed.
    let direct: Vec<&str> = rows
        .iter()
        .filter(|r| r[col("planner")] == "direct")
        .map(|r| r[col("skill")])
        .collect();
    assert_eq!(direct.len(), 3);
    assert!(direct[0] != direct[1] && direct[1] != direct[2], "{direct:?}");
    // The planner was given a seed derived from the ocean's, never the ocean's own.
    let dataset = std::fs::read_to_string(dir.join("dataset.jsonl")).unwrap();
    let first: serde_json::Value = serde_json::from_str(dataset.lines().next().unwrap()).unwrap();
    assert_eq!(
        first["planner"]["seed"].as_u64(),
        Some(glider_core::pipeline::families::planner_seed(1))
    );
    // The same batch, strict, fails on the same missions.
    let mut strict = args(dir.join("strict").to_str().unwrap());
    strict.push("--fail-on-violation".into());
    let o = glider_range(&strict.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(stderr(&o).contains("did not complete and recover cleanly"));
    assert_eq!(o.status.code(), Some(3), "a violation asked to fail on is exit code 3");
}

/// Standard output closed early or full, usage errors, bad input and JSON errors end with
/// the documented exit codes (crates/cli/src/exit.rs), never a panic.
#[test]
fn exit_codes_and_error_output_are_the_documented_ones() {
    use std::process::Stdio;
    let bin = env!("CARGO_BIN_EXE_glider-range");
    // A reader that goes away at once: `glider-range planners | true`.
    let mut child = Command::new(bin)
        .args(["bench", "--help"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "a closed pipe ends quietly: {}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    let mut child = Command::new(bin)
        .arg("planners")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
    // A full disk behind standard output.
    if let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let o = Command::new(bin).arg("planners").stdout(full).output().unwrap();
        assert_eq!(o.status.code(), Some(74), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("writing to standard output: No space left on device"),
            "{}",
            stderr(&o)
        );
    }
    let o = glider_range(&["frobnicate"]);
    assert_eq!(o.status.code(), Some(2), "a usage error is clap's 2");
    let o = glider_range(&["run", "--episode", "atlantis", "--out", "/nonexistent/out"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).starts_with("Error: `atlantis` is not a built-in episode"),
        "{}",
        stderr(&o)
    );
    // The same errors as one line of JSON each, for scripts.
    let json = |args: &[&str]| -> (Option<i32>, serde_json::Value) {
        let o = glider_range(args);
        let text = stderr(&o);
        assert_eq!(text.lines().count(), 1, "one line: {text}");
        (o.status.code(), serde_json::from_str(&text).expect("JSON on stderr"))
    };
    let (code, v) = json(&[
        "run",
        "--episode",
        "atlantis",
        "--out",
        "/nonexistent/out",
        "--errors",
        "json",
    ]);
    assert_eq!(code, Some(1));
    assert_eq!(v["error"]["code"], 1);
    assert_eq!(v["error"]["kind"], "input");
    assert!(
        v["error"]["message"]
            .as_str()
            .unwrap()
            .contains("`atlantis` is not a built-in episode")
    );
    assert!(v["error"]["causes"].as_array().is_some_and(|c| !c.is_empty()));
    let (code, v) = json(&["--errors=json", "run", "--episode", "csf"]);
    assert_eq!((code, v["error"]["kind"].as_str()), (Some(2), Some("usage")));
    assert!(v["error"]["message"].as_str().unwrap().contains("--out"), "{v}");
    // An output directory that cannot be made is an output error, naming it.
    let dir = temp_dir("exit-codes");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let under = file.join("out");
    let (code, v) = json(&["--errors=json", "run", "--out", under.to_str().unwrap()]);
    assert_eq!((code, v["error"]["kind"].as_str()), (Some(74), Some("output")), "{v}");
    assert!(
        v["error"]["message"]
            .as_str()
            .unwrap()
            .starts_with(&format!("creating {}", under.display())),
        "{v}"
    );
    // Options a spec overrides are refused with it, not silently dropped; so are seeds
    // that are not numbers, and an import of nothing.
    let spec = dir.join("spec.json");
    std::fs::write(&spec, glider_range(&["spec"]).stdout).unwrap();
    let out = dir.join("o");
    let (spec, out) = (spec.to_str().unwrap(), out.to_str().unwrap());
    for (args, says) in [
        (
            vec!["run", "--spec", spec, "--episode", "dse", "--out", out],
            "--episode",
        ),
        (
            vec!["run", "--spec", spec, "--planner", "transect", "--out", out],
            "--planner",
        ),
        (
            vec!["run", "--spec", spec, "--seed", "5", "--out", out],
            "--seed cannot be used with --spec",
        ),
        (vec!["bench", "--seeds", "abc", "--out", out], "`abc` is not a seed"),
        (vec!["episode", "import", "x", "--out", out], "nothing to import"),
    ] {
        let o = glider_range(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
    }
}

/// A `bench --out DIR` killed mid-batch resumes on rerun: the outside planner is asked only
/// for the missions it had not finished, and summary.csv equals an uninterrupted run's.
#[test]
fn a_killed_bench_resumes_without_losing_or_repeating_a_mission() {
    let dir = temp_dir("bench-resume");
    std::fs::create_dir_all(&dir).unwrap();
    // A slow outside planner that logs each plan it is asked for, then flies direct.
    let log = dir.join("asked.log");
    let script = dir.join("slow.py");
    std::fs::write(
        &script,
        format!(
            "import json, sys, time\n\
             for line in sys.stdin:\n    m = json.loads(line)\n\
             \x20   if m['type'] == 'hello':\n        a = {{'type': 'hello', 'name': 'slow', 'version': '1', 'capabilities': ['plan']}}\n\
             \x20   else:\n        open({log:?}, 'a').write(str(m['seed']) + '\\n')\n        time.sleep(0.7)\n\
             \x20       f = json.load(open(m['view_path']))['mission']['fleet']\n\
             \x20       a = {{'type': 'plan', 'plans': [{{'glider_id': g['id'], 'waypoints': [g['recovery']]}} for g in f]}}\n\
             \x20   print(json.dumps(a), flush=True)\n",
            log = log.display().to_string()
        ),
    )
    .unwrap();
    let planner = format!("slow=python3 {}", script.display());
    let args = |out: &Path| -> Vec<String> {
        [
            "bench",
            "--preset",
            "paper",
            "--episodes",
            "csf",
            "--seeds",
            "1,2,3",
            "--no-parquet",
            "--planner",
            &planner,
            "--out",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([out.display().to_string()])
        .collect()
    };
    let whole = dir.join("whole");
    let o = Command::new(env!("CARGO_BIN_EXE_glider-range"))
        .args(args(&whole))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !whole.join(".bench-partial").exists(),
        "a finished batch keeps no partial missions"
    );
    let asked = |log: &Path| std::fs::read_to_string(log).unwrap_or_default().lines().count();
    assert_eq!(asked(&log), 3, "one plan per outside case");
    std::fs::remove_file(&log).unwrap();

    let cut = dir.join("cut");
    let mut child = Command::new(env!("CARGO_BIN_EXE_glider-range"))
        .args(args(&cut))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let partial = cut.join(".bench-partial");
    let kept = |p: &Path| {
        std::fs::read_dir(p).map_or(0, |d| {
            d.filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "zip"))
            })
            .count()
        })
    };
    let started = std::time::Instant::now();
    while kept(&partial) < 1 && started.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let at_kill = kept(&partial);
    assert!(
        (1..3).contains(&at_kill),
        "killed after {at_kill} of 3 outside missions"
    );
    assert!(!cut.join("summary.csv").exists(), "killed before the batch was written");
    let before = asked(&log);

    let o = Command::new(env!("CARGO_BIN_EXE_glider-range"))
        .args(args(&cut))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        asked(&log) - before,
        3 - at_kill,
        "the rerun asked only for the missions not kept"
    );
    for file in ["summary.csv", "dataset.jsonl"] {
        assert_eq!(
            std::fs::read(cut.join(file)).unwrap(),
            std::fs::read(whole.join(file)).unwrap(),
            "{file} of the resumed batch equals the uninterrupted one's"
        );
    }
    assert!(!partial.exists());
}

/// Each seed of a seeded family is its own ocean: an outside planner in the benchmark is
/// given that seed's view (it was once given the first seed's for all of them).
#[test]
fn an_outside_planner_gets_each_seeded_oceans_own_view() {
    let dir = temp_dir("bench-seeded-views");
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("views.log");
    let script = dir.join("logview.py");
    std::fs::write(
        &script,
        format!(
            "import json, sys\n\
             for line in sys.stdin:\n    m = json.loads(line)\n\
             \x20   if m['type'] == 'hello':\n        a = {{'type': 'hello', 'name': 'logview', 'version': '1', 'capabilities': ['plan']}}\n\
             \x20   else:\n        v = json.load(open(m['view_path']))\n\
             \x20       open({log:?}, 'a').write(str(m['seed']) + ' ' + v['digest'] + '\\n')\n\
             \x20       a = {{'type': 'plan', 'plans': [{{'glider_id': g['id'], 'waypoints': [g['recovery']]}} for g in v['mission']['fleet']]}}\n\
             \x20   print(json.dumps(a), flush=True)\n",
            log = log.display().to_string()
        ),
    )
    .unwrap();
    let planner = format!("logview=python3 {}", script.display());
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_glider-range"))
        .args([
            "bench",
            "--episodes",
            "csf-seeded",
            "--seeds",
            "1,2",
            "--no-parquet",
            "--planner",
            &planner,
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    // (The planner's seed in a seeded family is drawn from the ocean's, one per ocean.)
    let seen: std::collections::BTreeMap<String, String> = std::fs::read_to_string(&log)
        .unwrap()
        .lines()
        .filter_map(|l| l.split_once(' ').map(|(s, d)| (s.to_owned(), d.to_owned())))
        .collect();
    let views: std::collections::BTreeSet<&String> = seen.values().collect();
    assert_eq!((seen.len(), views.len()), (2, 2), "two oceans, two views: {seen:?}");
    let files = std::fs::read_dir(out.join("views")).unwrap().count();
    assert_eq!(files, 2, "one view file per ocean");
}

/// A planner that hangs, and has started a child that holds its pipes, is stopped with all
/// it started once it times out: nothing outlives the range, and the run ends at once
/// (an orphan holding stderr once kept `glider-range run … | head` waiting).
#[cfg(target_os = "linux")]
#[test]
fn a_timed_out_planner_and_what_it_started_are_stopped() {
    let dir = temp_dir("outside-hung");
    std::fs::create_dir_all(&dir).unwrap();
    let pid_file = dir.join("child.pid");
    let script = dir.join("hung.py");
    std::fs::write(
        &script,
        format!(
            "import subprocess, sys, time\n\
             child = subprocess.Popen(['sleep', '60'])\n\
             open({pid:?}, 'w').write(str(child.pid))\n\
             sys.stdin.readline()\n\
             while True:\n    time.sleep(1)\n",
            pid = pid_file.display().to_string()
        ),
    )
    .unwrap();
    let started = std::time::Instant::now();
    let o = glider_range(&[
        "run",
        "--episode",
        "csf",
        "--planner-cmd",
        &format!("python3 {}", script.display()),
        "--planner-timeout",
        "2",
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    let took = started.elapsed().as_secs_f64();
    assert!(
        stderr(&o).contains("did not answer `hello` within 2 s"),
        "{}",
        stderr(&o)
    );
    assert!(took < 20.0, "the run took {took} s");
    let pid = std::fs::read_to_string(&pid_file).unwrap();
    // Gone, or dead and waiting to be reaped by whatever this system's init is.
    let state = std::fs::read_to_string(format!("/proc/{}/stat", pid.trim())).unwrap_or_default();
    let running = state.split(") ").nth(1).is_some_and(|rest| !rest.starts_with('Z'));
    assert!(!running, "the planner's child still runs: {state}");
}
