// The Mission View in headless Chromium: the fixed scenes of glider_view::fixtures drawn by
// the page's view worker on WebGL2 and on WebGPU (SwiftShader), screenshot, checked not
// blank and near the native golden image (crates/view/tests/golden, rendered on lavapipe).
// Screenshots: target/browser/view-<backend>-<scene>.png.
import { readFile, mkdir, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { startStaticServer } from "../../scripts/static-server.mjs";
import { WEBGPU, checks, launch } from "./harness.mjs";
import { comparePixels, decodePng, nonBlank } from "./png.mjs";

const root = fileURLToPath(new URL("../../", import.meta.url));
const out = join(root, "target/browser");
await mkdir(out, { recursive: true });
const { server, url } = await startStaticServer(join(root, "web/dist"));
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
  await page.selectOption("#view3d-backend", "webgl2");
  await page.click("#view3d-open");
  await page.waitForFunction(() => document.getElementById("view3d-legend").textContent.includes("seabed depth"), null, { timeout: 60_000 });
  await page.waitForTimeout(400);
  const shot = decodePng(await page.locator("#view3d-canvas").screenshot({ path: join(out, "view-page.png") }));
  check(nonBlank(shot.rgba) > 0.15, `the page's 3D view draws the built mission grid and the run (${(nonBlank(shot.rgba) * 100).toFixed(1)}% lit; ${await page.textContent("#view3d-status")})`);
  await page.fill("#view3d-exaggeration", "60");
  await page.dispatchEvent("#view3d-exaggeration", "input");
  await page.selectOption("#view3d-colormap", "topo");
  await page.selectOption("#view3d-contours", "50");
  await page.selectOption("#view3d-track", "time");
  await page.click("#view3d-top");
  await page.fill("#view3d-time", "400");
  await page.dispatchEvent("#view3d-time", "input");
  await page.waitForTimeout(400);
  const changed = decodePng(await page.locator("#view3d-canvas").screenshot({ path: join(out, "view-page-changed.png") }));
  check(comparePixels(shot.rgba, changed.rgba).matching < 0.9, "every display setting changes the picture (exaggeration, colours, isobaths, track colour, top view, playback)");
  // A science slice shown in the Science tab drapes in the view; current vectors follow.
  await page.click("#tab-science");
  await page.click("#science-show");
  await page.waitForFunction(() => document.getElementById("view3d-legend").textContent.includes("sampling value"), null, { timeout: 60_000 });
  check((await page.inputValue("#view3d-field")) === "drape", `the Science tab's slice is draped in the view (${await page.textContent("#view3d-legend")})`);
  await page.click("#tab-currents");
  await page.click("#slice-show");
  await page.waitForTimeout(600);
  const fields = decodePng(await page.locator("#view3d-canvas").screenshot({ path: join(out, "view-page-fields.png") }));
  check(comparePixels(changed.rgba, fields.rgba).matching < 0.9, "the draped field and the current vectors show in the view");
  check((await page.textContent("#view3d-error")) === "", `no view error (${await page.textContent("#view3d-error")})`);
  // A curtain of the prior along the executed track: the csf dives reach 100 m, so the
  // curtain is a thin band (about 0.4% of the frame); an unchanged frame differs by 0.
  await page.selectOption("#view3d-field", "off");
  await page.evaluate(() => { const e = document.getElementById("view3d-exaggeration"); e.value = "100"; e.dispatchEvent(new Event("input")); });
  await page.click("#view3d-oblique");
  // The csf track runs along the oblique view's line of sight: drag a quarter turn to see the curtain side-on.
  const box = await page.locator("#view3d-canvas").boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 157, box.y + box.height / 2, { steps: 4 });
  await page.mouse.up();
  await page.waitForTimeout(400);
  const flat = decodePng(await page.locator("#view3d-canvas").screenshot());
  await page.selectOption("#view3d-curtain", "prior");
  await page.waitForTimeout(800);
  const curtainShot = decodePng(await page.locator("#view3d-canvas").screenshot({ path: join(out, "view-page-curtain.png") }));
  check(comparePixels(flat.rgba, curtainShot.rgba).matching < 0.999 && (await page.textContent("#view3d-error")) === "",
    `a curtain of the prior along the track shows (${(100 * (1 - comparePixels(flat.rgba, curtainShot.rgba).matching)).toFixed(2)}% of pixels change; ${await page.textContent("#view3d-curtain-info")})`);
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
  await page.fill("#view3d-time", "0");
  await page.dispatchEvent("#view3d-time", "input");
  await page.click("#view3d-play");
  await page.waitForTimeout(800);
  const played = Number(await page.inputValue("#view3d-time"));
  check(played > 0 && played < 1000 && (await page.textContent("#view3d-play")) === "Pause", `Play moves the playback time forward (${played / 10}% after 0.8 s)`);
  await page.click("#view3d-play");
  check(consoleErrors().length === 0, `the page: no console errors ${JSON.stringify(consoleErrors())}`);
} finally {
  await browser.close();
  server.close();
}
finish();
