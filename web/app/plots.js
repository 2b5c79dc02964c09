// Plots with uPlot (vendored from npm, pinned in package.json): the depth–time sawtooth
// with the seabed, the observations and a playback cursor, the plan-versus-track offset and
// current components, and the session's skill-versus-distance scatter. uPlot (145 KB, 40 ms
// to evaluate) is loaded with the first plot, after a run, not with the page.

/** @typedef {import("./types.js").TrackRow} TrackRow */
/** @typedef {import("../vendor/uPlot.esm.js").default} uPlot */
/** @type {Promise<typeof import("../vendor/uPlot.esm.js").default> | null} */
let loading = null;

/** @type {Map<HTMLElement, uPlot>} */
const charts = new Map();
/** The playback time (h) each plot marks with a vertical line. */
/** @type {Map<HTMLElement, number>} */
const cursors = new Map();

/** A draw hook: a vertical line at the plot's playback time, labelled. */
function cursorHook(/** @type {HTMLElement} */ el) {
  return (/** @type {uPlot} */ u) => {
    const h = cursors.get(el);
    if (h == null) return;
    const x = u.valToPos(h, "x", true), g = u.ctx;
    g.save();
    g.strokeStyle = "#d97706"; g.lineWidth = 2 * devicePixelRatio;
    g.beginPath(); g.moveTo(x, u.bbox.top); g.lineTo(x, u.bbox.top + u.bbox.height); g.stroke();
    g.fillStyle = "#92400e"; g.font = `${12 * devicePixelRatio}px system-ui`;
    g.fillText(`${h.toFixed(1)} h`, x + 4 * devicePixelRatio, u.bbox.top + 14 * devicePixelRatio);
    g.restore();
  };
}

/** Moves a plot's playback line to `hours` (the playback slider). */
export function setPlaybackCursor(/** @type {HTMLElement} */ el, /** @type {number} */ hours) {
  cursors.set(el, hours);
  charts.get(el)?.redraw(false, false);
}

/**
 * @param {HTMLElement} el
 * @param {uPlot.Options} opts
 * @param {uPlot.AlignedData} data
 */
function mount(el, opts, data) {
  loading ??= import("../vendor/uPlot.esm.js").then((m) => m.default);
  // Plots of one element are drawn in the order asked for: the last one stays.
  loading.then((UPlot) => {
    charts.get(el)?.destroy();
    el.innerHTML = "";
    charts.set(el, new UPlot(opts, data, el));
  });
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
  mount(el, {
    title: "Depth–time: executed dive/climb cycle",
    width, height: 300,
    scales: { x: { time: false } },
    hooks: { draw: [cursorHook(el)] },
    axes: [{ label: "mission time (h)" }, { label: "depth (m, up is 0)" }],
    series: [
      {},
      { label: "executed depth (m)", stroke: "#0b6bcb", width: 1 },
      // Filled below the seabed line (uPlot fills toward 0, the surface, by default).
      { label: "seabed (m)", stroke: "#8a6d3b", fill: "rgba(201,180,138,0.5)", width: 1, fillTo: (u) => u.scales.y.min ?? 0 },
      { label: "observation", stroke: "#7b2cbf", paths: () => null, points: { show: true, size: 4, fill: "#7b2cbf" } },
    ],
  }, [t, depth, seabed, obs]);
}

/**
 * The cross-track offset (km, right of the plan positive) and the current's along- and
 * across-route components (m/s) against time: plan_track.csv of one glider.
 * @param {HTMLElement} el
 * @param {TrackRow[]} rows
 */
export function crossTrackPlot(el, rows, width = 640) {
  const t = rows.map((r) => Number(r.t_s) / 3600);
  const num = (/** @type {string} */ v) => (v === "" ? null : Number(v));
  mount(el, {
    title: "Plan versus track: how far off the plan, and the current along and across it",
    width, height: 280,
    scales: { x: { time: false }, km: {}, mps: {} },
    axes: [{ label: "mission time (h)" }, { scale: "km", label: "off the plan (km, + right)" },
      { scale: "mps", side: 1, label: "current (m/s)", grid: { show: false } }],
    series: [
      {},
      { label: "off the plan (km)", scale: "km", stroke: "#b45309", width: 2 },
      { label: "current along the route (m/s, + helps)", scale: "mps", stroke: "#0b6bcb", width: 1 },
      { label: "current across (m/s, + to the right)", scale: "mps", stroke: "#7b2cbf", width: 1, dash: [4, 3] },
    ],
  }, [t, rows.map((r) => Number(r.cross_track_m) / 1000), rows.map((r) => num(r.along_current_mps)), rows.map((r) => num(r.cross_current_mps))]);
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
  mount(el, {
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
