# blocks.awk - block means of a series.awk file (fig_poly, panel c): the friction
# dissipation rate per unit U, total and disc-disc part, averaged over blocks of w
# seconds of shear (the rows are evenly spaced, so a plain mean is the time mean).
# Usage: awk -v w=1 -f blocks.awk run.dat > run.blocks
# Output: block centre (time since the start of shear), mean total rate / U, mean
# disc-disc rate / U
/^#/ { next }
$1 <= 0 { next }
{ b = int($1 / w); s[b] += $2; d[b] += $3; n[b]++; if (b > bmax) bmax = b }
END { for (b = 0; b <= bmax; b++) if (n[b]) printf "%.6g %.6g %.6g\n", (b + 0.5) * w, s[b] / n[b], d[b] / n[b] }
