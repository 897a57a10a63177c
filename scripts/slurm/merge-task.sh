#!/usr/bin/env bash
# The merge jobs of scripts/slurm/ccm-nightly. "complete" runs after every shard task
# succeeded (afterok); "whatever-finished" runs after all of them ended either way
# (afterany) and, unless the complete merge already wrote the report, merges the shards
# that finished into a report marked incomplete that names the missing units.
# Writes WORK/report and WORK/report.outcome (complete, incomplete, regression or failed).
set -uo pipefail
work=${1:?usage: merge-task.sh WORK complete|whatever-finished}
mode=${2:?usage: merge-task.sh WORK complete|whatever-finished}
# shellcheck source=/dev/null
source "$work/nightly.env"
parts=()
for ((k = 1; k <= SHARDS; ++k)); do parts+=("$work/shards/shard-$k"); done
if [[ "$mode" == whatever-finished && -f "$work/report/report.json" ]]; then
  echo "merge-task: the complete merge already wrote $work/report"
  exit 0
fi
allow=()
[[ "$mode" == complete ]] || allow=(--allow-missing)
"$CCM_SUITE" merge "${parts[@]}" "${allow[@]}" --out "$work/report" --force
rc=$?
outcome=failed
case $rc in
  0 | 6) outcome=complete ;;
  9) outcome=incomplete ;;
esac
if [[ "$outcome" == complete && -n "$BASELINE" ]]; then
  "$CCM_SUITE" compare "$BASELINE" "$work/report"
  crc=$?
  [[ $crc -eq 0 ]] || outcome=regression
  [[ $rc -ne 0 ]] || rc=$crc
fi
echo "$outcome" > "$work/report.outcome.tmp" && mv "$work/report.outcome.tmp" "$work/report.outcome"
exit $rc
