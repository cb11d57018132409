#!/usr/bin/env python3
"""The user guide's parameter table against the parameter descriptions (src/io/ParameterTable.h).

The table between `<!-- table:parameters -->` and `<!-- end:parameters -->` in docs/user-guide.md
is the output of `dembreak describe-parameters`; this check (ctest docs.parameter_reference) fails
with a diff when the two disagree, and `--update` writes the command's output between the markers.

    python3 tools/check_parameter_docs.py build/dembreak docs/user-guide.md [--update]
"""
import argparse
import difflib
import subprocess
import sys

BEGIN = "<!-- table:parameters -->\n"
END = "<!-- end:parameters -->\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dembreak", help="the dembreak binary")
    parser.add_argument("doc", help="the markdown file holding the table between the markers")
    parser.add_argument("--update", action="store_true", help="write the generated table between the markers")
    args = parser.parse_args()

    generated = subprocess.run([args.dembreak, "describe-parameters"], check=True, capture_output=True,
                               text=True).stdout
    with open(args.doc, encoding="utf-8") as f:
        text = f.read()
    begin, end = text.find(BEGIN), text.find(END)
    if begin < 0 or end < begin:
        print(f"{args.doc}: no '{BEGIN.strip()}' … '{END.strip()}' markers", file=sys.stderr)
        return 1
    documented = text[begin + len(BEGIN):end]
    if documented == generated:
        print(f"{args.doc}: the parameter table matches `dembreak describe-parameters`")
        return 0
    if args.update:
        with open(args.doc, "w", encoding="utf-8") as f:
            f.write(text[:begin + len(BEGIN)] + generated + text[end:])
        print(f"{args.doc}: parameter table updated")
        return 0
    print(f"{args.doc}: the parameter table differs from `dembreak describe-parameters` (run "
          f"`python3 tools/check_parameter_docs.py {args.dembreak} {args.doc} --update`):", file=sys.stderr)
    sys.stderr.writelines(difflib.unified_diff(documented.splitlines(keepends=True), generated.splitlines(keepends=True),
                                               "documented", "described"))
    return 1


if __name__ == "__main__":
    sys.exit(main())
