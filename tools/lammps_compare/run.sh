#!/usr/bin/env bash
# run.sh - side-by-side check of the kernel (build/demsim) against LAMMPS
# gran/hooke/history on small cases. See README.md beside this file.
#
#   tools/lammps_compare/run.sh            all cases + the dt -> dt/10 -> dt/100 study
#   tools/lammps_compare/run.sh --quick    all cases at dt = 1e-3 only
#
# Needs LAMMPS (Debian: apt-get install -y lammps, binary lmp) and python3 (standard
# library only). Work files go to build/lammps_compare/. Exit 0: every case within
# its tolerance; 1: a disagreement; 2: a setup or run error.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$root"

LMP="${LMP:-$(command -v lmp || command -v lmp_serial || true)}"
if [ -z "$LMP" ]; then
  echo "run.sh: LAMMPS not found (Debian: apt-get install -y lammps; or set LMP=...)" >&2
  exit 2
fi
make -j2 build/demsim >/dev/null || { echo "run.sh: building build/demsim failed" >&2; exit 2; }
echo "demsim: $root/build/demsim ($(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?'))"
echo "LAMMPS: $LMP ($("$LMP" -h | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p'))"
export OMP_NUM_THREADS=1
status=0
py() { python3 "$here/lcmp.py" --lmp "$LMP" "$@" || { s=$?; [ "$status" -ne 0 ] || status=$s; }; }

echo
echo "== every case at dt = 1e-3; each program also against ref.py with its own history rule"
py --ref
if [ "${1:-}" != "--quick" ]; then
  echo
  echo "== convergence: the same cases at dt, dt/10, dt/100"
  py --convergence b_oblique_spin c_column_belts d_box16 f_periodic16_belts
fi
echo
if [ "$status" -eq 0 ]; then echo "run.sh: all comparisons within tolerance"; else echo "run.sh: FAILED ($status)"; fi
exit "$status"
