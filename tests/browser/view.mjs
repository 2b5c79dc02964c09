// The Mission View in headless Chromium: the fixed scenes of glider_view::fixtures drawn by
// the page's view worker on WebGL2 and on WebGPU (SwiftShader), screenshot, checked not
// blank and near the native golden image (crates/view/tests/golden, rendered on lavapipe);
// then the page's own view on a real run: what a student reads in it (a wide track, a key
// with numbered colour bars and the runs, presets that look different and say which is on)
// and that display settings never change the fingerprint; then, offline after a first visit
// that never showed it, the 3D view still opens (the service worker cached its wasm).
// Screenshots: target/browser/view-*.png. GLIDER_WEB_DIST serves another build of the site
// (default web/dist, what scripts/build-web.sh writes).
import { readFile, mkdir, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { startStaticServer } from "../../scripts/static-server.mjs";
import { WEBGPU, checks, launch } from "./harness.mjs";
import { comparePixels, decodePng, nonBlank } from "./png.mjs";

/** The first run's colour in the view (glider_view::geometry::RUN_COLOURS[0], Okabe–Ito orange). */
const RUN_0 = [230, 158, 0];

/**
 * How thick a track of colour `rgb` is on screen: the pixels of that colour in each column,
 * over the middle 80% of the columns it crosses (its ends are markers). The median is its
 * width for a track running across the view; a plan's dark-edged dash over it only thins
 * a few columns.
 */
function thickness(/** @type {{width: number, height: number, rgba: Uint8Array}} */ img, rgb = RUN_0, tol = 40) {
  const counts = [];
  for (let x = 0; x < img.width; x++) {
    let n = 0;
    for (let y = 0; y < img.height; y++) {
      const i = (y * img.width + x) * 4;
      if (Math.abs(img.rgba[i] - rgb[0]) < tol && Math.abs(img.rgba[i + 1] - rgb[1]) < tol && Math.abs(img.rgba[i + 2] - rgb[2]) < tol) n++;
    }
    counts.push(n);
  }
  const xs = counts.map((n, x) => (n > 0 ? x : -1)).filter((x) => x >= 0);
  if (xs.length < 10) return { median: 0, min: 0, columns: xs.length };
  const [a, b] = [xs[0], xs[xs.length - 1]], cut = (b - a) * 0.1;
  const mid = counts.slice(Math.ceil(a + cut), Math.floor(b - cut)).sort((p, q) => p - q);
  return { median: mid[Math.floor(mid.length / 2)], min: mid[0], columns: xs.length };
}

/** Whether the steps between `values` are one 1, 2 or 5 × 10ⁿ. */
function nice(/** @type {number[]} */ values) {
  if (values.length < 2) return false;
  const step = values[1] - values[0];
  const lead = step / 10 ** Math.floor(Math.log10(step));
  return [1, 2, 5, 10].some((m) => Math.abs(lead - m) < 1e-6) && values.every((v, k) => k === 0 || Math.abs(v - values[k - 1] - step) < step * 1e-6);
}

const root = fileURLToPath(new URL("../../", import.meta.url));
const out = join(root, "target/browser");
await mkdir(out, { recursive: true });
const { server, url } = await startStaticServer(join(root, process.env.GLIDER_WEB_DIST || "web/dist"));
const base = url.replace(/\/$/, "");
const { check, watch, consoleErrors, finish } = checks();
const browser = await launch(WEBGPU);

try {
  for (const backend of ["webgl2", "webgpu"]) {
    for (const scene of ["terrain", "trajectory"]) {
      const page = await browser.newPage({ viewport: { width: 600, height: 500 }, deviceScaleFactor: 1 });
      watch(page);
      await page.goto(`${base}/view.html?fixture=${scene}&backend=${backend}&w=480&h=320`);
      const info = await page.evaluate(() => window.viewReady);
      check(!info.error, `${backend}: the view opens and draws the ${scene} scene${info.error ? ` (${info.error})` : ` on ${info.adapter}`}`);
      if (info.error) { await page.close(); continue; }
      // Let the compositor show the frame, then screenshot the canvas itself.
      await page.waitForTimeout(300);
      const shot = await page.locator("#view").screenshot();
      await writeFile(join(out, `view-${backend}-${scene}.png`), shot);
      const img = decodePng(shot);
      const golden = decodePng(await readFile(join(root, `crates/view/tests/golden/${scene}.png`)));
      check(img.width === 480 && img.height === 320, `${backend} ${scene}: the screenshot is 480 × 320 (${img.width} × ${img.height})`);
      const lit = nonBlank(img.rgba);
      check(lit > 0.15, `${backend} ${scene}: not blank (${(lit * 100).toFixed(1)}% of pixels differ from the background)`);
      const { matching, mean } = comparePixels(img.rgba, golden.rgba);
      check(matching >= 0.95 && mean < 4, `${backend} ${scene}: near the native golden image (${(matching * 100).toFixed(2)}% of pixels within 24, mean difference ${mean.toFixed(2)}; want ≥ 95% and < 4)`);
      if (scene === "trajectory") {
        check(info.tiles > 0 && info.draw_calls >= 4, `${backend}: ${info.tiles} terrain tiles, ${info.draw_calls} draw calls, ${info.triangles} triangles`);
        const pick = await page.evaluate(() => window.viewClient.request("pick", { x: 240, y: 160 }));
        check(pick && Number.isFinite(pick.lon_deg) && Number.isFinite(pick.depth_m), `${backend}: hover picking reads out lon ${pick?.lon_deg?.toFixed(3)}, lat ${pick?.lat_deg?.toFixed(3)}, depth ${pick?.depth_m?.toFixed(0)} m (${pick?.kind})`);
        const bad = await page.evaluate(() => window.viewClient.request("settings", { settings: { terrain_colormap: "jet" } }).then(() => "accepted", (e) => e.message));
        check(bad.includes("unknown colour map"), `${backend}: a bad setting is refused by name (${bad})`);
        const t = thickness(img);
        check(t.median >= 3, `${backend}: at the default camera the track is ${t.median} px thick (thinnest column ${t.min} px over ${t.columns} columns; want ≥ 3)`);
        // The oblique preset is not the default camera: other angles, another picture.
        const cam = await page.evaluate(async () => {
          const c = window.viewClient, before = await c.request("camera");
          await c.request("preset", { name: "oblique" });
          return { before, after: await c.request("camera"), stats: await c.request("draw") };
        });
        await page.waitForTimeout(300);
        const oblique = decodePng(await page.locator("#view").screenshot({ path: join(out, `view-${backend}-trajectory-oblique.png`) }));
        const same = comparePixels(img.rgba, oblique.rgba).matching;
        check(cam.before.preset === "mission" && cam.after.preset === "oblique" && Math.abs(cam.after.elevation_deg - 35) < 0.01
          && Math.abs(cam.after.heading_deg - cam.before.heading_deg) > 20 && same < 0.9,
        `${backend}: Oblique differs from the default (mission: heading ${cam.before.heading_deg.toFixed(0)}°, ${cam.before.elevation_deg.toFixed(0)}° down; oblique: ${cam.after.heading_deg.toFixed(0)}°, ${cam.after.elevation_deg.toFixed(0)}° down; ${(same * 100).toFixed(1)}% of pixels alike)`);
        const unknown = await page.evaluate(() => window.viewClient.request("preset", { name: "upside-down" }).then(() => "accepted", (e) => e.message));
        check(unknown.includes("mission, top, oblique, side, along"), `${backend}: an unknown view is refused with the names (${unknown})`);
      }
      check(consoleErrors().length === 0, `${backend} ${scene}: no console errors ${JSON.stringify(consoleErrors())}`);
      await page.close();
    }
  }
  // The page's own view: the built experiment and a run, on WebGL2; display changes leave
  // the fingerprint as it was.
  const page = await browser.newPage({ viewport: { width: 1280, height: 1400 }, deviceScaleFactor: 1 });
  watch(page);
  await page.goto(`${base}/index.html`);
  await page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 60_000 });
  await page.click("#tab-simulate");
  await page.click("#run");
  await page.waitForFunction(() => document.getElementById("run-status").textContent.startsWith("Mission simulated"), null, { timeout: 120_000 });
  const fingerprint = await page.textContent("#fingerprint");
  const runName = await page.evaluate(() => {
    const row = document.querySelector("#runs tbody tr:last-child");
    return row ? `Run ${row.children[0].textContent}: ${row.children[1].textContent}` : "";
  });
  await page.selectOption("#view3d-backend", "webgl2");
  await page.click("#view3d-open");
  await page.waitForFunction(() => document.getElementById("view3d-key")?.textContent.includes("seabed depth (m)"), null, { timeout: 60_000 });
  await page.waitForTimeout(400);
  const canvas = page.locator("#view3d-canvas");
  const shot = decodePng(await canvas.screenshot({ path: join(out, "view-page.png") }));
  await page.locator("#view3d").screenshot({ path: join(out, "view-page-figure.png") });
  await page.locator("#view3d-key").screenshot({ path: join(out, "view-page-key.png") });
  check(nonBlank(shot.rgba) > 0.15, `the page's 3D view draws the built mission grid and the run (${(nonBlank(shot.rgba) * 100).toFixed(1)}% lit; ${await page.textContent("#view3d-status")})`);
  // 1. The executed track is a wide ribbon at the default camera, not a hairline.
  const t = thickness(shot);
  check(t.median >= 3, `the page's track is ${t.median} px thick at the default zoom (thinnest column ${t.min} px over ${t.columns} columns; want ≥ 3)`);
  // 2. The colour bar has a title with its unit and at least three nice numbered ticks, in order along it.
  const bars = await page.$$eval("#view3d-key .view3d-bar", (els) => els.map((el) => ({
    layer: el.getAttribute("data-layer"),
    title: el.querySelector(".view3d-bar-title")?.textContent ?? "",
    ticks: [...el.querySelectorAll(".view3d-ticks span")].map((s) => ({ text: s.textContent ?? "", left: s.getBoundingClientRect().left })),
    ramp: el.querySelector(".view3d-ramp")?.getBoundingClientRect().width ?? 0,
  })));
  const seabed = bars.find((b) => b.layer === "seabed");
  const values = seabed ? seabed.ticks.map((k) => Number(k.text)) : [];
  check(!!seabed && seabed.title === "seabed depth (m)" && values.length >= 3 && values.every(Number.isFinite) && nice(values)
    && seabed.ticks.every((k, i) => i === 0 || k.left > seabed.ticks[i - 1].left) && seabed.ramp > 100,
  `the colour bar is titled with its unit and numbered: "${seabed?.title}" ${values.join(", ")} along a ${seabed?.ramp.toFixed(0)} px ramp`);
  // 3. The legend names the run as the Validate tab does and shows the plan and the track.
  const key = (await page.textContent("#view3d-key")) ?? "";
  const swatch = await page.$eval("#view3d-key .view3d-runs .view3d-sw-track", (el) => getComputedStyle(el).backgroundColor).catch(() => "");
  check(runName !== "" && key.includes(runName) && key.includes("plan and") && key.includes("executed track") && swatch === `rgb(${RUN_0.join(", ")})`,
    `the legend names the run "${runName}" with its plan and executed track in ${swatch}`);
  check(key.includes("deployment") && key.includes("recovery") && /\d+ k?m at the centre of the view/.test(key), "the legend names the markers and says the scale bar's length");
  // 4. Presets: the default is marked, Oblique looks different and is marked instead, a drag unmarks both.
  const pressed = () => page.$$eval("#view3d-presets button", (els) => els.filter((e) => e.getAttribute("aria-pressed") === "true").map((e) => e.id));
  check(JSON.stringify(await pressed()) === JSON.stringify(["view3d-mission"]), `the default view is the mission view, pressed (${await pressed()})`);
  await page.click("#view3d-oblique");
  await page.waitForFunction(() => document.getElementById("view3d-oblique").getAttribute("aria-pressed") === "true", null, { timeout: 10_000 }).catch(() => {});
  await page.waitForTimeout(400);
  const obliqueShot = decodePng(await canvas.screenshot({ path: join(out, "view-page-oblique.png") }));
  const alike = comparePixels(shot.rgba, obliqueShot.rgba).matching;
  check(JSON.stringify(await pressed()) === JSON.stringify(["view3d-oblique"]) && alike < 0.8,
    `Oblique looks different from the default and is the pressed button (${(alike * 100).toFixed(1)}% of pixels alike; pressed ${await pressed()})`);
  await page.click("#view3d-side");
  await page.waitForTimeout(400);
  await canvas.screenshot({ path: join(out, "view-page-side.png") });
  check(JSON.stringify(await pressed()) === JSON.stringify(["view3d-side"]), `Side view is pressed (${await pressed()})`);
  const middle = await canvas.boundingBox();
  await page.mouse.move(middle.x + middle.width / 2, middle.y + middle.height / 2);
  await page.mouse.down();
  await page.mouse.move(middle.x + middle.width / 2 + 60, middle.y + middle.height / 2, { steps: 3 });
  await page.mouse.up();
  await page.waitForFunction(() => ![...document.querySelectorAll("#view3d-presets button")].some((e) => e.getAttribute("aria-pressed") === "true"), null, { timeout: 10_000 }).catch(() => {});
  check((await pressed()).length === 0, `after a drag no preset is pressed (${await pressed()})`);
  await page.click("#view3d-mission");
  await page.fill("#view3d-exaggeration", "60");
  await page.dispatchEvent("#view3d-exaggeration", "input");
  await page.selectOption("#view3d-colormap", "topo");
  await page.selectOption("#view3d-contours", "50");
  await page.selectOption("#view3d-track", "depth");
  await page.waitForFunction(() => document.getElementById("view3d-key").textContent.includes("glider depth (m)"), null, { timeout: 10_000 }).catch(() => {});
  const depthBar = await page.$$eval("#view3d-key .view3d-bar[data-layer=track] .view3d-ticks span", (els) => els.map((e) => e.textContent));
  check(depthBar.length >= 3 && nice(depthBar.map(Number)), `coloured by depth, the track gets its own bar "glider depth (m)": ${depthBar.join(", ")}`);
  // Observations are off by default (at this scale they would cover the track); on, they get a bar in the variable's unit.
  const beforeDots = decodePng(await canvas.screenshot());
  await page.check("#view3d-observations");
  await page.waitForFunction(() => !!document.querySelector("#view3d-key .view3d-bar[data-layer=observations]"), null, { timeout: 10_000 }).catch(() => {});
  await page.waitForTimeout(300);
  const dots = decodePng(await canvas.screenshot({ path: join(out, "view-page-observations.png") }));
  const observed = await page.$eval("#view3d-key .view3d-bar[data-layer=observations]", (el) => ({
    title: el.querySelector(".view3d-bar-title")?.textContent ?? "", ticks: [...el.querySelectorAll(".view3d-ticks span")].map((e) => Number(e.textContent)),
  })).catch(() => ({ title: "", ticks: [] }));
  check(observed.title.startsWith("observed ") && /\(.+\)$/.test(observed.title) && observed.ticks.length >= 3 && nice(observed.ticks)
    && comparePixels(beforeDots.rgba, dots.rgba).matching < 0.999,
  `observations shown as dots get their bar: "${observed.title}" ${observed.ticks.join(", ")}`);
  await page.uncheck("#view3d-observations");
  await page.click("#view3d-top");
  await page.fill("#view3d-time", "400");
  await page.dispatchEvent("#view3d-time", "input");
  await page.waitForTimeout(400);
  const changed = decodePng(await canvas.screenshot({ path: join(out, "view-page-changed.png") }));
  check(comparePixels(shot.rgba, changed.rgba).matching < 0.9, "every display setting changes the picture (exaggeration, colours, isobaths, track colour, top view, playback)");
  const topo = await page.$eval("#view3d-key .view3d-bar[data-layer=seabed] .view3d-bar-title", (e) => e.textContent).catch(() => "");
  check(topo === "seabed height (m)" && (await page.textContent("#view3d-key")).includes("the playback time"),
    `the key follows the settings: "${topo}", the glider at the playback time`);
  // A science slice shown in the Science tab drapes in the view; current vectors follow.
  await page.click("#tab-science");
  await page.click("#science-show");
  await page.waitForFunction(() => document.getElementById("view3d-key").textContent.includes("sampling value"), null, { timeout: 60_000 });
  const fieldTitle = await page.$eval("#view3d-key .view3d-bar[data-layer=field] .view3d-bar-title", (e) => e.textContent).catch(() => "");
  check((await page.inputValue("#view3d-field")) === "drape" && fieldTitle.includes("(0–1)"), `the Science tab's slice is draped in the view, its bar "${fieldTitle}"`);
  await page.click("#tab-currents");
  await page.click("#slice-show");
  await page.waitForTimeout(600);
  const fields = decodePng(await canvas.screenshot({ path: join(out, "view-page-fields.png") }));
  check(comparePixels(changed.rgba, fields.rgba).matching < 0.9, "the draped field and the current vectors show in the view");
  check((await page.textContent("#view3d-error")) === "", `no view error (${await page.textContent("#view3d-error")})`);
  // A curtain of the prior along the executed track: the csf dives reach 100 m, so the
  // curtain is a thin band (about 0.4% of the frame); an unchanged frame differs by 0.
  await page.selectOption("#view3d-field", "off");
  await page.evaluate(() => { const e = document.getElementById("view3d-exaggeration"); e.value = "100"; e.dispatchEvent(new Event("input")); });
  await page.click("#view3d-oblique");
  // The csf track runs along the oblique view's line of sight: drag a quarter turn to see the curtain side-on.
  const box = await canvas.boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 157, box.y + box.height / 2, { steps: 4 });
  await page.mouse.up();
  await page.waitForTimeout(400);
  const flat = decodePng(await canvas.screenshot());
  await page.selectOption("#view3d-curtain", "prior");
  await page.waitForTimeout(800);
  const curtainShot = decodePng(await canvas.screenshot({ path: join(out, "view-page-curtain.png") }));
  check(comparePixels(flat.rgba, curtainShot.rgba).matching < 0.999 && (await page.textContent("#view3d-error")) === "",
    `a curtain of the prior along the track shows (${(100 * (1 - comparePixels(flat.rgba, curtainShot.rgba).matching)).toFixed(2)}% of pixels change; ${await page.textContent("#view3d-curtain-info")})`);
  await page.selectOption("#view3d-curtain", "off");
  await page.mouse.move(700, 300);
  await page.click("#tab-simulate");
  await page.evaluate(() => { document.getElementById("run-status").textContent = ""; });
  await page.click("#run");
  await page.waitForFunction(() => document.getElementById("run-status").textContent.startsWith("Mission simulated"), null, { timeout: 120_000 });
  check((await page.textContent("#fingerprint")) === fingerprint, `display settings leave the fingerprint as it was (${fingerprint.slice(0, 23)}…)`);
  await page.selectOption("#view3d-compare", "history");
  const two = await page.waitForFunction(() => document.getElementById("view3d-runs").textContent.startsWith("2 glider runs"), null, { timeout: 30_000 })
    .then(() => true, () => false);
  check(two, `comparing: the session's two runs over this grid are drawn together (${await page.textContent("#view3d-runs")})`);
  await page.click("#view3d-mission");
  await page.fill("#view3d-exaggeration", "10");
  await page.dispatchEvent("#view3d-exaggeration", "input");
  await page.waitForTimeout(600);
  await canvas.screenshot({ path: join(out, "view-page-two-runs.png") });
  await page.locator("#view3d-key").screenshot({ path: join(out, "view-page-two-runs-key.png") });
  const runs = await page.$$eval("#view3d-key .view3d-runs li", (els) => els.map((e) => ({
    text: e.textContent ?? "", colour: getComputedStyle(/** @type {HTMLElement} */ (e.querySelector(".view3d-sw-track"))).backgroundColor,
  })));
  check(runs.length === 2 && runs[0].text.includes("Run 1:") && runs[1].text.includes("Run 2:") && runs[0].colour !== runs[1].colour
    && (await page.inputValue("#view3d-track")) === "run",
  `the legend tells the two runs apart by colour: ${runs.map((r) => `${r.text.replace(/\s+/g, " ").trim()} (${r.colour})`).join("; ")}`);
  await page.fill("#view3d-time", "0");
  await page.dispatchEvent("#view3d-time", "input");
  await page.click("#view3d-play");
  await page.waitForTimeout(800);
  const played = Number(await page.inputValue("#view3d-time"));
  check(played > 0 && played < 1000 && (await page.textContent("#view3d-play")) === "Pause", `Play moves the playback time forward (${played / 10}% after 0.8 s)`);
  await page.click("#view3d-play");
  check(consoleErrors().length === 0, `the page: no console errors ${JSON.stringify(consoleErrors())}`);

  // Offline after one visit that never showed the 3D view: the service worker cached the
  // Mission View's wasm at install, so the view opens and draws with the network cut.
  const fresh = await browser.newContext({ viewport: { width: 1280, height: 1400 }, deviceScaleFactor: 1 });
  const visit = await fresh.newPage();
  await visit.goto(`${base}/index.html`);
  await visit.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 60_000 });
  await visit.evaluate(() => navigator.serviceWorker.ready);
  const cachedView = await visit.evaluate(async () => !!(await caches.match("pkg-view/glider_view_bg.wasm")));
  check(cachedView, "the first visit caches the Mission View's wasm before the view is ever shown");
  await fresh.setOffline(true);
  await visit.reload();
  await visit.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 60_000 });
  await visit.click("#tab-simulate");
  await visit.click("#run");
  await visit.waitForFunction(() => document.getElementById("run-status").textContent.startsWith("Mission simulated"), null, { timeout: 120_000 });
  await visit.selectOption("#view3d-backend", "webgl2");
  await visit.click("#view3d-open");
  const drawn = await visit.waitForFunction(() => document.getElementById("view3d-key")?.textContent.includes("seabed depth (m)"), null, { timeout: 60_000 })
    .then(() => true, () => false);
  await visit.waitForTimeout(400);
  const offlineShot = decodePng(await visit.locator("#view3d-canvas").screenshot({ path: join(out, "view-page-offline.png") }));
  check(drawn && nonBlank(offlineShot.rgba) > 0.15 && (await visit.textContent("#view3d-error")) === "",
    `offline, the 3D view opens and draws from the service worker's cache (${(nonBlank(offlineShot.rgba) * 100).toFixed(1)}% lit; ${await visit.textContent("#view3d-status")})`);
  await fresh.setOffline(false);
  await fresh.close();
} finally {
  await browser.close();
  server.close();
}
finish();
