// Tabs 7–8, the run and what it gives: Simulate (the constraint policy, run, playback of the
// executed track against the plan, the depth–time plot) and Validate (metrics by kind,
// artifacts and the bundle, every run of the session in a table and a scatter, "change one
// thing", spec.json, the share link, the evaluator-only reference after scoring, and bundle
// re-import). A run's artifacts go into the store; the tables and plots follow it.
import { $, button, commitIn, esc, field, input, refuse, say, sayNear, value } from "./dom.js";
import { runLabel, runRecord, variant } from "./edits.js";
import { valueRange } from "./raster.js";
import { depthTime, setPlaybackCursor, skillScatter } from "./plots.js";
import { archiveRun, bundleDigest, parseCsv } from "./gallery.js";
import { hashFor } from "./share.js";

/** @typedef {import("./store.js").Store} Store */
/** @typedef {import("./store.js").State} State */
/** @typedef {import("./map.js").MissionMap} MissionMap */
/** @typedef {import("./types.js").Metrics} Metrics */
/** @typedef {import("./types.js").RunRecord} RunRecord */

const message = (/** @type {unknown} */ e) => (e instanceof Error ? e.message : String(e));

// Counts (violations, observations) are whole numbers and are shown as such.
const fmt = (/** @type {unknown} */ v, d = 3) => (v == null ? "—" : typeof v === "number" ? (Number.isInteger(v) ? String(v) : v.toFixed(d)) : String(v));

/** @returns {[string, string, string | number][]} */
function metricRows(/** @type {Metrics} */ m) {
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
    ["dive", "pump work (energy proxy)", m.pump_work_j == null ? "— (only with a Slocum flight model)" : `${(m.pump_work_j / 1000).toFixed(1)} kJ`],
    ["science", "skill S_rec (how much the map improved: 0 none, 1 perfect)", m.skill == null ? "— (no science objective)" : m.skill.toFixed(6)],
    ["science", "RMSE prior → posterior", `${fmt(m.rmse_prior, 4)} → ${fmt(m.rmse_post, 4)}`],
    ["science", "observations per lattice point", fmt(m.obs_to_lattice_ratio)],
  ];
}

function download(/** @type {string} */ name, /** @type {BlobPart} */ data, /** @type {string} */ type) {
  const url = URL.createObjectURL(new Blob([data], { type }));
  return `<a href="${url}" download="${esc(name)}">${esc(name)}</a>`;
}

/** The fingerprint, episode and metrics of a run (a restored one has nothing more). */
function showMetrics(/** @type {RunRecord} */ r) {
  say("fingerprint", r.fingerprint);
  say("episode-digest", r.digest);
  const body = $("metrics").querySelector("tbody");
  if (body) body.innerHTML = metricRows(r.metrics).map(([g, k, v]) => `<tr><td>${g}</td><td>${k}</td><td>${esc(v)}</td></tr>`).join("");
}

/** A fresh run in full: metrics, artifacts, the bundle with its digest, playback and the depth–time plot. */
function showRun(/** @type {State} */ st) {
  const r = st.session?.last, result = st.result, track = st.track || [], obs = st.observations || [];
  if (!r || !result || !st.session) return;
  showMetrics(r);
  const files = result.files;
  $("downloads").innerHTML = `Artifacts: ${Object.entries(files).map(([n, t]) => download(n, t, n.endsWith(".json") ? "application/json" : "text/plain")).join(" ")}`;
  const name = `${st.session.spec.base}-${r.planner}-${r.fingerprint.slice(7, 15)}.zip`;
  $("bundle").innerHTML = `Bundle: <a id="bundle-link" href="${URL.createObjectURL(new Blob([/** @type {Uint8Array<ArrayBuffer>} */ (result.bundle)], { type: "application/zip" }))}" download="${name}">${name}</a>
    (${result.bundle.length} bytes<span class="researcher">, <code id="bundle-digest">sha256:${st.bundleSha}</code></span>)`;
  const hours = Number(track[track.length - 1].t_s) / 3600;
  const playback = input("playback");
  playback.max = String(Math.ceil(hours));
  playback.value = String(Math.ceil(hours));
  playback.disabled = false;
  $("playback-time").textContent = `t = ${playback.value} h (the end of the run)`;
  const first = track[0].glider_id;
  depthTime($("depth-plot"), track.filter((s) => s.glider_id === first), obs.filter((o) => o.glider_id === first),
    Math.min(700, $("depth-plot").clientWidth || 640));
  setPlaybackCursor($("depth-plot"), hours);
}

/**
 * Marks the shown run out of date once the experiment has changed since it flew: its
 * track, metrics and downloads stay (they are still that run's), but say so.
 */
function showStale(/** @type {State} */ st) {
  const last = st.session?.last, spec = st.session?.spec;
  const stale = Boolean(last && last.spec && spec && JSON.stringify(last.spec) !== JSON.stringify(spec));
  for (const p of document.querySelectorAll("[data-stale]")) {
    if (!(p instanceof HTMLElement)) continue;
    p.hidden = !stale;
    p.textContent = stale ? `Out of date: these results are from run “${last?.label}”, made before your last change to the experiment. Run it again (Simulate) to see the effect of the change.` : "";
  }
}

/** The scatter of every run, and the last comparison (the runs table is the gallery's). */
function showSession(/** @type {State} */ st) {
  if (!st.session) return;
  const runs = st.session.runs;
  if (runs.some((r) => r.metrics.skill != null)) skillScatter($("scatter"), runs, Math.min(700, $("scatter").clientWidth || 640));
  if (st.session.compare) showCompare(st.session.compare);
}

function showCompare(/** @type {import("./types.js").Comparison} */ c) {
  const a = c.a.metrics, b = c.b.metrics;
  /** @type {[string, keyof Metrics][]} */
  const rows = [["executed distance (km)", "executed_distance_km"], ["recovery time (h)", "recovery_time_h"], ["hard violations", "hard_violations"],
    ["accepted observations", "accepted_observations"], ["max sampled depth (m)", "max_sampled_depth_m"], ["mean observation depth (m)", "mean_observation_depth_m"], ["skill S_rec", "skill"]];
  const diff = (/** @type {keyof Metrics} */ k) => {
    const x = a[k], y = b[k];
    return typeof x === "number" && typeof y === "number" ? fmt(y - x) : "—";
  };
  $("compare").innerHTML = `<caption>Change one thing: ${esc(c.factor)} → ${esc(c.value)}</caption>
    <thead><tr><th>metric</th><th>A: ${esc(c.a.label)}</th><th>B: ${esc(c.b.label)}</th><th>B − A</th></tr></thead><tbody>${rows.map(([name, k]) =>
    `<tr><td>${name}</td><td>${fmt(a[k])}</td><td>${fmt(b[k])}</td><td>${diff(k)}</td></tr>`).join("")}
    <tr><td>fingerprint</td><td><code>${esc(c.a.fingerprint.slice(0, 15))}…</code></td><td><code>${esc(c.b.fingerprint.slice(0, 15))}…</code></td><td></td></tr></tbody>`;
}

/** What ended a glider's run, by its final status (the engine's `VehicleStatus`). */
const ENDED = /** @type {Record<string, string>} */ ({
  grounded: "hit the seabed",
  on_land: "ran onto land",
  in_no_go: "entered a no-go zone",
  out_of_domain: "left the mission grid or the currents' coverage",
  stranded: "was stranded at the surface in water too shallow to dive",
});

/**
 * Why the run ended when it did: on recovery (before the horizon), or, for each glider
 * not recovered, what stopped it and when (result.json's run summaries).
 */
function howItEnded(/** @type {import("./types.js").RunRecord} */ r, /** @type {import("./types.js").Spec} */ spec, /** @type {string | undefined} */ resultJson) {
  const horizon = spec.mission.clock.horizon_s / 3600, m = r.metrics;
  if (m.recovered) {
    return `It ended at ${m.duration_h.toFixed(1)} h because the glider reached its recovery point, ${(horizon - m.duration_h).toFixed(1)} h before the ${horizon.toFixed(0)} h horizon (the horizon is the latest a mission may end).`;
  }
  /** @type {{glider_id: string, summary: {status: string, recovered: boolean, completed: boolean, end_time_s: number}}[]} */
  const runs = resultJson ? JSON.parse(resultJson).runs ?? [] : [];
  const why = runs.filter((g) => !g.summary.recovered).map((g) => {
    const s = g.summary, at = (s.end_time_s / 3600).toFixed(1);
    const what = ENDED[s.status] ? `${ENDED[s.status]} at ${at} h, which ends a run (a hard violation)`
      : s.completed ? "had reached every waypoint but not yet its recovery point when the horizon came"
      : "was still on its way through its waypoints when the horizon came";
    return `Glider ${g.glider_id} ${what}.`;
  });
  return [`It ran until ${m.duration_h.toFixed(1)} h of the ${horizon.toFixed(0)} h horizon without being recovered.`, ...why,
    "Validate has the violations and the time in shallow water."].join(" ");
}

/** Runs the current experiment: its artifacts go into the store, its record into the session. */
async function run(/** @type {Store} */ store) {
  const session = store.state.session;
  if (!session) return;
  button("run").disabled = true;
  say("simulate-error", "");
  say("run-status", "Running…");
  try {
    const spec = structuredClone(session.spec);
    const value = await store.client.request("run", { spec: JSON.stringify(spec) }, store.progress);
    // The bundle's digest is ready before the run is shown, so a shown run is complete.
    const bundleSha = await bundleDigest(value.bundle);
    const r = runRecord(value, spec, runLabel(spec));
    session.runs.push(r);
    session.last = r;
    store.set({ result: value, bundleSha, track: parseCsv(value.files["track.csv"]), observations: parseCsv(value.files["observations.csv"]) }, "run");
    store.changed("session");
    await store.save();
    say("run-status", `Mission simulated, observed and scored in ${value.elapsedMs.toFixed(1)} ms. ${howItEnded(r, spec, value.files["result.json"])}`);
    await archiveRun(value, r.label, bundleSha);
  } catch (e) {
    const cancelled = e instanceof Error && "cancelled" in e;
    if (cancelled) say("run-status", "Cancelled; the experiment is unchanged.");
    else refuse("simulate-error", $("run"), `The run failed: ${message(e)}`);
  } finally {
    button("run").disabled = false;
    store.progress(null);
  }
}

async function varyRun(/** @type {Store} */ store) {
  say("validate-error", "");
  const session = store.state.session, hello = store.state.hello;
  const a = session?.last;
  if (!session || !hello || !a || !a.spec) { refuse("validate-error", $("vary-run"), "Run a mission first: the variant duplicates the last run."); return; }
  const factor = value("vary-factor"), v = value("vary-value");
  let spec;
  try { spec = variant(a.spec, factor, v, hello.divePresets); } catch (e) { refuse("validate-error", $("vary-value"), `Not run: ${message(e)}.`); return; }
  try {
    const got = await store.client.request("run", { spec: JSON.stringify(spec) }, store.progress);
    const b = runRecord(got, spec, `variant: ${factor} = ${v}`);
    session.runs.push(b);
    await archiveRun(got, b.label, await bundleDigest(got.bundle));
    session.compare = { a, b, factor, value: v };
    store.changed("session");
    await store.save();
  } catch (e) {
    refuse("validate-error", $("vary-run"), `The variant was not run: ${message(e)}. Your experiment is unchanged.`);
  } finally { store.progress(null); }
}

async function share(/** @type {Store} */ store) {
  let hash;
  try {
    hash = await hashFor(store.specText());
  } catch (e) {
    say("share-info", message(e));
    return;
  }
  const url = `${location.origin}${location.pathname}${hash}`;
  try { await navigator.clipboard.writeText(url); } catch { /* the link is shown below anyway */ }
  $("share-info").innerHTML = `Share link (${hash.length} characters): <a id="share-link" href="${esc(url)}">open this experiment</a>`;
}

async function revealReference(/** @type {Store} */ store) {
  try {
    const t_h = Number(value("ref-t")), depth_m = Number(value("ref-z"));
    const f = await store.client.request("revealReference", { spec: store.specText(), t_s: t_h * 3600, depth_m, n: 64 });
    store.set({ slice: { kind: "reference", value: f, role: "reference", label: "evaluator-only reference", t_s: t_h * 3600, depth_m } }, "slice");
    const [lo, hi] = valueRange(f.values);
    say("ref-info", `Evaluator-only reference at ${value("ref-t")} h, ${value("ref-z")} m: ${lo.toFixed(3)} (dark) to ${hi.toFixed(3)} (yellow).`);
    say("validate-error", "");
    sayNear($("ref-show"), "");
  } catch (e) {
    say("validate-error", message(e));
    sayNear($("ref-show"), message(e));
  }
}

/** Plays the first glider's track back to the slider's time, with a dot where it is. */
function playback(/** @type {State} */ st, /** @type {MissionMap} */ map) {
  if (!st.track) return;
  const t = Number(value("playback")) * 3600;
  const first = st.track[0].glider_id;
  /** @type {[number, number][]} */
  const pts = st.track.filter((s) => s.glider_id === first && Number(s.t_s) <= t).map((s) => [Number(s.lon_deg), Number(s.lat_deg)]);
  map.set("tracks", [{ points: pts, colour: "#0b6bcb" }]);
  const at = pts[pts.length - 1];
  if (at) map.dot(at, "#ffcc00", 6, `${value("playback")} h`);
  $("playback-time").textContent = `t = ${Number(value("playback")).toFixed(1)} h of ${input("playback").max} h`;
  setPlaybackCursor($("depth-plot"), Number(value("playback")));
}

async function checkBundle(/** @type {Store} */ store) {
  const el = input("bundle-input");
  const file = el.files?.[0];
  el.value = "";
  if (!file || !store.state.session) return;
  const session = store.state.session;
  $("bundle-check").className = "muted";
  say("bundle-check", `Checking ${file.name}…`);
  try {
    const b = await store.client.request("verifyBundle", { file });
    $("bundle-check").className = "";
    say("bundle-check", `${file.name}: verified — episode ${b.episode}, checksums, episode digest and fingerprint ${b.fingerprint} hold. Added to this session's runs.`);
    session.runs.push({ label: `imported bundle ${file.name}`, planner: "bundle", fingerprint: b.fingerprint, digest: "", metrics: b.metrics, spec: null });
    store.changed("session");
    await store.save();
  } catch (err) {
    $("bundle-check").className = "error";
    say("bundle-check", message(err));
  }
}

/**
 * Wires tabs 7–8 and keeps them in step with the store.
 * @param {Store} store
 * @param {MissionMap} map  for the playback
 */
export function bindResults(store, map) {
  const st = store.state;
  $("run").addEventListener("click", () => run(store));
  $("check-plan").addEventListener("change", async () => {
    const on = input("check-plan").checked;
    const ok = await commitIn(store, (s) => { s.check_plan = on; }, "simulate-error", "constraint policy");
    if (!ok) input("check-plan").checked = !on;
  });
  $("vary-run").addEventListener("click", () => varyRun(store));
  $("vary-factor").addEventListener("change", () => {
    /** @type {Record<string, string>} */
    const defaults = { planner: "science-astar", dive: "deep", currents: "toggle", speed: "0.3", seed: "2" };
    field("vary-value").value = defaults[value("vary-factor")];
  });
  $("share").addEventListener("click", () => share(store));
  $("ref-show").addEventListener("click", () => revealReference(store));
  $("spec-download").addEventListener("click", () => {
    const a = document.createElement("a");
    a.href = URL.createObjectURL(new Blob([store.specText()], { type: "application/json" }));
    a.download = "spec.json";
    a.click();
  });
  $("playback").addEventListener("input", () => playback(st, map));
  $("bundle-input").addEventListener("change", () => checkBundle(store));
  store.subscribe((change, state) => {
    if (change === "spec" && state.session) input("check-plan").checked = state.session.spec.check_plan !== false;
    if (change === "spec" || change === "run" || change === "restored") showStale(state);
    if (change === "run") showRun(state);
    if (change === "session") showSession(state);
    if (change === "restored") {
      showSession(state);
      const last = state.session?.last;
      if (last) {
        showMetrics(last);
        say("run-status", `Restored from your saved session: fingerprint ${last.fingerprint}. Run again to get the artifacts and the trajectory.`);
      }
    }
  });
}
