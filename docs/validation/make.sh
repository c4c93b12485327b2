#!/bin/sh
# Regenerates the shipped Robotino 2 fits and every number and figure of
# docs/validation.md and the README's validation section, from the shared
# runs in data/robotino2/ alone. Run from the repository root after
# building (about 1.5 hours on 2 cores, most of it the cross-validation
# and the fit on all runs):
#   sh docs/validation/make.sh [path/to/kiwi] [first step, 1 to 6]
# Writes params/robotino2-{gray,green}-fitted.csv (and robotino2-fitted.csv,
# the gray one), the raw results in docs/validation/*.json and the figures
# in docs/figures/; then prints the tables (docs/validation/tables.py).
set -eu
kiwi=${1:-./build/src/cli/kiwi}
from=${2:-1}
out=docs/validation
runs=data/robotino2/driving
gray="$runs/gray_*.csv@group=gray"
green="$runs/green_*.csv@group=green"
# the robot's loop and its drivetrain shared, the floor's terms per surface
free=kp_speed,ki_speed,kff_speed,v_deadband,Tc_*,x_com,y_com,v_roller,t_dead
surface=crr@gray,crr@green,mu_roller@gray,mu_roller@green
common="--starts 1 --current-weight 0.5"
# every third direction of a surface (its runs exp00, exp03, ..): a third
# of the runs, for the fits that need only a surface's character (the
# slip, the one-surface fit of step 5)
third() {
  list=""
  for f in "$runs/$1"_exp*.csv; do
    n=${f##*_exp}
    n=${n%.csv}
    n=$(expr "$n" + 0 || :) # expr exits 1 when the value is 0
    if [ $((n % 3)) -eq 0 ]; then list="$list${list:+,}$f"; fi
  done
  echo "$list"
}

# 1. the logs' own timing
if [ "$from" -le 1 ]; then
  "$kiwi" timing --data "$runs/*.csv" --format json > $out/timing.json
fi

# 2. generalisation: 5 folds of directions, the black box beside
if [ "$from" -le 2 ]; then
  "$kiwi" crossval --params params/robotino2-start.csv --data "$gray,$green" \
    --free "$free,$surface" --folds 5 --black-box 1 $common --format json \
    > $out/crossval.json
fi

# 3. the shipped files: one fit on all 384 runs, then the camera's slip per
# surface on top of each file, fitted on the path of a third of its runs
# (the speeds do not depend on it)
if [ "$from" -le 3 ]; then
  "$kiwi" fit --params params/robotino2-start.csv --data "$gray,$green" \
    --free "$free,$surface" $common --format json \
    --out 'params/robotino2-{group}-fitted.csv' > $out/fit.json
  for s in gray green; do
    "$kiwi" fit --params params/robotino2-$s-fitted.csv --data "$(third $s)" \
      --free slip_xi,slip_eta,slip_omega --pose-weight 1 --current-weight 0 \
      --starts 1 --format json --out params/robotino2-$s-fitted.csv \
      > $out/slip_$s.json
  done
  cp params/robotino2-gray-fitted.csv params/robotino2-fitted.csv
fi

# 4. the black box trained on all of them, and both on all runs
if [ "$from" -le 4 ]; then
  "$kiwi" ident --data "$gray,$green" --order 1 --out $out/black_box.json \
    --format json > /dev/null
  for s in gray green; do
    "$kiwi" validate --params params/robotino2-$s-fitted.csv \
      --data "$runs/${s}_*.csv" --format json > $out/validate_$s.json
  done
fi

# 5. a new floor from one run: a fit on a third of one surface's runs
# alone, then only the surface terms refitted on one run of the other
# surface (four runs tried, one of each speed and a fourth at 0.2 m/s),
# each predicting all runs of that surface
if [ "$from" -le 5 ]; then
  for pair in gray:green green:gray; do
    src=${pair%%:*} dst=${pair##*:}
    "$kiwi" fit --params params/robotino2-start.csv --data "$(third $src)" \
      --free "$free,crr,mu_roller" $common --format json \
      --out $out/only_$src.csv > $out/only_$src.json
    "$kiwi" validate --params $out/only_$src.csv --data "$runs/${dst}_*.csv" \
      --format json > $out/unchanged_${src}_on_$dst.json
    for n in 02 74 146 92; do
      one="$runs/${dst}_exp$n.csv"
      [ -f "$one" ] || continue
      "$kiwi" fit --params $out/only_$src.csv --data "$one" \
        --free crr,mu_roller --starts 1 --current-weight 0.5 \
        --out $out/oneshot.csv > /dev/null
      "$kiwi" validate --params $out/oneshot.csv --data "$runs/${dst}_*.csv" \
        --format json > $out/oneshot_${src}_to_${dst}_$n.json
    done
    rm -f $out/oneshot.csv
  done
fi

# 6. figures
"$kiwi" plot --kind validate --data "$runs/gray_exp18.csv" \
  --params params/robotino2-gray-fitted.csv --output docs/figures/validate_driving_slow.png
"$kiwi" plot --kind validate --data "$runs/green_exp162.csv" \
  --params params/robotino2-green-fitted.csv --output docs/figures/validate_driving_fast.png
"$kiwi" plot --kind slip --data "$runs/gray_exp*.csv" \
  --output docs/figures/slip_directions.png
python3 $out/figure.py $out docs/figures/crossval_directions.png
python3 $out/tables.py $out
