// The Mission View worker: owns the OffscreenCanvas and the glider_view wasm module
// (pkg-view/, loaded only when a view is first shown). Protocol: the page posts
// {id, type, ...}; the worker answers {id, ok, value} or {id, ok: false, error}.
// Frames are drawn on demand; messages that arrive together share one frame.
import init, { WebView } from "./pkg-view/glider_view.js";

let view = null;
let pending = false;
let lastStats = null;

function frame() {
  pending = false;
  if (!view) return;
  const t0 = performance.now();
  try {
    lastStats = JSON.parse(view.render());
    lastStats.frame_ms = performance.now() - t0;
  } catch (err) {
    // No scene yet, or a lost canvas: report it with the next draw, never as an uncaught error.
    lastStats = { error: String(err?.message ?? err) };
  }
}

function schedule() {
  if (pending) return;
  pending = true;
  // A task, not requestAnimationFrame: headless Chromium does not tick a worker's
  // animation frames for a canvas it is not compositing.
  setTimeout(frame, 0);
}

const handlers = {
  async init({ canvas, backend }) {
    await init();
    view = await WebView.create(canvas, backend);
    return { adapter: view.adapter(), backend };
  },
  terrain({ grid, depths }) { view.set_terrain(JSON.stringify(grid), depths); },
  field({ meta, values }) { view.set_field(meta ? JSON.stringify(meta) : undefined, values || new Float32Array(0)); },
  curtain({ meta, values }) { view.set_curtain(meta ? JSON.stringify(meta) : undefined, values || new Float32Array(0)); },
  currents({ slice }) { view.set_currents(JSON.stringify(slice ?? null)); },
  runs({ runs }) { view.set_runs(JSON.stringify(runs)); },
  fixture({ name }) { view.load_fixture(name); },
  settings({ settings }) { view.set_settings(JSON.stringify(settings)); },
  resize({ width, height }) { view.resize(width, height); },
  orbit({ dh, de }) { view.orbit(dh, de); },
  pan({ dx, dy }) { view.pan(dx, dy); },
  zoom({ factor }) { view.zoom(factor); },
  preset({ name }) { view.preset(name); },
  pick({ x, y }) { return JSON.parse(view.pick(x, y)); },
  legend() { return JSON.parse(view.legend()); },
  // Draws now (not at the next animation frame) and reports the frame's counts.
  draw() { frame(); return lastStats; },
  // Frame time: `frames` frames, each orbiting a little so tile selection reruns and each
  // timed until the GPU reports the frame finished (submitting alone returns at once).
  async bench({ frames, orbit }) {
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
    const median = (v) => v.sort((a, b) => a - b)[Math.floor(v.length / 2)];
    return { ...stats, frame_median_ms: median(times), submit_median_ms: median(submits), frames };
  },
};

self.onmessage = async (e) => {
  const { id, type, ...args } = e.data;
  try {
    const value = await handlers[type](args);
    if (!["pick", "legend", "draw", "bench"].includes(type)) schedule();
    self.postMessage({ id, ok: true, value });
  } catch (err) {
    self.postMessage({ id, ok: false, error: String(err?.message ?? err) });
  }
};
