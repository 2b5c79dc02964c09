// Page timings in Debian's headless Chromium, measured in the page (performance.now()):
// time to interactive (navigation start until the worker has loaded the wasm core, built
// the default experiment and planned its route, and the page is ready) over fresh page
// loads, and the reference
// mission (CSF, direct, seed 1, fixed dive) as the worker times it, over repeated runs,
// and the 54-mission benchmark (web/bench.html) on one worker and on a pool of one worker
// per core, each checked line by line against the native golden list.
// usage: node scripts/bench/page.mjs [LOADS] [RUNS]   (serves web/dist; build it first)
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { startStaticServer } from "../static-server.mjs";
import { launch } from "../../tests/browser/harness.mjs";

const root = fileURLToPath(new URL("../../", import.meta.url));
const [loads = 5, runs = 20] = process.argv.slice(2).map(Number);
const { server, url } = await startStaticServer(join(root, "web/dist"));
const browser = await launch();
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
try {
  const tti = [];
  for (let i = 0; i < loads; i++) {
    const context = await browser.newContext(); // a cold cache each time
    const page = await context.newPage();
    await page.goto(url);
    await page.waitForFunction(() => document.body.dataset.ready === "true", null, { polling: 5, timeout: 60_000 });
    tti.push(await page.evaluate(() => performance.now()));
    if (i === 0) {
      const marks = await page.evaluate(() => Object.fromEntries(performance.getEntriesByType("mark").map((m) => [m.name, Math.round(m.startTime)])));
      console.log(JSON.stringify({ workload: "time_to_interactive_stages", ...marks }));
    }
    await context.close();
  }
  console.log(JSON.stringify({ workload: "time_to_interactive", loads, median_ms: median(tti), all_ms: tti.map((x) => Math.round(x)) }));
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
}
