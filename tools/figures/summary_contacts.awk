# summary_contacts.awk - where friction energy goes (the paper's remark on U = 0.05: most
# of a burst's energy in one or a few neighbouring contacts, secondary zones far away):
# per contacts= block (the dissipation column: plastic work since the previous block),
# the share of the block's friction in its largest contact; for the block of largest
# disc-disc friction, its five largest contacts and where they are.
# Usage: awk -F, -v t0=4.299 -f summary_contacts.awk contacts.csv
function flush(   i, j, t, k) {
  if (cur == "" || tot <= 0) { reset(); return }
  nb++
  share[nb] = top / tot
  if (dd > best_dd) {
    best_dd = dd; best_t = ct - t0; best_tot = tot; best_n = m
    for (i = 1; i <= m; i++) { bw[i] = w[i]; bd[i] = d[i] }
  }
  reset()
}
function reset() { tot = 0; dd = 0; top = 0; m = 0 }
NR == 1 { next }
$1 != cur { flush(); cur = $1; ct = $2 }
$14 > 0 {
  tot += $14; if ($14 > top) top = $14
  if ($5 == "disc") dd += $14
  m++; w[m] = $14; d[m] = sprintf("%s %d-%s at (%.1f, %.1f)", $5, $3, $4, $6, $7)
}
END {
  flush()
  for (i = 2; i <= nb; i++) { t = share[i]; for (j = i - 1; j >= 1 && share[j] > t; j--) share[j + 1] = share[j]; share[j + 1] = t }
  printf "contacts: %d blocks; largest contact's share of a block's friction: median %.0f%%\n", nb, 100 * share[int((nb + 1) / 2)]
  printf "  block of largest disc-disc friction: ending at %.1f s of shear, friction %.4g (disc-disc %.4g); its largest contacts:\n", best_t, best_tot, best_dd
  for (k = 1; k <= 5 && k <= best_n; k++) {
    j = 0; for (i = 1; i <= best_n; i++) if (bw[i] > 0 && (!j || bw[i] > bw[j])) j = i
    printf "    %.1f%%  %s\n", 100 * bw[j] / best_tot, bd[j]; bw[j] = -1
  }
}
