// The 3D Mission View beside the map: glider_view in its own worker (view-worker.js) on an
// OffscreenCanvas, WebGPU where the browser has it, else WebGL2. It is opened on demand so
// the page's start-up never loads wgpu. It shows the built mission grid, the plans, the last
// run's (or the last three runs') executed tracks and observations, and the slices and
// curtain the tabs asked for; its settings are display only and are not saved in the
// experiment.
import { $, esc, specText, state } from "./main.js";
import { ViewClient, bestBackend } from "./viewclient.js";

let client = null;
// The last field slice, current slice and curtain, with the build they belong to, and the
// ones the view holds (sent again only when they change or the terrain is new).
const layers = { field: null, currents: null, curtain: null };
let sent = {};
let shownDigest = null;
let span = null;
const settings = { exaggeration: 10, terrain_colormap: "deep", contour_interval_m: 200, track_colour: "depth", time_s: null, field_mode: "off" };

function gridOf(g) {
  return { lon0_deg: g.lon.start, lat0_deg: g.lat.start, dlon_deg: g.lon.step, dlat_deg: g.lat.step, nx: g.lon.len, ny: g.lat.len };
}

// Earlier runs of this session over the same build, for "compare": {digest, runs} each.
const history = [];
const HISTORY = 3;

/** Keeps the run just shown (its plans, tracks and observations) for comparison. */
export function keepRunForView(label) {
  if (!state.built) return;
  history.push({ digest: state.built.summary.digest, runs: current().map((r) => ({ ...r, label: `${label} / ${r.label.split(" / ").pop()}` })) });
  if (history.length > HISTORY) history.shift();
  // The curtain follows the new track; it updates the view when it has its values.
  curtain();
}

/** The runs the view draws: the current runs, or the session's last runs over this build. */
function runs() {
  if ($("view3d-compare").value === "history") {
    const same = history.filter((h) => h.digest === state.built.summary.digest).flatMap((h) => h.runs);
    if (same.length) return same;
  }
  return current();
}

/** Every glider's current plan, and the last run's track and observations. */
function current() {
  const plans = state.plan ? state.plan.plan.plans : [];
  const fleet = state.session.spec.mission.fleet;
  return plans.map((p, k) => {
    const id = p.glider_id;
    const track = (state.track || []).filter((s) => s.glider_id === id).map((s) => [Number(s.t_s), Number(s.lon_deg), Number(s.lat_deg), Number(s.depth_m)]);
    const obs = (state.observations || []).filter((o) => o.glider_id === id && o.qc_flag === "1" && o.value !== "")
      .map((o) => [Number(o.t_s), Number(o.lon_deg), Number(o.lat_deg), Number(o.depth_m), Number(o.value)]);
    const g = fleet[k];
    return {
      label: `${state.plan.planner.id} / ${id}`,
      waypoints: p.waypoints.map((w) => [w.lon_deg, w.lat_deg, w.acceptance_radius_m]),
      track, observations: obs,
      deploy: g ? [g.deployment.lon_deg, g.deployment.lat_deg] : null,
      recover: track.length && g ? [g.recovery.lon_deg, g.recovery.lat_deg] : null,
    };
  });
}

async function legend() {
  const l = await client.request("legend");
  if (!l) return;
  span = l.time_span_s;
  $("view3d-legend").innerHTML = `${esc(l.label)}: ${l.min.toFixed(0)} to ${l.max.toFixed(0)} (cmocean ${esc(l.colormap)}) ·
    scale bar ${l.scale_m >= 1000 ? `${l.scale_m / 1000} km` : `${l.scale_m} m`}`;
  $("view3d-time").disabled = !span;
}

/**
 * A science slice `{n, domain, values}` (from the Science or Validate tab) for the view:
 * draped on the seabed unless the user chose otherwise. The reference arrives only from
 * the Validate tab, after scoring.
 */
export function viewField(f, role, label, t_s, depth_m) {
  const d = f.domain, dlon = (d.east_deg - d.west_deg) / f.n, dlat = (d.north_deg - d.south_deg) / f.n;
  const grid = { lon0_deg: d.west_deg + dlon / 2, lat0_deg: d.south_deg + dlat / 2, dlon_deg: dlon, dlat_deg: dlat, nx: f.n, ny: f.n };
  layers.field = { digest: state.built?.summary.digest, meta: { role, label, grid, depth_m, t_s }, values: Float32Array.from(f.values, (v) => (v == null ? NaN : v)) };
  if (settings.field_mode === "off") {
    settings.field_mode = "drape";
    $("view3d-field").value = "drape";
  }
  updateView();
}

/**
 * The curtain: the chosen planner-visible role sampled along the first glider's executed
 * track (at most 150 columns) from the surface to its deepest point (21 rows).
 */
async function curtain() {
  const role = $("view3d-curtain").value;
  const id = state.plan?.plan.plans[0]?.glider_id;
  const track = (state.track || []).filter((s) => s.glider_id === id);
  if (role === "off" || track.length < 2) {
    layers.curtain = null;
    $("view3d-curtain-info").textContent = "";
    return updateView();
  }
  const stride = Math.ceil(track.length / 150);
  const cols = track.filter((_, k) => k % stride === 0).map((s) => [Number(s.t_s), Number(s.lon_deg), Number(s.lat_deg)]);
  const deepest = Math.max(10, ...track.map((s) => Number(s.depth_m)));
  const depths_m = Array.from({ length: 21 }, (_, k) => (deepest * k) / 20);
  try {
    const got = await state.client.request("scienceCurtain", { spec: specText(), role, path: cols, depths_m });
    layers.curtain = {
      digest: state.built?.summary.digest,
      meta: { label: `${role.replace("_", " ")} along the track`, path: cols.map((c) => [c[1], c[2]]), depths_m },
      values: Float32Array.from(got.values, (v) => (v == null ? NaN : v)),
    };
    const defined = got.values.filter((v) => v != null).length;
    $("view3d-curtain-info").textContent = `${cols.length} columns × ${depths_m.length} depths to ${deepest.toFixed(0)} m, ${defined} values defined`;
  } catch (e) {
    $("view3d-error").textContent = `No curtain: ${e.message}`;
    layers.curtain = null;
  }
  return updateView();
}

/** A current slice `{lon, lat, u, v}` (from the Currents tab) for the view. */
export function viewCurrents(c, t_s, depth_m) {
  const vectors = c.lon.map((lon, k) => [lon, c.lat[k], c.u[k], c.v[k]]).filter((v) => v[2] != null && v[3] != null);
  layers.currents = { digest: state.built?.summary.digest, slice: { t_s, depth_m, vectors } };
  updateView();
}

/** Sends the current grid, plans, track and slices to the view (the grid only when it changed). */
export async function updateView() {
  if (!client || !state.built) return;
  const digest = state.built.summary.digest;
  // A slice of another build would sit on the wrong window: drop it.
  for (const k of ["field", "currents", "curtain"]) if (layers[k] && layers[k].digest !== digest) layers[k] = null;
  try {
    if (shownDigest !== digest) {
      await client.request("terrain", { grid: gridOf(state.built.grid), depths: new Float32Array(state.built.depths) });
      shownDigest = digest;
      sent = {};
    }
    const shown = runs();
    await client.request("runs", { runs: shown });
    $("view3d-runs").textContent = `${shown.length} glider run${shown.length === 1 ? "" : "s"} drawn`;
    const unsent = (k) => {
      if (sent[k] === layers[k]) return false;
      sent[k] = layers[k];
      return true;
    };
    if (unsent("field")) await client.request("field", layers.field ? { meta: layers.field.meta, values: layers.field.values } : { meta: null });
    if (unsent("currents")) await client.request("currents", { slice: layers.currents?.slice ?? null });
    if (unsent("curtain")) await client.request("curtain", layers.curtain ? { meta: layers.curtain.meta, values: layers.curtain.values } : { meta: null });
    await client.request("settings", { settings });
    await legend();
    $("view3d-error").textContent = "";
  } catch (e) {
    $("view3d-error").textContent = `The 3D view could not show this: ${e.message}`;
  }
}

async function open() {
  const choice = $("view3d-backend").value;
  const backend = choice === "auto" ? await bestBackend() : choice;
  if (client) client.close();
  // A canvas can be handed to one worker only: a new backend gets a new canvas.
  const canvas = document.createElement("canvas");
  canvas.id = "view3d-canvas";
  canvas.width = 560;
  canvas.height = 420;
  canvas.tabIndex = 0;
  canvas.setAttribute("role", "img");
  canvas.setAttribute("aria-label", "3D Mission View: seabed, plan, executed track and observations");
  $("view3d-holder").replaceChildren(canvas);
  client = new ViewClient();
  shownDigest = null;
  sent = {};
  $("view3d-status").textContent = "starting the 3D view…";
  try {
    const info = await client.open(canvas, backend);
    $("view3d-status").textContent = `${backend === "webgpu" ? "WebGPU" : "WebGL2"}: ${info.adapter}`;
    $("view3d-controls").hidden = false;
    await client.request("settings", { settings });
    await updateView();
    bindPointer(canvas);
  } catch (e) {
    $("view3d-status").textContent = "";
    $("view3d-error").textContent = `The 3D view could not start on ${backend}: ${e.message}`;
  }
}

function bindPointer(canvas) {
  let drag = null;
  let picking = false;
  canvas.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 }; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener("pointerup", () => { drag = null; });
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  canvas.addEventListener("pointermove", async (e) => {
    if (drag) {
      const [dx, dy] = [e.clientX - drag.x, e.clientY - drag.y];
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.pan) client.request("pan", { dx: -dx / canvas.clientWidth, dy: dy / canvas.clientHeight });
      else client.request("orbit", { dh: dx * 0.01, de: dy * 0.01 });
      return;
    }
    if (picking) return;
    picking = true;
    const r = canvas.getBoundingClientRect();
    const p = await client.request("pick", { x: (e.clientX - r.left) * canvas.width / r.width, y: (e.clientY - r.top) * canvas.height / r.height }).catch(() => null);
    picking = false;
    $("view3d-pick").textContent = p ? `${p.kind}: ${p.lon_deg.toFixed(4)}°, ${p.lat_deg.toFixed(4)}°, ${p.depth_m.toFixed(0)} m`
      + (p.t_s != null ? `, t ${(p.t_s / 3600).toFixed(2)} h` : "") + (p.value != null ? `, value ${p.value.toFixed(3)}` : "") : "—";
  });
  canvas.addEventListener("wheel", (e) => { e.preventDefault(); client.request("zoom", { factor: Math.exp(-e.deltaY * 0.0015) }); }, { passive: false });
}

async function setting(key, value) {
  settings[key] = value;
  if (!client) return;
  try {
    await client.request("settings", { settings });
    await legend();
  } catch (e) {
    $("view3d-error").textContent = `Not applied: ${e.message}`;
  }
}

let playing = null;

/** Plays the tracks back over 10 s, or stops. */
function play() {
  const slider = $("view3d-time");
  if (playing) {
    clearInterval(playing);
    playing = null;
    $("view3d-play").textContent = "Play";
    return;
  }
  if (!span) return;
  if (Number(slider.value) >= 1000) slider.value = "0";
  $("view3d-play").textContent = "Pause";
  playing = setInterval(() => {
    slider.value = String(Math.min(1000, Number(slider.value) + 10));
    slider.dispatchEvent(new Event("input"));
    if (Number(slider.value) >= 1000) play();
  }, 100);
}

/** Wires the view's controls. */
export function bindView() {
  $("view3d-open").addEventListener("click", open);
  for (const name of ["top", "oblique", "along", "reset"]) {
    $(`view3d-${name}`).addEventListener("click", () => client?.request("preset", { name }).then(legend));
  }
  $("view3d-exaggeration").addEventListener("input", (e) => {
    $("view3d-exaggeration-value").textContent = `${e.target.value}×`;
    setting("exaggeration", Number(e.target.value));
  });
  $("view3d-colormap").addEventListener("change", (e) => setting("terrain_colormap", e.target.value));
  $("view3d-contours").addEventListener("change", (e) => setting("contour_interval_m", Number(e.target.value)));
  $("view3d-track").addEventListener("change", (e) => setting("track_colour", e.target.value));
  $("view3d-field").addEventListener("change", (e) => setting("field_mode", e.target.value));
  $("view3d-compare").addEventListener("change", () => updateView());
  $("view3d-curtain").addEventListener("change", curtain);
  $("view3d-play").addEventListener("click", play);
  $("view3d-time").addEventListener("input", (e) => {
    const f = Number(e.target.value) / 1000;
    setting("time_s", span && f < 1 ? span[0] + f * (span[1] - span[0]) : null);
  });
}
