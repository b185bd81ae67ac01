#!/usr/bin/env python3
"""Import circles among the files of our crates: two or more modules that each reach the
other through `use`/paths (`crate::a::b`, `super::x`, a `use crate::m;` then `m::x`).
A circle means no file of it can be read, tested or changed without the others; the
layering in docs/architecture.md has none. Comments and `mod tests` are ignored, a parent
declaring its children (`mod x;`) is not an import. Reads text, not the compiler's view,
so a macro that names a module is missed; it errs towards fewer edges, never more.

    python3 scripts/lib/import_circles.py shared/src client/src server/src tests/src

prints each circle and exits 1 if there is one."""
import os
import re
import sys


def modules(root):
    """{module path: source} for every .rs file under root (main.rs/lib.rs is the root)."""
    found = {}
    for folder, _, names in os.walk(root):
        for name in names:
            if not name.endswith(".rs"):
                continue
            path = os.path.join(folder, name)
            rel = os.path.relpath(path, root)[:-3].split(os.sep)
            if rel[-1] == "mod":
                rel = rel[:-1]
            if rel in (["main"], ["lib"]):
                rel = []
            with open(path, encoding="utf-8") as f:
                found["::".join(rel)] = (f.read(), name == "mod.rs")
    return found


def code_of(src):
    """The source without its unit tests and comments."""
    cut = src.find("#[cfg(test)]\nmod tests")
    if cut >= 0:
        src = src[:cut]
    return "\n".join(l for l in src.split("\n") if not l.lstrip().startswith("//"))


def imports(mods):
    """{module: modules it refers to}."""
    def resolve(path):
        parts = [p for p in path.split("::") if p]
        for i in range(len(parts), 0, -1):
            if "::".join(parts[:i]) in mods:
                return "::".join(parts[:i])
        return None

    def paths(prefix, tail, group):
        out = [prefix + tail]
        if group:
            for item in group[1:-1].split(","):
                item = item.strip().split(" ")[0]
                if item and item != "self":
                    out.append(prefix + tail + "::" + item)
        return out

    tops = {m.split("::")[0] for m in mods if m}
    edges = {m: set() for m in mods}
    for m, (src, _is_mod_rs) in mods.items():
        src = code_of(src)
        here = m.split("::") if m else []
        parent = "::".join(here[:-1])
        targets = []
        for hit in re.finditer(r"crate::([a-z_0-9:]+)(\{[^}]*\})?", src):
            targets += paths("", hit.group(1).strip(":"), hit.group(2))
        for hit in re.finditer(r"\bsuper::([a-z_0-9:]+)(\{[^}]*\})?", src):
            targets += paths(parent + "::" if parent else "", hit.group(1).strip(":"), hit.group(2))
        for hit in re.finditer(r"(?<![:\w])([a-z_0-9]+)::([a-z_0-9:]+)", src):
            name = hit.group(1)
            if name in tops and re.search(r"use crate::(\{[^}]*\b)?" + name + r"\b", src):
                targets.append(name + "::" + hit.group(2).strip(":"))
        for t in targets:
            r = resolve(t)
            if r is not None and r != m:
                edges[m].add(r)
    return edges


def circles(edges):
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out, count = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = count[0]
        count[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def main(roots):
    bad = 0
    for root in roots:
        for comp in circles(imports(modules(root))):
            bad += 1
            print(f"{root}: import circle of {len(comp)}: " + " - ".join(c or "(crate root)" for c in comp))
    if not bad:
        print(f"no import circles in {', '.join(roots)}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
