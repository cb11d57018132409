#!/usr/bin/env python3
"""Figure like the study's Fig. 5: DEM ring averages of sigma_r, sigma_theta, sigma_z (points,
horizontal bars = ring extent) against the analytic field averaged over the same rings (open
markers) and, for Risnes et al. (1982), its continuous profile (lines, <stem>_analytic.csv beside
the CSV), from the CSV a `measure` stage with regions = "rings" writes.
Usage: plot_radial_profile.py radial_profile.csv figure.png [title]"""
import csv
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = list(csv.DictReader(open(sys.argv[1])))
stem, ext = os.path.splitext(sys.argv[1])
curve_file = stem + "_analytic" + ext
curve = list(csv.DictReader(open(curve_file))) if os.path.exists(curve_file) else []
r = [float(x["r_mm"]) for x in rows]
half = [0.5 * (float(x["r_outer_m"]) - float(x["r_inner_m"])) * 1e3 for x in rows]
fig, ax = plt.subplots(figsize=(9, 4.5))
for key, label, colour, marker in (("st", r"$\sigma_\theta$", "tab:red", "o"),
                                   ("sr", r"$\sigma_r$", "tab:green", "^"),
                                   ("sz", r"$\sigma_z$", "tab:blue", "s")):
    ax.errorbar(r, [float(x[key + "_dem_MPa"]) for x in rows], xerr=half, fmt=marker, color=colour,
                capsize=2, label=label + " DEM (ring mean)")
    if key + "_analytic_MPa" in rows[0]:
        ax.plot(r, [float(x[key + "_analytic_MPa"]) for x in rows], marker, mfc="none", color=colour, alpha=0.6,
                label="analytic (ring mean)" if key == "st" else None)
    if curve:
        ax.plot([float(c["r_mm"]) for c in curve], [float(c[key + "_MPa"]) for c in curve], "-", color=colour,
                label=label + " Risnes")
if curve:
    st = [float(c["st_MPa"]) for c in curve]
    rc = float(curve[st.index(max(st))]["r_mm"])
    ax.axvline(rc, color="grey", ls="--", lw=1)
    ax.annotate(f"$R_c$ = {rc:.2f} mm", (rc, max(st)), xytext=(6, -12), textcoords="offset points",
                fontsize=8, color="grey")
ax.set_xlabel("distance from the hole axis r [mm]")
ax.set_ylabel("stress [MPa], compression positive")
ax.set_xlim(0, max(float(x["r_outer_m"]) * 1e3 for x in rows) * 1.02)
ax.grid(alpha=0.3)
ax.set_title("\n".join(textwrap.wrap(sys.argv[3] if len(sys.argv) > 3 else "radial stress profile", 70)), fontsize=10)
ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=150)
