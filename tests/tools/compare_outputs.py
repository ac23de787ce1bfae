#!/usr/bin/env python3
"""Compare the output folders of two builds of nodal, case by case, to show that a change kept
the results: every metric of summary.json (and of its study) equal bit for bit, and every frame
(.vtp), series (.pvd) and table (.csv) byte for byte. Timings and speeds are left out (keys
ending in _seconds, particle_steps_per_second, the "timings" object). checkpoint.json is compared
by the state it saves (the layout of its probes may change between versions).

Usage:
    python3 tests/tools/compare_outputs.py BEFORE_DIR AFTER_DIR

where each folder holds one output folder per case, e.g. made by
    for c in cases/*.toml; do nodal run "$c" --out BEFORE_DIR/$(basename "$c" .toml) -q; done
Exit status 0 when everything compared equal, 1 otherwise (each difference is printed).
"""

import json
import pathlib
import sys

SKIPPED_METRICS = ("particle_steps_per_second",)


def timing(key):
    key = key.removeprefix("rate_")
    return key.endswith("_seconds") or key in SKIPPED_METRICS


def metrics_of(summary):
    out = {k: v for k, v in summary.get("metrics", {}).items() if not timing(k)}
    study = summary.get("study") or {}
    for key, value in study.get("columns", study).items():
        if not timing(key):
            out[f"study.{key}"] = json.dumps(value)
    return out


# The state a checkpoint saves, compared value for value.
CHECKPOINT_STATE = (
    "dimension", "step", "time", "positions", "velocities", "variables", "external_work",
    "dissipated", "initial_energy", "frame", "series", "history", "viscous_forces",
)


def compare_case(before, after):
    problems = []
    a = json.loads((before / "summary.json").read_text())
    b = json.loads((after / "summary.json").read_text())
    ma, mb = metrics_of(a), metrics_of(b)
    for key in sorted(set(ma) | set(mb)):
        if ma.get(key) != mb.get(key):
            problems.append(f"metric {key}: {ma.get(key)!r} -> {mb.get(key)!r}")
    files_a = {p.relative_to(before) for p in before.rglob("*") if p.is_file()}
    files_b = {p.relative_to(after) for p in after.rglob("*") if p.is_file()}
    compared = (".vtp", ".pvd", ".csv")
    for rel in sorted(files_a | files_b):
        if rel.suffix not in compared and rel.name != "checkpoint.json":
            continue
        if rel not in files_a or rel not in files_b:
            problems.append(f"{rel}: only in {'before' if rel in files_a else 'after'}")
            continue
        if rel.name == "checkpoint.json":
            ca = json.loads((before / rel).read_text())
            cb = json.loads((after / rel).read_text())
            for key in CHECKPOINT_STATE:
                if ca.get(key) != cb.get(key):
                    problems.append(f"{rel}: {key} differs")
        elif (before / rel).read_bytes() != (after / rel).read_bytes():
            problems.append(f"{rel}: differs")
    return problems


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    before, after = map(pathlib.Path, sys.argv[1:])
    failed = 0
    for case in sorted(p for p in before.iterdir() if (p / "summary.json").exists()):
        other = after / case.name
        if not (other / "summary.json").exists():
            print(f"{case.name}: no summary.json in {other}")
            failed += 1
            continue
        problems = compare_case(case, other)
        print(f"{case.name}: {'same' if not problems else 'DIFFERENT'}")
        for p in problems[:20]:
            print(f"    {p}")
        failed += bool(problems)
    print(f"{failed} case(s) differ")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
