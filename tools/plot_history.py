#!/usr/bin/env python3
"""The run's history against the step (history.csv): the mean wall stress of each axis (MPa,
compression positive), the unbalanced-force ratio R_unb (log scale, with the 0.01 equilibrium
limit of docs/model.md §5.5), and the damage so far (grains crushed, bonds broken). Stages are
marked by vertical lines with their names.
Usage: plot_history.py history.csv figure.png [TITLE]"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

if len(sys.argv) < 3:
    sys.exit(__doc__)
rows = list(csv.DictReader(open(sys.argv[1])))
if not rows:
    sys.exit(f"{sys.argv[1]}: no history rows")
title = sys.argv[3] if len(sys.argv) > 3 else ""
step = [int(r["step"]) for r in rows]
walls = [k for k in rows[0] if k.startswith("stress_") and k.endswith("_Pa")]
axes_of = {}
for w in walls:
    name = w[len("stress_"):-len("_Pa")]
    axis = name[0] if name[:1] in "xyz" and name[1:] in ("min", "max") else name
    axes_of.setdefault(axis, []).append(w)

fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(8.5, 8.0), sharex=True)
labels = {"x": "x (σH)", "y": "y (σh)", "z": "z (σv)"}
for axis, cols in axes_of.items():
    a1.plot(step, [sum(float(r[c]) for c in cols) / len(cols) / 1e6 for r in rows], label=labels.get(axis, axis))
a1.set_ylabel("wall stress [MPa]")
a1.legend(loc="best", fontsize=8)
ratio = [float(r["unbalanced_ratio"]) for r in rows]
a2.semilogy(step, [max(v, 1e-8) for v in ratio], color="k", linewidth=0.8)
a2.axhline(0.01, color="tab:red", linestyle="--", linewidth=0.8, label="R_unb = 0.01")
a2.set_ylabel("R_unb")
a2.legend(loc="best", fontsize=8)
if "crushed" in rows[0]:
    a3.plot(step, [int(r["crushed"]) for r in rows], label="grains crushed", color="k")
    a3.plot(step, [int(r["broken_bonds"]) for r in rows], label="bonds broken", color="tab:red")
    a3.legend(loc="best", fontsize=8)
a3.set_ylabel("damage (count)")
a3.set_xlabel("step")
# Stage boundaries: the first row of every stage after the first.
previous = None
for s, r in zip(step, rows):
    if r["stage"] != previous:
        for ax in (a1, a2, a3):
            ax.axvline(s, color="0.7", linewidth=0.6)
        a1.annotate(r["stage"], (s, 1.0), xycoords=("data", "axes fraction"), rotation=90, fontsize=6,
                    va="top", ha="right", color="0.3")
        previous = r["stage"]
fig.suptitle(title or "history", fontsize=10)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
