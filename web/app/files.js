// The "Inspect files" tab: drop a NetCDF (classic or NetCDF-4/HDF5), GeoTIFF/COG or Slocum
// file (with its .cac caches) to see what `glider-range inspect` reports, or read a mission
// window from a Cloud-Optimized GeoTIFF on a web server without downloading it. All reading
// happens in files-worker.js (started the first time a file is read); the tab is
// independent of the experiment and of the science worker.
import { $, bindDrop, button, esc, input, value } from "./dom.js";

/**
 * `glider-range inspect --json`'s report, as far as the tab shows it.
 * @typedef {{file: string, format: string, bytes: number, sha256: string, dimensions: Record<string, number>,
 *   variables: Record<string, {shape: number[], dims?: string[], units?: string, long_name?: string, dtype: string,
 *     valid?: number, min?: number, max?: number, mean?: number, note?: string}>,
 *   raster?: {geotransform: number[], epsg?: number, nodata?: number, overviews?: unknown[]}, notes?: string[]}} Report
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
  const rows = Object.entries(r.variables).map(([name, v]) => {
    // Each length beside its dimension's name where the file names them (`time 64, lat 38`).
    const shape = v.dims?.length === v.shape.length ? v.shape.map((n, k) => `${esc(v.dims?.[k])} ${n}`) : v.shape;
    const about = [v.long_name, v.note].filter(Boolean).join("; ");
    return `<tr><td>${esc(name)}</td><td>[${shape.join(", ")}]</td><td>${esc(v.dtype)}</td><td>${esc(v.units ?? "—")}</td>` +
      `<td>${v.valid ?? "—"}</td><td>${num(v.min)}</td><td>${num(v.max)}</td><td>${num(v.mean)}</td><td class="muted">${esc(about)}</td></tr>`;
  });
  let raster = "";
  if (r.raster) {
    const g = r.raster;
    raster = `<p>Geotransform <code>${esc(JSON.stringify(g.geotransform))}</code>, EPSG <code>${esc(g.epsg ?? "none")}</code>,
      nodata <code>${esc(g.nodata ?? "none")}</code>${(g.overviews || []).length ? `, overviews ${esc(JSON.stringify(g.overviews))}` : ""}</p>`;
  }
  $("report").innerHTML =
    `<p><strong>${esc(r.file)}</strong>: <span id="report-format">${esc(r.format)}</span>, ${r.bytes} bytes, <code>${esc(r.sha256)}</code> (read in ${ms.toFixed(0)} ms)</p>
     <p>Dimensions: ${dims}</p>${raster}
     <table id="report-variables"><thead><tr><th>variable</th><th>shape</th><th>type</th><th>units</th><th>valid</th><th>min</th><th>max</th><th>mean</th><th></th></tr></thead>
     <tbody>${rows.join("")}</tbody></table>
     ${(r.notes || []).length ? `<ul>${(r.notes || []).map((n) => `<li>${esc(n)}</li>`).join("")}</ul>` : ""}`;
}

/**
 * Wires the tab's drop zone, file input and COG forms to the files worker's client.
 * @param {import("./types.js").Client} files
 */
export function bindFiles(files) {
  /**
   * Sends `op`; a bad file never clears what was shown before: only the status line changes.
   * @template {keyof import("./types.js").Replies} K
   * @param {K} op
   * @param {object} args
   * @param {(got: import("./types.js").Replies[K]) => void} then
   */
  function ask(op, args, then) {
    files.request(op, args).then(then, (e) => setFileStatus(e instanceof Error ? e.message : String(e), true));
  }

  /** Inspects the first data file of a drop; Slocum sensor-list caches (.cac) travel with it. */
  function inspect(/** @type {FileList} */ list) {
    const all = [...list];
    const caches = all.filter((f) => /\.cac$/i.test(f.name));
    const file = all.find((f) => !/\.cac$/i.test(f.name));
    if (!file) return setFileStatus("Only .cac caches were dropped: drop them together with the Slocum file they describe.", true);
    setFileStatus(`Reading ${file.name} (${file.size} bytes)…`);
    ask("inspect", { file, caches }, ({ report, elapsedMs }) => {
      showReport(/** @type {Report} */ (report), elapsedMs);
      setFileStatus(`Inspected ${report.file}.`);
    });
  }

  bindDrop("drop-zone", inspect);
  $("file-input").addEventListener("change", () => {
    const list = input("file-input").files;
    if (list?.length) inspect(list);
  });
  $("cog-open").addEventListener("click", () => {
    setFileStatus("Reading the COG header…");
    ask("openCog", { url: new URL(value("cog-url"), location.href).href }, (info) => {
      const levels = info.levels.map((l) => `${l.width}×${l.height}`).join(", ");
      $("cog-info").textContent = `${info.kind}, ${info.dtype}, levels ${levels}, nodata ${info.nodata ?? "none"}`;
      button("cog-read").disabled = false;
      setFileStatus("COG header read; choose a window.");
    });
  });
  $("cog-read").addEventListener("click", () => {
    const v = (/** @type {string} */ id) => Number(value(id));
    const res = value("cog-res") === "" ? undefined : v("cog-res");
    ask("cogWindow", { west: v("cog-w"), south: v("cog-s"), east: v("cog-e"), north: v("cog-n"), resolution: res }, ({ window: w, elapsedMs }) => {
      $("cog-result").innerHTML = `<span id="cog-summary">${w.cols}×${w.rows} nodes at ${num(w.step_deg)}°, depth ${num(w.min_depth_m)} to ${num(w.max_depth_m)} m;
        fetched ${w.bytes_fetched} of ${w.file_bytes} bytes in ${w.requests} range requests (${elapsedMs.toFixed(0)} ms)</span>
        <details><summary>provenance</summary><pre>${esc(JSON.stringify(w.provenance, null, 1))}</pre></details>`;
      setFileStatus("Window read.");
    });
  });
}
