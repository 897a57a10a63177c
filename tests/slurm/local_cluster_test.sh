#!/usr/bin/env bash
# A real single-node Slurm cluster for the test of scripts/slurm/ccm-nightly: munged,
# slurmctld and slurmd run as this test's own processes, with a generated munge key, a
# slurm.conf of one node (2 CPUs) and every state, spool, socket and log file in a temporary
# folder, on non-default ports; nothing of the system's configuration is read or touched.
# Then a small library (the smoke scenario's generated scenes, and a rig library of their
# glTF exports plus a broken file) runs as 3 shards, and the merged report must equal a
# single-process run (report.json but timings, every image byte, the broken rig a failed
# scene in both); a
# second submission whose task 3 is cancelled must give a report marked incomplete that
# names that shard's units, which compare refuses.
#
# Usage: tests/slurm/local_cluster_test.sh CCM_SUITE_BINARY
# Exit 0 pass, 1 fail, 77 skipped (no Slurm or munge installed: make deps-test installs them).
set -euo pipefail

ccm=$(realpath "${1:?usage: local_cluster_test.sh CCM_SUITE_BINARY}")
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo scancel python3; do
  if ! command -v "$tool" >/dev/null; then
    echo "SKIP: $tool not installed (Debian: make deps-test installs slurm-wlm and munge)"
    exit 77
  fi
done
start_s=$SECONDS
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ccm-slurm-test.XXXXXX")
chmod 700 "$tmp"

stop_daemons() {
  local name pid
  for name in slurmd slurmctld munged; do
    pid=$(cat "$tmp/$name.pid" 2>/dev/null || true)
    if [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null; then
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
    fi
  done
}
fail() {
  echo "FAIL: $*" >&2
  for log in slurmctld.log slurmd.log; do
    echo "--- last lines of $log" >&2
    tail -n 15 "$tmp/$log" 2>/dev/null >&2 || true
  done
  for log in "$tmp"/work*/logs/*.out; do
    [[ -f "$log" ]] && { echo "--- $log" >&2; tail -n 8 "$log" >&2; }
  done
  exit 1
}
cleanup() {
  stop_daemons
  [[ -n "${KEEP_SLURM_TEST:-}" ]] && { echo "kept $tmp"; return; }
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

user=$(id -un)
host=$(hostname -s)
# Ports from the pid, away from Slurm's defaults (6817-6819), so runs in parallel differ.
port=$((20000 + ($$ % 10000) * 2))
mem_mb=$(awk '/MemTotal/ { printf "%d", $2 / 1024 * 0.8 }' /proc/meminfo)

mungekey --create --keyfile="$tmp/munge.key" --force >/dev/null 2>&1 ||
  { dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none; }
chmod 400 "$tmp/munge.key"
# --force: munged refuses to run as root without it (a test's own daemon, not the system's).
munged --force --key-file="$tmp/munge.key" --socket="$tmp/munge.sock" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munge.seed" ||
  fail "munged did not start (see $tmp/munged.log)"

mkdir -p "$tmp/state" "$tmp/spool"
cat > "$tmp/slurm.conf" <<CONF
ClusterName=ccmtest
SlurmctldHost=$host
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$tmp/munge.sock
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
# No cgroups: process tracking by the process tree, no task binding, no accounting.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
ReturnToService=2
MinJobAge=600
MailProg=/bin/true
NodeName=$host CPUs=2 RealMemory=$mem_mb State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -f "$SLURM_CONF" -i || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 60); do
  state=$(sinfo -h -o %T 2>/dev/null || true)
  [[ "$state" == idle ]] && break
  sleep 0.5
done
[[ "$state" == idle ]] || fail "the node is '$state', not idle, after 30 s"
echo "cluster up in $((SECONDS - start_s)) s ($host, ports $port-$((port + 1)))"

# The library: the smoke scenes, and their exports as rig files beside a file that is no rig.
mkdir -p "$tmp/library/rigs"
smoke="$root/tests/reports/data/smoke.toml"
"$ccm" --quiet export-rig --scenario "$smoke" --scene arm --out "$tmp/library/rigs/arm.gltf" ||
  fail "export-rig arm"
"$ccm" --quiet export-rig --scenario "$smoke" --scene cylinder --out "$tmp/library/rigs/tube.glb" ||
  fail "export-rig cylinder"
echo "not a rig" > "$tmp/library/rigs/broken.glb"
scenario="$tmp/library/library.toml"
{
  cat "$smoke"
  printf '\n[[scene]]\nkind = "rig_library"\nfolder = "rigs"\nprefix = "rig_"\n'
} > "$scenario"
cache="$tmp/cache"
# 1. Three shards through the driver; every task succeeds, the afterok merge writes it.
"$root/scripts/slurm/ccm-nightly" --work "$tmp/work" --shards 3 --cpus 1 --scenario "$scenario" \
  --ccm-suite "$ccm" --cache-dir "$cache" --wait || fail "the nightly did not complete (exit $?)"
grep -q "merge-task" "$tmp/work/logs/merge-any.out" ||
  fail "the fallback merge did not run after the complete merge"
# Exit 6: the broken rig is a failed scene; the others ran.
"$ccm" --quiet run --scenario "$scenario" --out "$tmp/single" --cache-dir "$cache" 2>/dev/null ||
  [[ $? -eq 6 ]] || fail "the single-process run failed"
python3 - "$tmp/single" "$tmp/work/report" <<'PY' || fail "the merged report differs from the single run"
import json, os, sys
single, merged = sys.argv[1], sys.argv[2]
def load(folder):
    root = json.load(open(os.path.join(folder, "report.json")))
    for key in ("timing_s", "created_utc", "reference_cache", "machine"):
        root.pop(key, None)
    for run in root["runs"]:
        for frame in run["frames"]:
            frame.pop("frame_ms", None)
    return root
a, b = load(single), load(merged)
bad = [k for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)]
def files(folder):
    out = set()
    for base, _, names in os.walk(folder):
        out |= {os.path.relpath(os.path.join(base, n), folder) for n in names}
    return out
fa, fb = files(single), files(merged)
if fa != fb:
    bad.append("files: %s" % sorted(fa ^ fb))
images = 0
for f in sorted(fa & fb):
    if not f.endswith((".png", ".svg")) or f.endswith("frame_ms.svg"):
        continue
    images += 1
    if open(os.path.join(single, f), "rb").read() != open(os.path.join(merged, f), "rb").read():
        bad.append(f)
print("compared report.json and %d images and plots" % images)
if [s["scene"] for s in b.get("failed_scenes", [])] != ["rig_broken"]:
    bad.append("failed_scenes: %s" % b.get("failed_scenes"))
if not any(r["scene"] == "rig_arm" for r in b["runs"]):
    bad.append("no run of the exported arm")
if bad or images < 40:
    print("differs:", bad)
    sys.exit(1)
PY

# 2. A shard that fails: task 3 is cancelled; the afterok merge can never run (Slurm kills
# it), the afterany merge marks shard 3's units missing.
"$root/scripts/slurm/ccm-nightly" --work "$tmp/work2" --shards 3 --cpus 2 --scenario "$scenario" \
  --ccm-suite "$ccm" --cache-dir "$cache" >/dev/null
# shellcheck source=/dev/null
source "$tmp/work2/jobs.env"
scancel "${ARRAY_JOB}_3"
while squeue -h -j "$FALLBACK_JOB" -t PD,CF,R,CG,S,RQ 2>/dev/null | grep -q .; do sleep 1; done
[[ "$(cat "$tmp/work2/report.outcome" 2>/dev/null)" == incomplete ]] ||
  fail "the merge after a cancelled shard is not marked incomplete"
python3 - "$tmp/work2" <<'PY' || fail "the incomplete report does not name shard 3's units"
import json, sys
work = sys.argv[1]
report = json.load(open(work + "/report/report.json"))
plan = open(work + "/plan.txt").read().split("shard 3/3")[1]
units = {line.split()[0] for line in plan.splitlines()[1:] if line.startswith("  ")}
assert report["status"] == "incomplete", report["status"]
assert set(report["missing_units"]) == units, (report["missing_units"], units)
print("incomplete report names the %d units of shard 3" % len(units))
PY
if "$ccm" compare "$tmp/single" "$tmp/work2/report" >/dev/null 2>&1; then
  fail "compare passed an incomplete report"
fi
echo "PASS: local Slurm cluster test in $((SECONDS - start_s)) s"
