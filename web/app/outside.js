// The page's door for outside planners in JavaScript: the planner's module runs in
// sandbox.html, an <iframe sandbox="allow-scripts"> without same-origin rights, so it
// cannot read the page's IndexedDB, localStorage, the session, the spec or its seeds; it
// is handed only the sealed planner view (docs/planner-view.md). Its answer comes back as
// text and the core checks it as the protocol's `plan` answer (glider-range-planner/1).

/** Milliseconds a planner may take before the sandbox is removed (the CLI's default). */
export const PLANNER_TIMEOUT_MS = 10_000;

/**
 * Runs `code` (an ES module exporting `plan(view, request)`) on `view` in a fresh sandbox.
 * @param {string} code
 * @param {string} view  planner-view.json text
 * @param {string[]} gliders
 * @param {number} seed
 * @param {number} [timeoutMs]
 * @returns {Promise<{name: string, version: string, plans: string}>}
 */
export function planInSandbox(code, view, gliders, seed, timeoutMs = PLANNER_TIMEOUT_MS) {
  const frame = document.createElement("iframe");
  frame.setAttribute("sandbox", "allow-scripts");
  frame.hidden = true;
  frame.title = "outside planner sandbox";
  frame.src = "sandbox.html";
  const id = `${Date.now()}-${Math.random()}`;
  return new Promise((resolve, reject) => {
    const end = (/** @type {() => void} */ settle) => {
      clearTimeout(timer);
      removeEventListener("message", onMessage);
      frame.remove();
      settle();
    };
    const timer = setTimeout(() => end(() => reject(new Error(`the planner did not answer within ${timeoutMs / 1000} s`))), timeoutMs);
    const onMessage = (/** @type {MessageEvent} */ e) => {
      if (e.source !== frame.contentWindow || !e.data) return;
      const m = e.data;
      if (m.type === "ready") frame.contentWindow?.postMessage({ type: "plan", id, code, view, gliders, seed }, "*");
      else if (m.id !== id) return;
      else if (m.type === "plan") end(() => resolve({ name: m.name, version: m.version, plans: m.plans }));
      else end(() => reject(new Error(String(m.message))));
    };
    addEventListener("message", onMessage);
    document.body.append(frame);
  });
}
