#!/usr/bin/env python3
"""Structure checks of the nodal workspace: no import circle between modules, and sizes.

Run from anywhere: ``python3 .ci/structure.py [--edges] [repository root]`` (standard library
only; ``--edges`` also lists every edge of every module graph). Exit status 0 when every check
passes, 1 otherwise (each failure is named on stdout).

1. Import circles. For every crate of the workspace (``crates/*/src`` and the facade ``src``),
   the module tree is read from its ``mod`` declarations, starting at ``lib.rs`` / ``main.rs``
   (a module is a file ``a.rs`` or a directory ``a/mod.rs``). Every ``use`` tree (``crate::``,
   ``super::``, ``self::`` and paths starting at a child module) and every ``crate::…``,
   ``super::…``, ``self::…`` path in code is resolved to the module that *defines* the item,
   following re-exports (``pub use``) and private imports that children reach through
   ``super::``. Then, for every module ``M`` that has child modules (the crate root included),
   its children are the nodes of a graph and there is an edge ``a → b`` when code inside ``a``
   (the file or anything below it) uses an item defined inside ``b``. A circle in any of these
   graphs fails the check, and each edge of the circle is shown with the line that makes it.
   So the top-level modules of a crate are checked against each other (``operator`` vs
   ``volume``), and so are the children of every directory module (``correction/exact`` vs
   ``correction/pinned``). Uses of the parent ``M`` itself (items defined in its ``mod.rs`` /
   ``lib.rs``, such as ``crate::Point``) are not edges: a child depending on its own parent is
   not a circle.

   Not read: ``#[cfg(test)]`` items and the modules declared ``#[cfg(test)] mod x;`` (with
   everything below them), the integration tests, benches and examples (separate crates that
   see the library only through its public paths), comments and doc links, macros
   (``$crate::``), and paths spelled through an external crate name. Dependencies between crates
   are Cargo's business (it refuses circles). Inline non-test ``mod x { … }`` blocks are read as
   part of the enclosing file.

2. Sizes. Every ``.rs`` file of the repository (test code included, ``target*`` and hidden
   directories excluded) with more than ``MAX_FILE_LINES`` lines, and every ``fn`` item whose
   body, from the ``fn`` keyword to its closing brace, spans more than ``MAX_FN_LINES`` lines
   (brace matching on the code with comments and literals blanked), fails the check unless it is
   in ``ALLOWED_FILES`` / ``ALLOWED_FUNCTIONS`` below with a one-line reason. An allow-list entry
   that is no longer needed is reported (not a failure) so that it can be removed.
"""

from __future__ import annotations

import os
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

MAX_FILE_LINES = 600
MAX_FN_LINES = 120
# Lines shown per edge of a circle.
EVIDENCE = 3

# Files kept over MAX_FILE_LINES: path (from the repository root) -> why.
ALLOWED_FILES: dict[str, str] = {}

# Functions kept over MAX_FN_LINES: "path::name" -> why.
ALLOWED_FUNCTIONS: dict[str, str] = {}


# ---------------------------------------------------------------------------------------------
# Lexing: blank comments and literals, keep every newline (so offsets give line numbers).


RAW_STRING = re.compile(r'b?r(#*)"')
CHAR_LITERAL = re.compile(r"'(?:\\(?:x[0-9a-fA-F]{2}|u\{[0-9a-fA-F]+\}|.)|[^\\'\n])'")


def strip_code(text: str) -> str:
    """`text` with comments, string, byte-string, raw-string and char literals replaced by
    spaces (newlines kept), so that braces, `use` and paths are only those of the code."""
    out = []
    i, n = 0, len(text)

    def blank(segment: str) -> str:
        return "".join("\n" if c == "\n" else " " for c in segment)

    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(blank(text[i:j]))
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
            out.append(blank(text[i:j]))
            i = j
        elif c in "br" and (m := RAW_STRING.match(text, i)) and (
            i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")
        ):
            end = text.find('"' + m.group(1), m.end())
            j = n if end < 0 else end + 1 + len(m.group(1))
            out.append(blank(text[i:j]))
            i = j
        elif c == '"' or (c == "b" and text.startswith('b"', i) and not _ident_before(text, i)):
            j = i + (2 if c == "b" else 1)
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            j += 1
            out.append(blank(text[i:j]))
            i = j
        elif c == "'" and (m := CHAR_LITERAL.match(text, i)):
            out.append(blank(m.group(0)))
            i = m.end()
        else:
            out.append(c)
            i += 1
    return "".join(out)


def _ident_before(text: str, i: int) -> bool:
    return i > 0 and (text[i - 1].isalnum() or text[i - 1] == "_")


def line_of(text: str, offset: int) -> int:
    return text.count("\n", 0, offset) + 1


def skip_item(code: str, i: int) -> int:
    """Offset just past the item starting at `i`: its `;` at brace depth 0, or the `}` that
    closes its first brace block (attributes before it are skipped with it)."""
    depth, n = 0, len(code)
    while i < n:
        c = code[i]
        if c == "#" and depth == 0 and code.startswith("[", _skip_ws(code, i + 1)):
            # a further attribute: skip its brackets
            j, bracket = _skip_ws(code, i + 1), 0
            while j < n:
                bracket += {"[": 1, "]": -1}.get(code[j], 0)
                j += 1
                if bracket == 0:
                    break
            i = j
            continue
        if c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
            if depth == 0:
                return i + 1
        elif c == ";" and depth == 0:
            return i + 1
        i += 1
    return n


def _skip_ws(code: str, i: int) -> int:
    while i < len(code) and code[i].isspace():
        i += 1
    return i


CFG_TEST = re.compile(r"#\s*\[\s*cfg\s*\(\s*test\s*\)\s*\]")


def remove_cfg_test(code: str) -> tuple[str, set[str]]:
    """`code` with every `#[cfg(test)]` item blanked, and the names of the `mod x;` declared
    under `#[cfg(test)]` (test modules whose files are not read)."""
    test_mods: set[str] = set()
    chars = list(code)
    for m in reversed(list(CFG_TEST.finditer(code))):
        end = skip_item(code, m.end())
        item = re.sub(r"#\s*\[[^\]]*\]", " ", code[m.end():end])
        decl = re.match(r"\s*(?:pub(?:\s*\([^)]*\))?\s+)?mod\s+(\w+)\s*;", item)
        if decl:
            test_mods.add(decl.group(1))
        for k in range(m.start(), end):
            if chars[k] != "\n":
                chars[k] = " "
    return "".join(chars), test_mods


# ---------------------------------------------------------------------------------------------
# Modules, their `use` trees and paths.


@dataclass
class Use:
    """One leaf of a `use` tree: `path` (raw segments) bound to `alias` in its module."""

    path: list[str]
    alias: str | None  # None for a glob
    line: int


@dataclass
class Module:
    path: tuple[str, ...]
    file: Path
    code: str = ""
    children: dict[str, "Module"] = field(default_factory=dict)
    uses: list[Use] = field(default_factory=list)
    defined: set[str] = field(default_factory=set)
    code_paths: list[tuple[list[str], int]] = field(default_factory=list)


MOD_DECL = re.compile(r"(?<![\w:])(?:pub(?:\s*\([^)]*\))?\s+)?mod\s+(\w+)\s*;")
USE_DECL = re.compile(r"(?<![\w:])use\s+")
DEFINITION = re.compile(
    r"(?<![\w:])(?:fn|struct|enum|union|trait|type|const|static|mod|macro_rules!)\s+(\w+)"
)
CODE_PATH = re.compile(r"(?<![\w:$])((?:crate|super|self)(?:\s*::\s*\w+)+)")
IDENT = re.compile(r"r#\w+|\w+|::|\{|\}|,|\*|;")


def parse_use_tree(text: str) -> list[tuple[list[str], str | None]]:
    """Leaves of one use tree (without `use` and `;`): (segments, alias; None for a glob)."""
    tokens = IDENT.findall(text)
    pos = 0

    def tree(prefix: list[str]) -> list[tuple[list[str], str | None]]:
        nonlocal pos
        segments = list(prefix)
        leaves: list[tuple[list[str], str | None]] = []
        while pos < len(tokens):
            t = tokens[pos]
            if t == "::":
                pos += 1
            elif t == "{":
                pos += 1
                while pos < len(tokens) and tokens[pos] != "}":
                    if tokens[pos] == ",":
                        pos += 1
                        continue
                    leaves += tree(segments)
                pos += 1
                return leaves
            elif t == "*":
                pos += 1
                return [(segments, None)]
            elif t in (",", "}", ";"):
                break
            elif t == "as":
                alias = tokens[pos + 1]
                pos += 2
                return [(segments, alias)]
            else:
                segments.append(t.removeprefix("r#"))
                pos += 1
        if segments and segments[-1] == "self":
            segments = segments[:-1]
        return [(segments, segments[-1] if segments else None)]

    return tree([])


def load_crate(root_file: Path) -> Module:
    """The module tree below `root_file` (lib.rs or main.rs), test modules left out."""
    root = Module((), root_file)
    stack = [root]
    while stack:
        module = stack.pop()
        raw = module.file.read_text(encoding="utf-8")
        code, test_mods = remove_cfg_test(strip_code(raw))
        module.code = code
        if module.file.name in ("lib.rs", "main.rs", "mod.rs"):
            directory = module.file.parent
        else:
            directory = module.file.parent / module.file.stem
        for m in MOD_DECL.finditer(code):
            name = m.group(1)
            if name in test_mods:
                continue
            for candidate in (directory / f"{name}.rs", directory / name / "mod.rs"):
                if candidate.is_file():
                    child = Module(module.path + (name,), candidate)
                    module.children[name] = child
                    stack.append(child)
                    break
        for m in DEFINITION.finditer(code):
            module.defined.add(m.group(1))
        for m in USE_DECL.finditer(code):
            end = skip_item(code, m.end())
            body = code[m.end():end].rstrip(";")
            for segments, alias in parse_use_tree(body):
                if segments:
                    module.uses.append(Use(segments, alias, line_of(code, m.start())))
        use_spans = [(m.start(), skip_item(code, m.end())) for m in USE_DECL.finditer(code)]
        for m in CODE_PATH.finditer(code):
            if any(a <= m.start() < b for a, b in use_spans):
                continue
            segments = [s.strip() for s in m.group(1).split("::")]
            module.code_paths.append((segments, line_of(code, m.start())))
    return root


class Crate:
    def __init__(self, name: str, root: Module):
        self.name = name
        self.root = root
        self.modules: dict[tuple[str, ...], Module] = {}
        stack = [root]
        while stack:
            m = stack.pop()
            self.modules[m.path] = m
            stack.extend(m.children.values())

    def absolute(self, module: Module, segments: list[str]) -> list[str] | None:
        """`segments` as written in `module` made absolute (from the crate root), or None for
        a path into another crate."""
        first = segments[0]
        if first == "crate":
            return segments[1:]
        if first in ("super", "self"):
            base = list(module.path)
            rest = list(segments)
            while rest and rest[0] in ("super", "self"):
                if rest.pop(0) == "super":
                    if not base:
                        return None
                    base.pop()
            return base + rest
        if first in module.children or first in module.defined or any(
            u.alias == first for u in module.uses
        ):
            return list(module.path) + segments
        return None

    def resolve(self, segments: list[str], depth: int = 0) -> tuple[str, ...] | None:
        """The module defining the item at the absolute path `segments` (following
        re-exports), or None if it lies in another crate."""
        if depth > 40:
            return None
        here: tuple[str, ...] = ()
        i = 0
        while i < len(segments):
            module = self.modules[here]
            s = segments[i]
            if s in module.children:
                here, i = here + (s,), i + 1
                continue
            named = [u for u in module.uses if u.alias == s]
            if named:
                target = self.absolute(module, named[0].path)
                if target is None:
                    return None
                return self.resolve(target + segments[i + 1:], depth + 1)
            if s in module.defined:
                return here
            for glob in (u for u in module.uses if u.alias is None):
                target = self.absolute(module, glob.path)
                source = None if target is None else self.resolve(target, depth + 1)
                if source is not None and self.knows(source, s, depth + 1):
                    return self.resolve(list(source) + segments[i:], depth + 1)
            return here
        return here

    def knows(self, path: tuple[str, ...], name: str, depth: int) -> bool:
        """Whether `name` is a child, an import or an item of the module at `path`, directly or
        through its glob imports."""
        module = self.modules.get(path)
        if module is None or depth > 40:
            return False
        if name in module.children or name in module.defined:
            return True
        if any(u.alias == name for u in module.uses):
            return True
        for glob in (u for u in module.uses if u.alias is None):
            target = self.absolute(module, glob.path)
            source = None if target is None else self.resolve(target, depth + 1)
            if source is not None and self.knows(source, name, depth + 1):
                return True
        return False

    def edges(self):
        """(from module, to module, file, line, path text) for every resolved use."""
        for module in self.modules.values():
            written = [(u.path, u.line) for u in module.uses]
            written += module.code_paths
            for segments, line in written:
                target = self.absolute(module, segments)
                if target is None:
                    continue
                defining = self.resolve(target)
                if defining is None or defining == module.path:
                    continue
                yield module.path, defining, module.file, line, "::".join(segments)


def find_cycles(
    nodes: list[str], edges: dict[tuple[str, str], list]
) -> list[tuple[list[str], list[str]]]:
    """(members, one shortest circle through its first member) of every strongly connected
    component of more than one node."""
    graph: dict[str, list[str]] = {v: [] for v in nodes}
    for a, b in edges:
        graph[a].append(b)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    components: list[list[str]] = []
    counter = [0]

    def connect(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for v in sorted(nodes):
        if v not in index:
            connect(v)
    cycles = []
    for component in components:
        members = set(component)
        start = component[0]
        # shortest way back to `start` inside the component (breadth first)
        previous = {start: None}
        frontier = [start]
        found = None
        while frontier and found is None:
            following = []
            for v in frontier:
                for w in sorted(graph[v]):
                    if w == start:
                        found = v
                        break
                    if w in members and w not in previous:
                        previous[w] = v
                        following.append(w)
                if found is not None:
                    break
            frontier = following
        path = [found]
        while previous[path[-1]] is not None:
            path.append(previous[path[-1]])
        cycles.append((component, list(reversed(path))))
    return cycles


def check_circles(repo: Path, show_edges: bool = False) -> tuple[list[str], list[str]]:
    failures: list[str] = []
    notes: list[str] = []
    crate_dirs = sorted(p.parent for p in repo.glob("crates/*/Cargo.toml"))
    if (repo / "src").is_dir():
        crate_dirs.append(repo)
    for crate_dir in crate_dirs:
        for root_name in ("lib.rs", "main.rs"):
            root_file = crate_dir / "src" / root_name
            if not root_file.is_file():
                continue
            name = f"{crate_dir.name if crate_dir != repo else 'nodal'} ({root_name})"
            crate = Crate(name, load_crate(root_file))
            groups: dict[tuple[str, ...], dict[tuple[str, str], tuple]] = {}
            count = 0
            for source, target, file, line, text in crate.edges():
                count += 1
                # the deepest common ancestor M, whose children differ
                k = 0
                while k < min(len(source), len(target)) and source[k] == target[k]:
                    k += 1
                if k == len(source) or k == len(target):
                    continue  # one is inside the other: a child and its parent
                parent = source[:k]
                edge = (source[k], target[k])
                groups.setdefault(parent, {}).setdefault(edge, []).append((file, line, text))
            checked = sum(1 for m in crate.modules.values() if m.children)
            notes.append(
                f"{name}: {len(crate.modules)} modules, {count} resolved uses, "
                f"{checked} sibling graphs"
            )
            for parent, edges in sorted(groups.items()):
                nodes = sorted({v for e in edges for v in e})
                if show_edges:
                    where = "::".join(("crate",) + parent)
                    notes.append(f"  {where}: " + ", ".join(f"{a}->{b}" for a, b in sorted(edges)))
                for members, cycle in find_cycles(nodes, edges):
                    where = "::".join(("crate",) + parent)
                    lines = [
                        f"import circle in {name} among the children of {where}: "
                        + " -> ".join(cycle + [cycle[0]])
                    ]
                    if len(members) > len(cycle):
                        lines.append(f"    (all tied together: {', '.join(members)})")
                    for a, b in zip(cycle, cycle[1:] + cycle[:1]):
                        evidence = edges[(a, b)]
                        for file, line, text in evidence[:EVIDENCE]:
                            lines.append(
                                f"    {a} -> {b}: {file.relative_to(repo)}:{line}: {text}"
                            )
                        if len(evidence) > EVIDENCE:
                            lines.append(f"    {a} -> {b}: … and {len(evidence) - EVIDENCE} more")
                    failures.append("\n".join(lines))
    return failures, notes


# ---------------------------------------------------------------------------------------------
# Sizes.

FN_ITEM = re.compile(r"(?<![\w])fn\s+(\w+)")


def functions(code: str):
    """(name, first line, line count) of every `fn` item with a body."""
    for m in FN_ITEM.finditer(code):
        i, paren, n = m.end(), 0, len(code)
        while i < n:
            c = code[i]
            if c in "([":
                paren += 1
            elif c in ")]":
                paren -= 1
            elif c == ";" and paren == 0:
                break  # a declaration without body
            elif c == "{" and paren == 0:
                depth, j = 0, i
                while j < n:
                    depth += {"{": 1, "}": -1}.get(code[j], 0)
                    if depth == 0:
                        break
                    j += 1
                first = line_of(code, m.start())
                yield m.group(1), first, line_of(code, j) - first + 1
                break
            i += 1


def rust_files(repo: Path):
    for directory, dirs, files in os.walk(repo):
        dirs[:] = sorted(d for d in dirs if not d.startswith(".") and not d.startswith("target"))
        for f in sorted(files):
            if f.endswith(".rs"):
                yield Path(directory) / f


def check_sizes(repo: Path) -> tuple[list[str], list[str]]:
    failures: list[str] = []
    report: list[str] = []
    used_files: set[str] = set()
    used_functions: set[str] = set()
    for path in rust_files(repo):
        relative = path.relative_to(repo).as_posix()
        text = path.read_text(encoding="utf-8")
        lines = text.count("\n") + (0 if text.endswith("\n") or not text else 1)
        if lines > MAX_FILE_LINES:
            reason = ALLOWED_FILES.get(relative)
            if reason is None:
                failures.append(
                    f"{relative}: {lines} lines (over {MAX_FILE_LINES}; split it, or add it to "
                    "ALLOWED_FILES with a reason)"
                )
            else:
                used_files.add(relative)
                report.append(f"allowed: {relative}: {lines} lines — {reason}")
        for name, first, length in functions(strip_code(text)):
            if length <= MAX_FN_LINES:
                continue
            key = f"{relative}::{name}"
            reason = ALLOWED_FUNCTIONS.get(key)
            if reason is None:
                failures.append(
                    f"{relative}:{first}: fn {name} is {length} lines (over {MAX_FN_LINES}; "
                    "split it, or add it to ALLOWED_FUNCTIONS with a reason)"
                )
            else:
                used_functions.add(key)
                report.append(f"allowed: {relative}:{first}: fn {name}: {length} lines — {reason}")
    for stale in sorted(set(ALLOWED_FILES) - used_files):
        report.append(f"note: ALLOWED_FILES entry {stale} is no longer needed: remove it")
    for stale in sorted(set(ALLOWED_FUNCTIONS) - used_functions):
        report.append(f"note: ALLOWED_FUNCTIONS entry {stale} is no longer needed: remove it")
    return failures, report


def main() -> int:
    arguments = [a for a in sys.argv[1:] if a != "--edges"]
    repo = Path(arguments[0] if arguments else Path(__file__).resolve().parent.parent)
    repo = repo.resolve()
    circle_failures, notes = check_circles(repo, show_edges="--edges" in sys.argv[1:])
    size_failures, report = check_sizes(repo)
    for line in notes + report:
        print(line)
    failures = circle_failures + size_failures
    for failure in failures:
        print(f"FAIL {failure}")
    if failures:
        print(f"structure: {len(failures)} failure(s)")
        return 1
    print(
        f"structure: no import circle; no file over {MAX_FILE_LINES} lines and no function "
        f"over {MAX_FN_LINES} lines outside the allow-lists"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
