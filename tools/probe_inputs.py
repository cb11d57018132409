#!/usr/bin/env python3
"""Black-box probe of dembreak with bad input: every numeric and string key of a few scenarios set
to values of each bad class (non-finite, negative, zero, absurd magnitudes, wrong type, wrong or
unknown unit, escaping output paths, …), plus malformed TOML, misspelt keys, bad command lines,
filesystem failures and mutated checkpoints. Each probe runs `dembreak run` (fast scenarios) or
`dembreak validate` (the rest) and is classified by how it ended:

  clean error    exit 2 with "dembreak: error:" naming the key, option or path it concerns
  error          exit 2 with a message that names none of them
  stopped        exit 3 (a simulation failure the engine detected: NaN state, runaway servo, …)
  ran, warned    exit 0 with a "dembreak: warning:" line
  ran            exit 0, outputs finite (a value that is legal, if unusual)
  NaN output     exit 0 with nan/inf in summary.json or history.csv      ← a defect
  internal error exit 1                                                  ← a defect
  crash          killed by a signal                                      ← a defect
  timeout        still running after the time limit                      ← a defect
  odd exit code  any other exit code (the documented ones are 0, 2 and 3)  ← a defect

usage: probe_inputs.py DEMBREAK SCENARIO_DIR [--specimen CKPT] [--work DIR] [--quick] [--markdown FILE]
                       [--list FILE]
The validated scenarios that start from a specimen (`specimen = ...`) get --specimen; without it
they are left out.
Exit status 1 when any probe ends in one of the defect classes.
"""
import argparse
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
from collections import Counter, defaultdict

DEFECTS = ("NaN output", "internal error", "crash", "timeout", "odd exit code")
ORDER = ("clean error", "error", "stopped", "ran, warned", "ran") + DEFECTS

# Scenarios whose mutants run to the end (each well under a second), and those only validated.
RUN_BASES = ("small.toml", "bonded.toml", "crushing.toml", "periodic.toml", "two-body.toml")
VALIDATE_BASES = ("quick-breakout.toml", "quick-triaxial.toml", "genesis.toml", "forces-vtk.toml")
QUICK_RUN, QUICK_VALIDATE = ("small.toml", "bonded.toml"), ("quick-triaxial.toml", "quick-breakout.toml")

NUMERIC_VALUES = {  # class: TOML value text
    "non-finite": ["nan", "inf", "-inf"],
    "negative or zero": ["-1", "0"],
    "absurd magnitude": ["1e300", "-1e300", "1e-300"],
    "wrong type": ['"abc"', "true", "[1, 2]", "{ a = 1 }"],
    "wrong or unknown unit": ['"5 parsec"', '"5 s"', '"5 kg/m3"', '"5 5 MPa"'],
}
STRING_VALUES = {
    "wrong type": ["5", "[1, 2]"],
    "bad choice or name": ['""', '"no-such-thing"', '"  "'],
}
OUTPUT_NAME_VALUES = {"escaping output path": ['"../escape"', '"/tmp/dembreak-probe-escape"', '"a/../../escape"',
                                                '"summary.json"', '"."']}
INPUT_PATH_VALUES = {"bad input path": ['"/no/such/file.ckpt"', '"/tmp"', '""']}
OUTPUT_NAME_KEYS = {"file", "prefix", "directory", "output", "vtk_directory", "vtk_collection", "collection"}
INPUT_PATH_KEYS = {"specimen", "size_distribution", "control"}

MALFORMED_TOML = [
    "[domain\nlo = [0, 0, 0]\n",
    "seed = \n",
    "seed = 1\nseed = 2\n",
    "[material]\ndensity = \"2650 kg/m3\n",
    "[material]\ndensity = 1..2\n",
    "[[stages]]\ntype = \"cycle\"\nsteps = 10\n[[stages]\n",
    "x = [1, 2\n",
    "\x00\x01\x02 binary",
    "[material]\n[material]\n",
    "stages = 5\n[[stages]]\ntype = \"cycle\"\n",
    "= 3\n",
    "[a.b.c.d.e.f]\nq = 1\n",
]


def leaves(table, prefix=""):
    """(dotted key, value) of every scalar leaf; arrays of tables by index, as --set addresses them."""
    for key, value in table.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict):
            yield from leaves(value, path + ".")
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for i, v in enumerate(value):
                yield from leaves(v, f"{path}.{i}.")
        else:
            yield path, value


def classify(rc, stderr, out_dir, names, timed_out):
    if timed_out:
        return "timeout"
    if rc < 0 or rc >= 128:
        return "crash"
    if rc == 1:
        return "internal error"
    if rc == 2:
        return "clean error" if "dembreak: error:" in stderr and any(n and n in stderr for n in names) else "error"
    if rc == 3:
        return "stopped"
    if rc == 0:
        for f in ("summary.json", "history.csv"):
            p = os.path.join(out_dir, f)
            if os.path.exists(p) and re.search(r"\b(nan|-nan|inf|-inf|NaN|Infinity)\b", open(p, errors="replace").read()):
                return "NaN output"
        return "ran, warned" if "dembreak: warning:" in stderr else "ran"
    return "odd exit code"


class Prober:
    def __init__(self, dembreak, work, timeout):
        self.dembreak, self.work, self.timeout = dembreak, work, timeout
        self.results = []  # (class, probe description, outcome, first stderr line)
        self.count = 0

    def run(self, klass, what, args, names, out_dir=None):
        self.count += 1
        out_dir = out_dir or os.path.join(self.work, f"run{self.count}")
        timed_out = False
        try:
            p = subprocess.run([self.dembreak] + args, capture_output=True, text=True, errors="replace",
                               timeout=self.timeout)
            rc, stderr = p.returncode, p.stderr
        except subprocess.TimeoutExpired as e:
            rc, timed_out = 0, True
            stderr = (e.stderr or b"").decode(errors="replace") if isinstance(e.stderr, bytes) else (e.stderr or "")
        outcome = classify(rc, stderr, out_dir, names, timed_out)
        first = next((l for l in stderr.splitlines() if "error" in l or "warning" in l or "stopped" in l), "")
        self.results.append((klass, what, outcome, first[:300]))
        if os.path.isdir(out_dir) and out_dir.startswith(self.work):
            shutil.rmtree(out_dir, ignore_errors=True)
        return outcome

    def scenario(self, klass, base, run, key, value, names, extra=()):
        out = os.path.join(self.work, f"run{self.count + 1}")
        args = (["run", base, "--out", out, "--overwrite", "--quiet", "--threads", "1"] if run else ["validate", base])
        return self.run(klass, f"{os.path.basename(base)}: {key} = {value}",
                        args + list(extra) + ["--set", f"{key}={value}"], names, out)


def value_probes(pr, base, run, specimen=None):
    with open(base, "rb") as f:
        table = tomllib.load(f)
    extra = ()
    if "specimen" in table:
        if not specimen:
            return
        extra = ("--set", f'specimen="{specimen}"')

    def probe(klass, key, value, names):
        # A named stage's keys are named stages.NAME.… in messages, as --set takes them.
        m = re.match(r"^stages\.([0-9]+)\.(.*)$", key)
        stages = table.get("stages", [])
        if m and int(m.group(1)) < len(stages) and isinstance(stages[int(m.group(1))].get("name"), str):
            name = stages[int(m.group(1))]["name"]
            names = names + [n.replace(f"stages.{m.group(1)}.", f"stages.{name}.", 1) for n in names]
        pr.scenario(klass, base, run, key, value, names, extra)

    for key, value in leaves(table):
        last = key.rsplit(".", 1)[-1]
        if last in ("type", "name") or (extra and key == "specimen"):
            continue
        if last in OUTPUT_NAME_KEYS and isinstance(value, str):
            classes = OUTPUT_NAME_VALUES
        elif last in INPUT_PATH_KEYS and isinstance(value, str):
            classes = INPUT_PATH_VALUES
        elif isinstance(value, bool):
            classes = {"wrong type": ["1", '"yes"']}
        elif isinstance(value, (int, float)) or (isinstance(value, str) and re.match(r"^[-+0-9.eE]+\s*\S+$", value)):
            classes = NUMERIC_VALUES
        elif isinstance(value, str):
            classes = STRING_VALUES
        elif isinstance(value, list):
            classes = {"wrong type": ["5", '"abc"', "[]", "[nan, 0, 0]", "[1e300, 0, 0]"]}
        else:
            continue
        for klass, values in classes.items():
            for v in values:
                probe(klass, key, v, [key])
    # A misspelt key in each table: the unknown key named, with a suggestion where one is near.
    tables = {k.rsplit(".", 1)[0] for k, _ in leaves(table) if "." in k}
    for t in sorted(tables):
        probe("unknown or misspelt key", f"{t}.no_such_key", "1", [f"{t}.no_such_key"])
    for key, _ in list(leaves(table))[:8]:
        if key.rsplit(".", 1)[-1] in ("type", "name"):
            continue
        typo = key + "s"
        probe("unknown or misspelt key", typo, "1", [typo])


def malformed_probes(pr):
    for i, text in enumerate(MALFORMED_TOML):
        path = os.path.join(pr.work, f"malformed{i}.toml")
        with open(path, "w", errors="replace") as f:
            f.write(text)
        pr.run("malformed TOML", repr(text[:40]), ["validate", path], [path])


def command_line_probes(pr, base):
    out = os.path.join(pr.work, "cli")
    for threads in ("0", "-1", "100000", "abc", "1e3"):
        pr.run("bad command line", f"--threads {threads}", ["run", base, "--out", out, "--overwrite", "--quiet",
                                                            "--threads", threads], ["--threads", threads])
    for s in ("foo", "=1", "a.b=", "stages.99.steps=1", "stages.no-such-stage.steps=1", "seed=[1"):
        pr.run("bad command line", f"--set {s}", ["validate", base, "--set", s],
               [s.split("=")[0], s.split(".")[0], "--set"])
    pr.run("bad command line", "unknown option", ["run", base, "--no-such-option"], ["--no-such-option"])
    pr.run("bad command line", "no scenario", ["run", "/no/such/scenario.toml"], ["/no/such/scenario.toml"])
    pr.run("bad command line", "scenario is a folder", ["run", pr.work], [pr.work])


def filesystem_probes(pr, base):
    a_file = os.path.join(pr.work, "a-file")
    open(a_file, "w").write("x")
    for what, out in (("--out is a file", a_file), ("--out below a file", os.path.join(a_file, "sub")),
                      ("--out empty", "")):
        pr.run("filesystem", what, ["run", base, "--out", out, "--overwrite", "--quiet", "--threads", "1"],
               [out or "--out", "--out"], out_dir=os.path.join(pr.work, "never"))
    pr.run("filesystem", "--resume is a folder", ["run", base, "--out", os.path.join(pr.work, "r1"), "--quiet",
                                                  "--resume", pr.work], [pr.work])
    pr.run("filesystem", "--resume missing", ["run", base, "--out", os.path.join(pr.work, "r2"), "--quiet",
                                              "--resume", "/no/such.ckpt"], ["/no/such.ckpt"])
    pr.run("filesystem", "--resume not a checkpoint", ["run", base, "--out", os.path.join(pr.work, "r3"), "--quiet",
                                                       "--resume", a_file], [a_file])


def checkpoint_probes(pr, base, count, rng):
    """Truncated and bit-flipped copies of a real checkpoint, resumed."""
    out = os.path.join(pr.work, "ckpt-source")
    subprocess.run([pr.dembreak, "run", base, "--out", out, "--overwrite", "--quiet", "--threads", "1",
                    "--set", "output.checkpoint_interval=200", "--set", "output.keep_checkpoints=true"],
                   capture_output=True, timeout=120)
    ckpts = sorted(f for f in os.listdir(out) if f.endswith(".ckpt")) if os.path.isdir(out) else []
    if not ckpts:
        pr.results.append(("mutated checkpoint", "no checkpoint written by the base run", "error", ""))
        return
    data = open(os.path.join(out, ckpts[len(ckpts) // 2]), "rb").read()
    for i in range(count):
        b = bytearray(data)
        if i % 3 == 0:
            b = b[:rng.randrange(len(b))]
            what = f"truncated to {len(b)} bytes"
        else:
            for _ in range(1 + i % 4):
                b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
            what = f"{1 + i % 4} bit(s) flipped"
        path = os.path.join(pr.work, f"mutant{i}.ckpt")
        open(path, "wb").write(bytes(b))
        pr.run("mutated checkpoint", what, ["run", base, "--out", os.path.join(pr.work, f"m{i}"), "--quiet",
                                            "--threads", "1", "--resume", path], [path])


def markdown(results):
    by_class = defaultdict(Counter)
    for klass, _, outcome, _ in results:
        by_class[klass][outcome] += 1
    cols = [o for o in ORDER if any(c[o] for c in by_class.values())]
    lines = ["| input class | probes | " + " | ".join(cols) + " |", "|---|---|" + "---|" * len(cols)]
    total = Counter()
    for klass, c in by_class.items():
        total.update(c)
        lines.append(f"| {klass} | {sum(c.values())} | " + " | ".join(str(c[o]) for o in cols) + " |")
    lines.append(f"| **all** | **{sum(total.values())}** | " + " | ".join(f"**{total[o]}**" for o in cols) + " |")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dembreak")
    ap.add_argument("scenarios", help="folder of the regression scenarios (tests/regression/scenarios)")
    ap.add_argument("--specimen", help="checkpoint for the validated scenarios that start from a specimen")
    ap.add_argument("--work", help="scratch folder (default: a temporary one)")
    ap.add_argument("--quick", action="store_true", help="two run scenarios and two validated, 12 mutants")
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--markdown", help="write the table of outcomes per input class here")
    ap.add_argument("--list", help="write every probe and its outcome here (TSV)")
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="dembreak-probe-")
    os.makedirs(work, exist_ok=True)
    pr = Prober(os.path.realpath(a.dembreak), os.path.realpath(work), a.timeout)
    rng = random.Random(2024)
    runs, validates = (QUICK_RUN, QUICK_VALIDATE) if a.quick else (RUN_BASES, VALIDATE_BASES)
    for b in runs:
        value_probes(pr, os.path.join(a.scenarios, b), True)
    for b in validates:
        value_probes(pr, os.path.join(a.scenarios, b), False, a.specimen and os.path.realpath(a.specimen))
    small = os.path.join(a.scenarios, "small.toml")
    malformed_probes(pr)
    command_line_probes(pr, small)
    filesystem_probes(pr, small)
    checkpoint_probes(pr, small, 12 if a.quick else 60, rng)
    table = markdown(pr.results)
    print(table)
    if a.markdown:
        open(a.markdown, "w").write(table)
    if a.list:
        with open(a.list, "w") as f:
            f.write("class\tprobe\toutcome\tmessage\n")
            for r in pr.results:
                f.write("\t".join(x.replace("\t", " ").replace("\n", " ") for x in r) + "\n")
    defects = [r for r in pr.results if r[2] in DEFECTS]
    for klass, what, outcome, msg in defects:
        print(f"DEFECT [{klass}] {what}: {outcome}: {msg}", file=sys.stderr)
    if not a.work:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if defects else 0


if __name__ == "__main__":
    sys.exit(main())
