#!/usr/bin/env bash
# scripts/cpu_budget.sh [--seconds S] [--warmup W] [--busy N] [--launch FILE] [--build DIR]
#
# What `make run` costs this machine: runs the launch (params/sim.yaml, as `make run` does),
# lets it settle for W seconds (default 10: discovery, the first map), then measures S seconds
# (default 60) from /proc and prints one line per process and thread group with its share of a
# core over that window. Threads are grouped by name, with trailing digits and '#n' dropped (Fast
# DDS's and OpenCV's pools). --busy N starts N busy loops (`while :; do :; done`, normal priority)
# beside it for the whole run, to see whether the bus keeps its timing under load.
#
# The last two lines are the figures of the budget (issue 18):
#   dcm_cycles=<n> dcm_missed_cycles=<n> dcm_late_cycles=<n>   from the DCM's line at shutdown
#   total_cpu=<cores> missing_devices=<n> camera_hz=<f>
# total_cpu: cores used by the launch's processes over the window (1.0 = one core busy);
# missing_devices: how many times a device went missing on the bus during the whole run;
# camera_hz: the stereo pairs published per second over the window (the simulator's status lines).
# The launch's output is kept in a temporary log, named at the end.
set -euo pipefail

seconds=60
warmup=10
busy=0
launch=params/sim.yaml
build=build
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --warmup) warmup="$2"; shift 2 ;;
    --busy) busy="$2"; shift 2 ;;
    --launch) launch="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "cpu_budget.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for n in "$seconds" "$warmup" "$busy"; do
  if ! [[ "$n" =~ ^[0-9]+$ ]]; then
    echo "cpu_budget.sh: '$n' is not a whole number of seconds or loops" >&2
    exit 2
  fi
done
[ "$seconds" -ge 1 ] || { echo "cpu_budget.sh: --seconds must be at least 1" >&2; exit 2; }
bringup="$build/bin/mavi_bringup"
[ -x "$bringup" ] || { echo "cpu_budget.sh: $bringup not built (make build)" >&2; exit 2; }
[ -f "$launch" ] || { echo "cpu_budget.sh: no launch file $launch" >&2; exit 2; }

ticks=$(getconf CLK_TCK)
log=$(mktemp /tmp/mavi_cpu_budget.XXXXXX.log)
pids_to_kill=()
cleanup() {
  for p in "${pids_to_kill[@]}"; do kill "$p" 2>/dev/null || true; done
}
trap cleanup EXIT

for ((i = 0; i < busy; ++i)); do
  sh -c 'while :; do :; done' &
  pids_to_kill+=($!)
done

"$bringup" "$launch" >"$log" 2>&1 &
launcher=$!

# The launch's processes: the launcher and its descendants.
tree() {
  local p="$1" c
  echo "$p"
  for c in $(cat /proc/"$p"/task/*/children 2>/dev/null); do tree "$c"; done
}

# One line per thread: "<tid> <pid> <process name> <thread name> <utime+stime ticks>". The thread name is
# field 2 of stat in parentheses (it may hold spaces); the times are fields 14 and 15 after it.
snapshot() {
  local p t
  for p in $(tree "$launcher"); do
    local pname
    pname=$(tr -d '\n' <"/proc/$p/comm" 2>/dev/null) || continue
    for t in /proc/"$p"/task/*; do
      local stat
      stat=$(cat "$t/stat" 2>/dev/null) || continue
      local name="${stat#*(}"
      name="${name%)*}"
      local rest="${stat##*) }"
      # shellcheck disable=SC2086
      set -- $rest
      echo "${t##*/} $p ${pname// /_} ${name// /_} $((${12} + ${13}))"
    done
  done
}

sleep "$warmup"
if ! kill -0 "$launcher" 2>/dev/null; then
  echo "cpu_budget.sh: the launch ended during the warm-up; its log:" >&2
  tail -20 "$log" >&2
  exit 1
fi
before=$(snapshot)
start_ns=$(date +%s%N)
status_before=$(grep -c 'stereo/left/image_raw=' "$log" || true)
sleep "$seconds"
after=$(snapshot)
end_ns=$(date +%s%N)
status_lines=$(grep 'stereo/left/image_raw=' "$log" | tail -n +"$((status_before + 1))" || true)

kill -INT "$launcher" 2>/dev/null || true
for _ in $(seq 1 100); do
  kill -0 "$launcher" 2>/dev/null || break
  sleep 0.1
done
kill -KILL "$launcher" 2>/dev/null || true
wait "$launcher" 2>/dev/null || true

# Shares per (process, thread group), from the ticks each thread gained over the window (a thread
# that started inside it counts from zero; one that ended inside it is lost, which a 60 s window
# makes small).
printf '%s\n' "$before" >"$log.before"
printf '%s\n' "$after" | awk -v ticks="$ticks" -v wall_ns="$((end_ns - start_ns))" '
  function group(name) { sub(/#[0-9]+$/, "", name); sub(/[-_.:]?[0-9]+$/, "", name); return name }
  NR == FNR { t0[$1] = $5; next }
  NF == 5 {
    used = $5 - ($1 in t0 ? t0[$1] : 0)
    key = $3 "[" $2 "] " group($4)
    share[key] += used; threads[key] += 1; total += used
  }
  END {
    wall = wall_ns / 1e9
    for (k in share) printf "%-48s threads=%-3d cpu=%.3f\n", k, threads[k], share[k] / ticks / wall
    printf "TOTAL %.3f\n", total / ticks / wall
  }' "$log.before" - | sort -t= -k3 -rn >"$log.shares"
rm -f "$log.before"
grep -v '^TOTAL' "$log.shares"
total_cpu=$(awk '/^TOTAL/ {print $2}' "$log.shares")
rm -f "$log.shares"

# A device going missing is one DCM event line; the whole run counts, warm-up included.
missing=$(grep -c ': missing (no ' "$log" || true)
# The stereo rate: the mean of the status lines inside the window (each covers the 5 s before it).
camera_hz=$(printf '%s\n' "$status_lines" |
  sed -n 's/.*stereo\/left\/image_raw=\([0-9.]*\)Hz.*/\1/p' |
  awk '{ s += $1; n += 1 } END { if (n) printf "%.1f", s / n; else print "nan" }')
# "torque off; <n> cycles, <m> missed, <k> late" (or overruns), logged when the DCM stops.
dcm_line=$(grep -o 'torque off; [0-9]* cycles, [0-9]* missed, [0-9]*' "$log" | tail -1 || true)
read -r dcm_cycles dcm_missed dcm_late < <(echo "$dcm_line" |
  sed -n 's/torque off; \([0-9]*\) cycles, \([0-9]*\) missed, \([0-9]*\)/\1 \2 \3/p'; echo)
echo "dcm_cycles=${dcm_cycles:-nan} dcm_missed_cycles=${dcm_missed:-nan} dcm_late_cycles=${dcm_late:-nan}"
echo "total_cpu=${total_cpu} missing_devices=${missing} camera_hz=${camera_hz}"
echo "cpu_budget.sh: the launch's log is $log" >&2
