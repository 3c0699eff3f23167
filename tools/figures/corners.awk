# corners.awk - discs in each corner of the box against time (Fig 8: the paper's discs
# gathering in the bottom-right and top-left corners): centres within a square of side
# `side` at each corner of [xl,xr] x [yb,yt], counted at every step of a discs= file.
# Usage: awk -F, -v t0=4.299 -v xl=3 -v xr=17 -v yb=3 -v yt=17 -v side=4.6667 \
#            -f corners.awk discs.csv > corners.dat
# Output: t - t0  bottom-left  bottom-right  top-left  top-right
function flush() { if (cur != "") printf "%.6g %d %d %d %d\n", ct - t0, bl, br, tl, tr; bl = br = tl = tr = 0 }
NR == 1 { next }
$1 != cur { flush(); cur = $1; ct = $2 }
{
  left = $4 < xl + side; right = $4 > xr - side; bottom = $5 < yb + side; top = $5 > yt - side
  if (left && bottom) bl++
  if (right && bottom) br++
  if (left && top) tl++
  if (right && top) tr++
}
END { flush() }
