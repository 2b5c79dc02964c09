// The worker side of the page's worker protocol (protocol.js is the page's side), shared
// by the science and files workers:
//
// Request  {v: 1, id, op, args}
// Replies  {v: 1, id, kind: "progress", stage, done, total}
//          {v: 1, id, kind: "ok", value}
//          {v: 1, id, kind: "error", message, code?}   (code: a refusal's kind, docs/page.md)
// A request with another protocol version is answered with an error naming both.

export const PROTOCOL = 1;

/** Why a request failed, as the page shows it (wasm errors are Errors, others as they are). */
export const message = (/** @type {any} */ e) => String(e && e.message ? e.message : e);

/**
 * Reports progress on request `id`.
 * @param {number} id
 * @param {string} stage
 * @param {number} done
 * @param {number} total
 */
export function progress(id, stage, done, total) {
  postMessage({ v: PROTOCOL, id, kind: "progress", stage, done, total });
}

/**
 * Answers the page's requests with `ops[op](args, id)` once `ready` has resolved; an
 * unknown op, a failed load or a throwing op is answered with its message. `first`, when
 * given, sees every request before `ready` is awaited (the science worker starts loading
 * its wasm at the first one).
 * @template A
 * @param {Promise<unknown>} ready
 * @param {Record<string, (args: A, id: number) => unknown>} ops
 * @param {(op: string, args: A | undefined) => void} [first]
 */
export function serve(ready, ops, first) {
  onmessage = async (event) => {
    /** @type {{v?: number, id?: number, op?: string, args?: A}} */
    const { v, id = 0, op = "", args } = event.data || {};
    if (v !== PROTOCOL) {
      postMessage({ v: PROTOCOL, id, kind: "error", message: `protocol version ${v} is not ${PROTOCOL}` });
      return;
    }
    first?.(op, args);
    try {
      await ready;
      const fn = ops[op];
      if (!fn) throw new Error(`unknown request \`${op}\``);
      const value = await fn(args || /** @type {A} */ ({}), id);
      postMessage({ v: PROTOCOL, id, kind: "ok", value });
    } catch (e) {
      const code = /** @type {{code?: unknown}} */ (e)?.code;
      postMessage({ v: PROTOCOL, id, kind: "error", message: message(e), ...(code ? { code: String(code) } : {}) });
    }
  };
}
