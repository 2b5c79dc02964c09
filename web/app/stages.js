// Tabs 1–6: the forms that edit the experiment spec (Bathymetry, Currents, Science,
// Segments, Routes, Mission). Each handler edits a copy through `commit`, so a refused
// value leaves the previous valid spec, and says why in the tab.
import { $, commit, esc, map, setLayer, specText, state } from "./main.js";
import { sliceLayer } from "./map.js";
import { viewCurrents, viewField } from "./view.js";

const MAX_FILE_BYTES = 256 * 1024 * 1024;
const PRESETS = {
  currents: ["uniform", "linear-shear", "depth-shear", "eddy", "jet", "tidal"],
  science: ["front", "eddy", "plume", "multiscale", "bathymetry-linked"],
};
/** Turnaround depth of each dive preset, from the core (`hello`). */
const presetDepth = (name) => state.divePresets?.[name]?.target_depth_m;
const PLANNER_NOTES = {
  "direct": "deployment and recovery only",
  "transect": "three seeded cross-track waypoints",
  "bathy-astar": "A* avoiding shallow water",
  "current-astar": "A* avoiding adverse and cross currents",
  "science-astar": "A* toward sampling value",
  "fastest-astar": "A* on travel time over mean currents",
};

const num = (id) => Number($(id).value);

function parseVertices(text) {
  const pts = text.split(";").map((p) => p.trim()).filter(Boolean).map((p) => p.split(/[\s,]+/).map(Number));
  if (pts.length < 3 || pts.some((p) => p.length !== 2 || !p.every(Number.isFinite))) {
    throw new Error("give at least three vertices as `lon lat; lon lat; lon lat`, in degrees");
  }
  return pts.map(([lon, lat]) => ({ lon_deg: lon, lat_deg: lat }));
}

/** Reads a dropped file in the worker; refuses oversized files before reading them. */
async function dropped(input, errorId, op, extra = {}) {
  const file = input.files[0];
  input.value = "";
  if (!file) return null;
  if (file.size > MAX_FILE_BYTES) {
    $(errorId).textContent = `${file.name} is ${(file.size / 1048576).toFixed(0)} MiB; the page reads files up to ${MAX_FILE_BYTES / 1048576} MiB. Cut it with ncks or gdal_translate first. Nothing was changed.`;
    return null;
  }
  try {
    return [file, await state.client.request(op, { file, ...extra })];
  } catch (e) {
    $(errorId).textContent = `${file.name} was not read: ${e.message}. Nothing was changed.`;
    return null;
  }
}

export function setWindow(box) {
  const r = (x) => Math.round(x * 100) / 100;
  commit((s) => { s.region.domain = { west_deg: r(box.west_deg), south_deg: r(box.south_deg), east_deg: r(box.east_deg), north_deg: r(box.north_deg) }; }, "bathymetry-error", "window");
}

export function addPolygon(pts) {
  const name = $("nogo-name").value.trim() || `zone ${state.session.spec.region.no_go.length + 1}`;
  commit((s) => s.region.no_go.push({ name, polygon: pts.map(([lon, lat]) => ({ lon_deg: lon, lat_deg: lat })) }), "bathymetry-error", "set of no-go zones");
}

/** Map edits of the hand-drawn route: a waypoint on land is refused and the route kept. */
export async function setWaypoints(wps, how) {
  const d = state.session.spec.mission.waypoints;
  const ok = await commit((s) => {
    s.route = {
      source: "plan",
      plan: { plans: [{
        glider_id: s.mission.fleet[0].id,
        waypoints: wps.map((w) => ({ acceptance_radius_m: d.acceptance_radius_m, dwell_s: d.dwell_s, ...w })),
        provenance: { planner: "manual", version: "page", seed: 0, params: null },
      }] },
    };
  }, "routes-error", "route");
  $("routes-info").textContent = ok ? `Waypoint ${how}.` : "";
  if (!ok) map.set("plan", currentWaypoints());
}

function fillSelect(id, values, label = (v) => v) {
  const el = $(id);
  if (el.options.length === values.length) return;
  el.innerHTML = values.map((v) => `<option value="${esc(v)}">${esc(label(v))}</option>`).join("");
}

/** Puts the spec's values into the forms. */
export function fillStages() {
  const s = state.session.spec, r = s.region, g = s.mission.fleet[0];
  $("base").value = s.base;
  $("win-w").value = r.domain.west_deg; $("win-s").value = r.domain.south_deg;
  $("win-e").value = r.domain.east_deg; $("win-n").value = r.domain.north_deg;
  $("resolution").value = String(r.resolution_deg); $("reconstruction").value = r.reconstruction;
  $("shallow").value = r.shallow_threshold_m;
  $("nogo-list").innerHTML = r.no_go.map((z, k) => `<li>${esc(z.name)} (${z.polygon.length} vertices)
    <button type="button" class="small" data-nogo="${k}" aria-label="Delete no-go zone ${esc(z.name)}">delete</button></li>`).join("");
  $("currents-mode").value = s.currents.source;
  $("science-mode").value = s.science.source;
  $("segments-mode").value = s.segments.mode;
  fillSelect("planner", state.planners || [], (v) => `${v} — ${PLANNER_NOTES[v] || ""}`);
  $("route-mode").value = s.route.source === "planner" ? "planner" : (s.route.plan.plans[0].provenance.planner === "manual" ? "manual" : "imported");
  if (s.route.source === "planner") { $("planner").value = s.route.planner; $("route-seed").value = s.route.seed; }
  fillWaypoints();
  fillMission(s.mission, g);
  $("check-plan").checked = s.check_plan !== false;
  const pf = state.built?.preflight;
  $("preflight").textContent = pf
    ? pf.map((p) => `Preflight ${p.glider_id}: deployment–recovery ${p.separation_km.toFixed(3)} km; no-current lower bound ${p.lower_bound_h.toFixed(3)} h; slack ${p.slack_h.toFixed(2)} h in the ${(s.mission.clock.horizon_s / 3600).toFixed(0)} h horizon.`).join(" ")
    : `Preflight refuses this mission: ${state.built?.preflightError ?? "not built"}`;
  $("preflight").className = pf ? "" : "error";
  const b = state.built?.summary;
  if (b) {
    $("currents-info").textContent = `Current field: ${b.currents.mode}` + (b.currents.mode === "gridded"
      ? `, ${b.currents.times_s.length} times (${b.currents.times_s.map((t) => (t / 3600).toFixed(1)).join(", ")} h), depths ${b.currents.depths_m.join(", ")} m, outside support: ${JSON.stringify(b.currents.policy)}; linear in time, depth and space.`
      : b.currents.mode === "analytic" ? ", evaluated exactly wherever the glider is." : ".");
    $("science-info").textContent = `${b.science.variable} (${b.science.units}) on ${b.science.depths_m.length} depths × ${b.science.times_s.length} times; evaluated on ${b.science.lattice_points} lattice points.`;
    const seg = state.built.segments;
    $("segments-info").textContent = seg ? `Segments: ${seg.names.join(", ")}${seg.targets.length ? `; targets ${seg.targets.map((t) => t.name).join(", ")}` : ""}.` : `Segments: ${state.built.segmentsError}`;
  }
}

function fillMission(m, g) {
  const set = (id, v) => { if (document.activeElement !== $(id)) $(id).value = v; };
  set("m-start", m.clock.start_utc); set("m-horizon", m.clock.horizon_s / 3600);
  set("m-output", m.clock.output_dt_s); set("m-dt", m.clock.integration_dt_s);
  set("m-fleet", m.fleet.length);
  set("m-dep-lon", g.deployment.lon_deg); set("m-dep-lat", g.deployment.lat_deg);
  set("m-rec-lon", g.recovery.lon_deg); set("m-rec-lat", g.recovery.lat_deg); set("m-rec-r", g.recovery_radius_m);
  set("m-speed", g.vehicle.speed_mps); set("m-turn", g.vehicle.max_turn_rate_deg_s); set("m-vert", g.vehicle.max_vertical_speed_mps);
  const flight = g.vehicle.flight;
  set("m-flight", flight ? flight.tier : "kinematic");
  set("m-pitch", (flight || state.slocumVehicle)?.pitch_deg ?? 26); set("m-pump", (flight || state.slocumVehicle)?.pump_cc ?? 200);
  for (const id of ["m-pitch", "m-pump"]) $(id).disabled = !flight;
  set("m-dive", presetDepth(g.dive.name) === g.dive.target_depth_m ? g.dive.name : "custom");
  set("m-target", g.dive.target_depth_m); set("m-clear", g.dive.min_altitude_m); set("m-surf", g.dive.surface_interval_s / 3600);
  set("m-accept", m.waypoints.acceptance_radius_m); set("m-dwell", m.waypoints.dwell_s);
  set("m-obs", m.observation.interval_s); set("m-obs-min", m.observation.min_depth_m); set("m-noise", m.observation.noise_std);
}

function fillWaypoints() {
  const wps = state.plan?.plan.plans[0].waypoints || [];
  $("waypoints").querySelector("tbody").innerHTML = wps.map((w, k) => `<tr>
    <td>${k + 1}</td>
    <td><input aria-label="waypoint ${k + 1} longitude" data-wp="${k}" data-f="lon_deg" type="number" step="0.001" value="${w.lon_deg.toFixed(4)}"></td>
    <td><input aria-label="waypoint ${k + 1} latitude" data-wp="${k}" data-f="lat_deg" type="number" step="0.001" value="${w.lat_deg.toFixed(4)}"></td>
    <td><input aria-label="waypoint ${k + 1} acceptance radius" data-wp="${k}" data-f="acceptance_radius_m" type="number" step="50" value="${w.acceptance_radius_m}"></td>
    <td><input aria-label="waypoint ${k + 1} dwell" data-wp="${k}" data-f="dwell_s" type="number" step="60" value="${w.dwell_s}"></td>
    <td><button type="button" class="small" data-wp-del="${k}" aria-label="Delete waypoint ${k + 1}">delete</button></td></tr>`).join("");
}

function currentWaypoints() {
  return (state.plan?.plan.plans[0].waypoints || []).map((w) => ({ ...w }));
}

function missionEdit(s) {
  const m = s.mission;
  m.clock.start_utc = $("m-start").value.trim();
  m.clock.horizon_s = num("m-horizon") * 3600;
  m.clock.output_dt_s = num("m-output"); m.clock.integration_dt_s = num("m-dt");
  m.waypoints.acceptance_radius_m = num("m-accept"); m.waypoints.dwell_s = num("m-dwell");
  m.observation.interval_s = num("m-obs"); m.observation.min_depth_m = num("m-obs-min"); m.observation.noise_std = num("m-noise");
  const first = m.fleet[0];
  first.deployment = { lon_deg: num("m-dep-lon"), lat_deg: num("m-dep-lat") };
  first.recovery = { lon_deg: num("m-rec-lon"), lat_deg: num("m-rec-lat") };
  first.recovery_radius_m = num("m-rec-r");
  const tier = $("m-flight").value;
  const flight = tier === "kinematic" ? undefined
    : { ...(first.vehicle.flight || state.slocumVehicle), tier, pitch_deg: num("m-pitch"), pump_cc: num("m-pump") };
  first.vehicle = { speed_mps: num("m-speed"), max_turn_rate_deg_s: num("m-turn"), max_vertical_speed_mps: num("m-vert"), ...(flight ? { flight } : {}) };
  const preset = $("m-dive").value;
  const p = state.divePresets[preset];
  const asPreset = p && num("m-target") === p.target_depth_m && num("m-clear") === p.min_altitude_m && num("m-surf") * 3600 === p.surface_interval_s;
  first.dive = asPreset
    ? { ...p }
    : { ...first.dive, name: "custom", target_depth_m: num("m-target"), min_altitude_m: num("m-clear"), surface_interval_s: num("m-surf") * 3600 };
  const n = Math.max(1, Math.min(6, Math.round(num("m-fleet")) || 1));
  // Extra gliders start 0.03° east of each other and share the recovery point.
  m.fleet = Array.from({ length: n }, (_, k) => (k === 0 ? first : {
    ...structuredClone(first), id: `g${k + 1}`,
    deployment: { lon_deg: first.deployment.lon_deg + 0.03 * k, lat_deg: first.deployment.lat_deg },
  }));
  if (s.route.source === "plan" && s.route.plan.plans.length !== n) {
    s.route = { source: "planner", planner: "direct", seed: 1 };
  }
}

export function bindStages() {
  $("base").addEventListener("change", async () => {
    const next = JSON.parse(await state.client.request("defaultSpec", { base: $("base").value, dive: "fixed" }));
    commit((s) => Object.assign(s, next), "bathymetry-error", "base episode");
  });
  $("apply-window").addEventListener("click", () => commit((s) => {
    s.region.domain = { west_deg: num("win-w"), south_deg: num("win-s"), east_deg: num("win-e"), north_deg: num("win-n") };
    s.region.resolution_deg = Number($("resolution").value);
    s.region.reconstruction = $("reconstruction").value;
    s.region.shallow_threshold_m = num("shallow");
  }, "bathymetry-error", "window and grid"));
  for (const [button, mode] of [["draw-window", "window"], ["nogo-draw", "nogo"], ["route-draw", "waypoints"]]) {
    $(button).addEventListener("click", () => {
      const on = $(button).getAttribute("aria-pressed") !== "true";
      for (const id of ["draw-window", "nogo-draw", "route-draw"]) $(id).setAttribute("aria-pressed", "false");
      $(button).setAttribute("aria-pressed", String(on));
      map.setMode(on ? mode : "none");
      if (on && mode === "waypoints") map.set("plan", currentWaypoints());
      $("map").focus();
    });
  }
  $("nogo-add").addEventListener("click", () => {
    try {
      const pts = parseVertices($("nogo-vertices").value);
      addPolygon(pts.map((p) => [p.lon_deg, p.lat_deg]));
    } catch (e) { $("bathymetry-error").textContent = `Not applied: ${e.message}.`; }
  });
  $("nogo-list").addEventListener("click", (e) => {
    const k = e.target.dataset.nogo;
    if (k != null) commit((s) => s.region.no_go.splice(Number(k), 1), "bathymetry-error", "set of no-go zones");
  });
  $("relief-file").addEventListener("change", async (e) => {
    const got = await dropped(e.target, "bathymetry-error", "importRelief");
    if (got) commit((s) => { s.region.relief = got[1].relief; }, "bathymetry-error", "relief");
  });
  $("relief-reset").addEventListener("click", () => commit((s) => { delete s.region.relief; }, "bathymetry-error", "relief"));

  fillSelect("current-generator", PRESETS.currents);
  fillSelect("science-generator", PRESETS.science);
  $("currents-mode").addEventListener("change", async () => {
    const mode = $("currents-mode").value;
    if (mode === "imported") { $("current-file").click(); return; }
    if (mode === "analytic") return presetCurrent();
    commit((s) => { s.currents = { source: mode }; }, "currents-error", "current");
  });
  $("current-generator").addEventListener("change", presetCurrent);
  $("current-apply").addEventListener("click", () => {
    let field;
    try { field = JSON.parse($("current-params").value); } catch (e) { $("currents-error").textContent = `Not applied: the parameters are not JSON (${e.message}).`; return; }
    commit((s) => { s.currents = { source: "analytic", field }; }, "currents-error", "current");
  });
  $("current-file").addEventListener("change", async (e) => {
    const got = await dropped(e.target, "currents-error", "importCurrents", { spec: specText() });
    if (!got) return fillStages();
    const ok = await commit((s) => { s.currents = { source: "imported", field: got[1].field }; }, "currents-error", "current");
    if (ok) $("currents-info").textContent = got[1].lines.join(" · ");
  });
  $("slice-show").addEventListener("click", async () => {
    try {
      const v = await state.client.request("currentSlice", { spec: specText(), t_s: num("slice-t") * 3600, depth_m: num("slice-z"), n: 18 });
      setLayer("currents", v);
      viewCurrents(v, num("slice-t") * 3600, num("slice-z"));
      $("currents-error").textContent = "";
    } catch (e) { $("currents-error").textContent = e.message; }
  });

  $("science-mode").addEventListener("change", () => {
    const mode = $("science-mode").value;
    if (mode === "osse") return presetScience();
    if (mode === "imported") { $("science-file").click(); return; }
    commit((s) => { s.science = { source: mode }; }, "science-error", "science field");
  });
  $("science-file").addEventListener("change", async (e) => {
    const got = await dropped(e.target, "science-error", "importScience", { spec: specText() });
    if (!got) return fillStages();
    const ok = await commit((s) => { s.science = { source: "imported", reference: got[1].reference, prior: null }; }, "science-error", "science field");
    if (ok) $("science-info").textContent = got[1].lines.join(" · ");
  });
  $("science-generator").addEventListener("change", presetScience);
  $("science-seed").addEventListener("change", presetScience);
  $("science-rough").addEventListener("change", () => $("science-apply").click());
  $("science-apply").addEventListener("click", () => {
    let spec;
    try { spec = JSON.parse($("science-params").value); } catch (e) { $("science-error").textContent = `Not applied: the parameters are not JSON (${e.message}).`; return; }
    const roughness = $("science-rough").checked ? { std: 0.3, min_wavelength_m: 2000, max_wavelength_m: 12000, modes: 16, seed: num("science-seed") } : null;
    commit((s) => { s.science = { source: "osse", spec, roughness }; }, "science-error", "science field");
  });
  $("science-show").addEventListener("click", async () => {
    try {
      const role = $("science-role").value;
      const f = await state.client.request("scienceSlice", { spec: specText(), role, t_s: num("science-t") * 3600, depth_m: num("science-z"), n: 64 });
      const { layer, lo, hi } = sliceLayer(f, `${role}${Math.random()}`);
      setLayer("science", layer);
      viewField(f, role, role.replace("_", " "), num("science-t") * 3600, num("science-z"));
      $("science-info").textContent = `${role.replace("_", " ")} at ${num("science-t")} h, ${num("science-z")} m: ${lo.toFixed(3)} (dark) to ${hi.toFixed(3)} (yellow).`;
      $("science-error").textContent = "";
    } catch (e) { $("science-error").textContent = e.message; }
  });

  $("segments-apply").addEventListener("click", () => {
    const mode = $("segments-mode").value;
    let seg;
    try {
      const g = state.session.spec.mission.fleet[0];
      seg = {
        off: () => ({ mode: "off" }),
        sectors: () => ({ mode: "sectors", center: { lon_deg: (g.deployment.lon_deg + g.recovery.lon_deg) / 2, lat_deg: (g.deployment.lat_deg + g.recovery.lat_deg) / 2 }, count: num("seg-count"), assign: [] }),
        corridor: () => ({ mode: "corridor", line: [g.deployment, g.recovery], half_width_m: num("seg-width") * 1000 }),
        targets: () => ({ mode: "targets", regions: [{ name: "target 1", polygon: parseVertices($("seg-target").value) }] }),
        reachable: () => ({ mode: "reachable" }),
        partition: () => ({ mode: "partition", method: $("seg-method").value }),
      }[mode]();
    } catch (e) { $("segments-error").textContent = `Not applied: ${e.message}.`; return; }
    commit((s) => { s.segments = seg; }, "segments-error", "segmentation");
  });

  $("route-apply").addEventListener("click", () => {
    const seed = num("route-seed");
    if (!Number.isInteger(seed) || seed < 0 || seed > 4294967295) { $("routes-error").textContent = "Seed must be a whole number from 0 to 4294967295."; return; }
    commit((s) => { s.route = { source: "planner", planner: $("planner").value, seed }; }, "routes-error", "route");
  });
  $("route-mode").addEventListener("change", () => {
    const mode = $("route-mode").value;
    if (mode === "imported") $("plan-file").click();
    if (mode === "manual") setWaypoints(currentWaypoints(), "kept from the current plan, now editable");
    if (mode === "planner") $("route-apply").click();
  });
  $("waypoints").addEventListener("change", (e) => {
    const k = e.target.dataset.wp;
    if (k == null) return;
    const wps = currentWaypoints();
    wps[Number(k)][e.target.dataset.f] = Number(e.target.value);
    setWaypoints(wps, "edited");
  });
  $("waypoints").addEventListener("click", (e) => {
    const k = e.target.dataset.wpDel;
    if (k == null) return;
    const wps = currentWaypoints();
    wps.splice(Number(k), 1);
    setWaypoints(wps, "deleted");
  });
  $("wp-add").addEventListener("click", () => {
    const wps = currentWaypoints(), g = state.session.spec.mission.fleet[0];
    const last = wps[wps.length - 1] || g.recovery;
    wps.splice(Math.max(0, wps.length - 1), 0, { lon_deg: (g.deployment.lon_deg + last.lon_deg) / 2, lat_deg: (g.deployment.lat_deg + last.lat_deg) / 2 });
    setWaypoints(wps, "added");
  });
  $("plan-file").addEventListener("change", async (e) => {
    const got = await dropped(e.target, "routes-error", "importPlan", { spec: specText() });
    if (!got) return fillStages();
    const ok = await commit((s) => { s.route = { source: "plan", plan: got[1] }; }, "routes-error", "route");
    if (ok) $("routes-info").textContent = `Imported ${got[0].name}: ${got[1].plans[0].waypoints.length} waypoints from \`${got[1].plans[0].provenance.planner}\`.`;
  });
  $("m-dive").addEventListener("change", () => {
    const p = state.divePresets[$("m-dive").value];
    if (p) { $("m-target").value = p.target_depth_m; $("m-clear").value = p.min_altitude_m; $("m-surf").value = p.surface_interval_s / 3600; }
  });
  $("m-flight").addEventListener("change", () => {
    for (const id of ["m-pitch", "m-pump"]) $(id).disabled = $("m-flight").value === "kinematic";
  });
  $("mission-apply").addEventListener("click", () => commit(missionEdit, "mission-error", "mission"));
}

async function presetCurrent() {
  try {
    const text = await state.client.request("currentPreset", { kind: $("current-generator").value, spec: specText() });
    $("current-params").value = JSON.stringify(JSON.parse(text), null, 1);
    $("current-apply").click();
  } catch (e) { $("currents-error").textContent = e.message; }
}

async function presetScience() {
  try {
    const seed = num("science-seed");
    const text = await state.client.request("sciencePreset", { kind: $("science-generator").value, spec: specText(), seed });
    $("science-params").value = JSON.stringify(JSON.parse(text), null, 1);
    $("science-apply").click();
  } catch (e) { $("science-error").textContent = e.message; }
}
