#!/usr/bin/env python3
"""Import circles between sibling modules of every crate in the workspace: module `a` naming
module `b` (through `crate::b`, `super::b`, or an item the parent re-exports from `b`) while
`b`, directly or through other siblings, names `a`. Test code (`#[cfg(test)]` and
`#[cfg(doctest)]` items and the files of such modules) and comments are left out: a test module
may reach anywhere.

    python3 .ci/module_cycles.py            # top-level modules of each crate root; exit 1 on a circle
    python3 .ci/module_cycles.py --nested   # also the children of every inner module
    python3 .ci/module_cycles.py --direct   # only uses that name the module (`crate::b::x`,
                                            # `super::b`), not items the parent re-exports
    python3 .ci/module_cycles.py --self-test  # the scanner on small made-up crates

Each circle is printed as `crate/target: a -> b -> a` with, for each step, the first file and
line that makes it. The scan reads the source as text (comments, strings and character literals
blanked first); it follows `mod` declarations (files and inline modules) from each library and
binary target's root, as rustc does, and resolves `use` re-exports through the module tree.
"""

import json
import os
import re
import subprocess
import sys

TEST_CFG = re.compile(r"#\[cfg\(\s*(?:test|doctest|all\(\s*test\b[^\]]*)\s*\)\]")
MOD_DECL = re.compile(
    r"(?:#\[[^\]]*\]\s*)*(?:pub(?:\([^)]*\))?\s+)?mod\s+([A-Za-z_][A-Za-z0-9_]*)\s*([;{])")
PATH = re.compile(r"\b((?:crate|super|self)(?:\s*::\s*(?:super|[A-Za-z_][A-Za-z0-9_]*))*)")
USE = re.compile(r"\buse\s+([^;]+);")
IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def blank(text):
    """Comments, string and character literals replaced by spaces (newlines kept), so that
    braces and paths inside them do not count and line numbers stay right."""
    out, i, n = [], 0, len(text)

    def keep_lines(s):
        return re.sub(r"[^\n]", " ", s)

    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(keep_lines(text[i:j]))
            i = j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(keep_lines(text[i:j]))
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:i + 40]) and not re.match(
                r"[A-Za-z0-9_]", text[i - 1] if i else " "):
            hashes = re.match(r"r(#*)\"", text[i:]).group(1)
            end = text.find('"' + hashes, i + 2 + len(hashes))
            j = n if end < 0 else end + 1 + len(hashes)
            out.append(keep_lines(text[i:j]))
            i = j
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(keep_lines(text[i:j + 1]))
            i = j + 1
        elif c == "'":
            m = re.match(r"'(?:\\(?:u\{[0-9a-fA-F]+\}|x[0-9a-fA-F]{2}|.)|[^\\'])'", text[i:])
            if m:
                out.append(" " * len(m.group(0)))
                i += len(m.group(0))
            else:  # a lifetime
                out.append(c)
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def item_end(text, i):
    """Where the item starting at `i` ends: after its `;` or its block's closing brace."""
    depth = 0
    while i < len(text):
        c = text[i]
        if c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
            if depth == 0:
                return i + 1
        elif c == ";" and depth == 0:
            return i + 1
        i += 1
    return len(text)


def strip_tests(text):
    """Test-only items blanked; the names of test-only `mod x;` declarations."""
    skipped = set()
    while True:
        m = TEST_CFG.search(text)
        if not m:
            return text, skipped
        start = m.start()
        rest = m.end()
        while True:  # further attributes on the same item
            a = re.match(r"\s*#\[[^\]]*\]", text[rest:])
            if not a:
                break
            rest += a.end()
        end = item_end(text, rest)
        d = re.match(r"\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+([A-Za-z_]\w*)\s*;", text[rest:end])
        if d:
            skipped.add(d.group(1))
        text = text[:start] + re.sub(r"[^\n]", " ", text[start:end]) + text[end:]


class Module:
    def __init__(self, path, file, text, line0, dir_):
        self.path = path          # ("cli", "plan")
        self.file = file
        self.line0 = line0        # line of `text`'s first character in `file`
        self.dir = dir_           # where its `mod x;` files are
        self.children = {}
        self.imports = {}         # name -> path as written (for re-export resolution)
        self.refs = []            # (written path, line)
        self.text = text


def load(path, file, text, line0, dir_, modules):
    text, skipped = strip_tests(text)
    mod = Module(path, file, text, line0, dir_)
    modules[path] = mod
    # Inline modules first: their text is theirs, not the parent's.
    pos = 0
    while True:
        m = MOD_DECL.search(text, pos)
        if not m:
            break
        name, kind = m.group(1), m.group(2)
        if kind == "{":
            end = item_end(text, m.start(2))
            inner = text[m.end():end - 1]
            line = line0 + text.count("\n", 0, m.end())
            child = load(path + (name,), file, inner, line, os.path.join(dir_, name), modules)
            mod.children[name] = child
            text = text[:m.start()] + re.sub(r"[^\n]", " ", text[m.start():end]) + text[end:]
            pos = m.start()
        else:
            if name not in skipped:
                for cand in (os.path.join(dir_, name + ".rs"), os.path.join(dir_, name, "mod.rs")):
                    if os.path.exists(cand):
                        with open(cand, encoding="utf-8") as f:
                            child_text = blank(f.read())
                        mod.children[name] = load(path + (name,), cand, child_text, 1,
                                                  os.path.join(dir_, name), modules)
                        break
            pos = m.end()
    mod.text = text
    for m in USE.finditer(text):
        line = line0 + text.count("\n", 0, m.start())
        for written, alias in use_tree(m.group(1)):
            mod.refs.append((written, line))
            if alias and alias not in ("self", "*"):
                mod.imports[alias] = written
    rest = USE.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
    for m in PATH.finditer(rest):
        parts = [p.strip() for p in m.group(1).split("::")]
        mod.refs.append((parts, line0 + rest.count("\n", 0, m.start())))
    return mod


def use_tree(s):
    """`a::{b::c, d as e, f::*}` as (path, name bound) pairs."""
    s = re.sub(r"\s+", "", s)
    out = []

    def walk(prefix, s):
        depth, start, items = 0, 0, []
        for i, c in enumerate(s):
            if c == "{":
                depth += 1
            elif c == "}":
                depth -= 1
            elif c == "," and depth == 0:
                items.append(s[start:i])
                start = i + 1
        items.append(s[start:])
        for item in filter(None, items):
            b = item.find("{")
            if b >= 0:
                head = [p for p in item[:b].split("::") if p]
                walk(prefix + head, item[b + 1:item.rfind("}")])
                continue
            alias = None
            if "as" in item and re.search(r"[A-Za-z0-9_]as[A-Za-z_]", item):
                item, alias = re.split(r"(?<=[A-Za-z0-9_])as(?=[A-Za-z_])", item, maxsplit=1)
            parts = prefix + [p for p in item.split("::") if p]
            if parts and parts[-1] == "self":
                parts = parts[:-1]
            if parts:
                out.append((parts, alias or parts[-1]))

    walk([], s)
    return out


def absolute(mod, parts, modules, seen=frozenset()):
    """The module path (tuple) that `parts`, written in `mod`, names, and the module path it
    names before following any `use` re-export (the same when it follows none); None when the
    path starts outside the crate (another crate, a local name)."""
    if not parts:
        return None
    head = parts[0]
    if head == "crate":
        base, rest = (), parts[1:]
    elif head in ("super", "self"):
        base, rest = mod.path, parts
        while rest and rest[0] in ("super", "self"):
            if rest[0] == "super":
                if not base:
                    return None
                base = base[:-1]
            rest = rest[1:]
    elif head in mod.children:
        base, rest = mod.path, parts
    elif head in mod.imports and (mod.path, head) not in seen:
        found = absolute(mod, mod.imports[head] + parts[1:], modules, seen | {(mod.path, head)})
        return None if found is None else (found[0], mod.path)
    else:
        return None
    return descend(tuple(base), rest, modules, seen)


def descend(base, rest, modules, seen):
    cur = base
    for i, p in enumerate(rest):
        m = modules.get(cur)
        if m is None:
            break
        if p in m.children:
            cur = cur + (p,)
        elif p in m.imports and (cur, p) not in seen:
            # A re-export: `crate::Name` where the root says `pub use inner::Name`.
            found = absolute(m, m.imports[p] + list(rest[i + 1:]), modules, seen | {(cur, p)})
            if found is None:
                break
            return found[0], cur
        else:
            break
    return cur, cur


def crate_targets():
    meta = json.loads(subprocess.run(
        ["cargo", "metadata", "--no-deps", "--format-version", "1"],
        check=True, capture_output=True, text=True).stdout)
    for pkg in meta["packages"]:
        for t in pkg["targets"]:
            if set(t["kind"]) & {"lib", "bin", "cdylib", "rlib", "proc-macro"}:
                yield pkg["name"], t["name"], t["src_path"]


def sibling_edges(modules, nested, direct):
    """(parent, a, b) -> (file, line, re-exporter) where child `a` of `parent` names child `b`:
    its first direct use (re-exporter None), else its first use of an item another module
    (the re-exporter's path) re-exports from `b`."""
    edges = {}
    for mod in modules.values():
        for parts, line in mod.refs:
            found = absolute(mod, parts, modules)
            if found is None:
                continue
            target, named = found
            src = mod.path
            k = 0
            while k < len(src) and k < len(target) and src[k] == target[k]:
                k += 1
            if k >= len(src) or k >= len(target):
                continue  # a module naming its ancestor or its descendant
            if k > 0 and not nested:
                continue
            # Direct when the path as written already names the sibling (`crate::b::X`, even
            # if `b` re-exports X from its own child); else it names an item the parent
            # re-exports from `b`.
            reexported = named[:k + 1] != target[:k + 1]
            if reexported and direct:
                continue
            key = (src[:k], src[k], target[k])
            # The first direct use (the path names the module) is the one to show; a use
            # through a re-export only when there is no direct one.
            where = (mod.file, line, named if reexported else None)
            if key not in edges or (edges[key][2] is not None and not reexported):
                edges[key] = where
    return edges


def cycles(edges):
    """Each elementary circle among siblings once, as a list of names (strongly connected
    components, then one shortest circle through each pair in them)."""
    by_parent = {}
    for (parent, a, b), where in edges.items():
        by_parent.setdefault(parent, {}).setdefault(a, {})[b] = where
    found = []
    for parent, graph in sorted(by_parent.items()):
        seen = set()
        for a in sorted(graph):
            for b in sorted(graph[a]):
                path = shortest(graph, b, a)
                if path is None:
                    continue
                circle = [a] + path
                key = frozenset(zip(circle, circle[1:]))
                if key in seen:
                    continue
                seen.add(key)
                found.append((parent, circle, [graph[x][y] for x, y in zip(circle, circle[1:])]))
    return found


def shortest(graph, src, dst):
    from collections import deque
    prev, queue = {src: None}, deque([src])
    while queue:
        x = queue.popleft()
        if x == dst:
            out = []
            while x is not None:
                out.append(x)
                x = prev[x]
            return out[::-1]
        for y in sorted(graph.get(x, {})):
            if y not in prev:
                prev[y] = x
                queue.append(y)
    return None


def scan_dir(root, nested=False, direct=False):
    """The circles of the crate whose root file is `root`/lib.rs, as "a -> b -> a" strings
    (each once, from the first module in name order)."""
    src = os.path.join(root, "lib.rs")
    with open(src, encoding="utf-8") as f:
        text = blank(f.read())
    modules = {}
    load((), src, text, 1, root, modules)
    out = []
    for parent, circle, _ in cycles(sibling_edges(modules, nested, direct)):
        scope = "::".join(parent) + "::" if parent else ""
        out.append(" -> ".join(scope + c for c in circle))
    return sorted(out)


def self_test():
    import tempfile

    def crate(files):
        root = tempfile.mkdtemp()
        for name, text in files.items():
            path = os.path.join(root, name)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        return root

    cases = [
        ("crate:: paths both ways", {
            "lib.rs": "mod a;\nmod b;\n",
            "a.rs": "use crate::b::Thing;\npub struct A;\n",
            "b.rs": "pub fn f() -> crate::a::A { crate::a::A }\npub struct Thing;\n",
        }, ["a -> b -> a"], False, False),
        ("super:: and a use group, three modules", {
            "lib.rs": "mod a;\nmod b;\nmod c;\n",
            "a.rs": "use super::{b::B, x};\n",
            "b.rs": "use crate::c;\npub struct B;\n",
            "c/mod.rs": "mod inner;\n",
            "c/inner.rs": "use super::super::a as alias;\n",
        }, ["a -> b -> c -> a"], False, False),
        ("a re-export counts, but not with --direct", {
            "lib.rs": "mod a;\nmod b;\npub use b::Thing;\n",
            "a.rs": "use crate::Thing;\npub struct A;\n",
            "b.rs": "use crate::a::A;\npub struct Thing;\n",
        }, ["a -> b -> a"], False, False),
        ("(the same with --direct)", {
            "lib.rs": "mod a;\nmod b;\npub use b::Thing;\n",
            "a.rs": "use crate::Thing;\npub struct A;\n",
            "b.rs": "use crate::a::A;\npub struct Thing;\n",
        }, [], False, True),
        ("tests, comments and strings do not count", {
            "lib.rs": "mod a;\nmod b;\n",
            "a.rs": "use crate::b::B;\n",
            "b.rs": "pub struct B;\n// crate::a::A\nconst S: &str = \"crate::a\";\n"
                    "const C: char = '{';\n#[cfg(test)]\nmod tests { use crate::a::A; }\n"
                    "#[cfg(test)]\nmod more;\n",
            "b/more.rs": "use crate::a::A;\n",
        }, [], False, False),
        ("a parent and its child are no circle; siblings deeper with --nested", {
            "lib.rs": "mod a;\nuse a::x::X;\n",
            "a/mod.rs": "pub mod x;\npub mod y;\nuse crate::value;\n",
            "a/x.rs": "use super::y::Y;\npub struct X;\n",
            "a/y.rs": "pub struct Y;\nmod inline { use crate::a::x::X; }\n",
        }, ["a::x -> a::y -> a::x"], True, False),
    ]
    failed = 0
    for name, files, want, nested, direct in cases:
        got = scan_dir(crate(files), nested, direct)
        if got != sorted(want):
            failed += 1
            print(f"FAIL {name}: got {got}, want {sorted(want)}")
    print(f"{len(cases) - failed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


def main():
    args = sys.argv[1:]
    if args == ["--self-test"]:
        self_test()
    unknown = [a for a in args if a not in ("--nested", "--direct")]
    if unknown:
        sys.exit(f"usage: {sys.argv[0]} [--nested] [--direct] (unknown: {' '.join(unknown)}); or --self-test")
    nested, direct = "--nested" in args, "--direct" in args
    root = os.getcwd()
    total, scanned = 0, 0
    for pkg, target, src in crate_targets():
        with open(src, encoding="utf-8") as f:
            text = blank(f.read())
        modules = {}
        load((), src, text, 1, os.path.dirname(src), modules)
        scanned += 1
        for parent, circle, wheres in cycles(sibling_edges(modules, nested, direct)):
            total += 1
            scope = "::".join(parent) + "::" if parent else ""
            print(f"{pkg}/{target}: " + " -> ".join(scope + c for c in circle))
            for (a, b), (file, line, reexported) in zip(zip(circle, circle[1:]), wheres):
                owner = f"`{'::'.join(reexported)}`" if reexported else "the crate root"
                how = f" (an item {owner} re-exports)" if reexported is not None else ""
                print(f"    {a} -> {b}: {os.path.relpath(file, root)}:{line}{how}")
    level = "sibling modules at every level" if nested else "top-level modules"
    if direct:
        level += " (direct uses only)"
    print(f"{total} import circle(s) among the {level} of {scanned} crate targets")
    sys.exit(1 if total else 0)


if __name__ == "__main__":
    main()
