// A mission refusal in the Mission form's words: the form's label and unit first, the spec's
// path and value after; other messages untouched; every label is the form's own.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { FORM_LABELS, inFormWords, refusedKey, routeHint, supportInWords } from "../../web/app/fieldwords.js";
import { missionForm } from "../../web/app/edits.js";

test("a horizon in seconds is shown in the form's hours, the spec's path kept", () => {
  assert.equal(
    inFormWords("preflight: mission field `clock.horizon_s` = -36000: must be a positive, finite number"),
    "preflight: Horizon (h) = -10: must be a positive, finite number (mission field `clock.horizon_s` = -36000)");
});

test("a fleet member after the first is named, and a reason with a semicolon is kept whole", () => {
  const text = "mission field `fleet[2].vehicle.speed_mps` = 4.2: is over 2 m/s, faster than any glider flies (0.2–0.5 m/s through the water; about 1 with a thruster)";
  assert.equal(inFormWords(text),
    "Speed through water (m/s) of glider 3 = 4.2: is over 2 m/s, faster than any glider flies (0.2–0.5 m/s through the water; about 1 with a thruster) (mission field `fleet[2].vehicle.speed_mps` = 4.2)");
  assert.match(inFormWords("mission field `fleet[0].dive.surface_interval_s` = 7200: x"), /^Surface every \(h\) = 2: x/);
});

test("fields the form does not show, and other refusals, are unchanged", () => {
  for (const text of ["mission field `fleet[0].dive.dive_rate_mps` = 0.5: exceeds vehicle.max_vertical_speed_mps",
    "mission field `fleet` has 101 gliders, more than 100", "plan for glider `g1`, waypoint 1 at (-87.60000, 30.46000) is on land"]) {
    assert.equal(inFormWords(text), text);
  }
});

test("every label is one the Mission form shows", () => {
  const html = readFileSync(new URL("../../web/index.html", import.meta.url), "utf8");
  for (const label of FORM_LABELS) assert.ok(html.includes(`${label}`), label);
});

test("a plan refused for crossing a no-go zone says what to do, by where the route came from", () => {
  assert.match(routeHint("plan-crossing", { source: "planner", planner: "direct", seed: 1 }), /^ \(`direct` draws its legs straight: on Routes, choose a planner that goes around land and no-go zones, such as bathy-astar/);
  const drawn = { source: /** @type {const} */ ("plan"), plan: { plans: [] } };
  assert.match(routeHint("plan-crossing", drawn), /^ \(the route is fixed: /);
  assert.equal(routeHint("plan-crossing", { source: "planner", planner: "bathy-astar", seed: 1 }), "", "an A* planner's route is replanned, not the reason");
  assert.equal(routeHint(undefined, drawn), "", "a refusal of another kind");
});

test("every out-of-support policy the core has is said in words, an unknown one by name", () => {
  const core = readFileSync(new URL("../../crates/core/src/foundation/grid/mod.rs", import.meta.url), "utf8");
  const body = core.slice(core.indexOf("pub enum Support {"));
  const variants = [...body.slice(0, body.indexOf("}")).matchAll(/^\s+([A-Z]\w*),/gm)].map((m) => m[1].toLowerCase());
  assert.deepEqual(variants, ["clamp", "zero", "error"]);
  for (const v of variants) assert.ok(!supportInWords(v).startsWith("policy"), `${v}: ${supportInWords(v)}`);
  assert.equal(supportInWords("clamp"), "held at the edge value");
  assert.equal(supportInWords("wrap"), "policy wrap");
});

test("the form field a refusal names, for putting back only that one", () => {
  assert.equal(refusedKey("mission field `fleet[2].vehicle.speed_mps` = 4.2: is over 2 m/s"), "speed_mps");
  assert.equal(refusedKey("preflight: mission field `clock.horizon_s` = -36000: must be a positive, finite number"), "horizon_h");
  assert.equal(refusedKey("mission field `fleet[0].deployment`: latitude 95 is outside [-90, 90]"), "deployment");
  assert.equal(refusedKey("mission field `fleet` = 2.5: must be a whole number of gliders from 1 to 6 here"), "fleet");
  assert.equal(refusedKey("horizon 12.0 h is shorter than the no-current lower bound 49.0 h"), null, "a refusal of the whole");
  assert.equal(refusedKey("mission field `fleet[0].dive.dive_rate_mps` = 0.5: exceeds vehicle.max_vertical_speed_mps"), null, "not a field of the form");
  // Every key named is one of the form's values.
  const spec = JSON.parse(readFileSync(new URL("./csf-spec.json", import.meta.url), "utf8"));
  const keys = Object.keys(missionForm(spec, { divePresets: {}, slocumVehicle: /** @type {any} */ ({ pitch_deg: 26, pump_cc: 200 }) }));
  const paths = ["clock.horizon_s", "clock.output_dt_s", "clock.integration_dt_s", "clock.start_utc", "fleet", "fleet[0].deployment", "fleet[0].recovery",
    "fleet[0].recovery_radius_m", "fleet[0].vehicle.speed_mps", "fleet[0].vehicle.max_turn_rate_deg_s", "fleet[0].vehicle.max_vertical_speed_mps",
    "fleet[0].vehicle.flight.pitch_deg", "fleet[0].vehicle.flight.pump_cc", "fleet[0].dive.target_depth_m", "fleet[0].dive.min_altitude_m",
    "fleet[0].dive.surface_interval_s", "waypoints.acceptance_radius_m", "waypoints.dwell_s", "observation.interval_s", "observation.min_depth_m",
    "observation.noise_std"];
  for (const p of paths) {
    const k = refusedKey(`mission field \`${p}\` = 1: no`);
    assert.ok(k && keys.includes(k), `${p} → ${k}`);
  }
});
