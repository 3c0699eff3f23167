# profile.awk - mean horizontal velocity across the box height (Fig 8): the discs of a
# discs= file with t - t0 in [ta, tb), binned by the height of their centre.
# Usage: awk -F, -v t0=4.299 -v ta=0 -v tb=1.5 -v U=5 -v ylo=3 -v yhi=17 -v nb=7 \
#            -f profile.awk discs.csv > profile.dat
# Output per bin: y_centre  mean(vx)/U  mean(|vx|)/U  mean(|v|)/U  samples
NR > 1 {
  s = $2 - t0
  if (s < ta || s >= tb) next
  k = int(($5 - ylo) / (yhi - ylo) * nb)
  if (k < 0) k = 0
  if (k >= nb) k = nb - 1
  vx = $7; vy = $8
  sum[k] += vx; sabs[k] += (vx < 0 ? -vx : vx); sv[k] += sqrt(vx * vx + vy * vy); cnt[k]++
}
END {
  for (k = 0; k < nb; k++) {
    yc = ylo + (k + 0.5) * (yhi - ylo) / nb
    if (cnt[k]) printf "%.6g %.6g %.6g %.6g %d\n", yc, sum[k] / cnt[k] / U, sabs[k] / cnt[k] / U, sv[k] / cnt[k] / U, cnt[k]
    else printf "%.6g NaN NaN NaN 0\n", yc
  }
}
