# The F-16 mode-1 design (1.1 × bounds) flying a plant whose mass or inertia differs from its model:
# the empirical L2 gain (normalized, 60 s of Dryden turbulence) against the scale, from two
# `nlhinf sweep` runs (scripts/robustness-report). Called with dir (OUTDIR/plot) and out.
set terminal pngcairo size 1000,600 font "DejaVu Sans,10" enhanced
set output out
set title "Model error: the F-16 mode-1 design (1.1 × Eq. 30 bounds) on a plant with m_s or I_M scaled, 60 s of Dryden gusts" font ",11"
set grid
set xlabel "plant.mass\\_scale or plant.inertia\\_scale (true / model)"
set ylabel "empirical L_2 gain ||z||/||d|| (normalized)"
set key below box
set yrange [0:2.2]
plot dir."/error_mass_scale.dat" using 1:2 with linespoints lw 1.5 pt 5 title "mass m_s scaled", \
     dir."/error_inertia_scale.dat" using 1:2 with linespoints lw 1.5 pt 7 title "inertia I_M scaled", \
     2 with lines lw 1.5 lc rgb "black" title "γ = 2 (certified for the model)"
