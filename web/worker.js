// The science worker: loads the wasm core and runs missions off the main thread.
import init, { WebEpisode, builtin_episodes, planner_ids, verifyBundle } from "./pkg/glider_web.js";

let episode = null;

function ready() {
  postMessage({
    type: "ready",
    id: episode.id(),
    title: episode.title(),
    preflight: JSON.parse(episode.preflight("fixed")),
    episodes: builtin_episodes(),
    planners: planner_ids(),
  });
}

async function start() {
  await init();
  episode = WebEpisode.builtin();
  ready();
}

onmessage = (event) => {
  const msg = event.data;
  if (msg.type === "episode") {
    try {
      const next = WebEpisode.named(msg.id);
      if (episode) episode.free();
      episode = next;
      ready();
    } catch (e) {
      postMessage({ type: "error", message: String(e && e.message ? e.message : e) });
    }
    return;
  }
  if (msg.type === "verify-bundle") {
    try {
      const bytes = new Uint8Array(new FileReaderSync().readAsArrayBuffer(msg.file));
      postMessage({ type: "bundle-verified", name: msg.file.name, summary: JSON.parse(verifyBundle(msg.file.name, bytes)) });
    } catch (e) {
      postMessage({ type: "bundle-error", message: String(e && e.message ? e.message : e) });
    }
    return;
  }
  if (msg.type !== "run") return;
  try {
    const t0 = performance.now();
    const result = episode.run(msg.planner, msg.seed, msg.dive);
    const elapsedMs = performance.now() - t0;
    const files = {};
    for (const name of result.file_names()) files[name] = result.file(name);
    const bundle = episode.bundle(result);
    postMessage({
      bundle,
      bundleName: `${episode.id()}-${msg.planner}-seed${msg.seed}-${msg.dive}.zip`,
      type: "result",
      fingerprint: result.fingerprint(),
      metrics: JSON.parse(result.metrics()),
      preflight: JSON.parse(episode.preflight(msg.dive)),
      files,
      elapsedMs,
    });
    result.free();
  } catch (e) {
    postMessage({ type: "error", message: String(e && e.message ? e.message : e) });
  }
};

start().catch((e) => postMessage({ type: "error", message: `the science core did not start: ${e}` }));
