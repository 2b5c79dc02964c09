// The outside-planner sandbox. outside.js puts this file's text in the `srcdoc` of an
// <iframe sandbox="allow-scripts">, so it runs with an opaque origin and needs no network:
// a service worker cannot serve an opaque-origin frame, so offline the page hands it
// everything as text and bytes from its own cache. One frame is one planner session: on
// `plan` it starts a Worker (a classic one: an opaque origin may not start a module worker
// from a blob URL) that loads the planner and calls its `plan`; on each `surfacing` the same
// worker calls its surfacing function, so a closed-loop planner keeps its state between
// surfacings. Two languages:
//   * JavaScript: an ES module exporting `plan(view, request)` and optionally
//     `onSurfacing(state)`, imported from a blob URL;
//   * Python: a file defining `plan(view, request)` and optionally `on_surfacing(state)`, run
//     in Pyodide, whose files arrive as bytes (`fetch` and `importScripts` in the worker are
//     answered from them, so nothing is fetched).
// Answers go back as JSON text. The worker, not this frame, runs the planner, so one that
// never returns cannot block the page: the page removes the frame at its timeout, which
// ends the worker. Nothing else crosses.

const WORKER = `
const PYODIDE_BASE = "https://pyodide.invalid/";
// The Python side of the door: the planner file becomes a module (not __main__, so a
// protocol main() does not run) and its functions are called with parsed JSON.
const ADAPTER = [
  "import json, sys, types",
  "def _load(code, filename, release):",
  "    mod = types.ModuleType(filename.rsplit('.', 1)[0])",
  "    mod.__file__ = filename",
  "    try:",
  "        exec(compile(code, filename, 'exec'), mod.__dict__)",
  "    except ModuleNotFoundError as e:",
  "        raise ImportError(f'the planner imports {e.name!r}, which the page\\\\'s Python does not have (Pyodide {release}, the standard library only, offline); a planner that needs packages runs through the CLI: glider-range run --planner-cmd \\"python3 {filename}\\"') from None",
  "    if not callable(getattr(mod, 'plan', None)):",
  "        raise TypeError('the file defines no plan(view, request) function')",
  "    return mod",
  "def _about(mod, filename):",
  "    return json.dumps({'name': str(getattr(mod, 'NAME', getattr(mod, 'name', filename))), 'version': str(getattr(mod, 'VERSION', getattr(mod, 'version', '0'))), 'closedLoop': callable(getattr(mod, 'on_surfacing', None))})",
  "def _plan(mod, view, request):",
  "    return json.dumps(mod.plan(json.loads(view), json.loads(request)))",
  "def _surfacing(mod, state):",
  "    answer = mod.on_surfacing(json.loads(state))",
  "    return json.dumps({'type': 'keep'} if answer is None else answer)",
].join("\\n");

let js = null;
let py = null;

/** Pyodide from the bytes the page sent: every URL it asks for is answered from them. */
async function startPyodide(files) {
  const blobs = {};
  for (const [name, bytes] of Object.entries(files)) {
    if (name.endsWith(".js")) blobs[name] = URL.createObjectURL(new Blob([bytes], { type: "text/javascript" }));
  }
  const local = (url) => String(url).split("/").pop();
  const load = self.importScripts.bind(self);
  self.importScripts = (...urls) => load(...urls.map((u) => blobs[local(u)] ?? u));
  self.fetch = async (url) => {
    const bytes = files[local(url)];
    if (!bytes) throw new TypeError("the sandbox has no network: " + url);
    const type = String(url).endsWith(".wasm") ? "application/wasm" : "application/octet-stream";
    return new Response(bytes, { headers: { "Content-Type": type } });
  };
  load(blobs["pyodide.js"]);
  const pyodide = await self.loadPyodide({ indexURL: PYODIDE_BASE, stdout: () => {}, stderr: () => {} });
  pyodide.runPython(ADAPTER);
  return pyodide;
}

/** A Python exception's last line (its type and message), not Pyodide's traceback. */
function pythonMessage(err) {
  const lines = String(err && err.message ? err.message : err).trim().split("\\n");
  return lines[lines.length - 1];
}

self.onmessage = async (e) => {
  const m = e.data;
  try {
    if (m.type === "plan" && m.language === "python") {
      const pyodide = await startPyodide(m.pyodide);
      const g = (name) => pyodide.globals.get(name);
      try {
        const mod = g("_load")(m.code, m.filename, pyodide.version);
        py = { mod, surfacing: g("_surfacing") };
        const about = JSON.parse(g("_about")(mod, m.filename));
        const plans = g("_plan")(mod, m.view, JSON.stringify({ gliders: m.gliders, seed: m.seed }));
        self.postMessage({ type: "plan", ...about, plans });
      } catch (err) {
        throw new Error(pythonMessage(err));
      }
    } else if (m.type === "plan") {
      js = await import(m.codeUrl);
      if (typeof js.plan !== "function") throw new Error("the module exports no plan(view, request) function");
      const plans = await js.plan(JSON.parse(m.view), { gliders: m.gliders, seed: m.seed });
      self.postMessage({ type: "plan", name: String(js.name ?? "js-planner"), version: String(js.version ?? "0"),
        closedLoop: typeof js.onSurfacing === "function", plans: JSON.stringify(plans) });
    } else if (m.type === "surfacing" && py) {
      try {
        self.postMessage({ type: "surfacing", answer: py.surfacing(py.mod, m.state) });
      } catch (err) {
        throw new Error(pythonMessage(err));
      }
    } else if (m.type === "surfacing") {
      const answer = await js.onSurfacing(JSON.parse(m.state));
      self.postMessage({ type: "surfacing", answer: JSON.stringify(answer ?? { type: "keep" }) });
    }
  } catch (err) {
    self.postMessage({ type: "error", message: String(err && err.message ? err.message : err) });
  }
};`;
const workerUrl = URL.createObjectURL(new Blob([WORKER], { type: "text/javascript" }));
/** @type {Worker | null} */
let worker = null;
/** The request being answered. */
let current = "";

addEventListener("message", (e) => {
  if (e.source !== parent || !e.data) return;
  const { id, type } = e.data;
  if (type === "plan") {
    const { code, language, filename, view, gliders, seed, pyodide } = e.data;
    const codeUrl = language === "python" ? "" : URL.createObjectURL(new Blob([code], { type: "text/javascript" }));
    worker = new Worker(workerUrl);
    worker.onerror = (err) => { err.preventDefault(); parent.postMessage({ id, type: "error", message: err.message || "the planner failed to load" }, "*"); };
    worker.onmessage = (m) => parent.postMessage({ id: current, ...m.data }, "*");
    current = id;
    const files = pyodide ?? {};
    worker.postMessage({ type, language, filename, code, codeUrl, view, gliders, seed, pyodide: files }, Object.values(files));
  } else if (type === "surfacing" && worker) {
    current = id;
    worker.postMessage({ type, state: e.data.state });
  }
});
parent.postMessage({ type: "ready" }, "*");
