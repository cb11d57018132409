#!/usr/bin/env python3
"""Figure like the study's Fig. 4: DEM stresses around the borehole wall (points) against the
Kirsch solution (lines), from the wall_stress.csv a `measure` stage writes.
Usage: plot_wall_stress.py wall_stress.csv figure.png [title]"""
import csv
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = list(csv.DictReader(open(sys.argv[1])))
theta = [float(r["theta_deg"]) for r in rows]
fig, ax = plt.subplots(figsize=(9, 4.5))
for key, label, colour, marker in (("stt", r"$\sigma_{\theta\theta}$", "tab:red", "o"),
                                   ("szz", r"$\sigma_{zz}$", "tab:blue", "s"),
                                   ("srr", r"$\sigma_{rr}$", "tab:green", "^")):
    ax.plot(theta, [float(r[key + "_dem_MPa"]) for r in rows], marker, color=colour, label=label + " DEM")
    if key + "_analytic_MPa" in rows[0]:
        ax.plot(theta, [float(r[key + "_analytic_MPa"]) for r in rows], "-", color=colour,
                label=label + " Kirsch (sector mean)")
r_in, r_out = float(rows[0]["r_inner_m"]) * 1e3, float(rows[0]["r_outer_m"]) * 1e3
ax.set_xlabel(r"$\theta$ from $\sigma_H$ (x) [deg]")
ax.set_ylabel("stress [MPa], compression positive")
ax.set_xlim(0, 180)
ax.set_xticks(range(0, 181, 30))
ax.grid(alpha=0.3)
ax.set_title("\n".join(textwrap.wrap(sys.argv[3] if len(sys.argv) > 3 else f"stresses in {r_in:.1f}-{r_out:.1f} mm from the hole axis", 70)), fontsize=10)
ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=150)
