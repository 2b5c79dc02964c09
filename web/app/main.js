// The composition root of the guided page: `main(client)`, called by boot.js (the entry,
// which starts the science worker before the page's modules load) with the science
// worker's client, creates the files worker's client and the session store, the map, binds
// the frame (header, tab strip, card), the map layers, the tabs (environment.js 1–3,
// task.js 4–6, results.js and robust.js 7–8) and the 3D view to the store, and the independent "Inspect
// files" tab (files.js) and the Validate tab's field audit (fieldaudit.js), which like the
// tabs' file drops use the files worker, started on first use, then starts the page —
// restores the saved session or opens a shared link, builds it (or the default when it no
// longer builds), and loads the coastline and the offline cache once the page is usable.
import { $, say } from "./dom.js";
import { addPolygon, bindEnvironment, setWindow } from "./environment.js";
import { bindFieldAudit } from "./fieldaudit.js";
import { bindFiles } from "./files.js";
import { bindFrame, status } from "./frame.js";
import { bindGallery } from "./gallery.js";
import { bindGlossary } from "./glossary.js";
import { bindLessons } from "./lessonpanel.js";
import { MissionMap } from "./map.js";
import { bindMapLayers } from "./maplayers.js";
import { loadSession, saveSession } from "./persist.js";
import { FILES_WORKER, SCIENCE_WORKER, WorkerClient, runPool } from "./protocol.js";
import { bindResults } from "./results.js";
import { bindRobust } from "./robust.js";
import { specFromHash } from "./share.js";
import { createStore } from "./store.js";
import { bindTask, setWaypoints } from "./task.js";
import { pointerText } from "./readout.js";
import { bindView } from "./view.js";
import { bindPlanTrack, predicted } from "./plantrack.js";

/**
 * Builds and starts the page around the science worker's client.
 * @param {WorkerClient} client
 */
export function main(client) {
  // The files worker (every file read: drops, imports, Inspect, the field audit) starts the
  // first time a file is read, so its readers' wasm never loads with the page.
  const files = new WorkerClient(FILES_WORKER, { name: "files", lazy: true });
  const store = createStore({ client, files, save: saveSession });
  const canvas = $("map");
  if (!(canvas instanceof HTMLCanvasElement)) throw new Error("#map is not a canvas");
  const map = new MissionMap(canvas, {
    onStatus: (lon, lat) => say("map-status", pointerText(store.state, lon, lat)),
    onWindow: (box) => setWindow(store, box),
    onPolygon: (pts) => addPolygon(store, pts),
    onWaypoints: (wps, how) => setWaypoints(store, map, wps, how),
    onPredict: (at) => predicted(map, at),
  });

  function bind() {
    // The page's forms only hold controls: Enter in a field never submits (and reloads) the page.
    // Done here, not with onsubmit attributes, which the Content-Security-Policy forbids.
    document.addEventListener("submit", (e) => e.preventDefault());
    bindFrame(store);
    bindMapLayers(store, map);
    bindEnvironment(store);
    bindTask(store, map, (specs, size, onProgress) => runPool(SCIENCE_WORKER, specs, size, onProgress));
    bindResults(store, map);
    bindRobust(store, SCIENCE_WORKER);
    bindPlanTrack(store, map);
    bindGlossary();
    bindGallery(store, map);
    bindView(store);
    bindFiles(files);
    bindFieldAudit(files);
    bindLessons(store);
    $("map-in").addEventListener("click", () => map.zoomBy(0.8));
    $("map-out").addEventListener("click", () => map.zoomBy(1.25));
    $("map-view").addEventListener("click", () => {
      const whole = map.view === "window";
      map.setView(whole ? "region" : "window");
      $("map-view").textContent = whole ? "Zoom to the mission window" : "Show the whole Gulf";
    });
    window.addEventListener("error", (e) => status(`Unexpected error: ${e.message}`, true));
  }

  async function loadCoast() {
    try {
      /** @type {{features: {geometry: {type: string, coordinates: any}}[]}} */
      const gj = await (await fetch(new URL("../data/gulf_gshhg_h.geojson", import.meta.url))).json();
      map.layers.coast = gj.features.flatMap((f) => (f.geometry.type === "MultiLineString" ? f.geometry.coordinates : [f.geometry.coordinates]));
      map.draw();
    } catch (e) {
      status(`The coastline could not be loaded (${e instanceof Error ? e.message : e}); the relief still shows the shore.`, true);
    }
  }

  async function defaultSpec() {
    return JSON.parse(await client.request("defaultSpec", { base: "csf", dive: "fixed" }));
  }

  async function start() {
    // Asked for before binding, so the worker's answers, the default spec (which builds the
    // CSF base) and the saved session's read from IndexedDB overlap the binding and each other.
    const asked = { hello: client.request("hello"), spec: defaultSpec(), saved: loadSession() };
    asked.spec.catch(() => {});
    // A first visit opens the default experiment: the worker builds its episode while the
    // page binds, so the first commit finds it built (`prepare`).
    Promise.all([asked.spec, asked.saved]).then(([first, saved]) => {
      if (!saved && !location.hash) client.request("prepare", { spec: JSON.stringify(first) }).catch(() => {});
    }, () => {});
    bind();
    const hello = await asked.hello;
    performance.mark("worker-ready");
    map.layers.relief = { geometry: hello.relief.geometry, values: hello.relief.depths, stamp: "etopo5" };
    store.set({ hello });
    const saved = await asked.saved;
    performance.mark("session-loaded");
    let spec = saved?.spec ?? null, note = saved ? "Your saved session was restored." : "";
    try {
      const shared = await specFromHash(location.hash);
      if (shared) { spec = JSON.parse(shared); note = "Opened the experiment from the shared link."; }
    } catch (e) {
      note = e instanceof Error ? e.message : String(e);
    }
    history.replaceState(null, "", location.pathname + location.search);
    store.set({ session: { version: 1, kept: [], runs: [], compare: null, ...(saved || {}), spec: spec ?? await asked.spec } });
    const first = await store.commit(() => {}, "session");
    if (!first.ok) {
      say("bathymetry-error", first.message);
      note = `The restored experiment could not be built (${first.message}); starting from the default.`;
      const session = store.state.session;
      if (session) session.spec = await defaultSpec();
      await store.commit(() => {}, "session");
    }
    performance.mark("experiment-built");
    store.changed("restored");
    status(`Ready. ${note}`);
    performance.mark("ready");
    document.body.dataset.ready = "true";
    // The coastline (630 KB of GeoJSON) and the offline cache (the whole site again) are
    // fetched once the page is usable, so they do not slow its start.
    loadCoast();
    navigator.serviceWorker?.register(new URL("../sw.js", import.meta.url)).catch(() => {});
  }

  // A handle for the browser tests and the devtools console; nothing in the page reads it.
  Object.assign(window, { gliderRange: { state: store.state, store, map, client } });

  start().catch((e) => status(`The page could not start: ${e instanceof Error ? e.message : e}`, true));
}
