#!/usr/bin/env bash
# build.sh - the Cortex-M3 program (port/cortex_m/main.c) with arm-none-eabi-gcc, and its
# run in qemu-system-arm (mps2-an385, semihosting). Usage: build.sh [BUILD_DIR] [--run]
# Prints the kernel's code size (from the link map: the kernel objects' .text and
# .rodata kept in the program), the world's RAM, then the program's output; exits 0
# when the program reproduced the golden file. make cortex-m runs it.
set -euo pipefail
cd "$(dirname "$0")/../.."
unset MAKEFLAGS MFLAGS MAKELEVEL
B=build-cortex-m
RUN=0
for a in "$@"; do case $a in --run) RUN=1 ;; *) B=$a ;; esac; done
# -fno-short-enums: dem.h's enums are int-sized (the C ABI; arm-none-eabi defaults to short).
CPU="-mcpu=cortex-m3 -mthumb -fno-short-enums"
command -v arm-none-eabi-gcc >/dev/null || { echo "cortex-m: skip: arm-none-eabi-gcc not installed (make deps)"; exit 0; }
mkdir -p "$B"
# The kernel: the Makefile's own rules and flags, for the M3, -Os (KOPT= to change),
# sections per function so the link keeps only what the program calls. The Makefile's
# objects do not depend on the flags, so a change of flags starts the kernel's build
# afresh (objects of two enum sizes in one program give garbage: seen once).
KFLAGS="${KOPT:--Os -DDEM_TINY=1} $CPU -ffunction-sections -fdata-sections"
if [ "$(cat "$B/k/.flags" 2>/dev/null)" != "$KFLAGS" ]; then rm -rf "$B/k"; mkdir -p "$B/k"; fi
make -s -j"${JOBS:-2}" BUILD="$B/k" CXX=arm-none-eabi-g++ CC=arm-none-eabi-gcc \
  OPT="$KFLAGS" "$B/k/libdem.a" >"$B/build.log" 2>&1 ||
  { tail -n 20 "$B/build.log"; exit 1; }
printf '%s' "$KFLAGS" >"$B/k/.flags"
# -lm: without an FPU the double path's sqrt is newlib's (correctly rounded, as IEEE
# requires); the fixed-point path calls nothing. -Wl,--no-enum-size-warning: newlib is
# built with short enums; no enum crosses between it and the kernel.
# The golden hashes as C.
bash port/cortex_m/golden_h.sh host_tests/golden/paper_fixed_u5.txt 5 >"$B/golden.h"
arm-none-eabi-gcc $CPU -Os -std=c99 -Wall -Wextra -ffunction-sections -fdata-sections --specs=rdimon.specs \
  -Ikernel/include -I"$B" -T port/cortex_m/mps2.ld -Wl,--gc-sections -Wl,-Map="$B/cortex_m.map" \
  -Wl,--no-enum-size-warning port/cortex_m/startup.c port/cortex_m/main.c "$B/k/libdem.a" -lm -o "$B/cortex_m.elf"
# The kernel's share of the program, from the map: input sections of libdem.a members.
read -r ktext krodata < <(awk '
  function hex(h,   n, i) { h = tolower(h); sub(/^0x/, "", h); n = 0
    for (i = 1; i <= length(h); i++) n = n * 16 + index("0123456789abcdef", substr(h, i, 1)) - 1
    return n }
  /^Linker script and memory map/ { kept = 1 }
  !kept { next }
  /^ \.(text|rodata)/ { sec = $1; if (NF >= 4) { line = $0 } else { getline nxt; line = sec " " nxt } }
  /^ \.(text|rodata)/ && line ~ /libdem\.a\(/ { n = split(line, f, " "); sz = hex(f[3]);
    if (sec ~ /^\.text/) t += sz; else r += sz }
  END { printf "%d %d\n", t, r }' "$B/cortex_m.map")
echo "cortex-m: kernel code in the program: .text $ktext bytes, .rodata $krodata bytes; the whole program:"
arm-none-eabi-size "$B/cortex_m.elf" | sed 's/^/  /'
if [ $RUN = 1 ]; then
  command -v qemu-system-arm >/dev/null || { echo "cortex-m: skip the run: qemu-system-arm not installed (make deps)"; exit 0; }
  set +e
  # -icount shift=0: one instruction per virtual nanosecond, so the program's SysTick
  # counts instructions (main.c calibrates it on a loop of known length).
  timeout 600 qemu-system-arm -M mps2-an385 -icount shift=0 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -kernel "$B/cortex_m.elf" | tee "$B/run.log"
  rc=${PIPESTATUS[0]}
  set -e
  if [ "$rc" = 0 ] && grep -q 'state hashes of the fixed golden file reproduced' "$B/run.log"; then
    echo "cortex-m: the fixed golden file reproduced on the emulated Cortex-M3"
  else
    echo "cortex-m: FAIL (qemu exit $rc)"
    exit 1
  fi
fi
