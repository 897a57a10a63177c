#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) in their own build folder, writes the
# seed corpora from the suite's own scenes and scenarios, runs each target for a bounded
# time, prints executions per second and corpus size per target, and fails when a target
# found a crash, a hang, a leak or an out-of-memory (docs/fuzzing.md).
#
# Usage: scripts/run-fuzz.sh [TARGET...]   (default: mesh_io rig_import scenario)
#   FUZZ_BUILD_DIR  build folder (default: build-fuzz)
#   FUZZ_OUT        output folder (default: out/fuzz): <target>/{seeds,corpus,crashes,log.txt}
#   FUZZ_SECONDS    seconds per target (default 200: three targets, 10 minutes)
#   FUZZ_JOBS       build jobs (default 2)
#   FUZZ_RSS_MB     memory limit per target, MB (default 2048)
set -euo pipefail

build_dir="${FUZZ_BUILD_DIR:-build-fuzz}"
out_dir="${FUZZ_OUT:-out/fuzz}"
seconds="${FUZZ_SECONDS:-200}"
jobs="${FUZZ_JOBS:-2}"
rss_mb="${FUZZ_RSS_MB:-2048}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(mesh_io rig_import scenario)

if [[ ! -f "$build_dir/build.ninja" ]]; then
  cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_COMPILER=clang++ -DCCM_BUILD_FUZZERS=ON
fi
cmake --build "$build_dir" -j "$jobs"

# Seeds are regenerated every run (they follow the generators); the corpus grows across runs.
for t in "${targets[@]}"; do
  rm -rf "$out_dir/$t/seeds"
  mkdir -p "$out_dir/$t/seeds" "$out_dir/$t/corpus" "$out_dir/$t/crashes"
done
mkdir -p "$out_dir/mesh_io/seeds" "$out_dir/rig_import/seeds"
"$build_dir/bin/ccm-fuzz-seeds" "$out_dir/mesh_io/seeds" "$out_dir/rig_import/seeds"
if [[ -d "$out_dir/scenario/seeds" ]]; then
  for f in "$root"/scenarios/*.toml "$root"/tests/reports/data/*.toml; do
    cp "$f" "$out_dir/scenario/seeds/$(basename "$(dirname "$f")")-$(basename "$f")"
  done
fi

# Largest input each target is given: a few times its largest seed, small enough to keep the
# executions fast.
declare -A max_len=([mesh_io]=65536 [rig_import]=131072 [scenario]=8192)

failed=()
summary=()
for t in "${targets[@]}"; do
  bin="$build_dir/bin/fuzz_$t"
  dict="$root/fuzz/$t.dict"
  log="$out_dir/$t/log.txt"
  args=(-max_total_time="$seconds" -max_len="${max_len[$t]:-65536}" -rss_limit_mb="$rss_mb"
        -malloc_limit_mb="$rss_mb" -timeout=25 -print_final_stats=1
        -artifact_prefix="$out_dir/$t/crashes/")
  [[ -f "$dict" ]] && args+=(-dict="$dict")
  echo "run-fuzz.sh: fuzz_$t for ${seconds}s (log: $log)"
  # Only inputs written by this run count: crashes/ keeps the findings of earlier runs (already
  # turned into regression tests, or still being reduced) and must not fail a clean run.
  started="$out_dir/$t/.run-started"
  touch "$started"
  rc=0
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}" \
  UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
    "$bin" "${args[@]}" "$out_dir/$t/corpus" "$out_dir/$t/seeds" >"$log" 2>&1 || rc=$?
  # A target that crashed leaves its input folder in /dev/shm (fuzz/fuzz_input.hpp).
  for d in /dev/shm/ccm-fuzz-*-[0-9]*; do
    [[ -d "$d" ]] && ! kill -0 "${d##*-}" 2>/dev/null && rm -rf "$d"
  done
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  files=$(find "$out_dir/$t/corpus" -type f | wc -l)
  bytes=$(du -sb "$out_dir/$t/corpus" | cut -f1)
  crashes=$(find "$out_dir/$t/crashes" -type f -newer "$started" | wc -l)
  line=$(printf '%-11s %10s runs %8s exec/s  corpus %5s files %9s bytes  crashes %s' \
    "$t" "${runs:-?}" "${speed:-?}" "$files" "$bytes" "$crashes")
  summary+=("$line")
  if [[ $rc -ne 0 || $crashes -ne 0 ]]; then
    failed+=("$t")
    echo "run-fuzz.sh: fuzz_$t FAILED (exit $rc); new inputs in $out_dir/$t/crashes/:" >&2
    find "$out_dir/$t/crashes" -type f -newer "$started" >&2
    grep -E "^==[0-9]+==ERROR|^SUMMARY|runtime error|fuzz_[a-z_]+: |Test unit written" "$log" \
      | head -20 >&2 || true
  fi
done

echo
echo "run-fuzz.sh: ${seconds}s per target"
printf '%s\n' "${summary[@]}"
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "run-fuzz.sh: findings in: ${failed[*]} (reproduce: $build_dir/bin/fuzz_<target> <input>)" >&2
  exit 1
fi
