// Plan versus executed track, in Simulate and Validate, and "predict, then run": what the
// current did to the plan in plain words (from the run's plan-versus-track metrics, which
// the core computes; nothing is recomputed here), a plot of the cross-track offset and the
// current's along- and across-route parts over time (plan_track.csv), the farthest point
// off the plan marked on the map, and the student's guess of where the glider will be at
// an hour of their choice, set on the map before the run and shown against the truth after.
// The guess is display state: it never enters the spec, an artifact or a checksum.
import { $, input, say } from "./dom.js";
import { distanceKm, farthestOff, planTrackSentences, positionAt } from "./deviation.js";
import { parseCsv as rows } from "./gallery.js";
import { crossTrackPlot } from "./plots.js";
import { lonLatText } from "./readout.js";

/** @typedef {import("./store.js").Store} Store */
/** @typedef {import("./store.js").State} State */
/** @typedef {import("./map.js").MissionMap} MissionMap */
/** @typedef {import("./types.js").TrackRow} TrackRow */
/** @typedef {{at: [number, number], t_h: number}} Guess */

/** @type {Guess | null} */
let guess = null;

/** The marks of the shown run: the farthest point off the plan, and the guess against the truth. */
function marks(/** @type {State} */ st, /** @type {TrackRow[]} */ planTrack) {
  /** @type {NonNullable<import("./map.js").Layers["marks"]>} */
  const out = [];
  const first = st.track?.[0]?.glider_id;
  const track = (st.track || []).filter((s) => s.glider_id === first);
  const off = farthestOff(planTrack.filter((r) => r.glider_id === first), track);
  if (off) out.push({ at: off.at, colour: "#b45309", label: `${off.km.toFixed(2)} km off the plan (${off.t_h.toFixed(0)} h)` });
  const truth = guess && positionAt(track, guess.t_h);
  if (guess && truth) {
    out.push({ at: guess.at, colour: "#7b2cbf", label: `your guess (${guess.t_h} h)`, to: truth });
    out.push({ at: truth, colour: "#0b6bcb", label: `the glider at ${guess.t_h} h` });
  } else if (guess) out.push({ at: guess.at, colour: "#7b2cbf", label: `your guess (${guess.t_h} h)` });
  return out;
}

/** Shows the run's plan-versus-track sentences, plot and marks (a run from before these metrics shows none). */
function show(/** @type {State} */ st, /** @type {MissionMap} */ map) {
  const m = st.session?.last?.metrics;
  const text = st.result?.files["plan_track.csv"];
  if (!m || m.planned_distance_km == null || !text) {
    for (const id of ["plan-track", "plan-track-v"]) $(id).textContent = "";
    return;
  }
  const html = planTrackSentences(m).map((s) => `<li>${s}</li>`).join("");
  for (const id of ["plan-track", "plan-track-v"]) $(id).innerHTML = `<ul>${html}</ul>`;
  const planTrack = rows(text);
  const first = planTrack[0]?.glider_id;
  crossTrackPlot($("plan-track-plot"), planTrack.filter((r) => r.glider_id === first), Math.min(700, $("plan-track-plot").clientWidth || 640));
  map.set("marks", marks(st, planTrack));
  if (guess) {
    const track = (st.track || []).filter((s) => s.glider_id === st.track?.[0]?.glider_id);
    const truth = positionAt(track, guess.t_h);
    if (truth) say("predict-info", `Your guess was ${distanceKm(guess.at, truth).toFixed(1)} km from where the glider was at ${guess.t_h} h (dotted line on the map).`);
  }
}

/**
 * The map's "predict" click: keeps the guess for the next run.
 * @param {MissionMap} map
 * @param {[number, number]} at
 */
export function predicted(map, at) {
  const t_h = Number(input("predict-hour").value);
  guess = { at, t_h: Number.isFinite(t_h) && t_h >= 0 ? t_h : 24 };
  map.setMode("none");
  $("predict").setAttribute("aria-pressed", "false");
  map.set("marks", [{ at, colour: "#7b2cbf", label: `your guess (${guess.t_h} h)` }]);
  say("predict-info", `Guess kept: at ${guess.t_h} h the glider will be at ${lonLatText(at[0], at[1])}. Now run the mission.`);
}

/**
 * Wires the plan-versus-track displays and the prediction to the store.
 * @param {Store} store
 * @param {MissionMap} map
 */
export function bindPlanTrack(store, map) {
  $("predict").addEventListener("click", () => {
    const on = $("predict").getAttribute("aria-pressed") !== "true";
    $("predict").setAttribute("aria-pressed", String(on));
    map.setMode(on ? "predict" : "none");
    say("predict-info", on ? "Click the map where you think the glider will be at that hour." : "");
    if (on) $("map").focus();
  });
  store.subscribe((change, st) => { if (change === "run") show(st, map); });
}
