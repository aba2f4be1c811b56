# Fig. 7 quantities from an `nlhinf run` CSV, one line per output row:
#   t  rms_velocity  rms_body_rate  attitude_error_deg  h1
# rms_velocity = sqrt((u^2 + v^2 + w^2)/3) (ft/s), rms_body_rate = sqrt((p^2 + q^2 + r^2)/3) (rad/s):
# the root mean square over the three body axes at each instant (100 ft/s and 0.1 rad/s at t = 0
# for the paper's [100 100 100] ft/s, [0.1 0.1 0.1] rad/s). attitude_error_deg = D = 2 acos|eta|,
# the rotation angle from the trim attitude (columns eta, eps1..3: the attitude quaternion).
# Usage: awk -f hover_norms.awk FILE.csv
BEGIN { FS = ","; deg = 45 / atan2(1, 1) }
/^#/ { next }
!header {
  for (i = 1; i <= NF; i++) col[$i] = i
  split("t u v w p q r eta h1", names, " ")
  for (k in names) if (!(names[k] in col)) { printf "hover_norms.awk: %s: no column \"%s\"\n", FILENAME, names[k] > "/dev/stderr"; exit 1 }
  header = 1
  next
}
{
  u = $(col["u"]); v = $(col["v"]); w = $(col["w"])
  p = $(col["p"]); q = $(col["q"]); r = $(col["r"])
  e = $(col["eta"]); if (e < 0) e = -e; if (e > 1) e = 1
  printf "%s %.10g %.10g %.10g %s\n", $(col["t"]), sqrt((u*u + v*v + w*w) / 3), sqrt((p*p + q*q + r*r) / 3), 2 * deg * atan2(sqrt(1 - e*e), e), $(col["h1"])
}
