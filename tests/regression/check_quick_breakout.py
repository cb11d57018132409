#!/usr/bin/env python3
"""Checks the quick breakout (examples/quick-breakout.toml) and its control run against issue 6's
quick-case acceptance (physics.md §9): the damage after the pre-drilling state lies along σh
(orientation within 15° of 90°), bonds broke and grains crushed after it, a band is found with
L/r > 1.3, and the control run (no bond failure, no crushing) finds no band or one less than half
as long. The band porosity against the specimen's initial porosity is printed, not asserted: at
this scale the cells next to the hole wall are loosened by the cut itself (see README).
Usage: check_quick_breakout.py RUN_DIR CONTROL_DIR"""
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, finish  # noqa: E402

run = json.loads((pathlib.Path(sys.argv[1]) / "summary.json").read_text())["breakout"]
control = json.loads((pathlib.Path(sys.argv[2]) / "summary.json").read_text())["breakout"]


orientation = run["orientation_deg"]
expect(orientation is not None and abs(orientation - 90.0) <= 15.0,
       f"damage orientation {orientation} within 15° of 90° (along σh)")
broken = run["broken_bonds_tension"] + run["broken_bonds_shear"]
expect(broken > 0, f"{broken} bonds broken after the pre-drilling state")
expect(run["crushed_total"] > 0, f"{run['crushed_total']} grains crushed after the pre-drilling state")
expect(run["band_found"], f"a band is found ({run.get('band_reason', '')})")
lr = run["length_over_radius"] or 0.0
expect(lr > 1.3, f"L/r = {lr:.3f} > 1.3")
clr = control["length_over_radius"] if control["band_found"] else 0.0
expect(control["broken_bonds_tension"] + control["broken_bonds_shear"] == 0 and control["crushed_total"] == 0,
       "the control run breaks no bond and crushes no grain")
expect(not control["band_found"] or clr < 0.5 * lr,
       f"control run: band_found = {control['band_found']}, L/r = {clr} (< half of {lr:.3f})"
       + ("" if control["band_found"] else f"; reason: {control['band_reason']}"))
print(f"     band porosity {run['band_porosity']}, same cells before drilling {run['band_porosity_before']}, "
      f"specimen {run['initial_porosity']:.4f}")
finish()
