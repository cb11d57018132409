#!/usr/bin/env python3
"""Checks tools/study.py (`make study`; README, "The whole study").

  check_study.py resume DEMBREAK WORK_DIR
      The orchestrator's resume logic on its quick triaxial step alone (--steps triaxial, one thread):
      progress lines while the step runs (--progress-interval 1); a finished step is skipped; one
      whose summary.json is corrupt runs again, afresh; a study
      stopped by SIGINT inside that run stops with 130, the run leaves interrupted.ckpt, and the same
      command resumes the run from it to the first run's summary.json, byte for byte.
  check_study.py quick DEMBREAK WORK_DIR [THREADS]
      The quick study end to end (THREADS, default 2) (label `study`): every step finished, the report says it is at the
      quick scale, every figure it shows is there, the hole sweep's three cases and the three laboratory trends are
      in it, and a second invocation runs nothing."""
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, finish  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
STUDY = ROOT / "tools" / "study.py"
ENV = dict(os.environ, OMP_WAIT_POLICY="passive")


def study(dembreak, out, *extra):
    cmd = [sys.executable, str(STUDY), "--scale", "quick", "--out", str(out), "--dembreak", dembreak, *extra]
    return subprocess.run(cmd, capture_output=True, text=True, env=ENV)


def record(out, step):
    return json.loads((out / "steps" / f"{step}.json").read_text())


def resume(dembreak, work):
    if work.exists():
        shutil.rmtree(work)
    out = work / "study"
    args = ("--steps", "triaxial", "--threads", "1")
    run = out / "triaxial"
    first = study(dembreak, out, *args, "--progress-interval", "1")
    expect(first.returncode == 0 and (run / "triaxial.png").is_file(),
           f"the triaxial step runs and draws its figure (exit {first.returncode})")
    progress = re.findall(r"^study: triaxial: running, .* elapsed, (?:no stage finished yet|stages finished: \d+, "
                          r"the last \S+)$", first.stdout, re.M)
    expect(len(progress) >= 1 and first.stdout.index(progress[0]) < first.stdout.index("triaxial: finished"),
           f"a step that runs past --progress-interval prints progress lines while it runs ({len(progress)})")
    straight = (run / "summary.json").read_bytes()
    again = study(dembreak, out, *args)
    expect(again.returncode == 0 and "triaxial: done before" in again.stdout and
           len(record(out, "triaxial")["processes"]) == 1, "a second invocation skips the finished step")
    # A corrupt summary makes the step run again (no checkpoint: afresh); that run is stopped by SIGINT.
    (run / "summary.json").write_text("{")
    cmd = [sys.executable, str(STUDY), "--scale", "quick", "--out", str(out), "--dembreak", dembreak, *args]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=ENV)
    deadline = time.monotonic() + 300
    while proc.poll() is None and time.monotonic() < deadline:
        # The triaxial stage follows the save of specimen.ckpt (quick-triaxial.toml): inside its first
        # confinement. The fresh start empties the folder first.
        if (run / "specimen.ckpt").is_file() and not (run / "triaxial.png").is_file():
            time.sleep(2.0)
            proc.send_signal(signal.SIGINT)
            break
        time.sleep(0.02)
    text, _ = proc.communicate(timeout=300)
    expect("triaxial: running (fresh)" in text, "a corrupt summary.json makes the step run again, afresh")
    expect(proc.returncode == 128 + signal.SIGINT and (run / "interrupted.ckpt").is_file(),
           f"SIGINT stops the study with 130 and the run writes interrupted.ckpt (exit {proc.returncode})")
    resumed = study(dembreak, out, *args)
    expect(resumed.returncode == 0 and "resumed from interrupted.ckpt" in resumed.stdout and
           (run / "summary.json").read_bytes() == straight,
           "the same command resumes the run from interrupted.ckpt, to the straight run's summary.json")
    rec = record(out, "triaxial")
    expect([p["exit_code"] for p in rec["processes"]] == [130, 0] and
           abs(rec["wall_clock_s"] - sum(p["seconds"] for p in rec["processes"])) < 1e-6,
           "the step's record sums the wall-clock of the interrupted and the resumed process")


def quick(dembreak, work, threads="2"):
    out = work
    first = study(dembreak, out, "--threads", threads)
    print(first.stdout[-3000:])
    expect(first.returncode == 0, f"the quick study runs end to end (exit {first.returncode})")
    report = (out / "study-report.md").read_text()
    expect("QUICK SCALE" in report and "**missing**" not in report, "the report says the quick scale; no step missing")
    figures = re.findall(r"\]\((figures/[^)]+\.png)\)", report)
    expect(len(figures) >= 14 and all((out / f).is_file() for f in figures),
           f"every one of the report's {len(figures)} figures is there")
    holes = (out / "hole-sweep" / "sweep.csv").read_text().strip().splitlines()
    expect(len(holes) == 4, f"the hole sweep's table has its 3 cases ({len(holes) - 1})")
    lab = report.split("### The laboratory trends, measured", 1)[-1].split("\n\n")[1].splitlines()
    expect(len(lab) == 5 and all(row.count("|") == 4 for row in lab), "the three laboratory trends are measured")
    again = study(dembreak, out, "--threads", threads)
    expect(again.returncode == 0 and "running" not in again.stdout, "a second invocation runs nothing")


def main():
    mode, dembreak, work = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])
    {"resume": resume, "quick": quick}[mode](dembreak, work, *sys.argv[4:])
    finish()


if __name__ == "__main__":
    main()
