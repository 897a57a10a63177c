#!/usr/bin/env bash
# One array task of scripts/slurm/ccm-nightly: shard $SLURM_ARRAY_TASK_ID of the nightly in
# WORK. ccm-suite writes the shard folder beside its target and renames it into place when
# complete, so a requeued or retried task replaces only its own shard-K folder, atomically.
set -uo pipefail
work=${1:?usage: shard-task.sh WORK}
# shellcheck source=/dev/null
source "$work/nightly.env"
k=${SLURM_ARRAY_TASK_ID:?not an array task}
scenario_args=()
[[ -z "$SCENARIO" ]] || scenario_args=(--scenario "$SCENARIO")
"$CCM_SUITE" --threads "${SLURM_CPUS_PER_TASK:-0}" run "${scenario_args[@]}" --shard "$k/$SHARDS" \
  --out "$work/shards/shard-$k" --force --cache-dir "$CACHE_DIR"
rc=$?
# Exit 6: the shard is written and some frames failed; they are marked in its report and
# the merged report shows them, as a single run's would. The task did its work.
if [[ $rc -eq 6 ]]; then
  echo "shard-task: shard $k/$SHARDS has failed frames (marked in its report)" >&2
  exit 0
fi
exit $rc
