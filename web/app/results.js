// Tabs 7–8: run the mission (progress, cancel), play the executed trajectory back, the
// depth–time plot, metrics, artifacts and bundle, the session's runs and scatter, the
// "change one thing" comparison, kept routes run over a pool of workers, share links,
// and bundle re-import.
import { keepRunForView, viewField } from "./view.js";
import { $, commit, esc, map, progress, save, setLayer, showCard, specText, state, status, workerUrl } from "./main.js";
import { sliceLayer } from "./map.js";
import { depthTime, skillScatter } from "./plots.js";
import { runPool } from "./protocol.js";
import { MAX_HASH_CHARS, hashFor } from "./store.js";

function parseCsv(text) {
  const [header, ...rows] = text.trim().split("\n");
  const keys = header.split(",");
  return rows.map((r) => Object.fromEntries(r.split(",").map((v, i) => [keys[i], v])));
}

const fmt = (v, d = 3) => (v == null ? "—" : typeof v === "number" ? v.toFixed(d) : String(v));

function metricRows(m) {
  return [
    ["operational", "completed / recovered", `${m.completed} / ${m.recovered}`],
    ["operational", "recovery time", m.recovery_time_h == null ? "—" : `${m.recovery_time_h.toFixed(2)} h`],
    ["operational", "executed distance", `${m.executed_distance_km.toFixed(3)} km`],
    ["operational", "through-water distance", `${m.through_water_distance_km.toFixed(3)} km`],
    ["operational", "hard violations", m.hard_violations],
    ["operational", "clearance violations", m.clearance_violations],
    ["operational", "time in shallow water", `${m.shallow_time_h.toFixed(2)} h`],
    ["operational", "waypoints reached", m.waypoints_reached],
    ["dive", "dives", m.dives],
    ["dive", "max sampled depth", m.max_sampled_depth_m == null ? "—" : `${m.max_sampled_depth_m.toFixed(1)} m`],
    ["dive", "mean observation depth", m.mean_observation_depth_m == null ? "—" : `${m.mean_observation_depth_m.toFixed(1)} m`],
    ["dive", "min altitude", m.min_altitude_m == null ? "—" : `${m.min_altitude_m.toFixed(1)} m`],
    ["dive", "accepted observations", `${m.accepted_observations} of ${m.total_observations}`],
    ["dive", "pump work (energy proxy)", m.pump_work_j == null ? "— (kinematic tier)" : `${(m.pump_work_j / 1000).toFixed(1)} kJ`],
    ["science", "skill S_rec", m.skill == null ? "— (no science objective)" : m.skill.toFixed(6)],
    ["science", "RMSE prior → posterior", `${fmt(m.rmse_prior, 4)} → ${fmt(m.rmse_post, 4)}`],
    ["science", "observations per lattice point", fmt(m.obs_to_lattice_ratio)],
  ];
}

function download(name, data, type) {
  const url = URL.createObjectURL(new Blob([data], { type }));
  return `<a href="${url}" download="${esc(name)}">${esc(name)}</a>`;
}

async function sha256(bytes) {
  const h = new Uint8Array(await crypto.subtle.digest("SHA-256", bytes));
  return [...h].map((b) => b.toString(16).padStart(2, "0")).join("");
}

/** Shows a run's result; `fresh` when its artifacts are in hand (not just restored). */
export async function showRun(r, fresh = true) {
  $("fingerprint").textContent = r.fingerprint;
  $("episode-digest").textContent = r.digest;
  $("metrics").querySelector("tbody").innerHTML = metricRows(r.metrics)
    .map(([g, k, v]) => `<tr><td>${g}</td><td>${k}</td><td>${esc(v)}</td></tr>`).join("");
  if (!fresh) {
    $("run-status").textContent = `Restored from your saved session: fingerprint ${r.fingerprint}. Run again to get the artifacts and the trajectory.`;
    return;
  }
  const files = state.result.files;
  $("downloads").innerHTML = `Artifacts: ${Object.entries(files).map(([n, t]) => download(n, t, n.endsWith(".json") ? "application/json" : "text/plain")).join(" ")}`;
  const name = `${state.session.spec.base}-${r.planner}-${r.fingerprint.slice(7, 15)}.zip`;
  $("bundle").innerHTML = `Bundle: <a id="bundle-link" href="${URL.createObjectURL(new Blob([state.result.bundle], { type: "application/zip" }))}" download="${name}">${name}</a>
    (${state.result.bundle.length} bytes, <code id="bundle-digest">sha256:${await sha256(state.result.bundle)}</code>)`;
  const track = parseCsv(files["track.csv"]);
  const obs = parseCsv(files["observations.csv"]);
  state.track = track;
  state.observations = obs;
  const byGlider = {};
  for (const s of track) (byGlider[s.glider_id] ||= []).push([Number(s.lon_deg), Number(s.lat_deg)]);
  const colours = ["#0b6bcb", "#c2410c", "#1a8f3c", "#7b2cbf", "#b8860b", "#444"];
  setLayer("tracks", Object.values(byGlider).map((points, k) => ({ points, colour: colours[k % colours.length] })));
  setLayer("observations", obs.filter((o) => o.qc_flag === "1").map((o) => [Number(o.lon_deg), Number(o.lat_deg)]));
  const hours = Number(track[track.length - 1].t_s) / 3600;
  $("playback").max = String(Math.ceil(hours));
  $("playback").value = String(Math.ceil(hours));
  $("playback").disabled = false;
  showCard();
  keepRunForView(r.label);
  depthTime($("depth-plot"), track.filter((s) => s.glider_id === track[0].glider_id), obs.filter((o) => o.glider_id === track[0].glider_id),
    Math.min(700, $("depth-plot").clientWidth || 640));
}

/** The runs table and the scatter. */
export function showSession() {
  const runs = state.session.runs;
  $("runs").querySelector("tbody").innerHTML = runs.map((r, k) => `<tr><td>${k + 1}</td><td>${esc(r.label)}</td><td>${esc(r.planner)}</td>
    <td>${fmt(r.metrics.skill, 4)}</td><td>${r.metrics.executed_distance_km.toFixed(2)}</td><td>${r.metrics.recovered}</td><td><code>${esc(r.fingerprint.slice(0, 19))}…</code></td></tr>`).join("");
  if (runs.some((r) => r.metrics.skill != null)) skillScatter($("scatter"), runs, Math.min(700, $("scatter").clientWidth || 640));
  showKept();
  if (state.session.compare) showCompare(state.session.compare);
}

function plannerOf(spec) {
  return spec.route.source === "planner" ? spec.route.planner : spec.route.plan.plans[0].provenance.planner;
}

function record(value, spec, label) {
  const r = { label, planner: plannerOf(spec), fingerprint: value.fingerprint, digest: value.digest, metrics: value.metrics, spec };
  state.session.runs.push(r);
  return r;
}

async function run() {
  $("run").disabled = true;
  $("simulate-error").textContent = "";
  $("run-status").textContent = "Running…";
  try {
    const spec = structuredClone(state.session.spec);
    const value = await state.client.request("run", { spec: specText() }, progress);
    state.result = value;
    const g = spec.mission.fleet[0];
    const r = record(value, spec, `${plannerOf(spec)}, ${g.dive.name} dive, ${g.vehicle.speed_mps} m/s`);
    state.session.last = r;
    await showRun(r);
    showSession();
    await save();
    $("run-status").textContent = `Mission simulated, observed and scored in ${value.elapsedMs.toFixed(1)} ms.`;
  } catch (e) {
    $(e.cancelled ? "run-status" : "simulate-error").textContent = e.cancelled ? "Cancelled; the experiment is unchanged." : `The run failed: ${e.message}`;
  } finally {
    $("run").disabled = false;
    progress(null);
  }
}

function variant(spec, factor, value) {
  const s = structuredClone(spec);
  const v = String(value).trim();
  if (factor === "planner") s.route = { source: "planner", planner: v, seed: s.route.seed ?? 1 };
  else if (factor === "seed") {
    if (s.route.source !== "planner") throw new Error("the seed only changes a built-in planner's route");
    s.route.seed = Number(v);
  } else if (factor === "dive") {
    const preset = state.divePresets[v];
    if (!preset) throw new Error("the dive policy is fixed, shallow or deep");
    for (const g of s.mission.fleet) g.dive = { ...preset };
  } else if (factor === "currents") s.currents = s.currents.source === "off" ? { source: "frozen" } : { source: "off" };
  else if (factor === "speed") {
    const x = Number(v);
    if (!(x > 0)) throw new Error("the speed must be a positive number of m/s");
    for (const g of s.mission.fleet) g.vehicle.speed_mps = x;
  }
  return s;
}

function showCompare(c) {
  const a = c.a.metrics, b = c.b.metrics;
  const rows = [["executed distance (km)", "executed_distance_km"], ["recovery time (h)", "recovery_time_h"], ["hard violations", "hard_violations"],
    ["accepted observations", "accepted_observations"], ["max sampled depth (m)", "max_sampled_depth_m"], ["mean observation depth (m)", "mean_observation_depth_m"], ["skill S_rec", "skill"]];
  $("compare").innerHTML = `<caption>Change one thing: ${esc(c.factor)} → ${esc(c.value)}</caption>
    <thead><tr><th>metric</th><th>A: ${esc(c.a.label)}</th><th>B: ${esc(c.b.label)}</th><th>B − A</th></tr></thead><tbody>${rows.map(([name, k]) =>
    `<tr><td>${name}</td><td>${fmt(a[k])}</td><td>${fmt(b[k])}</td><td>${a[k] == null || b[k] == null ? "—" : fmt(b[k] - a[k])}</td></tr>`).join("")}
    <tr><td>fingerprint</td><td><code>${esc(c.a.fingerprint.slice(0, 15))}…</code></td><td><code>${esc(c.b.fingerprint.slice(0, 15))}…</code></td><td></td></tr></tbody>`;
}

async function varyRun() {
  $("validate-error").textContent = "";
  const a = state.session.last;
  if (!a) { $("validate-error").textContent = "Run a mission first: the variant duplicates the last run."; return; }
  let spec;
  try { spec = variant(a.spec, $("vary-factor").value, $("vary-value").value); } catch (e) { $("validate-error").textContent = `Not run: ${e.message}.`; return; }
  try {
    const value = await state.client.request("run", { spec: JSON.stringify(spec) }, progress);
    const b = record(value, spec, `variant: ${$("vary-factor").value} = ${$("vary-value").value}`);
    state.session.compare = { a, b, factor: $("vary-factor").value, value: $("vary-value").value };
    showSession();
    await save();
  } catch (e) {
    $("validate-error").textContent = `The variant was not run: ${e.message}. Your experiment is unchanged.`;
  } finally { progress(null); }
}

function showKept() {
  $("kept-routes").querySelector("tbody").innerHTML = state.session.kept.map((k, i) => `<tr><td>${esc(k.name)}</td><td>${esc(k.source)}</td><td>${k.waypoints}</td>
    <td><code>${esc(k.sha.slice(0, 19))}…</code></td><td>${fmt(k.skill, 4)}</td><td>${k.distance == null ? "—" : k.distance.toFixed(2)}</td>
    <td><button type="button" class="small" data-kept="${i}" aria-label="Delete kept route ${esc(k.name)}">delete</button></td></tr>`).join("");
}

async function keepRoute() {
  if (!state.plan) return;
  const s = state.session.spec;
  state.session.kept.push({ name: $("route-name").value.trim() || `route ${state.session.kept.length + 1}`, route: structuredClone(s.route),
    source: plannerOf(s), waypoints: state.plan.plan.plans[0].waypoints.length, sha: state.plan.sha256, skill: null, distance: null });
  $("route-name").value = `route ${String.fromCharCode(65 + state.session.kept.length)}`;
  showKept();
  await save();
}

async function runKept() {
  const kept = state.session.kept;
  if (!kept.length) { $("routes-error").textContent = "Keep a route first."; return; }
  const specs = kept.map((k) => JSON.stringify({ ...state.session.spec, route: k.route }));
  const workers = Math.max(1, Math.min(navigator.hardwareConcurrency || 2, 4));
  $("routes-info").textContent = `Running ${specs.length} routes on ${workers} workers…`;
  try {
    const t0 = performance.now();
    const results = await runPool(workerUrl, specs, workers, (p) => { $("routes-info").textContent = `${p.stage} (${workers} workers)…`; });
    results.forEach((v, i) => {
      kept[i].skill = v.metrics.skill; kept[i].distance = v.metrics.executed_distance_km;
      record(v, JSON.parse(specs[i]), `kept route: ${kept[i].name}`);
    });
    $("routes-info").textContent = `Ran ${specs.length} routes on ${workers} workers in ${(performance.now() - t0).toFixed(0)} ms.`;
    showSession();
    await save();
  } catch (e) { $("routes-error").textContent = `The kept routes did not run: ${e.message}`; }
}

async function share() {
  const text = specText();
  const hash = await hashFor(text);
  if (hash.length > MAX_HASH_CHARS) {
    $("share-info").textContent = `This experiment holds imported grids (${(text.length / 1024).toFixed(0)} KiB of spec); a link would be too long. Download spec.json or the bundle instead.`;
    return;
  }
  const url = `${location.origin}${location.pathname}${hash}`;
  try { await navigator.clipboard.writeText(url); } catch { /* the link is shown below anyway */ }
  $("share-info").innerHTML = `Share link (${hash.length} characters): <a id="share-link" href="${esc(url)}">open this experiment</a>`;
}

async function revealReference() {
  try {
    const f = await state.client.request("revealReference", { spec: specText(), t_s: Number($("ref-t").value) * 3600, depth_m: Number($("ref-z").value), n: 64 });
    const { layer, lo, hi } = sliceLayer(f, `ref${Math.random()}`);
    setLayer("reference", layer);
    viewField(f, "reference", "evaluator-only reference", Number($("ref-t").value) * 3600, Number($("ref-z").value));
    $("ref-info").textContent = `Evaluator-only reference at ${$("ref-t").value} h, ${$("ref-z").value} m: ${lo.toFixed(3)} (dark) to ${hi.toFixed(3)} (yellow).`;
    $("validate-error").textContent = "";
  } catch (e) { $("validate-error").textContent = e.message; }
}

export function bindResults() {
  $("run").addEventListener("click", run);
  $("check-plan").addEventListener("change", async () => {
    const on = $("check-plan").checked;
    const ok = await commit((s) => { s.check_plan = on; }, "simulate-error", "constraint policy");
    if (!ok) $("check-plan").checked = !on;
  });
  $("cancel").addEventListener("click", () => state.client.cancel());
  $("vary-run").addEventListener("click", varyRun);
  $("vary-factor").addEventListener("change", () => {
    $("vary-value").value = { planner: "science-astar", dive: "deep", currents: "toggle", speed: "0.3", seed: "2" }[$("vary-factor").value];
  });
  $("route-keep").addEventListener("click", keepRoute);
  $("routes-run").addEventListener("click", runKept);
  $("kept-routes").addEventListener("click", async (e) => {
    const k = e.target.dataset.kept;
    if (k == null) return;
    state.session.kept.splice(Number(k), 1);
    showKept();
    await save();
  });
  $("share").addEventListener("click", share);
  $("ref-show").addEventListener("click", revealReference);
  $("spec-download").addEventListener("click", () => {
    const a = document.createElement("a");
    a.href = URL.createObjectURL(new Blob([specText()], { type: "application/json" }));
    a.download = "spec.json";
    a.click();
  });
  $("playback").addEventListener("input", () => {
    if (!state.track) return;
    const t = Number($("playback").value) * 3600;
    const first = state.track[0].glider_id;
    const pts = state.track.filter((s) => s.glider_id === first && Number(s.t_s) <= t).map((s) => [Number(s.lon_deg), Number(s.lat_deg)]);
    setLayer("tracks", [{ points: pts, colour: "#0b6bcb" }]);
    const at = pts[pts.length - 1];
    if (at) map.dot(at, "#ffcc00", 6, `${$("playback").value} h`);
  });
  $("bundle-input").addEventListener("change", async (e) => {
    const file = e.target.files[0];
    e.target.value = "";
    if (!file) return;
    $("bundle-check").className = "muted";
    $("bundle-check").textContent = `Checking ${file.name}…`;
    try {
      const b = await state.client.request("verifyBundle", { file });
      $("bundle-check").className = "";
      $("bundle-check").textContent = `${file.name}: verified — episode ${b.episode}, checksums, episode digest and fingerprint ${b.fingerprint} hold. Added to this session's runs.`;
      state.session.runs.push({ label: `imported bundle ${file.name}`, planner: "bundle", fingerprint: b.fingerprint, digest: "", metrics: b.metrics, spec: null });
      showSession();
      await save();
    } catch (err) {
      $("bundle-check").className = "error";
      $("bundle-check").textContent = err.message;
    }
  });
  window.addEventListener("error", (e) => status(`Unexpected error: ${e.message}`, true));
}
