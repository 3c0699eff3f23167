#!/usr/bin/env bash
# save_results.sh - run the step benchmarks and save them for this machine.
#
#   tools/bench/save_results.sh [machine-name] [extra benchmark flags...]
#
# Writes tools/bench/results/<machine-name>.csv: Google Benchmark's
# --benchmark_format=csv output, whose first line is the column header (no comment
# lines), and tools/bench/results/<machine-name>.context.txt: what the run printed on
# stderr (machine context, world memory, one line per preparation).
# The default machine name comes from lscpu's model name (lower case, dashes), with the
# AMD Zen generation added when the model name has no model number (e.g. a VM that
# reports only "AMD EPYC"): amd-epyc-zen5. Set BUILD=... to use another build dir.
set -euo pipefail
cd "$(dirname "$0")/../.."

machine_name() {
  local model family vendor cpumodel slug
  model=$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -n1)
  family=$(lscpu | sed -n 's/^CPU family:[[:space:]]*//p' | head -n1)
  vendor=$(lscpu | sed -n 's/^Vendor ID:[[:space:]]*//p' | head -n1)
  cpumodel=$(lscpu | sed -n 's/^Model:[[:space:]]*//p' | head -n1)
  case "$cpumodel" in ''|*[!0-9]*) cpumodel=0 ;; esac
  slug=$(printf '%s' "$model" | sed -E 's/\((R|TM|r|tm)\)//g; s/ CPU @.*//; s/ @.*//;
           s/[0-9]+-Core Processor//; s/ Processor//' |
         tr 'A-Z' 'a-z' | sed -E 's/[^a-z0-9]+/-/g; s/^-+//; s/-+$//')
  if [ "$vendor" = "AuthenticAMD" ] && ! printf '%s' "$model" | grep -q '[0-9]'; then
    case "$family" in
      23) if [ "$cpumodel" -ge 48 ]; then slug="$slug-zen2"  # 0x17, models 0x30 on: Zen 2
          else slug="$slug-zen1"; fi ;;                       # 0x17, models below: Zen, Zen+
      25) slug="$slug-zen3-4" ;; # 0x19: Zen 3, Zen 4
      26) slug="$slug-zen5" ;;   # 0x1a: Zen 5
    esac
  fi
  printf '%s' "${slug:-unknown-cpu}"
}

name=${1:-$(machine_name)}
[ $# -gt 0 ] && shift
build=${BUILD:-build}
out=tools/bench/results
mkdir -p "$out"

make --no-print-directory BUILD="$build" "$build/bench" >&2
case "$build" in /*) bench="$build/bench" ;; *) bench="./$build/bench" ;; esac
"$bench" --benchmark_format=csv --benchmark_repetitions=3 --benchmark_min_time=2 "$@" \
  >"$out/$name.csv.tmp" 2> >(tee "$out/$name.context.txt" >&2)
mv "$out/$name.csv.tmp" "$out/$name.csv"
echo "wrote $out/$name.csv and $out/$name.context.txt" >&2
