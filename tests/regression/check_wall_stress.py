#!/usr/bin/env python3
"""Checks a drilled elastic specimen (wall_stress.csv and summary.json of a verify-kirsch run):
the hoop stress concentrates at θ ≈ 90° (along σh) as Kirsch predicts, σθθ exceeds σrr all around,
no bond failed, and the drilled balls' bonds are `removed`, not broken.
Usage: check_wall_stress.py OUT_DIR [MIN_RATIO]"""
import csv
import json
import pathlib
import sys

out = pathlib.Path(sys.argv[1])
min_ratio = float(sys.argv[2]) if len(sys.argv) > 2 else 1.5
rows = list(csv.DictReader(open(out / "wall_stress.csv")))
s = json.loads((out / "summary.json").read_text())
failures = []


def expect(ok, what):
    print(("PASS: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


def mean_near(key, centre, half_width=30.0):
    vals = [float(r[key]) for r in rows if abs(float(r["theta_deg"]) - centre) <= half_width]
    return sum(vals) / len(vals)


side = mean_near("stt_dem", 90.0)
ends = 0.5 * (mean_near("stt_dem", 0.0) + mean_near("stt_dem", 180.0))
expect(side >= min_ratio * ends, f"σθθ near 90° ({side:.2f} MPa) >= {min_ratio} x σθθ near 0°/180° ({ends:.2f} MPa)")
kside = mean_near("stt_analytic", 90.0)
kends = 0.5 * (mean_near("stt_analytic", 0.0) + mean_near("stt_analytic", 180.0))
print(f"     Kirsch sector means: {kside:.2f} and {kends:.2f} MPa")
expect(all(float(r["stt_dem"]) > float(r["srr_dem"]) for r in rows), "σθθ > σrr in every sector")
b = s["bonds"]
expect(b["broken_tension"] + b["broken_shear"] == 0, "no bond broke")
drill = [st for st in s["stages"] if st["type"] == "drill"][0]
expect(drill["particles_deleted"] > 0 and b["removed"] > 0 and b["installed"] == b["intact"] + b["removed"],
       f"{drill['particles_deleted']} balls drilled out, their {b['removed']} bonds removed, not broken")
print(f"{len(failures)} failed")
sys.exit(1 if failures else 0)
