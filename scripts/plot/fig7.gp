# Fig. 7: the Lynx in hover, velocity loop only (paper) and both loops (for comparison), from
# sigma(0) = [100 100 100] ft/s, omega(0) = [0.1 0.1 0.1] rad/s, no disturbance.
# rms velocity = sqrt((u^2+v^2+w^2)/3), rms body rate = sqrt((p^2+q^2+r^2)/3) at each instant,
# attitude error D = 2 acos|eta| (scripts/plot/hover_norms.awk). Called by scripts/reproduce-paper
# with dir (fig7.dat, fig7_both_loops.dat: t, rms velocity, rms body rate, D, h1) and out (PNG).
set terminal pngcairo size 1000,1100 font "DejaVu Sans,10" enhanced
set output out
set multiplot layout 3,1 title "Fig. 7: DRA Lynx hovering, σ(0) = [100 100 100] ft/s, ω(0) = [0.1 0.1 0.1] rad/s, no disturbance" font ",12"
set grid
set key top right box
set xlabel "t (s)"
set title "rms velocity sqrt((u^2+v^2+w^2)/3), first 0.25 s (log scale; afterwards it sits at the integrator's noise floor, below 1e-12 ft/s)" font ",10"
set ylabel "rms velocity (ft/s)"
set logscale y
set format y "10^{%L}"
set xrange [0:0.25]
plot dir."/fig7.dat" using 1:2 with lines lw 2.5 lc rgb "#1f77b4" title "velocity controller only (paper's Fig. 7)", \
     dir."/fig7_both_loops.dat" using 1:2 with lines lw 1.5 dt 2 lc rgb "#d62728" title "velocity and attitude controllers"
set xrange [0:20]
set title "rms body rate sqrt((p^2+q^2+r^2)/3) (log scale)" font ",10"
set ylabel "rms body rate (rad/s)"
set yrange [1e-10:1]
plot dir."/fig7.dat" using 1:3 with lines lw 2 lc rgb "#1f77b4" title "velocity controller only (attitude loop open)", \
     dir."/fig7_both_loops.dat" using 1:3 with lines lw 1.5 dt 2 lc rgb "#d62728" title "velocity and attitude controllers"
unset logscale y
set format y "%g"
set title "attitude error D = 2 acos|η| from the trim attitude (at most 180° by definition)" font ",10"
set ylabel "D (deg)"
set yrange [0:190]
plot dir."/fig7.dat" using 1:4 with lines lw 2 lc rgb "#1f77b4" title "velocity controller only (attitude loop open)", \
     dir."/fig7_both_loops.dat" using 1:4 with lines lw 1.5 dt 2 lc rgb "#d62728" title "velocity and attitude controllers"
unset multiplot
