// The files worker: every file the page reads — dropped files inspected, imported for the
// tabs or audited, and remote COGs — read here with the file readers' own wasm
// (pkg-files/, glider_web_files), behind the page's worker protocol (app/serve.js). The
// page starts it the first time a file is read, so the readers never load with the page.
// Files are read where they are, in slices: a dropped File through FileReaderSync on
// blob.slice, a URL through synchronous HTTP Range requests (allowed in workers), so a
// large file is never loaded whole into the tab.
import { httpLength, httpReader } from "./app/http.js";
import { serve } from "./app/serve.js";
import init, {
  WebGeoTiff, fieldAudit, importCurrents, importPlan, importRelief, importReliefRange, importScience, inspectRange, inspectSlocum,
} from "./pkg-files/glider_web_files.js";

/** @type {WebGeoTiff | null} the COG the Inspect tab opened */
let cog = null;

/** @typedef {import("./app/http.js").RangeReader} RangeReader */
/** @typedef {{file: File, caches: File[], files: File[], urls: string[], resamples: number, url: string, spec: string,
 *   context: {grid: unknown, units: string}, vFile: File | null, role: string,
 *   west: number, south: number, east: number, north: number, resolution?: number}} Args  every op's arguments, by name */

/** @returns {RangeReader} */
function fileReader(/** @type {File} */ file) {
  const frs = new FileReaderSync();
  return (offset, length) => new Uint8Array(frs.readAsArrayBuffer(file.slice(offset, offset + length)));
}

function read(/** @type {File} */ file) {
  return new Uint8Array(new FileReaderSync().readAsArrayBuffer(file));
}

const SLOCUM = /\.[sdte][bc]d$/i;
const last = (/** @type {string} */ url) => url.split("/").pop() ?? url;

/** @type {Record<string, (args: Args) => unknown>} */
const OPS = {
  inspect: async ({ file, caches = [] }) => {
    const t0 = performance.now();
    // Slocum binaries are small: read whole, with any .cac caches dropped beside them.
    const report = SLOCUM.test(file.name)
      ? inspectSlocum(file.name, read(file), caches.map((c) => c.name), await Promise.all(caches.map((c) => c.text())))
      : inspectRange(file.name, file.size, fileReader(file));
    return { report: JSON.parse(report), elapsedMs: performance.now() - t0 };
  },
  fieldAudit: async ({ files = [], urls = [], resamples }) => {
    // A deployment's flight files are small (about a megabyte): read whole. Examples are
    // fetched by URL, dropped files read from their blobs.
    const t0 = performance.now();
    const names = files.map((f) => f.name), bytes = files.map(read);
    for (const url of urls) {
      const r = await fetch(url);
      if (!r.ok) throw new Error(`${url}: ${r.status} ${r.statusText}`);
      names.push(last(url));
      bytes.push(new Uint8Array(await r.arrayBuffer()));
    }
    const out = JSON.parse(fieldAudit(names, bytes, resamples));
    return { report: out.report, csv: out.csv, elapsedMs: performance.now() - t0 };
  },
  openCog: ({ url }) => {
    cog?.free();
    cog = null;
    cog = WebGeoTiff.openRange(last(url), httpLength(url), httpReader(url), true);
    return JSON.parse(cog.info());
  },
  cogWindow: ({ west, south, east, north, resolution }) => {
    if (!cog) throw new Error("open a COG first");
    const t0 = performance.now();
    return { window: JSON.parse(cog.readWindow(west, south, east, north, resolution)), elapsedMs: performance.now() - t0 };
  },
  importRelief: ({ file }) => JSON.parse(importRelief(file.name, read(file))),
  importReliefUrl: ({ url, spec }) => JSON.parse(importReliefRange(last(url), httpLength(url), httpReader(url), spec)),
  importCurrents: ({ file, spec, context, vFile }) =>
    JSON.parse(importCurrents(file.name, read(file), spec, JSON.stringify(context.grid), vFile?.name ?? null, vFile ? read(vFile) : null)),
  importScience: ({ file, spec, context, role }) => JSON.parse(importScience(file.name, read(file), spec, context.units, role)),
  importPlan: ({ file, spec }) => JSON.parse(importPlan(file.name, read(file), spec)),
};

serve(init(), OPS);
