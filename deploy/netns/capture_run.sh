#!/bin/bash
# A namespace run with one RTPS capture per robot and the robots' resident memory sampled
# once a second (docs/network.md, "Where the bytes go"). Needs root. Usage:
#   deploy/netns/capture_run.sh <build dir> <scenario> <out dir> <prefix> [murmur_launch args...]
# e.g. deploy/netns/capture_run.sh build deploy/scenarios/netns_capped.yaml /tmp/cap capa --set duration_s=30
# Writes <out dir>/run (the run folder), r<i>.json/.txt (captures) and rss.txt (t robot kB).
set -u
build=$1; scenario=$2; out=$3; prefix=$4; shift 4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"; mkdir -p "$out"
"$build/bin/murmur_launch" --scenario "$scenario" --run-dir "$out/run" --set "launch.network.prefix=$prefix" "$@" > "$out/launch.out" 2>&1 &
launcher=$!
# Every namespace and link exists once the launcher has announced them.
for _ in $(seq 1 300); do
  grep -q "^\[launch\] network namespaces $prefix-" "$out/launch.out" 2> /dev/null && break
  sleep 0.1
done
robots=$(ip netns list | grep -c "^$prefix-r[0-9]")
for r in $(seq 1 "$robots"); do
  ip netns exec "$prefix-r$r" python3 "$here/rtps_capture.py" --interface team0 --seconds 3600 --while-pid "$launcher" \
    --out "$out/r$r.json" > "$out/r$r.txt" 2>&1 &
done
while kill -0 "$launcher" 2>/dev/null; do
  for r in $(seq 1 "$robots"); do
    for pid in $(ip netns pids "$prefix-r$r" 2>/dev/null); do
      if grep -q robot_agent "/proc/$pid/cmdline" 2>/dev/null; then
        echo "$(date +%s.%N) $r $(awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null)"
      fi
    done
  done >> "$out/rss.txt"
  sleep 1
done
wait "$launcher"
echo "launcher exit $?" >> "$out/launch.out"
wait
for r in $(seq 1 "$robots"); do echo "robot $r:"; cat "$out/r$r.txt"; done
