// The page's door for outside planners in JavaScript and Python: the planner runs in the
// sandbox (sandbox.js as the srcdoc of an <iframe sandbox="allow-scripts">), which has no
// same-origin rights, so it cannot read the page's IndexedDB, localStorage, the session,
// the spec or its seeds; it is handed only the sealed planner view (docs/planner-view.md)
// and, for a closed-loop planner, the surfacing messages. Everything it runs on (its own
// code, the planner, Pyodide's files) comes from the page as text and bytes the service
// worker has cached, since no service worker can serve an opaque-origin frame: so it works
// offline. Its answers come back as text and the core checks them as the protocol's answers
// (glider-range-planner/1).

/** Milliseconds a planner may take per call before the sandbox is removed (the CLI's default). */
export const PLANNER_TIMEOUT_MS = 10_000;
/** Milliseconds more a Python planner's first call may take, for Pyodide to start. */
export const PYODIDE_START_MS = 60_000;
/** The pinned npm `pyodide` package's files that scripts/build-web.sh copies into dist/pyodide/. */
export const PYODIDE_FILES = ["pyodide.js", "pyodide.asm.js", "pyodide.asm.wasm", "python_stdlib.zip", "pyodide-lock.json"];

/** @type {Promise<string> | null} */
let sandboxText = null;
/** @type {Promise<Record<string, ArrayBuffer>> | null} */
let pyodideBytes = null;

/** @param {string} path */
async function fetched(path) {
  const res = await fetch(path);
  if (!res.ok) throw new Error(`the page could not load ${path} (HTTP ${res.status}); reload it once online`);
  return res;
}

/** The sandbox's own code, once per page. */
function sandboxCode() {
  sandboxText ??= fetched("sandbox.js").then((r) => r.text()).catch((e) => { sandboxText = null; throw e; });
  return sandboxText;
}

/** Pyodide's files as bytes, once per page (copied into each Python sandbox). */
function pyodideFiles() {
  pyodideBytes ??= Promise.all(PYODIDE_FILES.map(async (f) => [f, await (await fetched(`pyodide/${f}`)).arrayBuffer()]))
    .then(Object.fromEntries).catch((e) => { pyodideBytes = null; throw e; });
  return pyodideBytes;
}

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
  /** @type {Map<string, {resolve: (m: any) => void, reject: (e: Error) => void}>} */
  const waiting = new Map();
  let counter = 0;
  /** @type {() => void} */
  let close = () => {};
  let closed = false;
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
      closed = true;
      removeEventListener("message", onMessage);
      frame.remove();
      const pending = [...waiting.values()];
      waiting.clear();
      for (const w of pending) w.reject(new Error("the planner's sandbox was closed"));
    };
  });
  const loaded = sandboxCode().then((code) => {
    if (closed) return;
    frame.srcdoc = `<!doctype html><meta charset="utf-8"><title>glider-range planner sandbox</title><script>${code}</script>`;
    document.body.append(frame);
  });
  /**
   * @param {{type: string, language?: string} & Record<string, unknown>} message
   * @param {number} [extraMs]  allowance on top of the timeout (Pyodide's start)
   */
  const call = (message, extraMs = 0) => {
    const id = `call-${++counter}`;
    const limitMs = timeoutMs + extraMs;
    return new Promise((resolve, reject) => {
      // The clock starts now, the sandbox's start included, so nothing can wait for ever.
      const timer = setTimeout(() => {
        waiting.delete(id);
        close();
        reject(new Error(`the planner did not answer within ${limitMs / 1000} s`));
      }, limitMs);
      waiting.set(id, {
        resolve: (m) => { clearTimeout(timer); resolve(m); },
        reject: (e) => { clearTimeout(timer); reject(e); },
      });
      Promise.all([loaded, ready, message.language === "python" ? pyodideFiles() : null]).then(([, , files]) => {
        if (!waiting.has(id)) return;
        frame.contentWindow?.postMessage(files ? { ...message, id, pyodide: files } : { ...message, id }, "*");
      }, (e) => {
        const w = waiting.get(id);
        waiting.delete(id);
        w?.reject(e);
      });
    });
  };
  return {
    /**
     * Runs the planner's `plan(view, request)`: a Python file (by its name's `.py`) in
     * Pyodide, anything else as an ES module.
     * @param {string} filename
     * @param {string} code  the file's text
     * @param {string} view  planner-view.json text
     * @param {string[]} gliders
     * @param {number} seed
     * @returns {Promise<{name: string, version: string, closedLoop: boolean, plans: string}>}
     */
    plan: (filename, code, view, gliders, seed) => {
      const language = filename.endsWith(".py") ? "python" : "javascript";
      return call({ type: "plan", language, filename, code, view, gliders, seed }, language === "python" ? PYODIDE_START_MS : 0);
    },
    /**
     * The planner's `onSurfacing(state)` (Python: `on_surfacing(state)`) answer as JSON text.
     * @param {object} state  the protocol's surfacing request
     * @returns {Promise<string>}
     */
    surfacing: async (state) => (await call({ type: "surfacing", state: JSON.stringify(state) })).answer,
    close: () => close(),
  };
}
