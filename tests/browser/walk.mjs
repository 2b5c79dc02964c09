// Walks every tab of the guided page in Debian's headless Chromium with the default
// episode: each tab's persisted object and checksum, bad input refused in the tab with
// the previous state kept, a hand-drawn route, an imported plan, kept routes over a pool
// of workers, the run, the fingerprint against `glider-range run --spec` for the spec the
// page exports (default and edited), the bundle byte-identical to the CLI's and
// re-imported, "change one thing", the share link in a fresh browser, reload restoring
// the session, offline reload, cancel, and accessibility basics. Screenshots of every tab
// go to target/browser/tab-*.png.
import { execFileSync } from "node:child_process";
import { readFile, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { startStaticServer } from "../../scripts/static-server.mjs";
import { axis, grid4, writeCdf1 } from "./cdf1.mjs";
import { checks, launch, workspace } from "./harness.mjs";

const { root, out, cli } = await workspace();
const shared = process.env.GLIDER_SHARED_DATA || join(root, "../shared/data"); // not committed: DEVELOPERS.md
const golden = (await readFile(join(root, "crates/core/tests/golden/csf-direct-seed1-fixed.txt"), "utf8")).match(/^fingerprint (\S+)/m)[1];
const bundleGolden = (await readFile(join(root, "crates/formats/tests/golden/bundle-csf-direct-seed1-fixed.txt"), "utf8")).split(" ")[1];

const { server, url } = await startStaticServer(join(root, "web/dist"));
const browser = await launch();
const { check, watch, consoleErrors, finish } = checks();
const ready = (page) => page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 90_000 });
const text = (page, sel) => page.textContent(sel);
const until = (page, fn, arg) => page.waitForFunction(fn, arg, { timeout: 90_000 });
const errorIn = (page, id) => until(page, (i) => document.getElementById(i).textContent.length > 0, id).then(() => text(page, `#${id}`));
// Like `until`, but a condition that never holds is a failed check, not a thrown timeout.
const within = (page, fn, arg) => page.waitForFunction(fn, arg, { timeout: 30_000 }).then(() => true, () => false);
const digest = (page) => page.evaluate(() => [...document.querySelectorAll("#card-body dd")].pop().textContent);
const shot = (page, name) => page.screenshot({ path: join(out, `tab-${name}.png`), fullPage: true });

function cliRun(specPath, name) {
  const said = execFileSync(cli, ["run", "--spec", specPath, "--out", join(out, name), "--bundle", join(out, `${name}.zip`)], { encoding: "utf8" });
  return { fingerprint: said.match(/fingerprint (sha256:\w+)/)[1], bundle: said.match(/\((\d+) bytes, (sha256:\w+)\)/)[2] };
}

async function runInPage(page) {
  await page.click("#tab-simulate");
  await page.evaluate(() => { document.getElementById("run-status").textContent = ""; });
  await page.click("#run");
  await until(page, () => document.getElementById("run-status").textContent.startsWith("Mission simulated"));
  return text(page, "#fingerprint");
}

async function saveSpec(page, name) {
  await page.click("#tab-validate");
  const [dl] = await Promise.all([page.waitForEvent("download"), page.click("#spec-download")]);
  const path = join(out, name);
  await dl.saveAs(path);
  return path;
}

try {
  const context = await browser.newContext({ viewport: { width: 1500, height: 1100 }, acceptDownloads: true });
  const page = await context.newPage();
  watch(page);
  await page.goto(url);
  await ready(page);
  // A first visit opens in learning mode; this walk is a researcher's, through every field.
  check((await page.getAttribute("body", "data-mode")) === "learning" && !(await page.isVisible("#m-start")),
    "a first visit opens in learning mode, with the rarely changed mission fields folded away");
  await page.click("#mode-switch");
  check(await page.isVisible("#card-body dd.researcher") && (await page.getAttribute("#mode-switch", "aria-pressed")) === "true",
    "the researcher view shows the checksums and provenance");
  const base = await digest(page);

  // 1 Bathymetry.
  check((await text(page, "#card-body")).includes("mission depth grid") && /sha256:[0-9a-f]{64}/.test(await text(page, "#card-body")),
    "Bathymetry shows the mission depth grid and masks with their sha256 and provenance");
  check((await text(page, "#card-body")).includes("111 × 146 nodes"), "the CSF mission grid is 111 × 146 nodes at 0.01°");
  const painted = await page.evaluate(() => {
    const c = document.getElementById("map"), d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4 * 97) colours.add(`${d[i]},${d[i + 1]},${d[i + 2]}`);
    return colours.size;
  });
  check(painted > 40, `the map is painted with relief colours (${painted} distinct colours sampled)`);
  await shot(page, "1-bathymetry");
  await page.fill("#win-w", "-75");
  await page.fill("#win-e", "-74");
  await page.click("#apply-window");
  const off = await errorIn(page, "bathymetry-error");
  check(off.includes("does not cover the mission window") && (await digest(page)) === base, `a window off the relief is refused in the tab and the episode kept: ${off}`);
  await page.fill("#win-w", "-88.05");
  await page.fill("#win-e", "-86.95");
  await page.fill("#nogo-name", "firing range");
  await page.fill("#nogo-vertices", "-87.50 29.55; -87.38 29.55; -87.38 29.70; -87.50 29.70");
  await page.click("#nogo-add");
  await until(page, () => document.getElementById("bathymetry-error").textContent.includes("firing range"));
  check((await digest(page)) === base && (await text(page, "#bathymetry-error")).includes("`direct` draws its legs straight: on Routes, choose a planner that goes around"),
    `a no-go zone across the route is refused, naming it and what to do: ${await text(page, "#bathymetry-error")}`);
  await page.fill("#nogo-vertices", "-88.00 30.00; -87.90 30.00; -87.90 30.10");
  await page.click("#nogo-add");
  await until(page, () => document.getElementById("nogo-list").children.length === 1);
  check((await digest(page)) !== base, "a no-go zone away from the route is accepted and changes the episode digest");
  await shot(page, "1-bathymetry-nogo");
  await page.click('[data-nogo="0"]');
  await within(page, () => document.getElementById("nogo-list").children.length === 0);
  const afterDelete = await digest(page);
  check(afterDelete === base, `deleting the zone returns to the base episode digest (${afterDelete.slice(0, 23)}…)`);

  // A dropped COG relief replaces ETOPO5; a truncated one is refused and nothing changes.
  await page.setInputFiles("#relief-file", join(root, "tests/data/formats/geotiff-derived/gom_cog_large.tif"));
  await until(page, (b) => [...document.querySelectorAll("#card-body dd")].pop().textContent !== b, base);
  check((await text(page, "#card-body")).includes("gom_cog_large.tif"), "a dropped COG relief is cut to the window, with the file in the grid's provenance");
  const withCog = await digest(page);
  await writeFile(join(out, "truncated.tif"), (await readFile(join(root, "tests/data/formats/geotiff-derived/gom_cog_large.tif"))).subarray(0, 4096));
  await page.setInputFiles("#relief-file", join(out, "truncated.tif"));
  const trunc = await errorIn(page, "bathymetry-error");
  check(trunc.includes("truncated.tif") && (await digest(page)) === withCog, `a truncated relief is refused by name and the grid kept: ${trunc}`);
  await page.click("#relief-reset");
  await until(page, (b) => [...document.querySelectorAll("#card-body dd")].pop().textContent === b, base);
  await page.evaluate(() => { document.getElementById("bathymetry-error").textContent = ""; });

  // 2 Currents.
  await page.click("#tab-currents");
  await page.click("#slice-show");
  await page.waitForTimeout(300);
  await shot(page, "2-currents");
  check((await text(page, "#currents-info")).includes("3 times"), `the frozen pack's time/depth support is shown: ${await text(page, "#currents-info")}`);
  await page.selectOption("#currents-mode", "analytic");
  await until(page, () => document.querySelector("#current-params [data-param=u_mps]") !== null);
  await until(page, () => document.getElementById("currents-info").textContent.includes("analytic"));
  const generators = await page.$$eval("#current-generator option", (os) => os.map((o) => o.value));
  check(generators.join() === "uniform,linear-shear,depth-shear,eddy,jet,tidal", `the current generators are the core's list: ${generators}`);
  await page.fill("#current-params-u_mps", "fast");
  await page.click("#current-apply");
  check((await errorIn(page, "currents-error")).includes("u (m/s) must be a number"), `a generator parameter that is not a number is refused by its label: ${await text(page, "#currents-error")}`);
  await page.fill("#current-params-u_mps", "0.25");
  await page.click("#current-apply");
  check(await within(page, () => window.gliderRange.state.session.spec.currents.field?.u_mps === 0.25),
    "a parameter typed in the generator's form reaches the spec");
  // A dropped HYCOM-layout file over the window: u grows 0.05 m/s per degree east.
  const lons = axis(-88.2, 0.1, 16), lats = axis(29.0, 0.1, 18), depths = [0, 100], hours = [0, 72];
  const u = (x) => 0.1 + 0.05 * (x + 88.2);
  const hycom = writeCdf1([["time", 2], ["depth", 2], ["lat", 18], ["lon", 16]], [
    { name: "time", dims: ["time"], data: hours, atts: { units: "hours since 2024-06-01 00:00:00" } },
    { name: "depth", dims: ["depth"], data: depths, atts: { units: "m", positive: "down" } },
    { name: "lat", dims: ["lat"], data: lats, atts: { units: "degrees_north" } },
    { name: "lon", dims: ["lon"], data: lons, atts: { units: "degrees_east" } },
    { name: "water_u", dims: ["time", "depth", "lat", "lon"], type: "float", atts: { units: "m/s" }, data: grid4(hours, depths, lats, lons, (t, z, y, x) => u(x)) },
    { name: "water_v", dims: ["time", "depth", "lat", "lon"], type: "float", atts: { units: "m/s" }, data: grid4(hours, depths, lats, lons, () => -0.05) },
  ]);
  await writeFile(join(out, "gulf_hycom.nc"), hycom);
  await page.setInputFiles("#current-file", join(out, "gulf_hycom.nc"));
  await until(page, () => document.getElementById("currents-info").textContent.includes("read as"));
  const slice = await page.evaluate(() => {
    const { client, state } = window.gliderRange;
    return client.request("currentSlice", { spec: JSON.stringify(state.session.spec), t_s: 36000, depth_m: 20, n: 4 });
  });
  const worst = Math.max(...slice.lon.map((x, k) => Math.max(Math.abs(slice.u[k] - u(x)), Math.abs(slice.v[k] + 0.05))));
  check(worst < 1e-6, `a dropped HYCOM-layout NetCDF becomes the current: the page samples u = 0.1 + 0.05·Δlon within ${worst.toExponential(1)} m/s`);
  await page.click("#slice-show");
  await shot(page, "2-currents-imported");
  // A ROMS file over the window (2-D lon_rho/lat_rho, s-levels, staggered u and v) imports
  // in the page as `glider-range episode import` imports it: one dispatch, one regridding.
  const rx = axis(-88.2, 0.1, 16), ry = axis(29.0, 0.1, 18);
  const mid = (a) => a.slice(1).map((x, k) => 0.5 * (x + a[k]));
  const plane = (ys, xs, f) => ys.flatMap((y) => xs.map((x) => f(x, y)));
  const twice = (a) => [...a, ...a, ...a, ...a];
  const roms = writeCdf1([["ocean_time", 2], ["s_rho", 2], ["eta_rho", 18], ["xi_rho", 16], ["eta_u", 18], ["xi_u", 15], ["eta_v", 17], ["xi_v", 16]], [
    { name: "ocean_time", dims: ["ocean_time"], data: [0, 259200], atts: { units: "seconds since 2024-06-01 00:00:00" } },
    { name: "s_rho", dims: ["s_rho"], data: [-0.75, -0.25], atts: { long_name: "S-coordinate at RHO-points" } },
    { name: "Cs_r", dims: ["s_rho"], data: [-0.75, -0.25], atts: {} },
    { name: "hc", dims: [], data: [10], atts: {} },
    { name: "Vtransform", dims: [], data: [2], atts: {} },
    { name: "h", dims: ["eta_rho", "xi_rho"], data: plane(ry, rx, () => 200), atts: { units: "meter" } },
    { name: "lon_rho", dims: ["eta_rho", "xi_rho"], data: plane(ry, rx, (x) => x), atts: { units: "degree_east" } },
    { name: "lat_rho", dims: ["eta_rho", "xi_rho"], data: plane(ry, rx, (x, y) => y), atts: { units: "degree_north" } },
    { name: "u", dims: ["ocean_time", "s_rho", "eta_u", "xi_u"], type: "float", atts: { units: "meter second-1" }, data: twice(plane(ry, mid(rx), (x) => u(x))) },
    { name: "v", dims: ["ocean_time", "s_rho", "eta_v", "xi_v"], type: "float", atts: { units: "meter second-1" }, data: twice(plane(mid(ry), rx, () => -0.05)) },
  ]);
  const romsPath = join(out, "gulf_roms.nc");
  await writeFile(romsPath, roms);
  await page.setInputFiles("#current-file", romsPath);
  await until(page, () => document.getElementById("currents-info").textContent.includes("gulf_roms.nc"));
  const inPage = await page.evaluate(() => window.gliderRange.state.session.spec.currents.field);
  execFileSync(cli, ["episode", "import", "gulf-roms", "--base", "csf", "--currents", romsPath, "--out", join(out, "gulf-roms")]);
  const byCli = JSON.parse(await readFile(join(out, "gulf-roms/episode.json"), "utf8")).currents.field;
  const same = ["axes", "u_mps", "v_mps"].every((k) => JSON.stringify(inPage?.[k]) === JSON.stringify(byCli[k]));
  check(same, `a dropped ROMS file gives the page the current that episode import writes (axes, u, v): ${await text(page, "#currents-info")}`);
  const romsSlice = await page.evaluate(() => {
    const { client, state } = window.gliderRange;
    return client.request("currentSlice", { spec: JSON.stringify(state.session.spec), t_s: 36000, depth_m: 20, n: 4 });
  });
  const romsWorst = Math.max(...romsSlice.lon.map((x, k) => Math.max(Math.abs(romsSlice.u[k] - u(x)), Math.abs(romsSlice.v[k] + 0.05))));
  check(romsWorst < 1e-5, `the ROMS current is u = 0.1 + 0.05·Δlon, v = −0.05 within ${romsWorst.toExponential(1)} m/s`);
  await page.setInputFiles("#current-file", join(shared, "currents/wa_RTOFS_global.nc"));
  const far = await errorIn(page, "currents-error");
  check(far.includes("wa_RTOFS_global.nc") && far.includes("Nothing was changed"), `a current file that misses the window is refused by name: ${far}`);
  await page.selectOption("#currents-mode", "frozen");
  await until(page, (b) => [...document.querySelectorAll("#card-body dd")].pop().textContent === b, base);
  // What the planners see: a daily forecast of the frozen currents. Its skills are the CLI's
  // for the same model (`run --forecast-error 1 --forecast-every-h 24`, seed 1), and its
  // vectors differ from the truth's.
  await page.selectOption("#forecast-mode", "forecast");
  await page.fill("#forecast-error", "1");
  await page.fill("#forecast-every", "24");
  await page.click("#forecast-apply");
  await until(page, () => document.getElementById("forecast-info").textContent.includes("3 forecasts"));
  const cliSkills = execFileSync(cli, ["run", "--episode", "csf", "--forecast-error", "1", "--forecast-every-h", "24", "--out", join(out, "forecast-cli")], { encoding: "utf8" })
    .match(/while in use, by issue: (.*)/)[1].split(", ").map((x) => Number(x.split(": ")[1]).toFixed(2));
  const pageSkills = [...(await text(page, "#forecast-info")).matchAll(/\d+ h: (-?\d+\.\d+)/g)].map((m) => m[1]);
  check(pageSkills.join() === cliSkills.join(), `the page's daily forecasts have the CLI's skills against the truth: ${pageSkills.join(", ")} (CLI ${cliSkills.join(", ")})`);
  const vectors = await page.evaluate(async () => {
    const { client, state } = window.gliderRange, spec = JSON.stringify(state.session.spec);
    const [truth, seen] = await Promise.all([false, true].map((forecast) => client.request("currentSlice", { spec, t_s: 108000, depth_m: 0, n: 6, forecast })));
    return Math.max(...truth.u.map((x, k) => Math.hypot(x - seen.u[k], truth.v[k] - seen.v[k])));
  });
  check(vectors > 0.01, `the forecast planners see differs from the currents the glider flies (up to ${vectors.toFixed(3)} m/s at 30 h)`);
  await page.selectOption("#slice-field", "forecast");
  await page.click("#slice-show");
  await page.waitForTimeout(300);
  await shot(page, "2-currents-forecast");
  await page.fill("#forecast-error", "9");
  await page.click("#forecast-apply");
  const level = await errorIn(page, "currents-error");
  check(level.includes("forecast error level 9"), `an error level out of range is refused by name: ${level}`);
  await page.selectOption("#forecast-mode", "truth");
  await until(page, (b) => [...document.querySelectorAll("#card-body dd")].pop().textContent === b, base);
  check(await within(page, () => window.gliderRange.state.session.spec.forecast === undefined), "planners see the truth again: the spec has no forecast");

  // 3 Science.
  await page.click("#tab-science");
  const roles = await page.$$eval("#science-role option", (os) => os.map((o) => o.value));
  check(!roles.includes("reference"), `the hidden reference is not a role the Science tab can show (${roles.join(", ")})`);
  await page.click("#science-show");
  await until(page, () => document.getElementById("science-info").textContent.includes("sampling value at"));
  await shot(page, "3-science");
  await page.selectOption("#science-mode", "osse");
  await until(page, () => document.querySelector("#science-params [data-param='center.lon_deg']") !== null);
  const osseNames = await page.$$eval("#science-generator option", (os) => os.map((o) => o.value));
  check(osseNames.join() === "front,eddy,plume,multiscale,bathymetry_linked", `the OSSE generators are the core's registry: ${osseNames}`);
  const widthHelp = await page.getAttribute("label:has(#science-params-width_m)", "title");
  check(Boolean(widthHelp?.includes("half-width")), `each parameter carries the core schema's description: width_m says “${widthHelp}”`);
  await until(page, (b) => [...document.querySelectorAll("#card-body dd")].pop().textContent !== b, base);
  await shot(page, "3-science-osse");
  check((await text(page, "#card-body")).includes("osse"), "a generated OSSE front replaces the frozen environment, with its generator in the provenance");
  // A dropped CF temperature in kelvin becomes the hidden reference, in °C.
  const kelvin = writeCdf1([["time", 2], ["depth", 2], ["lat", 18], ["lon", 16]], [
    { name: "time", dims: ["time"], data: hours, atts: { units: "hours since 2024-06-01 00:00:00" } },
    { name: "depth", dims: ["depth"], data: [0, 200], atts: { units: "m", positive: "down" } },
    { name: "lat", dims: ["lat"], data: lats, atts: { units: "degrees_north" } },
    { name: "lon", dims: ["lon"], data: lons, atts: { units: "degrees_east" } },
    { name: "temperature", dims: ["time", "depth", "lat", "lon"], type: "float", atts: { standard_name: "sea_water_temperature", units: "K" },
      data: grid4(hours, [0, 200], lats, lons, (t, z, y, x) => 300.15 + 0.5 * (x + 88.2) - 0.01 * z) },
  ]);
  await writeFile(join(out, "gulf_temperature.nc"), kelvin);
  await page.setInputFiles("#science-file", join(out, "gulf_temperature.nc"));
  await until(page, () => document.getElementById("science-info").textContent.includes("read as"));
  check((await text(page, "#card-body")).includes("gulf_temperature.nc"), `a dropped CF temperature (K) becomes the hidden reference, with its file in the provenance: ${await text(page, "#science-info")}`);
  await page.selectOption("#science-role", "prior");
  await page.click("#science-show");
  await until(page, () => document.getElementById("science-info").textContent.startsWith("prior at"));
  const [lo, hi] = (await text(page, "#science-info")).match(/(-?[0-9.]+) \(dark\) to (-?[0-9.]+)/).slice(1).map(Number);
  check(Math.abs(hi - lo) < 1e-3 && lo > 26 && lo < 28, `its prior is the level mean, flat across the window in °C: ${await text(page, "#science-info")}`);
  check((await text(page, "#science-info")).endsWith("(yellow) degC."), `the slice's range says its unit: ${await text(page, "#science-info")}`);
  const bar = await page.evaluate(() => {
    const el = document.getElementById("map-colourbar");
    return { shown: !el.hidden, title: el.querySelector(".map-bar-title")?.textContent ?? "", ticks: [...el.querySelectorAll(".map-bar-ticks span")].map((t) => Number(t.textContent)) };
  });
  // This prior is flat, so its bar has the one value it takes.
  check(bar.shown && bar.title.includes("degC") && bar.ticks.length === 1 && Math.abs(bar.ticks[0] - lo) < 0.5,
    `the map has a colour bar for the slice with its unit and its value: ${bar.title} [${bar.ticks.join(", ")}]`);
  // Beside the reference: a sampling value that is 1 east of −87.6° and 0 west of it, and an
  // uncertainty of 0.4 K, a spread, which stays 0.4 in degC.
  const side = (name, units, f) => writeCdf1([["time", 2], ["depth", 2], ["lat", 18], ["lon", 16]], [
    { name: "time", dims: ["time"], data: hours, atts: { units: "hours since 2024-06-01 00:00:00" } },
    { name: "depth", dims: ["depth"], data: [0, 200], atts: { units: "m", positive: "down" } },
    { name: "lat", dims: ["lat"], data: lats, atts: { units: "degrees_north" } },
    { name: "lon", dims: ["lon"], data: lons, atts: { units: "degrees_east" } },
    { name, dims: ["time", "depth", "lat", "lon"], type: "float", atts: units ? { units } : {}, data: grid4(hours, [0, 200], lats, lons, (t, z, y, x) => f(x)) },
  ]);
  await writeFile(join(out, "gulf_value.nc"), side("sampling_value", null, (x) => (x > -87.6 ? 1 : 0)));
  await writeFile(join(out, "gulf_sigma.nc"), side("sigma", "K", () => 0.4));
  for (const [role, file] of [["sampling_value", "gulf_value.nc"], ["uncertainty", "gulf_sigma.nc"]]) {
    await page.selectOption("#science-file-role", role);
    await page.evaluate(() => { document.getElementById("science-info").textContent = ""; });
    await page.setInputFiles("#science-file", join(out, file));
    await until(page, (f) => document.getElementById("science-info").textContent.includes(f), file);
  }
  const roles2 = await page.evaluate(() => {
    const s = window.gliderRange.state.session.spec.science;
    const finite = (r) => (s[r]?.field.values ?? []).filter((v) => v !== null);
    return { value: [...new Set(finite("sampling_value"))].sort(), sigma: [...new Set(finite("uncertainty").map((v) => v.toFixed(4)))] };
  });
  check(roles2.value.join() === "0,1" && roles2.sigma.join() === "0.4000",
    `a dropped sampling value and uncertainty go beside the reference (values ${roles2.value.join(", ")}; spread ${roles2.sigma.join(", ")} degC, not offset from K)`);
  await page.selectOption("#science-role", "sampling_value");
  await page.click("#science-show");
  await until(page, () => document.getElementById("science-info").textContent.startsWith("sampling value at"));
  check((await text(page, "#science-info")).includes("0.000 (dark) to 1.000 (yellow)"), `the map shows the imported sampling value: ${await text(page, "#science-info")}`);
  await shot(page, "3-science-imported-roles");
  await page.selectOption("#science-file-role", "reference");
  await page.selectOption("#science-mode", "frozen");
  await until(page, (b) => [...document.querySelectorAll("#card-body dd")].pop().textContent === b, base);
  await page.selectOption("#science-file-role", "prior");
  await page.setInputFiles("#science-file", join(out, "gulf_sigma.nc"));
  const first = await errorIn(page, "science-error");
  check(first.includes("drop the hidden reference first"), `a prior dropped before any reference is refused: ${first}`);
  await page.selectOption("#science-file-role", "reference");
  // The prior's error level and the evaluator's kernel: filled from the built field, edited
  // into the spec, refused by the core's field name, and reset.
  check(await within(page, () => document.getElementById("kernel-h").value === "6" && document.getElementById("kernel-w").value === "0.5"),
    `the kernel fields show the frozen evaluator's (6 km, prior weight 0.5): ${await page.inputValue("#kernel-h")} km, ${await page.inputValue("#kernel-w")}`);
  await page.fill("#prior-error", "2");
  await page.fill("#kernel-h", "12");
  await page.click("#evaluator-apply");
  check(await within(page, () => {
    const s = window.gliderRange.state.session.spec;
    return s.prior_error === 2 && s.kernel?.horizontal_scale_m === 12000 && s.kernel.vertical_scale_m === 20;
  }), "the prior error level and a 12 km kernel reach the spec");
  await shot(page, "3-science-evaluator");
  await page.fill("#kernel-w", "-1");
  await page.click("#evaluator-apply");
  const weight = await errorIn(page, "science-error");
  check(weight.includes("objective.kernel.prior_weight"), `a negative prior weight is refused by name: ${weight}`);
  // The paper's saturated regime, from the core's calibration: the same skill as the
  // CLI's `bench --preset paper-saturated` gives the direct transit on CSF.
  await page.click("#evaluator-saturated");
  check(await within(page, () => {
    const s = window.gliderRange.state.session.spec;
    return s.prior_bias_only === true && s.kernel?.horizontal_scale_m === 300000 && document.getElementById("prior-bias-only").checked;
  }), "the saturated regime's button sets a strong prior and the core's 300 km kernel");
  const saturatedRun = await page.evaluate(async () => {
    const { client, state } = window.gliderRange;
    const r = await client.request("run", { spec: JSON.stringify(state.session.spec) });
    return r.metrics.skill;
  });
  execFileSync(cli, ["bench", "--preset", "paper-saturated", "--episodes", "csf-saturated", "--seeds", "1", "--out", join(out, "saturated-bench")]);
  const benchSkill = (await readFile(join(out, "saturated-bench/summary.csv"), "utf8")).split("\n").find((l) => l.includes(",direct,") && l.includes(",fixed,"));
  const header = (await readFile(join(out, "saturated-bench/summary.csv"), "utf8")).split("\n")[0].split(",");
  const cliSkill = Number(benchSkill.split(",")[header.indexOf("skill")]);
  check(Math.abs(saturatedRun - cliSkill) < 1e-9 && saturatedRun > 0.96 && saturatedRun < 0.97,
    `in the saturated regime the direct transit scores ${saturatedRun.toFixed(6)}, as bench --preset paper-saturated gives it (${cliSkill.toFixed(6)})`);
  await page.click("#evaluator-reset");
  await until(page, (b) => [...document.querySelectorAll("#card-body dd")].pop().textContent === b, base);

  // 4 Segments.
  // The corridor is drawn when the map shows a tinted band along the deployment–recovery
  // line: the pixels that change when it is switched off all lie within its 8 km half-width
  // (plus a grid cell), the band reaches from one end of the line to the other, and the map
  // holds it as the segments layer, cell by cell.
  await page.click("#tab-segments");
  await page.selectOption("#segments-mode", "corridor");
  await page.click("#segments-apply");
  await until(page, () => document.getElementById("segments-info").textContent.includes("corridor"));
  await shot(page, "4-segments");
  const corridorInfo = await text(page, "#segments-info");
  const layer = await page.evaluate(() => {
    const m = window.gliderRange.map, seg = m.layers.segments;
    window.corridorPixels = Array.from(m.canvas.getContext("2d").getImageData(0, 0, m.canvas.width, m.canvas.height).data);
    return seg && { shown: m.shown.has("segments"), inside: seg.values.filter((k) => k >= 0).length, outside: seg.values.filter((k) => k < 0).length };
  });
  await page.selectOption("#segments-mode", "off");
  await page.click("#segments-apply");
  await until(page, (b) => [...document.querySelectorAll("#card-body dd")].pop().textContent === b, base);
  const band = await page.evaluate(async () => {
    const m = window.gliderRange.map, c = m.canvas, p = m.projection(), g = window.gliderRange.state.session.spec.mission.fleet[0];
    const now = c.getContext("2d").getImageData(0, 0, c.width, c.height).data, before = window.corridorPixels;
    // The corridor's tint and the darkening outside it, as the page paints them.
    const { PAINT } = await import(new URL("app/raster.js", document.baseURI).href);
    const tint = [0, -1].map((k) => { const t = new Uint8ClampedArray(4); PAINT.segments(k, t, 0); return t; });
    const over = (t, o) => [0, 1, 2].map((i) => (t[3] / 255) * t[i] + (1 - t[3] / 255) * now[o + i]);
    const off = (q, o) => Math.hypot(...[0, 1, 2].map((i) => q[i] - before[o + i]));
    const k0 = Math.cos(((g.deployment.lat_deg + g.recovery.lat_deg) / 2) * Math.PI / 180), km = 111.32;
    const a = [g.deployment.lon_deg * k0 * km, g.deployment.lat_deg * km], b = [g.recovery.lon_deg * k0 * km, g.recovery.lat_deg * km];
    const along = (x, y) => ((x - a[0]) * (b[0] - a[0]) + (y - a[1]) * (b[1] - a[1])) / ((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2);
    let changed = 0, darkened = 0, farthest = 0, first = 1, last = 0;
    for (let py = 0; py < c.height; py++) {
      for (let px = 0; px < c.width; px++) {
        const o = (py * c.width + px) * 4;
        if (now[o] === before[o] && now[o + 1] === before[o + 1] && now[o + 2] === before[o + 2]) continue;
        // `before` is the corridor drawn, `now` without it: inside, the segment's tint had
        // been laid over the map; outside, the darkening.
        if (off(over(tint[1], o), o) <= off(over(tint[0], o), o)) { darkened++; continue; }
        const [lon, lat] = p.inv(px + 0.5, py + 0.5), x = lon * k0 * km, y = lat * km;
        const t = Math.max(0, Math.min(1, along(x, y)));
        farthest = Math.max(farthest, Math.hypot(x - (a[0] + t * (b[0] - a[0])), y - (a[1] + t * (b[1] - a[1]))));
        first = Math.min(first, along(x, y)); last = Math.max(last, along(x, y));
        changed++;
      }
    }
    return { changed, darkened, farthest, first, last };
  });
  check(layer && layer.shown && layer.inside > 0 && layer.outside > layer.inside && band.changed > 1000 && band.darkened > band.changed && band.farthest < 8 + 1.5
    && band.first < 0.05 && band.last > 0.95,
    `a survey corridor is drawn: ${corridorInfo} ${layer ? `${layer.inside} of ${layer.inside + layer.outside} cells inside` : "no segments layer"}; `
    + `${band.changed} map pixels tinted, all within ${band.farthest.toFixed(2)} km of the line, from ${band.first.toFixed(2)} to ${band.last.toFixed(2)} along it; ${band.darkened} outside darkened`);

  // 5 Routes: a hand-drawn waypoint in water, one on land refused, an imported plan.
  await page.click("#tab-routes");
  await page.click("#route-draw");
  const px = (lon, lat) => page.evaluate(([x, y]) => {
    const m = window.gliderRange.map, c = m.canvas, r = c.getBoundingClientRect(), p = m.projection();
    return [r.left + (p.X(x) * r.width) / c.width, r.top + (p.Y(y) * r.height) / c.height];
  }, [lon, lat]);
  const [wx, wy] = await px(-87.55, 29.62);
  await page.mouse.click(wx, wy);
  await until(page, () => document.getElementById("routes-info").textContent.startsWith("Waypoint added"));
  check((await page.$$("#waypoints tbody tr")).length === 3, "a waypoint clicked in water joins the hand-drawn route");
  const [lx, ly] = await px(-87.70, 30.45);
  await page.mouse.click(lx, ly);
  const land = await errorIn(page, "routes-error");
  check(land.includes("on land") && (await page.$$("#waypoints tbody tr")).length === 3, `a waypoint on land is refused and the route kept: ${land}`);
  // The refusal is shown where the click was, under the map, inside the window.
  const near = await page.evaluate(() => {
    const p = document.querySelector("#map + .near-error");
    const r = p?.getBoundingClientRect();
    return { text: p?.textContent ?? "", inView: Boolean(r && r.top >= 0 && r.bottom <= innerHeight) };
  });
  check(near.text.includes("on land") && near.inView, `the refusal appears right under the map, in view (${near.inView}): ${near.text}`);
  await page.mouse.move(wx, wy);
  const readout = await text(page, "#map-status");
  check(/^\d+\.\d{3}°N \d+\.\d{3}°W · depth \d+ m · (open|shallow) water$/.test(readout), `the pointer readout says °W and the depth under the pointer: ${readout}`);
  await shot(page, "5-routes-manual");
  // With the plan check off, the land waypoint is accepted and the run reports the violation.
  await page.click("#tab-simulate");
  await page.uncheck("#check-plan");
  await until(page, () => window.gliderRange.state.session.spec.check_plan === false);
  await page.click("#tab-routes");
  await page.click("#route-draw");
  await page.mouse.click(lx, ly);
  await until(page, () => document.querySelectorAll("#waypoints tbody tr").length === 4);
  await until(page, () => document.getElementById("route-budget").textContent.includes("Warning"));
  const warned = await text(page, "#route-budget");
  check(/Warning: plan for glider `g1`, waypoint \d at .* is (on land|outside the mission grid)\. The plan check is off .* it will be flown as it is/.test(warned), `with the plan check off, Routes warns that the route leaves open water: ${warned}`);
  await runInPage(page);
  const rows = await page.$$eval("#metrics tr", (trs) => trs.map((tr) => tr.textContent));
  const done = rows.find((t) => t.includes("completed / recovered")), hard = rows.find((t) => t.includes("hard violations"));
  check(done.endsWith("false / false") || !hard.endsWith("0"), `with the plan check off, a route over land is flown and fails visibly (${done}; ${hard})`);
  const whatEnded = await text(page, "#run-status");
  check(/Glider g1 (ran onto land|was stranded at the surface|hit the seabed|left the mission grid|was still on its way through its waypoints when the horizon came)/.test(whatEnded), `the run says what ended it: ${whatEnded}`);
  // Deleting a waypoint from the keyboard: the row goes, and focus moves to the delete
  // button of the row now in its place, not to the page's body.
  await page.click("#tab-routes");
  await page.focus('[data-wp-del="2"]');
  await page.keyboard.press("Enter");
  await until(page, () => document.querySelectorAll("#waypoints tbody tr").length === 3);
  const focused = await page.evaluate(() => {
    const el = document.activeElement;
    return { inTable: document.getElementById("waypoints").contains(el), row: el.dataset.wpDel, label: el.getAttribute("aria-label") };
  });
  check(focused.inTable && focused.row === "2" && focused.label === "Delete waypoint 3",
    `a waypoint deleted from the keyboard leaves focus on the next row's delete button (${focused.label ?? "none"}, in the table: ${focused.inTable})`);
  await page.click("#tab-validate");
  const stale = await page.$eval("#panel-validate [data-stale]", (p) => (p.hidden ? "" : p.textContent));
  check(stale.startsWith("Out of date"), `after a route edit, Validate marks the shown run out of date: ${stale}`);
  await page.click("#tab-simulate");
  await page.check("#check-plan");
  await until(page, () => window.gliderRange.state.session.spec.check_plan === true);
  await page.click("#tab-routes");
  await page.fill("#route-name", "hand-drawn");
  await page.click("#route-keep");
  const plan = join(out, "external.geojson");
  await writeFile(plan, JSON.stringify({ type: "Feature", properties: { planner: "my-rl-policy", version: "0.3" },
    geometry: { type: "LineString", coordinates: [[-87.30, 29.80], [-87.45, 29.55], [-87.63, 29.35]] } }));
  await page.setInputFiles("#plan-file", plan);
  await until(page, () => document.getElementById("routes-info").textContent.startsWith("Imported"));
  check((await text(page, "#routes-info")).includes("3 waypoints"), `an external planner's GeoJSON plan is imported: ${await text(page, "#routes-info")}`);
  await page.fill("#route-name", "imported");
  await page.click("#route-keep");
  const badPlan = join(out, "bad-plan.csv");
  await writeFile(badPlan, "lon_deg,lat_deg\n-87.3,29.8\n-87.4,north\n");
  await page.setInputFiles("#plan-file", badPlan);
  const bad = await errorIn(page, "routes-error");
  check(bad.includes("bad-plan.csv") && bad.includes("Nothing was changed"), `a broken plan file is refused by name: ${bad}`);
  await page.selectOption("#planner", "direct");
  await page.fill("#route-seed", "1");
  await page.click("#route-apply");
  await until(page, () => document.querySelectorAll("#waypoints tbody tr").length === 2);
  check((await text(page, "#routes-info")).startsWith("Planned with direct, seed 1: 2 waypoints."), `choosing a planner says what it planned: ${await text(page, "#routes-info")}`);
  await page.fill("#route-name", "direct");
  await page.click("#route-keep");
  await page.click("#routes-run");
  await until(page, () => document.getElementById("routes-info").textContent.startsWith("Ran 3 routes"));
  const kept = await page.$$eval("#kept-routes tbody tr", (trs) => trs.map((tr) => tr.children[4].textContent));
  check(kept.length === 3 && kept.every((s) => s !== "—"), `three kept routes ran side by side on a pool of workers (skills ${kept.join(", ")}): ${await text(page, "#routes-info")}`);
  await shot(page, "5-routes");

  await page.click("#tab-validate");
  await page.click("#ref-show");
  check((await errorIn(page, "validate-error")).includes("only after it is scored"), "before a run, the hidden reference is refused");
  check((await text(page, "#ref-show + .near-error")).includes("only after it is scored"), "the refusal is shown beside the button that asked");
  await page.evaluate(() => { document.getElementById("validate-error").textContent = ""; });

  // 6 Mission: an infeasible horizon is refused with the reason.
  await page.click("#tab-mission");
  check(await page.evaluate(() => !document.getElementById("map-colourbar").checkVisibility() && !document.getElementById("run-legend").checkVisibility()),
    "off the Science and Validate tabs the slice's colour bar is not on screen, nor the empty run legend");
  await page.fill("#m-horizon", "12");
  await page.click("#mission-apply");
  const horizon = await errorIn(page, "mission-error");
  check(horizon.includes("lower bound") && (await digest(page)) === base, `a 12 h horizon is refused with the lower bound: ${horizon}`);
  check(await page.inputValue("#m-horizon") === "60", `the refused horizon is reverted in its field to the kept 60 h (${await page.inputValue("#m-horizon")})`);
  await page.evaluate(() => { document.getElementById("mission-error").textContent = ""; });
  await page.fill("#m-horizon", "-10");
  await page.click("#mission-apply");
  const negative = await errorIn(page, "mission-error");
  check(negative.includes("Horizon (h) = -10: must be a positive") && negative.includes("`clock.horizon_s` = -36000"), `a negative horizon is refused in the form's words and hours: ${negative}`);
  await page.fill("#m-horizon", "60");
  await page.evaluate(() => { document.getElementById("mission-error").textContent = ""; });
  await page.fill("#m-speed", "4.2");
  await page.click("#mission-apply");
  const fast = await errorIn(page, "mission-error");
  check(fast.includes("Speed through water (m/s) = 4.2: is over 2 m/s") && (await digest(page)) === base, `a slipped decimal point in the speed is refused: ${fast}`);
  await shot(page, "6-mission-refused");
  // One slip does not undo the other edits made with it: only the refused field goes back.
  const dwell = await page.inputValue("#m-dwell");
  await page.evaluate(() => { document.getElementById("mission-error").textContent = ""; });
  await page.fill("#m-speed", "4.2");
  await page.fill("#m-dwell", "600");
  await page.click("#mission-apply");
  const partly = await errorIn(page, "mission-error");
  check(partly.startsWith("Applied, except: Speed through water (m/s) = 4.2: is over 2 m/s") && partly.includes("it is back at 0.42"),
    `a refused speed is put back and the rest applied: ${partly}`);
  check(await within(page, () => window.gliderRange.state.session.spec.mission.waypoints.dwell_s === 600)
    && await page.inputValue("#m-speed") === "0.42" && await page.inputValue("#m-dwell") === "600",
    `the dwell edit made with it is kept (${await page.inputValue("#m-dwell")} s), the speed back at ${await page.inputValue("#m-speed")}`);
  await shot(page, "6-mission-partly");
  await page.fill("#m-dwell", dwell);
  await page.click("#mission-apply");
  await until(page, () => window.gliderRange.state.session.spec.mission.waypoints.dwell_s !== 600);
  check((await digest(page)) === base, "with the dwell put back, the experiment is the one it was");
  // A horizon past the episode's 60 h of currents and science is flown, and said to be.
  await page.fill("#m-horizon", "80");
  await page.click("#mission-apply");
  await until(page, () => document.getElementById("preflight").textContent.includes("80 h horizon runs past"));
  check((await text(page, "#preflight")).includes("the currents end at 60.0 h (past it: held at the edge value)"), `a horizon past the data says so: ${await text(page, "#preflight")}`);
  await page.fill("#m-horizon", "60");
  await page.click("#mission-apply");
  await until(page, () => !document.getElementById("preflight").textContent.includes("runs past"));
  check((await digest(page)) === base, "back at 60 h, the experiment is the one it was");
  check((await text(page, "#preflight")).includes("74.076 km"), `preflight shows the separation and lower bound: ${await text(page, "#preflight")}`);
  await shot(page, "6-mission");

  // A fleet of two with responsibility partitions: both gliders fly and are scored.
  await page.fill("#m-fleet", "2");
  await page.click("#mission-apply");
  await until(page, () => document.getElementById("preflight").textContent.includes("glider 2 ("));
  await page.click("#tab-segments");
  await page.selectOption("#segments-mode", "partition");
  await page.click("#segments-apply");
  await until(page, () => document.getElementById("segments-info").textContent.includes("responsibility of g2"));
  await shot(page, "4-segments-partition");
  await runInPage(page);
  const tracks = await page.evaluate(() => window.gliderRange.map.layers.tracks.length);
  check(tracks === 2, `a fleet of two with a Voronoi partition flies two executed tracks (${await text(page, "#segments-info")})`);
  await page.click("#tab-segments");
  await page.selectOption("#segments-mode", "off");
  await page.click("#segments-apply");
  // Segments are part of the episode: off, its digest is the base one again.
  await until(page, (b) => [...document.querySelectorAll("#card-body dd")].pop().textContent === b, base);
  await page.click("#tab-mission");
  await page.fill("#m-fleet", "1");
  await page.click("#mission-apply");
  // A mission edit leaves the episode digest alone: wait for the preflight it changes.
  await until(page, () => !document.getElementById("preflight").textContent.includes("glider 2 ("));

  // 7 Simulate and 8 Validate: the default spec flies to the golden fingerprint and bundle.
  const fp = await runInPage(page);
  check(fp === golden, `the page's default experiment gives the golden fingerprint ${golden}`);
  const ended = await text(page, "#run-status");
  check(/ended at 42\.2 h because the glider reached its recovery point, 17\.8 h before the 60 h horizon/.test(ended), `Simulate says why the run ended when it did: ${ended}`);
  await page.click("#tab-routes");
  const budget = await text(page, "#route-budget");
  check(/^Route: 74\.\d km, 49\.0 h through still water at 0\.42 m\/s; 11\.0 h to spare in the 60 h horizon\.$/.test(budget), `the Routes tab gives the route's own budget: ${budget}`);
  await page.click("#tab-simulate");
  await page.waitForSelector("#depth-plot canvas");
  check((await text(page, "#playback-time")) === "t = 43 h (the end of the run)", `the playback slider says its time: ${await text(page, "#playback-time")}`);
  await page.fill("#playback", "20");
  await page.dispatchEvent("#playback", "input");
  check((await text(page, "#playback-time")) === "t = 20.0 h of 43 h", `moving it says the time shown: ${await text(page, "#playback-time")}`);
  await page.fill("#playback", "43");
  await page.dispatchEvent("#playback", "input");
  await shot(page, "7-simulate");
  const specPath = await saveSpec(page, "page-spec.json");
  const native = cliRun(specPath, "cli-default");
  check(native.fingerprint === fp, `glider-range run --spec on the page's spec.json gives the same fingerprint (${native.fingerprint})`);
  await page.waitForSelector("#bundle-digest");
  const pageBundle = await text(page, "#bundle-digest");
  check(pageBundle === native.bundle && pageBundle === bundleGolden, `the page's bundle ${pageBundle} is the CLI's, byte for byte`);
  const [bdl] = await Promise.all([page.waitForEvent("download"), page.click("#bundle-link")]);
  const bundlePath = join(out, "page-bundle.zip");
  await bdl.saveAs(bundlePath);
  await page.setInputFiles("#bundle-input", bundlePath);
  await until(page, () => /verified|error/i.test(document.getElementById("bundle-check").textContent) && !document.getElementById("bundle-check").textContent.startsWith("Checking"));
  check((await text(page, "#bundle-check")).includes("verified"), `the exported bundle re-imports and verifies: ${await text(page, "#bundle-check")}`);
  const edited = Buffer.from(await readFile(bundlePath));
  edited[edited.length >> 1] ^= 0x40;
  await writeFile(join(out, "edited-bundle.zip"), edited);
  await page.setInputFiles("#bundle-input", join(out, "edited-bundle.zip"));
  await until(page, () => document.getElementById("bundle-check").className === "error");
  check((await text(page, "#bundle-check")).includes("edited-bundle.zip"), "an edited bundle is refused by name");

  // An edited experiment: currents off, bathymetry A*, deep dives — page and CLI agree.
  await page.click("#tab-currents");
  await page.selectOption("#currents-mode", "off");
  await until(page, () => document.getElementById("currents-info").textContent.startsWith("Current field: off"));
  await page.click("#tab-routes");
  await page.selectOption("#planner", "bathy-astar");
  await page.click("#route-apply");
  await until(page, () => document.querySelector("#card-body").textContent.includes("bathy-astar"));
  await page.click("#tab-mission");
  await page.selectOption("#m-dive", "deep");
  await page.click("#mission-apply");
  // A mission edit leaves the episode digest alone: wait for the spec it changes.
  await until(page, () => window.gliderRange.state.session.spec.mission.fleet[0].dive.name === "deep");
  const fp2 = await runInPage(page);
  const native2 = cliRun(await saveSpec(page, "page-spec-edited.json"), "cli-edited");
  check(native2.fingerprint === fp2 && fp2 !== golden, `an edited experiment gives the same fingerprint in the page and the CLI (${fp2})`);
  check((await text(page, "#bundle-digest")) === native2.bundle, "and the same bundle bytes");

  // The flight tier: the Slocum flight model flies the same experiment in the page and the CLI.
  await page.click("#tab-mission");
  // Predicates are functions with an argument: the page's Content-Security-Policy forbids
  // the string evaluation (eval, new Function) that shipping one function into another needs.
  const tierIs = (tier) => (window.gliderRange.state.session.spec.mission.fleet[0].vehicle.flight?.tier ?? "kinematic") === tier;
  await page.selectOption("#m-flight", "dynamic-flight");
  check(!(await page.isDisabled("#m-pump")), "choosing a flight tier enables its pitch and pump inputs");
  // A common ±250 cm³ pump flies a 0.318 m/s yo: too slow for the 60 h horizon, which the
  // preflight says by that speed; the benchmark trim's ±420 cm³ is accepted.
  await page.fill("#m-pump", "250");
  await page.click("#mission-apply");
  const slow = await errorIn(page, "mission-error");
  check(slow.includes("lower bound 64.") && slow.includes("at 0.3183 m/s"), `a trim too slow for the horizon is refused by the speed it flies: ${slow}`);
  await page.selectOption("#m-flight", "dynamic-flight");
  await page.fill("#m-pump", "420");
  await page.click("#mission-apply");
  await until(page, (tier) => ((window.gliderRange.state.session.spec.mission.fleet[0].vehicle.flight?.tier ?? "kinematic") === tier)
    || !document.getElementById("mission-error").textContent.includes("0.3183"), "dynamic-flight");
  check(await within(page, tierIs, "dynamic-flight") && (await text(page, "#mission-error")) === "",
    `the flight vehicle is accepted: ${await text(page, "#mission-error")}`);
  const fpFlight = await runInPage(page);
  const pump = await page.evaluate(() => [...document.querySelectorAll("#metrics tr")].find((r) => r.textContent.includes("pump work"))?.textContent || "");
  await shot(page, "7-simulate-dynamic-flight");
  const nativeFlight = cliRun(await saveSpec(page, "page-spec-flight.json"), "cli-flight");
  check(nativeFlight.fingerprint === fpFlight && fpFlight !== fp2 && /kJ/.test(pump),
    `dynamic flight (420 cm³ pump) gives the same fingerprint in the page and the CLI (${fpFlight}); ${pump.trim()}`);
  await page.click("#tab-mission");
  await page.selectOption("#m-flight", "kinematic");
  await page.click("#mission-apply");
  await until(page, tierIs, "kinematic");
  check((await runInPage(page)) === fp2, "back to kinematic, the edited experiment's fingerprint returns");

  // The reference: refused before the current experiment is scored, shown after.
  // The reference shows when the map changes over the mission window and carries its
  // evaluator-only label (red text in the map's top-left corner, absent before).
  await page.click("#tab-validate");
  const mapPixels = () => page.evaluate(() => {
    const m = window.gliderRange.map, c = m.canvas, d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let red = 0;
    for (let y = 6; y < 26; y++) for (let x = 10; x < 420; x++) {
      const o = (y * c.width + x) * 4;
      if (d[o] > 120 && d[o + 1] < 70 && d[o + 2] < 70) red++;
    }
    window.mapBefore ??= Array.from(d);
    let changed = 0;
    for (let o = 0; o < d.length; o += 4) if (d[o] !== window.mapBefore[o] || d[o + 1] !== window.mapBefore[o + 1] || d[o + 2] !== window.mapBefore[o + 2]) changed++;
    return { red, changed, layer: Boolean(m.layers.reference) && m.shown.has("reference") };
  });
  const unrevealed = await mapPixels();
  await page.click("#ref-show");
  await until(page, () => document.getElementById("ref-info").textContent.startsWith("Evaluator-only"));
  const revealed = await mapPixels();
  const refInfo = await text(page, "#ref-info");
  check(!unrevealed.layer && unrevealed.red === 0 && revealed.layer && revealed.red > 50 && revealed.changed > 20000 && refInfo.startsWith("Evaluator-only reference at"),
    `after scoring, the hidden reference is shown labelled evaluator-only: ${refInfo} (${revealed.changed} map pixels redrawn, label ${revealed.red} red pixels)`);
  await shot(page, "8-validate-reference");

  // Change one thing.
  await page.selectOption("#vary-factor", "dive");
  await page.fill("#vary-value", "shallow");
  await page.click("#vary-run");
  await until(page, () => document.getElementById("compare").textContent.includes("B − A"));
  const cmp = await text(page, "#compare");
  check(cmp.includes("dive → shallow") && cmp.includes("max sampled depth"), "change one thing: the variant runs and both results sit side by side");
  await page.fill("#vary-value", "sideways");
  await page.click("#vary-run");
  check((await errorIn(page, "validate-error")).includes("fixed, shallow or deep"), "a bad variant value is refused");
  await page.waitForSelector("#scatter canvas");
  await shot(page, "8-validate");
  const runs = (await page.$$("#runs tbody tr")).length;

  // Share link, opened in a fresh browser profile.
  await page.click("#share");
  await page.waitForSelector("#share-link");
  const link = await page.getAttribute("#share-link", "href");
  const other = await browser.newContext({ viewport: { width: 1500, height: 1100 } });
  const p2 = await other.newPage();
  watch(p2);
  await p2.goto(link);
  await ready(p2);
  check((await text(p2, "#session-status")).includes("shared link") && (await digest(p2)) === (await digest(page)),
    "the share link re-opens the same experiment (same episode digest) in a fresh browser");
  const fp3 = await runInPage(p2);
  check(fp3 === fp2, `and runs to the same fingerprint ${fp3}`);
  await other.close();

  // A narrow window (800×900): the map stays in view above the Routes form, so one can
  // click waypoints and see the table together.
  const narrow = await browser.newContext({ viewport: { width: 800, height: 900 } });
  const p3 = await narrow.newPage();
  watch(p3);
  await p3.goto(url);
  await ready(p3);
  await p3.click("#tab-routes");
  await p3.click("#route-draw");
  await p3.evaluate(() => document.getElementById("route-budget").scrollIntoView({ block: "end" }));
  const inView = await p3.evaluate(() => {
    const mapBottom = document.getElementById("map").closest("figure").getBoundingClientRect().bottom;
    return ["map", "wp-add", "route-budget"].map((id, k) => {
      const r = document.getElementById(id).getBoundingClientRect();
      return r.top >= (k ? mapBottom : 0) && r.bottom <= innerHeight + 1;
    });
  });
  check(inView.every(Boolean), `at 800×900 the map, the waypoint table's button and the route budget are in view together, none under the map (${inView})`);
  await p3.screenshot({ path: join(out, "tab-5-routes-narrow.png") });
  await narrow.close();

  // Reload: the session is restored from IndexedDB, on the tab that was open.
  const openTab = await page.$eval('[role="tab"][aria-selected="true"]', (t) => t.id);
  await page.reload();
  await ready(page);
  const reopened = await page.$eval('[role="tab"][aria-selected="true"]', (t) => t.id);
  check(reopened === openTab && openTab !== "tab-bathymetry", `a reload comes back to the open tab (${openTab} → ${reopened})`);
  check((await text(page, "#session-status")).includes("restored") && (await page.$$("#runs tbody tr")).length === runs
    && (await text(page, "#fingerprint")) === fp2, `reload restores the session: ${runs} runs, the experiment and its last fingerprint`);

  // Offline: the service worker serves the site.
  await page.evaluate(() => navigator.serviceWorker.ready);
  await context.setOffline(true);
  await page.reload();
  await ready(page);
  check((await runInPage(page)) === fp2, "offline, the page reloads from its service worker and still runs the mission");
  await context.setOffline(false);

  // Cancel: a long batch stops at once and the worker answers again.
  const cancelled = await page.evaluate(async () => {
    const { WorkerClient } = await import("./app/protocol.js");
    const c = new WorkerClient(new URL("./science-worker.js", location.href));
    const spec = await c.request("defaultSpec", { base: "csf", dive: "fixed" });
    let said = "";
    let first;
    const progressed = new Promise((resolve) => { first = resolve; });
    const long = c.request("batch", { specs: Array(200).fill(spec) }, (p) => { said = p.stage; first(); });
    await progressed;
    c.cancel();
    const why = await long.catch((e) => e.message);
    const after = await c.request("defaultSpec", { base: "dse" });
    c.worker?.terminate();
    return { said, why, after: after.includes('"base":"dse"') };
  });
  check(cancelled.why === "batch cancelled" && cancelled.after, `a long batch reports progress (${cancelled.said}), cancels, and the restarted worker answers`);

  // Accessibility basics.
  const unlabelled = await page.evaluate(() => [...document.querySelectorAll("input, select, textarea, button")]
    .filter((el) => !(el.labels?.length || el.getAttribute("aria-label") || (el.tagName === "BUTTON" && el.textContent.trim())))
    .map((el) => el.id || el.outerHTML.slice(0, 60)));
  check(unlabelled.length === 0, `every control has a label (${unlabelled.join(", ")})`);
  await page.focus("#tab-bathymetry");
  await page.keyboard.press("ArrowRight");
  await page.keyboard.press("ArrowRight");
  check(await page.evaluate(() => document.activeElement.id === "tab-science" && !document.getElementById("panel-science").hidden),
    "the tabs are reachable and switched with the keyboard (arrow keys)");
  await page.keyboard.press("Tab");
  // The panel's explanation comes first, and its glossary terms are controls: Enter explains one.
  const term = await page.evaluate(() => document.activeElement.dataset.term);
  await page.keyboard.press("Enter");
  const said = await page.textContent("#glossary-pop");
  check(term === "prior" && said.startsWith("prior: What is believed") && await page.isVisible("#glossary-pop"),
    `Tab moves from the tab strip into the open panel, to its first glossary term; Enter explains it (${said.slice(0, 40)}…)`);
  await page.keyboard.press("Escape");
  check(!(await page.isVisible("#glossary-pop")) && (await page.evaluate(() => document.activeElement.dataset.term)) === "prior", "Escape closes the explanation and keeps the focus on the term");
  for (let k = 0; k < 3; k++) await page.keyboard.press("Tab");
  const next = await page.evaluate(() => document.activeElement.id);
  check(next === "science-mode", `past the terms, Tab reaches the panel's first form control (#${next})`);
  const view = () => page.evaluate(() => window.gliderRange.map.extent());
  const before = await view();
  await page.focus("#map");
  await page.keyboard.press("+");
  await page.keyboard.press("ArrowLeft");
  const after = await view();
  check(after[2] - after[0] < before[2] - before[0] && after[0] < before[0] + 0.1 * (before[2] - before[0]),
    `the map zooms and pans from the keyboard (${before.map((x) => x.toFixed(2))} → ${after.map((x) => x.toFixed(2))})`);
  await context.close();
  const real = consoleErrors(["ERR_INTERNET_DISCONNECTED"]);
  check(real.length === 0, `no console errors (${real.join(" | ")})`);
} finally {
  await browser.close();
  server.close();
}
finish();
