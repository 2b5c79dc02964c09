// The page's Content-Security-Policy in headless Chromium: the policy is there with the
// sandbox's hash filled in, the page starts and flies a mission with no violation, eval and
// an injected inline script are refused (and reported), and the outside-planner sandbox
// (its srcdoc script, blob worker and blob module) still runs a JavaScript planner under it.
// tests/browser/planner.mjs runs the Python planner in Pyodide under the same policy.
import { join } from "node:path";
import { startStaticServer } from "../../scripts/static-server.mjs";
import { checks, launch, workspace } from "./harness.mjs";

const { root } = await workspace();
const { server, url } = await startStaticServer(join(root, "web/dist"));
const browser = await launch();
const { check, watch, consoleErrors, finish } = checks();
try {
  const page = await browser.newPage({ viewport: { width: 1300, height: 900 } });
  watch(page);
  await page.addInitScript(() => {
    window.__violations = [];
    document.addEventListener("securitypolicyviolation", (e) => window.__violations.push(`${e.violatedDirective} ${e.blockedURI}`));
  });
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 90_000 });
  const policy = await page.getAttribute('meta[http-equiv="Content-Security-Policy"]', "content");
  const scriptSrc = (policy ?? "").split(";").find((d) => d.trim().startsWith("script-src")) ?? "";
  check(/^ *script-src 'self' 'wasm-unsafe-eval' blob: 'sha256-[A-Za-z0-9+/]{43}='$/.test(scriptSrc) && !(policy ?? "").includes("'unsafe-eval'"),
    "the policy allows this site's scripts, wasm and the sandbox's hashed script, no eval or inline script");
  check((await page.evaluate(() => window.__violations)).length === 0, "the page starts with no violation");
  // Code Playwright evaluates is exempt from the policy, so eval is tried by a script of the
  // page's own (a blob: script, which the policy allows to load).
  const tried = await page.evaluate(() => new Promise((resolve) => {
    const s = document.createElement("script");
    const body = "const r = []; try { r.push(String((0, eval)('1 + 1'))); } catch (e) { r.push(e.name); }"
      + " try { r.push(String(new Function('return 2')())); } catch (e) { r.push(e.name); } window.__tried = r;";
    s.src = URL.createObjectURL(new Blob([body], { type: "text/javascript" }));
    s.onload = () => resolve(window.__tried);
    document.body.append(s);
  }));
  check(JSON.stringify(tried) === '["EvalError","EvalError"]', `eval and new Function are refused (${JSON.stringify(tried)})`);
  await page.evaluate(() => {
    const s = document.createElement("script");
    s.textContent = "window.__injected = true";
    document.body.append(s);
  });
  await page.waitForTimeout(200);
  check(await page.evaluate(() => window.__injected === undefined), "an injected inline script does not run");
  check((await page.evaluate(() => window.__violations)).some((v) => v.startsWith("script-src")), "and is reported as a violation");
  // An outside JavaScript planner through the sandbox: srcdoc script, blob worker, blob module.
  const answer = await page.evaluate(async () => {
    const { openSandbox } = await import("./app/outside.js");
    const box = openSandbox(20_000);
    const code = "export const name = 'csp-check'; export function plan(view, request) { return { plans: [] }; }";
    try {
      const r = await box.plan("csp-check.mjs", code, "{}", ["g1"], 1);
      return JSON.stringify(r);
    } catch (e) {
      return `error: ${e.message}`;
    } finally {
      box.close();
    }
  });
  check(!answer.startsWith("error") , `a JavaScript planner answers from the sandbox under the policy: ${answer.slice(0, 120)}`);
  const late = (await page.evaluate(() => window.__violations)).filter((v) => !/^script-src(-elem)? inline$/.test(v) && !v.startsWith("script-src eval"));
  check(late.length === 0, `no other violation: ${late.join(" | ")}`);
  const errors = consoleErrors(["Content-Security-Policy", "Content Security Policy"]);
  check(errors.length === 0, `no console errors: ${errors.join(" | ")}`);
} finally {
  await browser.close();
  server.close();
}
finish();
