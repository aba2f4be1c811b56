# Fig. 4: rms h1 against L_w, closed and open loop (u = 0, same gusts), mean over the seeds with
# the seeds' min..max as bars; below, the ratio open / closed. Called by scripts/reproduce-paper
# with dir (folder of fig4_<design>.dat from sweep_stats.awk, fig4_duration.dat) and out (PNG).
# Bottom: the ratio at L_w = 1750 ft against the run length.
set terminal pngcairo size 1000,1500 font "DejaVu Sans,10" enhanced
set output out
set multiplot layout 3,1 title "Fig. 4: rms h_1 (Eq. 21) against L_w, F-16, Dryden gust with σ_w from Eq. (55), 8 seeds × 120 s" font ",12"
set grid
# "(C_sigma_bar, C_omega_bar)" of a design, as the sweep printed them (columns 18, 19 of the .dat)
gains(f) = system("awk 'NR == 1 { printf \"(%.5g, %.5g)\", $18, $19 }' ".dir."/".f)
set logscale y
set format y "10^{%L}"
set xrange [0:2500]
set xlabel "turbulence scale length L_w (ft)"
set ylabel "rms h_1 (physical units, (slug ft^2/s^2)^{1/2})"
set key below left Left reverse maxcols 1 box
set title "mean over the seeds; bars: min..max over the seeds" font ",10"
plot dir."/fig4_bounds.dat" using 1:6:7:8 with yerrorlines lw 1.5 pt 9 lc rgb "#7f7f7f" title "open loop (u = 0)", \
     dir."/fig4_given.dat"  using 1:3:4:5 with yerrorlines lw 1.5 pt 7 lc rgb "#d62728" title "closed, paper's printed gains ".gains("fig4_given.dat").", uncertified", \
     dir."/fig4_bounds.dat" using 1:3:4:5 with yerrorlines lw 1.5 pt 5 lc rgb "#1f77b4" title "closed, 1.1 × bounds of Eq. (30) ".gains("fig4_bounds.dat").", certified"
set title "attenuation: mean rms h_1 open loop / mean rms h_1 closed loop (paper: about 10)" font ",10"
set ylabel "open / closed"
set format y "%g"
set yrange [1:3000]
plot dir."/fig4_given.dat"  using 1:15:16:17 with yerrorlines lw 1.5 pt 7 lc rgb "#d62728" title "paper's printed gains (bars: single seeds)", \
     dir."/fig4_bounds.dat" using 1:15:16:17 with yerrorlines lw 1.5 pt 5 lc rgb "#1f77b4" title "1.1 × bounds of Eq. (30) (bars: single seeds)", \
     10 with lines dt 2 lw 1.5 lc rgb "black" title "paper: closed ≈ 1/10 of open"
set title "the ratio depends on the run length: L_w = 1750 ft, 8 seeds, runs of 30 ... 480 s (the open loop does not settle)" font ",10"
set logscale x 2
set xrange [20:700]
set xtics (30, 60, 120, 240, 480)
set xlabel "run length T (s)"
plot dir."/fig4_duration.dat" using 1:6 with linespoints lw 1.5 pt 7 lc rgb "#d62728" title "paper's printed gains", \
     dir."/fig4_duration.dat" using 1:5 with linespoints lw 1.5 pt 5 lc rgb "#1f77b4" title "1.1 × bounds of Eq. (30)", \
     10 with lines dt 2 lw 1.5 lc rgb "black" title "paper: closed ≈ 1/10 of open"
unset multiplot
