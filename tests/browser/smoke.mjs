// The page's file tools and benchmarks in Debian's headless Chromium: a dropped NetCDF-4
// file is inspected with netCDF-C's statistics, a truncated one is refused by name, a COG
// window is read by HTTP range requests without downloading the file (in Inspect files, and
// as the relief of the Bathymetry tab from its URL), the 54-mission
// benchmark over a pool of page workers gives the golden list, and the site works from a
// sub-path. The guided tabs are walked by walk.mjs. Writes target/browser/smoke-*.png.
import { readFile, mkdir, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { startStaticServer } from "../../scripts/static-server.mjs";
import { WEBGPU, checks, launch } from "./harness.mjs";

const root = fileURLToPath(new URL("../../", import.meta.url));
const shared = process.env.GLIDER_SHARED_DATA || join(root, "../shared/data"); // not committed: DEVELOPERS.md
await mkdir(join(root, "target/browser"), { recursive: true });
const { server, url } = await startStaticServer(join(root, "web/dist"));

const browser = await launch(WEBGPU);
const { check, watch, consoleErrors, finish } = checks();
try {
  const page = await browser.newPage({ viewport: { width: 1100, height: 1300 } });
  watch(page);
  /** @type {string[]} */
  const requested = [];
  page.on("request", (r) => requested.push(new URL(r.url()).pathname));
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 60_000 });
  // Start-up: the science worker's wasm alone, within its budget; the file readers' wasm
  // loads with the first file read, not before.
  const info = JSON.parse(await readFile(join(root, "web/dist/build-info.json"), "utf8"));
  check(info.wasm_gzip_bytes <= 1 << 20, `the start-up wasm is ${info.wasm_gzip_bytes} bytes gzip -9 (budget 1 MiB); the file readers' ${info.files_wasm_gzip_bytes}`);
  const early = requested.filter((p) => p.endsWith(".wasm"));
  check(early.length === 1 && early[0].endsWith("pkg/glider_web_bg.wasm"), `until the page is ready it fetches one wasm: ${early.join(", ")}`);
  await page.click("#tab-files");
  const bench = await readFile(join(root, "crates/core/tests/golden/benchmark-54.txt"), "utf8");
  // Your data: a NetCDF-4 file chosen in the file input, checked against netCDF4-python.
  const ncPath = join(root, "tests/data/formats/conformance/gom_etopo5_nc4.nc");
  const oracle = JSON.parse(await readFile(join(root, "tests/data/formats/oracle/conformance__gom_etopo5_nc4.nc.json"), "utf8")).variables.elevation;
  await page.setInputFiles("#file-input", ncPath);
  await page.waitForFunction(() => document.getElementById("file-status").textContent.startsWith("Inspected"), null, { timeout: 60_000 });
  check((await page.textContent("#report-format")) === "netCDF-4", "a dropped NetCDF-4 file is recognised as netCDF-4 (ncdump -k's name)");
  const row = await page.$$eval("#report-variables tr", (trs) => trs.map((tr) => [...tr.children].map((td) => td.textContent)).find((r) => r[0] === "elevation"));
  check(row && Number(row[4]) === oracle.valid && Number(row[5]) === oracle.min && Number(row[6]) === oracle.max
    && Math.abs(Number(row[7]) - oracle.mean) < 1e-3, `elevation in the page: valid ${row && row[4]}, min ${row && row[5]}, max ${row && row[6]}, mean ${row && row[7]} match netCDF-C (${oracle.valid}, ${oracle.min}, ${oracle.max}, ${oracle.mean})`);
  check(row && row[1] === `[lat ${oracle.shape[0]}, lon ${oracle.shape[1]}]` && row[3] === "m" && row[8].startsWith("ETOPO5 relief"),
    `the page names its dimensions, units and long name as the file does: ${row && [row[1], row[3], row[8]].join(" | ")}`);
  // A truncated copy: a typed error naming the problem, and the report stays.
  check(requested.some((p) => p.endsWith("pkg-files/glider_web_files_bg.wasm")), "the first file read loads the file readers' wasm");
  const bad = join(root, "target/browser/truncated.nc");
  await writeFile(bad, (await readFile(ncPath)).subarray(0, 3000));
  await page.setInputFiles("#file-input", bad);
  await page.waitForFunction(() => document.getElementById("file-status").className === "error", null, { timeout: 60_000 });
  const why = await page.textContent("#file-status");
  check(why.includes("truncated.nc"), `a truncated file is refused with a message naming it: ${why}`);
  const kept = await page.textContent("#report-format");
  check(kept === "netCDF-4", `the previous report stays after a bad file (${kept})`);
  // A real Slocum flight file whose sensor list is factored out: refused without its cache,
  // read with it (checked against dbdreader's count for m_depth).
  const sbd = join(shared, "glider/bass-20150407T1300/usf-bass-2014-048-1-2.sbd");
  await page.setInputFiles("#file-input", sbd);
  await page.waitForFunction(() => document.getElementById("file-status").className === "error", null, { timeout: 60_000 });
  const noCache = await page.textContent("#file-status");
  check(noCache.includes("0b7d8ab7.cac"), `a factored Slocum file without its cache is refused naming it: ${noCache}`);
  await page.setInputFiles("#file-input", [join(shared, "glider/bass-20150407T1300/usf-bass-2014-048-1-0.sbd"), join(shared, "glider/bass-20160909T1733/cac/0b7d8ab7.cac")]);
  await page.waitForFunction(() => document.getElementById("file-status").textContent.startsWith("Inspected usf-bass-2014-048-1-0"), null, { timeout: 60_000 });
  const depthRow = await page.$$eval("#report-variables tr", (trs) => trs.map((tr) => [...tr.children].map((td) => td.textContent)).find((r) => r[0] === "m_depth"));
  check((await page.textContent("#report-format")).startsWith("Slocum sbd") && depthRow && Number(depthRow[4]) === 180 && depthRow[3] === "m",
    `a Slocum .sbd with its .cac is read in the page: m_depth ${depthRow && depthRow[4]} values (dbdreader: 180) in ${depthRow && depthRow[3]}`);
  await page.screenshot({ path: join(root, "target/browser/files-slocum.png") });
  await page.setInputFiles("#file-input", ncPath);
  await page.waitForFunction(() => document.getElementById("report-format").textContent === "netCDF-4", null, { timeout: 60_000 });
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
  await page.screenshot({ path: join(root, "target/browser/smoke-data.png"), fullPage: true });

  // The Bathymetry tab takes the same COG by URL and cuts the mission window from it.
  await page.getByRole("tab", { name: "1 Bathymetry" }).click();
  await page.click("#relief-url-read");
  await page.waitForFunction(() => /fetched \d+ of/.test(document.getElementById("relief-url-info").textContent)
    || document.getElementById("bathymetry-error").textContent, null, { timeout: 120_000 });
  const relief = await page.textContent("#relief-url-info");
  const got = relief.match(/fetched (\d+) of (\d+) bytes in (\d+) range requests/)?.slice(1).map(Number) ?? [];
  const source = await page.evaluate(() => JSON.stringify(window.gliderRange.state.session.spec.region.relief?.provenance ?? null));
  check(got.length === 3 && got[0] < got[1] / 4 && source.includes("gom_cog_large.tif"),
    `a COG URL in the Bathymetry tab becomes the relief, its mission window read by range requests: ${relief} ${await page.textContent("#bathymetry-error")}`);
  await page.waitForTimeout(2000);
  await page.screenshot({ path: join(root, "target/browser/smoke-relief-url.png"), fullPage: false });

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
    await sub.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 60_000 });
    check((await sub.textContent("#session-status")).startsWith("Ready"), "the page works from a sub-path (/dist/)");
    await sub.close();
  } finally {
    parent.server.close();
  }

  const real = consoleErrors();
  check(real.length === 0, `no console errors (${real.join(" | ")})`);
} finally {
  await browser.close();
  server.close();
}
finish();
