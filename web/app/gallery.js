// The run gallery: every run of the session in one table (Validate), each with "Show"
// (its track on the map, its depth plot, plan versus track, metrics and downloads, from
// the archived artifacts) and "Overlay" (two runs drawn together on the map with a legend,
// their metrics side by side, and "Export the comparison": both bundles and the
// difference table in one zip, written by the core exactly as `glider-range compare`).
// Every run's artifacts are archived in this browser (persist.js), within the browser's
// storage estimate: when it is nearly full the page says so and offers the oldest runs
// for removal, and the run's summary stays in the session either way.
import { $, button, esc, say } from "./dom.js";
import { deleteRun, getRun, listRuns, putRun, storageEstimate } from "./persist.js";

/** @typedef {import("./store.js").Store} Store */
/** @typedef {import("./store.js").State} State */
/** @typedef {import("./map.js").MissionMap} MissionMap */
/** @typedef {import("./types.js").RunRecord} RunRecord */
/** @typedef {import("./types.js").RunValue} RunValue */

/** Above this share of the quota a run is not archived until older ones are removed. */
const FULL = 0.9;
const OVERLAY_COLOURS = ["#0b6bcb", "#d62728"];
/** The runs (indices into the session's runs) drawn together. */
/** @type {number[]} */
let overlay = [];

const message = (/** @type {unknown} */ e) => (e instanceof Error ? e.message : String(e));
const mb = (/** @type {number} */ b) => `${(b / 1e6).toFixed(1)} MB`;

/** Rows of a CSV artifact by column name. */
export function parseCsv(/** @type {string} */ text) {
  const [header, ...rows] = text.trim().split("\n");
  const keys = header.split(",");
  return rows.map((r) => Object.fromEntries(r.split(",").map((v, i) => [keys[i], v])));
}

/** SHA-256 (hex) of a bundle. */
export async function bundleDigest(/** @type {Uint8Array} */ bytes) {
  const h = new Uint8Array(await crypto.subtle.digest("SHA-256", /** @type {Uint8Array<ArrayBuffer>} */ (bytes)));
  return [...h].map((b) => b.toString(16).padStart(2, "0")).join("");
}

/** Bytes a run takes in the archive (its texts as UTF-16, as IndexedDB keeps strings, and the bundle). */
export function runBytes(/** @type {RunValue} */ value) {
  return Object.values(value.files).reduce((n, t) => n + 2 * t.length, 0) + value.bundle.length;
}

/** Offers the oldest archived runs for removal, after saying why. */
async function offerRemoval(/** @type {string} */ why) {
  const old = (await listRuns()).slice(0, 3);
  const el = $("gallery-storage");
  el.className = "error";
  el.innerHTML = `${esc(why)} ${old.length ? `Remove the oldest runs' artifacts to keep new ones (their summaries stay in the table):
    <button type="button" id="gallery-free">Remove ${old.length} oldest (${esc(old.map((r) => r.label).join("; "))})</button>` : ""}`;
  $("gallery-free")?.addEventListener("click", async () => {
    for (const r of old) await deleteRun(r.fingerprint);
    el.className = "muted";
    say("gallery-storage", `Removed ${old.length} runs' artifacts. New runs are archived again.`);
  });
}

/**
 * Archives a run's artifacts, unless the browser's storage is (nearly) full; then it says
 * so next to the gallery and offers the oldest for removal. Never throws: the run itself
 * is kept in the session either way.
 * @param {RunValue} value
 * @param {string} label
 * @param {string} bundleSha
 */
export async function archiveRun(value, label, bundleSha) {
  const bytes = runBytes(value);
  const est = await storageEstimate();
  if (est && est.usage + bytes > FULL * est.quota) {
    await offerRemoval(`This browser's storage for the page is nearly full (${mb(est.usage)} of ${mb(est.quota)}), so the artifacts of “${label}” were not kept.`);
    return false;
  }
  try {
    await putRun({ fingerprint: value.fingerprint, label, savedAt: Date.now(), bytes, value, bundleSha });
    return true;
  } catch (e) {
    await offerRemoval(`The artifacts of “${label}” could not be kept in this browser (${message(e)}).`);
    return false;
  }
}

/** Makes an archived run the shown one (its track, plots, metrics, downloads); says why not if it is gone. */
export async function showArchived(/** @type {Store} */ store, /** @type {RunRecord} */ r, quiet = false) {
  const kept = await getRun(r.fingerprint);
  if (!kept || !store.state.session) {
    if (!quiet) say("gallery-info", `“${r.label}”: its artifacts are not kept in this browser (removed, or made before runs were archived)${r.spec ? "; run it again to see its track" : ""}.`);
    return false;
  }
  const v = kept.value;
  store.state.session.last = r;
  store.set({ result: v, bundleSha: kept.bundleSha, track: parseCsv(v.files["track.csv"]), observations: parseCsv(v.files["observations.csv"]) }, "run");
  if (!quiet) say("gallery-info", `Showing “${r.label}” (run ${store.state.session.runs.indexOf(r) + 1}): its track is on the map, its plots in Simulate, its metrics above.`);
  return true;
}

/** Both overlaid runs' first-glider tracks on the map, with the legend under it. */
async function drawOverlay(/** @type {Store} */ store, /** @type {MissionMap} */ map) {
  const runs = store.state.session?.runs || [];
  const legend = $("run-legend");
  if (overlay.length < 2) { legend.innerHTML = ""; legend.hidden = true; button("gallery-export").disabled = true; return; }
  /** @type {{points: [number, number][], colour: string, width: number}[]} */
  const tracks = [];
  const items = [];
  for (const [k, i] of overlay.entries()) {
    const r = runs[i], kept = r && (await getRun(r.fingerprint));
    if (!kept) continue;
    const rows = parseCsv(kept.value.files["track.csv"]);
    const first = rows[0]?.glider_id;
    tracks.push({ points: rows.filter((s) => s.glider_id === first).map((s) => [Number(s.lon_deg), Number(s.lat_deg)]), colour: OVERLAY_COLOURS[k], width: k === 0 ? 5 : 2 });
    items.push(`<li><span class="sw" style="background:${OVERLAY_COLOURS[k]}"></span>run ${i + 1}: ${esc(r.label)}${k === 0 ? " (wide line)" : " (thin line)"}</li>`);
  }
  map.set("tracks", tracks);
  legend.innerHTML = `<li><strong>Runs drawn together</strong></li>${items.join("")}`;
  legend.hidden = false;
  button("gallery-export").disabled = tracks.length < 2;
  showSideBySide(runs[overlay[0]], runs[overlay[1]]);
}

/** The two overlaid runs' main metrics side by side. */
function showSideBySide(/** @type {RunRecord} */ a, /** @type {RunRecord} */ b) {
  /** @type {[string, keyof import("./types.js").Metrics, number][]} */
  const rows = [["recovery time (h)", "recovery_time_h", 2], ["distance over ground (km)", "executed_distance_km", 2],
    ["through the water (km)", "through_water_distance_km", 2], ["farthest off the plan (km)", "max_cross_track_km", 2],
    ["time the current saved (h)", "current_time_gain_h", 2], ["accepted observations", "accepted_observations", 0],
    ["max sampled depth (m)", "max_sampled_depth_m", 1], ["skill", "skill", 4]];
  const cell = (/** @type {unknown} */ v, /** @type {number} */ d) => (typeof v === "number" ? v.toFixed(d) : "—");
  $("gallery-compare").innerHTML = `<caption>Runs drawn together: A (blue) and B (red)</caption>
    <thead><tr><th>metric</th><th>A: ${esc(a.label)}</th><th>B: ${esc(b.label)}</th><th>B − A</th></tr></thead><tbody>${rows.map(([name, k, d]) => {
      const x = a.metrics[k], y = b.metrics[k];
      return `<tr><td>${name}</td><td>${cell(x, d)}</td><td>${cell(y, d)}</td><td>${typeof x === "number" && typeof y === "number" ? cell(y - x, d) : "—"}</td></tr>`;
    }).join("")}</tbody>`;
}

/** Exports the overlaid pair as one zip (both bundles, the difference table), made by the core. */
async function exportComparison(/** @type {Store} */ store) {
  const runs = store.state.session?.runs || [];
  const [a, b] = overlay.map((i) => runs[i]);
  const [ka, kb] = await Promise.all([getRun(a.fingerprint), getRun(b.fingerprint)]);
  if (!ka || !kb) { say("gallery-info", "Both runs' artifacts must be kept in this browser to export them."); return; }
  try {
    const name = (/** @type {RunRecord} */ r) => `${r.planner}-${r.fingerprint.slice(7, 15)}.zip`;
    const zip = await store.client.request("compareBundles", { a: { name: name(a), bytes: ka.value.bundle }, b: { name: name(b), bytes: kb.value.bundle } });
    const link = document.createElement("a");
    link.href = URL.createObjectURL(new Blob([/** @type {Uint8Array<ArrayBuffer>} */ (zip)], { type: "application/zip" }));
    link.download = `comparison-${a.fingerprint.slice(7, 13)}-${b.fingerprint.slice(7, 13)}.zip`;
    link.textContent = link.download;
    $("gallery-download").replaceChildren("Comparison: ", link, ` (${zip.length} bytes: a.zip, b.zip, difference.csv, comparison.json)`);
  } catch (e) { say("gallery-info", `Not exported: ${message(e)}`); }
}

/** The table of every run, with Show and Overlay. */
function render(/** @type {State} */ st) {
  const runs = st.session?.runs || [];
  const body = $("runs").querySelector("tbody");
  if (!body) return;
  const fmt = (/** @type {number | null} */ v, d = 4) => (v == null ? "—" : v.toFixed(d));
  body.innerHTML = runs.map((r, k) => `<tr${st.session?.last === r ? ' class="shown"' : ""}><td>${k + 1}</td><td>${esc(r.label)}</td><td>${esc(r.planner)}</td>
    <td>${fmt(r.metrics.skill)}</td><td>${r.metrics.executed_distance_km.toFixed(2)}</td><td>${r.metrics.recovered}</td>
    <td><button type="button" class="small" data-show="${k}">Show run ${k + 1}</button>
      <label class="small"><input type="checkbox" data-overlay="${k}"${overlay.includes(k) ? " checked" : ""}> overlay</label></td>
    <td><code>${esc(r.fingerprint.slice(0, 19))}…</code></td></tr>`).join("");
}

/**
 * Wires the gallery, and brings the last run's artifacts back after a reload.
 * @param {Store} store
 * @param {MissionMap} map
 */
export function bindGallery(store, map) {
  $("runs").addEventListener("click", async (e) => {
    const t = e.target;
    if (!(t instanceof HTMLElement)) return;
    const runs = store.state.session?.runs || [];
    if (t.dataset.show != null) {
      overlay = [];
      await drawOverlay(store, map);
      await showArchived(store, runs[Number(t.dataset.show)]);
      render(store.state);
      $("runs").querySelector(`[data-show="${t.dataset.show}"]`)?.closest("tr")?.querySelector("button")?.focus();
    } else if (t instanceof HTMLInputElement && t.dataset.overlay != null) {
      const k = Number(t.dataset.overlay);
      overlay = t.checked ? [...overlay.filter((i) => i !== k), k].slice(-2) : overlay.filter((i) => i !== k);
      render(store.state);
      $("runs").querySelector(`[data-overlay="${k}"]`)?.closest("label")?.querySelector("input")?.focus();
      say("gallery-info", overlay.length < 2 ? "Tick a second run to draw both on the map." : "");
      await drawOverlay(store, map);
    }
  });
  $("gallery-export").addEventListener("click", () => exportComparison(store));
  store.subscribe((change, st) => {
    if (change === "session" || change === "run") render(st);
    if (change === "restored") {
      render(st);
      const last = st.session?.last;
      if (last) showArchived(store, last, true).then((ok) => {
        if (ok) say("run-status", `Restored from your saved session with its artifacts: “${last.label}”, fingerprint ${last.fingerprint}.`);
      });
    }
  });
}
