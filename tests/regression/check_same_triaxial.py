#!/usr/bin/env python3
"""The triaxial stage gives the same results whatever the thread count: with several threads the
confinements run side by side, one thread each (src/stage/TriaxialStage.cpp), and the force sums
have a fixed order (README, "Determinism"). Compares two runs of one scenario byte for byte:
every triaxial_*.csv, triaxial.json and cracks.csv, and summary.json's triaxial block.
Usage: check_same_triaxial.py RUN_DIR OTHER_RUN_DIR"""
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, finish  # noqa: E402

a, b = (pathlib.Path(p) for p in sys.argv[1:3])
curves = sorted(p.name for p in a.glob("triaxial_*.csv"))
expect(len(curves) >= 2, f"{len(curves)} confinement curves in {a}")
for name in curves + ["triaxial.json", "cracks.csv"]:
    expect((b / name).exists() and (a / name).read_bytes() == (b / name).read_bytes(), f"{name} identical")
block = lambda d: json.loads((d / "summary.json").read_text()).get("triaxial")  # noqa: E731
expect(block(a) is not None and block(a) == block(b), "summary.json's triaxial block identical")
finish()
