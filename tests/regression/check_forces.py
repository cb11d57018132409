#!/usr/bin/env python3
"""Checks the force tables of a `forces` stage (docs/user-guide.md) against the run's summary.json
and against closed forms computed here, on the run of tests/regression/scenarios/forces-vtk.toml
(its last `forces` stage is taken right before summary.json's state):
- every touching or bonded contact is one row (summary.json's `contacts`), each wall's rows are its
  `contacts`; a wall's rows sum to its force (−Σ f = force_N) and their normal forces over the
  wall's area from the summary's wall positions give its stress (docs/model.md §4.3);
- a row's force is its normal plus shear force of the contact law, plus for a bonded row the force
  of its bond in the bond table (F̄_n n + F̄_s, §2.3); F_n ≥ 0, |F_s| ≤ μ F_n (μ = 0.5 of the
  scenario, walls frictionless) and = μ F_n where the row says sliding (§1.1);
- every installed bond is one row with its state (the summary's counts); an intact bond's σ̄_max
  and τ̄_max are −F̄_n/Ā + β|M̄_b|R̄/Ī and |F̄_s|/Ā + β|M̄_t|R̄/J̄ with Ā = πR̄², Ī = πR̄⁴/4, J̄ = 2Ī,
  β = 1 (§2.4), M̄_t is along n; a bond that is not intact carries nothing.

  check_forces.py RUN_DIR"""
import csv
import json
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, expect_unit_columns_in, finish  # noqa: E402

out = pathlib.Path(sys.argv[1])
summary = json.loads((out / "summary.json").read_text())
forces = [s for s in summary["stages"] if s["type"] == "forces"]
expect(len(forces) == 2, f"two forces stages reported ({len(forces)})")
last = forces[-1]
contacts = list(csv.DictReader(open(out / last["files"]["contacts"])))
bonds = list(csv.DictReader(open(out / last["files"]["bonds"])))
MU = 0.5


def vec(row, *columns):
    return [float(row[c]) for c in columns]


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def close(a, b, scale, rel=1e-12):
    return abs(a - b) <= rel * scale


# ---- contacts ----
expect(len(contacts) == summary["contacts"] == last["contacts"],
       f"one row per touching or bonded contact: {len(contacts)} rows, summary {summary['contacts']}")
walls = summary["walls"]
pos = {name: w["position_m"] for name, w in walls.items()}
length = [pos[f"{a}max"][k] - pos[f"{a}min"][k] for k, a in enumerate("xyz")]
area = {f"{a}{side}": length[(k + 1) % 3] * length[(k + 2) % 3] for k, a in enumerate("xyz") for side in ("min", "max")}
for name, w in sorted(walls.items()):
    rows = [r for r in contacts if r["wall"] == name]
    expect(len(rows) == w["contacts"], f"wall {name}: {len(rows)} rows, {w['contacts']} contacts in the summary")
    on_wall = [-sum(float(r[c]) for r in rows) for c in ("fx_N", "fy_N", "fz_N")]
    scale = sum(norm(vec(r, "fx_N", "fy_N", "fz_N")) for r in rows)
    expect(all(close(on_wall[k], w["force_N"][k], scale) for k in range(3)),
           f"wall {name}: -sum of its rows' forces {on_wall} = force_N {w['force_N']}")
    fn = sum(float(r["fn_N"]) for r in rows)
    expect(close(fn / area[name], w["stress_Pa"], w["stress_Pa"]),
           f"wall {name}: sum F_n / A = {fn / area[name]:.12g} Pa = stress_Pa {w['stress_Pa']:.12g}")
    expect(all(r["id_a"] == "" and r["bonded"] == "0" and norm(vec(r, "fsx_N", "fsy_N", "fsz_N")) == 0.0 for r in rows),
           f"wall {name}: the wall plays A, no bond, no shear force (frictionless)")

bond_of = {(b["id_a"], b["id_b"]): b for b in bonds}
bad_sum, bad_law, bad_bond = [], [], []
for r in contacts:
    f = vec(r, "fx_N", "fy_N", "fz_N")
    fn_vec = vec(r, "fnx_N", "fny_N", "fnz_N")
    fs_vec = vec(r, "fsx_N", "fsy_N", "fsz_N")
    fn, fs = float(r["fn_N"]), float(r["fs_N"])
    law = [fn_vec[k] + fs_vec[k] for k in range(3)]
    scale = norm(f) + norm(law)
    if r["bonded"] == "1":
        b = bond_of[(r["id_a"], r["id_b"])]
        n = vec(b, "nx", "ny", "nz")
        bond = [float(b["fn_N"]) * n[k] + float(b[c]) for k, c in enumerate(("fsx_N", "fsy_N", "fsz_N"))]
        if not all(close(f[k], law[k] + bond[k], scale + norm(bond), 1e-9) for k in range(3)):
            bad_bond.append((r["id_a"], r["id_b"]))
    elif not all(close(f[k], law[k], scale) for k in range(3)):
        bad_sum.append((r["id_a"], r["id_b"], r["wall"]))
    limit = MU * fn if r["wall"] == "" else 0.0
    if not (fn >= 0.0 and close(norm(fn_vec), fn, fn) and close(norm(fs_vec), fs, fs + 1e-300)
            and fs <= limit * (1 + 1e-9) + 1e-300 and (r["sliding"] == "0" or r["bonded"] == "1" or close(fs, limit, limit, 1e-9))):
        bad_law.append((r["id_a"], r["id_b"], r["wall"], fn, fs))
expect(not bad_sum, f"unbonded rows: force = normal + shear force of the law ({len(bad_sum)} differ: {bad_sum[:3]})")
expect(not bad_bond, f"bonded rows: force = law + the bond's F̄_n n + F̄_s of the bond table ({len(bad_bond)} differ: {bad_bond[:3]})")
expect(not bad_law, f"F_n >= 0, |F_s| <= mu F_n, = mu F_n when sliding ({len(bad_law)} not: {bad_law[:3]})")
ball = [r for r in contacts if r["wall"] == ""]
expect(all(int(r["id_a"]) < int(r["id_b"]) for r in ball), "ball-ball rows: A has the lower id (docs/model.md §0.3)")
# The sliding flag must take both values where the shear is mobilised: the loaded state (the first
# forces stage; about 3 % of its ball-ball contacts slide). After unloading, the last state holds a
# sliding contact or none, depending on the last bits of the run. Its sliding rows must sit on the
# Coulomb limit, like those of the last state above.
loaded_ball = [r for r in csv.DictReader(open(out / forces[0]["files"]["contacts"])) if r["wall"] == ""]
sliding = [r for r in loaded_ball if r["sliding"] == "1"]
expect(len(sliding) > 0 and any(r["sliding"] == "0" for r in loaded_ball),
       f"loaded state: some ball-ball contacts slide ({len(sliding)}) and some stick")
expect(all(r["bonded"] == "1" or close(float(r["fs_N"]), MU * float(r["fn_N"]), MU * float(r["fn_N"]), 1e-9)
           for r in sliding), "loaded state: every unbonded sliding contact has |F_s| = mu F_n")
bonded = sum(r["bonded"] == "1" for r in contacts)
expect(bonded == summary["bonds"]["intact"] > 0, f"{bonded} bonded rows, {summary['bonds']['intact']} intact bonds")
expect(all(r["bonded"] == "1" or float(r["overlap_m"]) > 0.0 for r in contacts), "an unbonded row touches (U_n > 0)")
expect(all(float(r["fn_N"]) == 0.0 for r in contacts if float(r["overlap_m"]) <= 0.0),
       "a bonded pair apart (U_n <= 0) carries no contact-law force")

# ---- bonds ----
s = summary["bonds"]
expect(len(bonds) == s["installed"] == last["bonds"], f"one row per installed bond ({len(bonds)})")
for state, key in (("intact", "intact"), ("broken_tension", "broken_tension"), ("broken_shear", "broken_shear"),
                   ("removed", "removed")):
    n = sum(b["state"] == state for b in bonds)
    expect(n == s[key], f"bonds: {n} {state}, summary {s[key]}")
expect(s["broken_tension"] > 0 and s["intact"] > 0, "the loading broke some bonds and left others intact")
bad = []
for b in bonds:
    if b["state"] != "intact":
        if any(float(b[c]) != 0.0 for c in ("fn_N", "fs_N", "mt_Nm", "mb_Nm", "sigma_max_Pa", "tau_max_Pa")):
            bad.append(b)
        continue
    rbar = float(b["radius_m"])
    a, i = math.pi * rbar ** 2, math.pi * rbar ** 4 / 4
    j = 2 * i
    fn, mt = float(b["fn_N"]), float(b["mt_Nm"])
    fs, mb = norm(vec(b, "fsx_N", "fsy_N", "fsz_N")), norm(vec(b, "mbx_Nm", "mby_Nm", "mbz_Nm"))
    n = vec(b, "nx", "ny", "nz")
    sigma = -fn / a + mb * rbar / i
    tau = fs / a + abs(mt) * rbar / j
    mt_vec = vec(b, "mtx_Nm", "mty_Nm", "mtz_Nm")
    ok = (close(float(b["sigma_max_Pa"]), sigma, abs(fn) / a + mb * rbar / i)
          and close(float(b["tau_max_Pa"]), tau, tau) and close(float(b["fs_N"]), fs, fs + 1e-300)
          and close(float(b["mb_Nm"]), mb, mb + 1e-300) and all(close(mt_vec[k], mt * n[k], abs(mt)) for k in range(3))
          and abs(norm(n) - 1) < 1e-12 and float(b["sigma_max_Pa"]) < float(b["tensile_strength_Pa"]))
    if not ok:
        bad.append(b)
expect(not bad, f"bonds: sigma_max, tau_max and the moment vectors from the closed form; nothing on a broken bond "
                f"({len(bad)} not: {[(b['id_a'], b['id_b']) for b in bad[:3]]})")
first = forces[0]
loaded = list(csv.DictReader(open(out / first["files"]["bonds"])))
expect(len(loaded) == len(bonds) and [b["id_a"] for b in loaded] == [b["id_a"] for b in bonds],
       "both tables list the bonds in the same order")
expect_unit_columns_in(out)
finish()
