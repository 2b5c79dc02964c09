// The spec edits the tabs make (web/app/edits.js), as pure functions of (spec, values):
// the Mission form, hand-drawn waypoints, segment specs, "change one thing", the window and
// no-go zones, kept routes. Expected values are written out by hand from the forms' units
// (hours, kilometres) and the core's (seconds, metres); every function must leave its
// input spec unchanged.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { test } from "node:test";
import {
  diveChoice, keptRoute, missionEdit, missionForm, parseVertices, planWaypoints, plannerOf, routeMode, runLabel, runRecord,
  segmentSpec, variant, waypointAdded, waypointDeleted, waypointEdited, withDraggedWindow, withManualRoute, withNoGo,
  withRoute, withWindow, withoutNoGo,
} from "../../web/app/edits.js";

/** @typedef {import("../../web/app/types.js").Spec} Spec */
/** @typedef {import("../../web/app/types.js").DivePolicy} DivePolicy */

/** `glider-range spec --dive fixed`: the default CSF experiment. */
const CSF = /** @type {Spec} */ (JSON.parse(readFileSync(new URL("./csf-spec.json", import.meta.url), "utf8")));
const spec = () => structuredClone(CSF);

/** `DivePolicy::preset` (crates/core/src/mission.rs), as `hello` gives them. */
const preset = (/** @type {string} */ name, /** @type {number} */ target_depth_m) =>
  ({ name, target_depth_m, min_altitude_m: 5, surface_interval_s: 7200, surface_duration_s: 300, dive_rate_mps: 0.15, climb_rate_mps: 0.15 });
/** @type {Record<string, DivePolicy>} */
const PRESETS = { fixed: preset("fixed", 100), shallow: preset("shallow", 40), deep: preset("deep", 200) };
const SLOCUM = /** @type {import("../../web/app/types.js").FlightVehicle} */ ({ tier: "steady-flight", pitch_deg: 26, pump_cc: 200, density_kgm3: 1025 });
const CORE = { divePresets: PRESETS, slocumVehicle: SLOCUM };

/** The Mission form as the page fills it from the CSF spec. */
const formOf = (/** @type {Spec} */ s) => missionForm(s, CORE);

test("the Mission form as filled gives back the same spec", () => {
  const s = spec();
  assert.deepEqual(missionEdit(s, formOf(s), CORE), CSF);
  assert.deepEqual(s, CSF, "the input is unchanged");
});

test("the form of a flown glider shows its tier, trim and dive, and gives back the same spec", () => {
  const flown = missionEdit(spec(), { ...formOf(CSF), flight: "dynamic-flight", pitch_deg: 22, pump_cc: 250, dive: "deep", target_depth_m: 200 }, CORE);
  const f = formOf(flown);
  assert.deepEqual([f.flight, f.pitch_deg, f.pump_cc, f.dive, f.target_depth_m], ["dynamic-flight", 22, 250, "deep", 200]);
  assert.deepEqual(missionEdit(flown, f, CORE), flown);
  assert.deepEqual([formOf(CSF).pitch_deg, formOf(CSF).pump_cc], [26, 200], "without a flight model, the Slocum trim");
});

test("the Mission form converts hours to seconds and trims the start time", () => {
  const got = missionEdit(spec(), { ...formOf(CSF), horizon_h: 12, surface_interval_h: 1.5, start_utc: " 2024-06-02T06:00:00Z " }, CORE);
  assert.equal(got.mission.clock.horizon_s, 43200);
  assert.equal(got.mission.clock.start_utc, "2024-06-02T06:00:00Z");
  assert.equal(got.mission.fleet[0].dive.surface_interval_s, 5400);
  assert.equal(got.mission.fleet[0].dive.name, "custom", "a changed interval is no longer the preset");
});

test("choosing the deep preset writes the core's preset; changing its depth makes it custom", () => {
  const deep = missionEdit(spec(), { ...formOf(CSF), dive: "deep", target_depth_m: 200 }, CORE);
  assert.deepEqual(deep.mission.fleet[0].dive, PRESETS.deep);
  assert.equal(diveChoice(deep.mission.fleet[0], PRESETS), "deep");
  const custom = missionEdit(spec(), { ...formOf(CSF), dive: "deep", target_depth_m: 150 }, CORE);
  assert.deepEqual(custom.mission.fleet[0].dive, { ...CSF.mission.fleet[0].dive, name: "custom", target_depth_m: 150 });
  assert.equal(diveChoice(custom.mission.fleet[0], PRESETS), "custom");
});

test("a flight tier adds the Slocum vehicle with the form's pitch and pump; kinematic removes it", () => {
  const flown = missionEdit(spec(), { ...formOf(CSF), flight: "dynamic-flight", pitch_deg: 22, pump_cc: 250 }, CORE);
  assert.deepEqual(flown.mission.fleet[0].vehicle, {
    speed_mps: 0.42, max_turn_rate_deg_s: 1, max_vertical_speed_mps: 0.3,
    flight: { tier: "dynamic-flight", pitch_deg: 22, pump_cc: 250, density_kgm3: 1025 },
  });
  const back = missionEdit(flown, formOf(CSF), CORE);
  assert.deepEqual(back.mission.fleet[0].vehicle, CSF.mission.fleet[0].vehicle);
  assert.equal("flight" in back.mission.fleet[0].vehicle, false);
});

test("a fleet of three: gliders 0.03° apart eastward, same recovery, ids g2 and g3", () => {
  const got = missionEdit(spec(), { ...formOf(CSF), fleet: 3 }, CORE);
  assert.deepEqual(got.mission.fleet.map((g) => g.id), ["g1", "g2", "g3"]);
  assert.deepEqual(got.mission.fleet.map((g) => g.deployment.lon_deg), [-87.25, -87.25 + 0.03, -87.25 + 0.06]);
  assert.ok(got.mission.fleet.every((g) => g.deployment.lat_deg === 29.93 && g.recovery.lon_deg === -87.63 && g.recovery.lat_deg === 29.35));
  // Anything but a whole number from 1 to 6 is refused in words, not rounded or clamped unseen.
  for (const fleet of [9, 0, 1.5, NaN]) {
    assert.throws(() => missionEdit(spec(), { ...formOf(CSF), fleet }, CORE), /mission field `fleet` = .*: must be a whole number of gliders from 1 to 6/, String(fleet));
  }
  assert.equal(missionEdit(spec(), { ...formOf(CSF), fleet: 6 }, CORE).mission.fleet.length, 6);
});

test("a hand-drawn plan for one glider gives way to the direct planner when the fleet grows", () => {
  const drawn = withManualRoute(spec(), [{ lon_deg: -87.5, lat_deg: 29.6 }]);
  assert.deepEqual(missionEdit(drawn, { ...formOf(CSF), fleet: 2 }, CORE).route, { source: "planner", planner: "direct", seed: 1 });
  assert.deepEqual(missionEdit(drawn, formOf(CSF), CORE).route, drawn.route, "the same fleet keeps it");
});

test("a hand-drawn route takes the mission's acceptance radius and dwell where a waypoint has none", () => {
  const got = withManualRoute(spec(), [{ lon_deg: -87.5, lat_deg: 29.6 }, { lon_deg: -87.63, lat_deg: 29.35, acceptance_radius_m: 900, dwell_s: 60 }]);
  assert.deepEqual(got.route, {
    source: "plan",
    plan: { plans: [{
      glider_id: "g1",
      waypoints: [
        { lon_deg: -87.5, lat_deg: 29.6, acceptance_radius_m: 500, dwell_s: 0 },
        { lon_deg: -87.63, lat_deg: 29.35, acceptance_radius_m: 900, dwell_s: 60 },
      ],
      provenance: { planner: "manual", version: "page", seed: 0, params: null },
    }] },
  });
  assert.equal(routeMode(got), "manual");
  assert.equal(plannerOf(got), "manual");
  assert.equal(routeMode(CSF), "planner");
  assert.equal(plannerOf(CSF), "direct");
});

const W = (/** @type {number} */ lon, /** @type {number} */ lat) => ({ lon_deg: lon, lat_deg: lat, acceptance_radius_m: 500, dwell_s: 0 });

test("adding a waypoint puts it halfway along the route's longest leg, in that leg", () => {
  // Deployment (-87.25, 29.93) → A is about 29 km, A → the recovery about 45 km.
  const wps = [W(-87.4, 29.7), W(-87.63, 29.35)];
  const got = waypointAdded(CSF, wps);
  assert.equal(got.length, 3);
  assert.deepEqual(got[0], wps[0]);
  assert.deepEqual(got[2], wps[1]);
  assert.ok(Math.abs(got[1].lon_deg - (-87.4 + -87.63) / 2) < 1e-12 && Math.abs(got[1].lat_deg - (29.7 + 29.35) / 2) < 1e-12);
  // When the first leg is the longest, the new point goes first.
  const early = waypointAdded(CSF, [W(-87.6, 29.4), W(-87.63, 29.35)]);
  assert.ok(Math.abs(early[0].lon_deg - (-87.25 + -87.6) / 2) < 1e-12 && early[1].lon_deg === -87.6, JSON.stringify(early));
  assert.equal(got[1].acceptance_radius_m, undefined, "the mission's default is filled in by withManualRoute");
  const first = waypointAdded(CSF, []);
  assert.deepEqual(first.map((w) => [w.lon_deg, w.lat_deg]), [[(-87.25 + -87.63) / 2, (29.93 + 29.35) / 2]], "with none, halfway to the recovery");
});

test("deleting and editing waypoints leave the other waypoints and the input alone", () => {
  const wps = [W(-87.4, 29.7), W(-87.5, 29.6), W(-87.63, 29.35)];
  const before = structuredClone(wps);
  assert.deepEqual(waypointDeleted(wps, 1), [wps[0], wps[2]]);
  assert.deepEqual(waypointEdited(wps, 2, "dwell_s", 600), [wps[0], wps[1], { ...wps[2], dwell_s: 600 }]);
  assert.deepEqual(wps, before);
  const plan = { sha256: "s", budget: [], planner: { id: "direct", version: "1", seed: 1 }, plan: { plans: [{ glider_id: "g1", waypoints: wps, provenance: { planner: "direct", version: "1", seed: 1, params: null } }] } };
  const copy = planWaypoints(plan);
  copy[0].lon_deg = 0;
  assert.equal(wps[0].lon_deg, -87.4, "the plan's waypoints are copied");
  assert.deepEqual(planWaypoints(null), []);
});

test("segment specs: sectors at the midpoint, a corridor along the line in metres, targets, partition", () => {
  const v = { count: 4, half_width_km: 8, method: /** @type {const} */ ("voronoi"), target: "-87.5 29.6; -87.4 29.6; -87.4 29.7" };
  assert.deepEqual(segmentSpec(CSF, "off", v), { mode: "off" });
  const sectors = segmentSpec(CSF, "sectors", v);
  assert.equal(sectors.mode, "sectors");
  assert.ok(sectors.mode === "sectors" && Math.abs(sectors.center.lon_deg + 87.44) < 1e-12 && Math.abs(sectors.center.lat_deg - 29.64) < 1e-12);
  assert.ok(sectors.mode === "sectors" && sectors.count === 4 && sectors.assign.length === 0);
  assert.deepEqual(segmentSpec(CSF, "corridor", v), { mode: "corridor", line: [{ lat_deg: 29.93, lon_deg: -87.25 }, { lat_deg: 29.35, lon_deg: -87.63 }], half_width_m: 8000 });
  assert.deepEqual(segmentSpec(CSF, "targets", v), { mode: "targets", regions: [{ name: "target 1", polygon: [
    { lon_deg: -87.5, lat_deg: 29.6 }, { lon_deg: -87.4, lat_deg: 29.6 }, { lon_deg: -87.4, lat_deg: 29.7 }] }] });
  assert.deepEqual(segmentSpec(CSF, "reachable", v), { mode: "reachable" });
  assert.deepEqual(segmentSpec(CSF, "partition", { ...v, method: "strips" }), { mode: "partition", method: "strips" });
  assert.throws(() => segmentSpec(CSF, "targets", { ...v, target: "-87.5 29.6; -87.4 29.6" }), /at least three vertices/);
  assert.throws(() => segmentSpec(CSF, "spiral", v), /no segmentation `spiral`/);
  for (const count of [-3, 0, 2.5, NaN]) assert.throws(() => segmentSpec(CSF, "sectors", { ...v, count }), /number of sectors must be a whole number, 1 or more/);
  for (const half_width_km of [0, -1, Infinity, NaN]) assert.throws(() => segmentSpec(CSF, "corridor", { ...v, half_width_km }), /half-width must be a positive number of kilometres/);
});

test("the corridor's line is a copy, not the spec's own points", () => {
  const s = spec();
  const seg = segmentSpec(s, "corridor", { count: 4, half_width_km: 8, method: "voronoi", target: "" });
  assert.ok(seg.mode === "corridor");
  seg.line[0].lon_deg = 0;
  assert.equal(s.mission.fleet[0].deployment.lon_deg, -87.25);
});

test("vertices parse as `lon lat;` pairs, with commas or spaces, and fewer than three are refused", () => {
  assert.deepEqual(parseVertices(" -88 30; -87.9,30 ; -87.9 30.1 ;"), [{ lon_deg: -88, lat_deg: 30 }, { lon_deg: -87.9, lat_deg: 30 }, { lon_deg: -87.9, lat_deg: 30.1 }]);
  for (const bad of ["", "-88 30; -87.9 30", "-88 30; -87.9 north; -87.9 30.1", "-88 30 1; -87.9 30; -87.9 30.1"]) {
    assert.throws(() => parseVertices(bad), /give at least three vertices as `lon lat; lon lat; lon lat`, in degrees/, bad);
  }
});

test("the window: typed values as they are, a dragged box rounded to 0.01°", () => {
  const typed = withWindow(spec(), { domain: { west_deg: -88.05, south_deg: 29.1, east_deg: -87.1, north_deg: 30.4 }, resolution_deg: 0.02, reconstruction: "bicubic", shallow_threshold_m: 30 });
  assert.deepEqual(typed.region, { ...CSF.region, domain: { west_deg: -88.05, south_deg: 29.1, east_deg: -87.1, north_deg: 30.4 }, resolution_deg: 0.02, reconstruction: "bicubic", shallow_threshold_m: 30 });
  const dragged = withDraggedWindow(spec(), { west_deg: -88.0449, south_deg: 29.1051, east_deg: -86.951, north_deg: 30.5549 });
  assert.deepEqual(dragged.region.domain, { west_deg: -88.04, south_deg: 29.11, east_deg: -86.95, north_deg: 30.55 });
});

test("no-go zones: added with their vertices (an empty name numbered), deleted by index", () => {
  const one = withNoGo(spec(), "firing range", [[-88, 30], [-87.9, 30], [-87.9, 30.1]]);
  assert.deepEqual(one.region.no_go, [{ name: "firing range", polygon: [{ lon_deg: -88, lat_deg: 30 }, { lon_deg: -87.9, lat_deg: 30 }, { lon_deg: -87.9, lat_deg: 30.1 }] }]);
  const two = withNoGo(one, "  ", [[-87.5, 29.5], [-87.4, 29.5], [-87.4, 29.6]]);
  assert.equal(two.region.no_go[1].name, "zone 2");
  assert.deepEqual(withoutNoGo(two, 0).region.no_go, [two.region.no_go[1]]);
  assert.equal(one.region.no_go.length, 1, "the input is unchanged");
});

test("change one thing: each factor changes that factor only, for every glider", () => {
  const two = missionEdit(spec(), { ...formOf(CSF), fleet: 2 }, CORE);
  const same = (/** @type {Spec} */ got, /** @type {(s: Spec) => void} */ change) => {
    const want = structuredClone(two);
    change(want);
    assert.deepEqual(got, want);
  };
  same(variant(two, "planner", " science-astar ", PRESETS), (s) => { s.route = { source: "planner", planner: "science-astar", seed: 1 }; });
  same(variant(two, "seed", "7", PRESETS), (s) => { if (s.route.source === "planner") s.route.seed = 7; });
  same(variant(two, "dive", "shallow", PRESETS), (s) => { for (const g of s.mission.fleet) g.dive = { ...PRESETS.shallow }; });
  same(variant(two, "currents", "toggle", PRESETS), (s) => { s.currents = { source: "off" }; });
  same(variant(variant(two, "currents", "", PRESETS), "currents", "", PRESETS), (s) => { s.currents = { source: "frozen" }; });
  same(variant(two, "speed", "0.3", PRESETS), (s) => { for (const g of s.mission.fleet) g.vehicle.speed_mps = 0.3; });
  assert.deepEqual(two, missionEdit(spec(), { ...formOf(CSF), fleet: 2 }, CORE), "the input is unchanged");
});

test("change one thing refuses values the factor cannot take, naming what it can", () => {
  assert.throws(() => variant(CSF, "dive", "sideways", PRESETS), /the dive policy is fixed, shallow or deep/);
  assert.throws(() => variant(CSF, "speed", "-1", PRESETS), /the speed must be a positive number of m\/s/);
  assert.throws(() => variant(CSF, "speed", "fast", PRESETS), /positive number/);
  const drawn = withManualRoute(spec(), [{ lon_deg: -87.5, lat_deg: 29.6 }]);
  assert.throws(() => variant(drawn, "seed", "2", PRESETS), /the seed only changes a built-in planner's route/);
  assert.deepEqual(variant(drawn, "planner", "direct", PRESETS).route, { source: "planner", planner: "direct", seed: 1 }, "a plan has no seed: 1");
});

test("runs and kept routes: labels, records, and a kept route flown on the current experiment", () => {
  assert.equal(runLabel(CSF), "direct, fixed dive, 0.42 m/s");
  const long = structuredClone(CSF);
  long.mission.clock.horizon_s = 2000 * 3600;
  assert.equal(runLabel(long), "direct, fixed dive, 0.42 m/s, 2000 h horizon", "a run with another horizon is told apart");
  const metrics = /** @type {import("../../web/app/types.js").Metrics} */ (/** @type {unknown} */ ({ skill: 0.5 }));
  assert.deepEqual(runRecord({ fingerprint: "sha256:f", digest: "sha256:d", metrics }, CSF, "a run"),
    { label: "a run", planner: "direct", fingerprint: "sha256:f", digest: "sha256:d", metrics, spec: CSF });
  const plan = { sha256: "sha256:p", budget: [], planner: { id: "direct", version: "1", seed: 1 }, plan: { plans: [{ glider_id: "g1", waypoints: [W(-87.63, 29.35)], provenance: { planner: "direct", version: "1", seed: 1, params: null } }] } };
  const kept = keptRoute(CSF, plan, " ", 2);
  assert.deepEqual(kept, { name: "route 3", route: CSF.route, source: "direct", waypoints: 1, sha: "sha256:p", skill: null, distance: null });
  assert.notEqual(kept.route, CSF.route, "the route is copied");
  const edited = missionEdit(spec(), { ...formOf(CSF), speed_mps: 0.3 }, CORE);
  const drawn = withManualRoute(spec(), [{ lon_deg: -87.5, lat_deg: 29.6 }]);
  const flown = withRoute(edited, drawn.route);
  assert.deepEqual(flown, { ...edited, route: drawn.route });
});
