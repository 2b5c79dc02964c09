// The robust comparison in the page against the CLI on the same missions: N seeded oceans
// of a family × every built-in planner, flown by Validate's "compare planners over many
// oceans" over the page's worker pool (headless Chromium) and by `glider-range bench
// --threads W` (release build) with as many threads as the page has workers, in one run.
// Prints missions per second for both and their ratio (page / native time).
//   node scripts/bench/robust.mjs [FAMILY] [N] [REPEATS]
import { execFileSync } from "node:child_process";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { startStaticServer } from "../static-server.mjs";
import { launch } from "../../tests/browser/harness.mjs";

const root = fileURLToPath(new URL("../../", import.meta.url));
const [family = "csf-seeded", n = "10", repeats = "3"] = process.argv.slice(2);
const cli = join(root, "target/release/glider-range");
const { server, url } = await startStaticServer(join(root, "web/dist"));
const browser = await launch();
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
try {
  const page = await browser.newPage();
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 90_000 });
  await page.getByRole("tab", { name: "8 Validate" }).click();
  await page.selectOption("#robust-family", family);
  await page.fill("#robust-seeds", n);
  const pageS = [], nativeS = [];
  let workers = 0, missions = 0;
  for (let k = 0; k < Number(repeats); k++) {
    await page.evaluate(() => { document.getElementById("robust-info").textContent = ""; });
    await page.click("#robust-run");
    await page.waitForFunction(() => document.getElementById("robust-info").textContent.startsWith("Flew"), null, { timeout: 600_000 });
    const info = await page.textContent("#robust-info");
    const m = /Flew (\d+) missions .* on (\d+) workers in ([0-9.]+) s/.exec(info);
    [missions, workers] = [Number(m[1]), Number(m[2])];
    pageS.push(Number(m[3]));
    const said = execFileSync(cli, ["bench", "--episodes", family, "--seeds", `1..${n}`, "--threads", String(workers), "--out", join(root, "target/bench-robust")], { encoding: "utf8" });
    nativeS.push(Number(/(\d+) missions in ([0-9.]+) s/.exec(said)[2]));
  }
  const [p, q] = [median(pageS), median(nativeS)];
  console.log(JSON.stringify({ family, missions, workers, page_s: pageS, native_s: nativeS,
    page_missions_per_s: missions / p, native_missions_per_s: missions / q, page_over_native: p / q }));
} finally {
  await browser.close();
  server.close();
}
