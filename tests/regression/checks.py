"""PASS/FAIL lines and the exit status shared by the check_*.py scripts."""
import sys

failures = []


def expect(ok, what):
    """Prints PASS or FAIL with `what`; a FAIL makes finish() exit 1."""
    print(("PASS: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


def finish():
    print(f"{len(failures)} failed")
    sys.exit(1 if failures else 0)


# Output columns carry their units (docs/user-guide.md, "Output format changes"): a dimensioned
# column ends in one of these suffixes; a dimensionless one is named in DIMENSIONLESS (or matches
# DIMENSIONLESS_PATTERNS). A new column that is neither fails the check, so it gets a unit.
UNIT_SUFFIXES = ("_m", "_mm", "_Pa", "_MPa", "_N", "_Nm", "_s", "_m_per_s", "_rad_per_s", "_J", "_deg", "_per_m")
DIMENSIONLESS = {
    # history.csv, cracks.csv, crushing.csv, breakout_damage.csv, cross_section.csv
    "step", "stage", "unbalanced_ratio", "contacts", "crushed", "broken_bonds", "mode", "id_a", "id_b",
    "radius_multiplier", "particle_id", "id", "kind",
    # measure stage, analytic kirsch
    "particles", "porosity", "coordination_number", "sliding_fraction", "r_over_a",
    # forces tables
    "wall", "nx", "ny", "nz", "sliding", "bonded", "state",
    # breakout cells and bond density
    "phi_s_pre", "phi_s_final", "delta_phi", "compacted", "band", "side", "bonds", "bonds_plus", "bonds_minus",
    # psd.csv
    "passing_by_mass", "passing_by_number", "target_by_mass", "target_by_number",
    # triaxial curves
    "cycles", "axial_strain", "volumetric_strain", "cracks_tension", "cracks_shear", "inertial_number",
    "bulk_axial_strain",
}
DIMENSIONLESS_PATTERNS = (r"(bulk_)?lateral_strain_[xyz]",)


def unitless_columns(header):
    """The columns of `header` (a list of names) that have neither a unit suffix nor a place in the
    dimensionless allow-list."""
    import re
    return [c for c in header if not c.endswith(UNIT_SUFFIXES) and c not in DIMENSIONLESS
            and not any(re.fullmatch(p, c) for p in DIMENSIONLESS_PATTERNS)]


def expect_unit_columns(path):
    """Checks the header of the CSV file `path`: every column has a unit suffix or is dimensionless."""
    import csv
    with open(path, newline="") as f:
        header = next(csv.reader(f), [])
    bad = unitless_columns(header)
    expect(header and not bad, f"{path}: every column carries a unit or is dimensionless"
           + (f"; without a unit: {', '.join(bad)}" if bad else ""))


# The check itself must be able to fail: an old unitless header is caught.
assert unitless_columns(["step", "time", "stress_xmin", "srr_dem", "x"]) == ["time", "stress_xmin", "srr_dem", "x"]
assert not unitless_columns(["step", "time_s", "stress_xmin_Pa", "srr_dem_MPa", "x_m", "lateral_strain_y"])


def expect_unit_columns_in(folder):
    """expect_unit_columns for every CSV file a run wrote into `folder` (not its subfolders)."""
    import pathlib
    files = sorted(pathlib.Path(folder).glob("*.csv"))
    expect(files, f"{folder}: CSV files to check the column units of")
    for f in files:
        expect_unit_columns(f)


def without_scenario_hash(summary):
    """summary.json without provenance.scenario_sha256: for comparing the results of scenarios that are
    written differently on purpose (another encoding key, a CSV for an inline list)."""
    out = dict(summary)
    out["provenance"] = {k: v for k, v in summary["provenance"].items() if k != "scenario_sha256"}
    return out
