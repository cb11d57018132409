#!/usr/bin/env python3
"""Figure like the study's Fig. 3: deviatoric stress q = σ1 − σ3 against axial strain for every
confining stress of a `triaxial` stage (left), and volumetric strain against axial strain
(right; compression positive, so dilation is negative), from the triaxial.json the stage writes.
Usage: plot_triaxial.py triaxial.json figure.png [title]"""
import csv
import json
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

report = json.load(open(sys.argv[1]))
folder = os.path.dirname(os.path.abspath(sys.argv[1]))
fig, (ax_q, ax_v) = plt.subplots(1, 2, figsize=(12, 4.8))
colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
for k, peak in enumerate(report["peaks"]):
    rows = list(csv.DictReader(open(os.path.join(folder, peak["file"]))))
    ea = [100.0 * float(r["axial_strain"]) for r in rows]
    q = [float(r["deviatoric_stress_Pa"]) / 1e6 for r in rows]
    ev = [100.0 * float(r["volumetric_strain"]) for r in rows]
    colour = colours[k % len(colours)]
    label = rf"$\sigma_3$ = {peak['sigma3_Pa'] / 1e6:g} MPa"
    ax_q.plot(ea, q, "-", color=colour, label=label)
    ax_q.plot([100.0 * peak["axial_strain_at_peak"]], [peak["peak_deviatoric_stress_Pa"] / 1e6], "o", color=colour)
    ax_v.plot(ea, ev, "-", color=colour, label=label)
ax_q.set_xlabel(r"axial strain $\varepsilon_a$ [%]")
ax_q.set_ylabel(r"deviatoric stress $q = \sigma_1 - \sigma_3$ [MPa]")
ax_v.set_xlabel(r"axial strain $\varepsilon_a$ [%]")
ax_v.set_ylabel(r"volumetric strain $\varepsilon_v$ [%] (compaction > 0)")
ax_v.axhline(0.0, color="0.5", lw=0.8)
for ax in (ax_q, ax_v):
    ax.grid(alpha=0.3)
    ax.set_xlim(left=0.0)
if "cohesion_Pa" in report:
    fit = (f"Mohr-Coulomb fit of the peaks: c = {report['cohesion_Pa'] / 1e6:.2f} MPa, "
           f"phi = {report['friction_angle_deg']:.1f} deg, C0 = {report['uniaxial_strength_Pa'] / 1e6:.1f} MPa")
else:
    fit = "one confining stress: no Mohr-Coulomb fit"
title = sys.argv[3] if len(sys.argv) > 3 and sys.argv[3] else "triaxial compression"
fig.suptitle("\n".join(textwrap.wrap(f"{title}. {fit}", 110)), fontsize=10)
ax_v.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), title="peaks: dots (left)", title_fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=150)
