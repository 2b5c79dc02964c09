// The lesson panel (index.html's `<details id="lessons">`): the chooser (the built-in lessons
// listed in web/lessons/index.json, a lesson file from the teacher, or one from a
// `#lesson=…` link), and the current lesson's step: its title, text, the tab it happens
// on, hints one at a time, "Check my work" with the outcome beside it, "Step 2 of 5",
// Back, Next (open once the check has passed), "Leave the lesson" and a link to share.
//
// It only reads the store (the spec, the runs, the last run's metrics, the open tab) and
// never commits an edit; lesson.js decides everything, this renders it, with textContent
// only, because a lesson from a link is anyone's text. Where a student is (lesson and step)
// is display state kept in localStorage, so it never enters a spec, an artifact or a
// checksum, and survives a reload like the open tab does.
import { $ } from "./dom.js";
import {
  LessonError, TAB_LABELS, checkStep, contextOf, goTo, lessonFromHash, lessonHash, paragraphs, parseIndex, parseLesson,
  readProgress, startProgress, stepView,
} from "./lesson.js";

/** @typedef {import("./store.js").Store} Store */
/** @typedef {import("./lesson.js").Lesson} Lesson */
/** @typedef {import("./lesson.js").Progress} Progress */
/**
 * The lesson being followed: where it came from (a built-in id needs no copy of its text;
 * a file's or a link's text is kept to come back to after a reload).
 * @typedef {{lesson: Lesson, source: "built-in" | "file" | "link", text: string, progress: Progress, finished: boolean}} Active
 */

const KEY = "glider-range-lesson";
const lessonsUrl = (/** @type {string} */ name) => new URL(`../lessons/${name}.json`, import.meta.url);
const message = (/** @type {unknown} */ e) => (e instanceof Error ? e.message : String(e));

/**
 * An element with attributes and children; strings become text nodes (never HTML).
 * @param {string} tag
 * @param {Record<string, string | boolean>} [attrs]
 * @param {(Node | string)[]} [children]
 */
function el(tag, attrs = {}, children = []) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (typeof v === "boolean") { if (v) e.setAttribute(k, ""); } else e.setAttribute(k, v);
  }
  e.append(...children);
  return e;
}

function button(/** @type {string} */ label, /** @type {() => void} */ onClick, attrs = {}) {
  const b = /** @type {HTMLButtonElement} */ (el("button", { type: "button", ...attrs }, [label]));
  b.addEventListener("click", onClick);
  return b;
}

/** localStorage, where the browser allows it (private windows may refuse). */
const storage = {
  read() { try { return JSON.parse(localStorage.getItem(KEY) || "null"); } catch { return null; } },
  write(/** @type {unknown} */ v) { try { if (v == null) localStorage.removeItem(KEY); else localStorage.setItem(KEY, JSON.stringify(v)); } catch { /* display state only */ } },
};

/**
 * Binds the lesson panel to the store. Reads a `#lesson=…` link now, before main.js clears
 * the hash; starts it (or the saved lesson) once the built-in list and the session are in.
 * @param {Store} store
 */
export function bindLessons(store) {
  const details = /** @type {HTMLDetailsElement} */ ($("lessons"));
  const root = $("lesson-panel");
  const linked = location.hash;
  /** @type {{id: string, lesson?: Lesson, text?: string, error?: string}[]} */
  let builtIns = [];
  /** @type {Active | null} */
  let active = null;
  /** @type {{ok: boolean, reasons: string[]} | null} */
  let result = null;
  let notice = "";

  const tabNow = () => store.state.tab;
  const runsNow = () => store.state.session?.runs.length ?? 0;

  function save() {
    if (!active) { storage.write(null); return; }
    storage.write({ v: 1, id: active.lesson.id, source: active.source, text: active.source === "built-in" ? undefined : active.text, progress: active.progress, finished: active.finished });
  }

  /** Starts `lesson` from its first step (or at `progress`), opens the panel and moves focus to the step. */
  function start(/** @type {Lesson} */ lesson, /** @type {Active["source"]} */ source, /** @type {string} */ text, progress = startProgress(runsNow(), tabNow()), finished = false, focus = true) {
    active = { lesson, source, text, progress, finished };
    result = null;
    notice = "";
    details.open = true;
    save();
    render(focus ? "title" : null);
  }

  function leave() {
    active = null;
    result = null;
    notice = "";
    save();
    render("chooser");
  }

  function move(/** @type {number} */ to) {
    if (!active) return;
    active.progress = goTo(active.lesson, active.progress, to);
    result = null;
    notice = "";
    save();
    render("title");
  }

  // "Check my work" and "Show a hint" change the step in place, not by a re-render, so the
  // live regions that say the outcome and the new hint are the ones a screen reader watches.
  function check() {
    if (!active) return;
    const out = checkStep(active.lesson, active.progress, contextOf(store.state.session, active.progress));
    active.progress = out.progress;
    result = { ok: out.ok, reasons: out.reasons };
    save();
    const v = stepView(active.lesson, active.progress);
    const status = root.querySelector(".lesson-result"), next = root.querySelector("[data-lesson-next]");
    if (status) showResult(status, v.step.success, v.isLast);
    if (next instanceof HTMLButtonElement) next.disabled = !v.canAdvance;
  }

  function showResult(/** @type {Element} */ status, /** @type {string | undefined} */ success, /** @type {boolean} */ isLast) {
    status.className = `lesson-result${result ? (result.ok ? " ok" : " not-yet") : ""}`;
    if (result?.ok) status.replaceChildren(`Done! ${success ?? ""} ${isLast ? "Press Finish." : "Press Next."}`.replace(/\s+/g, " "));
    else if (result) status.replaceChildren(`Not yet: ${result.reasons.join("; ")}.`);
    else status.replaceChildren();
  }

  function hint() {
    if (!active) return;
    active.progress = { ...active.progress, hints: active.progress.hints + 1 };
    save();
    const v = stepView(active.lesson, active.progress), total = (v.step.hints ?? []).length;
    const list = root.querySelector(".lesson-hints"), b = root.querySelector("[data-lesson-hint-button]");
    const li = el("li", { tabindex: "-1", "data-lesson-hint": String(v.hints.length - 1) }, [v.hints[v.hints.length - 1]]);
    list?.append(li);
    if (b instanceof HTMLButtonElement) {
      b.textContent = `Show another hint (${v.hints.length} of ${total} shown)`;
      b.disabled = !v.moreHints;
      // Once the last hint is out its button is disabled, so focus goes to that hint.
      if (b.disabled) li.focus();
    }
  }

  /** The open tab counts as visited for the `tab` checks; the step's tab button is marked. */
  function visit(/** @type {string} */ tab) {
    if (active && !active.progress.tabs.includes(tab)) {
      active.progress = { ...active.progress, tabs: [...active.progress.tabs, tab] };
      save();
    }
    markTab();
    const go = root.querySelector("[data-lesson-go]");
    if (go instanceof HTMLElement && active) go.hidden = stepView(active.lesson, active.progress).step.tab === tab;
  }

  function markTab() {
    const want = active && !active.finished ? `tab-${stepView(active.lesson, active.progress).step.tab}` : "";
    for (const t of document.querySelectorAll('[role="tab"]')) {
      if (t.id === want) t.setAttribute("data-lesson-step", ""); else t.removeAttribute("data-lesson-step");
    }
  }

  /** Opens a tab as a click on its button would (frame.js owns the tab strip), and puts focus there. */
  function openTab(/** @type {string} */ tab) {
    const t = document.getElementById(`tab-${tab}`);
    if (t instanceof HTMLElement) { t.click(); t.focus(); }
  }

  async function share() {
    if (!active) return;
    const hash = lessonHash(active.source === "built-in" ? { id: active.lesson.id } : { text: active.text });
    const url = `${location.origin}${location.pathname}${hash}`;
    try { await navigator.clipboard.writeText(url); } catch { /* the link is shown anyway */ }
    const out = root.querySelector("[data-lesson-link]");
    if (out) out.replaceChildren("Link to this lesson (copied if the browser allowed it): ", el("a", { href: url }, [active.source === "built-in" ? url : `${url.slice(0, 60)}…`]));
  }

  /** A lesson file chosen by a teacher: refused with the path of the problem, or started. */
  async function openFile(/** @type {HTMLInputElement} */ input) {
    const file = input.files?.[0];
    input.value = "";
    if (!file) return;
    try {
      if (file.size > 64 * 1024) throw new LessonError("lesson", `${file.name} is ${file.size} bytes; a lesson may be at most 65536 bytes (64 KiB)`);
      const text = await file.text();
      start(parseLesson(text), "file", text);
    } catch (e) {
      notice = `${file.name} was not opened: ${message(e)}`;
      render("notice");
    }
  }

  function renderChooser() {
    const items = builtIns.map((b) => {
      if (!b.lesson) return el("li", {}, [el("p", { class: "error" }, [`The built-in lesson “${b.id}” could not be read: ${b.error}`])]);
      const l = b.lesson;
      return el("li", {}, [
        el("h3", {}, [l.title]), el("p", {}, [l.summary]),
        el("p", { class: "muted" }, [`${l.level}, ${l.steps.length} steps`]),
        button(`Start “${l.title}”`, () => b.lesson && b.text && start(b.lesson, "built-in", b.text), { "data-lesson-start": l.id }),
      ]);
    });
    const file = /** @type {HTMLInputElement} */ (el("input", { type: "file", accept: ".json,application/json" }));
    file.addEventListener("change", () => openFile(file));
    return [
      el("p", { class: "muted" }, ["Step-by-step exercises: each step says what to do and on which tab, and “Check my work” tells you whether it is done. A lesson only reads the page; it never changes your experiment."]),
      items.length ? el("ul", { class: "lesson-list" }, items) : el("p", { class: "muted" }, ["Loading the lessons…"]),
      el("label", { class: "lesson-file" }, ["Or open a lesson file (.json) from your teacher", file]),
    ];
  }

  function renderStep(/** @type {Active} */ a) {
    const v = stepView(a.lesson, a.progress), s = v.step;
    const tabName = TAB_LABELS[s.tab];
    const go = button(`Go to the ${tabName} tab`, () => openTab(s.tab), { class: "small", "data-lesson-go": "" });
    go.hidden = tabNow() === s.tab;
    const hints = el("ol", { class: "lesson-hints", "aria-live": "polite", "aria-label": "Hints" },
      v.hints.map((h, i) => el("li", { tabindex: "-1", "data-lesson-hint": String(i) }, [h])));
    const total = (s.hints ?? []).length;
    const parts = [
      el("p", { class: "muted" }, [`Lesson: ${a.lesson.title}`]),
      el("h3", { tabindex: "-1", "data-lesson-title": "" }, [s.title]),
      el("p", { class: "lesson-counter" }, [`${v.counter} · on the ${tabName} tab `, go]),
      ...paragraphs(s).map((p) => el("p", {}, [p])),
      hints,
    ];
    if (total) {
      parts.push(button(v.hints.length ? `Show another hint (${v.hints.length} of ${total} shown)` : "Show a hint", hint,
        { class: "small", "data-lesson-hint-button": "", disabled: !v.moreHints }));
    }
    const status = el("span", { class: "lesson-result", role: "status", "aria-live": "polite" });
    if (s.check) {
      if (result) showResult(status, s.success, v.isLast);
      else if (v.passed) status.append("Done earlier: you can go on.");
      parts.push(el("p", { class: "lesson-check" }, [button("Check my work", check, { "data-lesson-check": "" }), " ", status]));
    } else {
      parts.push(el("p", { class: "muted" }, ["Nothing to check on this step: read it, then press Next."]));
    }
    const next = button(v.isLast ? "Finish" : "Next", () => {
      if (!active) return;
      if (v.isLast) { active.finished = true; save(); render("title"); } else move(v.index + 1);
    }, { disabled: !v.canAdvance, "data-lesson-next": "" });
    parts.push(el("p", { class: "lesson-nav" }, [
      button("Back", () => move(v.index - 1), { disabled: v.index === 0 }), " ", next, " ",
      button("Leave the lesson", leave, { class: "small" }), " ",
      button("Copy a link to this lesson", share, { class: "small" }),
    ]), el("p", { class: "muted", "data-lesson-link": "" }));
    return parts;
  }

  function renderFinished(/** @type {Active} */ a) {
    return [
      el("h3", { tabindex: "-1", "data-lesson-title": "" }, [`You finished “${a.lesson.title}”`]),
      el("p", {}, [`All ${a.lesson.steps.length} steps are done. Your experiment and its runs stay as you left them.`]),
      el("p", { class: "lesson-nav" }, [
        button("Back to the last step", () => { if (active) { active.finished = false; move(a.lesson.steps.length - 1); } }),
        " ", button("Choose another lesson", leave),
      ]),
    ];
  }

  /** Renders the panel; `focus` says where focus goes afterwards (a re-render must not drop it on the body). */
  function render(/** @type {"title" | "chooser" | "notice" | null} */ focus = null) {
    const alert = el("p", { class: "error", role: "alert", "data-lesson-notice": "" }, notice ? [notice] : []);
    root.replaceChildren(alert, ...(active ? (active.finished ? renderFinished(active) : renderStep(active)) : renderChooser()));
    // The summary line says where the student is while the panel is folded away.
    $("lesson-summary").textContent = !active ? "" : active.finished ? `— finished “${active.lesson.title}”`
      : `— “${active.lesson.title}”, ${stepView(active.lesson, active.progress).counter.toLowerCase()}`;
    markTab();
    /** @type {Element | null} */
    let target = null;
    if (focus === "title") target = root.querySelector("[data-lesson-title]");
    if (focus === "chooser") target = root.querySelector("[data-lesson-start]") ?? details.querySelector("summary");
    if (focus === "notice") target = root.querySelector("input[type=file]");
    if (target instanceof HTMLElement) target.focus();
  }

  async function loadBuiltIns() {
    try {
      const ids = parseIndex(await (await fetch(lessonsUrl("index"))).text());
      builtIns = await Promise.all(ids.map(async (id) => {
        try {
          const text = await (await fetch(lessonsUrl(id))).text();
          const lesson = parseLesson(text);
          if (lesson.id !== id) throw new LessonError("id", `is ${JSON.stringify(lesson.id)}, but the file is ${id}.json`);
          return { id, lesson, text };
        } catch (e) { return { id, error: message(e) }; }
      }));
    } catch (e) {
      notice = `The built-in lessons could not be loaded (${message(e)}); a lesson file or link still works.`;
    }
  }

  /** After the list and the session are in: a link's lesson, else the saved one, else the chooser. */
  function resume() {
    const ids = builtIns.filter((b) => b.lesson).map((b) => b.id);
    try {
      const named = lessonFromHash(linked, ids);
      if (named && "id" in named) {
        const b = builtIns.find((x) => x.id === named.id);
        if (b?.lesson && b.text) { start(b.lesson, "built-in", b.text, undefined, false, false); return; }
      } else if (named) { start(parseLesson(named.text), "link", named.text, undefined, false, false); return; }
    } catch (e) {
      notice = `The lesson in the link was not opened: ${message(e)}`;
      details.open = true;
    }
    const saved = storage.read();
    if (saved && typeof saved === "object" && saved.v === 1) {
      try {
        const b = builtIns.find((x) => x.id === saved.id);
        const text = saved.source === "built-in" ? b?.text : saved.text;
        const lesson = saved.source === "built-in" ? b?.lesson : typeof text === "string" ? parseLesson(text) : undefined;
        const progress = lesson && readProgress(saved.progress, lesson);
        if (lesson && text && progress) {
          // A refused link's notice stays above the lesson it did not replace.
          const kept = notice;
          start(lesson, saved.source, text, progress, saved.finished === true, false);
          if (kept) { notice = kept; render(); }
          return;
        }
      } catch { /* a damaged entry: the chooser instead */ }
      storage.write(null);
    }
    render();
  }

  const sessionReady = new Promise((resolve) => {
    if (store.state.session) resolve(undefined);
    const off = store.subscribe((change) => { if (change === "restored") { off(); resolve(undefined); } });
  });
  render();
  Promise.all([loadBuiltIns(), sessionReady]).then(resume);

  // A lesson link pasted into an open page.
  window.addEventListener("hashchange", () => {
    if (!location.hash.startsWith("#lesson=")) return;
    try {
      const named = lessonFromHash(location.hash, builtIns.filter((b) => b.lesson).map((b) => b.id));
      const b = named && "id" in named ? builtIns.find((x) => x.id === named.id) : null;
      if (b?.lesson && b.text) start(b.lesson, "built-in", b.text);
      else if (named && "text" in named) start(parseLesson(named.text), "link", named.text);
    } catch (e) {
      notice = `The lesson in the link was not opened (nothing else changed): ${message(e)}`;
      details.open = true;
      render("notice");
    }
    history.replaceState(null, "", location.pathname + location.search);
  });

  store.subscribe((change, st) => {
    if (change === "tab" || change === "restored") visit(st.tab);
    // A "Not yet" answer is about the experiment as it was: after a change it would mislead.
    if ((change === "spec" || change === "run" || change === "session") && result && !result.ok) {
      result = null;
      const out = root.querySelector(".lesson-result");
      if (out) showResult(out, undefined, false);
    }
  });
}
