#!/usr/bin/env python3
"""Checks the grain-size outputs of a run (summary.json → specimen.size_distribution, psd.csv,
psd.png) against the radii of the same specimen, read from a VTK particles file written by a
later run from its checkpoint (or by a vtk stage of the run): the passing fractions by mass and
by number at every listed diameter are recounted, and the Kolmogorov–Smirnov distances to the
pack stage's law are recomputed with that law's CDF written out here (docs/model.md §10.3 `psd`).
With --sampling (a run that only packs, at full size) also: the specimen is a sample of the law,
so its distances stay below the Dvoretzky–Kiefer–Wolfowitz bound and the placed count is near
(1 − n) V / <V> of the law.
Usage: check_psd.py RUN_DIR PARTICLES.vtp [--sampling]"""
import bisect
import csv
import json
import math
import pathlib
import re
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, expect_unit_columns_in, finish  # noqa: E402

out = pathlib.Path(sys.argv[1])
vtp = pathlib.Path(sys.argv[2]).read_text()
sampling = "--sampling" in sys.argv[3:]
summary = json.loads((out / "summary.json").read_text())
psd = summary["specimen"]["size_distribution"]
pack = [st for st in summary["stages"] if st["type"] == "pack"][-1]
law = pack["size_distribution"]

radii = sorted(float(v) for v in re.search(r'Name="radius"[^>]*>([^<]*)<', vtp).group(1).split())
n = len(radii)
expect(n == summary["specimen"]["particles"], f"{n} radii in the VTK file, {summary['specimen']['particles']} in summary.json")
cubes = [r ** 3 for r in radii]
cum_cubes = [0.0]
for c in cubes:
    cum_cubes.append(cum_cubes[-1] + c)
total = cum_cubes[-1]


def recount(d):
    """Fractions by number and by mass (one grain density) of the grains with D <= d."""
    k = bisect.bisect_right(radii, 0.5 * d)
    return k / n, cum_cubes[k] / total


# ---- the pack stage's law, written out independently of src/specimen/SizeDistribution.cpp ----
R = [0.5 * d for d in law["diameters_m"]]
P = law["passing"]
# Number density in a bin ∝ R^beta: mass (∝ R³ n) spread uniformly in R or in log R, or number.
beta = {("number", "linear"): 0, ("mass", "linear"): -3, ("number", "log"): -1, ("mass", "log"): -4}[
    (law["basis"], law["interpolation"])] if law["law"] == "table" else 0


def integral(a, b, s):
    return math.log(b / a) if s == -1 else (b ** (s + 1) - a ** (s + 1)) / (s + 1)


number_at, mass_at = [0.0], [0.0]
for k in range(1, len(R)):
    w = P[k] - P[k - 1]
    c = w / integral(R[k - 1], R[k], beta if law["basis"] == "number" else beta + 3)
    number_at.append(number_at[-1] + c * integral(R[k - 1], R[k], beta))
    mass_at.append(mass_at[-1] + c * integral(R[k - 1], R[k], beta + 3))


def law_cdf(r, by_mass):
    if r <= R[0]:
        return 0.0
    if r >= R[-1]:
        return 1.0
    k = bisect.bisect_right(R, r)
    at, s = (mass_at, beta + 3) if by_mass else (number_at, beta)
    f = at[k - 1] + (at[k] - at[k - 1]) * integral(R[k - 1], r, s) / integral(R[k - 1], R[k], s)
    return f / at[-1]


def ks(by_mass):
    sup, below, i = 0.0, 0.0, 0
    while i < n:
        r, f = radii[i], law_cdf(radii[i], by_mass)
        sup = max(sup, abs(below / (total if by_mass else n) - f))
        while i < n and radii[i] == r:
            below += cubes[i] if by_mass else 1.0
            i += 1
        sup = max(sup, abs(below / (total if by_mass else n) - f))
    return sup


# ---- summary.json: recounted at its diameters; the distances recomputed ----
# One grain's share of tolerance: the VTK file holds radii to 9 significant digits.
tol_n, tol_m = 1.0 / n + 1e-9, max(cubes) / total + 1e-9
worst_n = worst_m = 0.0
for d, fn, fm in zip(psd["diameters_m"], psd["passing_by_number"], psd["passing_by_mass"]):
    rn, rm = recount(d)
    worst_n, worst_m = max(worst_n, abs(rn - fn)), max(worst_m, abs(rm - fm))
expect(worst_n <= tol_n and worst_m <= tol_m,
       f"summary.json passing at its {len(psd['diameters_m'])} diameters = recount from the radii "
       f"(largest difference {worst_n:.2e} by number, {worst_m:.2e} by mass)")
expect(psd["passing_by_number"][-1] == 1.0 or psd["diameters_m"][-1] < 2 * radii[-1],
       "the curve reaches 1 at the largest grain")
tgt = psd["target"]
for key, by_mass in (("max_difference_by_mass", True), ("max_difference_by_number", False)):
    mine = ks(by_mass)
    expect(abs(mine - tgt[key]) <= 2 * (tol_m if by_mass else tol_n),
           f"{key} {tgt[key]:.5f} = recomputed {mine:.5f} (law {law['law']})")
worst = max(abs(law_cdf(0.5 * d, True) - f) for d, f in zip(psd["diameters_m"], tgt["passing_by_mass"]))
worst = max([worst] + [abs(law_cdf(0.5 * d, False) - f) for d, f in zip(psd["diameters_m"], tgt["passing_by_number"])])
expect(worst < 1e-9, f"summary.json target curve = the law's CDF (largest difference {worst:.1e})")
if law["law"] == "table":
    on_basis = tgt["passing_by_mass"] if law["basis"] == "mass" else tgt["passing_by_number"]
    expect(max(abs(a - b) for a, b in zip(on_basis, P)) < 1e-12, f"target by {law['basis']} = the given table")

# ---- psd.csv ----
rows = list(csv.DictReader(open(out / "psd.csv")))
bad = 0
for row in rows:
    d = float(row["diameter_m"])
    rn, rm = recount(d)
    bad += abs(rn - float(row["passing_by_number"])) > tol_n + 1e-6 or abs(rm - float(row["passing_by_mass"])) > tol_m + 1e-6
    bad += abs(law_cdf(0.5 * d, True) - float(row["target_by_mass"])) > 1e-6
    bad += abs(law_cdf(0.5 * d, False) - float(row["target_by_number"])) > 1e-6
expect(len(rows) >= 61 and bad == 0, f"psd.csv: {len(rows)} rows recounted and the target columns the law's CDF ({bad} off)")
png = out / "psd.png"
expect(png.exists() and png.stat().st_size > 10000, f"psd.png written ({png.stat().st_size if png.exists() else 0} bytes)")

if sampling:
    # DKW: P(sup|F_n − F| > ε) ≤ 2 exp(−2 n ε²) at ε for 1e-6; by mass with Kish's effective
    # size (Σw)²/Σw² (a heuristic for the weighted curve).
    def dkw(m):
        return math.sqrt(math.log(2 / 1e-6) / (2 * m))
    n_mass = total ** 2 / sum(c * c for c in cubes)
    expect(tgt["max_difference_by_number"] < dkw(n), f"KS by number {tgt['max_difference_by_number']:.4f} < {dkw(n):.4f}")
    expect(tgt["max_difference_by_mass"] < dkw(n_mass), f"KS by mass {tgt['max_difference_by_mass']:.4f} < {dkw(n_mass):.4f}")
    # Filling Σ V_i to (1 − n) V: the count scatters by about sqrt(N) CV(V) ≤ sqrt(N) grains.
    expected = law["expected_count"]
    expect(abs(pack["placed"] - expected) < 5 * math.sqrt(expected),
           f"placed {pack['placed']} grains, (1 - n) V / <V> = {expected:.1f} (within 5 sqrt(N))")
    mean_v = sum(4 / 3 * math.pi * c for c in cubes) / n
    expect(abs(mean_v / law["mean_particle_volume_m3"] - 1) < 0.05,
           f"mean grain volume {mean_v * 1e9:.3f} mm³, the law's {law['mean_particle_volume_m3'] * 1e9:.3f} mm³")
expect_unit_columns_in(out)
finish()
