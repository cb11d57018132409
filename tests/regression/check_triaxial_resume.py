#!/usr/bin/env python3
"""Resume proof for the triaxial stage, which writes no periodic checkpoints (its confinements run
on copies of the model): a run interrupted by SIGINT while the stage runs saves the model of the
stage's start, and the resume reruns every confinement. Every output of the resumed run must equal
the uninterrupted run's byte for byte (timing.json, wall-clock seconds, and the interrupt's own
checkpoint apart).

  check_triaxial_resume.py DEMBREAK SCENARIO STRAIGHT_DIR WORK_DIR -- [run arguments]

STRAIGHT_DIR holds the uninterrupted run made with the same run arguments; SCENARIO is
tests/regression/scenarios/quick-triaxial.toml (its save stage, just before the triaxial one,
tells when to interrupt)."""
import filecmp
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

from check_resume import files, split_extra

IGNORED = {"timing.json", "interrupted.ckpt"}


def main() -> int:
    argv, extra = split_extra(sys.argv[1:])
    dembreak, scenario, straight, work = argv[0], argv[1], pathlib.Path(argv[2]), pathlib.Path(argv[3])
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    out = work / "run"
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    # The triaxial stage follows the `save` stage that writes specimen.ckpt (quick-triaxial.toml):
    # once that file is there, the stage runs for about 12 s on one thread.
    stderr_path = work / "interrupted.stderr"
    with open(stderr_path, "wb") as err:
        proc = subprocess.Popen([dembreak, "run", scenario, "--out", str(out), "--quiet", *extra],
                                stdout=subprocess.DEVNULL, stderr=err, env=env)
        deadline = time.monotonic() + 600
        while proc.poll() is None and time.monotonic() < deadline:
            if (out / "specimen.ckpt").is_file():
                time.sleep(2.0)  # inside the first confinement
                proc.send_signal(signal.SIGINT)
                break
            time.sleep(0.02)
        rc = proc.wait(timeout=600)
    if rc != 128 + signal.SIGINT or not (out / "interrupted.ckpt").is_file():
        print(f"FAIL: the run was not interrupted inside the triaxial stage (exit {rc}); stderr: "
              f"{stderr_path.read_bytes()[-400:]!r}")
        return 1
    resumed = subprocess.run([dembreak, "run", scenario, "--out", str(out), "--quiet", *extra, "--resume",
                              str(out / "interrupted.ckpt")], env=env, capture_output=True, text=True)
    if resumed.returncode != 0:
        print(f"FAIL: the resume exited {resumed.returncode}: {resumed.stderr[-400:]}")
        return 1
    expected, got = files(straight) - IGNORED, files(out) - IGNORED
    failures = 0
    for name in sorted(expected | got):
        if name not in got or name not in expected:
            print(f"FAIL: {name} only in {'the straight run' if name in expected else 'the resumed run'}")
            failures += 1
        elif not filecmp.cmp(straight / name, out / name, shallow=False):
            print(f"FAIL: {name} differs from the straight run's")
            failures += 1
    if failures == 0:
        print(f"PASS: interrupted inside the triaxial stage and resumed: {len(expected)} files byte-identical")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
