#!/usr/bin/env python3
"""Map of the compaction Δφ = φ_P − φ_F (docs/model.md §9 step 2, positive = compaction) of the
`breakout` stage's cells (porosity_cells.csv), with the hole, the ±window about σh and the band
cells outlined. With --control, a second panel shows the run's Δφ minus the control run's in the
same cell, i.e. the compaction that damage added to the elastic response (cells are matched by
their index on the 1-cell grid, which the two runs share up to the hole axis' sub-cell shift).
Usage: plot_delta_porosity.py RUN_DIR|breakout.json figure.png [TITLE] [--control CONTROL_DIR] [--limit 0.01]
                              [--extent MM] [--title T]
(the `figure` stage calls it with the run's breakout.json, the output and the title)."""
import argparse
import csv
import json
import pathlib
import textwrap

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Rectangle, Wedge  # noqa: E402


def load(run: pathlib.Path):
    report = json.loads((run / "breakout.json").read_text())
    rows = list(csv.DictReader(open(run / report["files"]["porosity_cells"])))
    h = report["geometry"]["cell_size_m"] * 1e3
    x0 = min(float(r["x_mm"]) for r in rows)
    y0 = min(float(r["y_mm"]) for r in rows)
    cells = {}
    for r in rows:
        key = (round((float(r["x_mm"]) - x0) / h), round((float(r["y_mm"]) - y0) / h))
        cells[key] = (float(r["x_mm"]), float(r["y_mm"]), float(r["delta_phi"]), r["band"] == "1")
    return report, cells, h


parser = argparse.ArgumentParser()
parser.add_argument("run", help="a run folder, or the breakout.json in it")
parser.add_argument("figure")
parser.add_argument("title_arg", nargs="?", default=None, metavar="TITLE")
parser.add_argument("--control")
parser.add_argument("--limit", type=float, default=0.01, help="colour scale ± limit of Δφ")
parser.add_argument("--extent", type=float, help="half-width [mm] of the plotted square about the hole axis")
parser.add_argument("--title", default="")
args = parser.parse_args()
if args.title_arg is not None:
    args.title = args.title_arg


def folder(path: str) -> pathlib.Path:
    p = pathlib.Path(path)
    return p.parent if p.is_file() else p


report, cells, h = load(folder(args.run))
panels = [("Δφ = φ_P − φ_F (compaction > 0)", {k: v[2] for k, v in cells.items()})]
if args.control:
    _, control, _ = load(folder(args.control))
    shared = cells.keys() & control.keys()
    panels.append(("Δφ − control run's Δφ (damage-induced)", {k: cells[k][2] - control[k][2] for k in shared}))

geometry = report["geometry"]
cx, cy = (1e3 * c for c in geometry["axis_m"])
a = 1e3 * geometry["hole_radius_m"]
window = geometry["window_half_width_deg"]
fig, axes = plt.subplots(1, len(panels), figsize=(6.2 * len(panels), 5.8), squeeze=False)
for ax, (label, values) in zip(axes[0], panels):
    # One mesh on the cells' index grid (a patch per cell takes minutes for the full-scale
    # 180 × 180 cells); cells the analysis has not (hole, outside the specimen) stay blank.
    i_lo = min(k[0] for k in values)
    j_lo = min(k[1] for k in values)
    grid = np.full((max(k[1] for k in values) - j_lo + 1, max(k[0] for k in values) - i_lo + 1), np.nan)
    for (i, j), value in values.items():
        grid[j - j_lo, i - i_lo] = value
    key0 = next(iter(values))
    x_first = cells[key0][0] - (key0[0] - i_lo) * h
    y_first = cells[key0][1] - (key0[1] - j_lo) * h
    x_edges = x_first - h / 2 + h * np.arange(grid.shape[1] + 1)
    y_edges = y_first - h / 2 + h * np.arange(grid.shape[0] + 1)
    ax.pcolormesh(x_edges, y_edges, np.ma.masked_invalid(grid), cmap="RdBu_r", vmin=-args.limit, vmax=args.limit,
                  shading="flat")
    for key, (x, y, _, band) in cells.items():
        if band:
            ax.add_patch(Rectangle((x - h / 2, y - h / 2), h, h, fill=False, edgecolor="k", linewidth=0.6))
    reach = max(abs(v[0] - cx) for v in cells.values()) + h
    for centre in (90.0, -90.0):
        ax.add_patch(Wedge((cx, cy), reach, centre - window, centre + window, fill=False, linestyle=":",
                           edgecolor="0.4", linewidth=0.8))
    ax.add_patch(Circle((cx, cy), a, facecolor="white", edgecolor="k", linewidth=1.0, zorder=3))
    xs = [v[0] for v in cells.values()]
    ys = [v[1] for v in cells.values()]
    if args.extent:
        ax.set_xlim(cx - args.extent, cx + args.extent)
        ax.set_ylim(cy - args.extent, cy + args.extent)
    else:
        ax.set_xlim(min(xs) - h, max(xs) + h)
        ax.set_ylim(min(ys) - h, max(ys) + h)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]  (σH along x)")
    ax.set_ylabel("y [mm]  (σh along y)")
    ax.set_title(label, fontsize=10)
    mappable = plt.cm.ScalarMappable(cmap="RdBu_r", norm=plt.Normalize(-args.limit, args.limit))
    fig.colorbar(mappable, ax=ax, shrink=0.8, label="Δφ")
band = (f"band L/r = {report['length_over_radius']:.2f}" if report["band_found"]
        else "no band: " + report.get("band_reason", ""))
caption = f"Δφ_th = {report['threshold']:.4g}; {band}; outlined: band cells; dotted: ±{window:g}° about σh"
width = 60 * len(panels) + 20
title = args.title + ("\n" if args.title else "") + "\n".join(textwrap.wrap(caption, width))
fig.suptitle(title, fontsize=8.5)
fig.tight_layout()
fig.savefig(args.figure, dpi=110)
print(f"{args.figure}: {len(cells)} cells, largest Δφ {max(v[2] for v in cells.values()):.4f}")
