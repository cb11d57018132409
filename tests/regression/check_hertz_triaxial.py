#!/usr/bin/env python3
"""The quick triaxial with the Hertz–Mindlin law against the same test with the linear law
(docs/model.md §1.4): G and ν of quick-triaxial-hertz.toml were chosen so that E50 at σ3 = 5 MPa
matches the linear law's, which must hold within 20 %; and a Hertz aggregate stiffens with the
confinement (contact stiffness ∝ F_n^{1/3}), so its E50 falls more from 5 MPa to 0 than the
linear aggregate's, whose contact springs do not depend on the load.
Usage: check_hertz_triaxial.py HERTZ_RUN_DIR LINEAR_RUN_DIR"""
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, finish  # noqa: E402


def e50_by_confinement(run):
    summary = json.loads((pathlib.Path(run) / "summary.json").read_text())
    blocks = [s["triaxial"] for s in summary["stages"] if isinstance(s.get("triaxial"), dict)]
    expect(len(blocks) == 1, f"{run}: one triaxial stage")
    return {round(p["sigma3_Pa"] / 1e6): p["E50_Pa"] for p in blocks[0]["peaks"]}


hertz, linear = (e50_by_confinement(d) for d in sys.argv[1:3])
expect(set(hertz) >= {0, 5} and set(linear) >= {0, 5}, f"curves at 0 and 5 MPa (Hertz {sorted(hertz)}, linear {sorted(linear)})")
if set(hertz) >= {0, 5} and set(linear) >= {0, 5}:
    ratio = hertz[5] / linear[5]
    expect(abs(ratio - 1.0) <= 0.2, f"E50 at 5 MPa: Hertz {hertz[5] / 1e9:.3f} GPa, linear {linear[5] / 1e9:.3f} GPa (ratio {ratio:.3f}, within 20 %)")
    h, l = hertz[0] / hertz[5], linear[0] / linear[5]
    expect(h < l, f"E50(0)/E50(5 MPa): Hertz {h:.3f} below linear {l:.3f} (stiffening with confinement)")
finish()
