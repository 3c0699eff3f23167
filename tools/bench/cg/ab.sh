#!/bin/sh
# ab.sh BUILD_A BUILD_B CASE STEPS ROUNDS: alternate `cg_step time` of two builds
# (3 repetitions each per round) and print the minimum ns/step of each.
A=$1; B=$2; C=$3; N=$4; R=${5:-10}
ma=1e30; mb=1e30
for k in $(seq $R); do
  ta=$("$A/cg_step" time /tmp/cgsnap/$C.snap $N 3 | awk '{print $1}')
  tb=$("$B/cg_step" time /tmp/cgsnap/$C.snap $N 3 | awk '{print $1}')
  ma=$(echo "$ma $ta" | awk '{print ($2<$1)?$2:$1}'); mb=$(echo "$mb $tb" | awk '{print ($2<$1)?$2:$1}')
done
echo "$C: A $A min $ma ns/step, B $B min $mb ns/step ($(echo "$ma $mb" | awk '{printf "%+.1f%%", 100*($2-$1)/$1}'))"
