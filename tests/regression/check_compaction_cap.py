#!/usr/bin/env python3
"""The compaction cap of repacking fragments (crushed_radius_factor, README "Breakout"): after an
isotropic load to 70 MPa and back to 10 MPa, the run with the study's crushing (stiffness halved,
recovering) keeps almost none of its compaction, the run whose crushed grains' contact radius
shrinks keeps much of it, and both crushed most grains.
Both runs' crushing_onset stage must agree with the onset read independently from history.csv.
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


def onset_from_history(run: str, fraction: float, grains: int):
    """The mean wall stress at which `fraction` of the grains had crushed, linear between the two
    history rows that bracket it: an independent reading of what the crushing_onset stage reports."""
    import csv
    rows = list(csv.DictReader(open(pathlib.Path(run) / "history.csv")))
    stress_columns = [k for k in rows[0] if k.startswith("stress_") and k.endswith("_Pa")]
    target = fraction * grains
    previous = None
    for r in rows:
        mean = sum(float(r[k]) for k in stress_columns) / len(stress_columns)
        crushed = float(r["crushed"])
        if crushed >= target:
            if previous is None or crushed == previous[1]:
                return mean
            t = (target - previous[1]) / (crushed - previous[1])
            return previous[0] + t * (mean - previous[0])
        previous = (mean, crushed)
    return None


for run in sys.argv[1:3]:
    summary = json.loads((pathlib.Path(run) / "summary.json").read_text())
    onset = next(s for s in summary["stages"] if s["type"] == "crushing_onset")
    stresses = []
    for e in onset["onset"]:
        mine = onset_from_history(run, e["fraction"], onset["grains"])
        expect(mine is not None and e["mean_stress_Pa"] is not None
               and abs(mine - e["mean_stress_Pa"]) <= 1e-9 * abs(mine),
               f"{run}: {100 * e['fraction']:g} % crushed at {e['mean_stress_Pa']} Pa, read from history.csv: {mine}")
        stresses.append(e["mean_stress_Pa"] or 0.0)
    expect(0.0 < stresses[0] < stresses[1] < stresses[2] < 70.5e6,
           f"{run}: the onsets rise with the fraction and lie below the 70 MPa load ({stresses})")
finish()
