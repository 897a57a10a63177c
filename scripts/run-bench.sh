#!/usr/bin/env bash
# Runs every benchmark of the suite and writes ONE JSON (Google Benchmark format plus a
# "ccm_summary" key with every figure and ratio against its target), an HTML page with the
# throughput plot, and prints the ratio table.
#
# Usage: scripts/run-bench.sh [BUILD_DIR] [extra ccm-bench flags...]
#   BUILD_DIR            default: build
#   CCM_BENCH_OUT        output folder (default: out/bench) -> bench.json, bench.html; the
#                        bench.json it replaces is kept as bench.previous.json
#   CCM_BENCH_REPS       repetitions per benchmark (default 3; the median is quoted)
#   CCM_BENCH_MIN_TIME   seconds per repetition (default 0.2)
#   CCM_BENCH_END_TO_END 0 skips timing `ccm-suite run` (default 1)
#   CCM_BENCH_SWEEP      0 skips timing the big-mesh sweep, scenarios/bench_sweep.toml
#                        (default 1; its reference cache is kept in $CCM_BENCH_OUT/sweep-cache,
#                        so only the first run solves the references)
set -euo pipefail

build_dir="${1:-build}"
shift || true
out_dir="${CCM_BENCH_OUT:-out/bench}"
reps="${CCM_BENCH_REPS:-3}"
min_time="${CCM_BENCH_MIN_TIME:-0.2}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
python=/usr/bin/python3
[[ -x "$python" ]] || python=python3

bench="$build_dir/bin/ccm-bench"
if [[ ! -x "$bench" ]]; then
  echo "run-bench.sh: $bench not found; build first (make build BUILD_DIR=$build_dir)" >&2
  exit 1
fi
mkdir -p "$out_dir"
json="$out_dir/bench.json"
partial="$out_dir/.bench.json.partial"
rm -f "$partial"

echo "run-bench.sh: $bench, $reps repetitions of >= ${min_time}s each, into $json"
"$bench" --benchmark_out="$partial" --benchmark_out_format=json \
  --benchmark_repetitions="$reps" --benchmark_min_time="$min_time" \
  --benchmark_report_aggregates_only=false --benchmark_counters_tabular=false "$@"

# The default report end to end, split into its stages: ccm-suite writes them to the
# report's report.json ("timing_s": deform, reference, validate, render, write, total); the
# wall time of the whole command (process start, scene generation, exit) is added beside.
end_to_end_args=()
suite="$build_dir/bin/ccm-suite"

# time_suite NAME STAGES_JSON ARGS...: runs `ccm-suite run ARGS` into $out_dir/NAME-report and
# writes its stages ("timing_s" of report.json: deform, reference, validate, render, write,
# total) and the wall time of the whole command (process start, scene generation, exit).
time_suite() {
  local name="$1" stages="$2"
  shift 2
  local report_dir="$out_dir/$name-report" log="$out_dir/$name.log" start end status
  echo "run-bench.sh: timing '$suite run --out $report_dir --force $*'"
  start=$(date +%s.%N)
  if "$suite" run --out "$report_dir" --force "$@" >"$log" 2>&1; then status=0; else status=$?; fi
  end=$(date +%s.%N)
  "$python" - "$report_dir/report.json" "$start" "$end" "$status" "$stages" <<'PY'
import json, sys
report, start, end, status, out = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
rows = []
try:
    with open(report) as f:
        timing = json.load(f).get("timing_s", {})
    rows = [{"stage": k, "seconds": float(v)} for k, v in timing.items()]
except (OSError, ValueError) as e:
    print(f"run-bench.sh: no stage timings ({report}: {e})", file=sys.stderr)
rows.append({"stage": f"command wall time (exit status {status})", "seconds": end - start})
with open(out, "w") as f:
    json.dump(rows, f, indent=1)
PY
  [[ $status == 0 ]] || echo "run-bench.sh: ccm-suite run exited with $status (see $log)" >&2
}

if [[ ! -x "$suite" ]]; then
  echo "run-bench.sh: $suite not built; the end-to-end figures are skipped" >&2
else
  # The default report end to end, split into its stages.
  if [[ "${CCM_BENCH_END_TO_END:-1}" != 0 ]]; then
    time_suite end-to-end "$out_dir/.end_to_end.json"
    end_to_end_args+=(--end-to-end "$out_dir/.end_to_end.json")
  fi
  # The validator on big meshes: the cylinder bend at 12k, 49k and 197k vertices, 4 methods,
  # 16 poses, no images (docs/bench.md, "Measuring big meshes").
  if [[ "${CCM_BENCH_SWEEP:-1}" != 0 ]]; then
    time_suite sweep "$out_dir/.sweep.json" --scenario "$here/../scenarios/bench_sweep.toml" \
      --no-images --cache-dir "$out_dir/sweep-cache"
    end_to_end_args+=(--sweep "$out_dir/.sweep.json")
  fi
fi

"$python" "$here/../bench/tools/bench_summary.py" "$partial" --html "$out_dir/bench.html" \
  "${end_to_end_args[@]}"
# The run before this one stays beside it, for `make bench-compare`.
[[ -f "$json" ]] && mv -f "$json" "$out_dir/bench.previous.json"
mv -f "$partial" "$json"
echo "run-bench.sh: wrote $json and $out_dir/bench.html (the previous run: bench.previous.json)"
