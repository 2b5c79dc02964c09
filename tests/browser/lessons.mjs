// The guided lessons in Debian's headless Chromium: the chooser lists the built-in lessons,
// and "What currents do to a straight route" is walked to its end through the visible
// controls only (buttons and menus by their text, role and label, as a student finds them):
// a check that fails says why beside the button, a hint appears on request, Next opens once
// the check passes, focus moves to each new step, the run with currents and the run in
// still water are made from the tabs the steps name. Then: progress survives a reload and
// stays out of the spec; a lesson link (built-in id, or a lesson's JSON) opens it; a
// malformed linked lesson is refused with the path of the problem; every control is
// labelled; no console errors. Screenshots go to target/browser/lesson-*.png.
import { mkdir } from "node:fs/promises";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { startStaticServer } from "../../scripts/static-server.mjs";
import { checks, launch } from "./harness.mjs";

const root = fileURLToPath(new URL("../../", import.meta.url));
const out = join(root, "target/browser");
await mkdir(out, { recursive: true });
const { server, url } = await startStaticServer(join(root, "web/dist"));
const browser = await launch();
const { check, watch, consoleErrors, finish } = checks();
const ready = (page) => page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 90_000 });
const shot = (page, name) => page.screenshot({ path: join(out, `lesson-${name}.png`), fullPage: true });
const within = (page, fn, arg, ms = 90_000) => page.waitForFunction(fn, arg, { timeout: ms }).then(() => true, () => false);
const b64url = (text) => Buffer.from(text, "utf8").toString("base64url");

try {
  const context = await browser.newContext({ viewport: { width: 1500, height: 1100 } });
  const page = await context.newPage();
  watch(page);
  await page.goto(url);
  await ready(page);
  const panel = page.locator("#lessons");
  const button = (name) => panel.getByRole("button", { name, exact: true });
  const result = panel.getByRole("status");
  const stepIs = async (n, title, of = 8) => within(page, ([n, t, of]) => {
    const p = document.getElementById("lessons");
    return p.textContent.includes(`Step ${n} of ${of}`) && p.querySelector("h3")?.textContent === t;
  }, [n, title, of], 10_000);
  /** Presses "Check my work" and waits for its answer beside the button. */
  const checkWork = async () => {
    await button("Check my work").click();
    await within(page, () => document.querySelector("#lessons [role=status]").textContent.length > 0, null, 5000);
    return result.textContent();
  };
  const goTo = (tab) => panel.getByRole("button", { name: `Go to the ${tab} tab` }).click();
  const tabPanel = (name) => page.getByRole("tabpanel", { name });
  /** Runs the mission from the Simulate tab and waits for its outcome (the status says "Running…" first). */
  const runMission = async () => {
    await tabPanel("7 Simulate").getByRole("button", { name: "Run mission" }).click();
    return tabPanel("7 Simulate").getByText(/^Mission simulated/).waitFor({ timeout: 90_000 }).then(() => true, () => false);
  };

  // The chooser.
  await page.getByText("Guided lessons", { exact: true }).click();
  const starts = await panel.getByRole("button", { name: /^Start “/ }).allTextContents();
  check(starts.length === 3 && starts[0] === "Start “What currents do to a straight route”", `the chooser lists the built-in lessons: ${starts.join(" | ")}`);
  await shot(page, "1-chooser");

  // Step 1: reading only, so Next is open.
  await button("Start “What currents do to a straight route”").click();
  check(await stepIs(1, "A glider in moving water"), "the lesson opens on step 1 of 8");
  check(await page.evaluate(() => document.activeElement?.tagName === "H3" && document.getElementById("lessons").contains(document.activeElement)),
    "focus moves to the step's title");
  check(await button("Next").isEnabled(), "a step without a check has Next open");
  await button("Next").click();

  // Step 2: the Currents tab. A check before the work says what is missing.
  check(await stepIs(2, "Look at the currents"), "Next goes to step 2");
  check(await button("Next").isDisabled(), "Next is closed until the check passes");
  const notYet = await checkWork();
  check(notYet.startsWith("Not yet:") && notYet.includes("you have not opened the Currents tab yet"), `a failed check says why, beside the button: ${notYet}`);
  await button("Show a hint").click();
  const hints = await panel.getByRole("list", { name: "Hints" }).getByRole("listitem").allTextContents();
  check(hints.length === 1 && hints[0].includes("“2 Currents”"), `"Show a hint" shows one hint: ${hints[0]}`);
  check(await page.getByRole("tab", { name: "2 Currents" }).evaluate((t) => t.hasAttribute("data-lesson-step")), "the step's tab is marked in the tab strip");
  await goTo("Currents");
  check(await page.getByRole("tab", { name: "2 Currents" }).getAttribute("aria-selected") === "true", `"Go to the Currents tab" opens it`);
  await tabPanel("2 Currents").getByRole("button", { name: "Show vectors" }).click();
  await page.waitForTimeout(300);
  const done2 = await checkWork();
  check(done2.startsWith("Done!") && await button("Next").isEnabled(), `once the work is done the check passes and Next opens: ${done2}`);
  await shot(page, "2-currents-step");
  await button("Next").click();

  // Step 3: the direct planner is the default's route.
  check(await stepIs(3, "Choose the straight route"), "step 3: the straight route");
  await goTo("Routes");
  check((await checkWork()).startsWith("Done!"), "the default route is the direct planner's");
  await button("Next").click();

  // Step 4: fly it with the currents.
  check(await stepIs(4, "Fly the mission with currents"), "step 4: fly it");
  const early = await checkWork();
  check(early.includes("there is no run yet") || early.includes("0 runs since the lesson started"), `before a run the check asks for one: ${early}`);
  await goTo("Simulate");
  check(await runMission(), "the mission runs from the Simulate tab");
  check((await checkWork()).startsWith("Done!"), "after the run with currents the check passes");
  await shot(page, "3-flown-with-currents");
  await button("Next").click();

  // Step 5: read the plan-versus-track metrics.
  check(await stepIs(5, "How far was it pushed, and did it arrive sooner?"), "step 5: cross-track and time gained");
  await goTo("Validate");
  const read5 = await checkWork();
  const metrics = await page.evaluate(() => window.gliderRange.state.session.last.metrics);
  check(typeof metrics.max_cross_track_km === "number" && typeof metrics.current_time_gain_h === "number",
    `the run has the core's plan-versus-track metrics (max cross-track ${metrics.max_cross_track_km?.toFixed(2)} km, time gained ${metrics.current_time_gain_h?.toFixed(2)} h)`);
  check(read5.startsWith("Done!"), `with currents the glider is pushed off its line and arrives sooner: ${read5}`);
  await shot(page, "4-validate-metrics");
  await button("Next").click();

  // Step 6: currents off, from the Currents tab's Source menu.
  check(await stepIs(6, "Turn the currents off"), "step 6: currents off");
  await goTo("Currents");
  await tabPanel("2 Currents").getByLabel("Source").selectOption({ label: "off — still water" });
  await within(page, () => window.gliderRange.state.session.spec.currents.source === "off");
  check((await checkWork()).startsWith("Done!"), "choosing still water passes the check");
  await button("Next").click();

  // Step 7: fly again in still water; a check before the run says it is out of date.
  check(await stepIs(7, "Fly the same route in still water"), "step 7: fly in still water");
  const stale = await checkWork();
  check(stale.includes("the experiment has changed since the last run"), `before the rerun the check says the run is out of date: ${stale}`);
  await goTo("Simulate");
  check(await runMission(), "the still-water mission runs");
  check((await checkWork()).startsWith("Done!"), "in still water the glider stays on its line");
  await shot(page, "5-flown-in-still-water");
  await button("Next").click();

  // Step 8: compare in Validate, then currents back on; Finish.
  check(await stepIs(8, "Compare, then put the currents back"), "step 8: compare and restore");
  check(await button("Finish").isDisabled(), "the last step's button says Finish, closed until its check passes");
  await goTo("Validate");
  await page.getByRole("tab", { name: "2 Currents" }).click();
  await tabPanel("2 Currents").getByLabel("Source").selectOption({ label: "frozen current pack (base episode)" });
  await within(page, () => window.gliderRange.state.session.spec.currents.source === "frozen");
  check((await checkWork()).startsWith("Done!"), "currents back on passes the last check");
  await button("Finish").click();
  check(await within(page, () => document.getElementById("lessons").textContent.includes("You finished “What currents do to a straight route”"), null, 5000),
    "Finish shows the lesson finished");
  check((await panel.locator("summary").textContent()).includes("finished"), "the panel's summary line says the lesson is finished");
  await shot(page, "6-finished");

  // Progress is display state: it survives a reload, and never enters the spec.
  const saved = await page.evaluate(() => ({ progress: localStorage.getItem("glider-range-lesson"), spec: JSON.stringify(window.gliderRange.state.session.spec) }));
  check(saved.progress.includes('"finished":true') && !saved.spec.includes("lesson"), "progress is kept in localStorage, not in the spec");
  await page.reload();
  await ready(page);
  check(await within(page, () => document.getElementById("lessons").open && document.getElementById("lessons").textContent.includes("You finished"), null, 10_000),
    "a reload comes back to the lesson where it was");
  await button("Choose another lesson").click();
  check((await panel.getByRole("button", { name: /^Start “/ }).count()) === 3, "“Choose another lesson” goes back to the chooser");

  // A teacher's file: refused with the path of the problem, or opened.
  const fileInput = panel.getByLabel("Or open a lesson file (.json) from your teacher");
  const bad = { format: "glider-range-lesson/1", id: "bad", title: "Bad", summary: "S", level: "beginner", steps: [{ title: "T", text: "x", tab: "maps" }] };
  await fileInput.setInputFiles({ name: "bad.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(bad)) });
  // The file is read asynchronously: wait for the panel's answer.
  await within(page, () => document.querySelector("#lessons [role=alert]")?.textContent.length > 0, null, 10_000);
  const fileRefusal = await panel.getByRole("alert").textContent();
  check(fileRefusal.startsWith('bad.json was not opened: steps[0].tab: unknown tab "maps"'), `a malformed lesson file is refused with the path: ${fileRefusal}`);
  await fileInput.setInputFiles({ name: "good.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify({ ...bad, steps: [{ ...bad.steps[0], tab: "routes" }] })) });
  check(await stepIs(1, "T", 1), "a valid lesson file opens on its first step");
  await button("Leave the lesson").click();

  // Links: a built-in by id; a teacher's lesson as base64url JSON; a malformed one refused.
  const linked = await context.newPage();
  watch(linked);
  await linked.goto(`${url}#lesson=shallow-or-deep-dives`);
  await ready(linked);
  check(await within(linked, () => document.getElementById("lessons").open && document.querySelector("#lessons h3")?.textContent === "How a glider dives", null, 10_000),
    "#lesson=<id> opens that built-in lesson");
  const teacher = { format: "glider-range-lesson/1", id: "my-class", title: "Peek at the relief", summary: "One step.", level: "beginner",
    steps: [{ title: "Open Bathymetry <b>now</b>", text: "<img src=x onerror=alert(1)> is just text here.", tab: "bathymetry", check: { tab: "bathymetry" } }] };
  // Pasted into the open page: the hash changes, the page stays.
  await linked.goto(`${url}#lesson=${b64url(JSON.stringify(teacher))}`);
  await within(linked, () => document.querySelector("#lessons h3")?.textContent.startsWith("Open Bathymetry"), null, 10_000);
  const own = await linked.evaluate(() => ({ title: document.querySelector("#lessons h3")?.textContent, imgs: document.querySelectorAll("#lessons img, #lessons b").length }));
  check(own.title === "Open Bathymetry <b>now</b>" && own.imgs === 0, `a linked lesson opens, its text shown as text, never HTML (${JSON.stringify(own)})`);
  await linked.getByRole("tab", { name: "1 Bathymetry" }).click();
  await linked.getByRole("button", { name: "Check my work" }).click();
  check((await linked.locator("#lessons [role=status]").textContent()).startsWith("Done!"), "its check runs like a built-in one");
  await shot(linked, "7-linked-lesson");
  // A malformed lesson in a link opened afresh: refused with the path, the lesson in
  // progress kept.
  const broken = { ...teacher, steps: [{ ...teacher.steps[0], check: { all: [{ tab: "bathymetry" }, { metric: "skill", greater: 0.2 }] } }] };
  const fresh = await context.newPage();
  watch(fresh);
  await fresh.goto(`${url}#lesson=${b64url(JSON.stringify(broken))}`);
  await ready(fresh);
  await within(fresh, () => document.querySelector("#lessons [role=alert]")?.textContent.length > 0, null, 10_000);
  const refusal = await fresh.locator("#lessons [role=alert]").textContent();
  check(refusal.includes('steps[0].check.all[1]: unknown op "greater"'), `a malformed linked lesson is refused with the path: ${refusal}`);
  check(await fresh.locator("#lessons h3").textContent() === "Open Bathymetry <b>now</b>", "the lesson in progress stays");
  await shot(fresh, "8-refused-link");
  await fresh.close();
  await linked.close();

  const unlabelled = await page.evaluate(() => [...document.querySelectorAll("#lessons input, #lessons button")]
    .filter((el) => !(el.labels?.length || el.getAttribute("aria-label") || (el.tagName === "BUTTON" && el.textContent.trim()))).length);
  check(unlabelled === 0, "every control of the lesson panel has a label");
  await context.close();
  const real = consoleErrors();
  check(real.length === 0, `no console errors (${real.join(" | ")})`);
} finally {
  await browser.close();
  server.close();
}
finish();
