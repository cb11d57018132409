#!/usr/bin/env python3
"""Checks a Kirsch or Risnes comparison whose ν (and C, φ) came from a triaxial run
(properties_from): the stage used the mean ν of that run's confined tests (and the Mohr-Coulomb
fit of its peaks), Risnes' R_c is the one `dembreak analytic risnes` gives for those values,
Kirsch's σzz cos 2θ amplitude scales with ν as −2ν(σH − σh)(a/r)² does, and the DEM columns equal
those of the run that saved the drilled state (measuring a checkpoint again changes only the
analytic side).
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
stage = [s for s in json.loads((out / "summary.json").read_text())["stages"] if s["type"] == "measure"][0]
source = stage[("kirsch" if "kirsch" in stage else "risnes")]["properties_from"]["poisson_source"]
confined = [p[source] for p in tri["peaks"] if p["sigma3_Pa"] > 0]
nu = sum(confined) / len(confined)
before = [s for s in json.loads((original / "summary.json").read_text())["stages"]
          if s["type"] == "measure" and s["file"] == stage["file"]][0]

if "kirsch" in stage:
    k = stage["kirsch"]
    expect(abs(k["poisson_ratio"] - nu) < 1e-12, f"ν = {k['poisson_ratio']:.4f}, the mean '{source}' of {len(confined)} confined tests")
    expect(k["properties_from"]["summary"].endswith("summary.json"), "the stage names the summary it read")
    old_nu, old_amp = before["kirsch"]["poisson_ratio"], before["kirsch"]["szz_cos2theta_amplitude_analytic_MPa"]
    amp = k["szz_cos2theta_amplitude_analytic_MPa"]
    expect(abs(amp - old_amp * nu / old_nu) < 1e-9 * abs(old_amp) + 1e-12,
           f"analytic σzz cos 2θ amplitude {amp:.4f} MPa = {old_amp:.4f} × {nu:.4f}/{old_nu} (linear in ν)")
    dem = ("theta_deg", "srr_dem_MPa", "stt_dem_MPa", "szz_dem_MPa", "particles", "porosity")
    changed = "szz_analytic_MPa"
    note = f"ν = {nu:.3f}: σzz amplitude DEM {stage['szz_cos2theta_amplitude_MPa']:.2f} MPa, Kirsch {amp:.2f} MPa"
else:
    r = stage["risnes"]
    expect(r["cohesion_Pa"] == tri["cohesion_Pa"], f"C = {r['cohesion_Pa'] / 1e6:.4f} MPa, the triaxial fit's")
    expect(r["friction_angle_deg"] == tri["friction_angle_deg"], f"φ = {r['friction_angle_deg']:.3f}°, the triaxial fit's")
    expect(abs(r["poisson_ratio"] - nu) < 1e-12, f"ν = {r['poisson_ratio']:.4f}, the mean '{source}' of {len(confined)} confined tests")
    expect(r["properties_from"]["summary"].endswith("summary.json"), "the stage names the summary it read")
    rc = float(subprocess.run(
        [str(dembreak), "analytic", "risnes", "--inner-radius", "4 mm", "--outer-radius", "30 mm", "--cohesion",
         f"{tri['cohesion_Pa']!r} Pa", "--friction-angle", repr(tri["friction_angle_deg"]), "--nu", repr(nu),
         "--outer-stress", "50 MPa", "--plastic-radius"], check=True, capture_output=True, text=True).stdout)
    expect(abs(r["plastic_radius_m"] * 1e3 - rc) < 1e-5, f"R_c = {r['plastic_radius_m'] * 1e3:.4f} mm = analytic {rc:.4f} mm")
    dem = ("r_mm", "sr_dem_MPa", "st_dem_MPa", "sz_dem_MPa", "particles", "porosity")
    changed = "st_analytic_MPa"
    note = (f"C = {tri['cohesion_Pa'] / 1e6:.3f} MPa, φ = {tri['friction_angle_deg']:.2f}°, ν = {nu:.3f}: R_c = {rc:.2f} mm; "
            f"DEM σθ peak at {stage['peak_st_radius_m'] * 1e3:.1f} mm "
            f"(ring {r['peak_st_ring_m'][0] * 1e3:.0f}-{r['peak_st_ring_m'][1] * 1e3:.0f} mm)")

new = list(csv.DictReader(open(out / stage["file"])))
old = list(csv.DictReader(open(original / stage["file"])))
expect(len(new) == len(old) and all(a[k] == b[k] for a, b in zip(new, old) for k in dem),
       "DEM columns equal those measured in the run that saved the state")
expect(any(a[changed] != b[changed] for a, b in zip(new, old)), f"the analytic column {changed} changed")
print("     material " + note)
finish()
