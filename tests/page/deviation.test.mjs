// Plan versus track in words: the sentences follow the metrics' signs and absences, the
// farthest state is the largest |cross-track| whichever side, positions are interpolated in
// time, and the flat-map distance matches a meridian arc.
import { test } from "node:test";
import assert from "node:assert/strict";
import { distanceKm, farthestOff, planTrackSentences, positionAt } from "../../web/app/deviation.js";

const metrics = (/** @type {object} */ over) => /** @type {any} */ ({
  planned_distance_km: 74.076, through_water_distance_km: 61.44, executed_distance_km: 74.25,
  max_cross_track_km: 2.456, mean_cross_track_km: 1.012, mean_along_track_current_mps: 0.083,
  mean_cross_track_current_mps: 0.022, still_water_duration_h: 50.68, still_water_recovery_time_h: 50.68,
  current_time_gain_h: 8.47, ...over,
});

test("a helping current: saved time, pushed right", () => {
  const s = planTrackSentences(metrics({})).join(" ");
  assert.match(s, /The plan was 74\.1 km long/);
  assert.match(s, /at most 2\.46 km off the planned line \(1\.01 km on average\)/);
  assert.match(s, /0\.083 m\/s with the route \(helping\) and 0\.022 m\/s across it, to the right/);
  assert.match(s, /recovered at 50\.7 h; the current saved 8\.5 h/);
});

test("a hindering current, pushing left, costs time", () => {
  const s = planTrackSentences(metrics({ mean_along_track_current_mps: -0.1, mean_cross_track_current_mps: -0.05, current_time_gain_h: -7.5 })).join(" ");
  assert.match(s, /0\.100 m\/s against the route \(hindering\) and 0\.050 m\/s across it, to the left/);
  assert.match(s, /the current cost 7\.5 h/);
});

test("no recovery says so, with or without the still-water one", () => {
  assert.match(planTrackSentences(metrics({ current_time_gain_h: null })).join(" "), /with the current it was not recovered/);
  const never = planTrackSentences(metrics({ current_time_gain_h: null, still_water_recovery_time_h: null, mean_along_track_current_mps: null })).join(" ");
  assert.match(never, /Flown through still water, the same plan is not recovered either: that run ends at 50\.7 h/);
  assert.doesNotMatch(never, /m\/s with the route/);
});

const row = (/** @type {number} */ t_s, /** @type {number} */ lon, /** @type {number} */ lat) => ({ t_s: String(t_s), lon_deg: String(lon), lat_deg: String(lat), glider_id: "g1" });

test("the farthest state is the largest offset on either side", () => {
  const track = [row(0, -88, 29), row(3600, -88.01, 29.1), row(7200, -88.02, 29.2)];
  const planTrack = [{ cross_track_m: "0" }, { cross_track_m: "-1500" }, { cross_track_m: "900" }];
  assert.deepEqual(farthestOff(planTrack, track), { at: [-88.01, 29.1], km: 1.5, t_h: 1 });
  assert.equal(farthestOff([], []), null);
});

test("positions are linear in time between states, held after the end", () => {
  const track = [row(0, -88, 29), row(3600, -87.9, 29.2)];
  const [lon, lat] = /** @type {[number, number]} */ (positionAt(track, 0.25));
  assert.ok(Math.abs(lon + 87.975) < 1e-12 && Math.abs(lat - 29.05) < 1e-12);
  assert.deepEqual(positionAt(track, 5), [-87.9, 29.2]);
  assert.equal(positionAt([], 1), null);
});

test("a tenth of a degree of meridian is 11.1 km", () => {
  // geographiclib: 11.085 km at 29° N on WGS84; the sphere of mean radius gives 11.119 km.
  assert.ok(Math.abs(distanceKm([-88, 29], [-88, 29.1]) - 11.119) < 0.001);
});
