// The 3D Mission View beside the map: glider_view in its own worker (view-worker.js) on an
// OffscreenCanvas, WebGPU where the browser has it, else WebGL2. It is opened on demand so
// the page's start-up never loads wgpu. It shows the built mission grid, the plans, the last
// run's (or the last three runs') executed tracks and observations, and the slices and
// curtain the tabs asked for, following the store; its settings are display only and are
// not saved in the experiment. Under the canvas, the key (`keyHtml`) says what each colour
// and mark means, with numbers; the camera preset the view is at is the pressed button.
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

/** The camera presets, as the buttons' ids name them (`view3d-<name>`). */
const PRESETS = ["mission", "top", "oblique", "side", "along"];

function gridOf(/** @type {Geometry} */ g) {
  return { lon0_deg: g.lon.start, lat0_deg: g.lat.start, dlon_deg: g.lon.step, dlat_deg: g.lat.step, nx: g.lon.len, ny: g.lat.len };
}

const toFloats = (/** @type {(number | null)[]} */ v) => Float32Array.from(v, (x) => (x == null ? NaN : x));
const message = (/** @type {unknown} */ e) => (e instanceof Error ? e.message : String(e));

// ---- The key under the canvas ----
// One colour bar per colour-coded layer that shows (title with its unit, a gradient of the
// colour table the view draws with, the "nice" tick values glider_view::legend placed along
// it), one line per run (its dashed plan line and its track's ribbon in the colours the view
// draws them, labelled as the Validate tab names the run), the markers, and the scale bar at
// the frame's scale. Built from the view worker's `legend` reply alone.

/**
 * The view worker's `legend` reply (glider_view's `WebView::legend`).
 * @typedef {{value: number, label: string, at: number}} Tick
 * @typedef {{layer: string, title: string, colormap: string, lo: number, hi: number, ticks: Tick[], stops: string[]}} Bar
 * @typedef {{label: string, colour: string}} RunKey
 * @typedef {{bars: Bar[], runs: RunKey[], track_colour: "depth" | "time" | "run", land: boolean, scale_m: number,
 *   scale_px: number, frame: [number, number], preset: string | null, time_span_s: [number, number] | null}} Legend
 */

/** A CSS gradient through `stops`, left to right. */
const gradient = (/** @type {string[]} */ stops) => `linear-gradient(90deg, ${stops.join(", ")})`;

/** A length as the scale bar says it: "500 m", "2 km". */
const metres = (/** @type {number} */ m) => (m >= 1000 ? `${m / 1000} km` : `${m} m`);

/**
 * One colour bar: its title, the ramp, and each tick's mark and label at its place along
 * the ramp. Labels are centred on their marks, except near the ends, where they are
 * aligned to stay inside the bar.
 */
function bar(/** @type {Bar} */ b) {
  const ticks = b.ticks.map((t) => {
    const at = `${(t.at * 100).toFixed(2)}%`;
    const shift = t.at < 0.06 ? "0%" : t.at > 0.94 ? "-100%" : "-50%";
    return `<i style="left:${at}"></i><span style="left:${at};transform:translateX(${shift})">${esc(t.label)}</span>`;
  }).join("");
  return `<div class="view3d-bar" data-layer="${esc(b.layer)}"><div class="view3d-bar-title">${esc(b.title)}</div>
    <div class="view3d-ramp" style="background:${gradient(b.stops)}" title="cmocean ${esc(b.colormap)}, ${esc(String(b.lo))} to ${esc(String(b.hi))}"></div>
    <div class="view3d-ticks">${ticks}</div></div>`;
}

/**
 * The key's HTML for `l`. `shown` says what the page asked the view to draw (plans,
 * observations, the glider at the playback time); `cssScale` is the canvas's displayed
 * width over its width in pixels, for the scale bar.
 * @param {Legend} l
 * @param {{plans: boolean, observations: boolean, playback: boolean, cssScale: number}} shown
 */
function keyHtml(l, shown) {
  const track = l.bars.find((b) => b.layer === "track");
  const ribbon = (/** @type {RunKey} */ r) => (l.track_colour === "run" || !track ? r.colour : gradient(track.stops));
  const what = l.track_colour === "run" ? "coloured by run"
    : `coloured by ${l.track_colour === "depth" ? "glider depth" : "mission time"} (bar above)`;
  const runs = l.runs.map((r) => `<li>${shown.plans ? `<span class="sw view3d-sw-plan" style="--run:${r.colour}"></span>plan and ` : ""}`
    + `<span class="sw view3d-sw-track" style="background:${ribbon(r)}"></span>executed track of <b>${esc(r.label)}</b></li>`).join("");
  const marks = [
    `<span class="sw view3d-sw-mark" style="background:#1ad94d"></span>deployment`,
    `<span class="sw view3d-sw-mark" style="background:#f23333"></span>recovery`,
    shown.plans ? `<span class="sw view3d-sw-ring"></span>waypoint, with its acceptance circle` : "",
    shown.observations ? `<span class="sw view3d-sw-dot"></span>observation (colour: the observed-value bar)` : "",
    shown.playback ? `<span class="sw view3d-sw-now"></span>each glider at the playback time` : "",
    l.land ? `<span class="sw sw-land"></span>land` : "",
  ].filter(Boolean).map((m) => `<li>${m}</li>`).join("");
  const scale = Math.max(1, l.scale_px * shown.cssScale);
  return `<div class="view3d-bars">${l.bars.map(bar).join("")}</div>
    <ul class="legend view3d-runs">${runs || "<li>No plan or run yet.</li>"}</ul>
    <p class="view3d-track-note">Tracks are ${what}; each plan is a dashed line at the sea surface, in its run's colour.</p>
    <ul class="legend view3d-marks">${marks}
      <li><span class="view3d-scale" style="width:${scale.toFixed(0)}px"></span>${metres(l.scale_m)} at the centre of the view</li></ul>`;
}

// ---- The view ----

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
  // The page's display defaults (glider_view's, but the key is drawn here in HTML, not into
  // the frame); the controls are set from them below, so the two cannot disagree.
  /** @type {Record<string, unknown>} */
  const settings = { exaggeration: 10, terrain_colormap: "deep", contour_interval_m: 200, track_colour: "run", time_s: null,
    field_mode: "off", show_observations: false, frame_legend: false };
  field("view3d-exaggeration").value = String(settings.exaggeration);
  $("view3d-exaggeration-value").textContent = `${settings.exaggeration}×`;
  field("view3d-colormap").value = String(settings.terrain_colormap);
  field("view3d-contours").value = String(settings.contour_interval_m);
  field("view3d-track").value = String(settings.track_colour);
  field("view3d-field").value = String(settings.field_mode);
  input("view3d-observations").checked = Boolean(settings.show_observations);
  // Earlier runs of this session, each with the build it flew over, for "compare".
  /** @type {{digest: string, runs: ViewRun[]}[]} */
  const history = [];
  /** @type {ReturnType<typeof setInterval> | null} */
  let playing = null;

  /** "Run N: label" as the Validate tab's table numbers and names the session's runs. */
  function runName(/** @type {import("./types.js").RunRecord} */ r) {
    const n = state.session ? state.session.runs.indexOf(r) + 1 : 0;
    return n > 0 ? `Run ${n}: ${r.label}` : r.label;
  }

  /** Every glider's current plan, and the last run's track and observations. */
  function current() {
    const plan = state.plan, session = state.session;
    if (!plan || !session) return [];
    const fleet = session.spec.mission.fleet;
    const ran = Boolean(session.last && state.track && state.track.length);
    const several = plan.plan.plans.length > 1;
    return plan.plan.plans.map((p, k) => {
      const id = p.glider_id;
      const track = (state.track || []).filter((s) => s.glider_id === id).map((s) => [Number(s.t_s), Number(s.lon_deg), Number(s.lat_deg), Number(s.depth_m)]);
      const obs = (state.observations || []).filter((o) => o.glider_id === id && o.qc_flag === "1" && o.value !== "")
        .map((o) => [Number(o.t_s), Number(o.lon_deg), Number(o.lat_deg), Number(o.depth_m), Number(o.value)]);
      const g = fleet[k];
      const glider = several ? ` / ${id}` : "";
      return /** @type {ViewRun} */ ({
        label: ran && session.last ? `${runName(session.last)}${glider}` : `${plan.planner.id} plan, not run yet${glider}`,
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
  function keepRun() {
    if (!state.built) return;
    history.push({ digest: state.built.summary.digest, runs: current() });
    if (history.length > HISTORY) history.shift();
    // The curtain follows the new track; it updates the view when it has its values.
    curtain();
  }

  /** Redraws the key and presses the button of the preset the camera is at (none once moved). */
  async function legend() {
    if (!client) return;
    /** @type {Legend | null} */
    const l = await client.request("legend");
    if (!l) return;
    span = l.time_span_s;
    const canvas = document.getElementById("view3d-canvas");
    const cssScale = canvas && canvas.clientWidth ? canvas.clientWidth / l.frame[0] : 1;
    $("view3d-key").innerHTML = keyHtml(l, {
      plans: settings.show_plan !== false, observations: Boolean(settings.show_observations), playback: settings.time_s != null, cssScale,
    });
    for (const name of PRESETS) $(`view3d-${name}`).setAttribute("aria-pressed", String(l.preset === name));
    input("view3d-time").disabled = !span;
  }

  // Orbit, pan and zoom come many times a second: the key (scale bar, pressed preset)
  // follows 150 ms after the first of them, one refresh at a time.
  let keyPending = false;
  function legendSoon() {
    if (keyPending) return;
    keyPending = true;
    setTimeout(() => { keyPending = false; legend().catch(() => {}); }, 150);
  }

  /** The unit of a role's values, for the key: the sampling value is a 0–1 score. */
  function unitOf(/** @type {string} */ role) {
    return role === "sampling_value" ? "0–1" : state.built?.summary.science.units || "no unit";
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
      layers.field = { digest: state.built?.summary.digest, meta: { role: sl.role, label: `${sl.label} at ${sl.depth_m} m (${unitOf(sl.role)})`, grid, depth_m: sl.depth_m, t_s: sl.t_s }, values: toFloats(f.values) };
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
        meta: { label: `${role.replace("_", " ")} along the track (${unitOf(role)})`, path: cols.map((c) => [c[1], c[2]]), depths_m },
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
      const science = built.summary.science;
      await client.request("runs", { runs: shown, observed: `observed ${science.variable} (${science.units || "no unit"})` });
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
    canvas.setAttribute("aria-label", "3D Mission View: seabed, plan, executed track and observations; its key follows");
    const key = document.createElement("div");
    key.id = "view3d-key";
    key.setAttribute("aria-label", "Key to the 3D view");
    $("view3d-holder").replaceChildren(canvas, key);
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
      bindPointer(c, canvas, legendSoon);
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
  for (const name of PRESETS) {
    $(`view3d-${name}`).addEventListener("click", () => client?.request("preset", { name }).then(legend));
  }
  input("view3d-observations").addEventListener("change", () => setting("show_observations", input("view3d-observations").checked));
  $("view3d-exaggeration").addEventListener("input", () => {
    $("view3d-exaggeration-value").textContent = `${value("view3d-exaggeration")}×`;
    setting("exaggeration", Number(value("view3d-exaggeration")));
  });
  $("view3d-colormap").addEventListener("change", () => setting("terrain_colormap", value("view3d-colormap")));
  $("view3d-contours").addEventListener("change", () => setting("contour_interval_m", Number(value("view3d-contours"))));
  $("view3d-track").addEventListener("change", () => setting("track_colour", value("view3d-track")));
  $("view3d-field").addEventListener("change", () => setting("field_mode", value("view3d-field")));
  $("view3d-compare").addEventListener("change", () => {
    // Runs drawn together are told apart by colour: switch the tracks to their run colours.
    if (value("view3d-compare") === "history" && settings.track_colour !== "run") {
      settings.track_colour = "run";
      field("view3d-track").value = "run";
    }
    update();
  });
  $("view3d-curtain").addEventListener("change", curtain);
  $("view3d-play").addEventListener("click", play);
  $("view3d-time").addEventListener("input", () => {
    const f = Number(value("view3d-time")) / 1000;
    setting("time_s", span && f < 1 ? span[0] + f * (span[1] - span[0]) : null);
  });
  store.subscribe((change, st) => {
    if (change === "spec") update();
    if (change === "run" && st.session?.last) keepRun();
    if (change === "slice" && st.slice) showSlice(st.slice);
  });
}

/**
 * Drags orbit (shift or right button: pan), the wheel zooms, hovering picks; `moved` is
 * told after each camera move (the key's scale bar and pressed preset follow).
 */
function bindPointer(/** @type {ViewClient} */ client, /** @type {HTMLCanvasElement} */ canvas, /** @type {() => void} */ moved) {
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
      if (drag.pan) client.request("pan", { dx: -dx / canvas.clientWidth, dy: dy / canvas.clientHeight }).then(moved);
      else client.request("orbit", { dh: dx * 0.01, de: dy * 0.01 }).then(moved);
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
  canvas.addEventListener("wheel", (e) => { e.preventDefault(); client.request("zoom", { factor: Math.exp(-e.deltaY * 0.0015) }).then(moved); }, { passive: false });
}
