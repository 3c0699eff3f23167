# displacement.awk - each disc's displacement between two steps of a discs= file (Fig 8).
# Usage: awk -F, -v a=4300 -v b=4800 -f displacement.awk discs.csv > disp.dat
# Output: x(a) y(a) dx dy r  (ids in order)
NR > 1 && $1 == a { x[$3] = $4; y[$3] = $5; r[$3] = $10; if ($3 + 1 > n) n = $3 + 1 }
NR > 1 && $1 == b { x2[$3] = $4; y2[$3] = $5; got++ }
END {
  if (!n || got != n) { print "displacement.awk: steps " a " and " b " not both in the file" > "/dev/stderr"; exit 1 }
  for (i = 0; i < n; i++) printf "%.9g %.9g %.9g %.9g %.9g\n", x[i], y[i], x2[i] - x[i], y2[i] - y[i], r[i]
}
