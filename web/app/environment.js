// Tabs 1–3, the environment the glider meets: Bathymetry (base episode, window and grid,
// no-go zones typed or drawn, a dropped relief), Currents (off, frozen, an analytic
// generator with editable parameters, a dropped NetCDF/HDF5 file; the forecast planners
// see; vector slices of either) and Science (frozen, off, an OSSE generator, a dropped
// field as the hidden reference; the prior's error level and the evaluator's kernel;
// slices of the planner-visible roles). Each handler reads its form, edits a copy of the spec
// through the store's commit, and says in the tab's alert paragraph why a value was
// refused; the forms are refilled from the spec whenever it changes.
import { $, commitIn, dataOf, dropped, esc, field, fillSelect, focusAfterDelete, input, num, say, value } from "./dom.js";
import { parseVertices, withDraggedWindow, withNoGo, withWindow, withoutNoGo } from "./edits.js";
import { supportInWords } from "./fieldwords.js";
import { valueRange } from "./raster.js";
import { readParams, renderParams } from "./paramform.js";

/** @typedef {import("./store.js").Store} Store */
/** @typedef {import("./store.js").State} State */

/** A window dragged on the map (map.js calls this through main.js). */
export function setWindow(/** @type {Store} */ store, /** @type {import("./types.js").BoundingBox} */ box) {
  return commitIn(store, (s) => withDraggedWindow(s, box), "bathymetry-error", "window");
}

/** A no-go polygon drawn on the map or typed in, as `[lon, lat]` vertices. */
export function addPolygon(/** @type {Store} */ store, /** @type {[number, number][]} */ pts) {
  return commitIn(store, (s) => withNoGo(s, value("nogo-name"), pts), "bathymetry-error", "set of no-go zones");
}

/** Puts the spec's values into the forms of tabs 1–3. */
function fill(/** @type {State} */ st, refused = false) {
  if (!st.session) return;
  const s = st.session.spec, r = s.region;
  field("base").value = s.base;
  field("win-w").value = String(r.domain.west_deg); field("win-s").value = String(r.domain.south_deg);
  field("win-e").value = String(r.domain.east_deg); field("win-n").value = String(r.domain.north_deg);
  field("resolution").value = String(r.resolution_deg); field("reconstruction").value = r.reconstruction;
  field("shallow").value = String(r.shallow_threshold_m);
  $("nogo-list").innerHTML = r.no_go.map((z, k) => `<li>${esc(z.name)} (${z.polygon.length} vertices)
    <button type="button" class="small" data-nogo="${k}" aria-label="Delete no-go zone ${esc(z.name)}">delete</button></li>`).join("");
  field("currents-mode").value = s.currents.source;
  field("science-mode").value = s.science.source;
  // The generator lists and forms come from the core (the worker's hello).
  const generators = st.hello?.scienceGenerators || [];
  fillSelect("current-generator", st.hello?.currentGenerators || []);
  fillSelect("science-generator", generators.map((g) => g.name), (v) => `${v} — ${generators.find((g) => g.name === v)?.description ?? ""}`);
  if (s.currents.source === "analytic") showParams("current-params", s.currents.field, null, refused);
  if (s.science.source === "osse") {
    const osse = s.science.spec;
    field("science-generator").value = osse.generator;
    showParams("science-params", osse, generators.find((g) => g.name === osse.generator)?.schema ?? null, refused);
  }
  $("current-params-box").hidden = s.currents.source !== "analytic";
  $("science-params-box").hidden = s.science.source !== "osse";
  fillForecast(s.forecast);
  const b = st.built?.summary;
  fillEvaluator(s, b?.science.kernel);
  if (b) {
    const c = b.currents;
    say("currents-info", `Current field: ${c.mode}` + (c.mode === "gridded"
      ? `, ${c.times_s.length} times (${c.times_s.map((t) => (t / 3600).toFixed(1)).join(", ")} h), depths ${c.depths_m.join(", ")} m, outside its support: ${Object.entries(c.policy).map(([axis, p]) => `${axis} ${supportInWords(p)}`).join(", ")}; linear in time, depth and space.`
      : c.mode === "analytic" ? ", evaluated exactly wherever the glider is." : "."));
    say("forecast-info", forecastLine(b.forecasts));
    say("science-info", `${b.science.variable} (${b.science.units}) on ${b.science.depths_m.length} depths × ${b.science.times_s.length} times; evaluated on ${b.science.lattice_points} lattice points.`);
  }
}

/** The Currents tab's forecast form from the spec's `forecast` (absent: planners see the truth). */
function fillForecast(/** @type {import("./types.js").ForecastSpec | undefined} */ f) {
  field("forecast-mode").value = f ? "forecast" : "truth";
  if (f) {
    field("forecast-error").value = String(f.error);
    field("forecast-seed").value = String(f.seed);
    field("forecast-every").value = f.issue_interval_s ? String(f.issue_interval_s / 3600) : "";
  }
  for (const id of ["forecast-error", "forecast-seed", "forecast-every"]) input(id).disabled = !f;
}

/** Each issue's time and skill against the truth while in use, in words. */
function forecastLine(/** @type {{issued_s: number, skill: number | null}[]} */ issues) {
  if (!issues.length) return "Planners see the currents the glider flies: a perfect forecast.";
  const each = issues.map((f) => `${(f.issued_s / 3600).toFixed(0)} h: ${f.skill == null ? "none" : f.skill.toFixed(2)}`);
  return `Planners see ${issues.length === 1 ? "one forecast" : `${issues.length} forecasts`}; skill against the currents the glider flies while each is in use (1 perfect, 0 no better than still water): ${each.join(", ")}.`;
}

/** The Science tab's prior and evaluator form: the spec's values, else those of the built field. */
function fillEvaluator(/** @type {import("./types.js").Spec} */ s, /** @type {import("./types.js").Kernel | undefined} */ built) {
  field("prior-error").value = String(s.prior_error ?? 1);
  input("prior-bias-only").checked = Boolean(s.prior_bias_only);
  const k = s.kernel ?? built;
  if (!k) return;
  field("kernel-h").value = String(k.horizontal_scale_m / 1000);
  field("kernel-z").value = String(k.vertical_scale_m);
  field("kernel-w").value = String(k.prior_weight);
}

function bindBathymetry(/** @type {Store} */ store) {
  $("base").addEventListener("change", async () => {
    const next = JSON.parse(await store.client.request("defaultSpec", { base: value("base"), dive: "fixed" }));
    commitIn(store, (s) => Object.assign(s, next), "bathymetry-error", "base episode");
  });
  $("apply-window").addEventListener("click", () => {
    const values = {
      domain: { west_deg: num("win-w"), south_deg: num("win-s"), east_deg: num("win-e"), north_deg: num("win-n") },
      resolution_deg: num("resolution"),
      reconstruction: /** @type {"bilinear" | "bicubic"} */ (value("reconstruction")),
      shallow_threshold_m: num("shallow"),
    };
    commitIn(store, (s) => withWindow(s, values), "bathymetry-error", "window and grid");
  });
  $("nogo-add").addEventListener("click", () => {
    try {
      const pts = parseVertices(value("nogo-vertices"));
      addPolygon(store, pts.map((p) => [p.lon_deg, p.lat_deg]));
    } catch (e) { say("bathymetry-error", `Not applied: ${e instanceof Error ? e.message : e}.`); }
  });
  $("nogo-list").addEventListener("click", async (e) => {
    const k = dataOf(e, "nogo");
    if (k == null) return;
    if (await commitIn(store, (s) => withoutNoGo(s, Number(k)), "bathymetry-error", "set of no-go zones")) {
      focusAfterDelete("nogo-list", "nogo", Number(k), "nogo-add");
    }
  });
  $("relief-file").addEventListener("change", async () => {
    const got = await dropped(store, "relief-file", "bathymetry-error", "importRelief");
    if (got) commitIn(store, (s) => { s.region.relief = got[1].relief; }, "bathymetry-error", "relief");
  });
  $("relief-url-read").addEventListener("click", async () => {
    const url = new URL(value("relief-url"), location.href).href;
    say("bathymetry-error", "");
    say("relief-url-info", `Reading the mission window from ${url}…`);
    try {
      const got = await store.files.request("importReliefUrl", { url, spec: store.specText() });
      if (await commitIn(store, (s) => { s.region.relief = got.relief; }, "bathymetry-error", "relief")) {
        const g = got.geometry;
        say("relief-url-info", `${g.lon.len}×${g.lat.len} nodes at ${Number(g.lon.step.toPrecision(3))}° for the mission window: fetched ${got.bytes_fetched} of ` +
          `${got.file_bytes} bytes in ${got.requests} range requests.`);
      } else {
        say("relief-url-info", "");
      }
    } catch (e) {
      say("relief-url-info", "");
      say("bathymetry-error", `${url} was not read: ${e instanceof Error ? e.message : e}. Nothing was changed.`);
    }
  });
  $("relief-reset").addEventListener("click", () => commitIn(store, (s) => { delete s.region.relief; }, "bathymetry-error", "relief"));
}

/** Redraws a parameter form unless it already holds these values (`force` after a refusal, whose typed values must go). */
function showParams(/** @type {string} */ id, /** @type {Record<string, unknown>} */ values, /** @type {import("./paramform.js").Schema | null} */ schema, force = false) {
  const box = $(id);
  if (force || box.dataset.template !== JSON.stringify(values)) renderParams(box, values, schema);
}

async function presetCurrent(/** @type {Store} */ store) {
  try {
    const text = await store.client.request("currentPreset", { kind: value("current-generator"), spec: store.specText() });
    renderParams($("current-params"), JSON.parse(text), null);
    $("current-params-box").hidden = false;
    $("current-apply").click();
  } catch (e) { say("currents-error", e instanceof Error ? e.message : String(e)); }
}

function bindCurrents(/** @type {Store} */ store) {
  $("currents-mode").addEventListener("change", async () => {
    const mode = value("currents-mode");
    if (mode === "imported") { $("current-file").click(); return; }
    if (mode === "analytic") { presetCurrent(store); return; }
    if (mode === "frozen" || mode === "off") commitIn(store, (s) => { s.currents = { source: mode }; }, "currents-error", "current");
  });
  $("current-generator").addEventListener("change", () => presetCurrent(store));
  $("current-apply").addEventListener("click", () => {
    /** @type {Record<string, unknown>} */
    let params;
    try { params = readParams($("current-params")); } catch (e) { say("currents-error", `Not applied: ${e instanceof Error ? e.message : e}.`); return; }
    commitIn(store, (s) => { s.currents = { source: "analytic", field: params }; }, "currents-error", "current");
  });
  $("current-file").addEventListener("change", async () => {
    // NEMO keeps u and v in two files: the second one chosen is the V file.
    const vFile = input("current-file").files?.[1] ?? null;
    const got = await dropped(store, "current-file", "currents-error", "importCurrents", { spec: store.specText(), vFile });
    if (!got) { fill(store.state); return; }
    const ok = await commitIn(store, (s) => { s.currents = { source: "imported", field: got[1].field }; }, "currents-error", "current");
    if (ok) say("currents-info", got[1].lines.join(" · "));
  });
  $("forecast-mode").addEventListener("change", () => {
    if (value("forecast-mode") === "truth") commitIn(store, (s) => { delete s.forecast; }, "currents-error", "forecast");
    else $("forecast-apply").click();
  });
  $("forecast-apply").addEventListener("click", () => {
    const every = value("forecast-every").trim();
    /** @type {import("./types.js").ForecastSpec} */
    const f = { error: num("forecast-error"), seed: num("forecast-seed") };
    if (every) f.issue_interval_s = Number(every) * 3600;
    commitIn(store, (s) => { s.forecast = f; }, "currents-error", "forecast");
  });
  $("slice-show").addEventListener("click", async () => {
    try {
      const t_s = num("slice-t") * 3600, depth_m = num("slice-z");
      const forecast = value("slice-field") === "forecast";
      const v = await store.client.request("currentSlice", { spec: store.specText(), t_s, depth_m, n: 18, forecast });
      store.set({ slice: { kind: "currents", value: v, t_s, depth_m } }, "slice");
      say("currents-error", "");
    } catch (e) { say("currents-error", e instanceof Error ? e.message : String(e)); }
  });
}

async function presetScience(/** @type {Store} */ store) {
  try {
    const name = value("science-generator");
    const text = await store.client.request("sciencePreset", { kind: name, spec: store.specText(), seed: num("science-seed") });
    const schema = store.state.hello?.scienceGenerators.find((g) => g.name === name)?.schema ?? null;
    renderParams($("science-params"), JSON.parse(text), schema);
    $("science-params-box").hidden = false;
    $("science-apply").click();
  } catch (e) { say("science-error", e instanceof Error ? e.message : String(e)); }
}

function bindScience(/** @type {Store} */ store) {
  $("science-mode").addEventListener("change", () => {
    const mode = value("science-mode");
    if (mode === "osse") { presetScience(store); return; }
    if (mode === "imported") { $("science-file").click(); return; }
    if (mode === "frozen" || mode === "off") commitIn(store, (s) => { s.science = { source: mode }; }, "science-error", "science field");
  });
  $("science-file").addEventListener("change", async () => {
    const role = /** @type {"reference" | "prior" | "uncertainty" | "sampling_value"} */ (value("science-file-role"));
    if (role !== "reference" && store.state.session?.spec.science.source !== "imported") {
      say("science-error", "Not applied: drop the hidden reference first; the prior, uncertainty and sampling value go beside it.");
      input("science-file").value = "";
      return;
    }
    const got = await dropped(store, "science-file", "science-error", "importScience", { spec: store.specText(), role });
    if (!got) { fill(store.state); return; }
    const ok = await commitIn(store, (s) => {
      if (role === "reference") s.science = { source: "imported", reference: got[1].field, prior: null };
      else if (s.science.source === "imported") s.science[role] = got[1].field;
    }, "science-error", "science field");
    if (ok) say("science-info", got[1].lines.join(" · "));
  });
  $("science-generator").addEventListener("change", () => presetScience(store));
  $("science-seed").addEventListener("change", () => presetScience(store));
  $("science-rough").addEventListener("change", () => $("science-apply").click());
  $("science-apply").addEventListener("click", () => {
    /** @type {Record<string, unknown>} */
    let spec;
    try { spec = readParams($("science-params")); } catch (e) { say("science-error", `Not applied: ${e instanceof Error ? e.message : e}.`); return; }
    const roughness = input("science-rough").checked ? { std: 0.3, min_wavelength_m: 2000, max_wavelength_m: 12000, modes: 16, seed: num("science-seed") } : null;
    commitIn(store, (s) => { s.science = { source: "osse", spec: /** @type {import("./types.js").OsseSpec} */ (spec), roughness }; }, "science-error", "science field");
  });
  $("evaluator-apply").addEventListener("click", () => {
    const built = store.state.built?.summary.science.kernel;
    /** @type {import("./types.js").Kernel} */
    const kernel = {
      horizontal_scale_m: num("kernel-h") * 1000, vertical_scale_m: num("kernel-z"),
      time_scale_s: store.state.session?.spec.kernel?.time_scale_s ?? built?.time_scale_s ?? null, prior_weight: num("kernel-w"),
    };
    const level = num("prior-error"), bias = input("prior-bias-only").checked;
    commitIn(store, (s) => {
      if (level === 1) delete s.prior_error; else s.prior_error = level;
      if (bias) s.prior_bias_only = true; else delete s.prior_bias_only;
      s.kernel = kernel;
    }, "science-error", "evaluator");
  });
  // The core's calibration (`pipeline::saturated`): a strong prior and a broad kernel.
  $("evaluator-saturated").addEventListener("click", () => {
    const kernel = store.state.hello?.saturatedKernel;
    if (kernel) commitIn(store, (s) => { s.prior_bias_only = true; delete s.prior_error; s.kernel = { ...kernel }; }, "science-error", "evaluator");
  });
  $("evaluator-reset").addEventListener("click", () => commitIn(store, (s) => { delete s.kernel; delete s.prior_error; delete s.prior_bias_only; }, "science-error", "evaluator"));
  $("science-show").addEventListener("click", async () => {
    try {
      const role = value("science-role"), t_s = num("science-t") * 3600, depth_m = num("science-z");
      const f = await store.client.request("scienceSlice", { spec: store.specText(), role, t_s, depth_m, n: 64 });
      const label = role.replace("_", " ");
      store.set({ slice: { kind: "science", value: f, role, label, t_s, depth_m } }, "slice");
      const [lo, hi] = valueRange(f.values);
      // The prior and its uncertainty are in the variable's units; the sampling value is a 0–1 score.
      const units = role === "sampling_value" ? "(0–1, no unit)" : store.state.built?.summary.science.units ?? "";
      say("science-info", `${label} at ${num("science-t")} h, ${num("science-z")} m: ${lo.toFixed(3)} (dark) to ${hi.toFixed(3)} (yellow) ${units}.`);
      say("science-error", "");
    } catch (e) { say("science-error", e instanceof Error ? e.message : String(e)); }
  });
}

/** Wires tabs 1–3 and keeps their forms in step with the spec. */
export function bindEnvironment(/** @type {Store} */ store) {
  bindBathymetry(store);
  bindCurrents(store);
  bindScience(store);
  store.subscribe((change, st) => { if (change === "spec" || change === "refused") fill(st, change === "refused"); });
}
