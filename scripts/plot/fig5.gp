# Fig. 5: the empirical L2 gain sqrt(int z'z / int d'd) (normalized, z = [h1; rho_u u]) against
# L_w for three designs; mean over the seeds, bars min..max. Top: the comparison redone
# consistently with the literal equations (paper_fig5.toml); bottom: the paper's printed requests
# (paper_fig5_printed.toml). Called by scripts/reproduce-paper with dir and out.
set terminal pngcairo size 1000,1150 font "DejaVu Sans,10" enhanced
set output out
set multiplot layout 2,1 title "Fig. 5: empirical L_2 gain against L_w, F-16, Dryden gust with σ_w from Eq. (55), 8 seeds × 120 s" font ",12"
set grid
# "(C_sigma_bar, C_omega_bar)" of a design, as the sweep printed them (columns 18, 19 of the .dat)
gains(f) = system("awk 'NR == 1 { printf \"(%.5g, %.5g)\", $18, $19 }' ".dir."/".f)
set xrange [0:2500]
set xlabel "turbulence scale length L_w (ft)"
set ylabel "L_2 gain ||z||/||d|| (normalized)"
set key below left Left reverse maxcols 1 box
set title "designs of Sec. VII.D redone with the literal Eq. (28): all three certified" font ",10"
set yrange [0.85:2.1]
plot dir."/fig5_bounds.dat"          using 1:9:10:11 with yerrorlines lw 1.5 pt 5 lc rgb "#1f77b4" title "matrix inequality, 1.1 × Eq. (30): ".gains("fig5_bounds.dat"), \
     dir."/fig5_min_energy.dat"      using 1:9:10:11 with yerrorlines lw 1.5 pt 7 lc rgb "#2ca02c" title "minimum energy, β = -0.00963: ".gains("fig5_min_energy.dat"), \
     dir."/fig5_max_convergence.dat" using 1:9:10:11 with yerrorlines lw 1.5 pt 9 lc rgb "#9467bd" title "maximum convergence, J = 3.7503: ".gains("fig5_max_convergence.dat"), \
     2 with lines lw 1.5 lc rgb "black" title "γ = 2 (the certified bound)", \
     0.925 with lines dt 2 lw 1.5 lc rgb "#d62728" title "paper: upper curve < 0.925"
set title "the paper's printed requests taken literally (log scale)" font ",10"
set logscale y
set yrange [0.5:60]
plot dir."/fig5_printed_given.dat"           using 1:9:10:11 with yerrorlines lw 1.5 pt 5 lc rgb "#d62728" title "printed gains ".gains("fig5_printed_given.dat").", uncertified", \
     dir."/fig5_printed_min_energy.dat"      using 1:9:10:11 with yerrorlines lw 1.5 pt 7 lc rgb "#2ca02c" title "minimum energy, β = -11.78: ".gains("fig5_printed_min_energy.dat"), \
     dir."/fig5_printed_max_convergence.dat" using 1:9:10:11 with yerrorlines lw 1.5 pt 9 lc rgb "#ff7f0e" title "maximum convergence, J = 0.0454: infeasible; best point ".gains("fig5_printed_max_convergence.dat").", uncertified", \
     2 with lines lw 1.5 lc rgb "black" title "γ = 2", \
     0.925 with lines dt 2 lw 1.5 lc rgb "#7f7f7f" title "paper: < 0.925"
unset multiplot
