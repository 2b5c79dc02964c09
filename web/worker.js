// The science worker: loads the wasm core and runs missions off the main thread.
import init, { WebEpisode, builtin_episodes, planner_ids } from "./pkg/glider_web.js";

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
  if (msg.type !== "run") return;
  try {
    const t0 = performance.now();
    const result = episode.run(msg.planner, msg.seed, msg.dive);
    const elapsedMs = performance.now() - t0;
    const files = {};
    for (const name of result.file_names()) files[name] = result.file(name);
    postMessage({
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
