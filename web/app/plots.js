// Plots with uPlot (vendored from npm, pinned in package.json): the depth–time sawtooth
// with the seabed and the observations, and the session's skill-versus-distance scatter.
import uPlot from "../vendor/uPlot.esm.js";

/** @typedef {import("./types.js").TrackRow} TrackRow */

/** @type {Map<HTMLElement, uPlot>} */
const charts = new Map();

/**
 * @param {HTMLElement} el
 * @param {uPlot.Options} opts
 * @param {uPlot.AlignedData} data
 */
function mount(el, opts, data) {
  charts.get(el)?.destroy();
  el.innerHTML = "";
  const chart = new uPlot(opts, data, el);
  charts.set(el, chart);
  return chart;
}

/**
 * Executed depth against time (h), seabed below it, accepted observations as dots.
 * @param {HTMLElement} el
 * @param {TrackRow[]} track  rows of track.csv
 * @param {TrackRow[]} observations  rows of observations.csv
 */
export function depthTime(el, track, observations, width = 640) {
  const t = track.map((s) => Number(s.t_s) / 3600);
  const depth = track.map((s) => -Number(s.depth_m));
  const seabed = track.map((s) => (s.altitude_m === "" ? null : -(Number(s.altitude_m) + Number(s.depth_m))));
  // Observations sit on the same x axis: place each at the nearest track time.
  /** @type {(number | null)[]} */
  const obs = new Array(t.length).fill(null);
  for (const o of observations) {
    if (o.qc_flag !== "1") continue;
    const h = Number(o.t_s) / 3600;
    let k = Math.round((h / (t[t.length - 1] || 1)) * (t.length - 1));
    k = Math.max(0, Math.min(t.length - 1, k));
    obs[k] = -Number(o.depth_m);
  }
  return mount(el, {
    title: "Depth–time: executed dive/climb cycle",
    width, height: 300,
    scales: { x: { time: false } },
    axes: [{ label: "mission time (h)" }, { label: "depth (m, up is 0)" }],
    series: [
      {},
      { label: "executed depth (m)", stroke: "#0b6bcb", width: 1 },
      { label: "seabed (m)", stroke: "#8a6d3b", fill: "rgba(201,180,138,0.5)", width: 1 },
      { label: "observation", stroke: "#7b2cbf", paths: () => null, points: { show: true, size: 4, fill: "#7b2cbf" } },
    ],
  }, [t, depth, seabed, obs]);
}

/**
 * Skill against executed distance for every run in the session, one series per planner.
 * @param {HTMLElement} el
 * @param {import("./types.js").RunRecord[]} runs
 */
export function skillScatter(el, runs, width = 640) {
  const rows = runs.flatMap((r) => (r.metrics.skill == null ? [] : [{ x: r.metrics.executed_distance_km, y: r.metrics.skill, planner: r.planner }]))
    .sort((a, b) => a.x - b.x);
  const planners = [...new Set(rows.map((r) => r.planner))].sort();
  const palette = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2"];
  const xs = rows.map((r) => r.x);
  const series = planners.map((p) => rows.map((r) => (r.planner === p ? r.y : null)));
  return mount(el, {
    title: "Skill versus executed distance, every run in this session",
    width, height: 300,
    scales: { x: { time: false } },
    axes: [{ label: "executed distance (km)" }, { label: "skill S_rec" }],
    series: [{}, ...planners.map((p, k) => ({
      label: p, stroke: palette[k % palette.length], paths: () => null,
      points: { show: true, size: 9, fill: palette[k % palette.length] },
    }))],
  }, [xs, ...series]);
}
