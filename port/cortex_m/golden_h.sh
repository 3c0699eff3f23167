#!/usr/bin/env bash
# golden_h.sh GOLDEN_FILE U - a golden file ("step hash" lines) as the C header main.c
# includes: GOLDEN_U, GOLDEN_N, golden_step[], golden_hash[]. Used by build.sh (the
# Cortex-M3 program) and make tiny-check (the same program on the host).
set -euo pipefail
g=$1
echo "/* made by port/cortex_m/golden_h.sh from $g */"
echo "#define GOLDEN_U $2"
echo "#define GOLDEN_N $(grep -cv '^#' "$g")"
echo "static const uint64_t golden_step[] = {$(grep -v '^#' "$g" | awk '{printf "%s%su", (NR>1?", ":""), $1}')};"
echo "static const uint64_t golden_hash[] = {$(grep -v '^#' "$g" | awk '{printf "%s0x%sull", (NR>1?", ":""), $2}')};"
