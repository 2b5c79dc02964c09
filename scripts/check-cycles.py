#!/usr/bin/env python3
"""Fails when a module cycle appears: between sibling modules of any Rust crate in
`crates/`, or between the page's ES modules in `web/`.

Rust: every `.rs` file is a module; a reference from module A to an item path that
resolves into module B (`use crate::…`, `super::…`, `self::…`, or an inline `crate::…`
path) is an edge. Edges are lifted to the siblings under the deepest common parent (so
`planning::segments::reachable → planning::search::astar` is `segments → search` inside
`planning`), and each parent's sibling graph must be acyclic. A parent using its own
children (`mod x; pub use x::Y`) and a child using its ancestors are not sibling edges.
Test modules (`#[cfg(test)] mod tests { … }` at the end of a file) and comments are
ignored. JavaScript: static `import … from "./x.js"` and `export … from` between files.

Why our own: `cargo modules dependencies --acyclic` answers the Rust half, but it builds
rust-analyzer's crates (minutes on CI's two cores) and knows nothing of the page; madge
answers the JS half only. This script is ~150 lines of the standard library.

Usage: scripts/check-cycles.py [--graph] [--page-only]
  --graph      prints every sibling edge
  --page-only  checks the page's modules only (scripts/test.sh, until the Rust cycles are gone)
"""
import collections
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def rust_modules(src):
    mods = {}
    for dirpath, _, files in os.walk(src):
        for f in files:
            if not f.endswith(".rs"):
                continue
            rel = os.path.relpath(os.path.join(dirpath, f), src)[:-3].split(os.sep)
            if rel[-1] in ("mod", "lib", "main"):
                rel = rel[:-1]
            mods[tuple(rel)] = os.path.join(dirpath, f)
    return mods


def strip_rust(text):
    text = re.sub(r"#\[cfg\(test\)\]\s*mod tests\s*\{.*", "", text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    return re.sub(r"/\*.*?\*/", "", text, flags=re.S)


def expand_use(tree):
    """`a::{b, c::{d, e}}` → [`a::b`, `a::c::d`, `a::c::e`]."""
    tree = tree.strip()
    open_at = tree.find("{")
    if open_at < 0:
        return [tree]
    prefix, body = tree[:open_at], tree[open_at + 1 : tree.rfind("}")]
    parts, depth, cur = [], 0, ""
    for ch in body:
        depth += ch == "{"
        depth -= ch == "}"
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    parts.append(cur)
    return [prefix + e for p in parts if p.strip() for e in expand_use(p.strip())]


def rust_edges(mods):
    known = set(mods)
    edges = collections.defaultdict(set)
    for module, path in mods.items():
        with open(path, encoding="utf-8") as fh:
            text = strip_rust(fh.read())
        paths = []
        for m in re.finditer(r"\buse\s+([^;]+);", text, flags=re.S):
            paths += expand_use(re.sub(r"\s+", " ", m.group(1)))
        paths += re.findall(r"\b((?:crate|super|self)(?:::\w+)+)", text)
        for p in paths:
            seg = p.split(" as ")[0].strip().split("::")
            if seg[0] == "crate":
                base, seg = [], seg[1:]
            elif seg[0] in ("super", "self"):
                base = list(module)
                while seg and seg[0] in ("super", "self"):
                    if seg[0] == "super":
                        base = base[:-1]
                    seg = seg[1:]
            else:
                continue
            full = tuple(base + [s for s in seg if s != "*"])
            target = next((full[:k] for k in range(len(full), 0, -1) if full[:k] in known), None)
            if target and target != module:
                edges[module].add(target)
    return edges


def sibling_graphs(edges):
    graphs = collections.defaultdict(lambda: collections.defaultdict(set))
    for a, targets in edges.items():
        for b in targets:
            n = 0
            while n < min(len(a), len(b)) and a[n] == b[n]:
                n += 1
            if n < len(a) and n < len(b):
                graphs[a[:n]][a[n]].add(b[n])
    return graphs


def js_graph(web):
    graph = collections.defaultdict(set)
    for dirpath, _, files in os.walk(web):
        if "dist" in os.path.relpath(dirpath, web).split(os.sep):
            continue
        for f in files:
            if not f.endswith((".js", ".mjs")):
                continue
            path = os.path.join(dirpath, f)
            with open(path, encoding="utf-8") as fh:
                text = fh.read()
            for m in re.finditer(r"""(?:import|export)\s[^'";]*?from\s*["'](\.[^"']+)["']""", text):
                target = os.path.normpath(os.path.join(dirpath, m.group(1)))
                graph[os.path.relpath(path, ROOT)].add(os.path.relpath(target, ROOT))
    return graph


def cycles(graph):
    """Strongly connected components of more than one node (Tarjan, iterative)."""
    index, low, on, stack, out, counter = {}, {}, set(), [], [], [0]
    nodes = sorted(set(graph) | {b for bs in graph.values() for b in bs})
    for root in nodes:
        if root in index:
            continue
        work = [(root, iter(sorted(graph.get(root, ()))))]
        index[root] = low[root] = counter[0]
        counter[0] += 1
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is None:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        x = stack.pop()
                        on.discard(x)
                        comp.append(x)
                        if x == v:
                            break
                    if len(comp) > 1:
                        out.append(sorted(comp))
            elif w not in index:
                index[w] = low[w] = counter[0]
                counter[0] += 1
                stack.append(w)
                on.add(w)
                work.append((w, iter(sorted(graph.get(w, ())))))
            elif w in on:
                low[v] = min(low[v], index[w])
    return out


def main():
    show = "--graph" in sys.argv
    page_only = "--page-only" in sys.argv
    failed = False
    crates = os.path.join(ROOT, "crates")
    for crate in [] if page_only else sorted(os.listdir(crates)):
        src = os.path.join(crates, crate, "src")
        if not os.path.isdir(src):
            continue
        for parent, graph in sorted(sibling_graphs(rust_edges(rust_modules(src))).items()):
            where = f"crates/{crate}: " + ("::".join(parent) or "crate root")
            for comp in cycles(graph):
                failed = True
                print(f"module cycle in {where}: {' ↔ '.join(comp)}", file=sys.stderr)
            if show:
                for a in sorted(graph):
                    print(f"{where}: {a} -> {', '.join(sorted(graph[a]))}")
    graph = js_graph(os.path.join(ROOT, "web"))
    for comp in cycles(graph):
        failed = True
        print(f"import cycle in the page: {' ↔ '.join(comp)}", file=sys.stderr)
    if show:
        for a in sorted(graph):
            print(f"web: {a} -> {', '.join(sorted(graph[a]))}")
    if failed:
        sys.exit(1)
    print("no module cycles (page modules)" if page_only else "no module cycles (Rust crates, page modules)")


if __name__ == "__main__":
    main()
