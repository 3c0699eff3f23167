# radius_hist.awk - the radius distribution of a polydisperse run (fig_poly, panel b):
# the intended distribution (the density of radius_dist, which demsim samples with a
# table of its quantiles) against the radii random sequential addition accepted, as
# probability densities per unit radius in bins of width w.
# Usage: awk -v dist=lognormal -v radius=1 -v sigma=0.25 -v rmin=0.5 -v rmax=1.5 -v expo=2.5 \
#            -v lo=0.4 -v hi=2.4 -v w=0.1 -f radius_hist.awk run.radii pool.radii > hist.dat
# The inputs hold one radius a line: the run's discs, then the discs of several seeds.
# Output: bin centre, intended density, the run's, the pool's (with comment lines
# giving the means and counts).
function pdf(r,   z) {
  if (dist == "lognormal") { z = (log(r) - log(radius)) / sigma; return exp(-z * z / 2) / (r * sigma * sqrt(2 * 3.141592653589793)) }
  if (r < rmin || r > rmax) return 0
  if (dist == "uniform") return 1 / (rmax - rmin)
  if (dist == "powerlaw") {
    if (expo == 1) return 1 / (r * log(rmax / rmin))
    return (1 - expo) / (rmax ^ (1 - expo) - rmin ^ (1 - expo)) * r ^ (-expo)
  }
  return 0
}
FNR == 1 { f++ }
NF {
  r = $1 + 0; n[f]++; s[f] += r; a[f] += r * r
  if (!(f in mn) || r < mn[f]) mn[f] = r; if (r > mx[f]) mx[f] = r
  b = int((r - lo) / w); if (b < 0) b = 0; nb = int((hi - lo) / w + 0.5); if (b >= nb) b = nb - 1
  c[f, b]++
}
END {
  nb = int((hi - lo) / w + 0.5); m = 20000
  # Intended: mean, mean r^2 (area) and median by integrating the density (midpoint rule).
  a0 = (dist == "lognormal") ? radius * exp(-8 * sigma) : rmin
  a1 = (dist == "lognormal") ? radius * exp(8 * sigma) : rmax
  h = (a1 - a0) / m; cum = 0; med = 0
  for (k = 0; k < m; k++) { r = a0 + (k + 0.5) * h; p = pdf(r) * h; im += p * r; i2 += p * r * r; cum += p; if (!med && cum >= 0.5) med = r }
  printf "# intended (%s): mean radius %.4f, mean r^2 %.4f, median %.4f\n", dist, im, i2, med
  for (g = 1; g <= 2; g++)
    if (n[g]) printf "# %s: %d discs, mean radius %.4f (min %.4f, max %.4f), mean r^2 %.4f\n", g == 1 ? "run" : "pool", n[g], s[g] / n[g], mn[g], mx[g], a[g] / n[g]
  for (b = 0; b < nb; b++) {
    x0 = lo + b * w; q = 0
    for (k = 0; k < 200; k++) q += pdf(x0 + (k + 0.5) * w / 200) / 200
    printf "%.6g %.6g %.6g %.6g\n", x0 + w / 2, q, n[1] ? c[1, b] / (n[1] * w) : 0, n[2] ? c[2, b] / (n[2] * w) : 0
  }
}
