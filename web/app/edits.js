// Spec edits: pure functions from (spec, form values) to the next spec or the value a tab
// writes into it, with no DOM and no worker, so node's test runner checks them. The tabs
// read their forms into plain values, call these, and hand the result to the store's
// `commit`, which decides whether the core accepts it. Every function leaves its arguments
// unchanged. Names and units are the core's (`lon_deg`, `horizon_s`); forms that show
// hours or kilometres convert here, at the form's edge.

/** @typedef {import("./types.js").Spec} Spec */
/** @typedef {import("./types.js").GeoPoint} GeoPoint */
/** @typedef {import("./types.js").Waypoint} Waypoint */
/** @typedef {import("./types.js").DivePolicy} DivePolicy */
/** @typedef {import("./types.js").FlightVehicle} FlightVehicle */
/** @typedef {import("./types.js").SegmentSpec} SegmentSpec */
/** @typedef {import("./types.js").PlanReply} PlanReply */

/** Vertices typed as `lon lat; lon lat; …` (degrees); throws unless there are three or more. */
export function parseVertices(/** @type {string} */ text) {
  const pts = text.split(";").map((p) => p.trim()).filter(Boolean).map((p) => p.split(/[\s,]+/).map(Number));
  if (pts.length < 3 || pts.some((p) => p.length !== 2 || !p.every(Number.isFinite))) {
    throw new Error("give at least three vertices as `lon lat; lon lat; lon lat`, in degrees");
  }
  return pts.map(([lon, lat]) => ({ lon_deg: lon, lat_deg: lat }));
}

// ---- Bathymetry ----

/**
 * The Bathymetry form: window, grid step, reconstruction and shallow threshold.
 * @param {Spec} spec
 * @param {{domain: import("./types.js").BoundingBox, resolution_deg: number,
 *   reconstruction: import("./types.js").RegionSpec["reconstruction"], shallow_threshold_m: number}} values
 */
export function withWindow(spec, values) {
  const s = structuredClone(spec);
  s.region.domain = { ...values.domain };
  s.region.resolution_deg = values.resolution_deg;
  s.region.reconstruction = values.reconstruction;
  s.region.shallow_threshold_m = values.shallow_threshold_m;
  return s;
}

/** A window dragged on the map, rounded to 0.01° so the inputs show it as it is. */
export function withDraggedWindow(/** @type {Spec} */ spec, /** @type {import("./types.js").BoundingBox} */ box) {
  const r = (/** @type {number} */ x) => Math.round(x * 100) / 100;
  const s = structuredClone(spec);
  s.region.domain = { west_deg: r(box.west_deg), south_deg: r(box.south_deg), east_deg: r(box.east_deg), north_deg: r(box.north_deg) };
  return s;
}

/**
 * A no-go zone from `[lon, lat]` vertices; an empty name becomes `zone N`.
 * @param {Spec} spec
 * @param {string} name
 * @param {[number, number][]} points
 */
export function withNoGo(spec, name, points) {
  const s = structuredClone(spec);
  s.region.no_go.push({ name: name.trim() || `zone ${s.region.no_go.length + 1}`, polygon: points.map(([lon, lat]) => ({ lon_deg: lon, lat_deg: lat })) });
  return s;
}

/** Without the no-go zone at index `k`. */
export function withoutNoGo(/** @type {Spec} */ spec, /** @type {number} */ k) {
  const s = structuredClone(spec);
  s.region.no_go.splice(k, 1);
  return s;
}

// ---- Segments ----

/**
 * The segmentation the Segments form asks for. Sectors centre on the deployment–recovery
 * midpoint and the corridor runs along that line, both of the first glider. A count or a
 * width the core would refuse is refused here, in words, before the form is committed
 * (which would put the kept segmentation back in the form).
 * @param {Spec} spec
 * @param {string} mode
 * @param {{count: number, half_width_km: number, method: "voronoi" | "strips", target: string}} values
 * @returns {SegmentSpec}
 */
export function segmentSpec(spec, mode, values) {
  const g = spec.mission.fleet[0];
  switch (mode) {
    case "off": return { mode: "off" };
    case "sectors":
      if (!Number.isInteger(values.count) || values.count < 1) throw new Error(`the number of sectors must be a whole number, 1 or more (not ${values.count})`);
      return {
        mode: "sectors", center: { lon_deg: (g.deployment.lon_deg + g.recovery.lon_deg) / 2, lat_deg: (g.deployment.lat_deg + g.recovery.lat_deg) / 2 },
        count: values.count, assign: [],
      };
    case "corridor":
      if (!(values.half_width_km > 0 && Number.isFinite(values.half_width_km))) throw new Error(`the corridor's half-width must be a positive number of kilometres (not ${values.half_width_km})`);
      return { mode: "corridor", line: [{ ...g.deployment }, { ...g.recovery }], half_width_m: values.half_width_km * 1000 };
    case "targets": return { mode: "targets", regions: [{ name: "target 1", polygon: parseVertices(values.target) }] };
    case "reachable": return { mode: "reachable" };
    case "partition": return { mode: "partition", method: values.method };
    default: throw new Error(`no segmentation \`${mode}\``);
  }
}

// ---- Routes ----

/** The first glider's planned waypoints, copied (what the table and the map edit). */
export function planWaypoints(/** @type {PlanReply | null} */ plan) {
  return (plan?.plan.plans[0].waypoints || []).map((w) => ({ ...w }));
}

/**
 * A hand-drawn route for the first glider: waypoints without an acceptance radius or
 * dwell take the mission's defaults.
 * @param {Spec} spec
 * @param {(Partial<Waypoint> & {lon_deg: number, lat_deg: number})[]} wps
 */
export function withManualRoute(spec, wps) {
  const s = structuredClone(spec);
  const d = s.mission.waypoints;
  s.route = {
    source: "plan",
    plan: { plans: [{
      glider_id: s.mission.fleet[0].id,
      waypoints: wps.map((w) => ({ acceptance_radius_m: d.acceptance_radius_m, dwell_s: d.dwell_s, ...w })),
      provenance: { planner: "manual", version: "page", seed: 0, params: null },
    }] },
  };
  return s;
}

/**
 * "Add a waypoint": a new one halfway along the longest leg of the route (deployment,
 * then the waypoints), inserted in that leg, so the route gains a point to drag without a
 * backtrack; with no waypoints, halfway from the deployment to the recovery point.
 * @param {Spec} spec
 * @param {Waypoint[]} wps
 * @returns {(Partial<Waypoint> & {lon_deg: number, lat_deg: number})[]}
 */
export function waypointAdded(spec, wps) {
  const g = spec.mission.fleet[0];
  /** @type {(Partial<Waypoint> & GeoPoint)[]} */
  const out = wps.map((w) => ({ ...w }));
  /** @type {GeoPoint[]} */
  const path = [g.deployment, ...(wps.length ? wps : [g.recovery])];
  // Leg lengths in a local flat metric: enough to pick the longest.
  const len = (/** @type {GeoPoint} */ a, /** @type {GeoPoint} */ b) =>
    Math.hypot((b.lon_deg - a.lon_deg) * Math.cos((a.lat_deg * Math.PI) / 180), b.lat_deg - a.lat_deg);
  let k = 0;
  for (let i = 1; i + 1 < path.length; i++) if (len(path[i], path[i + 1]) > len(path[k], path[k + 1])) k = i;
  const [a, b] = [path[k], path[k + 1]];
  out.splice(Math.min(k, out.length), 0, { lon_deg: (a.lon_deg + b.lon_deg) / 2, lat_deg: (a.lat_deg + b.lat_deg) / 2 });
  return out;
}

/** Without waypoint `k`. */
export function waypointDeleted(/** @type {Waypoint[]} */ wps, /** @type {number} */ k) {
  return wps.filter((_, i) => i !== k).map((w) => ({ ...w }));
}

/**
 * Waypoint `k` with one field set from the table.
 * @param {Waypoint[]} wps
 * @param {number} k
 * @param {keyof Waypoint} key
 * @param {number} value
 */
export function waypointEdited(wps, k, key, value) {
  return wps.map((w, i) => (i === k ? { ...w, [key]: value } : { ...w }));
}

/** The planner that made the spec's route: the built-in one, or the imported plan's. */
export function plannerOf(/** @type {Spec} */ spec) {
  return spec.route.source === "planner" ? spec.route.planner : spec.route.plan.plans[0].provenance.planner;
}

/** What the Routes tab's source select shows for the spec. */
export function routeMode(/** @type {Spec} */ spec) {
  if (spec.route.source === "planner") return "planner";
  return spec.route.plan.plans[0].provenance.planner === "manual" ? "manual" : "imported";
}

/**
 * A route kept for comparison; an empty name becomes `route N`.
 * @param {Spec} spec
 * @param {PlanReply} plan  the spec's plan
 * @param {string} name
 * @param {number} count  routes already kept
 * @returns {import("./types.js").KeptRoute}
 */
export function keptRoute(spec, plan, name, count) {
  return { name: name.trim() || `route ${count + 1}`, route: structuredClone(spec.route), source: plannerOf(spec),
    waypoints: plan.plan.plans[0].waypoints.length, sha: plan.sha256, skill: null, distance: null };
}

/** The spec flown along a kept route instead of its own. */
export function withRoute(/** @type {Spec} */ spec, /** @type {import("./types.js").RouteChoice} */ route) {
  return { ...structuredClone(spec), route: structuredClone(route) };
}

// ---- Mission ----

/**
 * The Mission form's values, in the form's units (hours where it shows hours).
 * @typedef {object} MissionValues
 * @property {string} start_utc
 * @property {number} horizon_h
 * @property {number} output_dt_s
 * @property {number} integration_dt_s
 * @property {number} fleet  gliders, a whole number from 1 to 6 (anything else is refused)
 * @property {GeoPoint} deployment
 * @property {GeoPoint} recovery
 * @property {number} recovery_radius_m
 * @property {number} speed_mps
 * @property {number} max_turn_rate_deg_s
 * @property {number} max_vertical_speed_mps
 * @property {string} flight  "kinematic", "steady-flight" or "dynamic-flight"
 * @property {number} pitch_deg
 * @property {number} pump_cc
 * @property {string} dive  a preset's name or "custom"
 * @property {number} target_depth_m
 * @property {number} min_altitude_m
 * @property {number} surface_interval_h
 * @property {number} acceptance_radius_m
 * @property {number} dwell_s
 * @property {number} interval_s  sensor interval
 * @property {number} min_depth_m  sensor minimum depth
 * @property {number} noise_std
 */

/**
 * The Mission form's values for `spec` (glider 1's; the others are its copies), which
 * `missionEdit` turns back into the same spec. Without a flight model the pitch and pump
 * show the Slocum vehicle's, ready for a flight tier.
 * @param {Spec} spec
 * @param {{divePresets: Record<string, DivePolicy>, slocumVehicle: FlightVehicle}} core  from the worker's `hello`
 * @returns {MissionValues}
 */
export function missionForm(spec, { divePresets, slocumVehicle }) {
  const m = spec.mission, g = m.fleet[0], flight = g.vehicle.flight, trim = flight || slocumVehicle;
  return {
    start_utc: m.clock.start_utc, horizon_h: m.clock.horizon_s / 3600, output_dt_s: m.clock.output_dt_s, integration_dt_s: m.clock.integration_dt_s,
    fleet: m.fleet.length, deployment: { ...g.deployment }, recovery: { ...g.recovery }, recovery_radius_m: g.recovery_radius_m,
    speed_mps: g.vehicle.speed_mps, max_turn_rate_deg_s: g.vehicle.max_turn_rate_deg_s, max_vertical_speed_mps: g.vehicle.max_vertical_speed_mps,
    flight: flight ? flight.tier : "kinematic", pitch_deg: trim?.pitch_deg ?? 26, pump_cc: trim?.pump_cc ?? 200,
    dive: diveChoice(g, divePresets), target_depth_m: g.dive.target_depth_m,
    min_altitude_m: g.dive.min_altitude_m, surface_interval_h: g.dive.surface_interval_s / 3600,
    acceptance_radius_m: m.waypoints.acceptance_radius_m, dwell_s: m.waypoints.dwell_s,
    interval_s: m.observation.interval_s, min_depth_m: m.observation.min_depth_m, noise_std: m.observation.noise_std,
  };
}

/**
 * The mission the form describes. A dive equal to a preset's depths and interval is that
 * preset (from the core), otherwise a custom policy; extra gliders start 0.03° east of each
 * other and share the recovery point; a hand-drawn or imported plan for another fleet size
 * gives way to the direct planner.
 * @param {Spec} spec
 * @param {MissionValues} v
 * @param {{divePresets: Record<string, DivePolicy>, slocumVehicle: FlightVehicle}} core  from the worker's `hello`
 */
export function missionEdit(spec, v, { divePresets, slocumVehicle }) {
  const s = structuredClone(spec);
  const m = s.mission;
  m.clock.start_utc = v.start_utc.trim();
  m.clock.horizon_s = v.horizon_h * 3600;
  m.clock.output_dt_s = v.output_dt_s; m.clock.integration_dt_s = v.integration_dt_s;
  m.waypoints.acceptance_radius_m = v.acceptance_radius_m; m.waypoints.dwell_s = v.dwell_s;
  m.observation.interval_s = v.interval_s; m.observation.min_depth_m = v.min_depth_m; m.observation.noise_std = v.noise_std;
  const first = m.fleet[0];
  first.deployment = { ...v.deployment };
  first.recovery = { ...v.recovery };
  first.recovery_radius_m = v.recovery_radius_m;
  const tier = /** @type {FlightVehicle["tier"]} */ (v.flight);
  const flight = tier === "kinematic" ? undefined
    : { ...(first.vehicle.flight || slocumVehicle), tier, pitch_deg: v.pitch_deg, pump_cc: v.pump_cc };
  first.vehicle = { speed_mps: v.speed_mps, max_turn_rate_deg_s: v.max_turn_rate_deg_s, max_vertical_speed_mps: v.max_vertical_speed_mps, ...(flight ? { flight } : {}) };
  const p = divePresets[v.dive];
  const asPreset = p && v.target_depth_m === p.target_depth_m && v.min_altitude_m === p.min_altitude_m && v.surface_interval_h * 3600 === p.surface_interval_s;
  first.dive = asPreset
    ? { ...p }
    : { ...first.dive, name: "custom", target_depth_m: v.target_depth_m, min_altitude_m: v.min_altitude_m, surface_interval_s: v.surface_interval_h * 3600 };
  if (!(Number.isInteger(v.fleet) && v.fleet >= 1 && v.fleet <= 6)) {
    throw new Error(`mission field \`fleet\` = ${v.fleet}: must be a whole number of gliders from 1 to 6 here (a spec file may hold up to 100)`);
  }
  const n = v.fleet;
  m.fleet = Array.from({ length: n }, (_, k) => (k === 0 ? first : {
    ...structuredClone(first), id: `g${k + 1}`,
    deployment: { lon_deg: first.deployment.lon_deg + 0.03 * k, lat_deg: first.deployment.lat_deg },
  }));
  if (s.route.source === "plan" && s.route.plan.plans.length !== n) {
    s.route = { source: "planner", planner: "direct", seed: 1 };
  }
  return s;
}

/** The dive select's value for a glider: its preset's name, or "custom" when it differs from it. */
export function diveChoice(/** @type {import("./types.js").GliderSpec} */ g, /** @type {Record<string, DivePolicy>} */ divePresets) {
  return divePresets[g.dive.name]?.target_depth_m === g.dive.target_depth_m ? g.dive.name : "custom";
}

// ---- Runs ----

/**
 * The spec of "change one thing": the last run's spec with exactly one factor changed.
 * Throws, naming what is allowed, for a value the factor cannot take.
 * @param {Spec} spec
 * @param {string} factor  planner, seed, dive, currents or speed
 * @param {string} value
 * @param {Record<string, DivePolicy>} divePresets
 */
export function variant(spec, factor, value, divePresets) {
  const s = structuredClone(spec);
  const v = String(value).trim();
  if (factor === "planner") s.route = { source: "planner", planner: v, seed: s.route.source === "planner" ? s.route.seed : 1 };
  else if (factor === "seed") {
    if (s.route.source !== "planner") throw new Error("the seed only changes a built-in planner's route");
    s.route.seed = Number(v);
  } else if (factor === "dive") {
    const preset = divePresets[v];
    if (!preset) throw new Error("the dive policy is fixed, shallow or deep");
    for (const g of s.mission.fleet) g.dive = { ...preset };
  } else if (factor === "currents") s.currents = s.currents.source === "off" ? { source: "frozen" } : { source: "off" };
  else if (factor === "speed") {
    const x = Number(v);
    if (!(x > 0)) throw new Error("the speed must be a positive number of m/s");
    for (const g of s.mission.fleet) g.vehicle.speed_mps = x;
  }
  return s;
}

/** A run's label in the session table: planner, dive and speed of the first glider, and a horizon other than 60 h. */
export function runLabel(/** @type {Spec} */ spec) {
  const g = spec.mission.fleet[0], h = spec.mission.clock.horizon_s / 3600;
  // The horizon only where it is not the reference 60 h, so most labels stay short.
  return `${plannerOf(spec)}, ${g.dive.name} dive, ${g.vehicle.speed_mps} m/s${h === 60 ? "" : `, ${+h.toFixed(2)} h horizon`}`;
}

/**
 * The session's record of a run of `spec`.
 * @param {{fingerprint: string, digest: string, metrics: import("./types.js").Metrics}} value  what the worker answered
 * @param {Spec} spec
 * @param {string} label
 * @returns {import("./types.js").RunRecord}
 */
export function runRecord(value, spec, label) {
  return { label, planner: plannerOf(spec), fingerprint: value.fingerprint, digest: value.digest, metrics: value.metrics, spec };
}
