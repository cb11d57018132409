#!/usr/bin/env python3
"""The breakout stage's `control` option (docs/model.md §9 step 2: Δφ_th ≥ 2 × the control run's
largest Δφ in the window) through the real binary, on the quick breakout and its control run:
  - the drilled state analysed again (with the run's own `control`) reproduces its breakout block;
  - with `control` the threshold is max(threshold, factor × the control's largest Δφ), and the
    block names the control run;
  - a run that crushed or broke bonds is refused as a control, and so is a control analysed
    with another cell size, each with exit code 2 and a message naming the key and the file.
Usage: check_breakout_control.py DEMBREAK SCENARIO RUN_DIR CONTROL_DIR WORK_DIR"""
import json
import pathlib
import re
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, finish  # noqa: E402

dembreak, scenario, run_dir, control_dir, work = sys.argv[1:6]
run_dir, control_dir, work = pathlib.Path(run_dir), pathlib.Path(control_dir), pathlib.Path(work)


def analyse(name, extra, source=run_dir):
    out = work / name
    proc = subprocess.run([dembreak, "run", "--overwrite", scenario, "--set", f"specimen={source / 'drilled.ckpt'}",
                           "--set", f"stages.0.pre_drill={source / 'pre_drill.ckpt'}", *extra,
                           "--out", str(out), "--quiet", "--threads", "1"],
                          capture_output=True, text=True, timeout=300)
    block = json.loads((out / "summary.json").read_text())["breakout"] if proc.returncode == 0 else None
    return proc, block


original = json.loads((run_dir / "summary.json").read_text())["breakout"]
control = json.loads((control_dir / "summary.json").read_text())["breakout"]

# The run took its threshold from the control run (the example's acceptance): so does its re-analysis.
same_threshold = ["--set", f"stages.0.control={control_dir}"] if "threshold_from_control" in original else []
proc, again = analyse("again", same_threshold)
expect(proc.returncode == 0, f"re-analysis of the drilled state: exit {proc.returncode} {proc.stderr.strip()}")
if again:
    for key in ("band_found", "length_m", "width_mean_m", "band_porosity", "band_porosity_before",
                "max_delta_porosity_in_window", "broken_bonds_tension", "broken_bonds_shear", "crushed_total",
                "crushed_in_band", "orientation_deg", "threshold"):
        expect(again.get(key) == original.get(key), f"re-analysis {key} = {again.get(key)} (run: {original.get(key)})")

for factor in (2.0, 3.0):
    proc, block = analyse(f"control-{factor:g}", ["--set", f"stages.0.control={control_dir}",
                                                   "--set", f"stages.0.control_factor={factor}"])
    expect(proc.returncode == 0, f"control_factor {factor}: exit {proc.returncode} {proc.stderr.strip()}")
    if block:
        wanted = max(0.005, factor * control["max_delta_porosity_in_window"])
        expect(block["threshold"] == wanted,
               f"control_factor {factor}: threshold {block['threshold']} = max(0.005, {factor} × "
               f"{control['max_delta_porosity_in_window']:.6f}) = {wanted}")
        source = block.get("threshold_from_control", {})
        expect(source.get("summary") == str(control_dir / "summary.json") and source.get("factor") == factor
               and source.get("max_delta_porosity_in_window") == control["max_delta_porosity_in_window"]
               and source.get("threshold_set") == 0.005,
               f"threshold_from_control names the control run, its Δφ and the factor: {source}")
        expect(block["max_delta_porosity_in_window"] == original["max_delta_porosity_in_window"],
               "the threshold does not change the Δφ field")

bad = [
    ("not-a-control", ["--set", f"stages.0.control={run_dir}"],
     r"stage 'breakout': control = \".*\": '.*summary\.json' is not a control run: \d+ grains crushed and \d+ bonds"),
    ("other-cells", ["--set", f"stages.0.control={control_dir}", "--set", "stages.0.cell_size=1.5 mm"],
     r"stage 'breakout': control = \".*\": '.*summary\.json' was analysed with cell_size_m = 0\.001, this stage with 0\.0015"),
    ("missing", ["--set", f"stages.0.control={work / 'nowhere.json'}"],
     r"stage 'breakout': control = \".*nowhere\.json\": '.*nowhere\.json': cannot be opened"),
    ("factor-alone", ["--set", "stages.0.control_factor=2"], r"stages\.breakout\.control_factor: applies only with control"),
]
for name, extra, pattern in bad:
    proc, _ = analyse(name, extra)
    expect(proc.returncode == 2 and re.search(pattern, proc.stderr) is not None,
           f"{name}: exit {proc.returncode}: {proc.stderr.strip()}")
finish()
