// A lawnmower survey planner for glider-range, in plain JavaScript (no packages).
//
// For each glider it lays a boustrophedon ("lawnmower") pattern across the line from the
// deployment to the recovery point: legs at right angles to that line, as wide as the
// still-water distance the horizon allows, spaced three kernel length scales apart
// (`view.objective.kernel.horizontal_scale_m`) so each leg informs its own swath, keeping
// only turn points in open water. Closed loop, at every surfacing it checks that the rest of
// the pattern and the way home still fit in the time left at 90 % of the through-water
// speed, and drops the last turn points until they do (a pilot cutting a survey short to
// make the recovery). Two ways in, one planner:
//
//   * in the page (Routes → "Your own planner in JavaScript"): the range imports this
//     module in a sandboxed worker and calls `plan(view, request)`;
//   * anywhere else, as a process speaking glider-range-planner/1 on stdin/stdout:
//       glider-range run --episode csf --planner-cmd "node examples/planners/lawnmower.mjs" --out out/mower
//
// The same file gives the same plan, and the same fingerprint, through both doors.

export const name = "lawnmower";
export const version = "0.2";

const EARTH_M = 6371008.8;
// Share of the still-water distance the horizon allows that the pattern may use.
const BUDGET = 0.95;
const RAD = Math.PI / 180;

/** East/north metres of (lon, lat) from (lon0, lat0) on a local flat map. */
function toLocal(lon0, lat0, lon, lat) {
  return [(lon - lon0) * RAD * EARTH_M * Math.cos(lat0 * RAD), (lat - lat0) * RAD * EARTH_M];
}

function fromLocal(lon0, lat0, x, y) {
  return [lon0 + x / (RAD * EARTH_M * Math.cos(lat0 * RAD)), lat0 + y / (RAD * EARTH_M)];
}

/** Whether (lon, lat) is open water (cell class 0, ocean) on the mission grid. */
function open(view, lon, lat) {
  const g = view.bathymetry.depth_m.geometry;
  const i = Math.round((lon - g.lon.start) / g.lon.step);
  const j = Math.round((lat - g.lat.start) / g.lat.step);
  if (i < 0 || j < 0 || i >= g.lon.len || j >= g.lat.len) return false;
  return view.cell_class[j * g.lon.len + i] === 0;
}

function planGlider(view, glider) {
  const dep = glider.deployment, rec = glider.recovery;
  const [bx, by] = toLocal(dep.lon_deg, dep.lat_deg, rec.lon_deg, rec.lat_deg);
  const line = Math.hypot(bx, by) || 1;
  const [ux, uy] = [bx / line, by / line];
  const [nx, ny] = [-uy, ux];
  const reach = BUDGET * glider.vehicle.speed_mps * view.mission.clock.horizon_s;
  const spacing = 3 * view.objective.kernel.horizontal_scale_m;
  const legs = Math.max(1, Math.floor(line / spacing));
  // Each leg adds its width twice (out and back across); the spacing adds the line.
  const half = Math.max(0, Math.min(10_000, (reach - line) / (2 * legs)));
  const waypoints = [];
  for (let k = 1; k <= legs; k++) {
    const along = (k * line) / (legs + 1);
    const side = k % 2 === 1 ? 1 : -1;
    for (const s of [side, -side]) {
      const [lon, lat] = fromLocal(dep.lon_deg, dep.lat_deg, along * ux + s * half * nx, along * uy + s * half * ny);
      if (open(view, lon, lat)) waypoints.push({ lon_deg: lon, lat_deg: lat });
    }
  }
  waypoints.push({ lon_deg: rec.lon_deg, lat_deg: rec.lat_deg });
  return { glider_id: glider.id, waypoints };
}

/** Each glider's spec, from the view `plan` was given (for `onSurfacing`). */
const fleet = new Map();

/**
 * The plans for the gliders asked, in that order.
 * @param {any} view the sealed planner view (docs/planner-view.md)
 * @param {{gliders: string[], seed: number}} request
 */
export function plan(view, request) {
  for (const g of view.mission.fleet) fleet.set(g.id, g);
  return request.gliders.map((id) => planGlider(view, fleet.get(id)));
}

/**
 * At a surfacing (the protocol's `surfacing` message): keep, or drop the last turn points
 * so that the rest of the pattern and the way home fit in the time left.
 * @param {any} state
 */
export function onSurfacing(state) {
  const glider = fleet.get(state.glider_id);
  const rest = state.waypoints.slice(state.active_waypoint);
  const budget = 0.9 * glider.vehicle.speed_mps * state.time_left_s;
  const length = (points) => {
    let from = state.fix, total = 0;
    for (const p of [...points, glider.recovery]) {
      total += Math.hypot(...toLocal(from.lon_deg, from.lat_deg, p.lon_deg, p.lat_deg));
      from = p;
    }
    return total;
  };
  let kept = rest;
  while (kept.length > 1 && length(kept) > budget) kept = [...kept.slice(0, -2), kept[kept.length - 1]];
  if (kept.length === rest.length) return { type: "keep" };
  return { type: "replace", waypoints: kept.map((w) => ({ lon_deg: w.lon_deg, lat_deg: w.lat_deg })) };
}

async function main() {
  const { createInterface } = await import("node:readline");
  const { readFile } = await import("node:fs/promises");
  for await (const line of createInterface({ input: process.stdin })) {
    if (!line.trim()) continue;
    const m = JSON.parse(line);
    let answer;
    if (m.type === "hello") answer = { type: "hello", name, version, capabilities: ["plan", "surfacing"] };
    else if (m.type === "plan") {
      const view = JSON.parse(await readFile(m.view_path, "utf8"));
      answer = { type: "plan", plans: plan(view, { gliders: m.gliders, seed: m.seed }) };
    } else if (m.type === "surfacing") answer = onSurfacing(m);
    else answer = { type: "error", message: `unknown message type ${m.type}` };
    process.stdout.write(`${JSON.stringify(answer)}\n`);
  }
}

// Run as a process (node lawnmower.mjs), not when imported by the page.
if (globalThis.process?.argv?.[1] && import.meta.url.endsWith(globalThis.process.argv[1].split("/").pop())) main();
