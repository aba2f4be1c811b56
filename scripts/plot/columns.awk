# Prints the named columns of an nlhinf CSV (run or sweep) as whitespace-separated numbers.
# Usage: awk -v cols=t,dz -f columns.awk FILE.csv
# Skips the leading '#' metadata lines; the first other line is the header. Empty fields (not
# applicable) are printed as NaN, which gnuplot skips.
BEGIN { FS = ","; ncols = split(cols, want, ",") }
/^#/ { next }
!header {
  for (i = 1; i <= NF; i++) index_of[$i] = i
  for (k = 1; k <= ncols; k++)
    if (!(want[k] in index_of)) { printf "columns.awk: %s: no column \"%s\"\n", FILENAME, want[k] > "/dev/stderr"; exit 1 }
  header = 1
  next
}
{
  line = ""
  for (k = 1; k <= ncols; k++) {
    x = $(index_of[want[k]])
    line = line (k > 1 ? " " : "") (x == "" ? "NaN" : x)
  }
  print line
}
