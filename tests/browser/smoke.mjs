// Loads the page in Debian's headless Chromium, runs the reference mission in the wasm
// worker, and checks the fingerprint against the native golden digest. Also checks that
// bad input is reported on the page, that a dropped NetCDF-4 file is inspected with
// netCDF-C's statistics, and that a COG window is read by HTTP range requests without
// downloading the file. Writes target/browser/*.png screenshots.
import { chromium } from "playwright-core";
import { readFile, mkdir, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { startStaticServer } from "../../scripts/static-server.mjs";

const root = fileURLToPath(new URL("../../", import.meta.url));
const { server, url } = await startStaticServer(join(root, "web/dist"));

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
  check(["result.json", "plan.json", "trajectory.csv", "track.csv", "observations.csv", "report.md", "manifest.json"].every((n) => links.includes(n)), "all seven artifacts are offered for download");
  // The bundle made in the page's wasm is the CLI's and the native golden, byte for byte.
  const bundleGolden = (await readFile(join(root, "crates/formats/tests/golden/bundle-csf-direct-seed1-fixed.txt"), "utf8")).split(" ")[1];
  await page.waitForSelector("#bundle-digest");
  const bundleDigest = await page.textContent("#bundle-digest");
  check(bundleDigest === bundleGolden, `the page's artifact bundle ${bundleDigest} equals the native golden ${bundleGolden}`);
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#bundle-link")]);
  await mkdir(join(root, "target/browser"), { recursive: true });
  const saved = join(root, "target/browser/page-bundle.zip");
  await download.saveAs(saved);
  await page.setInputFiles("#bundle-input", saved);
  await page.waitForFunction(() => /verified|Error|not/.test(document.getElementById("bundle-check").textContent) && !document.getElementById("bundle-check").textContent.startsWith("Checking"), null, { timeout: 60_000 });
  const verified = await page.textContent("#bundle-check");
  check(verified.includes("verified") && verified.includes(fingerprint), `the downloaded bundle re-imports and verifies: ${verified}`);
  const edited = Buffer.from(await readFile(saved));
  edited[edited.length >> 1] ^= 0x40;
  const editedPath = join(root, "target/browser/edited-bundle.zip");
  await writeFile(editedPath, edited);
  await page.setInputFiles("#bundle-input", editedPath);
  await page.waitForFunction(() => document.getElementById("bundle-check").className === "error", null, { timeout: 60_000 });
  check((await page.textContent("#bundle-check")).includes("edited-bundle.zip"), `an edited bundle is refused by name: ${await page.textContent("#bundle-check")}`);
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
  // Your data: a NetCDF-4 file chosen in the file input, checked against netCDF4-python.
  const ncPath = join(root, "tests/data/formats/conformance/gom_etopo5_nc4.nc");
  const oracle = JSON.parse(await readFile(join(root, "tests/data/formats/oracle/conformance__gom_etopo5_nc4.nc.json"), "utf8")).variables.elevation;
  await page.setInputFiles("#file-input", ncPath);
  await page.waitForFunction(() => document.getElementById("file-status").textContent.startsWith("Inspected"), null, { timeout: 60_000 });
  check((await page.textContent("#report-format")) === "netCDF-4", "a dropped NetCDF-4 file is recognised as netCDF-4 (ncdump -k's name)");
  const row = await page.$$eval("#report-variables tr", (trs) => trs.map((tr) => [...tr.children].map((td) => td.textContent)).find((r) => r[0] === "elevation"));
  check(row && Number(row[3]) === oracle.valid && Number(row[4]) === oracle.min && Number(row[5]) === oracle.max
    && Math.abs(Number(row[6]) - oracle.mean) < 1e-3, `elevation in the page: valid ${row && row[3]}, min ${row && row[4]}, max ${row && row[5]}, mean ${row && row[6]} match netCDF-C (${oracle.valid}, ${oracle.min}, ${oracle.max}, ${oracle.mean})`);
  // A truncated copy: a typed error naming the problem, and the report stays.
  const bad = join(root, "target/browser/truncated.nc");
  await writeFile(bad, (await readFile(ncPath)).subarray(0, 3000));
  await page.setInputFiles("#file-input", bad);
  await page.waitForFunction(() => document.getElementById("file-status").className === "error", null, { timeout: 60_000 });
  const why = await page.textContent("#file-status");
  check(why.includes("truncated.nc"), `a truncated file is refused with a message naming it: ${why}`);
  const kept = await page.textContent("#report-format");
  check(kept === "netCDF-4", `the previous report stays after a bad file (${kept})`);
  // A window of the COG over HTTP range requests, at full resolution and from an overview.
  await page.click("#cog-open");
  await page.waitForFunction(() => !document.getElementById("cog-read").disabled, null, { timeout: 60_000 });
  check((await page.textContent("#cog-info")).includes("2160×1570, 1080×785"), `the COG's levels are listed: ${await page.textContent("#cog-info")}`);
  await page.click("#cog-read");
  await page.waitForFunction(() => document.getElementById("file-status").textContent === "Window read.", null, { timeout: 60_000 });
  const summary = await page.textContent("#cog-summary");
  const [, fetched, total] = summary.match(/fetched (\d+) of (\d+) bytes/).map(Number);
  // 3° x 2° at 1/120°: 361 x 241 nodes, plus the one-pixel margin the cut keeps each side.
  const [, cols, rows] = summary.match(/^(\d+)×(\d+) nodes/).map(Number);
  check(cols >= 361 && cols <= 365 && rows >= 241 && rows <= 245 && fetched < total / 4, `a 3°×2° window reads ${fetched} of ${total} bytes: ${summary}`);
  await page.$eval("#data", (el) => el.scrollIntoView());
  await page.screenshot({ path: join(root, "target/browser/smoke-data.png"), fullPage: true });

  // The 54-mission benchmark split over a pool of two page workers gives the golden list.
  const benchPage = await browser.newPage();
  await benchPage.goto(`${url}bench.html?workers=2`);
  await benchPage.waitForFunction(() => window.benchResult, null, { timeout: 300_000 });
  const pool = await benchPage.evaluate(() => window.benchResult);
  check(pool.missions === 54 && pool.lines === bench, `54 missions over ${pool.workers} page workers give the benchmark's golden fingerprints (${Math.round(pool.ms)} ms)`);
  await benchPage.close();

  // The site works from a sub-path: served one level up, it loads from /dist/.
  const parent = await startStaticServer(join(root, "web"));
  try {
    const sub = await browser.newPage();
    await sub.goto(`${parent.url}dist/`);
    await sub.waitForFunction(() => document.getElementById("status").textContent === "Ready.", null, { timeout: 60_000 });
    check((await sub.textContent("#episode-title")).includes("(csf)"), "the page works from a sub-path (/dist/)");
    await sub.close();
  } finally {
    parent.server.close();
  }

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
