#!/bin/bash
# Convergence times under loss, after a partition and for a late joiner (docs/network.md,
# "Convergence times"). Needs root. Usage:
#   deploy/netns/measure_convergence.sh <build dir> <out dir> [runs (3)] [lossy,partition,late]
# Every run writes the robots' digest traces (robot.digest_trace=true) and is analysed by
# deploy/netns/convergence_times.py; <out dir>/<case>-<i>.json hold the per-robot times and
# <out dir>/summary.txt the median, min and max per case.
#   lossy:     netns_lossy.yaml (10 % loss, 50 +- 5 ms on every TEAM link), 8 simulated s,
#              robots turning on the spot; times from the last component created.
#   partition: netns_partition.yaml's links, robot 2 cut 3 s after the start for 30 s through
#              the launcher's control FIFO, 40 simulated s at most in real time; times from the heal.
#   late:      test_netns_recovery (robot 3 starts 60 simulated s late, robot 2 is SIGKILLed and
#              restarted; 10 % loss, 50 ms); times from robot 3's start.
set -u
build=$(cd "$1" && pwd); out=$2; runs=${3:-3}; cases=${4:-lossy,partition,late}
here=$(cd "$(dirname "$0")" && pwd); src=$(cd "$here/../.." && pwd)
mkdir -p "$out"
common=(--set planning.enabled=false --set launch.network.secure=false --set robot.digest_trace=true)
# A domain pair of its own (the tests' flock scheme, tests/support/test_domain.h).
exec 9> /tmp/murmur-test-domain-214.lock
flock 9

for i in $(seq 1 "$runs"); do
  if [[ ,$cases, == *,lossy,* ]]; then
    run="$out/lossy-$i"; rm -rf "$run"
    "$build/bin/murmur_launch" --scenario "$src/deploy/scenarios/netns_lossy.yaml" --run-dir "$run" --domain-base 214 \
      --set duration_s=8 --set launch.network.prefix=mconv "${common[@]}" > "$run.out" 2>&1
    python3 "$here/convergence_times.py" "$run" --json "$out/lossy-$i.json"
  fi
  if [[ ,$cases, == *,partition,* ]]; then
    run="$out/partition-$i"; rm -rf "$run"
    "$build/bin/murmur_launch" --scenario "$src/deploy/scenarios/netns_partition.yaml" --run-dir "$run" --domain-base 214 \
      --set duration_s=40 --set clock.max_real_time_factor=1.0 --set "launch.network.partitions=[]" \
      --set launch.network.prefix=mconv "${common[@]}" > "$run.out" 2>&1 &
    launcher=$!
    for _ in $(seq 1 300); do [ -p "$run/netns.ctl" ] && grep -q "^\[launch\] network namespaces" "$run.out" && break; sleep 0.1; done
    sleep 3; echo "partition 2" > "$run/netns.ctl"
    sleep 30; heal=$(date +%s.%N); echo "heal 2" > "$run/netns.ctl"
    wait "$launcher"
    python3 "$here/convergence_times.py" "$run" --since "unix:$heal" --json "$out/partition-$i.json"
  fi
  if [[ ,$cases, == *,late,* ]]; then
    flock -u 9  # the test takes its own domains
    "$build/tests/network/test_netns_recovery" > "$out/late-$i.out" 2>&1
    flock 9
    run=$(ls -dt "$build"/Testing/runs/recovery-* | head -1)
    rm -rf "$out/late-$i"; cp -r "$run" "$out/late-$i"
    python3 "$here/convergence_times.py" "$out/late-$i" --since start:3 --json "$out/late-$i.json"
  fi
done

python3 - "$out" <<'PY' | tee "$out/summary.txt"
import glob, json, statistics, sys
out = sys.argv[1]
for case, key in (("lossy", "equal_s"), ("partition", "equal_s"), ("partition", "components_s"), ("late", "components_s"), ("late", "equal_s"), ("late", "equal_after_end_of_mapping_s")):
    values, agreed = [], []
    for path in sorted(glob.glob(f"{out}/{case}-*.json")):
        d = json.load(open(path))
        agreed.append(d["agreed"])
        values += [r[key] for r in d["robots"].values() if r[key] is not None]
    if values:
        print(f"{case:9s} {key:30s} runs {len(agreed)} (digests equal in {sum(agreed)}), robot-runs {len(values)}: "
              f"median {statistics.median(values):.2f} s, min {min(values):.2f} s, max {max(values):.2f} s")
PY
