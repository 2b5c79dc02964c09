// The page's view of the science core's wasm module (web/dist/pkg/glider_web.js, made by
// wasm-bindgen with --no-typescript): the exports the workers use, from crates/web/src/
// lib.rs and studio.rs (the file readers are pkg-files/glider_web_files.d.ts). Written by hand, so tsc checks the workers' calls
// against this file, not against the Rust: change both together. Methods returning
// `string` return JSON unless their doc comment in Rust says otherwise; every one may
// throw the core's error.

/** Loads and instantiates the wasm module (fetched beside this file, or the compiled
 * `module_or_path` given); resolves once it can be used. */
export default function init(options?: { module_or_path: WebAssembly.Module }): Promise<unknown>;

/** The built-in planners as a JSON array of `{id, version, description}`. */
export function planners(): string;
/** The OSSE generators as a JSON array of `{name, description, schema}`. */
export function science_generators(): string;
/** The analytic current generators' preset names as a JSON array. */
export function current_generators(): string;
/** Verifies a bundle: `{episode, title, fingerprint, metrics}`. */
export function verifyBundle(name: string, bytes: Uint8Array): string;
export function comparisonZip(a_name: string, a: Uint8Array, b_name: string, b: Uint8Array): Uint8Array;

interface Freeable {
  free(): void;
}

export class WebStudio implements Freeable {
  constructor();
  free(): void;
  default_spec(id: string, dive: string | null): string;
  slocum_vehicle(): string;
  saturated_kernel(): string;
  families(): string;
  robust_ocean(family: string, seed: number, planners: string, forecast_error: number): string;
  compare_rows(rows: string, family: string, baseline: string, resamples: number, bootstrap_seed: number): string;
  dive_presets(): string;
  relief_geometry(): string;
  /** m, positive down, NaN where missing, row-major. */
  relief_depths(): Float32Array;
  science_preset(kind: string, spec: string, seed: number): string;
  current_preset(kind: string, spec: string): string;
  build(spec: string): WebExperiment;
  /** `{grid, units}`: what the files worker needs of `spec` to import a file for it. */
  import_context(spec: string): string;
  /** An outside planner's answer (`plans` as JSON text) checked as the protocol's `plan` answer. */
  outside_plan(name: string, version: string, plans: string, code: string, spec: string, seed: bigint): string;
}

export class WebExperiment implements Freeable {
  free(): void;
  /** A closed-loop step: `{"waiting": surfacing}` or `{"answers": [...]}` (JSON). */
  closed_loop(answers: string): string;
  /** The episode digest (plain text). */
  digest(): string;
  summary(): string;
  grid_geometry(): string;
  depths(): Float32Array;
  mask_classes(): Uint8Array;
  current_slice(t_s: number, depth_m: number, n: number, forecast: boolean): string;
  science_slice(role: string, t_s: number, depth_m: number, n: number): string;
  science_curtain(role: string, path: string, depths_m: Float64Array): string;
  reference_slice(scored: WebResult, t_s: number, depth_m: number, n: number): string;
  segments(): string;
  preflight(): string;
  plan(): string;
  /** The sealed planner view (planner-view.json). */
  sealed_view(): string;
  run(): WebResult;
  /** The bytes `glider-range run --bundle` writes. */
  bundle(result: WebResult): Uint8Array;
}

export class WebResult implements Freeable {
  free(): void;
  /** The scientific fingerprint (plain text). */
  fingerprint(): string;
  metrics(): string;
  file_names(): string[];
  /** An artifact's text. */
  file(name: string): string;
}

export class WebBenchmark implements Freeable {
  constructor();
  free(): void;
  mission_count(): number;
  /** Fingerprint lines of missions `start..end` of the benchmark matrix (plain text). */
  run_range(start: number, end: number): string;
}
