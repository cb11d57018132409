#!/usr/bin/env python3
"""Checks that GCC vectorises the contact law's loop in every instantiation of ball_contacts
(src/engine/Simulation.cpp): the law is bound by its gathered loads, and a scalar fallback runs at
half speed with other FMA contractions (docs/performance.md, "Uniform μ and stiffness factor").

  check_vectorised.py BUILD_DIR SOURCE_DIR

Compiles Simulation.cpp with the build's own command (BUILD_DIR/compile_commands.json) and
-fdump-tree-vect-details, and requires a 'LOOP VECTORIZED' note at the law's loop (the first loop
under '#pragma GCC ivdep' in ball_contacts) in every ';; Function …ball_contacts<…>' section.
Exits 77 (skipped) for a compiler other than GCC and for a build without -march=native.
"""
import json
import pathlib
import re
import shlex
import subprocess
import sys
import tempfile

build, source = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
target = source / "src" / "engine" / "Simulation.cpp"
entries = json.loads((build / "compile_commands.json").read_text())
entry = next((e for e in entries if pathlib.Path(e["file"]).resolve() == target.resolve()), None)
if entry is None:
    sys.exit(f"check_vectorised: {target} is not in {build}/compile_commands.json")
argv = entry["arguments"] if "arguments" in entry else shlex.split(entry["command"])
version = subprocess.run([argv[0], "--version"], capture_output=True, text=True).stdout
if "clang" in version.lower() or "Free Software Foundation" not in version:
    print(f"check_vectorised: {argv[0]} is not GCC; skipped")
    sys.exit(77)
if "-march=native" not in argv:
    # Without the machine's vector gathers (DEMBREAK_NATIVE=OFF) the loop's vectorisation is
    # the compiler's choice for a baseline target, not the build this check guards.
    print("check_vectorised: the build does not use -march=native; skipped")
    sys.exit(77)

lines = target.read_text().split("\n")
start = next(i for i, l in enumerate(lines) if "void ball_contacts(" in l)
pragma = next(i for i in range(start, len(lines)) if lines[i].strip() == "#pragma GCC ivdep")
loop_line = pragma + 2  # 1-based line of the `for` under the pragma
assert lines[loop_line - 1].lstrip().startswith("for ("), lines[loop_line - 1]

with tempfile.TemporaryDirectory() as tmp:
    dump = pathlib.Path(tmp) / "vect.dump"
    cmd, skip = [], False
    for a in argv:
        if skip:
            skip = False
            continue
        if a in ("-o", "-MF", "-MT"):
            skip = True
            continue
        if a == "-MD":
            continue
        cmd.append(a)
    cmd += ["-o", str(pathlib.Path(tmp) / "Simulation.o"), f"-fdump-tree-vect-details={dump}"]
    proc = subprocess.run(cmd, cwd=entry["directory"], capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"check_vectorised: the compile failed:\n{proc.stderr[-3000:]}")
    text = dump.read_text(errors="replace")

vectorised = re.compile(r"Simulation\.cpp:%d:\d+: note:  LOOP VECTORIZED" % loop_line)
functions = failed = 0
for section in re.split(r"\n;; Function ", text):
    head = section.split("\n", 1)[0]
    if "ball_contacts<" not in head:
        continue
    functions += 1
    if not vectorised.search(section):
        failed += 1
        print("FAIL: not vectorised at line %d: %s" % (loop_line, head.split(" (")[0]))
if functions == 0:
    sys.exit("check_vectorised: no ball_contacts instantiation in the dump")
print(f"{functions - failed} of {functions} instantiations of ball_contacts vectorise the law's loop (line {loop_line})")
sys.exit(1 if failed else 0)
