#!/usr/bin/env python3
"""Checks that two trees of case runs hold the same results, bit for bit.

Usage: python3 scripts/compare_runs.py BEFORE AFTER

BEFORE and AFTER hold one output directory per case (as written by
`nodal run cases/<case>.toml --out BEFORE/<case>`). For every case of BEFORE it compares the
`metrics` and `study` of `summary.json` exactly (timings and rates are left out) and every frame
and table (`.vtp`, `.vtu`, `.csv`) byte for byte. Prints one line per case and exits with 1 if any
case differs or is missing, 0 otherwise. Use it around a refactoring that must not change the
arithmetic (docs/development.md).
"""
import filecmp
import json
import os
import re
import sys

TIMED = re.compile(r"seconds|_s$|rate|per_second|wall")
COMPARED = (".vtp", ".vtu", ".csv")


def differences(a, b, path):
    """The paths where the JSON values `a` and `b` differ, timings left out."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for key in sorted(set(a) | set(b)):
            if TIMED.search(key):
                continue
            if key not in a or key not in b:
                out.append(f"{path}/{key}: only on one side")
            else:
                out += differences(a[key], b[key], f"{path}/{key}")
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} against {len(b)} entries"]
        return [d for i, (u, v) in enumerate(zip(a, b)) for d in differences(u, v, f"{path}[{i}]")]
    return [] if a == b else [f"{path}: {a!r} against {b!r}"]


def compare_case(before, after):
    """The differences of one case's output directories."""
    summary = os.path.join(after, "summary.json")
    if not os.path.exists(summary):
        return ["no summary.json"]
    old = json.load(open(os.path.join(before, "summary.json")))
    new = json.load(open(summary))
    found = []
    for part in ("metrics", "study"):
        found += differences(old.get(part), new.get(part), part)
    for root, _, files in os.walk(before):
        for name in sorted(files):
            if name.endswith(COMPARED):
                first = os.path.join(root, name)
                second = os.path.join(after, os.path.relpath(first, before))
                if not os.path.exists(second) or not filecmp.cmp(first, second, shallow=False):
                    found.append(f"{os.path.relpath(first, before)} differs")
    return found


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    before, after = sys.argv[1:]
    cases = sorted(
        c for c in os.listdir(before) if os.path.exists(os.path.join(before, c, "summary.json"))
    )
    if not cases:
        sys.exit(f"error: no case output (summary.json) under {before}")
    failed = 0
    for case in cases:
        found = compare_case(os.path.join(before, case), os.path.join(after, case))
        print(f"{case}: {'identical' if not found else '; '.join(found[:3])}")
        failed += bool(found)
    print(f"{len(cases) - failed} of {len(cases)} cases identical")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
