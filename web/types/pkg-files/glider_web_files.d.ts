// The files worker's view of the file readers' wasm module (web/dist/pkg-files/
// glider_web_files.js, made by wasm-bindgen with --no-typescript): the exports from
// crates/web-files/src/ lib.rs, files.rs, imports.rs and audit.rs. Written by hand, so tsc
// checks the worker's calls against this file, not against the Rust: change both together.
// Functions returning `string` return JSON; every one may throw the reader's error.

/** Loads and instantiates the wasm module; resolves once it can be used. */
export default function init(): Promise<unknown>;

/** `glider-range inspect --json` of a Slocum file with its sensor-list caches. */
export function inspectSlocum(name: string, bytes: Uint8Array, cache_names: string[], cache_texts: string[]): string;
/** `{report, csv}`: audit.json and audit.csv of the dropped or fetched files. */
export function fieldAudit(names: string[], files: Uint8Array[], resamples: number): string;
/** `glider-range inspect --json` of a file read through `read(offset, length)`. */
export function inspectRange(name: string, len: number, read: (offset: number, length: number) => Uint8Array, max_cells?: number): string;
/** `{geometry, convention, relief}` of a dropped relief file. */
export function importRelief(name: string, bytes: Uint8Array): string;
/** A COG's mission window read by range requests: `{relief, geometry, bytes_fetched, requests, file_bytes}`. */
export function importReliefRange(name: string, len: number, read: (offset: number, length: number) => Uint8Array, spec: string): string;
/** `{field, lines}`; `grid` is the mission grid's geometry (JSON); `v_name`/`v_bytes` the NEMO V-point file. */
export function importCurrents(name: string, bytes: Uint8Array, spec: string, grid: string, v_name: string | null, v_bytes: Uint8Array | null): string;
/** `{field, lines}` of one science role, in the base environment's `units`. */
export function importScience(name: string, bytes: Uint8Array, spec: string, units: string, role: string): string;
/** The plan file's `FleetPlan`. */
export function importPlan(name: string, bytes: Uint8Array, spec: string): string;

interface Freeable {
  free(): void;
}

export class WebGeoTiff implements Freeable {
  free(): void;
  static openRange(name: string, len: number, read: (offset: number, length: number) => Uint8Array, remote: boolean, max_cells?: number): WebGeoTiff;
  info(): string;
  readWindow(west_deg: number, south_deg: number, east_deg: number, north_deg: number, resolution_deg?: number | null): string;
}
