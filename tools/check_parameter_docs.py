#!/usr/bin/env python3
"""The user guide's parameter table against the parameter descriptions (src/io/ParameterTable.h).

The table between `<!-- table:parameters -->` and `<!-- end:parameters -->` in docs/user-guide.md
is the output of `dembreak describe-parameters`; this check (ctest docs.parameter_reference) fails
with a diff when the two disagree, and `--update` writes the command's output between the markers.

It also fails when a scenario's number is read past the descriptions: a direct numeric read of
Config (`number`, `quantity`, `integer`, `vec3`, the lists) in the stages (src/stage/) or the
scenario parser (src/app/ScenarioParser.cpp) has no default, range or row in the reference, so
every such read goes through io/ParameterReader.h.

    python3 tools/check_parameter_docs.py build/dembreak docs/user-guide.md [--update]
"""
import argparse
import difflib
import pathlib
import re
import subprocess
import sys

BEGIN = "<!-- table:parameters -->\n"
END = "<!-- end:parameters -->\n"


# A numeric read of a scenario table that bypasses io/ParameterReader.h.
DIRECT_READ = re.compile(r"\b\w+\s*\.\s*(number|quantity|integer|vec3|quantity_list|point_list|integer_list)\s*\(")


def direct_numeric_reads(root: pathlib.Path) -> list[str]:
    """file:line of each numeric read of a scenario key outside the descriptions."""
    found = []
    for path in sorted((root / "src" / "stage").glob("*.cpp")) + [root / "src" / "app" / "ScenarioParser.cpp"]:
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if DIRECT_READ.search(line.split("//")[0]):
                found.append(f"{path.relative_to(root)}:{number}: {line.strip()}")
    return found


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dembreak", help="the dembreak binary")
    parser.add_argument("doc", help="the markdown file holding the table between the markers")
    parser.add_argument("--update", action="store_true", help="write the generated table between the markers")
    args = parser.parse_args()

    root = pathlib.Path(args.doc).resolve().parent.parent
    direct = direct_numeric_reads(root)
    if direct:
        print("numbers read without a description (use read_parameter and its kin, io/ParameterReader.h):",
              file=sys.stderr)
        for d in direct:
            print(f"  {d}", file=sys.stderr)
        return 1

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
