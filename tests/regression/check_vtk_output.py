#!/usr/bin/env python3
"""Reads every VTK file of a run with VTK's own XML reader (Debian's python3-vtk9) and checks it
against the run's summary.json, history.csv, cracks.csv and force tables, for the three encodings
(docs/user-guide.md, `vtk` stage and `[output] vtk_*`): the run given (binary, zlib-compressed: the
default), and the same scenario rerun here binary uncompressed and ASCII.

Per run:
- series.pvd lists parts 0-3 (particles, bonds, walls, contacts) once per time, times not
  decreasing, every file there; every .vtp of the folder reads without a VTK error;
- a frame at every multiple of vtk_interval up to the last step, at the time history.csv gives that
  step; listed, unless a vtk stage wrote the same time (its pieces replace the frame's);
- the last vtk stage's pieces against the final state: one point per particle with unique ids and
  the summary's smallest and largest diameter; one line per intact bond and one vertex per failure,
  the failures' steps those of cracks.csv; the walls' names (field data), stress and force those of
  the summary; one line per contact, each wall's contact forces summing to minus its force, the
  normal forces summing as in the last forces table.
Across runs: the uncompressed arrays equal the compressed ones bit for bit, the ASCII ones to its 9
digits; every other output is the same file (summary.json up to the vtk reports' encoding).

  check_vtk_output.py DEMBREAK SCENARIO RUN_DIR WORK_DIR [-- run arguments of RUN_DIR]"""
import csv
import json
import math
import pathlib
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, finish, without_scenario_hash  # noqa: E402

import vtk  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

PIECES = ["particles", "bonds", "walls", "contacts"]


# Every error or warning VTK prints (the reader's, and those of the classes it uses, such as
# vtkZLibDataCompressor) goes to this window as well.
MESSAGES = vtk.vtkStringOutputWindow()
vtk.vtkOutputWindow.SetInstance(MESSAGES)


def read(path):
    """(polydata, VTK's messages) of a .vtp, read by vtkXMLPolyDataReader."""
    before = len(MESSAGES.GetOutput())
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    return reader.GetOutput(), [m for m in MESSAGES.GetOutput()[before:].split("\n\n") if m.strip()]


def arrays(data):
    """{name: numpy array} of a piece's point, cell and field arrays (strings as lists)."""
    out = {}
    for group in (data.GetPointData(), data.GetCellData(), data.GetFieldData()):
        for k in range(group.GetNumberOfArrays()):
            a = group.GetAbstractArray(k)
            if a.IsA("vtkStringArray"):
                out[a.GetName()] = [a.GetValue(i) for i in range(a.GetNumberOfValues())]
            else:
                out[a.GetName()] = vtk_to_numpy(a)
    out["Points"] = vtk_to_numpy(data.GetPoints().GetData()) if data.GetPoints() else None
    return out


def close(a, b, rel, scale=None):
    return abs(a - b) <= rel * (abs(b) if scale is None else scale)


def check_run(out, label, rel):
    """Checks one run's files; `rel` is the relative tolerance of the values against full precision."""
    summary = json.loads((out / "summary.json").read_text())
    resolved = (out / "scenario.resolved.toml").read_text()
    interval = int(resolved.split("vtk_interval = ")[1].split()[0])
    pvd = ET.parse(out / "series.pvd").getroot()
    entries = [(float(e.get("timestep")), int(e.get("part")), e.get("file")) for e in pvd.findall("./Collection/DataSet")]
    times = sorted({t for t, _, _ in entries})
    expect(all(sorted(p for t2, p, _ in entries if t2 == t) == [0, 1, 2, 3] for t in times),
           f"{label}: series.pvd lists parts 0-3 once per time ({len(times)} times)")
    expect([t for t, _, _ in entries] == sorted(t for t, _, _ in entries), f"{label}: times do not decrease")
    expect(all(pathlib.Path(f).name.endswith(f"_{PIECES[p]}.vtp") for _, p, f in entries),
           f"{label}: part k is the k-th piece ({', '.join(PIECES)})")
    listed = {f for _, _, f in entries}
    expect(all((out / f).exists() for f in listed), f"{label}: every listed file exists")
    files = sorted((out / "vtk").glob("*.vtp"))
    data, failed = {}, []
    for f in files:
        d, errors = read(f)
        data[str(f.relative_to(out))] = d
        if errors or d.GetNumberOfPoints() == 0 and "bonds" not in f.name:
            failed.append((f.name, errors[:2]))
    expect(not failed and files, f"{label}: all {len(files)} .vtp files read by vtkXMLPolyDataReader without error {failed[:3]}")

    # Frames: every vtk_interval steps, at the history's time of that step.
    history = {int(r["step"]): float(r["time_s"]) for r in csv.DictReader(open(out / "history.csv"))}
    steps = list(range(interval, summary["steps"] + 1, interval))
    stage_times = {t for t, _, f in entries if not pathlib.Path(f).name.startswith("step-")}
    missing, untimed, unlisted = [], [], []
    for s in steps:
        names = [f"vtk/step-{s:010d}_{p}.vtp" for p in PIECES]
        if not all(n in data for n in names):
            missing.append(s)
            continue
        mine = [t for t, _, f in entries if f in names]
        if s in history and mine and not all(close(t, history[s], 1e-9) for t in mine):
            untimed.append(s)
        if len(mine) != 4 and not any(close(t, history.get(s, -1.0), 1e-9) for t in stage_times):
            unlisted.append(s)
    expect(steps and not missing, f"{label}: a frame at each of the {len(steps)} multiples of {interval} steps {missing[:3]}")
    expect(not untimed, f"{label}: each listed frame at the history's time of its step {untimed[:3]}")
    expect(not unlisted, f"{label}: each frame listed, unless a vtk stage replaced it {unlisted[:3]}")

    # The last vtk stage: the final state.
    final = [s for s in summary["stages"] if s["type"] == "vtk"][-1]
    pieces = {k: data[v] for k, v in final["files"].items()}
    p, pa = pieces["particles"], arrays(pieces["particles"])
    n = summary["particles"]
    expect(p.GetNumberOfPoints() == n == p.GetNumberOfVerts(), f"{label}: particles: {p.GetNumberOfPoints()} points = {n}")
    expect(len(set(pa["id"].tolist())) == n, f"{label}: particles: unique ids")
    for name, comps in (("radius", 1), ("velocity", 3), ("angular_velocity", 3), ("stiffness_factor", 1),
                        ("crushed", 1), ("contact_radius", 1), ("stress", 9)):
        a = pa.get(name)
        expect(a is not None and a.shape[0] == n and (a.ndim == 1 and comps == 1 or a.shape[1] == comps),
               f"{label}: particles: {name}, {comps} per point")
    psd = summary["specimen"]["size_distribution"]
    expect(close(2 * pa["radius"].min(), psd["diameter_min_m"], rel) and close(2 * pa["radius"].max(), psd["diameter_max_m"], rel),
           f"{label}: particles: smallest and largest diameter as summary.json")

    b, ba = pieces["bonds"], arrays(pieces["bonds"])
    bonds = summary["bonds"]
    expect(b.GetNumberOfLines() == bonds["intact"] == final["bond_lines"], f"{label}: bonds: one line per intact bond")
    broken = bonds["broken_tension"] + bonds["broken_shear"]
    expect(b.GetNumberOfVerts() == broken, f"{label}: bonds: one vertex per failure ({broken})")
    cracks = list(csv.DictReader(open(out / "cracks.csv")))
    verts = b.GetNumberOfVerts()
    expect(sorted(ba["step"][:verts].tolist()) == sorted(int(r["step"]) for r in cracks),
           f"{label}: bonds: the failures' steps are cracks.csv's")
    expect(sorted(ba["state"][:verts].tolist()) == sorted(1 if r["mode"] == "tension" else 2 for r in cracks)
           and all(ba["state"][verts:] == 0), f"{label}: bonds: state 1/2 per failure mode, 0 per line")
    sigma = ba["sigma_max"][:verts]
    expect(all(close(sigma[k], float(r["sigma_max_Pa"]), rel, abs(float(r["sigma_max_Pa"])) + 1.0) for k, r in enumerate(cracks)),
           f"{label}: bonds: a failure's sigma_max is cracks.csv's")
    for name in ("bond_radius", "fn", "shear_force", "twisting_moment", "bending_moment", "tau_max"):
        expect(name in ba and ba[name].shape[0] == verts + b.GetNumberOfLines(), f"{label}: bonds: {name} per cell")

    w, wa = pieces["walls"], arrays(pieces["walls"])
    names = wa["wall_name"]
    expect(sorted(names) == sorted(summary["walls"]), f"{label}: walls: names {names} as summary.json's walls")
    ok = True
    for cell, index in enumerate(wa["wall"].tolist()):
        s = summary["walls"][names[index]]
        ok &= close(wa["stress"][cell], s["stress_Pa"], rel)
        ok &= all(close(wa["force"][cell][k], s["force_N"][k], rel, abs(s["stress_Pa"]) + 1.0) for k in range(3))
    expect(ok and w.GetNumberOfPolys() == len(names), f"{label}: walls: one quad each with the summary's stress and force")

    c, ca = pieces["contacts"], arrays(pieces["contacts"])
    expect(c.GetNumberOfLines() == summary["contacts"] == c.GetNumberOfPoints() // 2,
           f"{label}: contacts: one line per contact ({summary['contacts']})")
    for index, name in enumerate(names):
        at = ca["wall"] == index
        force = -ca["force"][at].sum(axis=0)
        scale = abs(ca["force"][at]).sum() + 1.0
        expect(all(close(force[k], summary["walls"][name]["force_N"][k], max(rel, 1e-12), scale) for k in range(3))
               and at.sum() == summary["walls"][name]["contacts"],
               f"{label}: contacts: wall {name}'s {at.sum()} contacts sum to minus its force")
    table = [s for s in summary["stages"] if s["type"] == "forces"][-1]
    rows = list(csv.DictReader(open(out / table["files"]["contacts"])))
    fn = sum(float(r["fn_N"]) for r in rows)
    expect(len(rows) == c.GetNumberOfLines() and close(ca["fn"].sum(), fn, max(rel, 1e-12)),
           f"{label}: contacts: the forces table's rows and sum of F_n")
    expect(int(ca["bonded"].sum()) == bonds["intact"], f"{label}: contacts: bonded lines = intact bonds")
    return summary, data, listed


def run(dembreak, scenario, out, extra):
    if out.exists():
        shutil.rmtree(out)
    cmd = [dembreak, "run", str(scenario), "--out", str(out), "--quiet", *extra]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    expect(proc.returncode == 0, f"{' '.join(cmd[4:])}: exit {proc.returncode} {proc.stderr.strip()[-300:]}")


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        k = argv.index("--")
        argv, extra = argv[:k], argv[k + 1:]
    dembreak, scenario, straight, work = argv[0], pathlib.Path(argv[1]), pathlib.Path(argv[2]), pathlib.Path(argv[3])
    vtk_stages = [s["name"] for s in json.loads((straight / "summary.json").read_text())["stages"] if s["type"] == "vtk"]
    variants = {
        "raw": ["--set", "output.vtk_compress=false"] + [a for s in vtk_stages for a in ("--set", f"stages.{s}.compress=false")],
        "ascii": ["--set", "output.vtk_format=ascii"] + [a for s in vtk_stages for a in ("--set", f"stages.{s}.format=ascii")],
    }
    zlib_summary, zlib, listed = check_run(straight, "zlib", 0.0)
    expect(all(s["compressed"] for s in zlib_summary["stages"] if s["type"] == "vtk"), "zlib: the default is compressed binary")
    for label, args in variants.items():
        out = work / label
        run(dembreak, scenario, out, extra + args)
        summary, data, files = check_run(out, label, 0.0 if label == "raw" else 5e-9)
        expect(files == listed and set(data) == set(zlib), f"{label}: the same files as the compressed run")
        differing = []
        for name, d in data.items():
            mine, theirs = arrays(d), arrays(zlib[name])
            for key, a in theirs.items():
                if a is None or isinstance(a, list):
                    same = mine.get(key) == a
                elif label == "raw":
                    same = mine[key].shape == a.shape and (mine[key] == a).all()
                else:
                    same = mine[key].shape == a.shape and (abs(mine[key] - a) <= 5e-9 * abs(a) + 1e-300).all()
                if not same:
                    differing.append(f"{name}:{key}")
        expect(not differing, f"{label}: every array as in the compressed run{'' if label == 'raw' else ' to 9 digits'} "
                              f"{differing[:4]}")
        for s in summary["stages"]:
            if s["type"] == "vtk":
                s.pop("format"), s.pop("compressed")
        for s in zlib_summary["stages"]:
            if s["type"] == "vtk":
                s.pop("format", None), s.pop("compressed", None)
        # The scenarios differ in their encoding keys, so do their hashes.
        expect(without_scenario_hash(summary) == without_scenario_hash(zlib_summary), f"{label}: summary.json as the compressed run's but the vtk reports' encoding "
                                        "and the scenario's hash")
        others = [f.name for f in straight.iterdir() if f.is_file() and f.suffix in (".csv",)]
        expect(all((out / f).read_bytes() == (straight / f).read_bytes() for f in others),
               f"{label}: {len(others)} CSV files byte-identical to the compressed run's")
    finish()


if __name__ == "__main__":
    main()
