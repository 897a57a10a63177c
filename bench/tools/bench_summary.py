#!/usr/bin/env python3
"""Turns one ccm-bench JSON (Google Benchmark format) into the figures the suite promises.

Reads the JSON written by `ccm-bench --benchmark_out=... --benchmark_out_format=json`,
computes every ratio against its target (fraction of triad bandwidth, method / LBS time,
1 -> 2 thread speed-up, O(N) fit RMS, render time), prints them as a table, stores them in
the same JSON under the key "ccm_summary" (Google Benchmark's compare.py reads only
"benchmarks", so the file stays comparable) and writes a self-contained HTML page with a
log-log plot of vertices per second against mesh size.

Usage: bench_summary.py BENCH_JSON [--html FILE] [--end-to-end STAGES_JSON] [--sweep STAGES_JSON]
Standard library only (no pip on the build machines).
"""

import argparse
import json
import math
import os
import re
import statistics
import sys
import tempfile

UNIT_SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}

FRAME = re.compile(r"^(?P<method>[a-z_]+)/tbb_threads:(?P<threads>\d+)/vertices:(?P<n>\d+)/real_time$")
BASELINE = re.compile(r"^baseline_lbs/vertices:(?P<n>\d+)/real_time$")
BIND = re.compile(r"^(?P<method>[a-z_]+)_bind/vertices:(?P<n>\d+)/real_time$")
STREAM = re.compile(r"^stream_(?P<kind>copy|triad)/tbb_threads:(?P<threads>\d+)/real_time$")
FIT = re.compile(r"^(?P<method>[a-z_]+)/tbb_threads:(?P<threads>\d+)/real_time_(?P<what>BigO|RMS)$")
RENDER_TARGET = "render_frame_with_refit/tbb_threads:2/vertices:10000/pixels:512/real_time"

# The targets of issues 7 and 28 (measured as ratios in one run, on 2 cores).
TARGET_LBS_TRIAD_FRACTION = 0.70
TARGET_TIME_RATIO = {"ccm": 1.5, "psd": 2.0, "dqs": 2.0, "cor": 2.0, "ddm": 3.0}
TARGET_FIT_RMS = 0.10
TARGET_THREAD_SPEEDUP = 1.7
TARGET_RENDER_MS = 20.0
LARGEST = 1000000


def fail(message):
    sys.exit(f"bench_summary: {message}")


def load(path):
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"cannot read {path}: {e}")
    if not isinstance(data, dict) or "benchmarks" not in data:
        fail(f"{path}: not a Google Benchmark JSON (no 'benchmarks' list)")
    return data


def representative_runs(benchmarks):
    """One record per run name: the median aggregate when repetitions ran, else the mean of
    the iteration runs (a single run is its own mean). Errored runs are reported apart."""
    iterations, medians, errors = {}, {}, {}
    for b in benchmarks:
        if b.get("error_occurred"):
            errors[b["run_name"]] = b.get("error_message", "error")
            continue
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[b["run_name"]] = b
        else:
            iterations.setdefault(b["run_name"], []).append(b)
    chosen = {}
    for name, runs in iterations.items():
        if name in medians:
            chosen[name] = medians[name]
            continue
        merged = dict(runs[0])
        for key in ("real_time", "cpu_time", "items_per_second", "bytes_per_second"):
            if key in merged:
                merged[key] = statistics.fmean(r[key] for r in runs)
        chosen[name] = merged
    return chosen, errors


def seconds(record):
    return record["real_time"] * UNIT_SECONDS[record["time_unit"]]


def plain_name(name):
    """Names without Google Benchmark's "/process_time" marker (process CPU time measured)."""
    return name.replace("/process_time", "")


def cpu_seconds(record):
    return record["cpu_time"] * UNIT_SECONDS[record["time_unit"]]


def summarise(data):
    runs, errors = representative_runs(data["benchmarks"])
    stream, frames, binds, fits, others, stream_cores = {}, {}, {}, {}, {}, {}
    baseline = {}  # nominal vertices -> the plain single-threaded LBS loop of bench/
    for name, r in runs.items():
        name = plain_name(name)
        if m := STREAM.match(name):
            stream[(m["kind"], int(m["threads"]))] = r["bytes_per_second"]
            stream_cores[f"{m['kind']}/tbb_threads:{m['threads']}"] = cpu_seconds(r) / seconds(r)
        elif m := FRAME.match(name):
            frames[(m["method"], int(m["threads"]), int(m["n"]))] = r
        elif m := BASELINE.match(name):
            baseline[int(m["n"])] = r
        elif m := BIND.match(name):
            binds[(m["method"], int(m["n"]))] = r
        else:
            others[name] = r
    for b in data["benchmarks"]:
        if m := FIT.match(plain_name(b["name"])):
            key = (m["method"], int(m["threads"]))
            if m["what"] == "BigO":
                fits.setdefault(key, {})["coefficient_ns"] = b["real_coefficient"] * UNIT_SECONDS[
                    b["time_unit"]] * 1e9
            else:
                fits.setdefault(key, {})["rms"] = b["rms"]

    order = ["lbs", "dqs", "psd", "ccm", "ccm_bulge"]
    methods = sorted({k[0] for k in frames}, key=lambda m: order.index(m) if m in order else 99)
    sizes = sorted({k[2] for k in frames})
    thread_counts = sorted({k[1] for k in frames})
    checks = []

    def check(what, value, target, passed, detail=""):
        checks.append({"what": what, "value": value, "target": target, "pass": bool(passed),
                       "detail": detail})

    def not_run(what, target):
        checks.append({"what": what, "value": None, "target": target, "pass": False,
                       "detail": "not measured in this run"})

    order = {m: i for i, m in enumerate(methods)}
    per_frame = []
    for (method, threads, n), r in sorted(frames.items(), key=lambda kv: (order[kv[0][0]], kv[0][1:])):
        triad = stream.get(("triad", threads))
        lbs = frames.get(("lbs", threads, n))
        row = {
            "method": method, "threads": threads, "nominal_vertices": n,
            "vertices": r.get("vertices"), "frame_ms": seconds(r) * 1e3,
            "vertices_per_second": r.get("items_per_second"),
            "bytes_per_vertex": r.get("bytes_per_vertex"),
            "bytes_per_second": r.get("bytes_per_second"),
            "fraction_of_triad": (r["bytes_per_second"] / triad) if triad else None,
            "time_vs_lbs": (seconds(r) / seconds(lbs)) if lbs else None,
            # Over the hand-written single-threaded LBS loop of bench/ (baseline_lbs), same
            # mesh and run: a yardstick that does not move when the kernel's LBS does.
            "time_vs_baseline_lbs": (seconds(r) / seconds(baseline[n])) if n in baseline else None,
            # cpu_time is the process's CPU time. On one thread it is the work itself, whatever
            # else the machine runs: the ratio that survives a busy machine (wall-clock ratios
            # are the targets). cores = CPU / wall: how many cores the run really got.
            "cpu_ms": cpu_seconds(r) * 1e3,
            "cores": cpu_seconds(r) / seconds(r),
            "cpu_time_vs_lbs": (cpu_seconds(r) / cpu_seconds(lbs)) if lbs and threads == 1 else None,
        }
        per_frame.append(row)

    # Bandwidth: LBS at the largest size on 2 threads.
    lbs_big = frames.get(("lbs", 2, LARGEST))
    if lbs_big and ("triad", 2) in stream:
        fraction = lbs_big["bytes_per_second"] / stream[("triad", 2)]
        check("LBS 1M vertices, 2 threads: fraction of triad bandwidth", fraction,
              f">= {TARGET_LBS_TRIAD_FRACTION:.2f}", fraction >= TARGET_LBS_TRIAD_FRACTION,
              f"{lbs_big['bytes_per_second'] / 1e9:.2f} GB/s of {stream[('triad', 2)] / 1e9:.2f} GB/s")
    else:
        not_run("LBS 1M vertices, 2 threads: fraction of triad bandwidth",
                f">= {TARGET_LBS_TRIAD_FRACTION:.2f}")
    # Method / LBS time, at every size and thread count (the worst case is the verdict).
    for method, limit in TARGET_TIME_RATIO.items():
        ratios = [(row["time_vs_lbs"], row["nominal_vertices"], row["threads"]) for row in per_frame
                  if row["method"] == method and row["time_vs_lbs"] is not None]
        if not ratios:
            not_run(f"{method.upper()} / LBS time per frame", f"<= {limit}")
            continue
        at_big = [r for r in ratios if r[1] == LARGEST and r[2] == 2]
        if at_big:
            check(f"{method.upper()} / LBS time per frame, 1M vertices, 2 threads", at_big[0][0],
                  f"<= {limit}", at_big[0][0] <= limit)
        worst = max(ratios)
        check(f"{method.upper()} / LBS time per frame, worst size and threads", worst[0],
              f"<= {limit}", worst[0] <= limit, f"at {worst[1]} vertices, {worst[2]} threads")
    # Linear scaling and thread speed-up.
    for (method, threads), fit in sorted(fits.items()):
        if "rms" in fit:
            check(f"{method.upper()} O(N) fit RMS, {threads} thread(s)", fit["rms"],
                  f"< {TARGET_FIT_RMS:.2f}", fit["rms"] < TARGET_FIT_RMS,
                  f"{fit.get('coefficient_ns', float('nan')):.2f} ns per vertex")
    for method in methods:
        one, two = frames.get((method, 1, LARGEST)), frames.get((method, 2, LARGEST))
        if one and two:
            speedup = seconds(one) / seconds(two)
            # cpu_time is the process's CPU time: cpu / real = cores the run really got, and
            # 2 x (CPU at 1 thread / CPU at 2 threads) = the speed-up two free cores would give.
            cores = cpu_seconds(two) / seconds(two)
            free_core_estimate = 2.0 * cpu_seconds(one) / cpu_seconds(two)
            check(f"{method.upper()} speed-up 1 -> 2 threads at 1M vertices", speedup,
                  f">= {TARGET_THREAD_SPEEDUP}", speedup >= TARGET_THREAD_SPEEDUP,
                  f"got {cores:.2f} cores; even-split CPU estimate {free_core_estimate:.2f}")
    render = {plain_name(k): v for k, v in runs.items()}.get(RENDER_TARGET)
    if render:
        ms = seconds(render) * 1e3
        check("Render 512x512 frame of the 10k cylinder incl. refit, 2 threads (ms)", ms,
              f"< {TARGET_RENDER_MS:.0f}", ms < TARGET_RENDER_MS)
    else:
        not_run("Render 512x512 frame of the 10k cylinder incl. refit, 2 threads (ms)",
                f"< {TARGET_RENDER_MS:.0f}")

    return {
        "machine": {k: data.get("context", {}).get(k) for k in
                    ("host_name", "num_cpus", "mhz_per_cpu", "load_avg", "library_build_type",
                     "date")},
        "stream_bytes_per_second": {f"{k}/tbb_threads:{t}": v for (k, t), v in sorted(stream.items())},
        "stream_cores": stream_cores,
        "per_frame": per_frame,
        "baseline_lbs_ms": {str(n): seconds(r) * 1e3 for n, r in sorted(baseline.items())},
        # Every deformer's time per frame over the baseline's, by method, threads and size.
        "time_vs_baseline_lbs": [
            {"method": row["method"], "threads": row["threads"],
             "nominal_vertices": row["nominal_vertices"], "ratio": row["time_vs_baseline_lbs"]}
            for row in per_frame if row["time_vs_baseline_lbs"] is not None],
        "bind_ms": [{"method": m, "nominal_vertices": n, "bind_ms": seconds(r) * 1e3}
                    for (m, n), r in sorted(binds.items())],
        "fits": [{"method": m, "threads": t, **f} for (m, t), f in sorted(fits.items())],
        "other_benchmarks": [{"name": name, "real_ms": seconds(r) * 1e3,
                              "items_per_second": r.get("items_per_second")}
                             for name, r in sorted(others.items())],
        "errors": errors,
        "checks": checks,
        "methods": methods, "sizes": sizes, "thread_counts": thread_counts,
    }


def fmt_value(v):
    if v is None:
        return "-"
    if isinstance(v, float):
        if v != 0 and (abs(v) >= 1e5 or abs(v) < 1e-2):
            return f"{v:.3g}"
        return f"{v:.3f}" if abs(v) < 10 else f"{v:.1f}"
    return str(v)


def print_table(rows, columns, out):
    widths = [max(len(c), *(len(fmt_value(r.get(k))) for r in rows)) if rows else len(c)
              for c, k in columns]
    out.write("  ".join(c.ljust(w) for (c, _), w in zip(columns, widths)) + "\n")
    out.write("  ".join("-" * w for w in widths) + "\n")
    for r in rows:
        out.write("  ".join(fmt_value(r.get(k)).ljust(w) for (_, k), w in zip(columns, widths)) + "\n")


def print_summary(s, out=sys.stdout):
    m = s["machine"]
    out.write(f"\nMachine: {m['host_name']}, {m['num_cpus']} CPUs at {m['mhz_per_cpu']} MHz, "
              f"load average {m['load_avg']}, {m['date']}\n\n")
    out.write("Memory bandwidth (STREAM-style, GB/s; cores = CPU / wall time the run got):\n")
    for name, v in s["stream_bytes_per_second"].items():
        out.write(f"  {name:<28} {v / 1e9:8.2f}   cores {s['stream_cores'].get(name, float('nan')):.2f}\n")
    out.write("\nPer frame (90-degree bend):\n")
    rows = [dict(r, mvps=(r["vertices_per_second"] or 0) / 1e6, gbps=(r["bytes_per_second"] or 0) / 1e9)
            for r in s["per_frame"]]
    print_table(rows, [("method", "method"), ("threads", "threads"), ("vertices", "nominal_vertices"),
                       ("frame ms", "frame_ms"), ("Mvert/s", "mvps"), ("B/vertex", "bytes_per_vertex"),
                       ("GB/s", "gbps"), ("x triad", "fraction_of_triad"), ("x LBS", "time_vs_lbs"),
                       ("x base", "time_vs_baseline_lbs"),
                       ("cpu ms", "cpu_ms"), ("cores", "cores"), ("x LBS cpu", "cpu_time_vs_lbs")], out)
    out.write("(x triad: bytes_per_vertex x vertices/s over the triad bandwidth at the same thread\n"
              " count; x LBS: wall time over LBS's, same mesh and threads; cpu ms: process CPU time\n"
              " per frame; cores: cpu / wall, the cores the run really got; x LBS cpu: the CPU-time\n"
              " ratio on 1 thread, robust to a busy machine; x base: wall time over the plain\n"
              " single-threaded LBS loop of bench/, baseline_lbs, same mesh.)\n")
    if s["bind_ms"]:
        out.write("\nBind (constructor, all bind-pose work; 2 threads):\n")
        print_table(s["bind_ms"], [("method", "method"), ("vertices", "nominal_vertices"),
                                   ("bind ms", "bind_ms")], out)
    if s["other_benchmarks"]:
        out.write("\nValidators, renderers and the rest:\n")
        rows = [dict(r, mips=(r["items_per_second"] or 0) / 1e6 if r["items_per_second"] else None)
                for r in s["other_benchmarks"]]
        print_table(rows, [("benchmark", "name"), ("ms", "real_ms"), ("M items/s", "mips")], out)
    if s.get("end_to_end"):
        out.write("\nDefault report end to end (ccm-suite run):\n")
        print_table(s["end_to_end"], [("stage", "stage"), ("seconds", "seconds")], out)
    if s.get("sweep"):
        out.write("\nBig-mesh sweep end to end (scenarios/bench_sweep.toml, --no-images):\n")
        print_table(s["sweep"], [("stage", "stage"), ("seconds", "seconds")], out)
    if s["errors"]:
        out.write("\nBenchmarks that reported an error (their checks failed):\n")
        for name, msg in s["errors"].items():
            out.write(f"  {name}: {msg}\n")
    out.write("\nTargets:\n")
    print_table([dict(c, verdict="PASS" if c["pass"] else ("NOT RUN" if c["value"] is None else "MISS"))
                 for c in s["checks"]],
                [("figure", "what"), ("value", "value"), ("target", "target"),
                 ("verdict", "verdict"), ("detail", "detail")], out)
    missed = sum(not c["pass"] for c in s["checks"])
    out.write(f"\n{len(s['checks']) - missed} of {len(s['checks'])} targets met.\n")


def svg_loglog(series, width=640, height=400):
    """A log-log line plot as inline SVG: series = [(label, [(x, y), ...]), ...]."""
    points = [p for _, pts in series for p in pts if p[0] > 0 and p[1] > 0]
    if not points:
        return "<p>No throughput figures in this run.</p>"
    lx = [math.log10(p[0]) for p in points]
    ly = [math.log10(p[1]) for p in points]
    # A decade boundary within 1 % counts as reached (1000002 vertices is "1e6").
    x0, x1 = math.floor(min(lx) + 0.005), math.ceil(max(lx) - 0.005)
    y0, y1 = math.floor(min(ly) + 0.005), math.ceil(max(ly) - 0.005)
    if x1 == x0: x1 += 1
    if y1 == y0: y1 += 1
    left, right, top, bottom = 70, 160, 20, 50

    def px(x): return left + (math.log10(x) - x0) / (x1 - x0) * (width - left - right)
    def py(y): return height - bottom - (math.log10(y) - y0) / (y1 - y0) * (height - top - bottom)

    colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"]
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
             f'font-family="sans-serif" font-size="11">']
    for e in range(x0, x1 + 1):
        x = left + (e - x0) / (x1 - x0) * (width - left - right)
        parts.append(f'<line x1="{x:.1f}" y1="{top}" x2="{x:.1f}" y2="{height - bottom}" stroke="#ddd"/>')
        parts.append(f'<text x="{x:.1f}" y="{height - bottom + 15}" text-anchor="middle">1e{e}</text>')
    for e in range(y0, y1 + 1):
        y = height - bottom - (e - y0) / (y1 - y0) * (height - top - bottom)
        parts.append(f'<line x1="{left}" y1="{y:.1f}" x2="{width - right}" y2="{y:.1f}" stroke="#ddd"/>')
        parts.append(f'<text x="{left - 5}" y="{y + 4:.1f}" text-anchor="end">1e{e}</text>')
    parts.append(f'<text x="{(left + width - right) / 2}" y="{height - 10}" text-anchor="middle">'
                 'mesh size (vertices)</text>')
    parts.append(f'<text transform="translate(15,{(top + height - bottom) / 2}) rotate(-90)" '
                 'text-anchor="middle">vertices per second</text>')
    methods = []
    for label, _ in series:
        if label.split(",")[0] not in methods:
            methods.append(label.split(",")[0])
    for i, (label, pts) in enumerate(series):
        # One colour per method; 1 thread dashed, 2 threads solid.
        c = colours[methods.index(label.split(",")[0]) % len(colours)]
        dash = ' stroke-dasharray="5,3"' if "1 thread" in label else ""
        path = " ".join(f"{px(x):.1f},{py(y):.1f}" for x, y in pts)
        parts.append(f'<polyline points="{path}" fill="none" stroke="{c}" stroke-width="2"{dash}/>')
        for x, y in pts:
            parts.append(f'<circle cx="{px(x):.1f}" cy="{py(y):.1f}" r="3" fill="{c}"/>')
        ly_ = top + 15 * i + 10
        parts.append(f'<line x1="{width - right + 10}" y1="{ly_}" x2="{width - right + 30}" y2="{ly_}" '
                     f'stroke="{c}" stroke-width="2"{dash}/>')
        parts.append(f'<text x="{width - right + 35}" y="{ly_ + 4}">{label}</text>')
    parts.append("</svg>")
    return "\n".join(parts)


def throughput_series(s):
    series = []
    for method in s["methods"]:
        for threads in s["thread_counts"]:
            pts = [(r["vertices"] or r["nominal_vertices"], r["vertices_per_second"])
                   for r in s["per_frame"] if r["method"] == method and r["threads"] == threads
                   and r["vertices_per_second"]]
            if pts:
                series.append((f"{method.upper()}, {threads} thread{'s' if threads > 1 else ''}",
                               sorted(pts)))
    return series


def html_page(s):
    import html
    import io
    text = io.StringIO()
    print_summary(s, text)
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>ccm-suite benchmarks</title>"
            "<style>body{font-family:sans-serif;margin:2em}pre{font-size:12px}</style></head><body>"
            "<h1>ccm-suite benchmarks</h1><h2>Deformer throughput against mesh size</h2>"
            + svg_loglog(throughput_series(s)) +
            "<h2>Figures and targets</h2><pre>" + html.escape(text.getvalue()) + "</pre></body></html>\n")


def strict_json(value):
    """Google Benchmark writes NaN for undefined aggregates (the cv of a counter whose mean is
    0); strict JSON readers (nlohmann::json in ccm-suite, browsers) reject it: use null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: strict_json(v) for k, v in value.items()}
    if isinstance(value, list):
        return [strict_json(v) for v in value]
    return value


def write_atomically(path, text):
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-", suffix=os.path.splitext(path)[1])
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("bench_json")
    p.add_argument("--html", help="write the throughput plot and the tables to this HTML file")
    p.add_argument("--end-to-end", help="JSON list of {stage, seconds} from timing ccm-suite run")
    p.add_argument("--sweep", help="the same for the big-mesh sweep (scenarios/bench_sweep.toml)")
    p.add_argument("--no-store", action="store_true", help="do not add ccm_summary to BENCH_JSON")
    args = p.parse_args()
    data = load(args.bench_json)
    summary = summarise(data)
    for key, path in (("end_to_end", args.end_to_end), ("sweep", args.sweep)):
        if not path:
            continue
        try:
            with open(path) as f:
                summary[key] = json.load(f)
        except (OSError, json.JSONDecodeError) as e:
            fail(f"cannot read {path}: {e}")
    summary["plot_series"] = [{"label": l, "points": pts} for l, pts in throughput_series(summary)]
    print_summary(summary)
    if not args.no_store:
        data["ccm_summary"] = summary
        write_atomically(args.bench_json,
                         json.dumps(strict_json(data), indent=1, allow_nan=False) + "\n")
    if args.html:
        write_atomically(args.html, html_page(summary))


if __name__ == "__main__":
    main()
