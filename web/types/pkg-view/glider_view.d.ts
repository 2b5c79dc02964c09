// The page's view of the Mission View's wasm module (web/dist/pkg-view/glider_view.js, made
// by wasm-bindgen with --no-typescript): `WebView` from crates/view/src/web.rs, as
// view-worker.js calls it. Written by hand: change it with the Rust. Methods returning
// `string` return JSON.

/** Loads and instantiates the wasm module. */
export default function init(): Promise<unknown>;

export class WebView {
  free(): void;
  /** A view drawing on `canvas` with "webgpu" or "webgl2". */
  static create(canvas: OffscreenCanvas, backend: string): Promise<WebView>;
  /** The adapter's name (plain text). */
  adapter(): string;
  resize(width: number, height: number): void;
  set_terrain(grid: string, depth_m: Float32Array): void;
  set_field(meta: string | undefined, values: Float32Array): void;
  set_currents(json: string): void;
  set_curtain(meta: string | undefined, values: Float32Array): void;
  /** `observed` names the observations' values with their unit, for the legend. */
  set_runs(json: string, observed?: string): void;
  load_fixture(name: string): void;
  set_settings(json: string): void;
  orbit(d_heading_rad: number, d_elevation_rad: number): void;
  pan(right_frac: number, up_frac: number): void;
  zoom(factor: number): void;
  /** "mission" (the default; also "reset"), "top", "oblique", "side" or "along". */
  preset(name: string): void;
  /** The camera and the preset it is at (null once moved). */
  camera(): string;
  /** Draws a frame; the frame's counts. */
  render(): string;
  request_done(): void;
  work_done(): boolean;
  pick(px: number, py: number): string;
  legend(): string;
}
