# Fig. 3: the vertical disturbance force d_z of Eq. (56) for three L_w; left sigma_w from Eq. (55),
# right sigma_w held at 21 ft/s (note the different y scales). Called by scripts/reproduce-paper with
#   dir (folder of the fig3_*.dat files: t, d_z), out (PNG), lab_<eq55|fixed>_<L> (panel labels).
set terminal pngcairo size 1200,900 font "DejaVu Sans,10" enhanced
set output out
set multiplot layout 3,2 title "Fig. 3: vertical disturbance force d_z (Eq. 56), F-16, Dryden gust, seed 1 (first 10 s of 60 s; left and right y scales differ)" font ",12"
set xrange [0:10]
set grid
unset key
set ylabel "d_z (klbf)"
lengths = "100 500 1750"
do for [i = 1:3] {
  L = word(lengths, i)
  if (i == 3) { set xlabel "t (s)" } else { unset xlabel }
  do for [v in "eq55 fixed"] {
    lab = value("lab_" . v . "_" . L)
    set title (v eq "eq55" ? "σ_w from Eq. (55): " : "σ_w = 21 ft/s at every L_w: ").lab font ",10"
    if (v eq "eq55") { set yrange [-120:120] } else { set yrange [-450:450] }
    plot sprintf("%s/fig3_%s_L%s.dat", dir, v, L) using 1:($2/1000) with lines lw 0.8 lc rgb (i == 1 ? "#1f77b4" : i == 2 ? "#ff7f0e" : "#2ca02c") notitle
  }
}
unset multiplot
