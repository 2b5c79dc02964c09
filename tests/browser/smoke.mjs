// Loads the page in Debian's headless Chromium, runs the reference mission in the wasm
// worker, and checks the fingerprint against the native golden digest. Also checks that
// bad input is reported on the page. Writes target/browser/*.png screenshots.
import { chromium } from "playwright-core";
import { createServer } from "node:http";
import { readFile, mkdir } from "node:fs/promises";
import { extname, join, normalize } from "node:path";
import { fileURLToPath } from "node:url";

const root = fileURLToPath(new URL("../../", import.meta.url));
const web = join(root, "web");
const types = { ".html": "text/html", ".js": "text/javascript", ".css": "text/css", ".wasm": "application/wasm", ".json": "application/json" };

const server = createServer(async (req, res) => {
  let path = normalize(decodeURIComponent(new URL(req.url, "http://x").pathname)).replace(/^(\.\.[/\\])+/, "");
  if (path.endsWith("/")) path += "index.html";
  try {
    const body = await readFile(join(web, path));
    res.writeHead(200, { "content-type": types[extname(path)] || "application/octet-stream" });
    res.end(body);
  } catch {
    res.writeHead(404);
    res.end();
  }
});
await new Promise((ok) => server.listen(0, "127.0.0.1", ok));
const url = `http://127.0.0.1:${server.address().port}/`;

const golden = (await readFile(join(root, "crates/core/tests/golden/csf-direct-seed1-fixed.txt"), "utf8")).match(/^fingerprint (\S+)/m)[1];
const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-vulkan=swiftshader", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
});
const failures = [];
const check = (ok, what) => { console.log(`${ok ? "ok  " : "FAIL"} ${what}`); if (!ok) failures.push(what); };
try {
  const page = await browser.newPage({ viewport: { width: 1100, height: 1300 } });
  const consoleErrors = [];
  page.on("console", (m) => m.type() === "error" && consoleErrors.push(m.text()));
  page.on("pageerror", (e) => consoleErrors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => document.getElementById("status").textContent === "Ready.", null, { timeout: 60_000 });
  check((await page.textContent("#episode-title")).includes("(csf)"), "the embedded CSF episode loads in the worker");
  check(/lower bound \d+\.\d+ h/.test(await page.textContent("#preflight")), "preflight shows the no-current lower bound");

  await page.selectOption("#dive", "fixed");
  await page.fill("#seed", "1");
  await page.click("#run");
  await page.waitForFunction(() => document.getElementById("status").textContent.startsWith("Mission simulated"), null, { timeout: 60_000 });
  const fingerprint = await page.textContent("#fingerprint");
  check(fingerprint === golden, `browser wasm fingerprint ${fingerprint} equals the native golden ${golden}`);
  const metrics = await page.textContent("#metrics");
  check(metrics.includes("true / true") && metrics.includes("121"), "metrics show a completed, recovered mission with 121 states");
  const links = await page.$$eval("#downloads a", (as) => as.map((a) => a.textContent));
  check(["result.json", "plan.json", "trajectory.csv", "track.csv", "observations.csv", "manifest.json"].every((n) => links.includes(n)), "all six artifacts are offered for download");
  await mkdir(join(root, "target/browser"), { recursive: true });
  await page.screenshot({ path: join(root, "target/browser/smoke-result.png"), fullPage: true });

  // Another episode and planner: the same fingerprint the 54-mission golden list holds.
  const bench = await readFile(join(root, "crates/core/tests/golden/benchmark-54.txt"), "utf8");
  const expected = bench.split("\n").find((l) => l.startsWith("dse science-astar 2 fixed ")).split(" ")[4];
  await page.selectOption("#episode-select", "dse");
  await page.waitForFunction(() => document.getElementById("episode-title").textContent.includes("(dse)"), null, { timeout: 60_000 });
  await page.selectOption("#planner", "science-astar");
  await page.fill("#seed", "2");
  await page.click("#run");
  await page.waitForFunction((fp) => document.getElementById("fingerprint").textContent !== fp, fingerprint, { timeout: 60_000 });
  await page.waitForFunction(() => document.getElementById("status").textContent.startsWith("Mission simulated"), null, { timeout: 60_000 });
  const dse = await page.textContent("#fingerprint");
  check(dse === expected, `DSE science A* seed 2 in the browser gives the benchmark's fingerprint ${expected}`);
  await page.screenshot({ path: join(root, "target/browser/smoke-dse.png"), fullPage: true });

  await page.fill("#seed", "-3");
  await page.click("#run");
  check((await page.textContent("#status")).includes("Seed must be a whole number"), "a bad seed is reported on the page");
  check(await page.isVisible("#results"), "the previous result stays on the page after bad input");
  const real = consoleErrors.filter((e) => !e.includes("favicon"));
  check(real.length === 0, `no console errors (${real.join(" | ")})`);
} finally {
  await browser.close();
  server.close();
}
if (failures.length) {
  console.error(`${failures.length} browser check(s) failed`);
  process.exit(1);
}
