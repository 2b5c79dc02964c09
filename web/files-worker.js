// The files worker: reads dropped files and remote COGs with the wasm formats reader, off
// the main thread. Files are read where they are, in slices: a dropped File through
// FileReaderSync on blob.slice, a URL through synchronous HTTP Range requests (allowed in
// workers), so a large file is never loaded whole into the tab.
import { httpLength, httpReader } from "./app/http.js";
import init, { WebGeoTiff, fieldAudit, inspectRange, inspectSlocum } from "./pkg/glider_web.js";

const ready = init();
/** @type {import("./pkg/glider_web.js").WebGeoTiff | null} */
let cog = null;

const message = (/** @type {any} */ e) => String(e && e.message ? e.message : e);

/** @typedef {import("./app/http.js").RangeReader} RangeReader */

/** @returns {RangeReader} */
function fileReader(/** @type {File} */ file) {
  const frs = new FileReaderSync();
  return (offset, length) => new Uint8Array(frs.readAsArrayBuffer(file.slice(offset, offset + length)));
}

const SLOCUM = /\.[sdte][bc]d$/i;

onmessage = async (event) => {
  /** @type {{type: "inspect", file: File, caches?: File[]} | {type: "open-cog", url: string}
   *   | {type: "field-audit", files?: File[], urls?: string[], resamples: number}
   *   | {type: "cog-window", west: number, south: number, east: number, north: number, resolution?: number}} */
  const msg = event.data;
  await ready;
  try {
    if (msg.type === "inspect" && SLOCUM.test(msg.file.name)) {
      // Slocum binaries are small: read whole, with any .cac caches dropped beside them.
      const t0 = performance.now();
      const caches = msg.caches || [];
      const texts = await Promise.all(caches.map((c) => c.text()));
      const bytes = new Uint8Array(await msg.file.arrayBuffer());
      const report = JSON.parse(inspectSlocum(msg.file.name, bytes, caches.map((c) => c.name), texts));
      postMessage({ type: "report", report, elapsedMs: performance.now() - t0 });
    } else if (msg.type === "inspect") {
      const t0 = performance.now();
      const report = JSON.parse(inspectRange(msg.file.name, msg.file.size, fileReader(msg.file)));
      postMessage({ type: "report", report, elapsedMs: performance.now() - t0 });
    } else if (msg.type === "field-audit") {
      // A deployment's flight files are small (about a megabyte): read whole. Examples are
      // fetched by URL, dropped files read from their blobs.
      const t0 = performance.now();
      const names = [], bytes = [];
      for (const f of msg.files || []) {
        names.push(f.name);
        bytes.push(new Uint8Array(await f.arrayBuffer()));
      }
      for (const url of msg.urls || []) {
        const r = await fetch(url);
        if (!r.ok) throw new Error(`${url}: ${r.status} ${r.statusText}`);
        names.push(url.split("/").pop() ?? url);
        bytes.push(new Uint8Array(await r.arrayBuffer()));
      }
      const out = JSON.parse(fieldAudit(names, bytes, msg.resamples));
      postMessage({ type: "field-audit", report: out.report, csv: out.csv, elapsedMs: performance.now() - t0 });
    } else if (msg.type === "open-cog") {
      if (cog) cog.free();
      cog = null;
      cog = WebGeoTiff.openRange(msg.url.split("/").pop() ?? "", httpLength(msg.url), httpReader(msg.url), true);
      postMessage({ type: "cog", info: JSON.parse(cog.info()) });
    } else if (msg.type === "cog-window") {
      if (!cog) throw new Error("open a COG first");
      const t0 = performance.now();
      const w = JSON.parse(cog.readWindow(msg.west, msg.south, msg.east, msg.north, msg.resolution));
      postMessage({ type: "cog-window", window: w, elapsedMs: performance.now() - t0 });
    }
  } catch (e) {
    postMessage({ type: "error", for: msg.type, message: message(e) });
  }
};
