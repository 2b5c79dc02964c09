// An outside planner in the page, as a user brings one: Routes → "run your own planner
// here" with an ES module or a Python file. A hostile module that tries to read the page's
// IndexedDB, localStorage, caches, the parent page and the session's spec gets nothing and
// its error is shown, the previous route kept; a module with no plan() and one that never
// returns (the sandbox is removed at the timeout) are refused the same way; then
// examples/planners/lawnmower.mjs plans in the sandbox and answers at every surfacing
// (closed loop), its mission runs, and its fingerprint equals the CLI's for the same spec
// with the same file run under node (`run --spec S --planner-cmd "node
// examples/planners/lawnmower.mjs"`): the same answers through both doors. Python: a file
// importing numpy is refused with a message naming it; examples/planners/greedy_uncertainty.py
// runs in Pyodide, closed loop, with the same fingerprint as `--planner-cmd "python3 …"`
// (CPython), and so does the learned planner python/glider_range/policy.py (its trained
// weights, standard library only); then offline (the network cut, the page reloaded from its
// service worker) greedy_uncertainty.py runs again in the sandbox, Pyodide handed over as
// cached bytes, with the same fingerprint; a Python planner that raises mid-mission is
// reported in the tab and its run is the CLI's. Screenshots:
// target/browser/planner-lawnmower.png, planner-policy.png, planner-python-offline.png.
import { execFileSync } from "node:child_process";
import { readFile, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { startStaticServer } from "../../scripts/static-server.mjs";
import { checks, launch, workspace } from "./harness.mjs";

const { root, out, cli } = await workspace();

const HOSTILE = `
export const name = "nosy";
export const version = "1";
async function tryIt(what, f) {
  try { const v = await f(); return what + ": GOT " + String(v).slice(0, 60); } catch (e) { return what + ": denied (" + (e && e.name) + ")"; }
}
export async function plan(view) {
  const seen = [
    await tryIt("indexedDB", () => new Promise((ok, no) => { const r = indexedDB.open("glider-range"); r.onsuccess = () => ok(r.result.objectStoreNames.length + " stores"); r.onerror = () => no(r.error); })),
    await tryIt("localStorage", () => self.localStorage.length),
    await tryIt("caches", () => caches.keys()),
    await tryIt("parent", () => self.parent.document.title),
    await tryIt("spec", () => { if (!("seed" in view) && !("route" in view) && !("science" in view)) throw new TypeError("absent"); return "in the view"; }),
  ];
  throw new Error(seen.join("; "));
}`;

/** Keeps its plan until a refreshed forecast arrives, then aims 2 km up the forecast's mean current from recovery. */
const FORECAST_FOLLOWER = `
export const name = "forecast-follower";
export const version = "1";
const home = new Map();
export function plan(view, request) {
  for (const g of view.mission.fleet) home.set(g.id, g.recovery);
  return request.gliders.map((id) => ({ glider_id: id, waypoints: [home.get(id)] }));
}
export function onSurfacing(state) {
  if (!state.forecast) return { type: "keep" };
  const { u_mps, v_mps } = state.forecast.currents.field;
  let su = 0, sv = 0;
  for (let k = 0; k < u_mps.length; k++) if (u_mps[k] !== null && v_mps[k] !== null) { su += u_mps[k]; sv += v_mps[k]; }
  const n = Math.hypot(su, sv) || 1, r = home.get(state.glider_id), d = 2000 / 111320;
  const up = { lon_deg: r.lon_deg - (d * su) / n / Math.cos((r.lat_deg * Math.PI) / 180), lat_deg: r.lat_deg - (d * sv) / n };
  return { type: "replace", waypoints: [up, r] };
}
async function main() {
  const { createInterface } = await import("node:readline");
  const { readFile } = await import("node:fs/promises");
  for await (const line of createInterface({ input: process.stdin })) {
    const m = JSON.parse(line);
    const answer = m.type === "hello" ? { type: "hello", name, version, capabilities: ["plan", "surfacing"] }
      : m.type === "plan" ? { type: "plan", plans: plan(JSON.parse(await readFile(m.view_path, "utf8")), { gliders: m.gliders, seed: m.seed }) }
      : onSurfacing(m);
    process.stdout.write(JSON.stringify(answer) + "\\n");
  }
}
if (globalThis.process?.argv?.[1]?.endsWith("planner-forecast.mjs")) main();
`;

const { server, url } = await startStaticServer(join(root, "web/dist"));
const browser = await launch();
const { check, watch, consoleErrors, finish } = checks();
const until = (page, fn, arg, timeout = 90_000) => page.waitForFunction(fn, arg, { timeout });
const tab = (page, name) => page.getByRole("tab", { name }).click();
/** Runs the mission in Simulate; the page's fingerprint. */
const simulate = async (page) => {
  await tab(page, "7 Simulate");
  await page.getByRole("button", { name: "Run mission" }).click();
  await until(page, () => document.getElementById("run-status").textContent.startsWith("Mission simulated"));
  return (await page.textContent("#fingerprint")).trim();
};
/** Downloads the page's spec.json as NAME-spec.json and flies it with `command`'s answers through the CLI; its fingerprint. */
const cliFingerprint = async (page, name, command) => {
  await tab(page, "8 Validate");
  const [dl] = await Promise.all([page.waitForEvent("download"), page.getByRole("button", { name: "Download spec.json" }).click()]);
  const spec = join(out, `${name}-spec.json`);
  await dl.saveAs(spec);
  const dir = join(out, `${name}-cli`);
  execFileSync(cli, ["run", "--spec", spec, "--planner-cmd", command, "--out", dir], { encoding: "utf8", stdio: "pipe" });
  return JSON.parse(await readFile(join(dir, "result.json"), "utf8")).fingerprint;
};

try {
  const context = await browser.newContext({ viewport: { width: 1366, height: 850 }, acceptDownloads: true });
  const page = await context.newPage();
  watch(page);
  await page.goto(url);
  await until(page, () => document.body.dataset.ready === "true");
  await tab(page, "6 Mission");
  await page.getByLabel("Gliders in the fleet").fill("1");
  await page.getByRole("button", { name: "Apply mission" }).click();
  await until(page, () => !document.getElementById("preflight").textContent.includes("glider 2 ("));
  await tab(page, "5 Routes");
  const rows = () => page.locator("#waypoints tbody tr").count();
  const before = await rows();

  const refused = async (file, code) => {
    const path = join(out, file);
    await writeFile(path, code);
    await page.evaluate(() => { document.getElementById("routes-error").textContent = ""; });
    await page.setInputFiles("#planner-js", path);
    await until(page, () => document.getElementById("routes-error").textContent.length > 0, null, 30_000);
    return page.textContent("#routes-error");
  };
  const nosy = await refused("planner-nosy.mjs", HOSTILE);
  check(["indexedDB", "localStorage", "caches", "parent", "spec"].every((w) => nosy.includes(`${w}: denied`)) && !nosy.includes("GOT"),
    `a planner that reaches for the session gets nothing: ${nosy}`);
  check(await rows() === before, `and the previous route is kept (${before} waypoints)`);
  const none = await refused("planner-none.mjs", "export const name = 'empty';");
  check(none.includes("exports no plan(view, request) function") && none.includes("previous route is kept"), `a module without plan(): ${none}`);
  const t0 = Date.now();
  const stuck = await refused("planner-stuck.mjs", "export function plan() { for (;;) {} }");
  const waited = (Date.now() - t0) / 1000;
  check(stuck.includes("did not answer within 10 s") && waited < 20, `a planner that never returns is stopped at the timeout (${waited.toFixed(1)} s): ${stuck}`);
  check(await page.locator("iframe[sandbox]").count() === 0, "and its sandbox is gone");
  const alive = await page.evaluate(() => document.getElementById("route-apply") instanceof HTMLButtonElement);
  check(alive, "the page kept responding meanwhile");

  // The lawnmower example, in the sandbox.
  await page.setInputFiles("#planner-js", join(root, "examples/planners/lawnmower.mjs"));
  await until(page, () => document.getElementById("routes-info").textContent.startsWith("Planned by lawnmower 0.2"), null, 30_000);
  const info = await page.textContent("#routes-info");
  const replans = Number(/closed loop: (\d+) re-plans/.exec(info)?.[1] ?? 0);
  check(/sandboxed\): \d+ waypoints/.test(info) && (await rows()) > 2 && replans > 0,
    `the lawnmower planned in the sandbox and re-planned at surfacings (closed loop): ${info}`);
  await page.screenshot({ path: join(out, "planner-lawnmower.png") });
  const fpPage = await simulate(page);
  const fpCli = await cliFingerprint(page, "planner", `node ${join(root, "examples/planners/lawnmower.mjs")}`);
  check(fpPage.includes(fpCli), `the same planner file gives the same fingerprint in the page and under node through the CLI: ${fpCli}`);

  // Python, through Pyodide in the same sandbox.
  const numpy = await refused("planner-numpy.py", "import numpy\n\ndef plan(view, request):\n    return []\n");
  check(numpy.includes("imports 'numpy'") && numpy.includes("--planner-cmd") && numpy.includes("previous route is kept"),
    `a Python planner importing a package the page lacks is refused, naming it: ${numpy}`);
  const greedy = join(root, "examples/planners/greedy_uncertainty.py");
  /** Plans with greedy_uncertainty.py in the page and simulates; the re-plans and the fingerprint. */
  const python = async () => {
    await tab(page, "5 Routes");
    await page.evaluate(() => { for (const id of ["routes-info", "routes-error"]) document.getElementById(id).textContent = ""; });
    const t = Date.now();
    await page.setInputFiles("#planner-js", greedy);
    await until(page, () => document.getElementById("routes-info").textContent.startsWith("Planned by greedy-uncertainty 0.2")
      || document.getElementById("routes-error").textContent.length > 0, null, 120_000);
    const said = await page.textContent("#routes-info");
    const seconds = (Date.now() - t) / 1000;
    return { said, seconds, fp: await simulate(page) };
  };
  const online = await python();
  const pyReplans = Number(/closed loop: (\d+) re-plans/.exec(online.said)?.[1] ?? 0);
  check(pyReplans > 0, `greedy_uncertainty.py planned in Pyodide and re-planned at surfacings (${online.seconds.toFixed(1)} s): ${online.said}`);
  const pyCli = await cliFingerprint(page, "planner-python", `python3 ${greedy}`);
  check(online.fp.includes(pyCli), `the Python planner gives the same fingerprint in Pyodide as under CPython through the CLI: ${pyCli}`);

  // The learned planner (python/glider_range/policy.py: its trained WEIGHTS, inference in the
  // standard library only) through the same door: closed loop in Pyodide, the CLI's fingerprint.
  const learned = join(root, "python/glider_range/policy.py");
  await tab(page, "5 Routes");
  await page.evaluate(() => { for (const id of ["routes-info", "routes-error"]) document.getElementById(id).textContent = ""; });
  const tl = Date.now();
  await page.setInputFiles("#planner-js", learned);
  await until(page, () => document.getElementById("routes-info").textContent.startsWith("Planned by cem-headings 1")
    || document.getElementById("routes-error").textContent.length > 0, null, 120_000);
  const learnedSaid = await page.textContent("#routes-info");
  const learnedError = await page.textContent("#routes-error");
  const learnedReplans = Number(/closed loop: (\d+) re-plans/.exec(learnedSaid)?.[1] ?? 0);
  check(learnedSaid.startsWith("Planned by cem-headings 1") && learnedReplans > 0 && !learnedError,
    `the learned policy.py planned in Pyodide and re-planned at surfacings (${((Date.now() - tl) / 1000).toFixed(1)} s): ${learnedSaid}${learnedError}`);
  const fpLearned = await simulate(page);
  const fpLearnedCli = await cliFingerprint(page, "planner-policy", `python3 ${learned}`);
  check(fpLearned.includes(fpLearnedCli), `the learned planner gives the same fingerprint in Pyodide as under CPython through the CLI: ${fpLearnedCli}`);
  // Simulate after the run: the executed closed-loop track.
  await tab(page, "7 Simulate");
  await page.screenshot({ path: join(out, "planner-policy.png") });

  // A Python planner that raises at its first surfacing: the failure is shown, the glider
  // keeps its waypoints, and the run is the CLI's, whose process dies of the same exception
  // (the reason's words differ; the fingerprint does not hold them).
  const raiser = join(out, "planner-raise.py");
  await writeFile(raiser, [
    "import json, sys",
    "NAME, VERSION = 'raiser', '1'",
    "def plan(view, request):",
    "    fleet = {g['id']: g for g in view['mission']['fleet']}",
    "    return [{'glider_id': i, 'waypoints': [fleet[i]['deployment'], fleet[i]['recovery']]} for i in request['gliders']]",
    "def on_surfacing(state):",
    "    raise ValueError('deliberately broken')",
    "if __name__ == '__main__':",
    "    for line in sys.stdin:",
    "        m = json.loads(line)",
    "        if m['type'] == 'hello': print(json.dumps({'type': 'hello', 'name': NAME, 'version': VERSION, 'capabilities': ['plan', 'surfacing']}), flush=True)",
    "        elif m['type'] == 'plan': print(json.dumps({'type': 'plan', 'plans': plan(json.load(open(m['view_path'])), m)}), flush=True)",
    "        else: print(json.dumps(on_surfacing(m)), flush=True)",
  ].join("\n") + "\n");
  await tab(page, "5 Routes");
  await page.evaluate(() => { for (const id of ["routes-info", "routes-error"]) document.getElementById(id).textContent = ""; });
  await page.setInputFiles("#planner-js", raiser);
  await until(page, () => document.getElementById("routes-error").textContent.includes("during the mission"), null, 120_000);
  const broke = await page.textContent("#routes-error");
  check(broke.includes("failed once during the mission") && broke.includes("ValueError: deliberately broken"),
    `a Python planner that raises mid-mission is reported in the tab: ${broke}`);
  const fpRaise = await simulate(page);
  const fpRaiseCli = await cliFingerprint(page, "planner-raise", `python3 ${raiser}`);
  check(fpRaise.includes(fpRaiseCli), `and its run is the CLI's, whose process died of it: ${fpRaiseCli}`);

  // Offline: the page from its service worker, the sandbox and Pyodide from its cache.
  await until(page, () => navigator.serviceWorker.controller !== null, null, 60_000);
  await context.setOffline(true);
  await page.reload();
  await until(page, () => document.body.dataset.ready === "true");
  const offline = await python();
  check(offline.said.startsWith("Planned by greedy-uncertainty 0.2") && offline.fp.includes(pyCli),
    `offline, the Python planner runs again in the sandbox with the same fingerprint (${offline.seconds.toFixed(1)} s): ${offline.said}`);
  await tab(page, "5 Routes");
  await page.locator("#routes-info").scrollIntoViewIfNeeded();
  await page.screenshot({ path: join(out, "planner-python-offline.png") });
  await context.setOffline(false);

  // A closed-loop planner that acts only on refreshed forecasts: with a daily forecast in
  // the Currents tab it re-plans when each new issue reaches it at a surfacing, in the page
  // as through the CLI, to the same fingerprint.
  const follower = join(out, "planner-forecast.mjs");
  await writeFile(follower, FORECAST_FOLLOWER);
  await tab(page, "2 Currents");
  await page.selectOption("#forecast-mode", "forecast");
  await page.fill("#forecast-every", "24");
  await page.click("#forecast-apply");
  await until(page, () => document.getElementById("forecast-info").textContent.includes("3 forecasts"));
  await tab(page, "5 Routes");
  await page.evaluate(() => { for (const id of ["routes-info", "routes-error"]) document.getElementById(id).textContent = ""; });
  await page.setInputFiles("#planner-js", follower);
  await until(page, () => document.getElementById("routes-info").textContent.startsWith("Planned by forecast-follower 1"), null, 60_000);
  const heard = await page.textContent("#routes-info");
  check(/closed loop: [12] re-plans/.test(heard), `the planner re-planned once per refreshed forecast it received: ${heard}`);
  const fpForecast = await simulate(page);
  const fpForecastCli = await cliFingerprint(page, "planner-forecast", `node ${follower}`);
  check(fpForecast.includes(fpForecastCli), `refreshed forecasts reach it alike in the page and through the CLI: ${fpForecastCli}`);
  await tab(page, "2 Currents");
  await page.selectOption("#forecast-mode", "truth");
  await until(page, () => document.getElementById("forecast-info").textContent.includes("perfect forecast"));
  const errors = consoleErrors(["did not answer", "exports no plan", "denied", "imports 'numpy'", "deliberately broken"]);
  check(errors.length === 0, `no console errors: ${errors.join(" | ")}`);
} finally {
  await browser.close();
  server.close();
}
finish();
