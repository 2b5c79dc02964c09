// The page's door for outside planners in JavaScript: the planner's module runs in
// sandbox.html, an <iframe sandbox="allow-scripts"> without same-origin rights, so it
// cannot read the page's IndexedDB, localStorage, the session, the spec or its seeds; it
// is handed only the sealed planner view (docs/planner-view.md) and, for a closed-loop
// planner, the surfacing messages. Its answers come back as text and the core checks them
// as the protocol's answers (glider-range-planner/1).

/** Milliseconds a planner may take per call before the sandbox is removed (the CLI's default). */
export const PLANNER_TIMEOUT_MS = 10_000;

/**
 * A planner session in a fresh sandbox: `plan` once, then `surfacing` for each question of
 * a closed-loop planner, then `close`. A call that times out closes the session (removing
 * the frame ends its worker); a planner's error rejects that call.
 * @param {number} [timeoutMs]
 */
export function openSandbox(timeoutMs = PLANNER_TIMEOUT_MS) {
  const frame = document.createElement("iframe");
  frame.setAttribute("sandbox", "allow-scripts");
  frame.hidden = true;
  frame.title = "outside planner sandbox";
  frame.src = "sandbox.html";
  /** @type {Map<string, {resolve: (m: any) => void, reject: (e: Error) => void}>} */
  const waiting = new Map();
  let counter = 0;
  /** @type {() => void} */
  let close = () => {};
  const ready = new Promise((resolve) => {
    const onMessage = (/** @type {MessageEvent} */ e) => {
      if (e.source !== frame.contentWindow || !e.data) return;
      if (e.data.type === "ready") { resolve(undefined); return; }
      const w = waiting.get(e.data.id);
      if (!w) return;
      waiting.delete(e.data.id);
      if (e.data.type === "error") w.reject(new Error(String(e.data.message)));
      else w.resolve(e.data);
    };
    addEventListener("message", onMessage);
    close = () => {
      removeEventListener("message", onMessage);
      frame.remove();
      const pending = [...waiting.values()];
      waiting.clear();
      for (const w of pending) w.reject(new Error("the planner's sandbox was closed"));
    };
  });
  document.body.append(frame);
  /** @param {object} message */
  const call = async (message) => {
    await ready;
    const id = `call-${++counter}`;
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => {
        waiting.delete(id);
        close();
        reject(new Error(`the planner did not answer within ${timeoutMs / 1000} s`));
      }, timeoutMs);
      waiting.set(id, {
        resolve: (m) => { clearTimeout(timer); resolve(m); },
        reject: (e) => { clearTimeout(timer); reject(e); },
      });
      frame.contentWindow?.postMessage({ ...message, id }, "*");
    });
  };
  return {
    /**
     * Runs the module's `plan(view, request)`.
     * @param {string} code  the ES module's text
     * @param {string} view  planner-view.json text
     * @param {string[]} gliders
     * @param {number} seed
     * @returns {Promise<{name: string, version: string, closedLoop: boolean, plans: string}>}
     */
    plan: (code, view, gliders, seed) => call({ type: "plan", code, view, gliders, seed }),
    /**
     * The module's `onSurfacing(state)` answer as JSON text.
     * @param {object} state  the protocol's surfacing request
     * @returns {Promise<string>}
     */
    surfacing: async (state) => (await call({ type: "surfacing", state: JSON.stringify(state) })).answer,
    close: () => close(),
  };
}
