// The page's outside-planner door (web/app/outside.js and sandbox.js) in Debian's headless
// Chromium, measured in the page with performance.now(): what the door itself costs, with
// planners that do nothing (plan: the deployment and recovery points; surfacing: keep), so
// every millisecond is the door's (Python: scripts/bench/idle_planner.py, the same file the
// process door's measurement runs). For JavaScript and for Python (Pyodide): the session's
// start and its plan call (the CSF planner view, 1 MB of JSON, in and parsed), then the
// round trip of one surfacing call (a message with 300 observations, the size of a CSF
// mission's last surfacings), median over CALLS calls.
// usage: node scripts/bench/sandbox.mjs VIEW_JSON [CALLS]   (serves web/dist; build it first)
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { startStaticServer } from "../static-server.mjs";
import { launch } from "../../tests/browser/harness.mjs";

const root = fileURLToPath(new URL("../../", import.meta.url));
const [viewPath, calls = "200"] = process.argv.slice(2);
if (!viewPath) throw new Error("usage: node scripts/bench/sandbox.mjs VIEW_JSON [CALLS]");
const view = await readFile(viewPath, "utf8");

const PLANNERS = {
  javascript: ["idle.mjs", `export const name = "idle";
export function plan(view, request) {
  return request.gliders.map((id) => { const g = view.mission.fleet.find((f) => f.id === id);
    return { glider_id: id, waypoints: [g.deployment, g.recovery] }; });
}
export function onSurfacing(state) { return { type: "keep" }; }`],
  python: ["idle_planner.py", await readFile(join(root, "scripts/bench/idle_planner.py"), "utf8")],
};

const { server, url } = await startStaticServer(join(root, "web/dist"));
const browser = await launch();
try {
  const page = await browser.newPage();
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 60_000 });
  for (const [language, [filename, code]] of Object.entries(PLANNERS)) {
    const got = await page.evaluate(async ({ filename, code, view, calls }) => {
      const { openSandbox } = await import("./app/outside.js");
      const parsed = JSON.parse(view);
      const n = 300;
      const column = (f) => Array.from({ length: n }, (_, i) => f(i));
      const state = {
        type: "surfacing", glider_id: parsed.mission.fleet[0].id, glider_index: 0, t_s: 86400, time_left_s: 86400,
        fix: parsed.mission.fleet[0].deployment, waypoints: [parsed.mission.fleet[0].recovery], active_waypoint: 0,
        observations: { t_s: column((i) => i * 300.5), lon_deg: column((i) => -87.3 + i * 1e-4), lat_deg: column((i) => 29.7 + i * 1e-4),
          depth_m: column((i) => (i % 50) * 2.1), value: column((i) => 20 + i * 1e-3), qc: column(() => 1) },
      };
      const sandbox = openSandbox();
      try {
        const t0 = performance.now();
        await sandbox.plan(filename, code, view, [state.glider_id], 1);
        const planMs = performance.now() - t0;
        const times = [];
        for (let i = 0; i < calls; i++) {
          const t = performance.now();
          await sandbox.surfacing(state);
          times.push(performance.now() - t);
        }
        times.sort((a, b) => a - b);
        return { plan_ms: planMs, surfacing_median_ms: times[Math.floor(times.length / 2)], surfacing_p90_ms: times[Math.floor(times.length * 0.9)] };
      } finally {
        sandbox.close();
      }
    }, { filename, code, view, calls: Number(calls) });
    const round = (x) => Math.round(x * 100) / 100;
    console.log(JSON.stringify({ workload: "sandbox_door", language, calls: Number(calls), view_bytes: view.length,
      plan_ms: round(got.plan_ms), surfacing_median_ms: round(got.surfacing_median_ms), surfacing_p90_ms: round(got.surfacing_p90_ms) }));
  }
} finally {
  await browser.close();
  server.close();
}
