// The outside-planner sandbox (sandbox.html in an <iframe sandbox="allow-scripts">, so an
// opaque origin): each request from the page runs the planner's ES module in a fresh
// Worker made here (a classic one: an opaque origin may not start a module worker from a
// blob URL), which imports the module from a blob URL, calls `plan(view, request)` with the
// sealed planner view and returns the plans as JSON text. The worker, not this frame,
// runs the planner, so a planner that never returns cannot block the page: the page
// removes the frame at its timeout, which ends the worker. Nothing else crosses.

const WORKER = `
self.onmessage = async (e) => {
  const { codeUrl, view, gliders, seed } = e.data;
  try {
    const mod = await import(codeUrl);
    if (typeof mod.plan !== "function") throw new Error("the module exports no plan(view, request) function");
    const plans = await mod.plan(JSON.parse(view), { gliders, seed });
    self.postMessage({ type: "plan", name: String(mod.name ?? "js-planner"), version: String(mod.version ?? "0"),
      plans: JSON.stringify(plans) });
  } catch (err) {
    self.postMessage({ type: "error", message: String(err && err.message ? err.message : err) });
  }
};`;
const workerUrl = URL.createObjectURL(new Blob([WORKER], { type: "text/javascript" }));

addEventListener("message", (e) => {
  if (e.source !== parent || !e.data || e.data.type !== "plan") return;
  const { id, code, view, gliders, seed } = e.data;
  const codeUrl = URL.createObjectURL(new Blob([code], { type: "text/javascript" }));
  const worker = new Worker(workerUrl);
  const done = (/** @type {object} */ answer) => {
    worker.terminate();
    URL.revokeObjectURL(codeUrl);
    parent.postMessage({ id, ...answer }, "*");
  };
  worker.onmessage = (m) => done(m.data);
  worker.onerror = (err) => { err.preventDefault(); done({ type: "error", message: err.message || "the planner module failed to load" }); };
  worker.postMessage({ codeUrl, view, gliders, seed });
});
parent.postMessage({ type: "ready" }, "*");
