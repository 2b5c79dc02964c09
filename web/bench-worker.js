// One worker of the benchmark pool: builds the built-in episodes once (from the embedded
// relief), then runs the slices of the 54-mission matrix it is given.
import init, { WebBenchmark } from "./pkg/glider_web.js";

const ready = init().then(() => new WebBenchmark());

onmessage = async (event) => {
  const bench = await ready;
  const { start, end } = event.data;
  if (start === undefined) {
    postMessage({ type: "ready", missions: bench.mission_count() });
    return;
  }
  try {
    const t0 = performance.now();
    postMessage({ type: "done", start, lines: bench.run_range(start, end), ms: performance.now() - t0 });
  } catch (e) {
    postMessage({ type: "error", message: String(/** @type {any} */ (e)?.message || e) });
  }
};
