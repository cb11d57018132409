#!/usr/bin/env python3
"""The compaction cap of repacking fragments (crushed_radius_factor, README "Breakout"): after an
isotropic load to 70 MPa and back to 10 MPa, the run with the study's crushing (stiffness halved,
recovering) keeps almost none of its compaction, the run whose crushed grains' contact radius
shrinks keeps much of it, and both crushed most grains.
  check_compaction_cap.py STUDY_RUN REPACKING_RUN"""
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, finish  # noqa: E402


def permanent_compaction(run: str):
    summary = json.loads((pathlib.Path(run) / "summary.json").read_text())
    phi = {s["name"]: s["mean_porosity"] for s in summary["stages"] if s["type"] == "measure"}
    crushed = summary["crushing"]["crushed"] / summary["particles"]
    return phi["porosity-load-10MPa"] - phi["porosity-unload-10MPa"], crushed


study, study_crushed = permanent_compaction(sys.argv[1])
repacking, repacking_crushed = permanent_compaction(sys.argv[2])
expect(study_crushed > 0.5 and repacking_crushed > 0.5,
       f"most grains crushed at 70 MPa ({study_crushed:.2f}, {repacking_crushed:.2f})")
# Elastic softening: the porosity returns to within a few thousandths (0.0003 measured).
expect(abs(study) < 0.005, f"study's crushing: permanent compaction {study:.4f} < 0.005")
# A 5 % smaller contact radius for every grain, contacts kept, shrinks the packing by 5 % in each
# direction: φ from 0.392 to 1 − 0.608/0.95³ = 0.291, so at most about 0.10 (0.06–0.07 measured).
expect(repacking > 0.02, f"repacking fragments: permanent compaction {repacking:.4f} > 0.02")
finish()
