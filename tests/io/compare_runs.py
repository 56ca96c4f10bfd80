#!/usr/bin/env python3
"""compare_runs.py A B FILE...: the two runs' summary.json results are equal
and the named files (relative to each output folder; globs allowed) are
byte-identical. Exit 1 with the differences otherwise."""
import glob
import json
import os
import sys


def results(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    if summary["status"] != "ok":
        sys.exit(f"{folder}: status {summary['status']}: {summary.get('error')}")
    return summary["results"]


def main():
    a, b, patterns = sys.argv[1], sys.argv[2], sys.argv[3:]
    problems = []
    ra, rb = results(a), results(b)
    if ra != rb:
        for k in sorted(set(ra) | set(rb)):
            if ra.get(k) != rb.get(k):
                problems.append(f"result {k}: {ra.get(k)!r} against {rb.get(k)!r}")
    compared = 0
    for pattern in patterns:
        names = sorted(os.path.relpath(p, a) for p in glob.glob(os.path.join(a, pattern)))
        if not names:
            problems.append(f"{a}: no file matches {pattern}")
        for name in names:
            pa, pb = os.path.join(a, name), os.path.join(b, name)
            if not os.path.exists(pb):
                problems.append(f"{pb} is missing")
                continue
            with open(pa, "rb") as fa, open(pb, "rb") as fb:
                if fa.read() != fb.read():
                    problems.append(f"{name} differs")
            compared += 1
    if problems:
        print(f"{a} and {b} differ:\n  " + "\n  ".join(problems))
        sys.exit(1)
    print(f"{a} and {b}: results and {compared} files identical")


main()
