#!/usr/bin/env python3
"""Porosity against isotropic stress for runs of examples/hydrostatic-crushing.toml: the
specimen's Love–Weber porosity (physics.md §7.3) after each servo level, loading and unloading,
and the fraction of grains crushed on loading, one curve per run (its crushing settings in the
legend). Usage: plot_compaction.py figure.png RUN_DIR [RUN_DIR …]"""
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

if len(sys.argv) < 3:
    sys.exit(f"usage: {sys.argv[0]} figure.png RUN_DIR [RUN_DIR …]")


def label(run: pathlib.Path, summary: dict) -> str:
    stages = summary["stages"]
    crushing = next((s for s in stages if s["type"] == "crushing"), {})
    failure = next((s for s in stages if s["type"] == "bond_strength"), {})
    if not crushing.get("enabled", False):
        text = "no crushing"
    else:
        resolved = (run / "scenario.resolved.toml").read_text()
        recovery = next((ln.split("=")[1].strip().strip("'\"") for ln in resolved.splitlines()
                         if ln.startswith("recovery =")), "?")
        drop = next((ln.split("=")[1].strip() for ln in resolved.splitlines()
                     if ln.startswith("recovery_porosity_drop =")), "?")
        text = f"crushing, recovery {recovery}" + (f" (Δφ_rec {float(drop):.3g})" if recovery != "none" else "")
    return text + ("" if failure.get("failure", False) else ", bonds unbreakable")


fig, (ax_phi, ax_crushed) = plt.subplots(1, 2, figsize=(11, 4.5))
for arg in sys.argv[2:]:
    run = pathlib.Path(arg)
    summary = json.loads((run / "summary.json").read_text())
    crushed_by_stage = summary.get("crushing", {}).get("crushed_by_stage", {})
    n = summary["particles"]
    load_p, load_phi, unload_p, unload_phi, crushed_p, crushed_fraction = [], [], [], [], [], []
    crushed = 0
    previous = None
    for stage in summary["stages"]:
        if stage["type"] == "servo":
            previous = stage["name"]
            crushed += crushed_by_stage.get(previous, 0)
        if stage["type"] != "measure" or previous is None:
            continue
        kind, level = previous.split("-", 1)
        p = float(level.removesuffix("MPa"))
        (load_p if kind == "load" else unload_p).append(p)
        (load_phi if kind == "load" else unload_phi).append(stage["mean_porosity"])
        if kind == "load":
            crushed_p.append(p)
            crushed_fraction.append(crushed / n)
    text = label(run, summary)
    line, = ax_phi.plot(load_p, load_phi, "o-", label=text + ": loading")
    if unload_p:
        ax_phi.plot([load_p[-1]] + unload_p, [load_phi[-1]] + unload_phi, "s--", color=line.get_color(),
                    label=text + ": unloading")
    ax_crushed.plot(crushed_p, crushed_fraction, "o-", color=line.get_color(), label=text)
ax_phi.set_xlabel("isotropic stress p [MPa]")
ax_phi.set_ylabel("specimen porosity")
ax_phi.grid(alpha=0.3)
ax_phi.legend(fontsize=7)
ax_phi.set_title("porosity under isotropic loading and unloading", fontsize=10)
ax_crushed.set_xlabel("isotropic stress p on loading [MPa]")
ax_crushed.set_ylabel("fraction of the grains crushed")
ax_crushed.set_ylim(0, 1)
ax_crushed.grid(alpha=0.3)
ax_crushed.set_title("grains crushed (σ_ch = F_max/D² ≥ σ_crush)", fontsize=10)
fig.tight_layout()
fig.savefig(sys.argv[1], dpi=110)
