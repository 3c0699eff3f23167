#!/bin/sh
# parts.sh BUILD SNAP STEPS DISCS [joined]: where a step goes, in ns per disc-step by
# function (joined: one dem_step_joined call, cg_step run's last argument).
# perf (cpu-clock, 4000 Hz, pinned to the last cpu) records `BUILD/cg_step run SNAP STEPS`;
# each kernel function's samples, over STEPS x DISCS, are its ns per disc-step. Loading
# the snapshot and hashing the state are functions of their own, so they stay out of the
# step's rows; the first step's rebuild (a snapshot holds no near-pair list) is one
# rebuild more than the steps make. Needs perf (Debian: linux-perf; a VM without
# hardware counters still has cpu-clock). docs/performance.md, 2026-12-25.
set -e
B=$1; S=$2; N=$3; D=$4; J=$5
F=4000  # samples per second
[ -n "$D" ] || { echo "usage: parts.sh BUILD SNAP STEPS DISCS" >&2; exit 2; }
command -v perf >/dev/null || { echo "parts.sh: no perf (apt-get install linux-perf)" >&2; exit 2; }
cpu=$(($(nproc) - 1))
out=$(mktemp)
trap 'rm -f "$out"' EXIT
taskset -c $cpu perf record -q -F $F -o "$out" "$B/cg_step" run "$S" "$N" $J >/dev/null
perf report -i "$out" -n --no-children --sort symbol 2>/dev/null |
  awk -v n="$N" -v d="$D" -v f="$F" '
    /^#/ || NF < 4 { next }
    $4 ~ /^dem::/ || $4 ~ /^dem_/ {
      name = $4
      for (i = 5; i <= NF && $i != "-"; ++i) name = name " " $i
      sub(/^dem::\(anonymous namespace\)::/, "", name); sub(/^dem::/, "", name)
      sub(/<.*/, "", name); sub(/\(.*/, "", name)
      ns[name] += $2 / f / (n * d) * 1e9
    }
    END { for (k in ns) if (ns[k] >= 0.005) printf "%-28s %8.2f ns per disc-step\n", k, ns[k] }' | sort -k2 -rn
