// Page timings in Debian's headless Chromium, measured in the page (performance.now()):
// time to interactive (navigation start until the worker has loaded the wasm core, built
// the default experiment and planned its route, and the page is ready: as the harness sees
// it, and by the page's own "ready" mark) over fresh page loads, and the reference
// mission (CSF, direct, seed 1, fixed dive) as the worker times it, over repeated runs
// from the Simulate tab's button and back to back in a fresh worker,
// and the 54-mission benchmark (web/bench.html) on one worker and on a pool of one worker
// per core, each checked line by line against the native golden list.
// usage: node scripts/bench/page.mjs [LOADS] [RUNS] [--compare DIR]   (serves web/dist;
// build it first). `--compare DIR` also serves another build (a copy of an earlier
// web/dist) and alternates cold loads of the two, so both ends of a change are timed in
// one run on this noisy machine.
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { startStaticServer } from "../static-server.mjs";
import { launch } from "../../tests/browser/harness.mjs";

const root = fileURLToPath(new URL("../../", import.meta.url));
const args = process.argv.slice(2);
const at = args.indexOf("--compare");
const compare = at >= 0 ? args.splice(at, 2)[1] : null;
const [loads = 5, runs = 20] = args.map(Number);
const { server, url } = await startStaticServer(join(root, "web/dist"));
const other = compare ? await startStaticServer(compare) : null;
const browser = await launch();
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
try {
  const builds = [{ name: "web/dist", url, tti: [], marked: [] }, ...(other ? [{ name: compare, url: other.url, tti: [], marked: [] }] : [])];
  for (let i = 0; i < loads; i++) {
    for (const b of builds) {
      const context = await browser.newContext(); // a cold cache each time
      const page = await context.newPage();
      await page.goto(b.url);
      await page.waitForFunction(() => document.body.dataset.ready === "true", null, { polling: 5, timeout: 60_000 });
      b.tti.push(await page.evaluate(() => performance.now()));
      // The page's own mark, set as the map is drawn and the controls bound: the same moment
      // without the harness's polling and round trip (about 40 ms for a blank page here).
      b.marked.push(await page.evaluate(() => performance.getEntriesByName("ready")[0]?.startTime ?? NaN));
      if (i === 0) {
        const marks = await page.evaluate(() => Object.fromEntries(performance.getEntriesByType("mark").map((m) => [m.name, Math.round(m.startTime)])));
        console.log(JSON.stringify({ workload: "time_to_interactive_stages", build: b.name, ...marks }));
      }
      await context.close();
    }
  }
  for (const b of builds) {
    console.log(JSON.stringify({ workload: "time_to_interactive", build: b.name, loads, median_ms: median(b.tti), all_ms: b.tti.map((x) => Math.round(x)) }));
    if (b.marked.every(Number.isFinite)) {
      console.log(JSON.stringify({ workload: "time_to_interactive_marked", build: b.name, loads, median_ms: median(b.marked), all_ms: b.marked.map((x) => Math.round(x)) }));
    }
  }
  const page = await browser.newPage();
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 60_000 });
  await page.click("#tab-simulate");
  const times = [];
  let fingerprint = "";
  for (let i = 0; i < runs; i++) {
    await page.click("#run");
    await page.waitForFunction(() => document.getElementById("run-status").textContent.startsWith("Mission simulated") && !document.getElementById("run").disabled, null, { timeout: 60_000 });
    const status = await page.textContent("#run-status");
    times.push(Number(status.match(/in ([0-9.]+) ms/)[1]));
    fingerprint = await page.textContent("#fingerprint");
    await page.evaluate(() => { document.getElementById("run-status").textContent = ""; });
  }
  console.log(JSON.stringify({ workload: "reference_mission_in_page", runs, median_ms: median(times), fingerprint }));
  // The same mission back to back in a fresh science worker, nothing drawn between runs:
  // the wasm's own speed, apart from the page's rendering of each result on the same cores.
  const worker = await page.evaluate(async (n) => {
    const { SCIENCE_WORKER, WorkerClient } = await import("./app/protocol.js");
    const c = new WorkerClient(SCIENCE_WORKER);
    const spec = await c.request("defaultSpec", { base: "csf", dive: "fixed" });
    await c.request("build", { spec });
    await c.request("plan", { spec });
    const ms = [];
    let fp = "";
    for (let i = 0; i < n; i++) {
      const r = await c.request("run", { spec });
      ms.push(r.elapsedMs);
      fp = r.fingerprint;
    }
    c.worker?.terminate();
    return { ms, fp };
  }, Math.max(runs, 50));
  console.log(JSON.stringify({ workload: "reference_mission_in_worker", runs: worker.ms.length, median_ms: median(worker.ms), first_ms: worker.ms[0], fingerprint: worker.fp }));
  if (worker.fp !== fingerprint) process.exitCode = 1;
  const golden = await readFile(join(root, "crates/core/tests/golden/benchmark-54.txt"), "utf8");
  for (const workers of [1, 2]) {
    const b = await browser.newPage();
    await b.goto(`${url}bench.html?workers=${workers}`);
    await b.waitForFunction(() => window.benchResult, null, { timeout: 600_000 });
    const r = await b.evaluate(() => window.benchResult);
    console.log(JSON.stringify({ workload: "benchmark_54_in_page", workers: r.workers, missions: r.missions, ms: Math.round(r.ms), worker_ms: r.worker_ms.map(Math.round), fingerprints_equal_golden: r.lines === golden }));
    if (r.lines !== golden) process.exitCode = 1;
    await b.close();
  }
} finally {
  await browser.close();
  server.close();
  other?.server.close();
}
