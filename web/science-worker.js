// The science worker: the wasm core behind the page's small, versioned message protocol
// (app/serve.js). Dropped files are read by the files worker, not here: this worker's wasm
// carries no file reader (it answers `importContext`, what an import needs of a spec). The
// page cancels a long request by terminating this worker and starting a fresh one, the
// only way to stop synchronous wasm mid-step; nothing here holds state the page lacks.
import { PROTOCOL, message, progress, serve } from "./app/serve.js";
import init, { WebStudio, comparisonZip, current_generators, planners, science_generators, verifyBundle } from "./pkg/glider_web.js";

/** @typedef {import("./pkg/glider_web.js").WebExperiment} WebExperiment */
/** @typedef {import("./pkg/glider_web.js").WebResult} WebResult */
/** @typedef {{spec: string, file: File, kind: string, seed: number, base: string, dive: string | null, role: string,
 *   t_s: number, depth_m: number, n: number, forecast: boolean, path: number[][], depths_m: number[], specs: string[],
 *   a: {name: string, bytes: Uint8Array}, b: {name: string, bytes: Uint8Array},
 *   name: string, version: string, plans: string, code: string, answers: string,
 *   family: string, planners: string[], forecastError: number, rows: unknown[], baseline: string, resamples: number, bootstrapSeed: number,
 *   module?: WebAssembly.Module}} Args  every op's arguments, by name */

/** @type {WebStudio | null} */
let studio = null;
/** @type {[string, WebExperiment] | null} the last spec built, reused while it is unchanged */
let built = null;
/** @type {[string, WebResult] | null} the last single run, the proof of scoring for revealReference */
let scored = null;

/** The studio, once the wasm module is ready (every request waits for it). */
function core() {
  if (!studio) throw new Error("the science core is not loaded");
  return studio;
}

function episodeFor(/** @type {string} */ spec) {
  if (built && built[0] === spec) return built[1];
  const next = core().build(spec);
  if (built) built[1].free();
  built = [spec, next];
  return next;
}

/**
 * The answer to `build` (types.js `Built`).
 * @param {WebExperiment} b
 * @returns {import("./app/types.js").Built}
 */
function describe(b) {
  /** @type {import("./app/types.js").Built} */
  const out = { summary: JSON.parse(b.summary()), grid: JSON.parse(b.grid_geometry()), depths: b.depths(), classes: b.mask_classes() };
  try { out.preflight = JSON.parse(b.preflight()); } catch (e) { out.preflightError = message(e); }
  try { out.segments = JSON.parse(b.segments()); } catch (e) { out.segmentsError = message(e); }
  return out;
}

/**
 * Builds (or reuses), runs and exports one spec (types.js `RunValue`).
 * @param {number} id
 * @param {string} spec
 * @param {string} stage
 * @param {number} done
 * @param {number} total
 * @returns {import("./app/types.js").RunValue}
 */
function runOne(id, spec, stage, done, total, keep = false) {
  progress(id, `${stage}: building the episode`, done, total);
  const b = episodeFor(spec);
  progress(id, `${stage}: planning, flying, observing, scoring`, done, total);
  const t0 = performance.now();
  const result = b.run();
  const elapsedMs = performance.now() - t0;
  /** @type {Record<string, string>} */
  const files = {};
  for (const name of result.file_names()) files[name] = result.file(name);
  const bundle = b.bundle(result);
  const value = {
    fingerprint: result.fingerprint(),
    metrics: JSON.parse(result.metrics()),
    digest: b.digest(),
    files,
    bundle,
    elapsedMs,
  };
  if (keep) {
    if (scored) scored[1].free();
    scored = [spec, result];
  } else {
    result.free();
  }
  return value;
}

/** @type {Record<string, (args: Args, id: number) => unknown>} */
const OPS = {
  hello: () => ({
    protocol: PROTOCOL,
    planners: JSON.parse(planners()),
    scienceGenerators: JSON.parse(science_generators()),
    currentGenerators: JSON.parse(current_generators()),
    divePresets: JSON.parse(core().dive_presets()),
    slocumVehicle: JSON.parse(core().slocum_vehicle()),
    saturatedKernel: JSON.parse(core().saturated_kernel()),
    families: JSON.parse(core().families()),
    relief: { geometry: JSON.parse(core().relief_geometry()), depths: core().relief_depths() },
  }),
  defaultSpec: ({ base, dive }) => core().default_spec(base, dive ?? null),
  sciencePreset: ({ kind, spec, seed }) => core().science_preset(kind, spec, seed),
  currentPreset: ({ kind, spec }) => core().current_preset(kind, spec),
  // Builds the spec's episode ahead of its `build` (the page's first visit, main.js).
  prepare: ({ spec }) => {
    episodeFor(spec);
    return null;
  },
  build: ({ spec }, id) => {
    progress(id, "building the episode", 0, 1);
    return describe(episodeFor(spec));
  },
  currentSlice: ({ spec, t_s, depth_m, n, forecast }) => JSON.parse(episodeFor(spec).current_slice(t_s, depth_m, n, Boolean(forecast))),
  scienceSlice: ({ spec, role, t_s, depth_m, n }) =>
    JSON.parse(episodeFor(spec).science_slice(role, t_s, depth_m, n)),
  scienceCurtain: ({ spec, role, path, depths_m }) =>
    JSON.parse(episodeFor(spec).science_curtain(role, JSON.stringify(path), Float64Array.from(depths_m))),
  plan: ({ spec }, id) => {
    progress(id, "planning", 0, 1);
    return JSON.parse(episodeFor(spec).plan());
  },
  run: ({ spec }, id) => runOne(id, spec, "run", 0, 1, true),
  sealedView: ({ spec }) => episodeFor(spec).sealed_view(),
  revealReference: ({ spec, t_s, depth_m, n }) => {
    if (!scored || scored[0] !== spec) throw new Error("run this experiment first: the reference is shown only after it is scored");
    return JSON.parse(episodeFor(spec).reference_slice(scored[1], t_s, depth_m, n));
  },
  robustOcean: ({ family, seed, planners, forecastError }) => JSON.parse(core().robust_ocean(family, seed, JSON.stringify(planners), forecastError)),
  compareRows: ({ rows, family, baseline, resamples, bootstrapSeed }) =>
    JSON.parse(core().compare_rows(JSON.stringify(rows), family, baseline, resamples, bootstrapSeed)),
  // Each run of a batch comes back whole, so the gallery can show its track and bundle.
  batch: ({ specs }, id) => specs.map((spec, k) => runOne(id, spec, `run ${k + 1} of ${specs.length}`, k, specs.length)),
  importContext: ({ spec }) => JSON.parse(core().import_context(spec)),
  closedLoop: ({ spec, answers }) => JSON.parse(episodeFor(spec).closed_loop(answers)),
  outsidePlan: ({ name, version, plans, code, spec, seed }) =>
    JSON.parse(core().outside_plan(name, version, plans, code, spec, BigInt(seed))),
  verifyBundle: ({ file }) => JSON.parse(verifyBundle(file.name, read(file))),
  compareBundles: ({ a, b }) => comparisonZip(a.name, a.bytes, b.name, b.bytes),
};

function read(/** @type {File} */ file) {
  return new Uint8Array(new FileReaderSync().readAsArrayBuffer(file));
}

/** @type {(module: WebAssembly.Module | undefined) => void} */
let load = () => {};
// The wasm loads at the first request: from the module the page compiled and handed over
// (`load`, boot.js), else fetched here (a pool's worker). Only the first call counts.
const ready = new Promise((resolve) => { load = resolve; })
  .then((module) => init(module ? { module_or_path: module } : undefined))
  .then(() => { studio = new WebStudio(); });
OPS.load = () => null;

serve(ready, OPS, (op, args) => load(op === "load" ? args?.module : undefined));
