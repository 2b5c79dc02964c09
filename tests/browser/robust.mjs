// Validate's "compare planners over many oceans" in headless Chromium: three seeded CSF
// oceans × every built-in planner flown over the page's worker pool give the same skill
// table (mean, interval, paired difference, win rate, chance of ranking first) as
// `glider-range bench --episodes csf-seeded --seeds 1..3` writes to stats.json, and an
// unticked baseline is refused. Screenshot: target/browser/robust-compare.png.
import { execFileSync } from "node:child_process";
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import { startStaticServer } from "../../scripts/static-server.mjs";
import { checks, launch, workspace } from "./harness.mjs";

const { root, out, cli } = await workspace();

const { server, url } = await startStaticServer(join(root, "web/dist"));
const browser = await launch();
const { check, watch, consoleErrors, finish } = checks();
const fmt = (x) => (x >= 0 ? "+" : "−") + Math.abs(x).toFixed(4);
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  watch(page);
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 90_000 });
  await page.getByRole("tab", { name: "8 Validate" }).click();
  await page.fill("#robust-seeds", "3");
  await page.uncheck("#robust-planners input[data-planner=direct]");
  await page.click("#robust-run");
  const refused = await page.waitForFunction(() => document.getElementById("robust-error-text").textContent, null, { timeout: 30_000 }).then((h) => h.jsonValue());
  check(refused.includes("tick the baseline, direct"), `a baseline left out of the planners is refused: ${refused}`);
  await page.check("#robust-planners input[data-planner=direct]");
  await page.click("#robust-run");
  await page.waitForFunction(() => document.getElementById("robust-info").textContent.startsWith("Flew"), null, { timeout: 300_000 });
  const info = await page.textContent("#robust-info");
  check(/Flew 21 missions \(3 oceans of csf-seeded × 7 planners\) on \d workers/.test(info), info);
  const table = await page.$$eval("#robust-table tbody tr", (trs) => trs.map((tr) => [...tr.children].map((td) => td.textContent)));
  execFileSync(cli, ["bench", "--episodes", "csf-seeded", "--seeds", "1..3", "--out", join(out, "robust-cli")], { stdio: "pipe" });
  const stats = JSON.parse(await readFile(join(out, "robust-cli/stats.json"), "utf8"));
  const skill = stats.families[0].metrics.find((m) => m.metric === "skill");
  const want = skill.rows.map((r) => [r.planner, String(r.n),
    `${r.mean.estimate.toFixed(4)} [${r.mean.lo.toFixed(4)}, ${r.mean.hi.toFixed(4)}]`,
    r.vs_baseline ? `${fmt(r.vs_baseline.difference.estimate)} [${fmt(r.vs_baseline.difference.lo)}, ${fmt(r.vs_baseline.difference.hi)}]` : "—",
    r.vs_baseline ? r.vs_baseline.win_rate.toFixed(2) : "—", r.p_first.toFixed(3)]);
  check(JSON.stringify(table) === JSON.stringify(want),
    `the page's table is the CLI's stats.json for the same oceans, row for row (${table.length} planners; adaptive-science ${table.at(-1)?.[2]})`);
  check(await page.locator("#robust-results svg").count() === 2, "with a forest plot and a skill-against-distance scatter");
  await page.locator("#robust-results").scrollIntoViewIfNeeded();
  await page.screenshot({ path: join(out, "robust-compare.png"), fullPage: false });
  // A reload keeps the comparison (it is saved with the session), choices and all.
  await page.waitForTimeout(500);
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 90_000 });
  const again = await page.$$eval("#robust-table tbody tr", (trs) => trs.map((tr) => [...tr.children].map((td) => td.textContent)));
  check(JSON.stringify(again) === JSON.stringify(want) && (await page.inputValue("#robust-seeds")) === "3" && (await page.textContent("#robust-info")) === info,
    `after a reload the comparison is shown again, the same table and line (${again.length} rows, ${await page.inputValue("#robust-seeds")} oceans)`);
  const errors = consoleErrors([]);
  check(errors.length === 0, `no console errors: ${errors.join(" | ")}`);
} finally {
  await browser.close();
  server.close();
}
finish();
