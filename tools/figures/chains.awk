# chains.awk - the contacts of one step as segments between contacting centres (force
# chains): disc-disc from centre i to centre j, disc-wall from centre i to the contact
# point. Centres from a stress= (or discs=) file at the same step.
# Usage: awk -F, -v step=4300 -f chains.awk stress.csv contacts.csv > chains.dat
# Output: x y dx dy fn kind(0 disc, 1 wall)
# Periodic runs (-v period=L): the other centre is taken at its nearest image in x.
FNR == 1 { file++; next }
file == 1 { if ($1 == step) { x[$3] = $4; y[$3] = $5 }; next }
$1 == step {
  i = $3
  if (!(i in x)) { print "chains.awk: no centre of disc " i " at step " step > "/dev/stderr"; exit 1 }
  if ($5 == "disc") {
    dx = x[$4] - x[i]; dy = y[$4] - y[i]
    if (period > 0) { while (dx > period / 2) dx -= period; while (dx < -period / 2) dx += period }
    kind = 0
  } else {
    dx = $6 - x[i]; dy = $7 - y[i]; kind = 1
  }
  printf "%.9g %.9g %.9g %.9g %.6g %d\n", x[i], y[i], dx, dy, $11, kind
  n++
}
END { if (!n) { print "chains.awk: no contacts at step " step > "/dev/stderr"; exit 1 } }
