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
