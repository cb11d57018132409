#!/usr/bin/env python3
"""Runs and tabulates a breakout sensitivity study: rows of scenario overrides, each on several
seeds, each seed's run analysed against its own control run (no crushing, no bond failure), whose
largest compaction in the window sets the band threshold (docs/model.md §9, step 2).

  sensitivity.py run    CASES.toml --out DIR [--jobs N] [--threads-per-job M] [--dembreak PATH] [--rows a,b]
                        [--seeds 7,11] [--phases specimens,controls,rows]
  sensitivity.py table  CASES.toml --out DIR [--markdown FILE] [--csv FILE]

CASES.toml:
  base = "examples/quick-breakout.toml"   # relative to the CASES file
  seeds = [2024, 7]
  breakout_stage = "breakout"             # the stage that takes `control`
  metrics = "breakout"                    # or "specimen": a genesis study; "onset": crushing_onset
                                          # stages (hydrostatic loading); both without controls
  [controls.default]                      # a control run: overrides applied on top of a row's own
  set = ["stages.crushing-on.enabled=false", "stages.bond-failure.failure=false"]
  [specimen]                              # optional: a genesis per seed, run first into
  base = "castlegate-specimen.toml"       # DIR/specimens/seed-<seed>; every control and row
  set = []                                # then starts from its specimen.ckpt (`specimen` key)
  [[rows]]
  name = "study"                          # folder name: DIR/<row>/seed-<seed>
  label = "the study's rule"              # first column of the table
  set = ["crushing.crush_force=linear_only"]
  control = "default"                     # optional: which control (default "default"); "none" for no control
  control_set = []                        # optional: overrides of the row that also enter its control
                                          # (those that change the specimen or the loading)
  seeds = [2024]                          # optional: run this row on these of the file's seeds only

Each run folder gets case.json (command, overrides, seed, git revision) before the run starts;
a run whose summary.json holds a breakout block and whose case.json has the same command is not
run again, so an interrupted study continues where it stopped. The table is built from the run
folders alone: every number in it comes from a summary.json, and every row names its revision.
"""
import argparse
import concurrent.futures
import csv
import json
import os
import pathlib
import shutil
import statistics
import subprocess
import sys
import time
import tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent


def git_revision() -> str:
    try:
        rev = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return rev + ("+dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


class Study:
    def __init__(self, cases_file: pathlib.Path, out: pathlib.Path):
        self.file = cases_file
        self.spec = tomllib.loads(cases_file.read_text())
        self.out = out
        self.base = (cases_file.parent / self.spec["base"]).resolve()
        self.seeds = [int(s) for s in self.spec.get("seeds", [2024])]
        self.breakout_stage = self.spec.get("breakout_stage", "breakout")
        self.controls = self.spec.get("controls", {})
        self.specimen = self.spec.get("specimen")
        if self.specimen is not None:
            self.specimen_base = (cases_file.parent / self.specimen["base"]).resolve()
        self.rows = self.spec["rows"]
        names = [r["name"] for r in self.rows]
        if len(set(names)) != len(names):
            sys.exit(f"{cases_file}: row names must be unique")
        for r in self.rows:
            c = r.get("control", "default")
            if c != "none" and c not in self.controls:
                sys.exit(f"{cases_file}: row {r['name']}: control '{c}' is not defined under [controls]")

    def control_key(self, row) -> str | None:
        c = row.get("control", "default")
        if c == "none":
            return None
        extra = row.get("control_set", [])
        # Rows that share a control and the overrides that enter it share one control run.
        return c if not extra else c + "+" + "+".join(extra)

    def control_dir(self, row, seed: int) -> pathlib.Path | None:
        key = self.control_key(row)
        if key is None:
            return None
        safe = key.replace("/", "_").replace(" ", "").replace("=", "-").replace('"', "")
        return self.out / "controls" / safe / f"seed-{seed}"

    def specimen_dir(self, seed: int) -> pathlib.Path | None:
        return self.out / "specimens" / f"seed-{seed}" if self.specimen is not None else None

    def specimen_overrides(self, seed: int) -> list[str]:
        return [f"seed={seed}", *self.specimen.get("set", [])]

    def start(self, seed: int) -> list[str]:
        d = self.specimen_dir(seed)
        return [] if d is None else [f"specimen={d / 'specimen.ckpt'}"]

    def control_overrides(self, row, seed: int) -> list[str]:
        c = row.get("control", "default")
        return [f"seed={seed}", *self.start(seed), *row.get("control_set", []), *self.controls[c].get("set", [])]

    def row_seeds(self, row) -> list[int]:
        """A row's own `seeds` (a subset), else the file's."""
        return [s for s in self.seeds if s in row["seeds"]] if "seeds" in row else self.seeds

    def row_dir(self, row, seed: int) -> pathlib.Path:
        return self.out / row["name"] / f"seed-{seed}"

    def row_overrides(self, row, seed: int) -> list[str]:
        sets = [f"seed={seed}", *self.start(seed), *row.get("control_set", []), *row.get("set", [])]
        cdir = self.control_dir(row, seed)
        if cdir is not None:
            sets.append(f"stages.{self.breakout_stage}.control={cdir}")
        return sets


def command(dembreak: str, base: pathlib.Path, out: pathlib.Path, sets: list[str], threads: int) -> list[str]:
    cmd = [dembreak, "run", str(base), "--out", str(out), "--threads", str(threads), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    return cmd


def inputs_digest(cmd: list[str]) -> str:
    """SHA-256 of the scenario a command runs as dembreak resolves it (the file with its overrides
    and every default): a case whose resolved scenario changed is not finished, one whose file only
    changed in comments, or took an override into the file, still is. (A rebuilt binary does not
    invalidate a case: each row names the revision that produced it, from its summary.json.)"""
    import hashlib
    sets = []
    for i, word in enumerate(cmd):
        if word == "--set":
            sets += ["--set", cmd[i + 1]]
    proc = subprocess.run([cmd[0], "validate", cmd[2], "--resolved", *sets], capture_output=True, text=True)
    if proc.returncode != 0:
        return "invalid: " + proc.stderr.strip()[-200:]
    return hashlib.sha256(proc.stdout.encode()).hexdigest()


def finished(run: pathlib.Path, cmd: list[str]) -> bool:
    try:
        case = json.loads((run / "case.json").read_text())
        json.loads((run / "summary.json").read_text())
    except (OSError, ValueError):
        return False
    # The same case: the same resolved scenario (its overrides may be spelled differently).
    return case.get("exit_code") == 0 and case.get("inputs") == inputs_digest(cmd)


def current(study: "Study", row, seed: int, args) -> bool:
    """Whether a row's run is the case the CASES file asks for now (the same resolved scenario, see
    inputs_digest); a run made from an earlier version of the file or of its base scenario is left
    out of a table, with a warning, rather than shown under a label that no longer describes it."""
    run = study.row_dir(row, seed)
    cmd = command(args.dembreak, study.base, run, study.row_overrides(row, seed), 1)
    if finished(run, cmd):
        return True
    if (run / "summary.json").exists():
        print(f"warning: {run}: left out, its scenario is not the one {study.file} now asks for "
              f"(rerun with `run`)", file=sys.stderr)
    return False


def run_revision(summary: dict, case: dict) -> str | None:
    """The revision the binary was built from (summary.json), else the tree's at launch."""
    return summary.get("build", {}).get("git_revision") or case.get("revision")


def current_rows(study: "Study", args, metrics):
    """(row, seed, metrics) of every row and seed whose run is finished and current (see `current`)."""
    for row in study.rows:
        for seed in study.row_seeds(row):
            m = metrics(study.row_dir(row, seed))
            if m is not None and current(study, row, seed, args):
                yield row, seed, m


def emit(lines: list[str], args) -> int:
    text = "\n".join(lines) + "\n"
    if args.markdown:
        pathlib.Path(args.markdown).write_text(text)
    else:
        sys.stdout.write(text)
    return 0


def execute(job) -> tuple[str, int, float, str]:
    run, cmd, meta = job
    if finished(run, cmd):
        return str(run), 0, 0.0, "done before"
    resume = []
    try:
        before = json.loads((run / "case.json").read_text())
        same = before.get("inputs") == inputs_digest(cmd)
    except (OSError, ValueError):
        same = False
    saved = [run / name for name in ("interrupted.ckpt", "checkpoint.ckpt") if (run / name).exists()]
    if same and saved:
        # The same case was interrupted: continue from its newest checkpoint (the one a signal
        # wrote, or the last periodic one).
        newest = max(saved, key=lambda f: f.stat().st_mtime)
        resume = ["--resume", str(newest)]
    else:
        if run.exists():
            shutil.rmtree(run)
        run.mkdir(parents=True)
        (run / "case.json").write_text(json.dumps({**meta, "command": cmd, "inputs": inputs_digest(cmd)}, indent=1)
                                       + "\n")
    start = time.monotonic()
    with open(run / "stderr.log", "a") as err:
        rc = subprocess.run(cmd + resume, stdout=subprocess.DEVNULL, stderr=err).returncode
    seconds = time.monotonic() - start
    case = json.loads((run / "case.json").read_text())
    case["wall_clock_s"] = case.get("wall_clock_s", 0.0) + seconds if resume else seconds
    if resume:
        case["resumed"] = case.get("resumed", 0) + 1
    case["exit_code"] = rc
    (run / "case.json").write_text(json.dumps(case, indent=1) + "\n")
    tail = (run / "stderr.log").read_text().strip().splitlines()[-1:] if rc else []
    return str(run), rc, seconds, tail[0] if tail else ""


def run_study(study: Study, args) -> int:
    revision = git_revision()
    only = set(args.rows.split(",")) if args.rows else None
    rows = [r for r in study.rows if only is None or r["name"] in only]
    controls, cases = {}, []
    for row in rows:
        for seed in study.row_seeds(row):
            cdir = study.control_dir(row, seed)
            if cdir is not None and cdir not in controls:
                controls[cdir] = (cdir, command(args.dembreak, study.base, cdir, study.control_overrides(row, seed),
                                                args.threads_per_job),
                                  {"kind": "control", "key": study.control_key(row), "seed": seed, "revision": revision})
            run = study.row_dir(row, seed)
            cases.append((run, command(args.dembreak, study.base, run, study.row_overrides(row, seed),
                                       args.threads_per_job),
                          {"kind": "row", "row": row["name"], "seed": seed, "revision": revision}))
    specimens = []
    if study.specimen is not None:
        for seed in study.seeds:
            d = study.specimen_dir(seed)
            specimens.append((d, command(args.dembreak, study.specimen_base, d, study.specimen_overrides(seed),
                                         args.threads_per_job),
                              {"kind": "specimen", "seed": seed, "revision": revision}))
    failures = 0
    for phase, jobs in (("specimens", specimens), ("controls", list(controls.values())), ("rows", cases)):
        if not jobs or phase not in args.phases.split(","):
            continue
        start, done = time.monotonic(), 0
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            for run, rc, seconds, note in pool.map(execute, jobs):
                done += 1
                failures += rc != 0
                elapsed = time.monotonic() - start
                eta = elapsed / done * (len(jobs) - done)
                status = "ok" if rc == 0 else f"FAILED (exit {rc}): {note}"
                print(f"[{phase} {done}/{len(jobs)}, ETA {eta / 60:.1f} min] {run}: {status} ({seconds:.0f} s)",
                      flush=True)
    return 1 if failures else 0


def axis(deg) -> str:
    """The damage axis, or a dash for a run without damage after P (a control run)."""
    return "–" if deg is None else f"{deg:.0f}°"


def fmt(v, digits=3):
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def seed_metrics(run: pathlib.Path) -> dict | None:
    try:
        s = json.loads((run / "summary.json").read_text())
        case = json.loads((run / "case.json").read_text())
    except (OSError, ValueError):
        return None
    b = s.get("breakout")
    if b is None:
        return None
    particles_p = s["particles"] + b.get("particles_deleted", 0)
    # The mean grain diameter d̄ = 2 (3⟨V⟩/4π)^(1/3) of the grains in the specimen.
    r_eq = s.get("specimen", {}).get("size_distribution", {}).get("equivalent_radius_m")
    crushed_before = b["whole_run"]["crushed"] - b["crushed_total"]
    found = bool(b.get("band_found"))
    return {
        "seed": case.get("seed"),
        "revision": run_revision(s, case),
        "wall_clock_s": case.get("wall_clock_s"),
        "particles_P": particles_p,
        "crushed_before_fraction": crushed_before / particles_p if particles_p else None,
        "max_dphi_window": b.get("max_delta_porosity_in_window"),
        "threshold": b.get("threshold"),
        "band_found": found,
        "L_over_r": b.get("length_over_radius") if found else None,
        "width_mm": b["width_mean_m"] * 1e3 if found and b.get("width_mean_m") is not None else None,
        "width_sd_mm": b["width_sd_m"] * 1e3 if found and b.get("width_sd_m") is not None else None,
        "band_phi": b.get("band_porosity") if found else None,
        "band_minus_before": (b["band_porosity"] - b["band_porosity_before"]) if found else None,
        "band_minus_initial": (b["band_porosity"] - b["initial_porosity"]) if found else None,
        "bonds_after_P": b["broken_bonds_tension"] + b["broken_bonds_shear"],
        "bonds_whole_run": b["whole_run"]["tension"] + b["whole_run"]["shear"],
        "crushed_after_P": b["crushed_total"],
        "crushed_in_band": b.get("crushed_in_band") if found else None,
        "orientation_deg": b.get("orientation_deg"),
        "sides": sum(1 for v in b.get("components_touching_wall", {}).values() if v) if found else 0,
        "mean_diameter_mm": 2e3 * r_eq if r_eq else None,
    }


def specimen_metrics(run: pathlib.Path) -> dict | None:
    try:
        s = json.loads((run / "summary.json").read_text())
        case = json.loads((run / "case.json").read_text())
        timing = json.loads((run / "timing.json").read_text())
    except (OSError, ValueError):
        return None
    sp = s["specimen"]
    cycles = {t["name"]: t["cycles"] for t in timing}
    return {
        "seed": case.get("seed"),
        "revision": run_revision(s, case),
        "wall_clock_s": case.get("wall_clock_s"),
        "particles": sp["particles"],
        "porosity": sp["porosity"],
        "interior_porosity": sp.get("interior_porosity"),
        "coordination": sp["coordination_number"],
        "floaters_removed": sp["floaters_removed"],
        "cycles": sum(t["cycles"] for t in timing),
        "cycles_by_stage": cycles,
    }


def specimen_table(study: Study, args) -> int:
    lines = ["| variant | seed | particles | porosity (walls' volume) | interior porosity | coordination number "
             "| floaters removed | cycles | wall-clock (s) | rev. |", "|---|---|---|---|---|---|---|---|---|---|"]
    for row, _, m in current_rows(study, args, specimen_metrics):
        lines.append(f"| {row.get('label', row['name'])} | {m['seed']} | {m['particles']} | {m['porosity']:.4f} "
                     f"| {fmt(m['interior_porosity'], 4)} | {m['coordination']:.2f} | {m['floaters_removed']} "
                     f"| {m['cycles']} | {fmt(m['wall_clock_s'], 0)} | {m['revision']} |")
    return emit(lines, args)


def onset_metrics(run: pathlib.Path) -> dict | None:
    try:
        s = json.loads((run / "summary.json").read_text())
        case = json.loads((run / "case.json").read_text())
    except (OSError, ValueError):
        return None
    onset = next((st for st in s["stages"] if st.get("type") == "crushing_onset"), None)
    if onset is None:
        return None
    phi = {st["name"]: st["mean_porosity"] for st in s["stages"] if st.get("type") == "measure"}
    at = {e["fraction"]: e["mean_stress_Pa"] for e in onset["onset"]}
    return {"seed": case.get("seed"), "revision": run_revision(s, case), "grains": onset["grains"],
            "p1": at.get(0.01), "p10": at.get(0.1), "crushed_fraction": s["crushing"]["crushed"] / onset["grains"],
            "permanent": (phi["porosity-load-10MPa"] - phi["porosity-unload-10MPa"])
            if "porosity-unload-10MPa" in phi and "porosity-load-10MPa" in phi else None}


def onset_table(study: Study, args) -> int:
    lines = ["| crushing | seed | mean stress at 1 % crushed (MPa) | at 10 % (MPa) | crushed at the peak load "
             "| compaction kept after unloading to 10 MPa | rev. |", "|---|---|---|---|---|---|---|"]
    for row, _, m in current_rows(study, args, onset_metrics):
        p1 = f"{m['p1'] / 1e6:.1f}" if m["p1"] is not None else "not reached"
        p10 = f"{m['p10'] / 1e6:.1f}" if m["p10"] is not None else "not reached"
        lines.append(f"| {row.get('label', row['name'])} | {m['seed']} | {p1} | {p10} "
                     f"| {100 * m['crushed_fraction']:.0f} % | {fmt(m['permanent'], 4)} | {m['revision']} |")
    return emit(lines, args)


def table(study: Study, args) -> int:
    if study.spec.get("metrics", "breakout") == "specimen":
        return specimen_table(study, args)
    if study.spec.get("metrics", "breakout") == "onset":
        return onset_table(study, args)
    out_rows = []
    for row, seed, m in current_rows(study, args, seed_metrics):
        cdir = study.control_dir(row, seed)
        cm = seed_metrics(cdir) if cdir is not None else None
        # The control's band at its own threshold: its L/r, "none", or no control run ("–").
        m["control_L_over_r"] = (cm["L_over_r"] if cm["band_found"] else "none") if cm else None
        out_rows.append({"row": row["name"], "label": row.get("label", row["name"]), **m})
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(out_rows[0].keys()) if out_rows else ["row"])
            w.writeheader()
            w.writerows(out_rows)
    head = ("| variant | seed | crushed before drilling | largest Δφ in window (Δφ_th) | band L/r | width (mm; mean grain diameters) "
            "| band φ − same cells in P | band φ − specimen φ | bonds broken after P | crushed after P (in band) "
            "| control band L/r | axis | rev. |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in out_rows:
        band = fmt(r["L_over_r"], 2) if r["band_found"] else "none"
        width = (f"{r['width_mm']:.1f} ± {r['width_sd_mm']:.1f}"
                 if r["band_found"] and r["width_mm"] is not None else "–")
        if width != "–" and r["mean_diameter_mm"]:
            width += f" ({r['width_mm'] / r['mean_diameter_mm']:.1f} d̄)"
        lines.append(
            f"| {r['label']} | {r['seed']} | {100 * r['crushed_before_fraction']:.1f} % "
            f"| {r['max_dphi_window']:.4f} ({r['threshold']:.4f}) | {band} | {width} "
            f"| {fmt(r['band_minus_before'], 4)} | {fmt(r['band_minus_initial'], 4)} | {r['bonds_after_P']} "
            f"| {r['crushed_after_P']} ({fmt(r['crushed_in_band'])}) | {fmt(r['control_L_over_r'], 2)} "
            f"| {axis(r['orientation_deg'])} | {r['revision']} |")
    return emit(lines, args)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("action", choices=["run", "table"])
    parser.add_argument("cases", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, required=True)
    parser.add_argument("--jobs", type=int, default=max(1, (os.cpu_count() or 2)))
    parser.add_argument("--threads-per-job", type=int, default=1)
    parser.add_argument("--dembreak", default=str(ROOT / "build" / "dembreak"))
    parser.add_argument("--rows", help="comma-separated row names to run (default: all)")
    parser.add_argument("--seeds", help="comma-separated seeds to run (default: the file's)")
    parser.add_argument("--phases", default="specimens,controls,rows",
                        help="which phases to run, comma-separated (default: specimens,controls,rows)")
    parser.add_argument("--markdown")
    parser.add_argument("--csv")
    args = parser.parse_args()
    study = Study(args.cases.resolve(), args.out.resolve())
    if args.seeds:
        study.seeds = [int(v) for v in args.seeds.split(",")]
    return run_study(study, args) if args.action == "run" else table(study, args)


if __name__ == "__main__":
    sys.exit(main())
