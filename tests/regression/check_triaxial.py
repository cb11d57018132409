#!/usr/bin/env python3
"""Checks the outputs of a `triaxial` stage (tests/regression/scenarios/quick-triaxial.toml):
summary.json's triaxial block and its keys, one CSV per confining stress with its header, strains
that follow from each other and from the loading, the peaks against the curves, the Mohr-Coulomb
fit, and the figure. Usage: check_triaxial.py OUT_DIR SIGMA3_MPA..."""
import csv
import json
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, expect_unit_columns_in, finish  # noqa: E402

out = pathlib.Path(sys.argv[1])
sigma3 = [float(v) * 1e6 for v in sys.argv[2:]]
s = json.loads((out / "summary.json").read_text())
block = s.get("triaxial")
expect(block is not None, "summary.json has a top-level triaxial block")
if block is None:
    finish()
stage = [st for st in s["stages"] if st["type"] == "triaxial"][-1]
expect(stage["triaxial"] == block, "the top-level block is the triaxial stage's")
expect(json.loads((out / stage["report_file"]).read_text())["peaks"] == block["peaks"],
       "triaxial.json holds the same peaks")
peaks = block["peaks"]
expect([p["sigma3_Pa"] for p in peaks] == sigma3, f"one peak per confining stress, in order: {sigma3}")
keys = ["sigma3_Pa", "peak_sigma1_Pa", "E50_Pa", "poisson", "poisson_bulk", "axial_strain_at_peak", "inertial_number_max",
        "peak_deviatoric_stress_Pa", "stop", "file", "cracks_tension", "cracks_shear"]
header = ["cycles", "axial_strain", "lateral_strain_x", "lateral_strain_y", "volumetric_strain", "sigma1_Pa",
          "sigma3_Pa", "deviatoric_stress_Pa", "cracks_tension", "cracks_shear", "inertial_number", "bulk_axial_strain",
          "bulk_lateral_strain_x", "bulk_lateral_strain_y"]
for p in peaks:
    tag = f"sigma3 = {p['sigma3_Pa'] / 1e6:g} MPa"
    expect(all(k in p for k in keys), f"{tag}: every key of the peak entry is present")
    expect(p["peak_sigma1_Pa"] > p["sigma3_Pa"] and p["peak_deviatoric_stress_Pa"] > 0, f"{tag}: peak sigma1 > sigma3")
    expect(p["E50_Pa"] > 1e8 and -1.0 < p["poisson"] < 10.0, f"{tag}: E50 {p['E50_Pa']:.3g} Pa and nu {p['poisson']:.3g} finite")
    expect(p["stop"] in ("max_axial_strain", "post_peak_drop"), f"{tag}: stopped by a criterion ({p['stop']})")
    expect(0.0 < p["inertial_number_max"] < 1e-2, f"{tag}: inertial number {p['inertial_number_max']:.3g} small")
    path = out / p["file"]
    with open(path) as f:
        reader = csv.reader(f)
        got = next(reader)
        rows = [[float(v) for v in r] for r in reader]
    expect(got == header, f"{tag}: {p['file']} header {got}")
    col = {name: [r[k] for r in rows] for k, name in enumerate(header)}
    expect(len(rows) >= 20, f"{tag}: {len(rows)} curve points")
    ea = col["axial_strain"]
    expect(col["axial_strain"][0] == 0.0 and col["volumetric_strain"][0] == 0.0 and col["bulk_axial_strain"][0] == 0.0,
           f"{tag}: strains start at zero")
    # The balls' best-fit axial strain follows the platens' (a little less: contact seating at the platens).
    expect(0.7 * ea[-1] < col["bulk_axial_strain"][-1] <= 1.05 * ea[-1],
           f"{tag}: bulk axial strain {col['bulk_axial_strain'][-1]:.4g} near the platens' {ea[-1]:.4g}")
    expect(all(b > a for a, b in zip(ea, ea[1:])), f"{tag}: axial strain grows at every point (platens close)")
    ev_ok = all(abs((1 - (1 - a) * (1 - x) * (1 - y)) - v) < 1e-8
                for a, x, y, v in zip(ea, col["lateral_strain_x"], col["lateral_strain_y"], col["volumetric_strain"]))
    expect(ev_ok, f"{tag}: volumetric strain = 1 - (1 - e_a)(1 - e_x)(1 - e_y) at every point")
    q_ok = all(abs(a - b - q) <= 1e-6 * max(1.0, abs(a)) for a, b, q in
               zip(col["sigma1_Pa"], col["sigma3_Pa"], col["deviatoric_stress_Pa"]))
    expect(q_ok, f"{tag}: q = sigma1 - sigma3 at every point")
    k = max(range(len(rows)), key=lambda i: col["deviatoric_stress_Pa"][i])
    expect(math.isclose(col["deviatoric_stress_Pa"][k], p["peak_deviatoric_stress_Pa"], rel_tol=1e-8)
           and math.isclose(col["sigma1_Pa"][k], p["peak_sigma1_Pa"], rel_tol=1e-8)
           and math.isclose(ea[k], p["axial_strain_at_peak"], rel_tol=1e-8),
           f"{tag}: the reported peak is the curve's largest q")
    if p["sigma3_Pa"] > 0:
        lateral = col["sigma3_Pa"][1:]
        expect(max(abs(v / p["sigma3_Pa"] - 1) for v in lateral) < 0.05,
               f"{tag}: lateral walls held within 5 % of sigma3 throughout")
    for mode in ("cracks_tension", "cracks_shear"):
        c = col[mode]
        expect(all(b >= a for a, b in zip(c, c[1:])) and c[-1] == p[mode], f"{tag}: {mode} cumulative, ends at {p[mode]}")
if len(peaks) >= 2:
    fit_keys = ["cohesion_Pa", "friction_angle_deg", "uniaxial_strength_Pa", "residuals_Pa"]
    expect(all(k in block for k in fit_keys), "Mohr-Coulomb fit present (c, phi, C0, residuals)")
    if all(k in block for k in fit_keys):
        expect(block["cohesion_Pa"] > 0 and 0 < block["friction_angle_deg"] < 90, "c > 0 and 0 < phi < 90 deg")
        expect(len(block["residuals_Pa"]) == len(peaks), "one residual per peak")
        n = math.tan(math.radians(45 + block["friction_angle_deg"] / 2)) ** 2
        line = [block["uniaxial_strength_Pa"] + n * p["sigma3_Pa"] for p in peaks]
        expect(all(abs(p["peak_sigma1_Pa"] - l - r) < 1e-6 * p["peak_sigma1_Pa"]
                   for p, l, r in zip(peaks, line, block["residuals_Pa"])),
               "residuals = sigma1 - (C0 + N sigma3) with N = tan^2(45 + phi/2)")
    expect(peaks[-1]["peak_sigma1_Pa"] > peaks[0]["peak_sigma1_Pa"], "confinement raises the peak")
png = out / "triaxial.png"
expect(png.exists() and png.stat().st_size > 10000, "triaxial.png written")
expect_unit_columns_in(out)
finish()
