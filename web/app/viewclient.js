// Talks to view-worker.js: one worker per canvas (a canvas can be transferred once, so a
// backend change makes a new canvas and a new worker).
export class ViewClient {
  constructor() {
    this.worker = new Worker(new URL("../view-worker.js", import.meta.url), { type: "module" });
    this.next = 1;
    /** @type {Map<number, {resolve: (v: any) => void, reject: (e: Error) => void}>} */
    this.waiting = new Map();
    this.worker.onmessage = (e) => {
      const { id, ok, value, error } = e.data;
      const w = this.waiting.get(id);
      this.waiting.delete(id);
      if (w) ok ? w.resolve(value) : w.reject(new Error(error));
    };
    this.worker.onerror = (e) => {
      for (const w of this.waiting.values()) w.reject(new Error(e.message || "the view worker failed"));
      this.waiting.clear();
    };
  }

  /**
   * Sends a message of `type` to the view worker; resolves with its answer.
   * @param {string} type
   * @param {object} [args]
   * @param {Transferable[]} [transfer]
   * @returns {Promise<any>}
   */
  request(type, args = {}, transfer = []) {
    const id = this.next++;
    return new Promise((resolve, reject) => {
      this.waiting.set(id, { resolve, reject });
      this.worker.postMessage({ id, type, ...args }, transfer);
    });
  }

  /** Opens the view on `canvas` with "webgpu" or "webgl2". */
  async open(/** @type {HTMLCanvasElement} */ canvas, /** @type {string} */ backend) {
    const offscreen = canvas.transferControlToOffscreen();
    return this.request("init", { canvas: offscreen, backend }, [offscreen]);
  }

  close() {
    this.worker.terminate();
  }
}

/** The backend to use: WebGPU where the browser has an adapter, else WebGL2. */
export async function bestBackend() {
  try {
    if (navigator.gpu && (await navigator.gpu.requestAdapter())) return "webgpu";
  } catch {
    // No WebGPU here: WebGL2 it is.
  }
  return "webgl2";
}
