// The benchmark report as a reader opens it: `glider-range bench --preset paper --episodes csf --seeds 1..4`
// then `glider-range report` into target/browser/report/, opened from the file system in
// headless Chromium with every network request refused. The page must ask for nothing but
// itself (self-contained: no CDN, no script, no fetched file), draw its figures (two forest
// plots and a skill-against-distance plot per family, the rank heat map) and log no error.
// Screenshot: target/browser/report.png.
import { execFileSync } from "node:child_process";
import { mkdir, readFile } from "node:fs/promises";
import { join } from "node:path";
import { pathToFileURL } from "node:url";
import { checks, launch, workspace } from "./harness.mjs";

const { root, out, cli } = await workspace();
const dir = join(out, "report");
await mkdir(dir, { recursive: true });
execFileSync(cli, ["bench", "--preset", "paper", "--episodes", "csf", "--seeds", "1..4", "--out", dir], { stdio: "pipe" });
const html = join(dir, "report.html");
execFileSync(cli, ["report", dir, "--out", html], { stdio: "pipe" });
const stats = JSON.parse(await readFile(join(dir, "stats.json"), "utf8"));

const browser = await launch();
const { check, watch, consoleErrors, finish } = checks();
try {
  const context = await browser.newContext({ viewport: { width: 1100, height: 900 } });
  const asked = [];
  await context.route("**/*", (route) => {
    const u = route.request().url();
    asked.push(u);
    return u.startsWith("file:") ? route.continue() : route.abort();
  });
  const page = await context.newPage();
  watch(page);
  await page.goto(pathToFileURL(html).href);
  check(asked.length === 1, `the report asks for nothing but itself: ${asked.join(", ")}`);
  const families = stats.families.length;
  const figures = await page.locator("section svg").count();
  check(figures === 3 * families, `${figures} figures for ${families} families (two forest plots and a scatter each)`);
  const drawn = await page.evaluate(() => [...document.querySelectorAll("svg circle")].filter((c) => c.getBoundingClientRect().width > 0).length);
  check(drawn > 0, `${drawn} dots drawn`);
  const heat = await page.locator("table.heat tbody tr").count();
  check(heat === stats.families[0].planners.length, `the heat map has a row per planner (${heat})`);
  const skill = stats.families[0].metrics.find((m) => m.metric === "skill");
  const best = skill.rows.reduce((a, b) => (b.mean.estimate > a.mean.estimate ? b : a));
  const shown = await page.textContent("section:nth-of-type(2) table");
  check(shown.includes(best.planner) && shown.includes(best.mean.estimate.toFixed(4)), `the first family's table shows ${best.planner} at ${best.mean.estimate.toFixed(4)}`);
  await page.screenshot({ path: join(out, "report.png"), fullPage: true });
  const errors = consoleErrors();
  check(errors.length === 0, `no console errors: ${errors.join(" | ")}`);
} finally {
  await browser.close();
}
finish();
