#!/bin/sh
# cg.sh BUILD_DIR CASE STEPS: callgrind instructions per step of CASE (/tmp/cgsnap/CASE.snap)
# and the state hash after STEPS steps. Leaves BUILD_DIR/cg.CASE.out for callgrind_annotate.
B=$1; C=$2; N=$3
out=$B/cg.$C.out
h=$(valgrind --tool=callgrind --callgrind-out-file=$out --toggle-collect='*run_steps*' "$B/cg_step" run /tmp/cgsnap/$C.snap $N 2>/dev/null)
ir=$(grep '^summary:' $out | awk '{print $2}')
echo "$C $B: $(echo "$ir $N" | awk '{printf "%.0f", $1/$2}') Ir/step  hash $h"
