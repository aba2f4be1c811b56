# Fig. 6: h1(t) (Eq. 21) from four far initial conditions, no disturbance. Left: 1.1 x the bounds
# of Eq. (30) (certified); right: the paper's printed gains (uncertified). Top linear, bottom log.
# Called by scripts/reproduce-paper with dir (fig6[_printed]_case<k>.dat: t, h1, E), out (PNG) and
# gains_bounds, gains_printed (the runs' normalized gains, for the titles).
set terminal pngcairo size 1200,900 font "DejaVu Sans,10" enhanced
set output out
set multiplot layout 2,2 title "Fig. 6: h_1(t) from four far initial conditions σ(0), ω(0) = [0.5, -0.3, 0.2] rad/s, F-16, no gust" font ",12"
set grid
set key top right box
set xlabel "t (s)"
set ylabel "h_1 (physical units)"
cases = "[500,-300,200] [-400,300,-250] [-450,-450,450] [300,600,-600]"
colors = "#1f77b4 #ff7f0e #2ca02c #d62728"
do for [log = 0:1] {
  if (log) { set logscale y; set format y "10^{%L}" } else { unset logscale y; set format y "%g" }
  do for [v in "bounds printed"] {
    suffix = (v eq "printed") ? "_printed" : ""
    set title (v eq "printed" ? "paper's printed gains ".gains_printed." (uncertified)" : "1.1 × bounds of Eq. (30): ".gains_bounds." (certified)") font ",10"
    if (v eq "printed") { set xrange [0:(log ? 15 : 4)] } else { set xrange [0:(log ? 0.5 : 0.1)] }
    if (log) { set yrange [1e-8:1e5] } else { set yrange [0:*] }
    plot for [k = 1:4] sprintf("%s/fig6%s_case%d.dat", dir, suffix, k) using 1:2 with lines lw 1.5 lc rgb word(colors, k) title "σ(0) = ".word(cases, k)." ft/s"
  }
}
unset multiplot
