#!/bin/sh
# build.sh BUILD_DIR: tools/bench/cg/cg_step against BUILD_DIR/libdem.a (and the host's thread
# pool, port/host/step_threads.cpp) -> BUILD_DIR/cg_step
set -e
B=${1:-build}
cd "$(dirname "$0")/../../.."
g++ -std=c++17 -O2 -ffp-contract=off -Ikernel/include -Ikernel -Iport/host tools/bench/cg/cg_step.cpp tools/bench/bench_prep.cpp \
  port/host/step_threads.cpp "$B/libdem.a" -pthread -o "$B/cg_step"
# ab_dl: two libdem.so builds in one process (no libdem linked in)
g++ -std=c++17 -O2 -Ikernel/include tools/bench/cg/ab_dl.cpp -ldl -o "$B/ab_dl"
