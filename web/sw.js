// Offline use: the first visit caches the site (same-origin GETs, wasm included) under a
// name that changes with each build, so a new build replaces the old cache; later visits
// are served from the cache first and work without a network.
const CACHE = "glider-range-__BUILD__";
// Every page module (app/*.js): scripts/build-web.sh writes their names in place of the
// marker, so a module added or renamed cannot be missing offline.
const APP_MODULES = ["__APP_MODULES__"];
// The lesson files (web/lessons/*.json), written in by build-web.sh the same way.
const LESSONS = ["__LESSONS__"];
// The Mission View's worker and wasm are cached at install too (not only once a view was
// shown), so the 3D view opens offline after the first visit.
const SHELL = [
  "./", "index.html", "style.css", ...APP_MODULES, ...LESSONS, "science-worker.js", "files-worker.js", "pkg/glider_web.js",
  "pkg/glider_web_bg.wasm", "pkg-files/glider_web_files.js", "pkg-files/glider_web_files_bg.wasm", "sandbox.js", "vendor/uPlot.esm.js", "vendor/uPlot.min.css", "data/gulf_gshhg_h.geojson",
  "view-worker.js", "pkg-view/glider_view.js", "pkg-view/glider_view_bg.wasm",
  "examples/planners/lawnmower.mjs", "examples/planners/greedy_uncertainty.py",
];
const sw = /** @type {ServiceWorkerScope} */ (/** @type {unknown} */ (self));

// Pyodide's files (web/dist/pyodide/, written in by build-web.sh), for Python planners in
// the sandbox: cached at install too, so a Python planner runs offline after the first
// visit, but a failure to fetch them (12 MB) does not keep the rest of the site offline.
const PYODIDE = ["__PYODIDE__"];

sw.addEventListener("install", (e) => {
  e.waitUntil(caches.open(CACHE)
    .then((c) => Promise.all([c.addAll(SHELL), c.addAll(PYODIDE).catch(() => undefined)]))
    .then(() => sw.skipWaiting()));
});

sw.addEventListener("activate", (e) => {
  e.waitUntil(caches.keys()
    .then((keys) => Promise.all(keys.filter((k) => k.startsWith("glider-range-") && k !== CACHE).map((k) => caches.delete(k))))
    .then(() => sw.clients.claim()));
});

sw.addEventListener("fetch", (e) => {
  const req = e.request;
  // Range requests (COG windows) and other origins go to the network untouched.
  if (req.method !== "GET" || req.headers.has("range") || new URL(req.url).origin !== location.origin) return;
  e.respondWith(caches.open(CACHE).then(async (c) => {
    const hit = await c.match(req, { ignoreSearch: true });
    if (hit) return hit;
    const res = await fetch(req);
    if (res.ok && res.status === 200) c.put(req, res.clone());
    return res;
  }));
});
