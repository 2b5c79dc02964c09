// The 3D Mission View beside the map: glider_view in its own worker (view-worker.js) on an
// OffscreenCanvas, WebGPU where the browser has it, else WebGL2. It is opened on demand so
// the page's start-up never loads wgpu. It shows the built mission grid, the plans, the last
// run's (or the last three runs') executed tracks and observations, and the slices and
// curtain the tabs asked for, following the store; its settings are display only and are
// not saved in the experiment.
import { $, esc, field, input, value } from "./dom.js";
import { ViewClient, bestBackend } from "./viewclient.js";

/** @typedef {import("./store.js").Store} Store */
/** @typedef {import("./types.js").Geometry} Geometry */
/**
 * A run as the view draws it: waypoints `[lon, lat, acceptance_m]`, track `[t_s, lon, lat,
 * depth_m]`, observations `[t_s, lon, lat, depth_m, value]`.
 * @typedef {{label: string, waypoints: number[][], track: number[][], observations: number[][], deploy: number[] | null, recover: number[] | null}} ViewRun
 */
/**
 * A slice or curtain for the view, with the build it belongs to.
 * @typedef {{digest: string | undefined, meta: object, values: Float32Array}} ViewField
 * @typedef {{digest: string | undefined, slice: {t_s: number, depth_m: number, vectors: number[][]}}} ViewCurrents
 */

/** Runs kept for "the last 3 runs over this grid". */
const HISTORY = 3;

function gridOf(/** @type {Geometry} */ g) {
  return { lon0_deg: g.lon.start, lat0_deg: g.lat.start, dlon_deg: g.lon.step, dlat_deg: g.lat.step, nx: g.lon.len, ny: g.lat.len };
}

const toFloats = (/** @type {(number | null)[]} */ v) => Float32Array.from(v, (x) => (x == null ? NaN : x));
const message = (/** @type {unknown} */ e) => (e instanceof Error ? e.message : String(e));

/** Wires the view's controls and has it follow the store once it is opened. */
export function bindView(/** @type {Store} */ store) {
  const state = store.state;
  /** @type {ViewClient | null} */
  let client = null;
  // The last field slice, current slice and curtain, and the ones the view holds (sent
  // again only when they change or the terrain is new).
  /** @type {{field: ViewField | null, currents: ViewCurrents | null, curtain: ViewField | null}} */
  const layers = { field: null, currents: null, curtain: null };
  /** @type {Partial<Record<keyof typeof layers, unknown>>} */
  let sent = {};
  /** @type {string | null} */
  let shownDigest = null;
  /** @type {[number, number] | null} */
  let span = null;
  /** @type {Record<string, unknown>} */
  const settings = { exaggeration: 10, terrain_colormap: "deep", contour_interval_m: 200, track_colour: "depth", time_s: null, field_mode: "off" };
  // Earlier runs of this session, each with the build it flew over, for "compare".
  /** @type {{digest: string, runs: ViewRun[]}[]} */
  const history = [];
  /** @type {ReturnType<typeof setInterval> | null} */
  let playing = null;

  /** Every glider's current plan, and the last run's track and observations. */
  function current() {
    const plan = state.plan, session = state.session;
    if (!plan || !session) return [];
    const fleet = session.spec.mission.fleet;
    return plan.plan.plans.map((p, k) => {
      const id = p.glider_id;
      const track = (state.track || []).filter((s) => s.glider_id === id).map((s) => [Number(s.t_s), Number(s.lon_deg), Number(s.lat_deg), Number(s.depth_m)]);
      const obs = (state.observations || []).filter((o) => o.glider_id === id && o.qc_flag === "1" && o.value !== "")
        .map((o) => [Number(o.t_s), Number(o.lon_deg), Number(o.lat_deg), Number(o.depth_m), Number(o.value)]);
      const g = fleet[k];
      return /** @type {ViewRun} */ ({
        label: `${plan.planner.id} / ${id}`,
        waypoints: p.waypoints.map((w) => [w.lon_deg, w.lat_deg, w.acceptance_radius_m]),
        track, observations: obs,
        deploy: g ? [g.deployment.lon_deg, g.deployment.lat_deg] : null,
        recover: track.length && g ? [g.recovery.lon_deg, g.recovery.lat_deg] : null,
      });
    });
  }

  /** The runs the view draws: the current runs, or the session's last runs over this build. */
  function runs() {
    if (value("view3d-compare") === "history" && state.built) {
      const digest = state.built.summary.digest;
      const same = history.filter((h) => h.digest === digest).flatMap((h) => h.runs);
      if (same.length) return same;
    }
    return current();
  }

  /** Keeps the run just shown (its plans, tracks and observations) for comparison. */
  function keepRun(/** @type {string} */ label) {
    if (!state.built) return;
    history.push({ digest: state.built.summary.digest, runs: current().map((r) => ({ ...r, label: `${label} / ${r.label.split(" / ").pop()}` })) });
    if (history.length > HISTORY) history.shift();
    // The curtain follows the new track; it updates the view when it has its values.
    curtain();
  }

  async function legend() {
    if (!client) return;
    const l = await client.request("legend");
    if (!l) return;
    span = l.time_span_s;
    $("view3d-legend").innerHTML = `${esc(l.label)}: ${l.min.toFixed(0)} to ${l.max.toFixed(0)} (cmocean ${esc(l.colormap)}) ·
      scale bar ${l.scale_m >= 1000 ? `${l.scale_m / 1000} km` : `${l.scale_m} m`}`;
    input("view3d-time").disabled = !span;
  }

  /**
   * The last science slice (Science tab) or reference (Validate tab, after scoring), draped
   * on the seabed unless the user chose otherwise.
   * @param {import("./types.js").Slice} sl
   */
  function showSlice(sl) {
    if (sl.kind === "currents") {
      const c = sl.value;
      const vectors = c.lon.map((lon, k) => [lon, c.lat[k], c.u[k], c.v[k]]).filter((v) => v[2] != null && v[3] != null);
      layers.currents = { digest: state.built?.summary.digest, slice: { t_s: sl.t_s, depth_m: sl.depth_m, vectors: /** @type {number[][]} */ (vectors) } };
    } else {
      const f = sl.value, d = f.domain, dlon = (d.east_deg - d.west_deg) / f.n, dlat = (d.north_deg - d.south_deg) / f.n;
      const grid = { lon0_deg: d.west_deg + dlon / 2, lat0_deg: d.south_deg + dlat / 2, dlon_deg: dlon, dlat_deg: dlat, nx: f.n, ny: f.n };
      layers.field = { digest: state.built?.summary.digest, meta: { role: sl.role, label: sl.label, grid, depth_m: sl.depth_m, t_s: sl.t_s }, values: toFloats(f.values) };
      if (settings.field_mode === "off") {
        settings.field_mode = "drape";
        field("view3d-field").value = "drape";
      }
    }
    update();
  }

  /**
   * The curtain: the chosen planner-visible role sampled along the first glider's executed
   * track (at most 150 columns) from the surface to its deepest point (21 rows).
   */
  async function curtain() {
    const role = value("view3d-curtain");
    const id = state.plan?.plan.plans[0]?.glider_id;
    const track = (state.track || []).filter((s) => s.glider_id === id);
    if (role === "off" || track.length < 2) {
      layers.curtain = null;
      $("view3d-curtain-info").textContent = "";
      return update();
    }
    const stride = Math.ceil(track.length / 150);
    const cols = track.filter((_, k) => k % stride === 0).map((s) => [Number(s.t_s), Number(s.lon_deg), Number(s.lat_deg)]);
    const deepest = Math.max(10, ...track.map((s) => Number(s.depth_m)));
    const depths_m = Array.from({ length: 21 }, (_, k) => (deepest * k) / 20);
    try {
      const got = await store.client.request("scienceCurtain", { spec: store.specText(), role, path: cols, depths_m });
      layers.curtain = {
        digest: state.built?.summary.digest,
        meta: { label: `${role.replace("_", " ")} along the track`, path: cols.map((c) => [c[1], c[2]]), depths_m },
        values: toFloats(got.values),
      };
      const defined = got.values.filter((v) => v != null).length;
      $("view3d-curtain-info").textContent = `${cols.length} columns × ${depths_m.length} depths to ${deepest.toFixed(0)} m, ${defined} values defined`;
    } catch (e) {
      $("view3d-error").textContent = `No curtain: ${message(e)}`;
      layers.curtain = null;
    }
    return update();
  }

  /** Sends the current grid, plans, track and slices to the view (the grid only when it changed). */
  async function update() {
    if (!client || !state.built) return;
    const built = state.built, digest = built.summary.digest;
    // A slice of another build would sit on the wrong window: drop it.
    for (const k of /** @type {const} */ (["field", "currents", "curtain"])) if (layers[k] && layers[k].digest !== digest) layers[k] = null;
    try {
      if (shownDigest !== digest) {
        await client.request("terrain", { grid: gridOf(built.grid), depths: new Float32Array(built.depths) });
        shownDigest = digest;
        sent = {};
      }
      const shown = runs();
      await client.request("runs", { runs: shown });
      $("view3d-runs").textContent = `${shown.length} glider run${shown.length === 1 ? "" : "s"} drawn`;
      const unsent = (/** @type {keyof typeof layers} */ k) => {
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
      $("view3d-error").textContent = `The 3D view could not show this: ${message(e)}`;
    }
  }

  async function open() {
    const choice = value("view3d-backend");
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
    // The view opens where it can be seen, not below the fold.
    canvas.scrollIntoView({ block: "nearest" });
    const c = new ViewClient();
    client = c;
    shownDigest = null;
    sent = {};
    $("view3d-status").textContent = "starting the 3D view…";
    try {
      const info = await c.open(canvas, backend);
      $("view3d-status").textContent = `${backend === "webgpu" ? "WebGPU" : "WebGL2"}: ${info.adapter}`;
      $("view3d-controls").hidden = false;
      await c.request("settings", { settings });
      await update();
      bindPointer(c, canvas);
    } catch (e) {
      $("view3d-status").textContent = "";
      $("view3d-error").textContent = `The 3D view could not start on ${backend}: ${message(e)}`;
    }
  }

  async function setting(/** @type {string} */ key, /** @type {unknown} */ v) {
    settings[key] = v;
    if (!client) return;
    try {
      await client.request("settings", { settings });
      await legend();
    } catch (e) {
      $("view3d-error").textContent = `Not applied: ${message(e)}`;
    }
  }

  /** Plays the tracks back over 10 s, or stops. */
  function play() {
    const slider = input("view3d-time");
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

  $("view3d-open").addEventListener("click", open);
  for (const name of ["top", "oblique", "along", "reset"]) {
    $(`view3d-${name}`).addEventListener("click", () => client?.request("preset", { name }).then(legend));
  }
  $("view3d-exaggeration").addEventListener("input", () => {
    $("view3d-exaggeration-value").textContent = `${value("view3d-exaggeration")}×`;
    setting("exaggeration", Number(value("view3d-exaggeration")));
  });
  $("view3d-colormap").addEventListener("change", () => setting("terrain_colormap", value("view3d-colormap")));
  $("view3d-contours").addEventListener("change", () => setting("contour_interval_m", Number(value("view3d-contours"))));
  $("view3d-track").addEventListener("change", () => setting("track_colour", value("view3d-track")));
  $("view3d-field").addEventListener("change", () => setting("field_mode", value("view3d-field")));
  $("view3d-compare").addEventListener("change", () => update());
  $("view3d-curtain").addEventListener("change", curtain);
  $("view3d-play").addEventListener("click", play);
  $("view3d-time").addEventListener("input", () => {
    const f = Number(value("view3d-time")) / 1000;
    setting("time_s", span && f < 1 ? span[0] + f * (span[1] - span[0]) : null);
  });
  store.subscribe((change, st) => {
    if (change === "spec") update();
    if (change === "run" && st.session?.last) keepRun(st.session.last.label);
    if (change === "slice" && st.slice) showSlice(st.slice);
  });
}

/** Drags orbit (shift or right button: pan), the wheel zooms, hovering picks. */
function bindPointer(/** @type {ViewClient} */ client, /** @type {HTMLCanvasElement} */ canvas) {
  /** @type {{x: number, y: number, pan: boolean} | null} */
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
