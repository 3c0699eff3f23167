# summary_series.awk - numbers behind Figs 5-7 from a series.awk file (shear rows only):
# the mean dissipation rate per unit U and the disc-disc share; quasi-stationary
# stretches (0.1 s means of the total rate staying within +-15% of the stretch's mean);
# quiet stretches of the disc-disc part and of the total (below a tenth of their medians);
# bursts (0.1 s means of the total above 3x its median); and when every disc stopped for good.
# Usage: awk -v U=5 -f summary_series.awk run.dat
function sortn(a, n,   i, j, t) { for (i = 2; i <= n; i++) { t = a[i]; for (j = i - 1; j >= 1 && a[j] > t; j--) a[j + 1] = a[j]; a[j + 1] = t } }
function median(a, n,   b, i) { for (i = 1; i <= n; i++) b[i] = a[i]; sortn(b, n); return n ? b[int((n + 1) / 2)] : 0 }
/^#/ { next }
$1 <= 0 { next }
{
  n++; t[n] = $1; tot[n] = $2; dd[n] = $3; ms[n] = $13
  # 0.1 s blocks
  b = int($1 / 0.1); bs[b] += $2; bd[b] += $3; bc[b]++; if (b > bmax) bmax = b
  if ($13 > 1e-3) last_moving = $1
  if ($3 > 0) last_dd = $1
}
END {
  for (i = 1; i <= n; i++) { st += tot[i]; sd += dd[i] }
  printf "U=%s: shear %.1f s, mean dissipation rate/U %.4g (disc-disc share %.1f%%)\n", U, t[n], st / n, 100 * sd / st
  # 0.1 s means
  m = 0
  for (b = 0; b <= bmax; b++) if (bc[b]) { m++; r[m] = bs[b] / bc[b]; q[m] = bd[b] / bc[b]; tb[m] = b * 0.1 }
  med = median(r, m); medd = median(q, m)
  printf "  0.1 s means of the total: median %.4g, min %.4g, max %.4g (max/median %.1f)\n", med, min_of(r, m), max_of(r, m), max_of(r, m) / med
  # quasi-stationary stretches of the total
  k = 0; start = 1; sum = r[1]; cnt = 1; long = 0; longt = 0; maxlen = 0
  for (i = 2; i <= m + 1; i++) {
    if (i <= m && (r[i] / (sum / cnt) - 1) < 0.15 && (r[i] / (sum / cnt) - 1) > -0.15) { sum += r[i]; cnt++; continue }
    len = cnt * 0.1; k++; lens[k] = len
    if (len >= 1) { long++; longt += len }
    if (len > maxlen) { maxlen = len; maxat = tb[start] }
    start = i; sum = r[i]; cnt = 1
  }
  printf "  quasi-stationary stretches (total within +-15%%): %d of >= 1 s covering %.0f%% of the time; longest %.1f s (from %.1f s); median stretch %.1f s\n", long, 100 * longt / (m * 0.1), maxlen, maxat, median(lens, k)
  # quiet stretches of the disc-disc part
  nq = 0; inq = 0; qt = 0; qmax = 0; nq1 = 0
  for (i = 1; i <= m + 1; i++) {
    quiet = (i <= m && q[i] < 0.1 * medd)
    if (quiet && !inq) { inq = 1; qs = tb[i] }
    if (!quiet && inq) { inq = 0; len = tb[i - 1] + 0.1 - qs; nq++; qt += len; if (len >= 1) nq1++; if (len > qmax) { qmax = len; qmaxat = qs } }
  }
  if (medd > 0) printf "  quiet stretches (disc-disc part < 0.1 x its median %.4g): %d, %d of >= 1 s, %.0f%% of the time, longest %.1f s (from %.1f s)\n", medd, nq, nq1, 100 * qt / (m * 0.1), qmax, qmaxat
  else print "  quiet stretches of the disc-disc part: its median is 0 (no disc-disc sliding most of the time)"
  # quiet stretches of the total (walls included)
  nq = 0; inq = 0; qt = 0; list = ""
  for (i = 1; i <= m + 1; i++) {
    quiet = (i <= m && r[i] < 0.1 * med)
    if (quiet && !inq) { inq = 1; qs = tb[i] }
    if (!quiet && inq) { inq = 0; len = tb[i - 1] + 0.1 - qs; nq++; qt += len; if (nq <= 12) list = list sprintf(" %.1f(%.1f s)", qs, len) }
  }
  printf "  quiet stretches of the total (0.1 s means < 0.1 x median): %d, %.1f s in all; at:%s\n", nq, qt, list
  # bursts of the total
  nb = 0; inb = 0; bt = 0; list = ""
  for (i = 1; i <= m + 1; i++) {
    burst = (i <= m && r[i] > 3 * med)
    if (burst && !inb) { inb = 1; bst = tb[i]; peak = 0 }
    if (burst && r[i] > peak) peak = r[i]
    if (!burst && inb) { inb = 0; nb++; bt += tb[i - 1] + 0.1 - bst; if (nb <= 12) list = list sprintf(" %.1f(x%.0f)", bst, peak / med) }
  }
  printf "  bursts (0.1 s total > 3 x median): %d, %.1f s in all; at:%s\n", nb, bt, list
  if (last_dd < t[n] - 0.5) printf "  LOCKED: no disc-disc dissipation after %.2f s of shear; every disc below 1e-3 U after %.2f s\n", last_dd, last_moving
  else printf "  not locked: disc-disc contacts still slide at the end (max speed/U at the end %.3g)\n", ms[n]
}
function min_of(a, n,   i, v) { v = a[1]; for (i = 2; i <= n; i++) if (a[i] < v) v = a[i]; return v }
function max_of(a, n,   i, v) { v = a[1]; for (i = 2; i <= n; i++) if (a[i] > v) v = a[i]; return v }
