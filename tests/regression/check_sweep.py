#!/usr/bin/env python3
"""`dembreak sweep` on the quick sweep (scenarios/quick-sweep.toml: two cases of
examples/quick-breakout.toml at reduced cycles, each against its control run, and a case that
fails input validation):

  check_sweep.py run      DEMBREAK SWEEP OUT        the sweep: the failing case reported with its
                                                    exit code and stderr, the others run; sweep.csv
                                                    equal to the cases' summaries; the figures
  check_sweep.py resume   DEMBREAK SWEEP OUT        on the folder of `run`: a case whose summary is
                                                    missing and one whose summary is corrupt run
                                                    again, the control is not; interrupted by SIGINT
                                                    mid-run, the sweep stops with its runs
                                                    checkpointed, and the next sweep resumes them:
                                                    the summaries come out byte-identical and the
                                                    table the same but for the wall-clock column
  check_sweep.py commands DEMBREAK SWEEP OUT_A OUT_B  --print-commands run by hand into OUT_B, in
                                                    their order, then --collect: the table of `run`
                                                    (OUT_A) but for the wall-clock column
  check_sweep.py genesis  DEMBREAK SWEEP OUT        a sweep with [genesis] (quick-sweep-genesis.toml):
                                                    one specimen for the seed, which the controls and
                                                    the cases start from; run again, nothing reruns
"""
import csv
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, finish  # noqa: E402

GOOD = ["sigmaH-45MPa_strength-144MPa_seed-2024", "sigmaH-50MPa_strength-144MPa_seed-2024"]
FAILING = "sigmaH-50MPa_strength--1MPa_seed-2024"
CONTROLS = ["sigmaH-45MPa_seed-2024", "sigmaH-50MPa_seed-2024"]
FIGURES = ["lr_vs_stress_ratio.png", "bonds_vs_stress_difference.png", "crushed_vs_mean_stress.png",
           "width_vs_stress.png"]
# Columns of sweep.csv read straight from summary.json → breakout.
BREAKOUT_KEYS = ["band_found", "length_m", "length_over_radius", "width_mean_m", "width_sd_m", "band_porosity",
                 "band_porosity_before", "initial_porosity", "broken_bonds_tension", "broken_bonds_shear",
                 "crushed_in_band", "crushed_total", "orientation_deg", "threshold"]


def sweep(dembreak, file, out, *extra):
    start = time.monotonic()
    p = subprocess.run([dembreak, "sweep", str(file), "--out", str(out), "--jobs", "2", "--threads-per-job", "1",
                        *extra], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr, time.monotonic() - start


def table(out):
    with open(out / "sweep.csv", newline="") as f:
        return list(csv.DictReader(f))


def same(cell, value):
    if value is None:
        return cell == ""
    if isinstance(value, bool):
        return cell == ("true" if value else "false")
    return float(cell) == float(value)


def check_table(out):
    rows = table(out)
    expect([r["case"] for r in rows] == GOOD, f"sweep.csv holds the finished cases in order: {[r['case'] for r in rows]}")
    expect(all(r["folder"] == f"cases/{r['case']}" for r in rows), "each row names its case folder")
    for r in rows:
        s = json.loads((out / r["folder"] / "summary.json").read_text())
        b = s["breakout"]
        bad = [k for k in BREAKOUT_KEYS if not same(r[k], b.get(k))]
        for axis in "xyz":
            if not same(r[f"far_field_{axis}_Pa"], b["far_field_Pa"][axis]):
                bad.append(f"far_field_{axis}_Pa")
        if not same(r["hole_radius_m"], b["analysis"]["hole_radius_m"]):
            bad.append("hole_radius_m")
        if int(r["crushed_before_drilling"]) != b["whole_run"]["crushed"] - b["crushed_total"]:
            bad.append("crushed_before_drilling")
        if float(r["mean_grain_diameter_m"]) != 2 * s["specimen"]["size_distribution"]["equivalent_radius_m"]:
            bad.append("mean_grain_diameter_m")
        width = s["walls"]["xmax"]["position_m"][0] - s["walls"]["xmin"]["position_m"][0]
        if float(r["specimen_size_x_m"]) != width:
            bad.append("specimen_size_x_m")
        timing = json.loads((out / r["folder"] / "timing.json").read_text())
        record = out / r["folder"] / "case.json"  # absent in a folder run by hand
        earlier = json.loads(record.read_text())["earlier_wall_clock_s"] if record.exists() else 0.0
        if abs(float(r["wall_clock_s"]) - sum(t["seconds"] for t in timing) - earlier) > 2e-3:
            bad.append("wall_clock_s")
        expected_h = "45" if "45MPa" in r["case"] else "50"
        if r["sigmaH_MPa"] != expected_h or r["strength_MPa"] != "144" or r["seed"] != "2024":
            bad.append("parameters")
        expect(not bad, f"{r['case']}: the row equals its summary.json" + (f" (differs: {bad})" if bad else ""))
    return rows


def check_figures(out):
    for name in FIGURES:
        p = out / "figures" / name
        expect(p.is_file() and p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", f"figure {name} written")


def without_wall_clock(rows):
    return [{k: v for k, v in r.items() if k != "wall_clock_s"} for r in rows]


def run(dembreak, file, out):
    shutil.rmtree(out, ignore_errors=True)
    rc, stdout, stderr, seconds = sweep(dembreak, file, out)
    print(f"quick sweep: {seconds:.0f} s wall-clock (2 controls, 2 cases, 1 failing case; 2 jobs of 1 thread)")
    expect(rc == 5, f"a sweep with a failed case exits 5 (got {rc})")
    expect(f"case {FAILING} FAILED (exit 2)" in stderr, "the failing case is reported with its exit code")
    expect("crushing.mean_strength" in stderr, "… and the end of its stderr, naming the key")
    for c in GOOD:
        expect((out / "cases" / c / "summary.json").is_file(), f"case {c} ran despite the failure")
        expect(json.loads((out / "cases" / c / "case.json").read_text())["exit_code"] == 0, f"{c}: case.json exit 0")
    for c in CONTROLS:
        expect((out / "controls" / c / "summary.json").is_file(), f"control {c} ran")
    case = json.loads((out / "cases" / GOOD[0] / "summary.json").read_text())
    expect(case["breakout"]["threshold_from_control"]["summary"].startswith(str(out / "controls" / CONTROLS[0])),
           "a case takes its band threshold from its own control run")
    check_table(out)
    check_figures(out)
    if rc != 5:
        print(stderr[-3000:])


def resume(dembreak, file, out):
    before = without_wall_clock(table(out))
    saved = {c: (out / "cases" / c / "summary.json").read_bytes() for c in GOOD}
    control_mtime = {c: (out / "controls" / c / "summary.json").stat().st_mtime_ns for c in CONTROLS}
    # One summary missing, one corrupt; without their checkpoints they start again from the start.
    (out / "cases" / GOOD[0] / "summary.json").unlink()
    (out / "cases" / GOOD[1] / "summary.json").write_text('{"breakout": ')
    for c in GOOD:
        for ckpt in (out / "cases" / c).glob("*.ckpt"):
            if ckpt.name in ("checkpoint.ckpt", "interrupted.ckpt"):
                ckpt.unlink()
    log = open(out.parent / (out.name + "-interrupted.stderr"), "w+")
    p = subprocess.Popen([dembreak, "sweep", str(file), "--out", str(out), "--jobs", "2", "--threads-per-job", "1"],
                         stdout=subprocess.DEVNULL, stderr=log)
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and p.poll() is None:
        if all((out / "cases" / c / "checkpoint.ckpt").exists() for c in GOOD):
            break
        time.sleep(0.2)
    expect(p.poll() is None, "the two cases rerun (both wrote a periodic checkpoint while the sweep runs)")
    p.send_signal(signal.SIGINT)
    rc = p.wait(timeout=240)
    log.seek(0)
    stderr = log.read()
    expect(rc == 128 + signal.SIGINT, f"SIGINT stops the sweep with exit 130 once its runs stopped (got {rc})")
    for c in CONTROLS:
        expect(f"control {c}: done before" in stderr, f"control {c}: not run again")
        expect((out / "controls" / c / "summary.json").stat().st_mtime_ns == control_mtime[c],
               f"control {c}: its summary untouched")
    for c in GOOD:
        d = out / "cases" / c
        case = json.loads((d / "case.json").read_text())
        expect((d / "interrupted.ckpt").is_file() and case["exit_code"] == 130,
               f"{c}: stopped by the signal the sweep passed on, with its checkpoint (exit {case['exit_code']})")
        expect(not (d / "summary.json").exists(), f"{c}: no summary yet")

    rc, stdout, stderr, seconds = sweep(dembreak, file, out)
    print(f"resumed sweep: {seconds:.0f} s")
    expect(rc == 5, f"the resumed sweep exits 5 (the failing case fails again; got {rc})")
    for c in GOOD:
        expect(f"case {c}: resumed from" in stderr, f"{c}: resumed from its checkpoint")
        case = json.loads((out / "cases" / c / "case.json").read_text())
        expect(case["resumed"] >= 1 and case["exit_code"] == 0, f"{c}: case.json counts the resume")
        expect((out / "cases" / c / "summary.json").read_bytes() == saved[c],
               f"{c}: the rerun and resumed case's summary.json is byte-identical to the first run's")
    for c in CONTROLS:
        expect(f"control {c}: done before" in stderr, f"control {c}: done before again")
    expect(f"case {FAILING} FAILED (exit 2)" in stderr, "the failing case is reported again")
    after = check_table(out)
    expect(without_wall_clock(after) == before, "the table is the first run's but for the wall-clock column")


def commands(dembreak, file, out_a, out_b):
    shutil.rmtree(out_b, ignore_errors=True)
    listed = subprocess.run([dembreak, "sweep", str(file), "--out", str(out_b), "--threads-per-job", "1",
                             "--print-commands"], capture_output=True, text=True)
    lines = listed.stdout.splitlines()
    expect(listed.returncode == 0 and len(lines) == 5, f"--print-commands prints 5 commands (got {len(lines)})")
    kinds = ["controls" if "/controls/" in l.split(" --out ")[1].split()[0] else "cases" for l in lines]
    expect(kinds == ["controls"] * 2 + ["cases"] * 3, f"controls before cases: {kinds}")
    expect(all(os.path.realpath(l.split()[0]) == os.path.realpath(dembreak) and f" --out {out_b}/" in l for l in lines),
           "each command names the binary and its folder with absolute paths")
    by_phase = {}
    for phase in ("genesis", "controls", "cases"):
        p = subprocess.run([dembreak, "sweep", str(file), "--out", str(out_b), "--threads-per-job", "1",
                            "--print-commands", "--phase", phase], capture_output=True, text=True)
        by_phase[phase] = p.stdout.splitlines()
    expect(by_phase["genesis"] == [] and by_phase["controls"] == lines[:2] and by_phase["cases"] == lines[2:],
           "--phase prints one phase's commands")
    # By hand: each phase's commands side by side, the phases in order (as a job array each).
    codes = {}
    for phase in ("controls", "cases"):
        procs = [(l, subprocess.Popen(["bash", "-c", l], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True))
                 for l in by_phase[phase]]
        for l, p in procs:
            p.communicate()
            codes[l] = p.returncode
    failing = [l for l in lines if FAILING in l]
    expect(len(failing) == 1 and codes[failing[0]] == 2, "the failing case's command exits 2")
    expect(all(c == 0 for l, c in codes.items() if FAILING not in l), "every other command exits 0")
    rc, stdout, stderr, seconds = sweep(dembreak, file, out_b, "--collect")
    expect(rc == 0, f"--collect exits 0 (got {rc}: {stderr[-500:]})")
    expect(f"{FAILING}: not finished" in stderr, "--collect names the case that did not finish")
    check_figures(out_b)
    a, b = table(out_a), check_table(out_b)
    expect(without_wall_clock(a) == without_wall_clock(b),
           "the commands run by hand and --collect give the sweep's table but for the wall-clock column")
    again = subprocess.run([dembreak, "sweep", str(file), "--out", str(out_b), "--jobs", "2", "--threads-per-job", "1"],
                           capture_output=True, text=True)
    expect(all(f"case {c}: done before" in again.stderr for c in GOOD),
           "a sweep on the hand-run folder finds the cases done")


def genesis(dembreak, file, out):
    shutil.rmtree(out, ignore_errors=True)
    rc, stdout, stderr, seconds = sweep(dembreak, file, out)
    print(f"sweep with a genesis: {seconds:.0f} s")
    expect(rc == 0, f"exit 0" + ("" if rc == 0 else f" (got {rc}: {stderr[-800:]})"))
    specimen = out / "genesis" / "seed-2024" / "specimen.ckpt"
    expect(sorted(p.name for p in (out / "genesis").iterdir()) == ["seed-2024"] and specimen.is_file(),
           "one genesis run for the seed, its specimen saved")
    runs = [out / "controls" / f"sigmaH-{s}MPa_seed-2024" for s in (40, 50)]
    runs += [out / "cases" / f"sigmaH-{s}MPa_seed-2024" for s in (40, 50)]
    for d in runs:
        resolved = (d / "scenario.resolved.toml").read_text() if (d / "scenario.resolved.toml").exists() else ""
        expect(any(f"specimen = {q}{specimen}{q}" in resolved for q in "'\""),
               f"{d.parent.name}/{d.name} starts from the genesis' specimen")
    rows = table(out)
    expect([r["case"] for r in rows] == [d.name for d in runs[2:]], "sweep.csv holds both cases")
    rc, stdout, stderr, seconds = sweep(dembreak, file, out)
    expect(rc == 0 and all(f"{k} {n}: done before" in stderr
                           for k, n in [("genesis", "seed-2024")] + [("control", d.name) for d in runs[:2]]
                           + [("case", d.name) for d in runs[2:]]),
           f"run again, every run is done before ({seconds:.0f} s)")


def main():
    mode, dembreak, file = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3]).resolve()
    outs = [pathlib.Path(a).resolve() for a in sys.argv[4:]]
    {"run": run, "resume": resume, "commands": commands, "genesis": genesis}[mode](dembreak, file, *outs)
    finish()


if __name__ == "__main__":
    main()
