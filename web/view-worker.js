// The Mission View worker: owns the OffscreenCanvas and the glider_view wasm module
// (pkg-view/, loaded only when a view is first shown). Protocol: the page posts
// {id, type, ...}; the worker answers {id, ok, value} or {id, ok: false, error}.
// Frames are drawn on demand; messages that arrive together share one frame.
import init, { WebView } from "./pkg-view/glider_view.js";

/** @type {WebView | null} */
let view = null;
let pending = false;
/** @type {Record<string, unknown> | null} the last frame's counts, or why it was not drawn */
let lastStats = null;

/** The view, once `init` has made it. */
function theView() {
  if (!view) throw new Error("the view is not open yet");
  return view;
}

/** Why a message failed, as the page shows it (wasm errors are Errors, others as they are). */
const message = (/** @type {any} */ err) => String(err?.message ?? err);

function frame() {
  pending = false;
  if (!view) return;
  const t0 = performance.now();
  try {
    lastStats = { ...JSON.parse(view.render()), frame_ms: performance.now() - t0 };
  } catch (err) {
    // No scene yet, or a lost canvas: report it with the next draw, never as an uncaught error.
    lastStats = { error: message(err) };
  }
}

function schedule() {
  if (pending) return;
  pending = true;
  // A task, not requestAnimationFrame: headless Chromium does not tick a worker's
  // animation frames for a canvas it is not compositing.
  setTimeout(frame, 0);
}

/**
 * Every message's fields, by name (each handler reads its own).
 * @typedef {{canvas: OffscreenCanvas, backend: string, grid: object, depths: Float32Array, meta?: object,
 *   values?: Float32Array, slice?: object | null, runs: object[], observed?: string, name: string, settings: object, width: number,
 *   height: number, dh: number, de: number, dx: number, dy: number, factor: number, x: number, y: number,
 *   frames: number, orbit: boolean}} Args
 */

/** @type {Record<string, (args: Args) => unknown>} */
const handlers = {
  async init({ canvas, backend }) {
    await init();
    view = await WebView.create(canvas, backend);
    return { adapter: view.adapter(), backend };
  },
  terrain({ grid, depths }) { theView().set_terrain(JSON.stringify(grid), depths); },
  field({ meta, values }) { theView().set_field(meta ? JSON.stringify(meta) : undefined, values || new Float32Array(0)); },
  curtain({ meta, values }) { theView().set_curtain(meta ? JSON.stringify(meta) : undefined, values || new Float32Array(0)); },
  currents({ slice }) { theView().set_currents(JSON.stringify(slice ?? null)); },
  runs({ runs, observed }) { theView().set_runs(JSON.stringify(runs), observed); },
  fixture({ name }) { theView().load_fixture(name); },
  settings({ settings }) { theView().set_settings(JSON.stringify(settings)); },
  resize({ width, height }) { theView().resize(width, height); },
  orbit({ dh, de }) { theView().orbit(dh, de); },
  pan({ dx, dy }) { theView().pan(dx, dy); },
  zoom({ factor }) { theView().zoom(factor); },
  preset({ name }) { theView().preset(name); },
  pick({ x, y }) { return JSON.parse(theView().pick(x, y)); },
  legend() { return JSON.parse(theView().legend()); },
  camera() { return JSON.parse(theView().camera()); },
  // Draws now (not at the next animation frame) and reports the frame's counts.
  draw() { frame(); return lastStats; },
  // Frame time: `frames` frames, each orbiting a little so tile selection reruns and each
  // timed until the GPU reports the frame finished (submitting alone returns at once).
  async bench({ frames, orbit }) {
    const view = theView();
    /** @type {number[]} */
    const times = [], submits = [];
    let stats = null;
    for (let k = 0; k < frames; k++) {
      if (orbit) view.orbit(0.02, 0);
      const t0 = performance.now();
      stats = JSON.parse(view.render());
      submits.push(performance.now() - t0);
      view.request_done();
      while (!view.work_done()) await new Promise((r) => setTimeout(r, 0));
      times.push(performance.now() - t0);
    }
    const median = (/** @type {number[]} */ v) => v.sort((a, b) => a - b)[Math.floor(v.length / 2)];
    return { ...stats, frame_median_ms: median(times), submit_median_ms: median(submits), frames };
  },
};

self.onmessage = async (e) => {
  const { id, type, ...args } = e.data;
  try {
    const value = await handlers[type](args);
    if (!["pick", "legend", "camera", "draw", "bench"].includes(type)) schedule();
    self.postMessage({ id, ok: true, value });
  } catch (err) {
    self.postMessage({ id, ok: false, error: message(err) });
  }
};
