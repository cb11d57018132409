#!/usr/bin/env python3
"""Figure like the study's Fig. 6: a horizontal cross-section of the final state through the
plane the breakout stage chose (mid-height by default). Grains cut by the plane are drawn to
scale (the circle where the sphere meets the plane): intact yellow, crushed black. Bond failures
after the pre-drilling state are marked at their contact points (red tension, blue shear),
projected from the whole height. The hole, the band cells of docs/model.md §9 (outlined) and the
far-field axes σH (x) and σh (y) are drawn.
Usage: plot_breakout_section.py breakout.json figure.png [title]"""
import csv
import json
import math
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection, PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

report = json.load(open(sys.argv[1]))
folder = os.path.dirname(os.path.abspath(sys.argv[1]))
geo, files = report["geometry"], report["files"]
x0, y0 = geo["axis_m"]
a = geo["hole_radius_m"]
h = geo["cell_size_m"]
z_cut = geo["section_z_m"]
ext = geo["extent_m"]
mm = 1e3

# View: the hole and the band with a margin, inside the specimen.
reach = max([4 * a] + [1.3 * report[k] for k in ("length_plus_m", "length_minus_m") if report.get(k)])
lo_x, hi_x = max(ext[0], x0 - reach), min(ext[2], x0 + reach)
lo_y, hi_y = max(ext[1], y0 - reach), min(ext[3], y0 + reach)

fig, ax = plt.subplots(figsize=(7.5, 8.2))
intact, crushed = [], []
for r in csv.DictReader(open(os.path.join(folder, files["cross_section"]))):
    x, y, z, rad = (float(r[k]) for k in ("x_m", "y_m", "z_m", "radius_m"))
    if not (lo_x - rad <= x <= hi_x + rad and lo_y - rad <= y <= hi_y + rad):
        continue
    cut = math.sqrt(max(rad * rad - (z - z_cut) ** 2, 0.0))
    (crushed if r["crushed"] == "1" else intact).append(Circle(((x - x0) * mm, (y - y0) * mm), cut * mm))
ax.add_collection(PatchCollection(intact, facecolor="#f3d34a", edgecolor="#7a6a20", linewidth=0.3))
if crushed:
    ax.add_collection(PatchCollection(crushed, facecolor="black", edgecolor="black", linewidth=0.3))
# Legend entries for the grain states (collections have none of their own).
ax.plot([], [], "o", color="#f3d34a", markeredgecolor="#7a6a20", label=f"intact grain ({len(intact)} cut)")
ax.plot([], [], "o", color="black", label=f"crushed grain ({len(crushed)} cut)")

# Band cells: the outline of their union (edges between a band cell and a non-band cell).
band = set()
for r in csv.DictReader(open(os.path.join(folder, files["porosity_cells"]))):
    if r["band"] == "1":
        band.add((round((float(r["x_mm"]) - x0 * mm) / (h * mm) - 0.5), round((float(r["y_mm"]) - y0 * mm) / (h * mm) - 0.5)))
H = h * mm
segments = []
for i, j in band:
    if (i - 1, j) not in band:
        segments.append([(i * H, j * H), (i * H, (j + 1) * H)])
    if (i + 1, j) not in band:
        segments.append([((i + 1) * H, j * H), ((i + 1) * H, (j + 1) * H)])
    if (i, j - 1) not in band:
        segments.append([(i * H, j * H), ((i + 1) * H, j * H)])
    if (i, j + 1) not in band:
        segments.append([(i * H, (j + 1) * H), ((i + 1) * H, (j + 1) * H)])
if segments:
    ax.add_collection(LineCollection(segments, colors="#1b9e3e", linewidths=1.4, label="band cells (§9)"))

# Damage after the pre-drilling state.
marks = {"tension": ([], [], "red", "bond break, tension"), "shear": ([], [], "blue", "bond break, shear")}
for r in csv.DictReader(open(os.path.join(folder, files["damage"]))):
    if r["kind"] in marks:
        marks[r["kind"]][0].append((float(r["x_m"]) - x0) * mm)
        marks[r["kind"]][1].append((float(r["y_m"]) - y0) * mm)
for xs, ys, colour, label in marks.values():
    ax.plot(xs, ys, "x", color=colour, markersize=3.5, markeredgewidth=1.0, label=f"{label} ({len(xs)})")

ax.add_patch(Circle((0, 0), a * mm, fill=False, edgecolor="black", linestyle="--", linewidth=1.2))
ax.set_xlim((lo_x - x0) * mm, (hi_x - x0) * mm)
ax.set_ylim((lo_y - y0) * mm, (hi_y - y0) * mm)
ax.set_aspect("equal")
ax.set_xlabel(r"$x - x_0$ [mm]  (along $\sigma_H$)")
ax.set_ylabel(r"$y - y_0$ [mm]  (along $\sigma_h$)")
# Far-field axes: arrows outside the view, pressing on its edges, so no particle hides them
w, t = ax.get_xlim(), ax.get_ylim()
arrow = dict(arrowstyle="->", color="black", linewidth=1.5)
# (right and top only: the left and bottom edges carry the tick labels)
ax.annotate("", xy=(1.005 * w[1], 0), xytext=(1.12 * w[1], 0), arrowprops=arrow, annotation_clip=False)
ax.annotate("", xy=(0, 1.005 * t[1]), xytext=(0, 1.12 * t[1]), arrowprops=arrow, annotation_clip=False)
ax.text(1.06 * w[1], 0.03 * t[1], r"$\sigma_H$", fontsize=13, ha="center", va="bottom", clip_on=False)
ax.text(0.03 * w[1], 1.06 * t[1], r"$\sigma_h$", fontsize=13, ha="left", va="center", clip_on=False)

def fmt_mm(v):
    return "–" if v is None else f"{v * mm:.1f} mm"

ff = report.get("far_field_Pa") or {}
far = (f"far field σH/σv/σh = {ff['x'] / 1e6:.0f}/{ff['z'] / 1e6:.0f}/{ff['y'] / 1e6:.0f} MPa, "
       if all(k in ff for k in "xyz") else "")
lines = [f"{far}hole radius a = {a * mm:.2f} mm; cut at z = {z_cut * mm:.1f} mm; damage after the pre-drilling "
         f"state, whole height; Δφ threshold {report['threshold']:g}"]
if report["band_found"]:
    lines.append(f"L = {fmt_mm(report['length_m'])} (L/a = {report['length_over_radius']:.2f}), "
                 f"L+ = {fmt_mm(report['length_plus_m'])}, L- = {fmt_mm(report['length_minus_m'])}")
    wm, ws = report["width_mean_m"], report["width_sd_m"]
    before, phi0 = report["band_porosity_before"], report["initial_porosity"]
    verdict = "compacted" if report["band_porosity"] < before else "not compacted"
    lines.append(f"width = {fmt_mm(wm)} ± {fmt_mm(ws)}; band φ = {report['band_porosity']:.3f}: "
                 f"{report['band_porosity'] - before:+.3f} against the same cells before drilling ({verdict}), "
                 f"{report['band_porosity'] - phi0:+.3f} against the specimen's {phi0:.3f}")
else:
    lines += textwrap.wrap("no band: " + report["band_reason"], 100)
if report.get("orientation_deg") is not None:
    lines.append(f"damage axis {report['orientation_deg']:.0f}° from σH")
fig.subplots_adjust(bottom=0.16)
fig.text(0.02, 0.01, "\n".join(lines), fontsize=7, va="bottom")
ax.legend(loc="upper right", fontsize=7, framealpha=0.85)
ax.set_title(sys.argv[3] if len(sys.argv) > 3 and sys.argv[3] else "breakout cross-section", fontsize=10, pad=30)
fig.savefig(sys.argv[2], dpi=150, bbox_inches="tight")
