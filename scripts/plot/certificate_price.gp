# The price of the certificate (scripts/certificate-price): the guaranteed gamma of design =
# "min_gamma" (top) and the weight scale of design = "max_performance" (bottom) against the delay
# margin asked, controller.min_delay_margin. Infeasible requests (exit 4) are not drawn. Called with
# dir (the script's OUTDIR) and out.
set terminal pngcairo size 1000,900 font "DejaVu Sans,10" enhanced
set output out
set multiplot layout 2,1 title "What a delay margin costs the certificate (γ = 2, ρ = 1 unless designed; normalized problem)" font ",12"
set grid
set logscale x
set xlabel "controller.min_delay_margin (s): every loop-at-a-time delay margin at least this" noenhanced
set key outside right top box
files = "f16_mode1 f16_mode2 lynx_hover"
titles = "F-16_mode_1 F-16_mode_2 Lynx_hover"
label(i) = system("echo ".word(titles, i)." | tr _ ' '")
set ylabel "min_gamma: the least certified γ (ρ = 1)" noenhanced
set logscale y
set yrange [1:10]
plot for [i=1:words(files)] dir."/tradeoff_".word(files, i).".dat" using 1:($3 == 1 ? $2 : 1/0) with linespoints lw 1.5 title label(i)
set ylabel "max_performance: the largest weight scale s (γ = 2)" noenhanced
set autoscale y
plot for [i=1:words(files)] dir."/tradeoff_".word(files, i).".dat" using 1:($5 == 1 ? $4 : 1/0) with linespoints lw 1.5 title label(i)
unset multiplot
