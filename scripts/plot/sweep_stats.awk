# Aggregates an `nlhinf sweep` CSV over its seeds, for one design: one output line per value of the
# swept key, in the sweep's order (value-major). Rows without metrics (status no_gains,
# integrator_failure: empty fields) are left out and counted.
# Usage: awk -v design=bounds -f sweep_stats.awk sweep.csv
# Output columns (n = seeds used; mean, min, max over them):
#   1 value  2 n  3-5 rms_h1 mean/min/max  6-8 rms_h1_open mean/min/max  9-11 l2_gain mean/min/max
#   12-14 l2_gain_open mean/min/max  15 mean(rms_h1_open)/mean(rms_h1)  16-17 min/max over seeds of
#   rms_h1_open/rms_h1  18 c_sigma_bar  19 c_omega_bar  20 statuses seen  21 rows left out
BEGIN { FS = ","; nv = 0 }
/^#/ { next }
!header {
  for (i = 1; i <= NF; i++) col[$i] = i
  split("seed design c_sigma_bar c_omega_bar rms_h1 rms_h1_open l2_gain l2_gain_open status", names, " ")
  for (k in names) if (!(names[k] in col)) { printf "sweep_stats.awk: %s: no column \"%s\"\n", FILENAME, names[k] > "/dev/stderr"; exit 1 }
  header = 1
  next
}
$(col["design"]) == design {
  v = $1
  if (!(v in seen)) { seen[v] = 1; order[++nv] = v; n[v] = 0; skipped[v] = 0; st[v] = "" }
  s = $(col["status"])
  if (index(" " st[v] " ", " " s " ") == 0) st[v] = (st[v] == "" ? s : st[v] "+" s)
  h = $(col["rms_h1"]); ho = $(col["rms_h1_open"]); g = $(col["l2_gain"]); go = $(col["l2_gain_open"])
  if (h == "" || ho == "" || g == "" || go == "") { skipped[v]++; next }
  m = ++n[v]
  acc(v, 1, h); acc(v, 2, ho); acc(v, 3, g); acc(v, 4, go); acc(v, 5, ho / h)
  cs[v] = $(col["c_sigma_bar"]); cw[v] = $(col["c_omega_bar"])
}
function acc(v, q, x) {
  sum[v, q] += x
  if (n[v] == 1 || x < lo[v, q]) lo[v, q] = x
  if (n[v] == 1 || x > hi[v, q]) hi[v, q] = x
}
END {
  for (j = 1; j <= nv; j++) {
    v = order[j]
    if (n[v] == 0) { printf "%s 0 NaN NaN NaN NaN NaN NaN NaN NaN NaN NaN NaN NaN NaN NaN NaN NaN NaN %s %d\n", v, st[v], skipped[v]; continue }
    printf "%s %d", v, n[v]
    for (q = 1; q <= 4; q++) printf " %.10g %.10g %.10g", sum[v, q] / n[v], lo[v, q], hi[v, q]
    printf " %.10g %.10g %.10g %s %s %s %d\n", sum[v, 2] / sum[v, 1], lo[v, 5], hi[v, 5], cs[v], cw[v], st[v], skipped[v]
  }
}
