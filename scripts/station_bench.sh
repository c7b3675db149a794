#!/usr/bin/env bash
# scripts/station_bench.sh [--build DIR] [--seconds S] [--trials N] [--repeats R] [--threads REGEX]
#
# The operator station's benchmark (issue 19): starts the simulated robot, its stack and the
# station (tests/browser/station_sim.yaml, 640x480 per eye at 30 Hz), opens the page in Debian's
# Chromium and prints key=value lines: key-down to cmd_vel/teleop (p95 target <= 20 ms), capture
# to paint (p95 <= 80 ms), the station's CPU while streaming a stereo pair to one page (<= 0.25
# core). See tests/browser/station_bench.mjs for each line. Needs `make build` (and the npm
# packages of scripts/install-deps.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
pass=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --seconds|--trials|--repeats|--threads) pass+=("$1" "$2"); shift 2 ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "station_bench.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for tool in mavi_bringup mavi_station_probe; do
  [ -x "$build/bin/$tool" ] || { echo "station_bench.sh: $build/bin/$tool not built (make build)" >&2; exit 2; }
done
[ -d tests/browser/node_modules/playwright-core ] ||
  { echo "station_bench.sh: no playwright-core in tests/browser (bash scripts/install-deps.sh)" >&2; exit 2; }
export MAVI_BRINGUP="$PWD/$build/bin/mavi_bringup" MAVI_PROBE="$PWD/$build/bin/mavi_station_probe"
export MAVI_SOURCE_DIR="$PWD" MAVI_ARTIFACTS="$PWD/$build/station_screenshots" MAVI_DOMAIN="${MAVI_DOMAIN:-180}"
exec node tests/browser/station_bench.mjs "${pass[@]}"
