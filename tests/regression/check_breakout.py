#!/usr/bin/env python3
"""Checks the outputs of tests/regression/scenarios/quick-breakout.toml (docs/model.md §9 and the
VTK files): the summary's breakout block and its keys, the CSV headers and their consistency
with the block, the figures, and the .pvd collection (XML parser) and the .vtp files (binary, read
with VTK's reader: Debian's python3-vtk9).
Usage: check_breakout.py OUT_DIR damaged|control
  damaged: bonds broke after the pre-drilling state; control: unbreakable bonds, none broke."""
import csv
import json
import os
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

out, mode = sys.argv[1], sys.argv[2]
failures = []


def check(ok, what):
    print(("PASS: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


summary = json.load(open(os.path.join(out, "summary.json")))
reports = [s for s in summary["stages"] if "breakout" in s]
check(len(reports) == 2, "two breakout stages reported")
block = summary.get("breakout")
check(block == reports[-1]["breakout"], "summary.json's top-level breakout is the last breakout stage's block")
keys = ["band_found", "length_m", "length_plus_m", "length_minus_m", "length_over_radius", "width_mean_m",
        "width_sd_m", "band_porosity", "band_porosity_before", "initial_porosity", "orientation_deg",
        "broken_bonds_tension", "broken_bonds_shear", "crushed_total", "crushed_in_band", "broken_bonds_in_band",
        "threshold", "whole_run", "by_stage"]
for r in reports:
    b, files = r["breakout"], r["files"]
    name = r["name"]
    check(all(k in b for k in keys), f"{name}: every key of the breakout block is present")
    # The scenario gives the radius to the drill stage only; the breakout stages default to it.
    check(b.get("analysis", {}).get("hole_radius_m") == 0.004, f"{name}: the hole radius of the drill stage, 4 mm")
    if b["band_found"]:
        check(b["length_m"] > 0.004 and abs(b["length_over_radius"] - b["length_m"] / 0.004) < 1e-12,
              f"{name}: L beyond the 4 mm wall and L/a = L / 4 mm")
    else:
        check(bool(b.get("band_reason")) and b["length_m"] is None, f"{name}: no band is reported with a reason, no length")
    wr = b["whole_run"]
    sums = {k: sum(v[k] for v in b["by_stage"].values()) for k in ("tension", "shear", "crushed")}
    check(sums == wr, f"{name}: by-stage counts add up to the whole run")
    check(b["broken_bonds_tension"] <= wr["tension"] and b["broken_bonds_shear"] <= wr["shear"],
          f"{name}: counts after the pre-drilling state within the whole run")
    check(b["crushed_total"] == 0 and wr["crushed"] == 0, f"{name}: no crushing yet (empty crushing log)")
    if mode == "control":
        check(wr["tension"] + wr["shear"] == 0, f"{name}: unbreakable bonds: no bond broke")
    else:
        after = b["broken_bonds_tension"] + b["broken_bonds_shear"]
        check(after > 0 and b["orientation_deg"] is not None and 0 <= b["orientation_deg"] < 180,
              f"{name}: bonds broke after P and the damage orientation is in [0, 180)")
    rows = list(csv.reader(open(os.path.join(out, files["bond_density"]))))
    check(rows[0] == ["s_mm", "s_lo_mm", "s_hi_mm", "bonds", "density_per_m", "bonds_plus", "bonds_minus"],
          f"{name}: bond density header")
    bins = [dict(zip(rows[0], x)) for x in rows[1:]]
    check(sum(int(x["bonds"]) for x in bins) == b["broken_bonds_near_band"], f"{name}: density bins hold the band's bonds")
    check(all(int(x["bonds"]) == int(x["bonds_plus"]) + int(x["bonds_minus"]) and
              abs(float(x["density_per_m"]) - int(x["bonds"]) / 2.5e-3) < 1e-3 for x in bins),
          f"{name}: bins: both sides summed, density = n / Δs")
    cells = list(csv.DictReader(open(os.path.join(out, files["porosity_cells"]))))
    check(list(cells[0].keys()) == ["x_mm", "y_mm", "phi_s_pre", "phi_s_final", "delta_phi", "compacted", "band", "side"],
          f"{name}: porosity cells header")
    check(sum(c["band"] == "1" for c in cells) == b["band_cells"], f"{name}: band cells in the CSV match the block")
    check(all(c["band"] == "0" or float(c["delta_phi"]) >= b["threshold"] for c in cells),
          f"{name}: every band cell is compacted at the threshold")
    section = list(csv.reader(open(os.path.join(out, files["cross_section"]))))
    check(section[0] == ["id", "x_m", "y_m", "z_m", "radius_m", "crushed"] and len(section) > 50, f"{name}: cross-section particles")
for png in ("breakout_section.png", "breakout_section_th0015.png", "bond_density_th0015.png"):
    path = os.path.join(out, png)
    check(os.path.exists(path) and os.path.getsize(path) > 10000, f"figure {png} written")
# A title's {stress_*_MPa} placeholders take the far field the run holds (the servo targets), its
# {size_*_cm} ones the distance between the walls normal to the axis (here when the figure is
# drawn, after the drilling: the walls of the final state).
titles = {st["name"]: st.get("title") for st in summary["stages"] if st.get("type") == "figure"}
walls = summary["walls"]
size_x = 100 * (walls["xmax"]["position_m"][0] - walls["xmin"]["position_m"][0])
size_z = 100 * (walls["zmax"]["position_m"][2] - walls["zmin"]["position_m"][2])
check(titles.get("fig6") == f"quick specimen {size_x:.3g} × {size_z:.3g} cm, 4 mm hole, 50/30/20 MPa, bonds at 1/4 strength",
      f"the figure's title holds the run's far field and size ({size_x:.3g} × {size_z:.3g} cm): {titles.get('fig6')!r}")

# VTK: the collection lists both snapshots, four pieces each; every piece reads without an error.
messages = vtk.vtkStringOutputWindow()
vtk.vtkOutputWindow.SetInstance(messages)
pvd = ET.parse(os.path.join(out, "series.pvd")).getroot()
check(pvd.get("type") == "Collection", "series.pvd is a VTK collection")
entries = pvd.findall("./Collection/DataSet")
check(len(entries) == 8, f"series.pvd lists 8 pieces (2 snapshots × particles, bonds, walls, contacts): {len(entries)}")
times = sorted({float(e.get("timestep")) for e in entries})
check(len(times) == 2, "two snapshot times")
final_stage = [s for s in summary["stages"] if s["type"] == "vtk"][-1]


def piece(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    before = len(messages.GetOutput())
    reader.Update()
    check(len(messages.GetOutput()) == before, f"{os.path.basename(path)} read without a VTK error")
    return reader.GetOutput()


def arrays(data):
    return {data.GetArrayName(k): vtk_to_numpy(data.GetArray(k)) for k in range(data.GetNumberOfArrays())}


for e in entries:
    path = os.path.join(out, e.get("file"))
    check(os.path.exists(path) and piece(path).GetNumberOfPoints() > 0, f"{e.get('file')} exists and holds points")
p = piece(os.path.join(out, final_stage["files"]["particles"]))
n = p.GetNumberOfPoints()
check(n == summary["particles"], f"particles: {n} points = the final particle count {summary['particles']}")
pd = arrays(p.GetPointData())
for name, comps in (("id", 1), ("radius", 1), ("velocity", 3), ("angular_velocity", 3), ("stiffness_factor", 1),
                    ("crushed", 1), ("contact_radius", 1), ("stress", 9)):
    check(name in pd and pd[name].size == comps * n, f"particles: array {name} ({comps} per point)")
stress = pd["stress"].reshape(n, 9)
mean_p = (stress[:, 0] + stress[:, 4] + stress[:, 8]).sum() / (3 * n)
check(mean_p > 1e6, f"particles: mean particle stress compressive under the far field ({mean_p / 1e6:.1f} MPa)")
b = piece(os.path.join(out, final_stage["files"]["bonds"]))
bonds = summary["bonds"]
check(b.GetNumberOfLines() == bonds["intact"], "bonds: one line per intact bond")
check(b.GetNumberOfVerts() == bonds["broken_tension"] + bonds["broken_shear"], "bonds: one vertex per failure")
cd = arrays(b.GetCellData())
cells = b.GetNumberOfLines() + b.GetNumberOfVerts()
check("state" in cd and len(cd["state"]) == cells, "bonds: state per cell")
w = piece(os.path.join(out, final_stage["files"]["walls"]))
check(w.GetNumberOfPolys() == 6 and w.GetNumberOfPoints() == 24, "walls: six quads")
c = piece(os.path.join(out, final_stage["files"]["contacts"]))
check(c.GetNumberOfLines() == summary["contacts"], f"contacts: one line per contact ({summary['contacts']})")

# Every CSV of the run (history, crack and crushing logs, the breakout files) names its units.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import unitless_columns  # noqa: E402

for f in sorted(x for x in os.listdir(out) if x.endswith(".csv")):
    header = next(csv.reader(open(os.path.join(out, f))), [])
    bad = unitless_columns(header)
    check(header and not bad, f"{f}: every column carries a unit or is dimensionless" + (f"; not: {bad}" if bad else ""))
print(f"{len(failures)} failed")
sys.exit(1 if failures else 0)
