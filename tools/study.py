#!/usr/bin/env python3
"""The whole study from one command (`make study`): every figure of the study regenerated with the
repository's scenarios and `dembreak`, and study-report.md, each figure beside a table of the study's
numbers (tools/study_numbers.toml) and ours (the runs' summary.json and CSVs).

  study.py [--scale full|quick] [--out DIR] [--dembreak PATH] [--threads N] [--steps a,b,...] [--report-only]

Steps, each into its own folder under DIR (default out/study, out/study-quick):
  psd        Fig. 2   examples/castlegate-psd.toml (quick: its 3 × 3 × 2 cm cut)
  specimen            the specimen of seed 2024: full, the sweep's own genesis run (shared by the Kirsch
                      test, the base case and the sweep); quick, examples/quick-specimen.toml (for the
                      quick Kirsch test; quick-breakout.toml generates its own and takes none)
  kirsch     Fig. 4   examples/verify-kirsch.toml (quick: tests/regression/scenarios/quick-kirsch.toml)
  risnes     Fig. 5   examples/verify-risnes.toml (quick: …/quick-risnes.toml)
  triaxial   Fig. 3   examples/castlegate-triaxial.toml (quick: …/quick-triaxial.toml at 0, 5, 10 MPa)
  base-control, base  Figs. 6–7: the sweep's base case 50/30/20 MPa, seed 2024, and its control run,
                      run by the sweep's own commands into the sweep's folders, so the sweep reuses them
  sweep      Figs. 8–10  `dembreak sweep` of examples/castlegate-sweep.toml (quick: examples/quick-sweep.toml)
  hole-sweep          the laboratory trends of the hole's size: `dembreak sweep` of
                      examples/castlegate-hole-sweep.toml (quick: examples/quick-hole-sweep.toml)

A step whose folder holds its run finished (summary.json complete, its figures present, and the
scenario.resolved.toml its command resolves to now) is skipped; a run stopped part-way resumes from
its newest checkpoint with --resume, as `dembreak sweep` does (docs/user-guide.md, "Sweeps"); any
other folder is emptied and the run starts afresh. SIGINT or SIGTERM is passed on to the running
`dembreak` (which writes interrupted.ckpt) and the study stops; the same command continues it. The
report is written at the end from the folders as they are, also when some step is missing.
Every number of "ours" in the report is read from a run's files; computed here are only means,
spreads, ranks and a slope of them, and the closed forms of the study's own numbers (its Mohr–Coulomb
envelope, Kirsch at the wall).
"""
import argparse
import csv
import json
import math
import os
import pathlib
import shlex
import shutil
import signal
import statistics
import subprocess
import sys
import time
import tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "tests" / "regression" / "scenarios"
SWEEP_FIGURES = ["lr_vs_stress_ratio.png", "bonds_vs_stress_difference.png", "crushed_vs_mean_stress.png",
                 "width_vs_stress.png"]
HOLE_SWEEP_FIGURES = ["lr_vs_hole_radius.png", "metrics_vs_hole.png"]
BREAKOUT_FIGURES = ["breakout_section.png", "bond_density.png", "delta_porosity.png", "history.png"]


class Step:
    """One `dembreak run` (kind "run") or one `dembreak sweep` (kind "sweep", with its runs {folder: argv})."""

    def __init__(self, name, folder, argv, figures=(), summary_key=None, files=(), figure_of="", runs=None):
        self.name, self.folder, self.argv = name, pathlib.Path(folder), list(argv)
        self.kind = "sweep" if argv[1] == "sweep" else "run"
        self.figures, self.summary_key, self.files = list(figures), summary_key, list(files)
        self.figure_of = figure_of
        self.runs = runs or {}


def run_command(dembreak, scenario, out, threads, sets=()):
    argv = [dembreak, "run", str(scenario), "--out", str(out), "--quiet", "--threads", str(threads)]
    for s in sets:
        argv += ["--set", s]
    return argv


def sets_of(argv):
    return [argv[i + 1] for i, w in enumerate(argv) if w == "--set"]


def value_of(argv, flag):
    return argv[argv.index(flag) + 1] if flag in argv else None


def set_value(argv, key):
    for s in sets_of(argv):
        if s.startswith(key + "="):
            return s[len(key) + 1:]
    return None


class Study:
    def __init__(self, args):
        self.args = args
        self.quick = args.scale == "quick"
        self.out = pathlib.Path(args.out or ("out/study-quick" if self.quick else "out/study")).resolve()
        self.dembreak = str(pathlib.Path(args.dembreak).resolve())
        self.numbers = tomllib.loads((ROOT / "tools" / "study_numbers.toml").read_text())
        self.sweep_file = ROOT / "examples" / ("quick-sweep.toml" if self.quick else "castlegate-sweep.toml")
        self.sweep_dir = self.out / "sweep"
        self.hole_sweep_file = ROOT / "examples" / ("quick-hole-sweep.toml" if self.quick else
                                                    "castlegate-hole-sweep.toml")
        self.hole_sweep_dir = self.out / "hole-sweep"
        self.child = None
        self.stop_signal = None
        self.resolved_cache = {}

    # --- the steps -------------------------------------------------------------------------------------------

    def sweep_commands(self, sweep_file, sweep_dir, threads):
        """A sweep's runs, as `dembreak sweep --print-commands` gives them (absolute paths, --threads of
        --threads-per-job): {folder: argv}."""
        proc = subprocess.run([self.dembreak, "sweep", str(sweep_file), "--out", str(sweep_dir),
                               "--threads-per-job", str(threads), "--print-commands"],
                              capture_output=True, text=True)
        if proc.returncode != 0:
            sys.exit(f"study: dembreak sweep {sweep_file.name} --print-commands failed:\n{proc.stderr}")
        runs = {}
        for line in proc.stdout.splitlines():
            if line.strip():
                argv = [w for w in shlex.split(line) if w != "--overwrite"]
                runs[pathlib.Path(value_of(argv, "--out"))] = argv
        return runs

    def base_case_folder(self, runs):
        b = self.numbers["base"]
        name = f"sigmaH-{b['sigma_H_MPa']:g}MPa_sigmav-{b['sigma_v_MPa']:g}MPa_sigmah-{b['sigma_h_MPa']:g}MPa_seed-2024"
        folder = self.sweep_dir / "cases" / name
        if folder not in runs:
            sys.exit(f"study: {self.sweep_file} has no case {name} (the base case)")
        return folder

    def steps(self):
        d, t, out = self.dembreak, self.args.threads, self.out
        runs = self.sweep_commands(self.sweep_file, self.sweep_dir, t)
        case = self.base_case_folder(runs)
        control = pathlib.Path(set_value(runs[case], "stages.breakout.control"))
        specimen = set_value(runs[case], "specimen")
        steps = []
        if self.quick:
            steps.append(Step("psd", out / "psd",
                              run_command(d, ROOT / "examples" / "castlegate-psd.toml", out / "psd", t,
                                          ['domain.hi=["3 cm", "3 cm", "2 cm"]']),
                              ["psd.png"], "specimen", figure_of="Fig. 2"))
            steps.append(Step("specimen", out / "specimen",
                              run_command(d, ROOT / "examples" / "quick-specimen.toml", out / "specimen", t),
                              ["psd.png"], "specimen", ["specimen.ckpt"]))
            steps.append(Step("kirsch", out / "kirsch",
                              run_command(d, SCENARIOS / "quick-kirsch.toml", out / "kirsch", t,
                                          [f"specimen={out / 'specimen' / 'specimen.ckpt'}"]),
                              ["wall_stress.png"], figure_of="Fig. 4"))
            steps.append(Step("risnes", out / "risnes",
                              run_command(d, SCENARIOS / "quick-risnes.toml", out / "risnes", t),
                              ["radial_profile.png"], figure_of="Fig. 5"))
            steps.append(Step("triaxial", out / "triaxial",
                              run_command(d, SCENARIOS / "quick-triaxial.toml", out / "triaxial", t,
                                          ['stages.triaxial.confining_stresses=["0 MPa", "5 MPa", "10 MPa"]']),
                              ["triaxial.png"], "triaxial", figure_of="Fig. 3"))
        else:
            steps.append(Step("psd", out / "psd",
                              run_command(d, ROOT / "examples" / "castlegate-psd.toml", out / "psd", t),
                              ["psd.png"], "specimen", figure_of="Fig. 2"))
            genesis = pathlib.Path(specimen).parent
            steps.append(Step("specimen", genesis, runs[genesis], [], "specimen", ["specimen.ckpt"]))
            steps.append(Step("kirsch", out / "kirsch",
                              run_command(d, ROOT / "examples" / "verify-kirsch.toml", out / "kirsch", t,
                                          [f"specimen={specimen}"]),
                              ["wall_stress.png", "rings.png"], figure_of="Fig. 4"))
            steps.append(Step("risnes", out / "risnes",
                              run_command(d, ROOT / "examples" / "verify-risnes.toml", out / "risnes", t),
                              ["radial_profile.png"], figure_of="Fig. 5"))
            steps.append(Step("triaxial", out / "triaxial",
                              run_command(d, ROOT / "examples" / "castlegate-triaxial.toml", out / "triaxial", t),
                              ["triaxial.png"], "triaxial", figure_of="Fig. 3"))
        steps.append(Step("base-control", control, runs[control], [], "breakout"))
        steps.append(Step("base", case, runs[case], BREAKOUT_FIGURES, "breakout", figure_of="Figs. 6–7"))
        jobs = max(1, self.args.threads)
        steps.append(Step("sweep", self.sweep_dir,
                          [d, "sweep", str(self.sweep_file), "--out", str(self.sweep_dir), "--jobs", str(jobs),
                           "--threads-per-job", "1", "--quiet"],
                          ["figures/" + f for f in SWEEP_FIGURES], figure_of="Figs. 8–10", runs=runs))
        steps.append(Step("hole-sweep", self.hole_sweep_dir,
                          [d, "sweep", str(self.hole_sweep_file), "--out", str(self.hole_sweep_dir), "--jobs",
                           str(jobs), "--threads-per-job", "1", "--quiet"],
                          ["figures/" + f for f in HOLE_SWEEP_FIGURES], figure_of="laboratory trends",
                          runs=self.sweep_commands(self.hole_sweep_file, self.hole_sweep_dir, t)))
        return steps

    # --- folder state ----------------------------------------------------------------------------------------

    def resolved(self, argv):
        """The scenario.resolved.toml the run's command gives now (`dembreak validate --resolved`), or None
        while it cannot be resolved (an input that an earlier step writes is missing)."""
        key = tuple(argv)
        if key not in self.resolved_cache:
            cmd = [self.dembreak, "validate", argv[2], "--resolved"]
            for s in sets_of(argv):
                cmd += ["--set", s]
            proc = subprocess.run(cmd, capture_output=True, text=True)
            self.resolved_cache[key] = proc.stdout if proc.returncode == 0 else None
        return self.resolved_cache[key]

    def current(self, step, argv=None):
        argv = argv or step.argv
        try:
            written = (pathlib.Path(value_of(argv, "--out")) / "scenario.resolved.toml").read_text()
        except OSError:
            return False
        now = self.resolved(argv)
        if now is None:
            return False
        # The file is the resolved table under one comment line (src/app/Scenario.cpp, resolved_scenario_text).
        if written.startswith("#"):
            written = written.split("\n", 1)[1] if "\n" in written else ""
        return written.rstrip("\n") == now.rstrip("\n")

    @staticmethod
    def summary(folder):
        try:
            s = json.loads((pathlib.Path(folder) / "summary.json").read_text())
        except (OSError, ValueError):
            return None
        return s if isinstance(s, dict) else None

    def run_complete(self, folder, summary_key, files=(), figures=()):
        s = self.summary(folder)
        if s is None or (summary_key and not isinstance(s.get(summary_key), dict)):
            return False
        return all((pathlib.Path(folder) / f).is_file() for f in [*files, *figures])

    def complete(self, step):
        if step.kind == "run":
            return self.current(step) and self.run_complete(step.folder, step.summary_key, step.files, step.figures)
        # A sweep: every one of its runs current and finished, sweep.csv newer than their summaries,
        # and its figures.
        table = step.folder / "sweep.csv"
        if not table.is_file() or not all((step.folder / f).is_file() for f in step.figures):
            return False
        for folder, argv in step.runs.items():
            if not self.sweep_run_finished(folder, argv):
                return False
            if folder.parent.name == "cases" and (folder / "summary.json").stat().st_mtime > table.stat().st_mtime:
                return False
        return True

    def sweep_run_finished(self, folder, argv):
        """A run of the sweep finished and current: its summary (with `breakout`, or a specimen for a genesis)."""
        key = None if folder.parent.name == "genesis" else "breakout"
        return self.current(None, argv) and self.run_complete(folder, key, ["specimen.ckpt"] if key is None else [])

    # --- running ---------------------------------------------------------------------------------------------

    def record_path(self, step):
        return self.out / "steps" / f"{step.name}.json"

    def record(self, step):
        try:
            return json.loads(self.record_path(step).read_text())
        except (OSError, ValueError):
            return {}

    def on_signal(self, signum, _frame):
        if self.stop_signal is None:
            self.stop_signal = signum
        if self.child is not None and self.child.poll() is None:
            try:
                os.killpg(self.child.pid, signum)
            except ProcessLookupError:
                pass

    def execute(self, step):
        if self.complete(step):
            print(f"study: {step.name}: done before", flush=True)
            rec = self.record(step)
            rec["last"] = "done before"
            self.write_record(step, rec)
            return 0
        argv = list(step.argv)
        rec = self.record(step)
        how = "fresh"
        if step.kind == "run":
            checkpoints = [step.folder / n for n in ("interrupted.ckpt", "checkpoint.ckpt")
                           if (step.folder / n).is_file()]
            if self.current(step) and checkpoints:
                newest = max(checkpoints, key=lambda f: f.stat().st_mtime)
                argv += ["--resume", str(newest)]
                how = f"resumed from {newest.name}"
            else:
                # Another run's outputs, or a start that left no checkpoint: afresh in an empty folder.
                shutil.rmtree(step.folder, ignore_errors=True)
                step.folder.mkdir(parents=True)
                argv.append("--overwrite")
                rec = {}
        else:
            step.folder.mkdir(parents=True, exist_ok=True)
            how = "sweep"  # it resumes its own runs and skips the finished ones
        if step.kind == "run" and how == "fresh":
            rec = {}
        print(f"study: {step.name}: running ({how}) into {step.folder}", flush=True)
        log = (step.folder / "stderr.log") if step.kind == "run" else (self.out / "steps" / f"{step.name}.stderr.log")
        log.parent.mkdir(parents=True, exist_ok=True)
        start = time.monotonic()
        interval = self.args.progress_interval
        finished_before = self.sweep_finished(step.runs) if step.kind == "sweep" and interval > 0 else 0
        with open(log, "a") as err:
            self.child = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=err, start_new_session=True)
            while True:
                try:
                    rc = self.child.wait(timeout=interval if interval > 0 else None)
                    break
                except subprocess.TimeoutExpired:
                    print(self.progress_line(step, time.monotonic() - start, finished_before), flush=True)
                except InterruptedError:
                    continue
        self.child = None
        seconds = time.monotonic() - start
        rec.setdefault("processes", []).append({"command": argv, "how": how, "seconds": seconds, "exit_code": rc,
                                                "threads": self.args.threads})
        rec["wall_clock_s"] = sum(p["seconds"] for p in rec["processes"])
        rec["last"] = how if rc == 0 else f"exit {rc}"
        self.write_record(step, rec)
        if step.kind == "run" and self.sweep_dir in step.folder.parents:
            self.write_case_record(step, rec)
        if rc != 0 and self.stop_signal is not None:
            print(f"study: {step.name}: stopped by signal {self.stop_signal} after {seconds:.0f} s (exit {rc}); "
                  "the same command resumes it", flush=True)
        elif rc != 0:
            tail = log.read_text(errors="replace").strip().splitlines()[-5:] if log.exists() else []
            print(f"study: {step.name}: exit {rc} after {seconds:.0f} s; the end of {log}:\n  " + "\n  ".join(tail),
                  flush=True)
        else:
            print(f"study: {step.name}: finished in {seconds:.0f} s", flush=True)
        return rc

    def sweep_finished(self, runs):
        """How many of a sweep's runs are finished and current."""
        return sum(self.sweep_run_finished(folder, argv) for folder, argv in runs.items())

    def progress_line(self, step, elapsed, finished_before):
        """A line for a step still running after --progress-interval: a run's stages finished so far (its
        timing.json), or a sweep's runs finished and an ETA at this invocation's rate."""
        if step.kind == "sweep":
            runs = step.runs
            done = self.sweep_finished(runs)
            here, left = done - finished_before, len(runs) - done
            eta = duration(elapsed / here * left) if here > 0 else "? (no run finished yet in this invocation)"
            return (f"study: {step.name}: {done} of {len(runs)} runs finished ({here} in this invocation), "
                    f"{duration(elapsed)} elapsed, ETA {eta}")
        try:
            stages = [t["name"] for t in json.loads((step.folder / "timing.json").read_text())]
        except (OSError, ValueError, KeyError, TypeError):
            stages = []
        after = f"stages finished: {len(stages)}, the last {stages[-1]}" if stages else "no stage finished yet"
        return f"study: {step.name}: running, {duration(elapsed)} elapsed, {after}"

    @staticmethod
    def write_case_record(step, rec):
        """A run of the sweep made here: its case.json as the sweep keeps it (src/sweep/SweepRuns.cpp), so
        that sweep.csv counts the wall-clock of all its processes and a sweep that resumes it adds its own."""
        procs = rec["processes"]
        kind = {"genesis": "genesis", "controls": "control", "cases": "case"}[step.folder.parent.name]
        case = {"kind": kind, "name": step.folder.name, "command": procs[-1]["command"], "exit_code": procs[-1]["exit_code"],
                "wall_clock_s": rec["wall_clock_s"], "earlier_wall_clock_s": rec["wall_clock_s"] - procs[-1]["seconds"],
                "resumed": sum(p["how"].startswith("resumed") for p in procs), "run_by": "tools/study.py"}
        if procs[-1]["how"].startswith("resumed from "):
            case["resumed_from"] = procs[-1]["how"][len("resumed from "):]
        tmp = step.folder / "case.json.tmp"
        tmp.write_text(json.dumps(case, indent=1) + "\n")
        tmp.replace(step.folder / "case.json")

    def write_record(self, step, rec):
        p = self.record_path(step)
        p.parent.mkdir(parents=True, exist_ok=True)
        tmp = p.with_suffix(".tmp")
        tmp.write_text(json.dumps(rec, indent=1) + "\n")
        tmp.replace(p)


# --- reading the runs ------------------------------------------------------------------------------------------


def duration(seconds):
    """`1 h 05 min`, `12 min`, `40 s`."""
    seconds = int(round(seconds))
    if seconds >= 3600:
        return f"{seconds // 3600} h {seconds % 3600 // 60:02d} min"
    return f"{seconds // 60} min" if seconds >= 60 else f"{seconds} s"


def num(v, d=1):
    return "–" if v is None else f"{v:,.{d}f}"


def mean_sd(values, d=1, scale=1.0):
    vals = [v * scale for v in values if v is not None]
    if not vals:
        return "–"
    if len(vals) == 1:
        return f"{vals[0]:,.{d}f}"
    return f"{statistics.mean(vals):,.{d}f} ± {statistics.stdev(vals):,.{d}f}"


def read_csv(path):
    try:
        with open(path) as f:
            return list(csv.DictReader(f))
    except OSError:
        return []


def stage(summary, **match):
    for st in summary.get("stages", []):
        if all(st.get(k) == v for k, v in match.items()):
            return st
    return None


def timing_seconds(folder):
    try:
        return sum(s["seconds"] for s in json.loads((pathlib.Path(folder) / "timing.json").read_text()))
    except (OSError, ValueError, KeyError, TypeError):
        return None


def spearman(xs, ys):
    """Spearman's rank correlation (average ranks for ties)."""
    def ranks(v):
        order = sorted(range(len(v)), key=lambda i: v[i])
        r = [0.0] * len(v)
        i = 0
        while i < len(order):
            j = i
            while j + 1 < len(order) and v[order[j + 1]] == v[order[i]]:
                j += 1
            for k in range(i, j + 1):
                r[order[k]] = (i + j) / 2 + 1
            i = j + 1
        return r
    if len(xs) < 3:
        return None
    rx, ry = ranks(xs), ranks(ys)
    mx, my = statistics.mean(rx), statistics.mean(ry)
    den = math.sqrt(sum((a - mx) ** 2 for a in rx) * sum((b - my) ** 2 for b in ry))
    return None if den == 0 else sum((a - mx) * (b - my) for a, b in zip(rx, ry)) / den


# --- the report ------------------------------------------------------------------------------------------------


class Report:
    def __init__(self, study, steps, elapsed):
        self.s, self.steps, self.elapsed = study, {st.name: st for st in steps}, elapsed
        self.n = study.numbers
        self.lines = []
        self.figdir = study.out / "figures"
        self.sweep_groups = {}  # the far-field sweep's rows by (σH, σv, σh) in MPa
        self.hole_groups = {}   # the hole sweep's rows by (a, W, H) in mm (H None where it is not swept)

    def w(self, *lines):
        self.lines.extend(lines)

    def figure(self, step, name, caption):
        src = self.steps[step].folder / name
        if not src.is_file():
            self.w(f"*{caption}: not produced (step `{step}` has not finished).*", "")
            return
        self.figdir.mkdir(parents=True, exist_ok=True)
        dst = self.figdir / f"{step}-{pathlib.Path(name).name}"
        shutil.copyfile(src, dst)
        self.w(f"![{caption}](figures/{dst.name})", "", f"*{caption}* (`{self.rel(src)}`)", "")

    def rel(self, p):
        try:
            return str(pathlib.Path(p).relative_to(self.s.out))
        except ValueError:
            return str(p)

    def table(self, header, rows):
        self.w("| " + " | ".join(header) + " |", "|" + "---|" * len(header))
        for r in rows:
            self.w("| " + " | ".join(str(c) for c in r) + " |")
        self.w("")

    def missing(self, step):
        self.w(f"Step `{step}` has not finished: no numbers yet.", "")

    # The study's mean grain: ⟨V⟩ = (1 − n) V / N, r_eq = (3⟨V⟩/4π)^(1/3).
    def study_grain(self):
        sp = self.n["specimen"]
        v = (1 - sp["porosity"]) * sp["width_m"] * sp["height_m"] * sp["thickness_m"] / sp["particles"]
        return v, 2 * (3 * v / (4 * math.pi)) ** (1 / 3)

    def write(self):
        s, quick = self.s, self.s.quick
        self.w("# The study, regenerated" + (" — QUICK SCALE" if quick else ""), "")
        self.w(f"Every figure of *{self.n['study']}* (the study), regenerated by `tools/study.py "
               f"--scale {s.args.scale}` with the repository's scenarios, beside a table of the numbers the study "
               "states (`tools/study_numbers.toml`) and ours, read from the runs' `summary.json` and CSVs.", "")
        if quick:
            self.w("**This report is at the quick scale, not the study's.** The specimens are cut to a few thousand "
                   "grains (the same grains, micro-parameters and procedure): the breakout slab is 6 × 6 × 1 cm "
                   "with a 6 mm hole (the study: 18 × 18 × 2 cm, 12.5 mm), the Kirsch specimen 3 × 3 × 2 cm with a "
                   "4 mm hole, the Risnes cylinder 30 mm (80 mm) with a 4 mm (8 mm) hole, the triaxial prism "
                   "1.2 × 1.2 × 2.4 cm at a high strain rate and short cycling caps, and the far-field sweep runs "
                   "one seed. Counts (grains, bonds, crushed grains) scale with the specimen; lengths with the hole "
                   "(compare L/r). The numbers check the pipeline and show the trends at small scale; they are "
                   "not the study's results. `make study` runs the full scale.", "")
        revs = sorted({(self.s.summary(st.folder) or {}).get("build", {}).get("git_revision", "?")
                       for st in self.steps.values() if st.kind == "run" and self.s.summary(st.folder)})
        self.w(f"dembreak revision(s) of the runs: {', '.join(revs) or '–'}; output folder `{s.out.name}/`; "
               f"{s.args.threads} thread(s).", "")
        self.timing()
        self.psd()
        self.triaxial()
        self.kirsch()
        self.risnes()
        self.base()
        self.sweep()
        self.hole_sweep()
        self.lab_trends()
        text = "\n".join(self.lines).rstrip() + "\n"
        p = s.out / "study-report.md"
        tmp = p.with_suffix(".tmp")
        tmp.write_text(text)
        tmp.replace(p)
        return p

    def timing(self):
        self.w("## Wall-clock", "")
        rows, total = [], 0.0
        for st in self.steps.values():
            rec = self.s.record(st)
            secs = rec.get("wall_clock_s")
            if secs is None and st.kind == "run":
                secs = timing_seconds(st.folder)  # a run the sweep made, not this tool
            procs = rec.get("processes", [])
            how = "; ".join(p["how"] + (f" (stopped, exit {p['exit_code']})" if p["exit_code"] else "")
                            for p in procs) or "–"
            total += secs or 0.0
            done = self.s.complete(st) if st.kind == "sweep" else self.s.run_complete(
                st.folder, st.summary_key, st.files, st.figures)
            rows.append([f"`{st.name}`", st.figure_of or "–", self.rel(st.folder),
                         "finished" if done else "**missing**", how, f"{len(procs)}",
                         num(secs / 60 if secs else None, 1)])
        self.table(["step", "figure", "folder", "state", "how it ran", "processes", "wall-clock (min)"], rows)
        self.w(f"**Total wall-clock: {total / 60:.1f} min** (the steps' processes summed, over every invocation; "
               f"this invocation {self.elapsed / 60:.1f} min). Steps reused from an earlier invocation keep the "
               "time they took then; the base case and its control are runs of the sweep, which does not run "
               "them again.", "")

    # Fig. 2 ----------------------------------------------------------------------------------------------------

    def psd(self):
        sp = self.n["specimen"]
        self.w("## Fig. 2: grain-size curve", "")
        self.w("The study's Castlegate grading (its Fig. 2) is not available in its text; it states 89,538 grains "
               "at porosity 0.34 in its 18 × 18 × 2 cm box, so a mean grain volume (1 − n)V/N, and radii of "
               "0.4–1.3 mm. `examples/castlegate-psd.toml` holds an assumed sieve table chosen to give that "
               "volume" + (" (here on its 3 × 3 × 2 cm cut, as its header describes)" if self.s.quick else "") +
               "; the figure is its specimen's curve against the table.", "")
        self.figure("psd", "psd.png", "Fig. 2: the specimen's cumulative grain-size curve against the table")
        summ = self.s.summary(self.steps["psd"].folder)
        if summ is None:
            return self.missing("psd")
        spec = summ["specimen"]
        sd = spec["size_distribution"]
        v_study, d_study = self.study_grain()
        vol = spec.get("container_volume_m3")
        box = sp["width_m"] * sp["height_m"] * sp["thickness_m"]
        pack = stage(summ, type="pack")
        target = sd.get("target", {})
        rows = [
            ["grains", f"{sp['particles']:,} in {box * 1e6:,.0f} cm³", f"{spec['particles']:,} in {vol * 1e6:,.1f} cm³"
             if vol else f"{spec['particles']:,}"],
            ["the study's count scaled to our box (N × V/V_study)", "–",
             f"{sp['particles'] * vol / box:,.0f}" if vol else "–"],
            ["expected by the pack stage, (1 − n)V/⟨V⟩ of the table; placed", "–",
             f"{pack['size_distribution']['expected_count']:,.0f}; {pack['placed']:,}" if pack else "–"],
            ["porosity (whole box; interior)", f"{sp['porosity']}",
             f"{spec['porosity']:.3f}; {spec['interior_porosity']:.3f}"],
            ["mean grain volume ⟨V⟩ (mm³)", f"{v_study * 1e9:.2f}", f"{sd['mean_particle_volume_m3'] * 1e9:.2f} "
             f"(table {pack['size_distribution']['mean_particle_volume_m3'] * 1e9:.2f})" if pack else "–"],
            ["mean grain diameter 2 r_eq (mm)", f"{d_study * 1e3:.2f}", f"{2 * sd['equivalent_radius_m'] * 1e3:.2f}"],
            ["KS distance to the table, by mass / by number", "–",
             f"{target.get('max_difference_by_mass', float('nan')):.3f} / "
             f"{target.get('max_difference_by_number', float('nan')):.3f}"],
        ]
        self.table(["quantity", "study", "ours"], rows)
        if "specimen" in self.steps and self.s.quick:
            q = self.s.summary(self.steps["specimen"].folder)
            self.figure("specimen", "psd.png", "the quick specimen (radii uniform on 0.4–1.3 mm, the study's Table 1), "
                        "used by the quick Kirsch test")
            if q:
                qs = q["specimen"]
                self.table(["quick specimen (3 × 3 × 2 cm, uniform radii)", "ours"],
                           [["grains", f"{qs['particles']:,}"], ["porosity (whole box; interior)",
                            f"{qs['porosity']:.3f}; {qs['interior_porosity']:.3f}"],
                            ["mean grain volume (mm³)",
                             f"{qs['size_distribution']['mean_particle_volume_m3'] * 1e9:.2f}"]])

    # Fig. 3 ----------------------------------------------------------------------------------------------------

    def triaxial(self):
        tx = self.n["triaxial"]
        self.w("## Fig. 3: triaxial curves and envelope", "")
        if self.s.quick:
            self.w("Quick scale: `tests/regression/scenarios/quick-triaxial.toml`, a 1.2 × 1.2 × 2.4 cm prism of "
                   "about 600 grains at 0, 5 and 10 MPa, short criteria; its numbers check the plumbing and are not "
                   "material properties (`examples/castlegate-triaxial.toml`, 2 × 2 × 4 cm at 0, 5, 10, 20 MPa, "
                   "is the full scale's).", "")
        self.w("The study states the Mohr–Coulomb fit of its DEM peaks (c, φ) and their mean ν, not the curves' "
               "numbers; its peaks below are that envelope, σ1 = C0 + N σ3 with C0 = 2c cos φ/(1 − sin φ), "
               "N = (1 + sin φ)/(1 − sin φ). E50 it does not state.", "")
        self.figure("triaxial", "triaxial.png", "Fig. 3: deviatoric stress and volumetric strain against axial strain")
        summ = self.s.summary(self.steps["triaxial"].folder)
        if summ is None or "triaxial" not in summ:
            return self.missing("triaxial")
        t = summ["triaxial"]
        phi = math.radians(tx["friction_angle_deg"])
        c0 = 2 * tx["cohesion_MPa"] * math.cos(phi) / (1 - math.sin(phi))
        nf = (1 + math.sin(phi)) / (1 - math.sin(phi))
        rows = []
        for p in t["peaks"]:
            s3 = p["sigma3_Pa"] / 1e6
            rows.append([f"{s3:g}", f"{c0 + nf * s3:.1f}", f"{p['peak_sigma1_Pa'] / 1e6:.1f}", "–",
                         f"{p['E50_Pa'] / 1e9:.2f}", f"{p['poisson_bulk_10']:.2f}", p.get("stop", "–")])
        self.table(["σ3 (MPa)", "peak σ1, study (MPa)", "peak σ1, ours (MPa)", "E50, study", "E50, ours (GPa)",
                    "ν (bulk, to 10 % of the peak), ours", "stop"], rows)
        confined = [p["poisson_bulk_10"] for p in t["peaks"] if p["sigma3_Pa"] > 0]
        rows = [["cohesion c (MPa)", f"{tx['cohesion_MPa']}", num(t.get("cohesion_Pa", 0) / 1e6, 2)],
                ["friction angle φ (°)", f"{tx['friction_angle_deg']}", num(t.get("friction_angle_deg"), 1)],
                ["C0 (MPa)", f"{c0:.1f}", num(t.get("uniaxial_strength_Pa", 0) / 1e6, 1)],
                ["ν, mean over the confined tests", f"{tx['poisson_ratio']}",
                 num(statistics.mean(confined), 2) if confined else "–"],
                ["grains in the prism", "–", f"{t['particles']:,}"]]
        self.table(["envelope", "study", "ours"], rows)
        if t.get("warnings"):
            self.w("Warnings of the run: " + "; ".join(t["warnings"]), "")

    # Fig. 4 ----------------------------------------------------------------------------------------------------

    def kirsch(self):
        k = self.n["kirsch"]
        self.w("## Fig. 4: Kirsch", "")
        self.w("The wall of a hole drilled under σH/σv/σh = 40/30/20 MPa with unbreakable bonds and no sliding; DEM "
               "stresses averaged over sectors from a to 1.5a (so σrr is not zero there), beside Kirsch averaged over "
               "the same sectors (`wall_stress.csv`). The study's numbers are those of its text, at the wall.", "")
        if self.s.quick:
            self.w("Quick scale: `tests/regression/scenarios/quick-kirsch.toml` on the quick specimen (3 × 3 × 2 cm, "
                   "4 mm hole, the walls 3.75 a from the axis: the far field is not far). It cannot share the "
                   "breakout slab, which quick-breakout.toml generates inside its own run.", "")
        else:
            self.w("On the specimen of seed 2024 that the base case and the sweep use (the sweep's genesis run).", "")
        self.figure("kirsch", "wall_stress.png", "Fig. 4: σrr, σθθ, σzz at the wall against θ from σH, DEM and Kirsch")
        if not self.s.quick:
            self.figure("kirsch", "rings.png", "θ-averaged rings from the wall outward, DEM and Kirsch")
        folder = self.steps["kirsch"].folder
        summ, rows = self.s.summary(folder), read_csv(folder / "wall_stress.csv")
        if summ is None or not rows:
            return self.missing("kirsch")
        st = stage(summ, file="wall_stress.csv")
        col = lambda key: [float(r[key]) for r in rows]  # noqa: E731
        theta, tt, ta = col("theta_deg"), col("stt_dem_MPa"), col("stt_analytic_MPa")
        zz, za, rr, ra = col("szz_dem_MPa"), col("szz_analytic_MPa"), col("srr_dem_MPa"), col("srr_analytic_MPa")
        i0 = min(range(len(theta)), key=lambda i: min(theta[i], 180 - theta[i]))
        i90 = min(range(len(theta)), key=lambda i: abs(theta[i] - 90))
        nu = k["poisson_ratio"]
        kir0 = 3 * k["sigma_h_MPa"] - k["sigma_H_MPa"]
        kir90 = 3 * k["sigma_H_MPa"] - k["sigma_h_MPa"]
        zmin = k["sigma_v_MPa"] - 2 * nu * (k["sigma_H_MPa"] - k["sigma_h_MPa"])
        zmax = k["sigma_v_MPa"] + 2 * nu * (k["sigma_H_MPa"] - k["sigma_h_MPa"])
        table = [
            ["σrr, mean over θ (MPa)", f"{k['wall_radial_MPa']:g} at the wall", num(statistics.mean(rr)),
             num(statistics.mean(ra))],
            [f"σθθ in the bin nearest 0° ({theta[i0]:g}°) (MPa)", f"{kir0:g}", num(tt[i0]), num(ta[i0])],
            [f"σθθ in the bin nearest 90° ({theta[i90]:g}°) (MPa)", f"{kir90:g}", num(tt[i90]), num(ta[i90])],
            ["σθθ variation, max − min over θ (MPa)", f"≈ {k['tangential_variation_MPa']:g} = 4(σH − σh)",
             num(max(tt) - min(tt)), num(max(ta) - min(ta))],
            ["σzz, mean over θ (MPa)", f"{k['mean_vertical_MPa']:g}", num(statistics.mean(zz)),
             num(statistics.mean(za))],
            ["σzz, min → max over θ (MPa)", f"{zmin:g} → {zmax:g}", f"{min(zz):.1f} → {max(zz):.1f}",
             f"{min(za):.1f} → {max(za):.1f}"],
            ["RMS(σθθ DEM − Kirsch) over the bins (MPa)", "–", num(st["kirsch"]["stt_rms_difference_MPa"], 2), ""],
            ["correlation of σθθ(θ), DEM and Kirsch", "–", num(st["kirsch"]["stt_correlation"], 3), ""],
            ["bonds broken", "none (elastic)", f"{summ['bonds']['broken_tension'] + summ['bonds']['broken_shear']}",
             ""],
        ]
        self.table(["quantity", "study (its text: Kirsch at the wall)", "ours, DEM", "ours, Kirsch over the sectors"],
                   table)

    # Fig. 5 ----------------------------------------------------------------------------------------------------

    def risnes(self):
        r = self.n["risnes"]
        self.w("## Fig. 5: Risnes", "")
        self.w(f"A hollow cylinder (the study: R_i = {r['inner_radius_mm']:g} mm, R_o = {r['outer_radius_mm']:g} mm, "
               f"{r['height_mm']:g} mm high, fixed platens) confined to {r['outer_stress_MPa']:g} MPa and drilled; "
               f"ring stresses against Risnes et al. (1982) with C = {r['cohesion_MPa']} MPa, "
               f"φ = {r['friction_angle_deg']}°, ν = {r['poisson_ratio']}. The study states that σr rises from zero "
               "at the hole to the outer stress, that σθ peaks at the plastic radius R_c, and that stresses and R_c "
               "agree with the closed form; R_c below is the closed form's, computed by the run.", "")
        if self.s.quick:
            self.w("Quick scale: `tests/regression/scenarios/quick-risnes.toml`, R_o = 30 mm, R_i = 4 mm, 8 mm "
                   "high.", "")
        self.figure("risnes", "radial_profile.png", "Fig. 5: σr, σθ, σz against r, DEM and Risnes")
        folder = self.steps["risnes"].folder
        summ, rows = self.s.summary(folder), read_csv(folder / "radial_profile.csv")
        if summ is None or not rows:
            return self.missing("risnes")
        st = stage(summ, file="radial_profile.csv")["risnes"]
        sr = [float(x["sr_dem_MPa"]) for x in rows]
        sra = [float(x["sr_analytic_MPa"]) for x in rows]
        stt = [float(x["st_dem_MPa"]) for x in rows]
        sta = [float(x["st_analytic_MPa"]) for x in rows]
        k = stt.index(max(stt))
        ka = sta.index(max(sta))
        closed = read_csv(folder / st.get("profile_file", "radial_profile_analytic.csv"))
        ring = lambda i: f"{float(rows[i]['r_inner_m']) * 1e3:g}–{float(rows[i]['r_outer_m']) * 1e3:g} mm"  # noqa: E731
        table = [
            ["σr, innermost → outermost ring (MPa)", f"0 → {r['outer_stress_MPa']:g}", f"{sr[0]:.1f} → {sr[-1]:.1f}",
             f"{sra[0]:.1f} → {sra[-1]:.1f}"],
            ["σθ peak (MPa), its ring", "at R_c", f"{stt[k]:.1f}, {ring(k)}", f"{sta[ka]:.1f}, {ring(ka)}"],
            ["plastic radius R_c (mm); the closed form's σθ peak there (MPa)", "–", "",
             f"{st['plastic_radius_m'] * 1e3:.2f}; " + (f"{max(float(x['st_MPa']) for x in closed):.1f}" if closed
                                                          else "–")],
            ["max \\|DEM − Risnes\\|/Risnes of σr, σθ beyond 2 R_i", "–",
             f"{st['max_relative_difference_beyond_2Ri']:.3f}", ""],
            ["bonds broken (tension / shear)", "–",
             f"{summ['bonds']['broken_tension']} / {summ['bonds']['broken_shear']}", ""],
        ]
        self.table(["quantity", "study", "ours, DEM", "ours, Risnes over the rings"], table)

    # Figs. 6–7 -------------------------------------------------------------------------------------------------

    def base(self):
        b = self.n["base"]
        self.w("## Figs. 6–7: the base case", "")
        self.w(f"σH/σv/σh = {b['sigma_H_MPa']:g}/{b['sigma_v_MPa']:g}/{b['sigma_h_MPa']:g} MPa, seed 2024, analysed "
               "against its control run (no crushing, no bond failure; its largest Δφ in the window sets the band "
               "threshold, docs/model.md §9 step 2). It is the sweep's case of these stresses: "
               + ("`examples/quick-breakout.toml`, genesis included." if self.s.quick else
                  "`examples/castlegate-breakout.toml` on the seed-2024 specimen."), "")
        for name, cap in zip(BREAKOUT_FIGURES, ["Fig. 6: cross-section at mid-height",
                                                 "Fig. 7: broken-bond density along the band",
                                                 "compaction Δφ of the 1 mm cells, the band outlined",
                                                 "wall stresses, R_unb and damage against the step"]):
            self.figure("base", name, cap)
        folder = self.steps["base"].folder
        summ = self.s.summary(folder)
        if summ is None or "breakout" not in summ:
            return self.missing("base")
        o = summ["breakout"]
        ctrl = (self.s.summary(self.steps["base-control"].folder) or {}).get("breakout", {})
        n_p = summ["particles"] + o.get("particles_deleted", 0)
        d_mean = 2 * summ["specimen"]["size_distribution"]["equivalent_radius_m"]
        _, d_study = self.study_grain()
        bd = read_csv(folder / "bond_density.csv")
        trend = "–"
        if len(bd) >= 2:
            xs, ys = [float(x["s_mm"]) for x in bd], [float(x["density_per_m"]) for x in bd]
            mx, my = statistics.mean(xs), statistics.mean(ys)
            slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
            trend = (f"{'falls' if slope < 0 else 'does not fall'}: {ys[0]:,.0f} /m in the first bin, "
                     f"{ys[-1]:,.0f} /m in the last; slope {slope * 1e3:,.0f} /m per m")
        found = o.get("band_found")
        widths = found and bool(o.get("width_stations"))  # a band too short for a station has no width
        # The y walls (σh) from the axis midway between them (the breakout stage's default axis).
        ys = [w["position_m"][1] for name, w in summ["walls"].items() if name in ("ymin", "ymax")]
        wall_r = (max(ys) - min(ys)) / 2 / o["analysis"]["hole_radius_m"] if len(ys) == 2 else float("nan")
        crushed_before = o["whole_run"]["crushed"] - o["crushed_total"]
        rows = [
            ["grains in P", f"{self.n['specimen']['particles']:,}", f"{n_p:,}"],
            ["hole radius r (mm)", f"{b['hole_radius_mm']:g}", f"{o['analysis']['hole_radius_m'] * 1e3:g}"],
            ["lateral walls along σh from the hole axis, in r",
             f"{self.n['specimen']['height_m'] / 2 / (b['hole_radius_mm'] / 1e3):.1f}", f"{wall_r:.1f}"],
            ["a band along σh found (§9 porosity rule)", "yes", "yes" if found else f"no ({o.get('band_reason', '')})"],
            ["length L from the hole centre (mm)", f"{b['length_mm']:g}", num(o["length_m"] * 1e3) if found else "–"],
            ["L/r", f"{b['length_over_radius']}", num(o["length_over_radius"], 2) if found else "–"],
            ["width, mean ± sd of the stations (mm)", f"{b['width_mm']:g} ± {b['width_spread_mm']:g}",
             f"{o['width_mean_m'] * 1e3:.1f} ± {o['width_sd_m'] * 1e3:.1f}" if widths else "–"],
            ["width in mean grain diameters", f"{b['width_mm'] / (d_study * 1e3):.1f} (d̄ = {d_study * 1e3:.2f} mm)",
             f"{o['width_mean_m'] / d_mean:.1f} (d̄ = {d_mean * 1e3:.2f} mm)" if widths else "–"],
            ["bonds broken after P, tension + shear", f"{b['broken_bonds']}",
             f"{o['broken_bonds_tension'] + o['broken_bonds_shear']} ({o['broken_bonds_tension']} + "
             f"{o['broken_bonds_shear']})"],
            ["grains crushed in the band (study's count × N/89,538)",
             f"{b['crushed_in_band']:,} ({b['crushed_in_band'] * n_p / self.n['specimen']['particles']:,.0f})",
             f"{o['crushed_in_band']:,}" if found else "–"],
            ["grains crushed after P, in all", "–", f"{o['crushed_total']:,}"],
            ["grains crushed before drilling", "intact rock",
             f"{crushed_before:,} ({100 * crushed_before / n_p:.1f} %)"],
            ["band porosity after / before drilling", f"{b['band_porosity']} / {b['initial_porosity']} (initial)",
             f"{o['band_porosity']:.3f} / {o['band_porosity_before']:.3f}" if found else "–"],
            ["specimen porosity in P (whole; interior)", f"{b['initial_porosity']}",
             f"{o['initial_porosity']:.3f}; {o['initial_interior_porosity']:.3f}"],
            ["damage axis (° from σH)", f"{b['orientation_deg']:g} (along σh)", num(o.get("orientation_deg"), 0)],
            ["broken-bond density along the band (Fig. 7)", "falls with the distance from the wall", trend],
            ["band threshold Δφ_th (from the control run)", "–", f"{o['threshold']:.4f}"],
            ["control run: band, L/r", "–", ("none" if not ctrl.get("band_found") else
                                             f"L/r {ctrl['length_over_radius']:.2f}") if ctrl else "missing"],
        ]
        self.table(["quantity", "study", "ours"], rows)

    # Figs. 8–10 ------------------------------------------------------------------------------------------------

    def montage(self, cases):
        """Fig. 8: the cross-sections of the study's Fig. 8 cases (and the base case), side by side
        (tools/plot_montage.py, run by the Python of the figure stages: $DEMBREAK_PYTHON, else /usr/bin/python3)."""
        panels = [f"{label}={folder / 'breakout_section.png'}" for label, folder in cases
                  if (folder / "breakout_section.png").is_file()]
        if not panels:
            return None, "no case has its cross-section"
        self.figdir.mkdir(parents=True, exist_ok=True)
        out = self.figdir / "sweep-fig8_sections.png"
        python = os.environ.get("DEMBREAK_PYTHON") or "/usr/bin/python3"
        proc = subprocess.run([python, str(ROOT / "tools" / "plot_montage.py"), str(out),
                               "Fig. 8: cross-sections at the study's far fields (σH/σv/σh, MPa)", *panels],
                              capture_output=True, text=True)
        if proc.returncode != 0:
            return None, (proc.stderr.strip().splitlines() or ["failed"])[-1]
        return out, ""

    def sweep(self):
        self.w("## Figs. 8–10: the far-field sweep", "")
        self.w(f"`dembreak sweep {self.s.sweep_file.relative_to(ROOT)}`: "
               "every case against its own control run; figures by `tools/plot_sweep.py`, a case on several seeds "
               "drawn as the mean of its seeds with their standard deviation.", "")
        rows = read_csv(self.s.sweep_dir / "sweep.csv")
        if not rows:
            self.missing("sweep")
            return
        key = lambda r: (float(r["sigmaH_MPa"]), float(r["sigmav_MPa"]), float(r["sigmah_MPa"]))  # noqa: E731
        labels = {(c["sigma_H_MPa"], c["sigma_v_MPa"], c["sigma_h_MPa"]): c["label"] for c in self.n["fig8"]}
        b = self.n["base"]
        labels[(b["sigma_H_MPa"], b["sigma_v_MPa"], b["sigma_h_MPa"])] = "base"
        first_seed = {}
        for r in rows:
            first_seed.setdefault(key(r), self.s.sweep_dir / r["folder"])
        cases = [(f"{labels[k]}: {k[0]:g}/{k[1]:g}/{k[2]:g}", first_seed[k]) for k in sorted(first_seed, key=lambda k:
                 ("base", "8a", "8b", "8c").index(labels[k]) if k in labels else 9) if k in labels]
        m, why = self.montage(cases)
        if m:
            self.w(f"![Fig. 8](figures/{m.name})", "", "*Fig. 8: the cross-sections of the study's Fig. 8 cases and "
                   "the base case (first seed), each as its case folder's breakout_section.png*", "")
        else:
            self.w(f"*Fig. 8: not produced ({why}).*", "")
        for name, cap in zip(SWEEP_FIGURES, ["Fig. 9: L/r against σH/σh, one line per (σh, σv)",
                                              "Fig. 10a: bonds broken after P against σH − σh",
                                              "Fig. 10b: grains crushed after P against the mean stress",
                                              "the band width against each stress (the 7 ± 2 mm claim)"]):
            self.figure("sweep", "figures/" + name, cap)
        groups = {}
        for r in rows:
            groups.setdefault(key(r), []).append(r)
        self.sweep_groups = groups

        def vals(g, col, scale=1.0, band_only=False):
            out = []
            for r in g:
                if band_only and r["band_found"] != "true":
                    continue
                out.append(float(r[col]) * scale if r[col] not in ("", "nan") else None)
            return out

        table = []
        for k in sorted(groups):
            g = groups[k]
            bonds = [float(r["broken_bonds_tension"]) + float(r["broken_bonds_shear"]) for r in g]
            d = [float(r["mean_grain_diameter_m"]) for r in g]
            # A band as long as the half-width of the slab along σh is cut by its walls (within a 10 % margin:
            # the cells and their smoothing radius).
            walls = [float(r["specimen_size_y_m"]) / 2 / float(r["hole_radius_m"]) for r in g]
            cut = sum(r["band_found"] == "true" and float(r["length_over_radius"]) >= 0.9 * w for r, w in zip(g, walls))
            table.append([labels.get(k, ""), f"{k[0]:g}/{k[1]:g}/{k[2]:g}", ", ".join(r["seed"] for r in g),
                          f"{sum(r['band_found'] == 'true' for r in g)}/{len(g)}", mean_sd(band_lr(g), 2),
                          f"{statistics.mean(walls):.1f}; {cut}",
                          mean_sd(vals(g, "width_mean_m", 1e3, True), 1),
                          mean_sd([band_width(r) / dd for r, dd in zip(g, d) if band_width(r) is not None], 1),
                          mean_sd(bonds, 0), mean_sd(vals(g, "crushed_total"), 0),
                          mean_sd(vals(g, "crushed_in_band", 1.0, True), 0), mean_sd(vals(g, "orientation_deg"), 0),
                          mean_sd(vals(g, "wall_clock_s", 1 / 60), 1)])
        self.table(["study", "σH/σv/σh (MPa)", "seeds", "bands", "L/r", "walls at (r); bands reaching them",
                    "width (mm)", "width (d̄)",
                    "bonds broken", "crushed after P", "crushed in band", "damage axis (°)", "wall-clock (min)"], table)
        self.w("Mean ± standard deviation over the seeds (one seed: the value); L/r counts a seed without a band "
               "as 0; widths and band counts over the seeds with a band. A band whose L/r reaches 90 % of the "
               "distance to the lateral walls along σh is cut by them: its length says no more than that it "
               "reached them (the study's walls lie at 7.2 r). The study's Fig. 8 cases and base case "
               "form fracture-like bands along σh; it gives their numbers only for the base case (Figs. 6–7).", "")
        self.resumed_runs(self.steps["sweep"].runs)
        self.trends(groups)

    def resumed_runs(self, runs):
        resumed = []
        for folder in runs:
            try:
                case = json.loads((folder / "case.json").read_text())
            except (OSError, ValueError):
                continue
            if case.get("resumed"):
                resumed.append(f"`{self.rel(folder)}` ({case['resumed']}×, from {case.get('resumed_from', '?')})")
        if resumed:
            self.w("Runs of the sweep resumed from a checkpoint after an interruption: " + ", ".join(resumed) + ".", "")

    def trends(self, groups):
        t = self.n["trends"]
        mean = {k: statistics.mean(band_lr(g)) for k, g in groups.items()}
        rows = []
        # L/r against σH on each (σv, σh) line.
        lines = {}
        for k in groups:
            lines.setdefault((k[1], k[2]), []).append(k)
        parts, holds = [], []
        for (sv, sh), ks in sorted(lines.items(), key=lambda x: x[0][1]):
            ks.sort()
            if len(ks) < 2:
                continue
            seq = [mean[k] for k in ks]
            ok = all(b > a for a, b in zip(seq, seq[1:]))
            holds.append(ok)
            parts.append(f"σh = {sh:g}: " + ", ".join(f"{k[0]:g} → {mean[k]:.2f}" for k in ks))
        rows.append([t["lr_grows_with_sigma_H"], "; ".join(parts) or "–", verdict(holds)])
        # At constant σH, the lower σh (and σv) gives the shorter band.
        parts, holds = [], []
        by_h = {}
        for k in groups:
            by_h.setdefault(k[0], []).append(k)
        for sH, ks in sorted(by_h.items()):
            ks.sort(key=lambda k: k[2])
            if len(ks) < 2:
                continue
            ok = all(mean[b] > mean[a] for a, b in zip(ks, ks[1:]))
            holds.append(ok)
            parts.append(f"σH = {sH:g}: " + ", ".join(f"σh {k[2]:g} → {mean[k]:.2f}" for k in ks))
        rows.append([t["lr_falls_with_sigma_h"], "; ".join(parts) or "–", verdict(holds)])
        # Bonds against σH − σh, crushed grains against the mean stress: the ranks of the case means.
        ks = sorted(groups)
        bonds = {k: statistics.mean(float(r["broken_bonds_tension"]) + float(r["broken_bonds_shear"])
                                    for r in groups[k]) for k in ks}
        crushed = {k: statistics.mean(float(r["crushed_total"]) for r in groups[k]) for k in ks}
        for text, x, y, xl in ((t["bonds_grow_with_difference"], lambda k: k[0] - k[2], bonds, "σH − σh"),
                               (t["crushed_grow_with_mean"], lambda k: (k[0] + k[1] + k[2]) / 3, crushed, "p")):
            order = sorted(ks, key=x)
            rho = spearman([x(k) for k in order], [y[k] for k in order])
            seq = ", ".join(f"{x(k):.1f} → {y[k]:,.0f}" for k in order)
            rows.append([text, f"({xl} → count) {seq}; Spearman ρ = {num(rho, 2)}",
                         "–" if rho is None else ("holds" if rho > 0.8 else "partly" if rho > 0 else "does not hold")])
        widths = [band_width(r) * 1e3 for g in groups.values() for r in g if band_width(r) is not None]
        if widths:
            inside = sum(5 <= w <= 9 for w in widths)
            rows.append([t["width_constant"], f"{min(widths):.1f}–{max(widths):.1f} mm over {len(widths)} bands; "
                         f"{inside} within 5–9 mm", "holds" if inside == len(widths) else
                         ("partly" if inside else "does not hold")])
        else:
            rows.append([t["width_constant"], "no band", "–"])
        self.w("### The study's trends, measured", "")
        self.table(["the study", "ours (case means)", ""], rows)
        self.w("\"Holds\" for the L/r lines: strictly monotonic on every line with two or more cases; for the counts: "
               "Spearman ρ of the case means above 0.8 (\"partly\": above 0).", "")

    # The hole sweep and the laboratory trends -------------------------------------------------------------------

    def hole_sweep(self):
        self.w("## The hole's size: the laboratory trends", "")
        self.w(f"`dembreak sweep {self.s.hole_sweep_file.relative_to(ROOT)}`: the base case's far field with the "
               "hole radius a at a fixed ratio W/(2a) of the slab's width to the hole's diameter, and the walls' "
               "distance W/(2a) at a fixed a; every specimen size its own genesis, every case its own control run. "
               "Laboratory drilling (Haimson and Kovacich 2003 on Berea; Haimson and Lee 2004 on Mansfield) finds "
               "longer breakouts in larger holes and a nearly constant width.", "")
        rows = read_csv(self.s.hole_sweep_dir / "sweep.csv")
        if not rows:
            self.missing("hole-sweep")
            return
        for name, cap in zip(HOLE_SWEEP_FIGURES, ["L/r against the hole radius a and against W/(2a)",
                                                   "bonds broken, grains crushed and band width against a and W/(2a)"]):
            self.figure("hole-sweep", "figures/" + name, cap)
        groups = {}
        for r in rows:
            groups.setdefault(hole_key(r), []).append(r)
        self.hole_groups = groups
        table = []
        for k in sorted(groups, key=lambda k: (k[2] or 0, k[1] / (2 * k[0]), k[0])):
            g = groups[k]
            d = [float(r["mean_grain_diameter_m"]) for r in g]
            bonds = [float(r["broken_bonds_tension"]) + float(r["broken_bonds_shear"]) for r in g]
            table.append([f"{k[0]:g}", f"{k[1]:g}" + (f" × {k[2]:g}" if k[2] else ""), f"{k[1] / (2 * k[0]):.1f}",
                          f"{k[0] * 1e-3 / statistics.mean(d):.1f}", ", ".join(r["seed"] for r in g),
                          f"{sum(r['band_found'] == 'true' for r in g)}/{len(g)}",
                          mean_sd(band_length_mm(g), 1), mean_sd(band_depth_mm(g), 1),
                          mean_sd(band_lr(g), 2),
                          mean_sd([band_width(r) * 1e3 for r in g if band_width(r) is not None], 1),
                          mean_sd([band_width(r) / dd for r, dd in zip(g, d) if band_width(r) is not None], 1),
                          mean_sd(bonds, 0), mean_sd([float(r["crushed_total"]) for r in g], 0),
                          mean_sd([float(r["wall_clock_s"]) / 60 for r in g], 1)])
        self.table(["a (mm)", "W (× H) (mm)", "W/(2a)", "a/d̄", "seeds", "bands", "L (mm)", "L − a (mm)", "L/r",
                    "width (mm)", "width (d̄)", "bonds broken", "crushed after P", "wall-clock (min)"], table)
        self.w("Mean ± standard deviation over the seeds; L is measured from the hole's centre and L − a from its "
               "wall, a seed without a band counting as L = a (L/r = 0 in the L/r column, as in the figures).", "")
        self.resumed_runs(self.steps["hole-sweep"].runs)

    def lab_trends(self):
        t = self.n["lab_trends"]
        rows = []
        # Length against σH − σh on each (σv, σh) line of the far-field sweep: L (from the wall) linear in it.
        parts, holds = [], []
        lines = {}
        for k, g in self.sweep_groups.items():
            lines.setdefault((k[1], k[2]), []).append((k[0] - k[2], statistics.mean(band_depth_mm(g))))
        for (sv, sh), pts in sorted(lines.items(), key=lambda x: x[0][1]):
            pts.sort()
            if len(pts) < 2:
                continue
            rising = all(b[1] > a[1] for a, b in zip(pts, pts[1:]))
            fit = linear_fit(pts) if len(pts) >= 3 else None
            holds.append(rising and (fit is None or fit[2] >= 0.9))
            text = f"σh = {sh:g}: " + ", ".join(f"{x:g} → {y:.1f} mm" for x, y in pts)
            if fit:
                text += (f" (slope {fit[0]:.2f} mm/MPa, L − a = 0 at σH − σh = {num(fit[3], 0)} MPa, "
                         f"r = {fit[2]:.2f})")
            parts.append(text)
        rows.append([t["length_with_difference"], "; ".join(parts) or "–", verdict(holds)])
        # Larger holes at a fixed W/(2a) (and slab thickness): a longer breakout beyond the wall.
        parts, holds = [], []
        series = {}
        for k, g in self.hole_groups.items():
            series.setdefault((round(k[1] / (2 * k[0]), 1), k[2]), []).append(
                (k[0], statistics.mean(band_depth_mm(g)), statistics.mean(band_lr(g))))
        for (ratio, h), pts in sorted(series.items(), key=lambda x: (x[0][1] or 0, x[0][0])):
            pts.sort()
            if len(pts) < 2:
                continue
            holds.append(all(b[1] > a[1] for a, b in zip(pts, pts[1:])))
            parts.append(f"W/(2a) = {ratio:g}" + (f", H = {h:g} mm" if h else "") + ": " +
                         ", ".join(f"a {a:g} → L − a {y:.1f} mm (L/r {lr:.2f})" for a, y, lr in pts))
        rows.append([t["longer_with_larger_hole"], "; ".join(parts) or "–", verdict(holds)])
        # The width over every band of both sweeps, in mm and in mean grain diameters.
        bands = [(band_width(r) * 1e3, band_width(r) / float(r["mean_grain_diameter_m"]))
                 for groups in (self.sweep_groups, self.hole_groups) for g in groups.values() for r in g
                 if band_width(r) is not None]
        if len(bands) >= 2:
            mm, dd = [b[0] for b in bands], [b[1] for b in bands]
            cv = statistics.stdev(dd) / statistics.mean(dd)
            rows.append([t["width_constant"], f"{len(bands)} bands: {statistics.mean(mm):.1f} ± "
                         f"{statistics.stdev(mm):.1f} mm ({min(mm):.1f}–{max(mm):.1f}), {statistics.mean(dd):.1f} ± "
                         f"{statistics.stdev(dd):.1f} d̄; coefficient of variation {cv:.2f}",
                         "holds" if cv <= 0.2 else ("partly" if cv <= 0.4 else "does not hold")])
        else:
            rows.append([t["width_constant"], f"{len(bands)} band(s)", "– (too few bands)"])
        self.w("### The laboratory trends, measured", "")
        self.table(["laboratory", "ours (case means)", ""], rows)
        self.w("\"Holds\" for the lengths: L − a strictly increasing on every line (or series) with two or more "
               "cases, and for σH − σh with three or more a linear fit with Pearson r ≥ 0.9; for the width: a "
               "coefficient of variation of the bands' widths in grain diameters of at most 0.2 (\"partly\": "
               "0.4). A seed without a band counts as L = a.", "")


def hole_key(r):
    """(a, W, H) in mm of a hole-sweep row; H None where the sweep does not set it."""
    h = r.get("H_mm", "")
    return float(r["a_mm"]), float(r["W_mm"]), float(h) if h not in ("", None) else None


def band_lr(g):
    """L/r of each seed, a seed without a band as 0 (as in the figures)."""
    return [float(r["length_over_radius"]) if r["band_found"] == "true" else 0.0 for r in g]


def band_length_mm(g):
    """L from the hole's centre of each seed in mm, a seed without a band as L = a."""
    return [(float(r["length_m"]) if r["band_found"] == "true" else float(r["hole_radius_m"])) * 1e3 for r in g]


def band_width(r):
    """The mean width in m of a row's band, None without a band or where it is too short for a width station."""
    w = r["width_mean_m"]
    return float(w) if r["band_found"] == "true" and w not in ("", "nan") else None


def band_depth_mm(g):
    """L − a of each seed in mm (the band's reach beyond the hole's wall), a seed without a band as 0."""
    return [(float(r["length_m"]) - float(r["hole_radius_m"])) * 1e3 if r["band_found"] == "true" else 0.0
            for r in g]


def linear_fit(pts):
    """Least squares y = s x + c of [(x, y)]: (s, c, Pearson r, the x where y = 0 or None); None where x or y
    is constant."""
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    try:
        slope, c = statistics.linear_regression(xs, ys)
        r = statistics.correlation(xs, ys)
    except statistics.StatisticsError:
        return None
    return slope, c, r, (-c / slope if slope != 0 else None)


def verdict(holds):
    if not holds:
        return "– (too few cases)"
    return "holds" if all(holds) else ("partly" if any(holds) else "does not hold")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scale", choices=["full", "quick"], default="full")
    ap.add_argument("--out", help="the study's folder (default out/study, out/study-quick)")
    ap.add_argument("--dembreak", default=str(ROOT / "build" / "dembreak"))
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1,
                    help="threads of each run; the sweep runs as many cases at a time, one thread each")
    ap.add_argument("--steps", help="run only these steps (comma-separated); the report covers all")
    ap.add_argument("--report-only", action="store_true", help="run nothing, write the report from the folders")
    ap.add_argument("--progress-interval", type=float, default=600, metavar="SECONDS",
                    help="print a progress line for a step still running after every SECONDS (0: none)")
    args = ap.parse_args()
    study = Study(args)
    study.out.mkdir(parents=True, exist_ok=True)
    steps = study.steps()
    names = [s.name for s in steps]
    only = args.steps.split(",") if args.steps else names
    unknown = [n for n in only if n not in names]
    if unknown:
        sys.exit(f"study: unknown step(s) {', '.join(unknown)}; the steps are {', '.join(names)}")
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, study.on_signal)
    start = time.monotonic()
    failed = []
    if not args.report_only:
        for step in steps:
            if step.name not in only:
                continue
            if study.stop_signal is not None:
                break
            if step.kind == "run" and study.resolved(step.argv) is None:
                failed.append(step.name)
                print(f"study: {step.name}: cannot be resolved yet (an earlier step's output is missing); skipped",
                      flush=True)
                continue
            rc = study.execute(step)
            if rc != 0 and study.stop_signal is None:
                failed.append(step.name)
    report = Report(study, steps, time.monotonic() - start).write()
    print(f"study: report {report}", flush=True)
    if study.stop_signal is not None:
        print(f"study: stopped by signal {study.stop_signal}; the same command continues", flush=True)
        return 128 + study.stop_signal
    if failed:
        print(f"study: failed or not run: {', '.join(failed)}", flush=True)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
