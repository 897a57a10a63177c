#!/usr/bin/env python3
"""Are two report folders the same run? Every file but report.json, index.html,
junit.xml and the frame-time plots must match byte for byte; report.json must match value by value once the fields
that describe the run rather than its results (times, dates, machine, revision, cache use)
are dropped. Prints the first differences; exits 0 when the same, 1 when not, 2 on bad input.

  scripts/same_report.py out/before out/after
"""
import json
import os
import sys

RUN_FIELDS = {"created_utc", "timing_s", "machine", "suite", "reference_cache", "frame_ms",
              "time_s"}
TEXT_WITH_TIMES = {"report.json", "index.html", "junit.xml"}


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in RUN_FIELDS}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def diff(a, b, path, out):
    if len(out) >= 20:
        return
    if type(a) is not type(b):
        out.append(f"{path}: {a!r} != {b!r}")
    elif isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(f"{path}/{k}: only in {'second' if k not in a else 'first'}")
            else:
                diff(a[k], b[k], f"{path}/{k}", out)
    elif isinstance(a, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(a)} items != {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            diff(x, y, f"{path}[{i}]", out)
    elif a != b:
        out.append(f"{path}: {a!r} != {b!r}")


def files(root):
    found = set()
    for folder, _, names in os.walk(root):
        for name in names:
            found.add(os.path.relpath(os.path.join(folder, name), root))
    return found


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    first, second = sys.argv[1:]
    problems = []
    for root in (first, second):
        if not os.path.isfile(os.path.join(root, "report.json")):
            print(f"same_report: {root}: no report.json", file=sys.stderr)
            sys.exit(2)
    a, b = files(first), files(second)
    problems += [f"only in {first}: {f}" for f in sorted(a - b)]
    problems += [f"only in {second}: {f}" for f in sorted(b - a)]
    for name in sorted(a & b):
        if os.path.basename(name) in TEXT_WITH_TIMES and os.path.dirname(name) == "":
            continue
        if name.endswith("_frame_ms.svg"):  # the per-frame time plots
            continue
        with open(os.path.join(first, name), "rb") as x, open(os.path.join(second, name), "rb") as y:
            if x.read() != y.read():
                problems.append(f"differs: {name}")
    with open(os.path.join(first, "report.json")) as x, open(os.path.join(second, "report.json")) as y:
        diff(strip(json.load(x)), strip(json.load(y)), "report.json", problems)
    for p in problems[:40]:
        print(p)
    print(f"same_report: {len(a & b)} files compared, {len(problems)} differences")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
