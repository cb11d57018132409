#!/usr/bin/env python3
"""Checks a drilled elastic specimen (wall_stress.csv and summary.json of a verify-kirsch run)
against the acceptance of the Kirsch comparison (docs/model.md §8a): over the angular bins of the
innermost ring the RMS difference of DEM and sector-averaged Kirsch σθθ is at most RMS_MAX MPa,
the two correlate at >= MIN_CORRELATION, σzz is highest near θ = 90° and lowest near 0°
(negative cos 2θ amplitude), σθθ > σrr all around, no bond failed, and the drilled balls' bonds
are `removed`, not broken. The stage's own RMS and correlation in summary.json must agree with
the ones computed here from the CSV.
If OUT_DIR holds far_field_specimen.csv (the Love–Weber average of one column spanning the
specimen before drilling), its σxx, σyy, σzz must agree with the far-field wall stresses within 3 %.
Usage: check_wall_stress.py OUT_DIR RMS_MAX_MPa MIN_CORRELATION"""
import csv
import json
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, expect_unit_columns_in, finish  # noqa: E402

out = pathlib.Path(sys.argv[1])
rms_max = float(sys.argv[2])
min_correlation = float(sys.argv[3])
rows = list(csv.DictReader(open(out / "wall_stress.csv")))
s = json.loads((out / "summary.json").read_text())


theta = [float(r["theta_deg"]) for r in rows]
dem = [float(r["stt_dem_MPa"]) for r in rows]
kir = [float(r["stt_analytic_MPa"]) for r in rows]
n = len(rows)
rms = math.sqrt(sum((a - b) ** 2 for a, b in zip(dem, kir)) / n)
md, mk = sum(dem) / n, sum(kir) / n
cor = sum((a - md) * (b - mk) for a, b in zip(dem, kir)) / math.sqrt(
    sum((a - md) ** 2 for a in dem) * sum((b - mk) ** 2 for b in kir))
expect(rms <= rms_max, f"RMS(σθθ DEM − Kirsch) = {rms:.2f} MPa <= {rms_max} MPa over {n} bins")
expect(cor >= min_correlation, f"correlation of σθθ(θ) DEM and Kirsch = {cor:.3f} >= {min_correlation}")
print(f"     mean σθθ DEM / Kirsch = {md / mk:.3f}")
stage = [st for st in s["stages"] if st["type"] == "measure" and st.get("file") == "wall_stress.csv"][0]
expect(abs(stage["kirsch"]["stt_rms_difference_MPa"] - rms) < 1e-3 and
       abs(stage["kirsch"]["stt_correlation"] - cor) < 1e-4,
       "the measure stage reports the same RMS and correlation in summary.json")


def cos2(f):
    c = [math.cos(2 * math.radians(t)) for t in theta]
    mc, mf = sum(c) / n, sum(f) / n
    return sum((a - mc) * (b - mf) for a, b in zip(c, f)) / sum((a - mc) ** 2 for a in c)


szz = [float(r["szz_dem_MPa"]) for r in rows]
amp, amp_k = cos2(szz), cos2([float(r["szz_analytic_MPa"]) for r in rows])
expect(amp < 0, f"σzz cos 2θ amplitude {amp:.2f} MPa < 0 (highest near 90°, lowest near 0°; Kirsch {amp_k:.2f})")
near90 = [v for t, v in zip(theta, szz) if abs(t - 90) <= 30]
near0 = [v for t, v in zip(theta, szz) if t <= 30 or t >= 150]
expect(sum(near90) / len(near90) > sum(near0) / len(near0),
       f"σzz near 90° ({sum(near90) / len(near90):.2f}) > near 0°/180° ({sum(near0) / len(near0):.2f}) MPa")
expect(all(float(r["stt_dem_MPa"]) > float(r["srr_dem_MPa"]) for r in rows), "σθθ > σrr in every sector")
b = s["bonds"]
expect(b["broken_tension"] + b["broken_shear"] == 0, "no bond broke")
drill = [st for st in s["stages"] if st["type"] == "drill"][0]
expect(drill["particles_deleted"] > 0 and b["removed"] > 0 and b["installed"] == b["intact"] + b["removed"],
       f"{drill['particles_deleted']} balls drilled out, their {b['removed']} bonds removed, not broken")

whole = out / "far_field_specimen.csv"
if whole.exists():
    # Love–Weber (docs/model.md §7.1) over the whole specimen, ball–wall contacts included, against
    # the servo walls' Σ F_n / A (§4.3) before drilling: equal in equilibrium.
    far = [st for st in s["stages"] if st["type"] == "servo"][-1]
    walls = {k: v["stress_Pa"] / 1e6 for k, v in far["walls"].items()}
    spec = list(csv.DictReader(open(whole)))[0]
    for axis in "xyz":
        lw = float(spec["s" + axis * 2 + "_MPa"])
        wall = 0.5 * (walls[axis + "min"] + walls[axis + "max"])
        expect(abs(lw - wall) <= 0.03 * wall,
               f"Love–Weber σ{axis}{axis} of the whole specimen {lw:.3f} MPa within 3 % of the {axis} walls' "
               f"{wall:.3f} MPa")
    interior = out / "far_field_columns.csv"
    if interior.exists():
        cols = list(csv.DictReader(open(interior)))
        w = [int(c["particles"]) for c in cols]
        means = [sum(float(c["s" + a * 2 + "_MPa"]) * n for c, n in zip(cols, w)) / sum(w) for a in "xyz"]
        print("     interior columns: σxx, σyy, σzz = " + ", ".join(f"{m:.2f}" for m in means) + " MPa")
expect_unit_columns_in(out)
finish()
