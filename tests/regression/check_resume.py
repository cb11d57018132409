#!/usr/bin/env python3
"""Resume proof: a run made with `[output] checkpoint_interval` and `keep_checkpoints = true` is
resumed from a periodic checkpoint taken inside each of the named stages (the middle one of that
stage's checkpoints), each into a folder of its own holding what the run's `save`, `vtk` and
`forces` stages before that stage wrote and the VTK frames (`[output] vtk_interval`, files `step-STEP_*.vtp`) up to the
checkpoint's step with the .pvd collections (as a resume in the run's own folder finds them), and
every output file of the resumed run must equal the uninterrupted run's byte for byte
(timing.json, wall-clock seconds, apart; the periodic checkpoints and frames the resumed run
starts after are not written by it; the collections it rewrites must come out the same).

  check_resume.py DEMBREAK SCENARIO STRAIGHT_DIR WORK_DIR --stages a,b,c [--all] -- [run arguments]

The run arguments are those the straight run was made with (its --set overrides, --threads); with
--all, every stage that holds a periodic checkpoint is resumed."""
import argparse
import filecmp
import json
import pathlib
import re
import shutil
import subprocess
import sys

IGNORED = {"timing.json"}
KEPT = re.compile(r"checkpoint-(\d+)-(.+)\.ckpt$")
FRAME = re.compile(r"^step-(\d+)_[a-z]+\.vtp$")


def files(root: pathlib.Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*") if p.is_file()}


def split_extra(argv: list[str]) -> tuple[list[str], list[str]]:
    """The check's own arguments, and those after `--`, passed on to every `dembreak run`."""
    if "--" not in argv:
        return argv, []
    k = argv.index("--")
    return argv[:k], argv[k + 1:]


def main() -> int:
    argv, extra = split_extra(sys.argv[1:])
    ap = argparse.ArgumentParser()
    ap.add_argument("dembreak")
    ap.add_argument("scenario")
    ap.add_argument("straight", type=pathlib.Path)
    ap.add_argument("work", type=pathlib.Path)
    ap.add_argument("--stages", default="")
    ap.add_argument("--all", action="store_true")
    args = ap.parse_args(argv)

    by_stage: dict[str, list[tuple[int, pathlib.Path]]] = {}
    for p in sorted(args.straight.glob("checkpoint-*.ckpt")):
        m = KEPT.match(p.name)
        if m:
            by_stage.setdefault(m.group(2), []).append((int(m.group(1)), p))
    wanted = sorted(by_stage) if args.all else [s for s in args.stages.split(",") if s]
    if not wanted:
        print("FAIL: no stage to resume in (no kept periodic checkpoints?)")
        return 1
    failures = 0
    straight_files = files(args.straight)
    reports = json.loads((args.straight / "summary.json").read_text())["stages"]
    order = [r["name"] for r in reports]
    for stage in wanted:
        kept = by_stage.get(stage)
        if not kept:
            print(f"FAIL: {stage}: no periodic checkpoint inside it in {args.straight}")
            failures += 1
            continue
        step, ckpt = kept[len(kept) // 2]
        out = args.work / stage
        if out.exists():
            shutil.rmtree(out)
        out.mkdir(parents=True)
        earlier = set()
        for r in reports[:order.index(stage)] if stage in order else []:
            written = [r["file"]] if r["type"] == "save" else list(r["files"].values()) if r["type"] in ("vtk", "forces") else []
            for f in written:
                (out / f).parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(args.straight / f, out / f)
                earlier.add(f)
        frames = [p for p in args.straight.rglob("step-*.vtp") if (m := FRAME.match(p.name)) and int(m.group(1)) <= step]
        for p in frames + (list(args.straight.rglob("*.pvd")) if frames else []):
            rel = p.relative_to(args.straight)
            (out / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(p, out / rel)
            if p.suffix == ".vtp":
                earlier.add(str(rel))
        cmd = [args.dembreak, "run", args.scenario, "--out", str(out), "--quiet", *extra, "--resume", str(ckpt)]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            print(f"FAIL: {stage}: resume from {ckpt.name} exited {proc.returncode}: {proc.stderr.strip()[-400:]}")
            failures += 1
            continue
        resumed_files = files(out)
        # The kept checkpoints up to the one resumed from belong to the straight run only.
        before = {str(p.relative_to(args.straight)) for s in by_stage.values() for n, p in s if n <= step}
        expected = straight_files - IGNORED - before - earlier
        missing = sorted(expected - resumed_files)
        resumed_files -= earlier
        extra_files = sorted(resumed_files - straight_files - IGNORED)
        differing = sorted(f for f in expected & resumed_files
                           if not filecmp.cmp(args.straight / f, out / f, shallow=False))
        if missing or extra_files or differing:
            print(f"FAIL: {stage}: resumed at step {step}: differing {differing[:8]}, missing {missing[:8]}, "
                  f"extra {extra_files[:8]}")
            failures += 1
        else:
            print(f"ok: {stage}: resumed at step {step}, {len(expected)} output files byte-identical")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
