#!/usr/bin/env python3
"""Compares the ccm_summary of two ccm-bench JSONs (written by scripts/run-bench.sh): every
deformer's time per frame and its ratios (x LBS, x baseline LBS, x triad) side by side, new
over old, and the targets whose verdict changed. What `make bench-compare` prints, against the
previous run that run-bench.sh keeps as bench.previous.json.

Usage: bench_summary_compare.py OLD_JSON NEW_JSON [--fail-above PERCENT]
  --fail-above P   exit 1 when a deformer's frame time grew by more than P percent.
Standard library only. Quote the ratios: absolute times move with the machine's load.
"""

import argparse
import json
import sys


def summary(path):
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"bench_summary_compare: cannot read {path}: {e}")
    s = data.get("ccm_summary")
    if not isinstance(s, dict):
        sys.exit(f"bench_summary_compare: {path} has no ccm_summary (not written by run-bench.sh)")
    return s


def cell(v, digits=3):
    return "-" if v is None else f"{v:.{digits}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--fail-above", type=float, default=None)
    args = ap.parse_args()
    old, new = summary(args.old), summary(args.new)
    key = lambda r: (r["method"], r["threads"], r["nominal_vertices"])
    old_rows = {key(r): r for r in old.get("per_frame", [])}
    print(f"old: {args.old} ({old.get('machine', {}).get('date')}, load {old.get('machine', {}).get('load_avg')})")
    print(f"new: {args.new} ({new.get('machine', {}).get('date')}, load {new.get('machine', {}).get('load_avg')})\n")
    header = ("method", "thr", "vertices", "old ms", "new ms", "new/old", "x LBS old", "x LBS new",
              "x base old", "x base new", "x triad old", "x triad new")
    rows, worse = [], []
    for r in new.get("per_frame", []):
        o = old_rows.get(key(r))
        ratio = r["frame_ms"] / o["frame_ms"] if o and o.get("frame_ms") else None
        if ratio is not None and args.fail_above is not None and (ratio - 1) * 100 > args.fail_above:
            worse.append((key(r), ratio))
        get = lambda row, k: row.get(k) if row else None
        rows.append((r["method"], str(r["threads"]), str(r["nominal_vertices"]),
                     cell(get(o, "frame_ms")), cell(r["frame_ms"]), cell(ratio, 2),
                     cell(get(o, "time_vs_lbs"), 2), cell(r.get("time_vs_lbs"), 2),
                     cell(get(o, "time_vs_baseline_lbs"), 2), cell(r.get("time_vs_baseline_lbs"), 2),
                     cell(get(o, "fraction_of_triad"), 2), cell(r.get("fraction_of_triad"), 2)))
    widths = [max(len(h), *(len(row[i]) for row in rows)) if rows else len(h)
              for i, h in enumerate(header)]
    print("  ".join(h.ljust(w) for h, w in zip(header, widths)))
    print("  ".join("-" * w for w in widths))
    for row in rows:
        print("  ".join(c.ljust(w) for c, w in zip(row, widths)))
    old_checks = {c["what"]: c for c in old.get("checks", [])}
    changed = [(c, old_checks.get(c["what"])) for c in new.get("checks", [])
               if c["what"] in old_checks and old_checks[c["what"]]["pass"] != c["pass"]]
    print("\nTargets whose verdict changed:" if changed else "\nNo target changed its verdict.")
    for c, o in changed:
        print(f"  {c['what']}: {cell(o['value'])} {'PASS' if o['pass'] else 'MISS'} -> "
              f"{cell(c['value'])} {'PASS' if c['pass'] else 'MISS'} (target {c['target']})")
    if worse:
        print(f"\nSlower by more than {args.fail_above} %:")
        for (m, t, n), ratio in worse:
            print(f"  {m}/tbb_threads:{t}/vertices:{n}: x{ratio:.2f}")
        sys.exit(1)


if __name__ == "__main__":
    main()
