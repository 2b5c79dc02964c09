// Validate's field audit in headless Chromium: the built-in rosie713 example (real C-PROOF
// Slocum dives the build copies from ../shared/data) audited in the page gives the same
// audit.csv, byte for byte, as `glider-range audit` on the same files natively (wasm and
// native replay bit for bit), its map and tables are drawn, and a truncated file is refused
// by name while the last audit stays shown; pyglider's IOOS DAC profile files of the same
// deployment, dropped, give the CLI's audit.csv too and are labelled file positions.
// Screenshots: target/browser/field-audit.png, field-audit-dac.png.
import { execFileSync } from "node:child_process";
import { readFile, readdir } from "node:fs/promises";
import { join } from "node:path";
import { startStaticServer } from "../../scripts/static-server.mjs";
import { checks, launch, workspace } from "./harness.mjs";

const { root, out, cli } = await workspace();
const examples = JSON.parse(await readFile(join(root, "web/dist/examples/field/index.json"), "utf8"));
const shared = process.env.GLIDER_SHARED_DATA || join(root, "../shared/data");
if (!examples.some((e) => e.name === "rosie713")) {
  const msg = `tests/browser/audit.mjs needs the field-audit examples, built from ${shared}/glider (scripts/build-web.sh copies them when it is there)`;
  if (process.env.GLIDER_REQUIRE_SHARED_DATA === "1") throw new Error(msg);
  console.log(`skipped: ${msg}`);
  process.exit(0);
}

const { server, url } = await startStaticServer(join(root, "web/dist"));
const browser = await launch();
const { check, watch, consoleErrors, finish } = checks();
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 }, acceptDownloads: true });
  watch(page);
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 90_000 });
  await page.getByRole("tab", { name: "8 Validate" }).click();
  // The examples' list is fetched when the tab opens, before it is scrolled to.
  const listed = await page.waitForSelector("#audit-example option[value=rosie713]", { state: "attached", timeout: 30_000 }).then(() => true, () => false);
  check(listed, "the example deployments are listed once the Validate tab is open, without scrolling to them");
  await page.locator("#audit-examples").scrollIntoViewIfNeeded();
  await page.selectOption("#audit-example", "rosie713");
  await page.click("#audit-run-example");
  await page.waitForFunction(() => document.getElementById("audit-status").textContent.startsWith("Audited"), null, { timeout: 120_000 });
  const took = (await page.textContent("#audit-results")).match(/Audited in (\d+) ms/)?.[1];
  console.log(`rosie713 audited in the page in ${took} ms (6 dives, 10,000 bootstrap resamples)`);
  check(await page.locator("#audit-results svg.audit-map").count() === 1, "one deployment map drawn");
  const rows = await page.$$eval("#audit-results table.audit-summary", (t) => t.length);
  check(rows === 2, `summary tables for all deployments and for rosie_713 (${rows})`);
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#audit-downloads a[download='audit.csv']")]);
  const pageCsv = await readFile(await download.path(), "utf8");
  execFileSync(cli, ["audit", join(shared, "glider/rosie713/realtime_raw"), "--out", join(out, "audit-cli")], { stdio: "pipe" });
  const cliCsv = await readFile(join(out, "audit-cli/audit.csv"), "utf8");
  check(pageCsv === cliCsv && pageCsv.split("\n").length === 8,
    `the page's audit.csv is the CLI's, byte for byte (${pageCsv.split("\n").length - 2} segments)`);
  const shown = await page.textContent("#audit-results");
  await page.locator("#audit-results").scrollIntoViewIfNeeded();
  await page.screenshot({ path: join(out, "field-audit.png"), fullPage: false });
  const sbd = await readFile(join(shared, "glider/rosie713/realtime_raw/rosie_713-2019-166-0-156.sbd"));
  await page.setInputFiles("#audit-input", [{ name: "rosie_713-2019-166-0-156.sbd", mimeType: "application/octet-stream", buffer: sbd.subarray(0, sbd.length - 5) }]);
  await page.waitForFunction(() => document.getElementById("audit-status").className === "error", null, { timeout: 60_000 });
  const status = await page.textContent("#audit-status");
  check(/rosie_713-2019-166-0-156\.sbd/.test(status) && /cache|truncated/.test(status), `a bad drop is refused by name: ${status}`);
  check(await page.textContent("#audit-results") === shown, "and the last audit stays shown");
  // IOOS DAC profile files dropped: pyglider's profiles of the same deployment.
  const profiles = join(shared, "glider/rosie713/L0-profiles");
  const ncs = (await readdir(profiles)).filter((f) => f.endsWith(".nc")).sort().map((f) => join(profiles, f));
  await page.setInputFiles("#audit-input", ncs);
  await page.waitForFunction(() => document.getElementById("audit-status").textContent.startsWith("Audited"), null, { timeout: 120_000 });
  const [dacDownload] = await Promise.all([page.waitForEvent("download"), page.click("#audit-downloads a[download='audit.csv']")]);
  const dacCsv = await readFile(await dacDownload.path(), "utf8");
  execFileSync(cli, ["audit", profiles, "--out", join(out, "audit-cli-dac")], { stdio: "pipe" });
  check(dacCsv === await readFile(join(out, "audit-cli-dac/audit.csv"), "utf8") && dacCsv.split("\n").length === 8,
    `${ncs.length} dropped DAC profile files give the CLI's audit.csv (${dacCsv.split("\n").length - 2} dives)`);
  const dacShown = await page.textContent("#audit-results");
  check(/file positions \(not GPS fixes\)/.test(dacShown) && /read as radians/.test(dacShown), "the page says the endpoints are file positions and how heading was read");
  await page.screenshot({ path: join(out, "field-audit-dac.png"), fullPage: false });
  const errors = consoleErrors([]);
  check(errors.length === 0, `no console errors: ${errors.join(" | ")}`);
} finally {
  await browser.close();
  server.close();
}
finish();
