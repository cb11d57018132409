#!/usr/bin/env python3
"""Checks the includes of src/ against the layering table of ARCHITECTURE.md ("Layering").

The table is read from ARCHITECTURE.md itself, so that the document and the check cannot disagree:
one row per folder of src/ with its layer and the folders it may include. The check fails (exit 1)
and names file:line of each offending edge when

  * an `#include "…"` (or `<…>` of a header under src/) reaches a folder its row does not name, and
    is not a named exception;
  * a forward declaration (`class Simulation;`) names a class defined in such a folder: declaring
    an upper layer's type instead of including its header is the same dependency;
  * the folder graph of those edges has a cycle;
  * the table itself is inconsistent: a folder of src/ without a row, a row without a folder, a
    "may include" entry that is not in a lower layer, or a named exception that no longer occurs
    (so that a fixed exception is removed from the document);
  * a header of the table "Headers kept from the parser" reaches, directly or through the headers
    of src/ it includes, one of the includes its row forbids (`toml++/toml.h` from stage/Stage.h),
    or names a header that does not exist.

An include is resolved as the compiler resolves it: a quoted name first beside the including file,
then under src/ (the library's include directory), so `"../engine/Simulation.h"` counts like
`"engine/Simulation.h"`. Quoted names found nowhere must be generated headers (GENERATED).

Usage: check_layering.py [--root DIR]   checks DIR/src against DIR/ARCHITECTURE.md
       check_layering.py --self-test    runs the check on small temporary trees that must fail
Python 3 standard library only.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

# Quoted includes that are not under src/: headers the build generates (CMakeLists.txt).
GENERATED = {"Version.h": "build/generated/Version.h (cmake/version.cmake)"}
SOURCE_SUFFIXES = {".h", ".hpp", ".cpp", ".cc", ".cxx", ".inl", ".ipp"}
HEADER_SUFFIXES = {".h", ".hpp", ".inl", ".ipp"}
EVERY_LOWER = "every folder below"

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')
# Namespace scope only: src/ does not indent namespace bodies, so a class at column 0 is not nested.
FORWARD_RE = re.compile(r"^(?:class|struct)\s+(\w+)\s*;")
# A class defined in a header: `class Name {`, `struct Name final : Base {` (brace on the line).
DEFINITION_RE = re.compile(r"^(?:class|struct)\s+(\w+)(?:\s+final)?\s*(?::[^;{]*)?\{")


class TableError(Exception):
    pass


def table_rows(lines, start):
    """The rows of the markdown table that begins at or after line `start`, as lists of cells
    (header and separator dropped), and the line number after the table."""
    i = start
    while i < len(lines) and not lines[i].lstrip().startswith("|"):
        i += 1
    rows = []
    while i < len(lines) and lines[i].lstrip().startswith("|"):
        cells = [c.strip() for c in lines[i].strip().strip("|").split("|")]
        rows.append((i + 1, cells))
        i += 1
    if len(rows) < 2:
        raise TableError(f"no table after line {start + 1}")
    return rows[2:], i


def names(cell):
    """`core`, `contact` → ["core", "contact"]; "—" or empty → []."""
    cell = cell.replace("`", "").strip()
    if cell in ("", "—", "-", "none"):
        return []
    return [n.strip().rstrip("/") for n in cell.split(",") if n.strip()]


def read_layering(architecture):
    """Parses the "## Layering" section: {folder: (layer, allowed set, line)} and the named
    exceptions [(file, target header, reason, line)]."""
    lines = architecture.read_text(encoding="utf-8").splitlines()
    try:
        start = next(i for i, l in enumerate(lines) if l.strip() == "## Layering")
    except StopIteration:
        raise TableError(f"{architecture}: no '## Layering' section")
    end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("## ")), len(lines))
    section = lines[:end]
    rows, after = table_rows(section, start + 1)
    folders = {}
    for line, cells in rows:
        if len(cells) != 3:
            raise TableError(f"{architecture}:{line}: a layer row has three cells: layer | folder | may include")
        layer, folder, allowed = cells
        try:
            layer = int(layer)
        except ValueError:
            raise TableError(f"{architecture}:{line}: layer '{layer}' is not a number")
        named = names(folder)
        if len(named) != 1 or named[0] in folders:
            raise TableError(f"{architecture}:{line}: one folder per row, each once ('{folder}')")
        folder = named[0]
        folders[folder] = (layer, allowed.replace("`", "").strip(), line)
    resolved = {}
    for folder, (layer, allowed, line) in folders.items():
        if allowed == EVERY_LOWER:
            allow = {f for f, (l, _, _) in folders.items() if l < layer}
        else:
            allow = set(names(allowed))
            for target in sorted(allow):
                if target not in folders:
                    raise TableError(f"{architecture}:{line}: {folder} may include '{target}', which has no row")
                if folders[target][0] >= layer:
                    # Only lower layers: then no set of allowed edges can close a cycle.
                    raise TableError(f"{architecture}:{line}: {folder} (layer {layer}) may include {target} "
                                     f"(layer {folders[target][0]}), which is not below it")
        resolved[folder] = (layer, allow, line)
    def subsection(title, what, header):
        """The rows of the table under the heading `### title…` (none when there is no such heading),
        each checked to have the three cells `header`."""
        start = next((i for i in range(after, end) if lines[i].strip().lower().startswith("### " + title)), None)
        rows = [] if start is None else table_rows(section, start + 1)[0]
        for line, cells in rows:
            if len(cells) != 3:
                raise TableError(f"{architecture}:{line}: {what} row has three cells: {header}")
        return rows

    exceptions = []
    for line, cells in subsection("named exceptions", "an exception", "file | header | reason"):
        file, target, reason = (c.replace("`", "").strip() for c in cells)
        if not reason:
            raise TableError(f"{architecture}:{line}: the exception {file} → {target} gives no reason")
        exceptions.append((file.removeprefix("src/"), target.removeprefix("src/"), reason, line))
    kept = []
    for line, (header, forbidden, reason) in subsection("headers kept from", "a kept header's",
                                                        "header | must not reach | reason"):
        header = header.replace("`", "").strip().removeprefix("src/")
        if not reason.strip() or not names(forbidden):
            raise TableError(f"{architecture}:{line}: the kept header {header} names no include or no reason")
        kept.append((header, [n.removeprefix("src/") for n in names(forbidden)], line))
    return resolved, exceptions, kept


def source_files(src):
    return sorted(p for p in src.rglob("*") if p.is_file() and p.suffix in SOURCE_SUFFIXES)


def folder_of(src, path):
    rel = path.relative_to(src)
    return rel.parts[0] if len(rel.parts) > 1 else None


def resolve(src, including, kind, name):
    """The file under src/ an include names, or None (a system header, or a generated one)."""
    candidates = [including.parent / name, src / name] if kind == '"' else [src / name]
    for c in candidates:
        c = Path(os.path.normpath(c))
        if c.is_file() and c.is_relative_to(src):
            return c
    return None


def reached(src, header):
    """Every include a header reaches, directly or through the headers of src/ it includes: the
    files of src/ as paths relative to src/, the others (system and library headers) as written."""
    seen, names_seen, todo = set(), set(), [src / header]
    while todo:
        f = todo.pop()
        for line in f.read_text(encoding="utf-8", errors="replace").splitlines():
            m = INCLUDE_RE.match(line)
            if not m:
                continue
            kind, name = m.groups()
            target = resolve(src, f, kind, name)
            if target is None:
                names_seen.add(name)
                continue
            rel = target.relative_to(src).as_posix()
            if rel not in seen:
                seen.add(rel)
                todo.append(target)
    return seen | names_seen


def collect_edges(src):
    """Every include and forward declaration that crosses folders: (from folder, to folder,
    from file, line, target header, what); and the problems found on the way."""
    files = source_files(src)
    problems = []
    defined = {}
    for f in files:
        if f.suffix not in HEADER_SUFFIXES:
            continue
        for line in f.read_text(encoding="utf-8", errors="replace").splitlines():
            m = DEFINITION_RE.match(line)
            if m:
                defined.setdefault(m.group(1), set()).add(f)
    edges = []
    for f in files:
        rel = f.relative_to(src).as_posix()
        origin = folder_of(src, f)
        if origin is None:
            problems.append(f"src/{rel}: lies outside a folder of src/ (one folder per concern)")
            continue
        lines = f.read_text(encoding="utf-8", errors="replace").splitlines()
        own = {m.group(1) for m in map(DEFINITION_RE.match, lines) if m}  # declared ahead, defined here
        for number, line in enumerate(lines, 1):
            m = INCLUDE_RE.match(line)
            if m:
                kind, name = m.groups()
                target = resolve(src, f, kind, name)
                if target is None:
                    if kind == '"' and name not in GENERATED:
                        problems.append(f"src/{rel}:{number}: #include \"{name}\" is neither under src/ nor generated")
                    continue
                edges.append((origin, folder_of(src, target), rel, number, target.relative_to(src).as_posix(),
                              f"includes {name}"))
                continue
            m = FORWARD_RE.match(line)
            if m and m.group(1) not in own and len(defined.get(m.group(1), ())) == 1:
                (target,) = defined[m.group(1)]
                edges.append((origin, folder_of(src, target), rel, number, target.relative_to(src).as_posix(),
                              f"declares class {m.group(1)} of {target.relative_to(src).as_posix()}"))
    return [e for e in edges if e[1] is not None and e[0] != e[1]], problems


def find_cycles(graph):
    """Strongly connected components with more than one folder (Tarjan), each sorted."""
    index, low, stack, on_stack, components = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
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

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return components


def check(root):
    """Prints the findings; returns the exit status."""
    src, architecture = root / "src", root / "ARCHITECTURE.md"
    try:
        table, exceptions, kept = read_layering(architecture)
    except (TableError, OSError) as e:
        print(f"FAIL: {e}")
        return 1
    problems = []
    present = {p.name for p in src.iterdir() if p.is_dir() and not p.name.startswith(".")}
    for folder in sorted(present - table.keys()):
        problems.append(f"src/{folder}/ has no row in the layering table of ARCHITECTURE.md")
    for folder in sorted(table.keys() - present):
        problems.append(f"ARCHITECTURE.md:{table[folder][2]}: the layering table names {folder}, "
                        f"which is not a folder of src/")
    edges, found = collect_edges(src)
    problems += found
    excepted = {(file, target): (reason, line) for file, target, reason, line in exceptions}
    used = set()
    graph = {}  # every edge but the named exceptions: what the cycle search sees
    counted = []
    for origin, target_folder, rel, number, target, what in edges:
        if (rel, target) in excepted and target_folder not in table.get(origin, (0, set(), 0))[1]:
            used.add((rel, target))
            continue
        graph.setdefault(origin, set()).add(target_folder)
        counted.append((origin, target_folder, rel, number))
        if target_folder in table.get(origin, (0, set(), 0))[1] or origin not in table or target_folder not in table:
            continue
        low, high = table[origin][0], table[target_folder][0]
        direction = "up" if high > low else "sideways" if high == low else "to a lower folder its row does not name"
        problems.append(f"src/{rel}:{number}: {origin} → {target_folder} ({direction}): {what}")
    for (file, target), (reason, line) in sorted(excepted.items()):
        if (file, target) not in used:
            problems.append(f"ARCHITECTURE.md:{line}: the named exception src/{file} → {target} no longer occurs: "
                            f"remove it")
    for header, forbidden, line in kept:
        if not (src / header).is_file():
            problems.append(f"ARCHITECTURE.md:{line}: the kept header src/{header} does not exist")
            continue
        reach = reached(src, header)
        for name in forbidden:
            if name in reach:
                problems.append(f"src/{header} reaches {name} (ARCHITECTURE.md:{line}: a header kept from the parser)")
    for component in find_cycles(graph):
        members = set(component)
        inside = [f"src/{rel}:{number} ({a} → {b})" for a, b, rel, number in counted if a in members and b in members]
        problems.append(f"folder cycle {' ↔ '.join(component)}: " + "; ".join(inside))
    print(f"{len(edges)} cross-folder includes and declarations in {len(source_files(src))} files of "
          f"{len(present)} folders checked against the layering of ARCHITECTURE.md")
    for file, target, reason, line in exceptions:
        if (file, target) not in used:
            continue
        origin, target_folder = file.split("/")[0], target.split("/")[0]
        closing = [c for c in find_cycles({**graph, origin: graph.get(origin, set()) | {target_folder}})
                   if origin in c]
        loop = f" (closes the folder cycle {' ↔ '.join(closing[0])})" if closing else ""
        print(f"named exception (ARCHITECTURE.md:{line}): src/{file} → {target}{loop}: {reason}")
    for p in problems:
        print(f"FAIL: {p}")
    print("layering holds" if not problems else f"{len(problems)} layering problem(s)")
    return 1 if problems else 0


# --- self-test: the check must fail on trees that break the layering -----------------------------

SELF_TEST_ARCHITECTURE = """# test tree

## Layering

| layer | folder | may include |
|---|---|---|
| 0 | `core` | — |
| 1 | `physics` | `core` |
| 1 | `geometry` | `core` |
| 2 | `engine` | `core`, `physics` |
| 3 | `app` | every folder below |

### Named exceptions

| file | header | reason |
|---|---|---|
{exceptions}

### Headers kept from the parser

| header | must not reach | reason |
|---|---|---|
| `src/engine/Model.h` | `toml++/toml.h`, `physics/Parser.h` | the test's reason |
"""


def _tree(base, files, exceptions=""):
    root = Path(tempfile.mkdtemp(dir=base))
    (root / "ARCHITECTURE.md").write_text(SELF_TEST_ARCHITECTURE.format(exceptions=exceptions), encoding="utf-8")
    layout = {
        "core/Vec3.h": "#pragma once\nstruct Vec3 {};\n",
        "physics/Law.h": '#pragma once\n#include "core/Vec3.h"\n',
        "geometry/Region.h": '#pragma once\n#include "core/Vec3.h"\n',
        "engine/Model.h": '#pragma once\n#include "physics/Law.h"\nclass Model {\n};\n',
        "engine/Model.cpp": '#include "engine/Model.h"\n#include <vector>\n',
        "app/main.cpp": '#include "engine/Model.h"\n#include "geometry/Region.h"\n#include "Version.h"\n',
    }
    layout.update(files)
    for rel, text in layout.items():
        if text is None:
            continue
        path = root / "src" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return root


def self_test():
    cases = [
        # (what, extra files, exceptions rows, expected status, text the output must contain)
        ("a tree that keeps the layering passes", {}, "", 0, "layering holds"),
        ("an upward include fails", {"physics/Bad.cpp": '#include "core/Vec3.h"\n#include "engine/Model.h"\n'},
         "", 1, "src/physics/Bad.cpp:2: physics → engine (up)"),
        ("a sideways include fails", {"physics/Side.h": '#include "geometry/Region.h"\n'},
         "", 1, "src/physics/Side.h:1: physics → geometry (sideways)"),
        ("a relative path is resolved", {"physics/Rel.h": '#include "../engine/Model.h"\n'},
         "", 1, "src/physics/Rel.h:1: physics → engine (up)"),
        ("an angle-bracket include of src/ counts", {"core/Up.h": "#include <engine/Model.h>\n"},
         "", 1, "src/core/Up.h:1: core → engine (up)"),
        ("a forward declaration of an upper class fails", {"physics/Fwd.h": "class Model;\n"},
         "", 1, "src/physics/Fwd.h:1: physics → engine (up): declares class Model"),
        ("a named exception lets its edge pass", {"physics/Fwd.h": "class Model;\n"},
         "| `src/physics/Fwd.h` | `engine/Model.h` | the test's reason |", 0, "named exception"),
        ("a named exception that no longer occurs fails", {},
         "| `src/physics/Gone.h` | `engine/Model.h` | fixed long ago |", 1, "no longer occurs"),
        ("a folder without a row fails", {"extra/X.h": "#pragma once\n"}, "", 1, "src/extra/ has no row"),
        ("an unknown quoted include fails", {"core/Y.h": '#include "Missing.h"\n'}, "", 1, "neither under src/"),
        ("a kept header that includes a forbidden library header fails",
         {"engine/Model.h": '#pragma once\n#include <toml++/toml.h>\nclass Model {\n};\n'},
         "", 1, "src/engine/Model.h reaches toml++/toml.h"),
        ("a kept header that reaches a forbidden header through another fails",
         {"physics/Law.h": '#pragma once\n#include "core/Vec3.h"\n#include "core/Toml.h"\n',
          "core/Toml.h": "#pragma once\n#include <toml++/toml.h>\n"},
         "", 1, "src/engine/Model.h reaches toml++/toml.h"),
        ("a kept header that reaches a forbidden header of src/ fails",
         {"engine/Model.h": '#pragma once\n#include "physics/Parser.h"\nclass Model {\n};\n',
          "physics/Parser.h": "#pragma once\n"},
         "", 1, "src/engine/Model.h reaches physics/Parser.h"),
        ("a kept header that does not exist fails", {"engine/Model.h": None, "engine/Model.cpp": None,
                                                     "app/main.cpp": '#include "geometry/Region.h"\n'},
         "", 1, "the kept header src/engine/Model.h does not exist"),
        ("a loop between two folders is reported as a cycle",
         {"physics/Loop.cpp": '#include "engine/Model.h"\n'}, "", 1, "folder cycle engine ↔ physics"),
    ]
    failures = 0
    with tempfile.TemporaryDirectory() as base:
        for what, files, rows, expected, text in cases:
            root = _tree(base, files, rows)
            run = subprocess.run([sys.executable, __file__, "--root", str(root)], capture_output=True, text=True)
            ok = run.returncode == expected and text in run.stdout
            print(("PASS: " if ok else "FAIL: ") + what)
            if not ok:
                failures += 1
                print("    exit", run.returncode, "expected", expected, "; output:\n    " +
                      run.stdout.replace("\n", "\n    "))
        # A table that allows an edge to a folder not below: refused before any include is read.
        root = _tree(base, {})
        arch = root / "ARCHITECTURE.md"
        arch.write_text(arch.read_text(encoding="utf-8").replace("| 1 | `physics` | `core` |",
                                                                 "| 1 | `physics` | `core`, `engine` |"),
                        encoding="utf-8")
        run = subprocess.run([sys.executable, __file__, "--root", str(root)], capture_output=True, text=True)
        ok = run.returncode == 1 and "which is not below it" in run.stdout
        print(("PASS: " if ok else "FAIL: ") + "a table row naming a folder not below it fails")
        failures += not ok
    # The cycle search itself, on a graph the table could not produce.
    cycles = find_cycles({"io": {"engine"}, "engine": {"io", "core"}, "core": set(), "app": {"engine"}})
    ok = cycles == [["engine", "io"]]
    print(("PASS: " if ok else "FAIL: ") + f"a folder cycle is found ({cycles})")
    failures += not ok
    print(f"{failures} failed")
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=Path(__file__).resolve().parent.parent,
                        help="repository root holding src/ and ARCHITECTURE.md (default: this script's)")
    parser.add_argument("--self-test", action="store_true", help="check that the check fails on bad trees")
    args = parser.parse_args()
    sys.exit(self_test() if args.self_test else check(args.root.resolve()))


if __name__ == "__main__":
    main()
