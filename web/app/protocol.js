// The page's side of the science worker's protocol (see science-worker.js): typed
// requests with ids, progress callbacks, and cancel by restarting the worker.
const PROTOCOL = 1;

export class ScienceClient {
  constructor(url) {
    this.url = url;
    this.next = 1;
    this.pending = new Map();
    this.start();
  }

  start() {
    this.worker = new Worker(this.url, { type: "module" });
    this.worker.onmessage = (e) => this.receive(e.data);
    this.worker.onerror = (e) => {
      const message = `the science worker failed: ${e.message || "could not load"}`;
      for (const p of this.pending.values()) p.reject(new Error(message));
      this.pending.clear();
    };
  }

  receive(msg) {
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
      else p.reject(new Error(msg.message));
    }
  }

  /** Sends `op` with `args`; resolves with the value or rejects with the core's message. */
  request(op, args = {}, onProgress) {
    const id = this.next++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, onProgress, op });
      this.worker.postMessage({ v: PROTOCOL, id, op, args });
    });
  }

  /** Whether any request is in flight. */
  get busy() {
    return this.pending.size > 0;
  }

  /** Stops whatever runs: every pending request rejects with `cancelled`. */
  cancel() {
    this.worker.terminate();
    for (const p of this.pending.values()) {
      const e = new Error(`${p.op} cancelled`);
      e.cancelled = true;
      p.reject(e);
    }
    this.pending.clear();
    this.start();
  }
}

/** A pool of workers for batches: splits `specs` across `size` workers, keeps order. */
export async function runPool(url, specs, size, onProgress) {
  const clients = Array.from({ length: Math.max(1, Math.min(size, specs.length)) }, () => new ScienceClient(url));
  const results = new Array(specs.length);
  let nextIndex = 0, done = 0;
  try {
    await Promise.all(clients.map(async (c) => {
      while (nextIndex < specs.length) {
        const k = nextIndex++;
        [results[k]] = await c.request("batch", { specs: [specs[k]] });
        done++;
        onProgress?.({ stage: `run ${done} of ${specs.length}`, done, total: specs.length });
      }
    }));
  } finally {
    clients.forEach((c) => c.worker.terminate());
  }
  return results;
}
