#!/usr/bin/env python3
"""Checks `dembreak calibrate`: the quick calibration's table and scenario fragment
(converged within 10 % of its target in a bounded number of iterations, the fragment's value is
the best row's), its resume (a rerun reuses every finished iteration and gives the same table),
and a calibration whose target is out of reach (exit 4, message naming the target and the bound).
Usage: check_calibration.py DEMBREAK OUT_DIR SCENARIO_DIR SPECIMEN_CKPT"""
import csv
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, finish  # noqa: E402

dembreak, out, scenarios, specimen = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3]), sys.argv[4]
env = dict(os.environ, OMP_WAIT_POLICY="passive")


def calibrate(name, folder):
    return subprocess.run([dembreak, "calibrate", str(scenarios / name), "--set", f"specimen={specimen}", "--out",
                           str(folder), "--threads", "1", "--quiet"], capture_output=True, text=True, env=env)


table_path = out / "calibration.csv"
rows = list(csv.DictReader(open(table_path)))
expect(2 <= len(rows) <= 6, f"{len(rows)} iterations (at most max_iterations = 6, more than the start)")
last = rows[-1]
miss = abs(float(last["peak_sigma1_Pa@2MPa"]) / 15e6 - 1)
expect(miss <= 0.10, f"last iteration within 10 % of the 15 MPa target ({miss:.3%})")
expect(float(last["max_relative_miss"]) <= 0.05, "the last iteration meets the file's 5 % tolerance")
expect(all(0.2 <= float(r["stages.0.friction"]) <= 3.0 for r in rows), "every friction within its bounds")
fragment = (out / "calibrated.toml").read_text()
m = re.search(r'"stages\.0\.friction=([0-9.eE+-]+)"', fragment)
expect(m is not None and abs(float(m.group(1)) - float(last["stages.0.friction"])) < 1e-6 * float(m.group(1)),
       "calibrated.toml gives the converged friction as an override")
expect(all((out / f"iteration_{k}" / "summary.json").exists() for k in range(len(rows))), "every iteration kept")
index = json.loads((out / "calibration.json").read_text())
best = min(range(len(rows)), key=lambda k: float(rows[k]["max_relative_miss"]))
expect(index["best_iteration"] == best and index["best_summary"] == f"iteration_{best}/summary.json"
       and index["every_target_met"] is True and index["iterations"] == len(rows),
       f"calibration.json names the best iteration ({best}) for properties_from")

before = table_path.read_text()
start = time.monotonic()
again = calibrate("quick-calibration.toml", out)
expect(again.returncode == 0 and table_path.read_text() == before,
       f"a rerun resumes: exit {again.returncode}, same table")
expect(time.monotonic() - start < 20, "the rerun reuses the finished iterations instead of running them again")

unreachable = out.parent / (out.name + "-unreachable")
shutil.rmtree(unreachable, ignore_errors=True)  # from scratch: a calibration resumes what it finds
bad = calibrate("quick-calibration-unreachable.toml", unreachable)
expect(bad.returncode == 4, f"an unreachable target exits 4 (got {bad.returncode})")
expect(re.search(r"peak_sigma1@2MPa = 6e\+07 is out of reach with stages\.0\.friction \(now 1\.5, giving [0-9.e+]+\): "
                  r"the parameter is at its bound 1\.5", bad.stderr)
       is not None, f"the message names the target and the bound: {bad.stderr.strip()[:300]}")
rows_bad = list(csv.DictReader(open(unreachable / "calibration.csv")))
expect(len(rows_bad) == 1, "it stops after the first iteration, with its table written")
finish()
