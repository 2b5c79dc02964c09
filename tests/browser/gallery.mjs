// The run's results as a student meets them, through visible controls only (buttons and
// fields by their role and visible name), at 1366×850: predict where the glider will be,
// run, read "plan versus track" (checked against the CLI's result.json for the same spec),
// download the planner view (the CLI's bytes), run a variant, show an older run again from
// the gallery, overlay two runs with a legend, export their comparison (byte-identical to `glider-range compare` on the same two
// bundles), reload with the artifacts back, and a browser whose storage is nearly full
// (the oldest runs offered for removal); then the prediction and plan versus track at
// 800×900. Screenshots: target/browser/gallery-*.png.
import { execFileSync } from "node:child_process";
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import { startStaticServer } from "../../scripts/static-server.mjs";
import { checks, launch, workspace } from "./harness.mjs";

const { root, out, cli } = await workspace();

const { server, url } = await startStaticServer(join(root, "web/dist"));
const browser = await launch();
const { check, watch, consoleErrors, finish } = checks();
const until = (page, fn, arg) => page.waitForFunction(fn, arg, { timeout: 90_000 });
const within = (page, fn, arg) => page.waitForFunction(fn, arg, { timeout: 30_000 }).then(() => true, () => false);
const shot = (page, name) => page.screenshot({ path: join(out, `gallery-${name}.png`), fullPage: false });
const tab = (page, name) => page.getByRole("tab", { name }).click();
const csv = (text) => {
  const [h, ...rows] = text.trim().split("\n");
  const keys = h.split(",");
  return rows.map((r) => Object.fromEntries(r.split(",").map((v, i) => [keys[i], v])));
};
const unzip = (zip, name) => execFileSync("python3", ["-c", "import sys, zipfile; sys.stdout.buffer.write(zipfile.ZipFile(sys.argv[1]).read(sys.argv[2]))", zip, name]);

async function run(page) {
  await tab(page, "7 Simulate");
  await page.evaluate(() => { document.getElementById("run-status").textContent = ""; });
  await page.getByRole("button", { name: "Run mission" }).click();
  await until(page, () => document.getElementById("run-status").textContent.startsWith("Mission simulated"));
  return page.textContent("#fingerprint");
}

async function download(page, click, name) {
  const [dl] = await Promise.all([page.waitForEvent("download"), click()]);
  const path = join(out, name);
  await dl.saveAs(path);
  return path;
}

try {
  const context = await browser.newContext({ viewport: { width: 1366, height: 850 }, acceptDownloads: true });
  const page = await context.newPage();
  watch(page);
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 90_000 });
  await tab(page, "6 Mission");
  await page.getByLabel("Gliders in the fleet").fill("1");
  await page.getByRole("button", { name: "Apply mission" }).click();
  await until(page, () => !document.getElementById("preflight").textContent.includes("glider 2 ("));

  // The prior on the map has a colour bar with its unit and nice numbers.
  await tab(page, "3 Science");
  await page.getByLabel("Role").selectOption("prior");
  await page.getByRole("button", { name: "Show on the map" }).click();
  await until(page, () => !document.getElementById("map-colourbar").hidden);
  const ticks = (await page.locator("#map-colourbar .map-bar-ticks span").allTextContents()).map(Number);
  const barTitle = await page.textContent("#map-colourbar .map-bar-title");
  check(barTitle.includes("(degC)") && ticks.length >= 3 && ticks.every((t, k) => k === 0 || t > ticks[k - 1]),
    `the prior's colour bar has its unit and numbers: ${barTitle} [${ticks.join(", ")}]`);

  // Predict, then run: the guess is marked on the map before the run.
  await tab(page, "7 Simulate");
  await page.getByLabel("After (h)").fill("24");
  await page.getByRole("button", { name: "Mark my guess on the map" }).click();
  const box = await page.locator("#map").boundingBox();
  await page.mouse.click(box.x + box.width * 0.55, box.y + box.height * 0.45);
  const kept = await page.textContent("#predict-info");
  check(kept.startsWith("Guess kept: at 24 h"), `a guess is kept before the run: ${kept}`);
  const fp1 = await run(page);

  // Plan versus track, against the CLI's result.json of the same spec.
  const specPath = await download(page, async () => { await tab(page, "8 Validate"); await page.getByRole("button", { name: "Download spec.json" }).click(); }, "gallery-spec.json");
  const dir = join(out, "gallery-cli");
  execFileSync(cli, ["run", "--spec", specPath, "--out", dir, "--bundle", `${dir}.zip`], { encoding: "utf8" });
  const m = JSON.parse(await readFile(join(dir, "result.json"), "utf8")).metrics;
  // The planner view the page hands out is the CLI's, byte for byte.
  const viewPath = await download(page, async () => { await tab(page, "5 Routes"); await page.getByRole("button", { name: "Download the planner view" }).click(); }, "gallery-planner-view.json");
  execFileSync(cli, ["planner-view", "--spec", specPath, "--out", join(out, "gallery-cli-view")], { encoding: "utf8" });
  const sameView = (await readFile(viewPath)).equals(await readFile(join(out, "gallery-cli-view", "planner-view.json")));
  check(sameView, `the page's "Download the planner view" is glider-range planner-view --spec's file, byte for byte (${await page.textContent("#view-info")})`);
  await tab(page, "7 Simulate");
  const said = await page.textContent("#plan-track");
  const expect = [`The plan was ${m.planned_distance_km.toFixed(1)} km long`, `at most ${m.max_cross_track_km.toFixed(2)} km off the planned line`,
    `the current saved ${m.current_time_gain_h.toFixed(1)} h`, `recovered at ${m.still_water_recovery_time_h.toFixed(1)} h`];
  check(expect.every((e) => said.includes(e)), `Simulate says what the current did, in the CLI's numbers (${expect.join("; ")}): ${said}`);
  check(await page.locator("#plan-track-plot canvas").count() > 0, "and plots the offset from the plan and the current along and across it");
  // The guess against the truth: where the CLI's track is at 24 h.
  const track = csv(await readFile(join(dir, "track.csv"), "utf8"));
  const k = track.findIndex((s) => Number(s.t_s) >= 24 * 3600);
  const truth = [Number(track[k].lon_deg), Number(track[k].lat_deg)];
  const [lat, lon] = kept.match(/([\d.]+)°N ([\d.]+)°W/).slice(1).map(Number);
  const km = 6371 * Math.hypot((-lon - truth[0]) * Math.PI / 180 * Math.cos(lat * Math.PI / 180), (lat - truth[1]) * Math.PI / 180);
  const result = await page.textContent("#predict-info");
  const pageKm = Number(result.match(/Your guess was ([\d.]+) km/)?.[1]);
  check(Math.abs(pageKm - km) < 0.2, `after the run, the guess is measured against where the glider was at 24 h: ${result} (the CLI's track: ${km.toFixed(1)} km)`);
  await shot(page, "1-simulate-plan-track");

  // A second run (deep dives), then the gallery.
  await tab(page, "6 Mission");
  await page.getByLabel("Dive policy", { exact: false }).first().selectOption("deep");
  await page.getByRole("button", { name: "Apply mission" }).click();
  await until(page, () => document.getElementById("mission-error").textContent === "" && !document.querySelector("[data-stale]")?.hidden);
  const fp2 = await run(page);
  check(fp2 !== fp1, `a variant with deep dives is a second run (${fp2.slice(0, 19)}…)`);
  await tab(page, "8 Validate");
  await page.getByRole("button", { name: "Show run 1" }).click();
  const back = await within(page, (f) => document.getElementById("fingerprint").textContent === f, fp1);
  check(back && (await page.textContent("#gallery-info")).startsWith("Showing"), `Show brings run 1 back: its fingerprint, metrics and downloads (${await page.textContent("#gallery-info")})`);
  check((await page.textContent("#downloads")).includes("plan_track.csv"), "with its artifacts to download, plan_track.csv among them");
  await page.getByRole("checkbox", { name: "overlay" }).nth(0).check();
  await page.getByRole("checkbox", { name: "overlay" }).nth(1).check();
  await until(page, () => !document.getElementById("run-legend").hidden);
  const legend = await page.locator("#run-legend li").allTextContents();
  check(legend.length === 3 && legend[1].startsWith("run 1:") && legend[2].startsWith("run 2:"), `two runs overlay on the map with a legend: ${legend.join(" | ")}`);
  check((await page.textContent("#gallery-compare")).includes("farthest off the plan"), "and their metrics sit side by side");
  await page.locator("#map").scrollIntoViewIfNeeded();
  await shot(page, "2-overlay");
  const exported = await download(page, async () => {
    await page.getByRole("button", { name: /Export the comparison/ }).click();
    await page.waitForSelector("#gallery-download a");
    await page.click("#gallery-download a");
  }, "gallery-comparison.zip");
  // The CLI names each bundle by its file name, so save them under the names the page gave.
  const head = JSON.parse(unzip(exported, "comparison.json").toString());
  const [a, b] = [["a.zip", head.a.name], ["b.zip", head.b.name]].map(([entry, name]) => {
    const p = join(out, name);
    execFileSync("python3", ["-c", "import sys; open(sys.argv[1], 'wb').write(sys.stdin.buffer.read())", p], { input: unzip(exported, entry) });
    return p;
  });
  const names = (await page.textContent("#gallery-download")).match(/comparison-\S+\.zip/)[0];
  const native = join(out, "gallery-cli-comparison.zip");
  const table = execFileSync(cli, ["compare", a, b, "--out", native], { encoding: "utf8" });
  const same = (await readFile(native)).equals(await readFile(exported));
  check(same && table.includes("max_cross_track_km,"), `the exported comparison ${names} is glider-range compare's, byte for byte, with both bundles and the difference table`);

  // Reload: the last shown run comes back with its artifacts.
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 90_000 });
  const restored = await within(page, () => document.getElementById("run-status").textContent.includes("with its artifacts"));
  check(restored && (await page.textContent("#downloads")).includes("track.csv"), `after a reload the run's artifacts are back: ${await page.textContent("#run-status")}`);
  await tab(page, "7 Simulate");
  check(await page.locator("#depth-plot canvas").count() > 0, "and so is its depth plot");

  // Nearly full storage: the run is kept in the session, the oldest runs are offered for removal.
  await page.evaluate(() => { navigator.storage.estimate = async () => ({ usage: 95e6, quota: 100e6 }); });
  await run(page);
  await tab(page, "8 Validate");
  const full = await page.textContent("#gallery-storage");
  check(full.includes("nearly full") && full.includes("95.0 MB of 100.0 MB"), `nearly full storage is said next to the gallery: ${full.slice(0, 120)}…`);
  await page.getByRole("button", { name: /^Remove \d oldest/ }).click();
  const freed = await within(page, () => document.getElementById("gallery-storage").textContent.startsWith("Removed"));
  check(freed, `the oldest runs' artifacts can be removed: ${await page.textContent("#gallery-storage")}`);
  await page.getByRole("button", { name: "Show run 1" }).click();
  const gone = await within(page, () => document.getElementById("gallery-info").textContent.includes("not kept in this browser"));
  check(gone, `a removed run says so when shown: ${await page.textContent("#gallery-info")}`);
  check((await page.locator("#runs tbody tr").count()) === 3, "and every run's summary stays in the table");
  await shot(page, "3-validate");
  // At 800×900 (one column, the map pinned): the guess button and the map are in view
  // together, and what the current did reads under the run button.
  const narrow = await browser.newContext({ viewport: { width: 800, height: 900 } });
  const p2 = await narrow.newPage();
  watch(p2);
  await p2.goto(url);
  await p2.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 90_000 });
  await tab(p2, "7 Simulate");
  const guess = p2.getByRole("button", { name: "Mark my guess on the map" });
  await guess.scrollIntoViewIfNeeded();
  await guess.click();
  const inView = await p2.evaluate(() => ["predict", "map"].map((id) => {
    const r = document.getElementById(id).getBoundingClientRect();
    return r.top >= 0 && r.bottom <= innerHeight + 1 && r.height > 0;
  }));
  check(inView.every(Boolean), `at 800×900 the guess button and the map are in view together (${inView})`);
  const nbox = await p2.locator("#map").boundingBox();
  await p2.mouse.click(nbox.x + nbox.width * 0.5, nbox.y + nbox.height * 0.5);
  await run(p2);
  const told = p2.locator("#plan-track");
  await told.scrollIntoViewIfNeeded();
  check((await told.textContent()).includes("off the planned line") && (await p2.textContent("#predict-info")).startsWith("Your guess was"),
    "and after the run, plan versus track and the guess's distance read there");
  await shot(p2, "4-narrow-simulate");
  await narrow.close();
  const real = consoleErrors();
  check(real.length === 0, `no console errors (${real.join(" | ")})`);
} finally {
  await browser.close();
  server.close();
}
finish();
