# series.awk - the time series of a run, by column name, as gnuplot columns.
# Usage: awk -F, -v U=5 -v t0=4.299 -f series.awk run.csv > run.dat
# t0: the start of shear. Rows after the first (friction_rate is 0 on the first row).
# Output columns:
#   1 t - t0   2 friction_rate / U   3 disc-disc part / U   4 disc-wall part / U
#   5 w_walls  6 e_kinetic + e_elastic - e_initial   7 d_friction_dd   8 d_friction_dw
#   9 d_viscous   10 e_residual   11 t   12 n_sliding   13 max_speed / U   14 n_contacts
NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i
          print "# t-t0 rate/U dd_rate/U dw_rate/U w_walls dE d_dd d_dw d_visc residual t n_sliding max_speed/U n_contacts"
          next }
{
  t = $c["t"]; dd = $c["d_friction_dd"]; dw = $c["d_friction_dw"]
  if (NR > 2 && t > pt) {
    printf "%.6g %.6g %.6g %.6g %.9g %.9g %.9g %.9g %.9g %.6g %.6g %d %.6g %d\n",
           t - t0, $c["friction_rate"] / U, (dd - pdd) / (t - pt) / U, (dw - pdw) / (t - pt) / U,
           $c["w_walls"], $c["e_kinetic"] + $c["e_elastic"] - $c["e_initial"], dd, dw,
           $c["d_viscous"], $c["e_residual"], t, $c["n_sliding"], $c["max_speed"] / U, $c["n_contacts"]
  }
  pt = t; pdd = dd; pdw = dw
}
