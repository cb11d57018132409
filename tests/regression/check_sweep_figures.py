#!/usr/bin/env python3
"""tools/plot_sweep.py on two tables of full-scale sweeps (docs/figures/): a table whose hole
or specimen width varies gets the two hole figures besides the four stress figures, a table of
stresses only does not; every figure is a PNG.

  check_sweep_figures.py PYTHON TOOLS_DIR HOLE_SWEEP_CSV STRESS_SWEEP_CSV WORK_DIR"""
import pathlib
import shutil
import subprocess
import sys

from checks import expect, finish

python, tools, hole_csv, stress_csv, work = sys.argv[1:6]
STRESS = ["lr_vs_stress_ratio.png", "bonds_vs_stress_difference.png", "crushed_vs_mean_stress.png",
          "width_vs_stress.png"]
HOLE = ["lr_vs_hole_radius.png", "metrics_vs_hole.png"]


def plot(csv, folder):
    folder = pathlib.Path(folder)
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    p = subprocess.run([python, str(pathlib.Path(tools) / "plot_sweep.py"), csv, str(folder), "--quiet"],
                       capture_output=True, text=True)
    expect(p.returncode == 0, f"plot_sweep.py {pathlib.Path(csv).name} exits 0" + (f": {p.stderr[-2000:]}" if p.returncode else ""))
    return folder


def is_png(path):
    return path.is_file() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 10000


hole = plot(hole_csv, pathlib.Path(work) / "hole")
for name in STRESS + HOLE:
    expect(is_png(hole / name), f"hole sweep: {name} written")
stress = plot(stress_csv, pathlib.Path(work) / "stress")
for name in STRESS:
    expect(is_png(stress / name), f"stress sweep: {name} written")
for name in HOLE:
    expect(not (stress / name).exists(), f"stress sweep (one hole, one width): no {name}")
finish()
