// The guided page: session state, the tab strip, the map layers and the "persisted
// object" card. Every edit goes through `commit`, which asks the science worker to build
// the edited spec and keeps the previous valid one when the core refuses it. Forms and
// their handlers live in stages.js (tabs 1–6) and results.js (tabs 7–8).
import { ScienceClient } from "./protocol.js";
import { MissionMap } from "./map.js";
import { loadSession, saveSession, specFromHash } from "./store.js";
import { addPolygon, bindStages, fillStages, setWaypoints, setWindow } from "./stages.js";
import { bindResults, showRun, showSession } from "./results.js";
import { bindView, updateView } from "./view.js";

export const $ = (id) => document.getElementById(id);
export const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]);
export const workerUrl = new URL("../science-worker.js", import.meta.url);

export const state = {
  client: new ScienceClient(workerUrl),
  session: null, // {version, spec, kept, runs, compare}: what is autosaved
  built: null, // the worker's description of the current spec's episode
  plan: null, // the current route's plan preview
  result: null, // the last run's artifacts (not saved: rerun to get them back)
  tab: "bathymetry",
};

export function status(text, isError = false) {
  $("session-status").textContent = text;
  $("session-status").className = isError ? "error" : "muted";
}

export const map = new MissionMap($("map"), {
  onStatus: (t) => { $("map-status").textContent = t; },
  onWindow: (box) => setWindow(box),
  onPolygon: (pts) => addPolygon(pts),
  onWaypoints: (wps, how) => setWaypoints(wps, how),
});

export function specText() {
  return JSON.stringify(state.session.spec);
}

export function save() {
  return saveSession(state.session);
}

/**
 * Applies `mutate` to a copy of the spec and builds it. On success the copy becomes the
 * spec and the page refreshes; on failure `errorId` says why and nothing changes.
 */
export async function commit(mutate, errorId, what = "setting") {
  const next = structuredClone(state.session.spec);
  mutate(next);
  const el = errorId ? $(errorId) : null;
  try {
    const text = JSON.stringify(next);
    const built = await state.client.request("build", { spec: text }, progress);
    // A spec whose route cannot be planned or flown (waypoint on land, infeasible
    // horizon) is refused as a whole, so the page always holds a runnable experiment.
    const plan = await state.client.request("plan", { spec: text }, progress);
    state.session.spec = next;
    state.built = built;
    state.plan = plan;
    if (el) el.textContent = "";
    $("routes-error").textContent = "";
    refresh();
    save();
    return true;
  } catch (e) {
    if (el) el.textContent = `Not applied: ${e.message}. The previous ${what} is kept.`;
    return false;
  } finally {
    progress(null);
  }
}

/** Shows a request's progress in the header; `null` when it is over. */
export function progress(p) {
  $("progress").value = p ? (p.total ? (p.done + 0.5) / p.total : 0.5) : 0;
  $("progress-text").textContent = p ? p.stage : "";
  $("cancel").disabled = !p;
}

function grid(geometry, values, stamp) {
  return { geometry, values, stamp };
}

/** Redraws the map layers, the forms and the card from the state. */
export function refresh() {
  const s = state.session.spec, b = state.built;
  const g1 = s.mission.fleet[0];
  map.layers.window = s.region.domain;
  map.layers.noGo = s.region.no_go;
  map.layers.deployment = [g1.deployment.lon_deg, g1.deployment.lat_deg];
  map.layers.recovery = [g1.recovery.lon_deg, g1.recovery.lat_deg];
  if (b) {
    const stamp = b.summary.digest;
    map.layers.mission = grid(b.grid, b.depths, stamp);
    map.layers.classes = grid(b.grid, b.classes, stamp);
    map.layers.segments = b.segments && b.segments.names.length > 1 || (b.segments?.targets || []).length
      ? grid(b.segments.geometry, b.segments.cell, stamp) : null;
  }
  map.layers.plan = state.plan ? state.plan.plan.plans[0].waypoints.map((w) => ({ ...w })) : null;
  // Gliders after the first: their points and plans, drawn but edited only through the forms.
  map.layers.otherGliders = s.mission.fleet.slice(1).map((g) => [[g.deployment.lon_deg, g.deployment.lat_deg], [g.recovery.lon_deg, g.recovery.lat_deg]]);
  map.layers.otherPlans = state.plan ? state.plan.plan.plans.slice(1).map((p, k) => {
    const d = s.mission.fleet[k + 1]?.deployment;
    return [...(d ? [[d.lon_deg, d.lat_deg]] : []), ...p.waypoints.map((w) => [w.lon_deg, w.lat_deg])];
  }) : [];
  showLayers();
  fillStages();
  showCard();
  updateView();
}

/** Which of the tab-scoped layers each tab shows. */
function showLayers() {
  map.shown = new Set({
    currents: ["currents"], science: ["science"], segments: ["segments"],
    simulate: ["tracks", "observations"], validate: ["reference", "tracks", "observations"],
  }[state.tab] || []);
  map.draw();
}

export function setLayer(name, value) {
  map.set(name, value);
}

function short(v) {
  const t = typeof v === "string" ? v : JSON.stringify(v);
  return t.length > 420 ? `${t.slice(0, 420)}…` : t;
}

/** A provenance record in words: files with their checksum and window, operations, generators. */
function provenance(p) {
  if (!p || typeof p !== "object") return esc(String(p));
  if (p.kind === "source") {
    const w = p.window ? `, window ${p.window.west_deg}..${p.window.east_deg}°E ${p.window.south_deg}..${p.window.north_deg}°N` : "";
    const conv = (p.conversions || []).length ? `; ${p.conversions.map(esc).join("; ")}` : "";
    return `file <strong>${esc(p.source)}</strong> (${esc(p.variable)}, <code>${esc(p.sha256)}</code>${w})${conv}`;
  }
  if (p.kind === "derived") return `${esc(p.operation)} ← ${p.from.map(provenance).join(" + ")}`;
  if (p.kind === "generator") return `generator <code>${esc(p.name)}</code> <code>${esc(short(p.params))}</code>`;
  return `<code>${esc(short(p))}</code>`;
}

export function showCard() {
  const b = state.built;
  if (!b) return;
  const stage = { bathymetry: "Bathymetry", currents: "Currents", science: "Science", segments: "Segments", mission: "Mission" }[state.tab];
  const rows = [];
  if (stage) {
    for (const p of b.summary.parts.filter((p) => p.stage === stage)) {
      rows.push(["object", p.object], ["sha256", `<code>${esc(p.sha256)}</code>`], ["provenance", provenance(p.provenance)]);
    }
    if (stage === "Bathymetry") {
      const g = b.summary.grid, c = b.summary.cells;
      rows.push(["grid", `${g.lon.len} × ${g.lat.len} nodes at ${g.lon.step}°`],
        ["cells", `ocean ${c.ocean}, shallow ${c.shallow}, land ${c.land}, no-go ${c.no_go}, no data ${c.no_data}`]);
    }
    if (stage === "Currents") {
      const c = b.summary.currents;
      rows.push(["support", c.mode !== "gridded" ? esc(c.mode === "off" ? "still water" : "analytic: exact everywhere")
        : `${c.times_s.length} times (${c.times_s.map((t) => (t / 3600).toFixed(1)).join(", ")} h), depths ${c.depths_m.join(", ")} m, `
          + `${c.geometry.lon.len} × ${c.geometry.lat.len} nodes at ${Number(c.geometry.lon.step.toPrecision(6))}°; outside: time ${c.policy.time}, depth ${c.policy.depth}, horizontal ${c.policy.horizontal}; multilinear inside`]);
    }
    if (stage === "Science") {
      const sc = b.summary.science;
      rows.push(["variable", `${esc(sc.variable)} (${esc(sc.units)})`], ["depths", sc.depths_m.join(", ") + " m"],
        ["times", sc.times_s.map((t) => (t / 3600).toFixed(0)).join(", ") + " h"], ["evaluation lattice", `${sc.lattice_points} points`],
        ["QC", `values outside ${sc.qc.valid_min}..${sc.qc.valid_max} ${esc(sc.units)} fail`],
        ["kernel", `Lh ${sc.kernel.horizontal_scale_m / 1000} km, Lz ${sc.kernel.vertical_scale_m} m, prior weight ${sc.kernel.prior_weight}`],
        ["reference", "sealed: evaluator-only, never shown before scoring"]);
    }
  } else if (state.tab === "routes" && state.plan) {
    rows.push(["object", "ordered waypoint plan"], ["sha256", `<code>${esc(state.plan.sha256)}</code>`],
      ["planner", `${esc(state.plan.planner.id)} ${esc(state.plan.planner.version)}, seed ${state.plan.planner.seed}`],
      ["provenance", `<code>${esc(short(state.plan.plan.plans[0].provenance))}</code>`]);
  } else if ((state.tab === "simulate" || state.tab === "validate") && state.result) {
    rows.push(["object", state.tab === "simulate" ? "executed 4D trajectory (lon, lat, depth, time)" : "MissionResult, plan, trajectory, observations, report, manifest"],
      ["fingerprint", `<code>${esc(state.result.fingerprint)}</code>`], ["episode", `<code>${esc(state.result.digest)}</code>`]);
  }
  rows.push(["episode digest", `<code>${esc(b.summary.digest)}</code>`]);
  $("card-title").textContent = `Persisted object — ${$(`tab-${state.tab}`).textContent.replace(/^\d /, "")}`;
  $("card-body").innerHTML = rows.map(([k, v]) => `<dt>${esc(k)}</dt><dd>${v}</dd>`).join("");
}

export function selectTab(name, focus = false) {
  state.tab = name;
  for (const t of document.querySelectorAll('[role="tab"]')) {
    const on = t.id === `tab-${name}`;
    t.setAttribute("aria-selected", String(on));
    t.tabIndex = on ? 0 : -1;
    $(t.getAttribute("aria-controls")).hidden = !on;
    if (on && focus) t.focus();
  }
  map.setMode("none");
  for (const id of ["draw-window", "nogo-draw", "route-draw"]) $(id).setAttribute("aria-pressed", "false");
  showLayers();
  showCard();
}

function bindTabs() {
  const tabs = [...document.querySelectorAll('[role="tab"]')];
  tabs.forEach((t, k) => {
    t.addEventListener("click", () => selectTab(t.id.slice(4)));
    t.addEventListener("keydown", (e) => {
      const step = { ArrowRight: 1, ArrowLeft: -1 }[e.key];
      if (step) selectTab(tabs[(k + step + tabs.length) % tabs.length].id.slice(4), true);
      if (e.key === "Home") selectTab(tabs[0].id.slice(4), true);
      if (e.key === "End") selectTab(tabs[tabs.length - 1].id.slice(4), true);
    });
  });
  $("map-in").addEventListener("click", () => map.zoomBy(0.8));
  $("map-out").addEventListener("click", () => map.zoomBy(1.25));
  $("map-view").addEventListener("click", () => {
    const whole = map.view === "window";
    map.setView(whole ? "region" : "window");
    $("map-view").textContent = whole ? "Zoom to the mission window" : "Show the whole Gulf";
  });
}

async function loadCoast() {
  try {
    const gj = await (await fetch(new URL("../data/gulf_gshhg_h.geojson", import.meta.url))).json();
    map.layers.coast = gj.features.flatMap((f) => (f.geometry.type === "MultiLineString" ? f.geometry.coordinates : [f.geometry.coordinates]));
    map.draw();
  } catch (e) {
    status(`The coastline could not be loaded (${e.message}); the relief still shows the shore.`, true);
  }
}

async function start() {
  bindTabs();
  bindStages();
  bindResults();
  bindView();
  const hello = await state.client.request("hello");
  performance.mark("worker-ready");
  map.layers.relief = grid(hello.relief.geometry, hello.relief.depths, "etopo5");
  state.planners = hello.planners;
  state.divePresets = hello.divePresets;
  state.slocumVehicle = hello.slocumVehicle;
  const saved = await loadSession();
  performance.mark("session-loaded");
  let spec = saved?.spec ?? null, note = saved ? "Your saved session was restored." : "";
  try {
    const shared = await specFromHash(location.hash);
    if (shared) { spec = JSON.parse(shared); note = "Opened the experiment from the shared link."; }
  } catch (e) {
    note = e.message;
  }
  history.replaceState(null, "", location.pathname + location.search);
  state.session = { version: 1, kept: [], runs: [], compare: null, ...(saved || {}), spec };
  if (!spec) state.session.spec = JSON.parse(await state.client.request("defaultSpec", { base: "csf", dive: "fixed" }));
  if (!(await commit(() => {}, "bathymetry-error", "session"))) {
    note = `The restored experiment could not be built (${$("bathymetry-error").textContent}); starting from the default.`;
    state.session.spec = JSON.parse(await state.client.request("defaultSpec", { base: "csf", dive: "fixed" }));
    await commit(() => {}, null);
  }
  performance.mark("experiment-built");
  showSession();
  if (state.session.last) showRun(state.session.last, false);
  status(`Ready (science worker protocol ${hello.protocol}). ${note}`);
  document.body.dataset.ready = "true";
  // The coastline (630 KB of GeoJSON) and the offline cache (the whole site again) are
  // fetched once the page is usable, so they do not slow its start.
  loadCoast();
  navigator.serviceWorker?.register(new URL("../sw.js", import.meta.url)).catch(() => {});
}

// A handle for the browser tests and the devtools console; nothing in the page reads it.
window.gliderRange = { state, map };

start().catch((e) => status(`The page could not start: ${e.message}`, true));
