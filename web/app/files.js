// The "Inspect files" tab: drop a NetCDF (classic or NetCDF-4/HDF5), GeoTIFF/COG or Slocum
// file (with its .cac caches) to see what `glider-range inspect` reports, or read a mission
// window from a Cloud-Optimized GeoTIFF on a web server without downloading it. All reading
// happens in files-worker.js, which `bindFiles` starts; the tab is independent of the
// experiment and of the science worker.
import { $, bindDrop, button, esc, input, value } from "./dom.js";

/**
 * `glider-range inspect --json`'s report, as far as the tab shows it.
 * @typedef {{file: string, format: string, bytes: number, sha256: string, dimensions: Record<string, number>,
 *   variables: Record<string, {shape: number[], dtype: string, valid?: number, min?: number, max?: number, mean?: number, note?: string}>,
 *   raster?: {geotransform: number[], epsg?: number, nodata?: number, overviews?: unknown[]}, notes?: string[]}} Report
 */
/**
 * What files-worker.js posts back.
 * @typedef {{type: "report", report: Report, elapsedMs: number}
 *   | {type: "cog", info: {kind: string, dtype: string, nodata?: number, levels: {width: number, height: number}[]}}
 *   | {type: "cog-window", elapsedMs: number, window: {cols: number, rows: number, step_deg: number, min_depth_m: number,
 *       max_depth_m: number, bytes_fetched: number, file_bytes: number, requests: number, provenance: unknown}}
 *   | {type: "error", for: string, message: string}} FilesReply
 */

// A statistic: a number, or "inf", "-inf", "nan" as the report writes infinities.
const num = (/** @type {number | string | null | undefined} */ x) =>
  (x == null ? "—" : typeof x === "string" ? x : Math.abs(x) >= 1e5 || (Math.abs(x) < 1e-3 && x !== 0) ? x.toExponential(4) : Number(x.toFixed(4)));

function setFileStatus(/** @type {string} */ text, isError = false) {
  $("file-status").textContent = text;
  $("file-status").className = isError ? "error" : "muted";
}

function showReport(/** @type {Report} */ r, /** @type {number} */ ms) {
  const dims = Object.entries(r.dimensions).map(([k, v]) => `${esc(k)} = ${v}`).join(", ") || "—";
  const rows = Object.entries(r.variables).map(([name, v]) =>
    `<tr><td>${esc(name)}</td><td>[${v.shape.join(", ")}]</td><td>${esc(v.dtype)}</td><td>${v.valid ?? "—"}</td>` +
    `<td>${num(v.min)}</td><td>${num(v.max)}</td><td>${num(v.mean)}</td><td class="muted">${esc(v.note ?? "")}</td></tr>`);
  let raster = "";
  if (r.raster) {
    const g = r.raster;
    raster = `<p>Geotransform <code>${esc(JSON.stringify(g.geotransform))}</code>, EPSG <code>${esc(g.epsg ?? "none")}</code>,
      nodata <code>${esc(g.nodata ?? "none")}</code>${(g.overviews || []).length ? `, overviews ${esc(JSON.stringify(g.overviews))}` : ""}</p>`;
  }
  $("report").innerHTML =
    `<p><strong>${esc(r.file)}</strong>: <span id="report-format">${esc(r.format)}</span>, ${r.bytes} bytes, <code>${esc(r.sha256)}</code> (read in ${ms.toFixed(0)} ms)</p>
     <p>Dimensions: ${dims}</p>${raster}
     <table id="report-variables"><thead><tr><th>variable</th><th>shape</th><th>type</th><th>valid</th><th>min</th><th>max</th><th>mean</th><th></th></tr></thead>
     <tbody>${rows.join("")}</tbody></table>
     ${(r.notes || []).length ? `<ul>${(r.notes || []).map((n) => `<li>${esc(n)}</li>`).join("")}</ul>` : ""}`;
}

/** Starts the files worker and wires the tab's drop zone, file input and COG forms. */
export function bindFiles() {
  const worker = new Worker(new URL("../files-worker.js", import.meta.url), { type: "module" });

  /** Inspects the first data file of a drop; Slocum sensor-list caches (.cac) travel with it. */
  function inspect(/** @type {FileList} */ files) {
    const all = [...files];
    const caches = all.filter((f) => /\.cac$/i.test(f.name));
    const file = all.find((f) => !/\.cac$/i.test(f.name));
    if (!file) return setFileStatus("Only .cac caches were dropped: drop them together with the Slocum file they describe.", true);
    setFileStatus(`Reading ${file.name} (${file.size} bytes)…`);
    worker.postMessage({ type: "inspect", file, caches });
  }

  worker.onmessage = (event) => {
    const m = /** @type {FilesReply} */ (event.data);
    if (m.type === "report") {
      showReport(m.report, m.elapsedMs);
      setFileStatus(`Inspected ${m.report.file}.`);
    } else if (m.type === "cog") {
      const levels = m.info.levels.map((l) => `${l.width}×${l.height}`).join(", ");
      $("cog-info").textContent = `${m.info.kind}, ${m.info.dtype}, levels ${levels}, nodata ${m.info.nodata ?? "none"}`;
      button("cog-read").disabled = false;
      setFileStatus("COG header read; choose a window.");
    } else if (m.type === "cog-window") {
      const w = m.window;
      $("cog-result").innerHTML = `<span id="cog-summary">${w.cols}×${w.rows} nodes at ${num(w.step_deg)}°, depth ${num(w.min_depth_m)} to ${num(w.max_depth_m)} m;
        fetched ${w.bytes_fetched} of ${w.file_bytes} bytes in ${w.requests} range requests (${m.elapsedMs.toFixed(0)} ms)</span>
        <details><summary>provenance</summary><pre>${esc(JSON.stringify(w.provenance, null, 1))}</pre></details>`;
      setFileStatus("Window read.");
    } else if (m.type === "error") {
      // A bad file never clears what was shown before: only the status line changes.
      setFileStatus(m.message, true);
    }
  };

  bindDrop("drop-zone", inspect);
  $("file-input").addEventListener("change", () => {
    const files = input("file-input").files;
    if (files?.length) inspect(files);
  });
  $("cog-open").addEventListener("click", () => {
    setFileStatus("Reading the COG header…");
    worker.postMessage({ type: "open-cog", url: new URL(value("cog-url"), location.href).href });
  });
  $("cog-read").addEventListener("click", () => {
    const v = (/** @type {string} */ id) => Number(value(id));
    const res = value("cog-res") === "" ? undefined : v("cog-res");
    worker.postMessage({ type: "cog-window", west: v("cog-w"), south: v("cog-s"), east: v("cog-e"), north: v("cog-n"), resolution: res });
  });
}
