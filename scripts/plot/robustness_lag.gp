# The shipped designs against a first-order actuator lag tau in every channel (scripts/robustness-report):
# the smallest loop-at-a-time phase margin (top) and the all-channel disk margin alpha (bottom),
# from `nlhinf margins`. Called with dir (the report's OUTDIR) and out.
set terminal pngcairo size 1000,1000 font "DejaVu Sans,10" enhanced
set output out
set multiplot layout 2,1 title "Shipped designs with a first-order actuator lag τ in every channel (linearized at the trim)" font ",12"
set grid
set logscale x
set xrange [1e-4:0.5]
set xlabel "actuator time constant τ (s)"
set key outside right top box
files = "f16_velocity_body_rate_bounds f16_min_energy_feasible f16_max_convergence_feasible f16_velocity_body_rate f16_velocity_attitude lynx_hover lynx_hover_min_energy lynx_hover_max_convergence multirotor_hover"
titles = "F-16_mode_1,_1.1×bounds F-16_mode_1,_min._energy F-16_mode_1,_max._convergence F-16_mode_1,_printed_gains F-16_mode_2,_1.1×bounds Lynx_hover,_1.1×bounds Lynx_hover,_min._energy Lynx_hover,_max._convergence multirotor_hover"
label(i) = system("echo ".word(titles, i)." | tr _ ' '")
set ylabel "smallest phase margin over the six channels (deg)"
set yrange [0:95]
plot for [i=1:words(files)] dir."/lag_".word(files, i).".dat" using 1:($6 == 1 ? $2 : 1/0) with linespoints lw 1.5 title label(i), \
     45 with lines dt 2 lw 2 lc rgb "black" title "MIL-F-9490D: 45°"
set ylabel "disk margin α, all channels at once"
set yrange [0:2.05]
plot for [i=1:words(files)] dir."/lag_".word(files, i).".dat" using 1:($6 == 1 ? $4 : 1/0) with linespoints lw 1.5 title label(i), \
     2 * tan(22.5 * pi / 180) with lines dt 2 lw 2 lc rgb "black" title "α for ±45° (disk)"
unset multiplot
