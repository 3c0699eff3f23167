#!/usr/bin/env bash
# cross.sh - the kernel and the C example built for other ISAs and run under QEMU user
# mode against every golden file (make cross; README "Determinism").
#
# Targets (a target whose compiler or QEMU is absent is reported and skipped; make deps
# installs the armhf one and qemu-user, `make deps-cross` the others):
#   armhf        32-bit ARM, hard float (arm-linux-gnueabihf, qemu-arm)
#   aarch64      64-bit ARM (aarch64-linux-gnu, qemu-aarch64)
#   riscv64      RISC-V 64 (riscv64-linux-gnu, qemu-riscv64)
#   i686         32-bit x86 with SSE2 double arithmetic (-msse2 -mfpmath=sse, qemu-i386)
#   i686-x87     32-bit x86 with the x87 unit's double arithmetic (the compiler's
#                default): a control the contract excludes; its fixed goldens must pass
#                (integers) and its double goldens are reported, not required
# Each target is built into BUILD_ROOT/<target>/ (default build-cross) with -static.
# Prints one line per target and golden file; exit 1 when a required golden fails.
#
# Usage: tools/cross/cross.sh [target ...]     (default: every target)
set -u
cd "$(dirname "$0")/../.." || exit 2
unset MAKEFLAGS MFLAGS MAKELEVEL
ROOT=${BUILD_ROOT:-build-cross}
JOBS=${JOBS:-2}
# name | compiler prefix | extra flags | qemu | double goldens: required or reported
TARGETS=(
  "armhf|arm-linux-gnueabihf-||qemu-arm|required"
  "aarch64|aarch64-linux-gnu-||qemu-aarch64|required"
  "riscv64|riscv64-linux-gnu-||qemu-riscv64|required"
  "i686|i686-linux-gnu-|-msse2 -mfpmath=sse|qemu-i386|required"
  "i686-x87|i686-linux-gnu-|-mfpmath=387|qemu-i386|reported"
)
GOLDENS=(
  "paper_u5.txt 5 double" "paper_u05.txt 0.5 double" "paper_u005.txt 0.05 double"
  "paper_rate_capped_u5.txt 5 double rate_capped" "paper_rate_capped_u05.txt 0.5 double rate_capped"
  "paper_rate_capped_u005.txt 0.05 double rate_capped"
  "paper_fixed_u5.txt 5 fixed" "paper_fixed_u05.txt 0.5 fixed" "paper_fixed_u005.txt 0.05 fixed"
  "paper_fixed_rate_capped_u005.txt 0.05 fixed rate_capped"
)
want=("$@")
for w in "${want[@]}"; do
  printf '%s\n' "${TARGETS[@]}" | cut -d'|' -f1 | grep -qx "$w" ||
    { echo "cross.sh: unknown target '$w' (armhf aarch64 riscv64 i686 i686-x87)"; exit 2; }
done
failed=0
for t in "${TARGETS[@]}"; do
  IFS='|' read -r name prefix flags qemu doubles <<<"$t"
  if [ ${#want[@]} -gt 0 ] && ! printf '%s\n' "${want[@]}" | grep -qx "$name"; then continue; fi
  if ! command -v "${prefix}g++" >/dev/null 2>&1 || ! command -v "$qemu" >/dev/null 2>&1; then
    printf '%-9s skip: %s or %s not installed (make deps-cross)\n' "$name" "${prefix}g++" "$qemu"
    continue
  fi
  dir=$ROOT/$name
  mkdir -p "$dir"
  if ! make -s -j"$JOBS" BUILD="$dir" CXX="${prefix}g++" CC="${prefix}gcc -static" OPT="-O2 $flags" \
       "$dir/c_example" >"$dir/build.log" 2>&1; then
    printf '%-9s FAIL: the build (%s/build.log)\n' "$name" "$dir"
    tail -n 5 "$dir/build.log"
    failed=1
    continue
  fi
  for g in "${GOLDENS[@]}"; do
    # shellcheck disable=SC2086
    set -- $g
    file=$1
    shift
    if out=$("$qemu" "$dir/c_example" "host_tests/golden/$file" "$@" 2>&1); then
      printf '%-9s %-7s %-34s reproduced\n' "$name" "$2" "$file"
    elif [ "$2" = double ] && [ "$doubles" = reported ] && printf '%s' "$out" | grep -q 'state hash differs first at step'; then
      printf '%-9s %-7s %-34s differs (not required: %s)\n' "$name" "$2" "$file" "x87 arithmetic"
    else
      printf '%-9s %-7s %-34s FAIL: %s\n' "$name" "$2" "$file" "$(printf '%s' "$out" | tail -n 1)"
      failed=1
    fi
  done
done
exit $failed
