#!/usr/bin/env bash
# determinism.sh - the determinism matrix (README, "Determinism").
#
# Builds the kernel, the CLI (demsim), the tests and the C example once per
# configuration, each in its own folder build-det/<config>/ (make BUILD=... CXX=... CC=...
# OPT=... EXTRA=...), and checks that every build
#   - reproduces the golden state-hash sequences host_tests/golden/paper_u*.txt
#     (build-det/<config>/host_tests --gtest_filter='Golden*'),
#   - continues a snapshot written by the first build with the golden hashes
#     (Golden.SnapshotContinuesTheGoldenRun with DEM_GOLDEN_SNAPSHOT_IN),
#   - reproduces the three golden files from C (build-det/<config>/c_example FILE U),
#     and the three fixed-point ones (c_example FILE U fixed),
#   - runs demsim's default case (the U = 5 paper case) with the golden state hashes
#     in its state_hash column, and with the same output, byte for byte, as the first
#     build (time series, discs, stress and contacts files).
# Cell size, skin and capacities are run-time cases of make test (Invariance.*,
# Capacities.*, c_tiny: the hashes do not depend on them); the
# "scalar" one compiles no vector lanes at all (DEM_PAIR_SIMD=0, kernel/simd.h: what a
# target without SSE2 builds); "no-int128" computes the fixed point's 128-bit
# intermediates in two 64-bit words (kernel/wide_int.h: what every 32-bit target
# builds). The run-time vector levels (scalar, SSE2, AVX2) of every
# other build are compared with each other by make test (VectorLevels.*). Rows marked "must differ" are controls built with
# flags the contract excludes: they pass when their double hashes do NOT match (C example
# only) while their fixed-point hashes still do (integer arithmetic does not care).
#
# Usage: tools/determinism.sh [config ...]     (default: every config; `make determinism`)
#        tools/determinism.sh --list
# Environment: JOBS (make -j, default 2), DET_ROOT (default build-det).
# Prints a table config -> pass/FAIL and exits 1 if any row fails.
set -u
cd "$(dirname "$0")/.." || exit 2
unset MAKEFLAGS MFLAGS MAKELEVEL  # called from make: do not inherit its jobserver
JOBS=${JOBS:-2}
ROOT=${DET_ROOT:-build-det}

# name | CXX | CC | OPT | EXTRA | run-time environment | kind (full: every check;
# differ: a control that must not reproduce the goldens)
CONFIGS=(
  "gcc-O2|g++|gcc|-O2|||full"
  "gcc-O0|g++|gcc|-O0|||full"
  "gcc-O3|g++|gcc|-O3|||full"
  "clang-O0|clang++|clang|-O0|||full"
  "clang-O2|clang++|clang|-O2|||full"
  "clang-O3|clang++|clang|-O3|||full"
  "gcc-O3-native|g++|gcc|-O3 -march=native|||full"
  "scalar|g++|gcc|-O2|-DDEM_PAIR_SIMD=0||full"
  "no-int128|clang++|clang|-O2|-DDEM_NO_INT128||full"
  "gcc-fma|g++|gcc|-O2|-mfma -ffp-contract=fast||differ"
  "gcc-fast-math|g++|gcc|-O2|-ffast-math||differ"
)

if [ "${1:-}" = "--list" ]; then
  for c in "${CONFIGS[@]}"; do echo "$c"; done
  exit 0
fi
want=("$@")
selected() {
  [ ${#want[@]} -eq 0 ] && return 0
  local w
  for w in "${want[@]}"; do [ "$w" = "$1" ] && return 0; done
  return 1
}

GOLDEN=(host_tests/golden/paper_u5.txt:5 host_tests/golden/paper_u05.txt:0.5 host_tests/golden/paper_u005.txt:0.05)
# The paper's experiments as the regime map reads eq (9) (friction_law rate_capped).
RC_GOLDEN=(host_tests/golden/paper_rate_capped_u5.txt:5 host_tests/golden/paper_rate_capped_u05.txt:0.5
           host_tests/golden/paper_rate_capped_u005.txt:0.05)
# The fixed-point cases (number = DEM_NUMBER_FIXED): integer arithmetic, so every build,
# the controls included, must reproduce them.
FIXED_GOLDEN=(host_tests/golden/paper_fixed_u5.txt:5 host_tests/golden/paper_fixed_u05.txt:0.5
              host_tests/golden/paper_fixed_u005.txt:0.05)
mkdir -p "$ROOT"
SNAP="$ROOT/golden_u05_step7000.snap"  # written by the first full build
REF_CLI=""                             # the first full build's demsim output checksum
rm -f "$SNAP"
rows=()
failed=0
t_all=$(date +%s)

for c in "${CONFIGS[@]}"; do
  IFS='|' read -r name cxx cc opt extra runenv kind <<<"$c"
  selected "$name" || continue
  dir="$ROOT/$name"
  mkdir -p "$dir"
  log="$dir/det.log"
  : >"$log"
  t0=$(date +%s)
  version=$($cxx --version 2>/dev/null | head -1)
  echo "== $name: $cxx $opt $extra ${runenv:+(run: $runenv)} [$version]"
  build=ok golden=- snap=- cex=- cli=-
  # What the checks below run: not the shared library (a second, position-independent
  # compile of the whole kernel, 93 s of a 228 s -O2 build; make test checks it) nor c_tiny.
  if [ "$kind" = full ]; then
    targets="$dir/libdem.a $dir/demsim $dir/host_tests $dir/c_example"
  else
    targets="$dir/c_example"
  fi
  # shellcheck disable=SC2086
  if ! make -j"$JOBS" BUILD="$dir" CXX="$cxx" CC="$cc" OPT="$opt" EXTRA="$extra" $targets >>"$log" 2>&1; then
    build=FAIL
  fi

  if [ "$build" = ok ] && [ "$kind" = full ]; then
    # Golden sequences; the snapshot: written by the first build, read by the others.
    if [ -s "$SNAP" ]; then snapenv="DEM_GOLDEN_SNAPSHOT_IN=$SNAP"; else snapenv="DEM_GOLDEN_SNAPSHOT_OUT=$SNAP"; fi
    # shellcheck disable=SC2086
    if env $runenv "$dir/host_tests" --gtest_filter='Golden.Paper*' >>"$log" 2>&1; then golden=ok; else golden=FAIL; fi
    # shellcheck disable=SC2086
    if env $runenv $snapenv "$dir/host_tests" --gtest_filter='Golden.Snapshot*' >>"$log" 2>&1; then
      case $snapenv in *_IN=*) snap=ok ;; *) snap=wrote ;; esac
    else
      snap=FAIL
    fi
    cex=ok
    for g in "${GOLDEN[@]}"; do
      # shellcheck disable=SC2086
      env $runenv "$dir/c_example" "${g%%:*}" "${g##*:}" >>"$log" 2>&1 || cex=FAIL
    done
    for g in "${FIXED_GOLDEN[@]}"; do
      # shellcheck disable=SC2086
      env $runenv "$dir/c_example" "${g%%:*}" "${g##*:}" fixed >>"$log" 2>&1 || cex=FAIL
    done
    for g in "${RC_GOLDEN[@]}"; do
      # shellcheck disable=SC2086
      env $runenv "$dir/c_example" "${g%%:*}" "${g##*:}" double rate_capped >>"$log" 2>&1 || cex=FAIL
    done
    # shellcheck disable=SC2086
    env $runenv "$dir/c_example" host_tests/golden/paper_fixed_rate_capped_u005.txt 0.05 fixed rate_capped >>"$log" 2>&1 || cex=FAIL
    # demsim: the default run with every output file, byte for byte against the first build.
    cdir="$dir/cli"
    rm -rf "$cdir" && mkdir -p "$cdir"
    keys="output_every=100 stress_every=500 contacts_every=500"
    case $runenv in *CELL_SIZE=*) keys="$keys cell_size=5.0 skin=0.5" ;; esac
    # shellcheck disable=SC2086
    if "$dir/demsim" run $keys discs="$cdir/discs.csv" stress="$cdir/stress.csv" \
      contacts="$cdir/contacts.csv" >"$cdir/series.csv" 2>>"$log"; then
      # And the paths the golden cases do not take (periodic x, Hertz, contact lever,
      # polydisperse discs, the literal Euler scheme), byte for byte across the builds (62
      # discs with r_sigma 0.05: the "tiny" build holds 64).
      # shellcheck disable=SC2086
      "$dir/demsim" run $keys periodic_x=1 normal_law=hertz lever=contact radius_dist=lognormal r_sigma=0.05 \
        density=0.3183098861837907 U=0.5 >"$cdir/other.csv" 2>>"$log" || echo "demsim other paths: failed" >>"$cdir/other.csv"
      # shellcheck disable=SC2086
      "$dir/demsim" run $keys integrator=euler shear_time=0.5 >"$cdir/euler.csv" 2>>"$log" || true
      # The friction laws and drives beyond the paper's reading: the spring-slider (static
      # and kinetic friction, spring, stress, glued belts) and the map's law at walls of
      # their own material.
      # shellcheck disable=SC2086
      "$dir/demsim" run $keys exp=spring-slider shear_time=5 box0=28 box1=20 >"$cdir/slider.csv" 2>>"$log" || echo "slider: failed" >>"$cdir/slider.csv"
      # shellcheck disable=SC2086
      "$dir/demsim" run $keys friction_law=rate_capped ck_wall=0.7 cn_wall=2e4 U=0.5 >"$cdir/rc.csv" 2>>"$log" || echo "rc: failed" >>"$cdir/rc.csv"
      sum=$(cd "$cdir" && cat series.csv discs.csv stress.csv contacts.csv other.csv euler.csv slider.csv rc.csv | md5sum | cut -c1-32)
      echo "demsim output md5 $sum" >>"$log"
      # Its state_hash column at the golden steps (the default run is the U = 5 case).
      awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "state_hash") c = i; next }
               c && $1 % 1000 == 0 { print $1, $c }' "$cdir/series.csv" >"$cdir/hashes.txt"
      grep -v '^#' host_tests/golden/paper_u5.txt | awk 'NR == FNR { h[$1] = $2; next }
        ($1 in h) { n++; if (h[$1] != $2) { print "demsim state_hash at step " $1 ": " $2 ", golden " h[$1]; bad = 1 } }
        END { if (n < 3) { print "demsim: fewer than 3 golden steps with a state_hash"; bad = 1 }; exit bad }' \
        - "$cdir/hashes.txt" >>"$log" 2>&1
      hash_ok=$?
      if [ $hash_ok -ne 0 ]; then
        cli=HASH
      elif [ -z "$REF_CLI" ]; then
        REF_CLI=$sum
        cli=ok
      elif [ "$sum" = "$REF_CLI" ]; then
        cli=ok
      else
        cli=DIFF
      fi
    else
      cli=FAIL
    fi
    if [ $golden = ok ] && [ $snap != FAIL ] && [ $cex = ok ] && [ $cli = ok ]; then
      result=pass
    else
      result=FAIL
    fi
  elif [ "$build" = ok ]; then
    # A control: the C example must NOT reproduce the golden hashes.
    cex=differs
    for g in "${GOLDEN[@]}"; do
      out=$("$dir/c_example" "${g%%:*}" "${g##*:}" 2>&1)
      rc=$?
      echo "$out" >>"$log"
      if [ $rc -eq 0 ]; then
        cex=MATCHES
      elif ! grep -q "the state hash differs first" <<<"$out"; then
        cex=ERROR  # failed for another reason than a differing hash
      fi
    done
    # ... while the fixed-point cases, integers only, reproduce even with these flags.
    for g in "${FIXED_GOLDEN[@]}"; do
      "$dir/c_example" "${g%%:*}" "${g##*:}" fixed >>"$log" 2>&1 || cex=FIXED-FAIL
    done
    if [ $cex = differs ]; then result=pass; else result=FAIL; fi
  else
    result=FAIL
  fi
  secs=$(($(date +%s) - t0))
  [ "$result" = pass ] || failed=1
  if [ "$result" != pass ]; then
    echo "-- $name failed; the end of $log:"
    tail -n 25 "$log"
  fi
  rows+=("$(printf '%-14s %-8s %-7s %-9s %-8s %-8s %-5s %4ss  %s' "$name" "$build" "$golden" "$snap" "$cex" "$cli" \
    "$result" "$secs" "$cxx $opt${extra:+ $extra}${runenv:+; $runenv}")")
done

echo
echo "determinism matrix ($(uname -m); $(($(date +%s) - t_all)) s; logs in $ROOT/<config>/det.log)"
printf '%-14s %-8s %-7s %-9s %-8s %-8s %-5s %5s  %s\n' config build golden snapshot c_example demsim result time flags
for r in "${rows[@]}"; do echo "$r"; done
if [ $failed -ne 0 ]; then
  echo "determinism: FAILED (a build does not reproduce host_tests/golden/; README \"Determinism\")"
  exit 1
fi
echo "determinism: ok (every build reproduces host_tests/golden/; the controls differ)"
