# frame.awk - one stress block (stress=FILE) as gnuplot columns: the discs of Figs 3 and 4.
# Usage: awk -F, -v step=4300 -f frame.awk stress.csv > frame.dat
# Output: x y r -s11 -s22 |s12| -p2 angle  (compression positive in columns 4, 5, 7)
NR > 1 && $1 == step {
  s12 = $8 < 0 ? -$8 : $8
  printf "%.9g %.9g %.9g %.6g %.6g %.6g %.6g %.6g\n", $4, $5, $6, -$7, -$10, s12, -$12, $13
  n++
}
END { if (!n) { print "frame.awk: no stress block at step " step > "/dev/stderr"; exit 1 } }
