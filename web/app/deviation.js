// Plan versus executed track in words and numbers a student reads: sentences from a run's
// plan-versus-track metrics (computed by the core; nothing is recomputed here), the track
// state farthest off the plan, where the glider was at an hour, and the distance between
// two nearby points. Pure, so node's test runner checks it (tests/page/deviation.test.mjs).

/** @typedef {import("./types.js").Metrics} Metrics */
/** @typedef {import("./types.js").TrackRow} TrackRow */

const f = (/** @type {number} */ v, d = 1) => v.toFixed(d);

/**
 * What the current did to the plan, in sentences a first-year student can read.
 * @param {Metrics} m
 * @returns {string[]}
 */
export function planTrackSentences(m) {
  const out = [
    `The plan was ${f(m.planned_distance_km)} km long. The glider moved ${f(m.through_water_distance_km)} km through the water, ` +
      `and the current carried it so that it covered ${f(m.executed_distance_km)} km over the ground.`,
    `It was at most ${f(m.max_cross_track_km, 2)} km off the planned line (${f(m.mean_cross_track_km, 2)} km on average): ` +
      "the glider steers toward its next waypoint, but the current keeps pushing it sideways.",
  ];
  const along = m.mean_along_track_current_mps, across = m.mean_cross_track_current_mps;
  if (along != null && across != null) {
    out.push(`On average the current ran ${f(Math.abs(along), 3)} m/s ${along >= 0 ? "with the route (helping)" : "against the route (hindering)"} ` +
      `and ${f(Math.abs(across), 3)} m/s across it, to the ${across >= 0 ? "right" : "left"}.`);
  }
  const gain = m.current_time_gain_h, still = m.still_water_recovery_time_h;
  if (gain != null && still != null) {
    out.push(`Flown through still water, the same plan would be recovered at ${f(still)} h; ` +
      (Math.abs(gain) < 0.05 ? "the current made no difference to the time." : `the current ${gain > 0 ? "saved" : "cost"} ${f(Math.abs(gain))} h.`));
  } else if (still != null) {
    out.push(`Flown through still water, the same plan would be recovered at ${f(still)} h; with the current it was not recovered.`);
  } else {
    out.push(`Flown through still water, the same plan is not recovered either: that run ends at ${f(m.still_water_duration_h)} h (at the horizon, or sooner where it meets land, the seabed or the grid's edge).`);
  }
  return out;
}

/**
 * The track state farthest off the plan (plan_track.csv and track.csv have a row per state, in the same order).
 * @param {TrackRow[]} planTrack
 * @param {TrackRow[]} track
 * @returns {{at: [number, number], km: number, t_h: number} | null}
 */
export function farthestOff(planTrack, track) {
  let best = -1, bestKm = -1;
  planTrack.forEach((r, k) => {
    const km = Math.abs(Number(r.cross_track_m)) / 1000;
    if (km > bestKm) { best = k; bestKm = km; }
  });
  const s = track[best];
  return s ? { at: [Number(s.lon_deg), Number(s.lat_deg)], km: bestKm, t_h: Number(s.t_s) / 3600 } : null;
}

/**
 * Where the glider was at `t_h` (linear between track states; the last state after the run ended).
 * @param {TrackRow[]} track  one glider's rows
 * @param {number} t_h
 * @returns {[number, number] | null}
 */
export function positionAt(track, t_h) {
  if (!track.length) return null;
  const t = t_h * 3600;
  const k = track.findIndex((s) => Number(s.t_s) >= t);
  if (k <= 0) {
    const s = track[k === 0 ? 0 : track.length - 1];
    return [Number(s.lon_deg), Number(s.lat_deg)];
  }
  const a = track[k - 1], b = track[k];
  const w = (t - Number(a.t_s)) / (Number(b.t_s) - Number(a.t_s));
  return [Number(a.lon_deg) + w * (Number(b.lon_deg) - Number(a.lon_deg)), Number(a.lat_deg) + w * (Number(b.lat_deg) - Number(a.lat_deg))];
}

/** Distance (km) between two nearby points: a local flat map, plenty for tens of kilometres. */
export function distanceKm(/** @type {[number, number]} */ a, /** @type {[number, number]} */ b) {
  const R = 6371.0088, rad = Math.PI / 180;
  const x = (b[0] - a[0]) * rad * Math.cos(((a[1] + b[1]) / 2) * rad), y = (b[1] - a[1]) * rad;
  return R * Math.hypot(x, y);
}

