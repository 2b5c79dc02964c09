// The map's side of the session: the layers drawn from the spec and its build (window,
// no-go zones, deployment and recovery, the mission grid and its masks, segments, every
// glider's plan), from the last run (tracks, observations) and from the last slice a tab
// asked for (current vectors, a science role, the evaluator-only reference); which of the
// tab-scoped layers each tab shows; and the three "on the map" buttons (drag a window, draw
// a no-go zone, click waypoints) that switch the map's editing mode; and the colour bar of
// the science or reference slice shown (colourbar.js).
import { barHtml } from "./colourbar.js";
import { $, esc } from "./dom.js";
import { legendColours, sliceLayer, valueColour, valueRange } from "./raster.js";
import { planWaypoints } from "./edits.js";

/** @typedef {import("./store.js").Store} Store */
/** @typedef {import("./store.js").State} State */
/** @typedef {import("./map.js").MissionMap} MissionMap */

/** The tab-scoped layers (map.js `TAB_LAYERS`) each tab shows. */
const SHOWN_IN = /** @type {Record<string, string[]>} */ ({
  currents: ["currents"], science: ["science"], segments: ["segments"],
  simulate: ["tracks", "observations", "marks"], validate: ["reference", "tracks", "observations", "marks"],
});
/** The buttons that put the map in an editing mode, and the mode each one turns on. */
const DRAW_BUTTONS = /** @type {const} */ ([["draw-window", "window"], ["nogo-draw", "nogo"], ["route-draw", "waypoints"]]);
const TRACK_COLOURS = ["#0b6bcb", "#c2410c", "#1a8f3c", "#7b2cbf", "#b8860b", "#444"];

/**
 * @param {import("./types.js").Geometry} geometry
 * @param {ArrayLike<number>} values
 * @param {string} stamp  changes whenever the values do (the map caches the grid's image)
 */
const grid = (geometry, values, stamp) => ({ geometry, values, stamp });

/** The layers that follow the spec and its build. */
function specLayers(/** @type {MissionMap} */ map, /** @type {State} */ st) {
  if (!st.session) return;
  const s = st.session.spec, b = st.built, L = map.layers;
  // Vectors sampled from other currents than the spec's would mislead: they go.
  if (L.currents && currentsDrawn !== JSON.stringify(s.currents)) delete L.currents;
  const g1 = s.mission.fleet[0];
  L.window = s.region.domain;
  L.noGo = s.region.no_go;
  L.deployment = [g1.deployment.lon_deg, g1.deployment.lat_deg];
  L.recovery = [g1.recovery.lon_deg, g1.recovery.lat_deg];
  if (b) {
    const stamp = b.summary.digest;
    L.mission = grid(b.grid, b.depths, stamp);
    L.classes = grid(b.grid, b.classes, stamp);
    // Any segmentation but "off" (one segment, the whole grid) is drawn: cells outside
    // every segment (−1) stay clear, so a corridor or a reachable region shows as a band.
    L.segments = b.segments && s.segments.mode !== "off" ? grid(b.segments.geometry, b.segments.cell, stamp) : null;
  }
  L.plan = st.plan ? planWaypoints(st.plan) : null;
  L.planOverBudget = (st.plan?.budget?.[0]?.slack_h ?? 0) < 0;
  // Gliders after the first: their points and plans, drawn but edited only through the forms.
  L.otherGliders = s.mission.fleet.slice(1).map((g) => [[g.deployment.lon_deg, g.deployment.lat_deg], [g.recovery.lon_deg, g.recovery.lat_deg]]);
  L.otherPlans = st.plan ? st.plan.plan.plans.slice(1).map((p, k) => {
    const g = s.mission.fleet[k + 1];
    const ends = (/** @type {{lon_deg: number, lat_deg: number} | undefined} */ e) => (e ? [[e.lon_deg, e.lat_deg]] : []);
    return [...ends(g?.deployment), ...p.waypoints.map((w) => [w.lon_deg, w.lat_deg]), ...ends(g?.recovery)];
  }) : [];
}

/** The last run's executed tracks (one colour per glider) and accepted observations. */
function runLayers(/** @type {MissionMap} */ map, /** @type {State} */ st) {
  /** @type {Record<string, [number, number][]>} */
  const byGlider = {};
  for (const s of st.track || []) (byGlider[s.glider_id] ||= []).push([Number(s.lon_deg), Number(s.lat_deg)]);
  map.layers.tracks = Object.values(byGlider).map((points, k) => ({ points, colour: TRACK_COLOURS[k % TRACK_COLOURS.length] }));
  map.layers.observations = (st.observations || []).filter((o) => o.qc_flag === "1").map((o) => [Number(o.lon_deg), Number(o.lat_deg)]);
}

/** The currents (as JSON) the drawn vector slice was sampled from. */
let currentsDrawn = "";

/** The colour bar under the map for the science or reference slice the open tab shows. */
function showBar(/** @type {State} */ st) {
  const el = $("map-colourbar"), sl = st.slice;
  const shown = sl && ((sl.kind === "science" && st.tab === "science") || (sl.kind === "reference" && st.tab === "validate"));
  if (!sl || sl.kind === "currents" || !shown) { el.hidden = true; return; }
  const [lo, hi] = valueRange(sl.value.values);
  const units = sl.role === "sampling_value" ? "0–1, no unit" : st.built?.summary.science.units ?? "";
  const colours = [0, 0.25, 0.5, 0.75, 1].map((f) => `rgb(${valueColour(f).map(Math.round).join(",")})`);
  el.innerHTML = barHtml(`${esc(sl.label)} at ${(sl.t_s / 3600).toFixed(0)} h, ${sl.depth_m} m (${esc(units)})`, lo, hi, colours);
  el.hidden = false;
}

/** The last slice shown, as the layer of its kind. */
function sliceLayers(/** @type {MissionMap} */ map, /** @type {State} */ st, /** @type {number} */ count) {
  const sl = st.slice;
  if (!sl) return;
  if (sl.kind === "currents") {
    map.layers.currents = sl.value;
    currentsDrawn = JSON.stringify(st.session?.spec.currents);
  } else map.layers[sl.kind] = sliceLayer(sl.value, `${sl.kind}-${count}`).layer;
}

function resetDrawButtons() {
  for (const [id] of DRAW_BUTTONS) $(id).setAttribute("aria-pressed", "false");
}

/**
 * Keeps the map's layers in step with the store, and wires the "on the map" buttons.
 * @param {Store} store
 * @param {MissionMap} map
 */
export function bindMapLayers(store, map) {
  let slices = 0;
  for (const [kind, css] of Object.entries(legendColours())) {
    for (const el of document.querySelectorAll(`#map-legend .sw-${kind}`)) if (el instanceof HTMLElement) el.style.background = css;
  }
  store.subscribe((change, st) => {
    if (change === "spec") specLayers(map, st);
    else if (change === "run") runLayers(map, st);
    else if (change === "slice") sliceLayers(map, st, ++slices);
    else if (change === "tab") {
      map.setMode("none");
      resetDrawButtons();
    } else return;
    if (change === "slice" || change === "tab") showBar(st);
    map.shown = new Set(SHOWN_IN[st.tab] || []);
    map.draw();
  });
  for (const [id, mode] of DRAW_BUTTONS) {
    $(id).addEventListener("click", () => {
      const on = $(id).getAttribute("aria-pressed") !== "true";
      resetDrawButtons();
      $(id).setAttribute("aria-pressed", String(on));
      map.setMode(on ? mode : "none");
      if (on && mode === "waypoints") map.set("plan", planWaypoints(store.state.plan));
      $("map").focus();
    });
  }
}
