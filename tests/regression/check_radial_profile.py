#!/usr/bin/env python3
"""Checks a drilled hollow cylinder (radial_profile.csv and summary.json of a verify-risnes run)
against the acceptance of the Risnes comparison (docs/model.md §8b): σr rises from near zero in the
innermost ring to the outer stress in the outermost, beyond r = 2 R_i the DEM σr and σθ ring means
lie within TOLERANCE (a fraction) of the Risnes ring means, and the stage's summary agrees with
this file. Reports where σθ peaks against R_c.
Usage: check_radial_profile.py OUT_DIR TOLERANCE"""
import csv
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, expect_unit_columns_in, finish  # noqa: E402

out = pathlib.Path(sys.argv[1])
tolerance = float(sys.argv[2])
rows = list(csv.DictReader(open(out / "radial_profile.csv")))
s = json.loads((out / "summary.json").read_text())
stage = [st for st in s["stages"] if st["type"] == "measure" and st.get("regions") == "rings"][0]


inner_m = float(rows[0]["r_inner_m"])
outer_stress = max(float(r["sr_analytic_MPa"]) for r in rows)
sr = [float(r["sr_dem_MPa"]) for r in rows]
expect(sr[0] < 0.3 * outer_stress, f"σr in the innermost ring {sr[0]:.2f} MPa < 0.3 × {outer_stress:.1f} MPa")
expect(abs(sr[-1] - float(rows[-1]["sr_analytic_MPa"])) <= tolerance * float(rows[-1]["sr_analytic_MPa"]),
       f"σr in the outermost ring {sr[-1]:.2f} MPa near Risnes {float(rows[-1]['sr_analytic_MPa']):.2f} MPa")
expect(all(b >= a - 0.05 * outer_stress for a, b in zip(sr, sr[1:])), "σr rises outward (within 5 % noise)")
worst = 0.0
for r in rows:
    if float(r["r_inner_m"]) < 2 * inner_m - 1e-12:
        continue
    for key in ("sr", "st"):
        d, a = float(r[key + "_dem_MPa"]), float(r[key + "_analytic_MPa"])
        worst = max(worst, abs(d - a) / abs(a))
expect(worst <= tolerance, f"beyond 2 R_i, max |DEM − Risnes| / Risnes of σr and σθ = {worst:.3f} <= {tolerance}")
expect(abs(stage["risnes"]["max_relative_difference_beyond_2Ri"] - worst) < 1e-4,
       "the measure stage reports the same difference in summary.json")
st = [float(r["st_dem_MPa"]) for r in rows]
k = st.index(max(st))
rc = stage["risnes"]["plastic_radius_m"] * 1e3
print(f"     σθ peaks at {max(st):.1f} MPa in the ring {float(rows[k]['r_inner_m']) * 1e3:.1f}-"
      f"{float(rows[k]['r_outer_m']) * 1e3:.1f} mm; Risnes R_c = {rc:.2f} mm")
b = s["bonds"]
print(f"     bonds broken: {b['broken_tension']} tension, {b['broken_shear']} shear")
expect_unit_columns_in(out)
finish()
