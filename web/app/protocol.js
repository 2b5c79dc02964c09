// The page's side of the workers' protocol (app/serve.js is the workers' side), spoken by
// the science worker and the files worker: typed requests with ids, progress callbacks,
// and cancel by restarting the worker.
import { PROTOCOL } from "./serve.js";

/** The science worker's module: boot.js's client and the pools of workers run it. */
export const SCIENCE_WORKER = new URL("../science-worker.js", import.meta.url);
/** Its wasm, which boot.js compiles while the worker's scripts load (build-web.sh writes it
 * beside the worker's `pkg/glider_web.js`, whose own fetch resolves the same path). */
export const SCIENCE_WASM = new URL("../pkg/glider_web_bg.wasm", import.meta.url);
/** The files worker's module: every file read (drops, imports, Inspect, the field audit). */
export const FILES_WORKER = new URL("../files-worker.js", import.meta.url);

/** @typedef {import("./types.js").Replies} Replies */
/** @typedef {import("./types.js").Progress} Progress */
/**
 * @typedef {{resolve: (v: any) => void, reject: (e: Error) => void, onProgress?: (p: Progress) => void, op: string}} Pending
 * @typedef {{v: number, id: number, kind: "progress", stage: string, done: number, total: number}
 *   | {v: number, id: number, kind: "ok", value: unknown}
 *   | {v: number, id: number, kind: "error", message: string, code?: string}} Reply
 */

/** A request the worker refused: the core's message, and its kind where the page acts on it. */
export class Refused extends Error {
  /** @param {string} message @param {string | undefined} code  e.g. `plan-crossing` */
  constructor(message, code) {
    super(message);
    this.code = code;
  }
}

/** A request that failed because Cancel stopped the worker. */
export class Cancelled extends Error {
  cancelled = true;
}

/** The page's client of one worker (the science worker, or the files worker): requests with
 * ids, progress, and cancel by restarting it. */
export class WorkerClient {
  /**
   * @param {URL} url  the worker's module
   * @param {{name?: string, lazy?: boolean, wasm?: Promise<WebAssembly.Module>}} [options]  the
   *   worker's name in errors; `lazy` starts it at the first request instead of now (the
   *   files worker: its wasm loads only when a file is read); `wasm`, the worker's module
   *   compiled by the page, handed to each worker it starts before any request (boot.js:
   *   the page compiles it while the worker's own scripts load; a worker given none
   *   fetches its own)
   */
  constructor(url, { name = "science", lazy = false, wasm } = {}) {
    this.url = url;
    this.name = name;
    this.wasm = wasm;
    /** @type {Promise<void>} requests wait for the module to be handed over */
    this.handed = Promise.resolve();
    this.next = 1;
    /** @type {Map<number, Pending>} */
    this.pending = new Map();
    /** @type {Worker | null} */
    this.worker = lazy ? null : this.start();
  }

  start() {
    const worker = new Worker(this.url, { type: "module" });
    if (this.wasm) {
      // A module that failed to compile here is left to the worker to fetch and report.
      const load = (/** @type {WebAssembly.Module | undefined} */ module) =>
        worker.postMessage({ v: PROTOCOL, id: 0, op: "load", args: { module } });
      this.handed = this.wasm.then(load, () => load(undefined));
    }
    worker.onmessage = (e) => this.receive(e.data);
    worker.onerror = (e) => {
      const message = `the ${this.name} worker failed: ${e.message || "could not load"}`;
      for (const p of this.pending.values()) p.reject(new Error(message));
      this.pending.clear();
    };
    return worker;
  }

  receive(/** @type {Reply} */ msg) {
    const p = this.pending.get(msg.id);
    if (!p) return;
    if (msg.v !== PROTOCOL) {
      p.reject(new Error(`worker speaks protocol ${msg.v}, page speaks ${PROTOCOL}`));
      this.pending.delete(msg.id);
    } else if (msg.kind === "progress") {
      p.onProgress?.(msg);
    } else {
      this.pending.delete(msg.id);
      if (msg.kind === "ok") p.resolve(msg.value);
      else p.reject(new Refused(msg.message, msg.code));
    }
  }

  /**
   * Sends `op` with `args`; resolves with the value or rejects with the core's message.
   * @template {keyof Replies} K
   * @param {K} op
   * @param {object} [args]
   * @param {(p: Progress) => void} [onProgress]
   * @returns {Promise<Replies[K]>}
   */
  request(op, args = {}, onProgress) {
    const id = this.next++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, onProgress, op });
      const worker = (this.worker ??= this.start());
      this.handed.then(() => worker.postMessage({ v: PROTOCOL, id, op, args }));
    });
  }

  /** Whether any request is in flight. */
  get busy() {
    return this.pending.size > 0;
  }

  /** Stops whatever runs: every pending request rejects with `cancelled`. */
  cancel() {
    this.worker?.terminate();
    for (const p of this.pending.values()) p.reject(new Cancelled(`${p.op} cancelled`));
    this.pending.clear();
    this.worker = this.start();
  }
}

/**
 * A pool of workers: runs each job (`op` with `args`) on whichever of `size` workers is
 * free, and resolves with the answers in the jobs' order.
 * @template {keyof Replies} K
 * @param {URL} url
 * @param {{op: K, args: object}[]} jobs
 * @param {number} size
 * @param {(p: {stage: string, done: number, total: number}) => void} [onProgress]
 * @returns {Promise<Replies[K][]>}
 */
export async function runJobs(url, jobs, size, onProgress) {
  const clients = Array.from({ length: Math.max(1, Math.min(size, jobs.length)) }, () => new WorkerClient(url));
  /** @type {Replies[K][]} */
  const results = new Array(jobs.length);
  let nextIndex = 0, done = 0;
  try {
    await Promise.all(clients.map(async (c) => {
      while (nextIndex < jobs.length) {
        const k = nextIndex++;
        results[k] = await c.request(jobs[k].op, jobs[k].args);
        done++;
        onProgress?.({ stage: `run ${done} of ${jobs.length}`, done, total: jobs.length });
      }
    }));
  } finally {
    clients.forEach((c) => c.worker?.terminate());
  }
  return results;
}

/**
 * A pool of workers for batches: splits `specs` (JSON text) across `size` workers, keeps order.
 * @param {URL} url
 * @param {string[]} specs
 * @param {number} size
 * @param {(p: {stage: string, done: number, total: number}) => void} [onProgress]
 * @returns {Promise<import("./types.js").BatchValue[]>}
 */
export async function runPool(url, specs, size, onProgress) {
  const runs = await runJobs(url, specs.map((spec) => ({ op: /** @type {const} */ ("batch"), args: { specs: [spec] } })), size, onProgress);
  return runs.map((r) => r[0]);
}
