// The outside-planner sandbox (sandbox.html in an <iframe sandbox="allow-scripts">, so an
// opaque origin). One frame is one planner session: on `plan` it starts a Worker (a
// classic one: an opaque origin may not start a module worker from a blob URL), which
// imports the planner's module from a blob URL and calls `plan(view, request)`; on each
// `surfacing` the same worker calls the module's `onSurfacing(state)`, so a closed-loop
// planner keeps its state between surfacings. Answers go back as JSON text. The worker,
// not this frame, runs the planner, so one that never returns cannot block the page: the
// page removes the frame at its timeout, which ends the worker. Nothing else crosses.

const WORKER = `
let mod = null;
self.onmessage = async (e) => {
  const m = e.data;
  try {
    if (m.type === "plan") {
      mod = await import(m.codeUrl);
      if (typeof mod.plan !== "function") throw new Error("the module exports no plan(view, request) function");
      const plans = await mod.plan(JSON.parse(m.view), { gliders: m.gliders, seed: m.seed });
      self.postMessage({ type: "plan", name: String(mod.name ?? "js-planner"), version: String(mod.version ?? "0"),
        closedLoop: typeof mod.onSurfacing === "function", plans: JSON.stringify(plans) });
    } else if (m.type === "surfacing") {
      const answer = await mod.onSurfacing(JSON.parse(m.state));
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
    const codeUrl = URL.createObjectURL(new Blob([e.data.code], { type: "text/javascript" }));
    worker = new Worker(workerUrl);
    worker.onerror = (err) => { err.preventDefault(); parent.postMessage({ id, type: "error", message: err.message || "the planner module failed to load" }, "*"); };
    worker.onmessage = (m) => parent.postMessage({ id: current, ...m.data }, "*");
    current = id;
    worker.postMessage({ type, codeUrl, view: e.data.view, gliders: e.data.gliders, seed: e.data.seed });
  } else if (type === "surfacing" && worker) {
    current = id;
    worker.postMessage({ type, state: e.data.state });
  }
});
parent.postMessage({ type: "ready" }, "*");
