#!/bin/bash
# Regenerates docs/images/dashboard.png, the README's picture of the dashboard: runs the default
# scenario from the current build (the monitor saves dashboard.png at the end of a run with
# headless Chromium) and copies the picture into docs/images/.
#
#   bash deploy/docs/dashboard_screenshot.sh [--bin-dir build/bin] [-- extra murmur_launch args]
#
# Needs chromium and libjs-three (bash deploy/murmur.sh setup installs them). Exits non-zero,
# naming the reason, when the run or the screenshot fails.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BIN_DIR="$ROOT/build/bin"
if [ "${1:-}" = "--bin-dir" ]; then BIN_DIR="$2"; shift 2; fi
if [ "${1:-}" = "--" ]; then shift; fi
[ -x "$BIN_DIR/murmur_launch" ] || { echo "dashboard_screenshot: no $BIN_DIR/murmur_launch (build first: bash deploy/murmur.sh build)" >&2; exit 2; }
command -v chromium > /dev/null || { echo "dashboard_screenshot: chromium is not installed (apt-get install chromium)" >&2; exit 2; }
RUN_DIR="$(mktemp -d)/run"
trap 'rm -rf "$(dirname "$RUN_DIR")"' EXIT
"$BIN_DIR/murmur_launch" --scenario "$ROOT/deploy/scenarios/default.yaml" --run-dir "$RUN_DIR" \
  --set monitor.dashboard.screenshot=true --set monitor.terminal.mode=plain --set launch.grace_s=120 "$@" > "$RUN_DIR.log" 2>&1 || {
  tail -20 "$RUN_DIR.log" >&2; echo "dashboard_screenshot: the run failed" >&2; exit 1; }
[ -f "$RUN_DIR/dashboard.png" ] || {
  grep -i screenshot "$RUN_DIR/logs/monitor.log" >&2 || true
  echo "dashboard_screenshot: the run left no dashboard.png (see the monitor's line above)" >&2; exit 1; }
mkdir -p "$ROOT/docs/images"
cp "$RUN_DIR/dashboard.png" "$ROOT/docs/images/dashboard.png"
echo "dashboard_screenshot: docs/images/dashboard.png written ($(grep -o '"outcome": *"[a-z_]*"' "$RUN_DIR/summary.json" | head -1))"
