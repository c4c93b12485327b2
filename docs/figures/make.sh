#!/bin/sh
# Regenerates the pictures in docs/figures/ from the built-in Ethon with
# `kiwi plot` (needs gnuplot; Debian: gnuplot-nox). Run from the repository
# root after building:   sh docs/figures/make.sh [path/to/kiwi]
set -eu
kiwi=${1:-./build/src/cli/kiwi}
out=docs/figures
# the paper's figure 11: motor currents after a 1 V step on motor 1
"$kiwi" plot --kind step --inputs u_1 --outputs i_1,i_2,i_3 --t-end 0.2 \
  --output $out/fig11_currents_step.png
# figure 12: wheel speeds after a 1 V step on motor 1
"$kiwi" plot --kind step --inputs u_1 --outputs dphi_1,dphi_2,dphi_3 \
  --t-end 0.2 --output $out/fig12_wheel_speeds_step.png
# figure 13: wheel speeds after an impulse on motor 1
"$kiwi" plot --kind impulse --inputs u_1 --outputs dphi_1,dphi_2,dphi_3 \
  --t-end 0.2 --output $out/fig13_wheel_speeds_impulse.png
# figure 14: body velocities after a step on each motor
"$kiwi" plot --kind step --outputs v_xi,v_eta,omega --t-end 0.2 \
  --output $out/fig14_body_velocities_step.png
# the pole-zero map
"$kiwi" plot --kind pzmap --output $out/pzmap.png
# Bode and Nyquist diagrams of motor 1 on its own wheel and on wheel 2
"$kiwi" plot --kind bode --inputs u_1 --outputs dphi_1,dphi_2 \
  --output $out/bode_wheels.png
"$kiwi" plot --kind nyquist --inputs u_1 --outputs dphi_1,dphi_2 \
  --output $out/nyquist_wheels.png
# the path in the plane of the extended model, driven by docs/figures/drive.csv
"$kiwi" plot --kind path --input $out/drive.csv --t-end 8 --dt 0.01 \
  --output $out/path.png
# the shipped layouts seen from above (docs/model.md section 9)
for robot in youbot-base omni4-x kiwi-unequal robotino4; do
  "$kiwi" plot --kind layout --params params/$robot.csv \
    --output $out/layout_$robot.png
done
# examples/body_tracking.c: the Robotino's body velocities under the PI, LQI
# and LQG laws at 1 kHz (24 V, friction, quantised wheel speeds)
examples=$(dirname "$kiwi")/../../examples
"$examples/example_body_tracking" $out/body_tracking.csv > /dev/null
gnuplot <<GP
set terminal pngcairo size 960,900 noenhanced font 'DejaVu Sans,11'
set output '$out/body_tracking.png'
set datafile separator ','
set grid
set key outside right top
set multiplot layout 4,1 title 'Robotino 2 body-velocity tracking at 1 kHz (examples/body_tracking.c)'
set ylabel 'v_xi (m/s)'
plot '$out/body_tracking.csv' using 1:2 with lines lw 3 lc rgb '#bbbbbb' title 'reference', \
  '' using 1:5 with lines lw 2 lc rgb '#009e73' title 'PI', \
  '' using 1:9 with lines lw 2 lc rgb '#56b4e9' title 'LQI', \
  '' using 1:13 with lines lw 2 dt 2 lc rgb '#e69f00' title 'LQG'
set ylabel 'v_eta (m/s)'
plot '$out/body_tracking.csv' using 1:3 with lines lw 3 lc rgb '#bbbbbb' title 'reference', \
  '' using 1:6 with lines lw 2 lc rgb '#009e73' title 'PI', \
  '' using 1:10 with lines lw 2 lc rgb '#56b4e9' title 'LQI', \
  '' using 1:14 with lines lw 2 dt 2 lc rgb '#e69f00' title 'LQG'
set ylabel 'omega (rad/s)'
plot '$out/body_tracking.csv' using 1:4 with lines lw 3 lc rgb '#bbbbbb' title 'reference', \
  '' using 1:7 with lines lw 2 lc rgb '#009e73' title 'PI', \
  '' using 1:11 with lines lw 2 lc rgb '#56b4e9' title 'LQI', \
  '' using 1:15 with lines lw 2 dt 2 lc rgb '#e69f00' title 'LQG'
set ylabel 'u_1 (V)'
set xlabel 't (s)'
plot '$out/body_tracking.csv' using 1:12 with lines lw 1 lc rgb '#56b4e9' title 'LQI', \
  '' using 1:8 with lines lw 2 lc rgb '#009e73' title 'PI', \
  '' using 1:16 with lines lw 2 lc rgb '#e69f00' title 'LQG'
unset multiplot
GP
rm -f $out/body_tracking.csv
