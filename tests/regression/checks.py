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
