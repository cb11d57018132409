#!/usr/bin/env python3
"""Checks a Risnes comparison whose C, φ, ν came from a triaxial run (properties_from): the stage
used the Mohr-Coulomb fit of that run's peaks and the mean ν of its confined tests, its R_c is
the one `dembreak analytic risnes` gives for those values, and the DEM columns equal those of
the run that saved the drilled state (measuring a checkpoint again changes only the analytic side).
Usage: check_material_comparison.py OUT_DIR ORIGINAL_OUT_DIR TRIAXIAL_SUMMARY DEMBREAK"""
import csv
import json
import pathlib
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, finish  # noqa: E402

out, original, summary_file, dembreak = (pathlib.Path(a) for a in sys.argv[1:5])
tri = json.loads(summary_file.read_text())["triaxial"]
confined = [p["poisson"] for p in tri["peaks"] if p["sigma3_Pa"] > 0]
nu = sum(confined) / len(confined)
stage = [s for s in json.loads((out / "summary.json").read_text())["stages"] if s["type"] == "measure"][0]
r = stage["risnes"]
expect(r["cohesion_Pa"] == tri["cohesion_Pa"], f"C = {r['cohesion_Pa'] / 1e6:.4f} MPa, the triaxial fit's")
expect(r["friction_angle_deg"] == tri["friction_angle_deg"], f"φ = {r['friction_angle_deg']:.3f}°, the triaxial fit's")
expect(abs(r["poisson_ratio"] - nu) < 1e-12, f"ν = {r['poisson_ratio']:.4f}, the mean of {len(confined)} confined tests")
expect(r["properties_from"]["summary"].endswith("summary.json"), "the stage names the summary it read")
rc = float(subprocess.run(
    [str(dembreak), "analytic", "risnes", "--inner-radius", "4 mm", "--outer-radius", "30 mm", "--cohesion",
     f"{tri['cohesion_Pa']!r} Pa", "--friction-angle", repr(tri["friction_angle_deg"]), "--nu", repr(nu),
     "--outer-stress", "50 MPa", "--plastic-radius"], check=True, capture_output=True, text=True).stdout)
expect(abs(r["plastic_radius_m"] * 1e3 - rc) < 1e-5, f"R_c = {r['plastic_radius_m'] * 1e3:.4f} mm = analytic {rc:.4f} mm")

new = list(csv.DictReader(open(out / "radial_profile.csv")))
old = list(csv.DictReader(open(original / "radial_profile.csv")))
dem = ("r_mm", "sr_dem", "st_dem", "sz_dem", "particles", "porosity")
expect(len(new) == len(old) and all(a[k] == b[k] for a, b in zip(new, old) for k in dem),
       "DEM columns equal those measured in the run that saved the state")
expect(any(a["st_analytic"] != b["st_analytic"] for a, b in zip(new, old)), "the analytic columns changed")
print(f"     material C = {tri['cohesion_Pa'] / 1e6:.3f} MPa, φ = {tri['friction_angle_deg']:.2f}°, ν = {nu:.3f}: "
      f"R_c = {rc:.2f} mm; DEM σθ peak at {stage['peak_st_radius_m'] * 1e3:.1f} mm "
      f"(ring {r['peak_st_ring_m'][0] * 1e3:.0f}-{r['peak_st_ring_m'][1] * 1e3:.0f} mm)")
finish()
