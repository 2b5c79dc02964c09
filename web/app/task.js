// Tabs 4–6, the task and its rules: Segments (off, sectors, a corridor along the
// deployment–recovery line, a target region, the reachable region, a partition per glider),
// Routes (a built-in planner and seed, hand-drawn waypoints from the map or the table, an
// imported plan, and routes kept side by side and run together over a pool of workers) and
// Mission (clock, fleet, deployment and recovery, vehicle and flight model, dive policy,
// sensor; preflight). Handlers read their forms into values, turn them into spec edits with
// edits.js and commit them; the forms follow the spec through the store.
import { inFormWords, refusedKey, supportInWords } from "./fieldwords.js";
import { lonLatText } from "./readout.js";
import { archiveRun, bundleDigest } from "./gallery.js";
import { openSandbox } from "./outside.js";
import { $, commitIn, dataOf, dropped, esc, field, fillSelect, focusAfterDelete, focused, input, num, refuse, say, value } from "./dom.js";
import {
  keptRoute, missionEdit, missionForm, planWaypoints, routeMode, runRecord, segmentSpec, waypointAdded,
  waypointDeleted, waypointEdited, withManualRoute, withRoute,
} from "./edits.js";

/** @typedef {import("./store.js").Store} Store */
/** @typedef {import("./store.js").State} State */
/** @typedef {import("./map.js").MissionMap} MissionMap */
/** @typedef {import("./types.js").Waypoint} Waypoint */
/** @typedef {import("./types.js").RecordedAnswer} RecordedAnswer */
/**
 * Runs specs (JSON text) over a pool of workers, in order (protocol.js `runPool`, bound to
 * the science worker by main.js).
 * @typedef {(specs: string[], size: number, onProgress: (p: {stage: string}) => void) => Promise<import("./types.js").BatchValue[]>} Pool
 */

const message = (/** @type {unknown} */ e) => (e instanceof Error ? e.message : String(e));

/**
 * Edits of the hand-drawn route, from the map or the table: a waypoint on land is refused
 * and the previous route kept (and redrawn, since a drag has already moved it on the map).
 * @param {Store} store
 * @param {MissionMap} map
 * @param {(Partial<Waypoint> & {lon_deg: number, lat_deg: number})[]} wps
 * @param {string} how  "added", "moved", "deleted", …
 */
export async function setWaypoints(store, map, wps, how) {
  const ok = await commitIn(store, (s) => withManualRoute(s, wps), "routes-error", "route");
  say("routes-info", ok ? `Waypoint ${how}.` : "");
  if (!ok) map.set("plan", planWaypoints(store.state.plan));
  return ok;
}

/** The Mission form's values (edits.js `missionEdit` turns them into the mission). */
function missionValues() {
  return {
    start_utc: value("m-start"), horizon_h: num("m-horizon"), output_dt_s: num("m-output"), integration_dt_s: num("m-dt"),
    fleet: num("m-fleet"),
    deployment: { lon_deg: num("m-dep-lon"), lat_deg: num("m-dep-lat") },
    recovery: { lon_deg: num("m-rec-lon"), lat_deg: num("m-rec-lat") },
    recovery_radius_m: num("m-rec-r"),
    speed_mps: num("m-speed"), max_turn_rate_deg_s: num("m-turn"), max_vertical_speed_mps: num("m-vert"),
    flight: value("m-flight"), pitch_deg: num("m-pitch"), pump_cc: num("m-pump"),
    dive: value("m-dive"), target_depth_m: num("m-target"), min_altitude_m: num("m-clear"), surface_interval_h: num("m-surf"),
    acceptance_radius_m: num("m-accept"), dwell_s: num("m-dwell"),
    interval_s: num("m-obs"), min_depth_m: num("m-obs-min"), noise_std: num("m-noise"),
  };
}

/** Puts the mission into its form, leaving alone the control being typed in. */
function fillMission(/** @type {State} */ st) {
  if (!st.session || !st.hello) return;
  const f = missionForm(st.session.spec, st.hello);
  const set = (/** @type {string} */ id, /** @type {string | number} */ v) => { if (document.activeElement !== $(id)) field(id).value = String(v); };
  set("m-start", f.start_utc); set("m-horizon", f.horizon_h);
  set("m-output", f.output_dt_s); set("m-dt", f.integration_dt_s);
  set("m-fleet", f.fleet);
  set("m-dep-lon", f.deployment.lon_deg); set("m-dep-lat", f.deployment.lat_deg);
  set("m-rec-lon", f.recovery.lon_deg); set("m-rec-lat", f.recovery.lat_deg); set("m-rec-r", f.recovery_radius_m);
  set("m-speed", f.speed_mps); set("m-turn", f.max_turn_rate_deg_s); set("m-vert", f.max_vertical_speed_mps);
  set("m-flight", f.flight); set("m-pitch", f.pitch_deg); set("m-pump", f.pump_cc);
  for (const id of ["m-pitch", "m-pump"]) input(id).disabled = f.flight === "kinematic";
  set("m-dive", f.dive);
  set("m-target", f.target_depth_m); set("m-clear", f.min_altitude_m); set("m-surf", f.surface_interval_h);
  set("m-accept", f.acceptance_radius_m); set("m-dwell", f.dwell_s);
  set("m-obs", f.interval_s); set("m-obs-min", f.min_depth_m); set("m-noise", f.noise_std);
}

function fillWaypoints(/** @type {State} */ st) {
  const wps = planWaypoints(st.plan);
  const body = $("waypoints").querySelector("tbody");
  if (!body) return;
  body.innerHTML = wps.map((w, k) => `<tr>
    <td>${k + 1}</td>
    <td><input aria-label="waypoint ${k + 1} longitude" data-wp="${k}" data-f="lon_deg" type="number" step="0.001" value="${w.lon_deg.toFixed(4)}"></td>
    <td><input aria-label="waypoint ${k + 1} latitude" data-wp="${k}" data-f="lat_deg" type="number" step="0.001" value="${w.lat_deg.toFixed(4)}"></td>
    <td><input aria-label="waypoint ${k + 1} acceptance radius" data-wp="${k}" data-f="acceptance_radius_m" type="number" step="50" value="${w.acceptance_radius_m}"></td>
    <td><input aria-label="waypoint ${k + 1} dwell" data-wp="${k}" data-f="dwell_s" type="number" step="60" value="${w.dwell_s}"></td>
    <td><button type="button" class="small" data-wp-del="${k}" aria-label="Delete waypoint ${k + 1}">delete</button></td></tr>`).join("");
}

/**
 * The route's budget, in the Routes tab while it is drawn and in the Mission tab's
 * preflight: length, still-water time at the set speed, slack in the horizon; red when
 * the route cannot be flown in time without help from the currents.
 */
function showBudget(/** @type {State} */ st) {
  const b = st.plan?.budget ?? [], s = st.session?.spec, crossing = st.plan?.crossing;
  if (!s) return;
  const horizon = s.mission.clock.horizon_s / 3600;
  say("route-budget", b.map((r, k) => {
    const speed = s.mission.fleet[k]?.vehicle.speed_mps ?? 0;
    const verdict = r.slack_h < 0 ? `${(-r.slack_h).toFixed(1)} h more than the ${horizon.toFixed(0)} h horizon: shorten it, or count on the currents` : `${r.slack_h.toFixed(1)} h to spare in the ${horizon.toFixed(0)} h horizon`;
    return `Route${b.length > 1 ? ` of ${r.glider_id}` : ""}: ${r.route_km.toFixed(1)} km, ${r.still_water_h.toFixed(1)} h through still water at ${speed} m/s; ${verdict}.`;
  }).join(" ") + (crossing ? ` Warning: ${crossing}. The plan check is off (Simulate), so this plan is not refused: it will be flown as it is.` : ""));
  $("route-budget").className = crossing || b.some((r) => r.slack_h < 0) ? "error" : "";
}

/** Puts the spec's segmentation, route, mission and preflight into tabs 4–6. */
function fill(/** @type {State} */ st) {
  if (!st.session) return;
  const s = st.session.spec;
  field("segments-mode").value = s.segments.mode;
  const planners = st.hello?.planners || [];
  fillSelect("planner", planners.map((p) => p.id), (v) => `${v} — ${planners.find((p) => p.id === v)?.description ?? ""}`);
  field("route-mode").value = routeMode(s);
  if (s.route.source === "planner") { field("planner").value = s.route.planner; field("route-seed").value = String(s.route.seed); }
  fillWaypoints(st);
  fillMission(st);
  showBudget(st);
  const pf = st.built?.preflight;
  say("preflight", pf
    ? pf.map((p, k) => {
      const r = st.plan?.budget?.[k];
      const route = r ? ` The route as planned: ${r.route_km.toFixed(3)} km, ${r.still_water_h.toFixed(2)} h through still water, ${r.slack_h.toFixed(2)} h to spare.` : "";
      return `Preflight, glider ${k + 1} (${p.glider_id}): deployment to recovery is ${p.separation_km.toFixed(3)} km in a straight line, so with no current it needs at least ${p.lower_bound_h.toFixed(3)} h (the lower bound), leaving ${p.slack_h.toFixed(2)} h to spare in the ${(s.mission.clock.horizon_s / 3600).toFixed(0)} h horizon.${route}`;
    }).join(" ") + beyondTheData(st)
    : `Preflight refuses this mission: ${st.built?.preflightError ?? "not built"}`);
  $("preflight").className = !pf || (st.plan?.budget ?? []).some((r) => r.slack_h < 0) ? "error" : "";
  const seg = st.built?.segments;
  if (st.built) {
    const inside = seg ? seg.cell.filter((c) => c >= 0).length : 0;
    const cover = seg && inside < seg.cell.length ? ` They cover ${inside} of ${seg.cell.length} grid cells, shaded on the map; the rest is darkened.` : "";
    say("segments-info", seg ? `Segments: ${seg.names.join(", ")}${seg.targets.length ? `; targets ${seg.targets.map((t) => t.name).join(", ")}` : ""}.${cover}` : `Segments: ${st.built.segmentsError}`);
  }
}

/** A horizon longer than the gridded currents or the science fields reach, said in words. */
function beyondTheData(/** @type {State} */ st) {
  const b = st.built?.summary, horizon_h = (st.session?.spec.mission.clock.horizon_s ?? 0) / 3600;
  if (!b) return "";
  const last = (/** @type {number[]} */ t) => (t.length ? t[t.length - 1] / 3600 : Infinity);
  const over = [
    b.currents.mode === "gridded" && last(b.currents.times_s) < horizon_h ? `the currents end at ${last(b.currents.times_s).toFixed(1)} h (past it: ${supportInWords(b.currents.policy.time)})` : "",
    last(b.science.times_s) < horizon_h ? `the science fields end at ${last(b.science.times_s).toFixed(1)} h (past it, each field's out-of-support policy applies)` : "",
  ].filter(Boolean);
  return over.length ? ` Note: the ${horizon_h.toFixed(0)} h horizon runs past the episode's data: ${over.join("; ")}.` : "";
}

function bindSegments(/** @type {Store} */ store) {
  $("segments-apply").addEventListener("click", () => {
    const session = store.state.session;
    if (!session) return;
    let seg;
    try {
      seg = segmentSpec(session.spec, value("segments-mode"), {
        count: num("seg-count"), half_width_km: num("seg-width"),
        method: /** @type {"voronoi" | "strips"} */ (value("seg-method")), target: value("seg-target"),
      });
    } catch (e) { say("segments-error", `Not applied: ${message(e)}.`); return; }
    commitIn(store, (s) => { s.segments = seg; }, "segments-error", "segmentation");
  });
}

function showKept(/** @type {State} */ st) {
  const body = $("kept-routes").querySelector("tbody");
  if (!body || !st.session) return;
  const fmt = (/** @type {number | null} */ v, /** @type {number} */ d) => (v == null ? "—" : v.toFixed(d));
  body.innerHTML = st.session.kept.map((k, i) => `<tr><td>${esc(k.name)}</td><td>${esc(k.source)}</td><td>${k.waypoints}</td>
    <td><code>${esc(k.sha.slice(0, 19))}…</code></td><td>${fmt(k.skill, 4)}</td><td>${fmt(k.distance, 2)}</td>
    <td><button type="button" class="small" data-kept="${i}" aria-label="Delete kept route ${esc(k.name)}">delete</button></td></tr>`).join("");
}

/**
 * @param {Store} store
 * @param {MissionMap} map
 * @param {Pool} pool
 */
function bindRoutes(store, map, pool) {
  const st = store.state;
  $("view-download").addEventListener("click", async () => {
    try {
      const text = await store.client.request("sealedView", { spec: store.specText() });
      const a = document.createElement("a");
      a.href = URL.createObjectURL(new Blob([text], { type: "application/json" }));
      a.download = "planner-view.json";
      a.click();
      say("view-info", `planner-view.json: ${(text.length / 1e6).toFixed(1)} MB, digest ${JSON.parse(text).digest.slice(0, 19)}…`);
    } catch (e) { refuse("routes-error", $("view-download"), `No planner view: ${message(e)}`); }
  });
  $("route-apply").addEventListener("click", async () => {
    const seed = num("route-seed");
    if (!Number.isInteger(seed) || seed < 0 || seed > 4294967295) { refuse("routes-error", $("route-seed"), "Seed must be a whole number from 0 to 4294967295."); return; }
    const planner = value("planner");
    // A hand-drawn route is never lost to a planner: it is kept for comparison first.
    const session = st.session;
    let keptNote = "";
    if (session && st.plan && routeMode(session.spec) === "manual" && !session.kept.some((k) => k.sha === st.plan?.sha256)) {
      session.kept.push(keptRoute(session.spec, st.plan, "hand-drawn (kept when the planner replaced it)", session.kept.length));
      store.changed("session");
      store.save().catch(() => {});
      keptNote = " Your hand-drawn route is kept below, under Routes kept for comparison.";
    }
    const ok = await commitIn(store, (s) => { s.route = { source: "planner", planner, seed }; }, "routes-error", "route");
    const wps = st.plan?.plan.plans[0]?.waypoints ?? [], n = wps.length, g = st.session?.spec.mission.fleet[0];
    const at = (/** @type {{lon_deg: number, lat_deg: number} | undefined} */ w, /** @type {{lon_deg: number, lat_deg: number}} */ p) =>
      !!w && Math.abs(w.lon_deg - p.lon_deg) < 1e-6 && Math.abs(w.lat_deg - p.lat_deg) < 1e-6;
    const straight = ok && planner !== "direct" && n === 2 && !!g && at(wps[0], g.deployment) && at(wps[1], g.recovery)
      ? ` \`${planner}\` returned the straight deployment–recovery line: under its cost no detour it can find is better here.` : "";
    if (ok) say("routes-info", `Planned with ${planner}, seed ${seed}: ${n} waypoints.${straight}${keptNote}`);
  });
  $("route-mode").addEventListener("change", () => {
    const mode = value("route-mode");
    if (mode === "imported") $("plan-file").click();
    if (mode === "manual") setWaypoints(store, map, planWaypoints(st.plan), "kept from the current plan, now editable");
    if (mode === "planner") $("route-apply").click();
  });
  $("waypoints").addEventListener("change", (e) => {
    const k = dataOf(e, "wp"), key = dataOf(e, "f");
    if (k == null || !(e.target instanceof HTMLInputElement)) return;
    setWaypoints(store, map, waypointEdited(planWaypoints(st.plan), Number(k), /** @type {keyof Waypoint} */ (key), Number(e.target.value)), "edited");
  });
  $("waypoints").addEventListener("click", async (e) => {
    const k = dataOf(e, "wpDel");
    if (k == null) return;
    if (await setWaypoints(store, map, waypointDeleted(planWaypoints(st.plan), Number(k)), "deleted")) {
      focusAfterDelete("waypoints", "wp-del", Number(k), "wp-add");
    }
  });
  $("wp-add").addEventListener("click", () => {
    if (!st.session) return;
    setWaypoints(store, map, waypointAdded(st.session.spec, planWaypoints(st.plan)), "added");
  });
  $("plan-file").addEventListener("change", async () => {
    const got = await dropped(store, "plan-file", "routes-error", "importPlan", { spec: store.specText() });
    if (!got) { fill(st); return; }
    const [file, plan] = got;
    const ok = await commitIn(store, (s) => { s.route = { source: "plan", plan }; }, "routes-error", "route");
    if (ok) say("routes-info", `Imported ${file.name}: ${plan.plans[0].waypoints.length} waypoints from \`${plan.plans[0].provenance.planner}\`.`);
  });
  $("planner-js").addEventListener("change", async () => {
    const input = /** @type {HTMLInputElement} */ ($("planner-js"));
    const file = input.files?.[0];
    if (!file || !st.session) return;
    const spec = store.specText();
    const entered = num("route-seed");
    const seed = Number.isInteger(entered) ? entered : 1;
    const sandbox = openSandbox();
    try {
      say("routes-error", "");
      say("routes-info", file.name.endsWith(".py") ? `Starting Python (Pyodide) in the sandbox for ${file.name}…` : `Running ${file.name} in the sandbox…`);
      const code = await file.text();
      const view = await store.client.request("sealedView", { spec });
      const gliders = st.session.spec.mission.fleet.map((g) => g.id);
      const answer = await sandbox.plan(file.name, code, view, gliders, seed);
      const plan = await store.client.request("outsidePlan", { ...answer, code, spec, seed });
      const answers = answer.closedLoop ? await closedLoop(store, sandbox, { ...st.session.spec, route: { source: "plan", plan } }) : [];
      const ok = await commitIn(store, (s) => { s.route = answers.length ? { source: "plan", plan, answers } : { source: "plan", plan }; }, "routes-error", "route");
      const loop = answer.closedLoop ? `, closed loop: ${answers.filter((a) => a.answer === "replace").length} re-plans at surfacings` : "";
      if (ok) say("routes-info", `Planned by ${answer.name} ${answer.version} (${file.name}, sandboxed): ${plan.plans[0].waypoints.length} waypoints${loop}.`);
      // A failure mid-mission is an outcome (the glider keeps its waypoints), but the user
      // must see it: it is otherwise only in the spec's recorded answers.
      const failed = answers.filter((a) => a.answer === "failed");
      if (ok && failed.length) {
        say("routes-error", `Your planner failed ${failed.length === 1 ? "once" : `${failed.length} times`} during the mission, and each time the glider kept its waypoints: ${failed.map((a) => a.reason).join("; ")}.`);
      }
    } catch (e) {
      say("routes-info", "");
      refuse("routes-error", input, `Your planner ${file.name} gave no route, so the previous route is kept: ${message(e)}`);
    } finally {
      sandbox.close();
      input.value = "";
    }
  });
  $("route-keep").addEventListener("click", async () => {
    if (!st.plan || !st.session) return;
    st.session.kept.push(keptRoute(st.session.spec, st.plan, value("route-name"), st.session.kept.length));
    field("route-name").value = `route ${String.fromCharCode(65 + st.session.kept.length)}`;
    store.changed("session");
    await store.save();
  });
  $("routes-run").addEventListener("click", () => runKept(store, pool));
  $("kept-routes").addEventListener("click", async (e) => {
    const k = dataOf(e, "kept");
    if (k == null || !st.session) return;
    st.session.kept.splice(Number(k), 1);
    store.changed("session");
    focusAfterDelete("kept-routes", "kept", Number(k), "route-keep");
    await store.save();
  });
}

/**
 * Flies `spec` (its route the planner's first plan) with the sandboxed planner answering at
 * every surfacing: the core asks, the planner answers, the core flies again with every
 * answer so far (glider-range-planner/1's closed loop, replayed); the recorded answers.
 * A planner that times out or fails is asked no more, and the failure is recorded.
 * @param {Store} store
 * @param {ReturnType<typeof openSandbox>} sandbox
 * @param {object} spec
 * @returns {Promise<RecordedAnswer[]>}
 */
async function closedLoop(store, sandbox, spec) {
  const text = JSON.stringify(spec);
  /** @type {({line: string} | {failed: string, timed_out: boolean})[]} */
  const given = [];
  for (;;) {
    const step = await store.client.request("closedLoop", { spec: text, answers: JSON.stringify(given) });
    if (!step.waiting) return step.answers ?? [];
    const s = step.waiting;
    say("routes-info", `Surfacing ${given.length + 1}: glider ${s.glider_id} at ${(s.t_s / 3600).toFixed(1)} h asks your planner…`);
    try {
      given.push({ line: await sandbox.surfacing(s) });
    } catch (e) {
      given.push({ failed: message(e), timed_out: message(e).includes("did not answer") });
    }
  }
}

/** Runs every kept route on the current experiment, over a pool of workers. */
async function runKept(/** @type {Store} */ store, /** @type {Pool} */ pool) {
  const session = store.state.session;
  if (!session) return;
  const kept = session.kept;
  if (!kept.length) { refuse("routes-error", $("routes-run"), "Keep a route first."); return; }
  const specs = kept.map((k) => withRoute(session.spec, k.route));
  const workers = Math.max(1, Math.min(navigator.hardwareConcurrency || 2, 4));
  say("routes-info", `Running ${specs.length} routes on ${workers} workers…`);
  try {
    const t0 = performance.now();
    const results = await pool(specs.map((s) => JSON.stringify(s)), workers, (p) => say("routes-info", `${p.stage} (${workers} workers)…`));
    for (const [i, v] of results.entries()) {
      kept[i].skill = v.metrics.skill; kept[i].distance = v.metrics.executed_distance_km;
      const r = runRecord(v, specs[i], `kept route: ${kept[i].name}`);
      session.runs.push(r);
      await archiveRun(v, r.label, await bundleDigest(v.bundle));
    }
    say("routes-info", `Ran ${specs.length} routes on ${workers} workers in ${(performance.now() - t0).toFixed(0)} ms. ` +
      "Validate's table of runs shows each one's track (Show) or two together (overlay).");
    store.changed("session");
    await store.save();
  } catch (e) { refuse("routes-error", $("routes-run"), `The kept routes did not run: ${message(e)}`); }
}

function bindMission(/** @type {Store} */ store) {
  $("m-dive").addEventListener("change", () => {
    const p = store.state.hello?.divePresets[value("m-dive")];
    if (p) { field("m-target").value = String(p.target_depth_m); field("m-clear").value = String(p.min_altitude_m); field("m-surf").value = String(p.surface_interval_s / 3600); }
  });
  $("m-flight").addEventListener("change", () => {
    for (const id of ["m-pitch", "m-pump"]) input(id).disabled = value("m-flight") === "kinematic";
  });
  $("mission-apply").addEventListener("click", () => { applyMission(store); });
}

/**
 * Applies the Mission form. A refusal that names one field the form holds puts back only
 * that field and applies the rest again, so one slip does not undo every other edit made
 * with it; the message names each field put back. A refusal of the whole (a horizon under
 * the lower bound, a plan on land) keeps the previous mission, as every other tab does.
 * @param {Store} store
 */
async function applyMission(store) {
  const hello = store.state.hello, session = store.state.session;
  if (!hello || !session) return;
  const origin = focused();
  const kept = /** @type {Record<string, unknown>} */ (missionForm(session.spec, hello));
  let values = /** @type {Record<string, unknown>} */ (missionValues());
  const same = (/** @type {unknown} */ a, /** @type {unknown} */ b) => JSON.stringify(a) === JSON.stringify(b);
  /** @type {{said: string, key: string}[]} */
  const putBack = [];
  for (;;) {
    const tried = /** @type {import("./edits.js").MissionValues} */ (values);
    const outcome = await store.commit((s) => missionEdit(s, tried, hello), "mission");
    if (outcome.ok) break;
    const key = refusedKey(outcome.reason);
    const rest = key && !same(values[key], kept[key]) ? { ...values, [key]: kept[key] } : null;
    if (!key || !rest || Object.keys(kept).every((k) => same(rest[k], kept[k]))) {
      const also = putBack.map((p) => p.said).join("; ");
      refuse("mission-error", origin, also ? `${outcome.message} Also refused: ${also}.` : outcome.message);
      return;
    }
    putBack.push({ said: inFormWords(outcome.reason.slice(outcome.reason.indexOf("mission field"))), key });
    values = rest;
  }
  const except = putBack.map((p) => `${p.said}; it is back at ${shown(kept[p.key])}`).join("; ");
  refuse("mission-error", origin, except ? `Applied, except: ${except}.` : "");
}

/** A kept form value as the form shows it: a point as latitude and longitude. */
function shown(/** @type {unknown} */ v) {
  if (v && typeof v === "object" && "lon_deg" in v && "lat_deg" in v) return lonLatText(Number(v.lon_deg), Number(v.lat_deg));
  return String(v);
}

/**
 * Wires tabs 4–6 and keeps their forms in step with the store.
 * @param {Store} store
 * @param {MissionMap} map
 * @param {Pool} pool  runs the kept routes
 */
export function bindTask(store, map, pool) {
  bindSegments(store);
  bindRoutes(store, map, pool);
  bindMission(store);
  store.subscribe((change, st) => {
    if (change === "spec") {
      // Any accepted edit clears the Routes tab's last refusal (the route it named is gone).
      say("routes-error", "");
      fill(st);
    }
    // A refused edit: the forms and the waypoint table show the kept spec again.
    if (change === "refused") fill(st);
    if (change === "session" || change === "restored") showKept(st);
  });
}
