#!/usr/bin/env bash
# Makes params/udea-kiwi-fitted.csv from params/udea-kiwi.csv and the
# udea-kiwi runs of data/udea-kiwi (docs/validation.md, part 2), and
# prints the driving runs' errors against the video.
#   bash docs/validation/udea/make.sh [KIWI]   (default build/src/cli/kiwi)
# Every run's speeds are first cleaned of their single-row spikes (the
# CLI's default for these logs, --despike 3: the Hampel identifier).
# Stage 1, the wheels spinning free (@lifted=1): the back-EMF constant of
# each motor, fitted by the wheel angles (the speeds are too noisy), with
# the Coulomb friction free beside it (the data do not identify it: it is
# reported as such; Theta, which the data cannot see either, stays at its
# starting value, since a fit that frees it wanders to inertias so small
# that a simulation takes minutes). kt_i is then set to ke_i (SI: one
# constant; without currents the data set ke alone). Stage 2, rotation on
# the floor: the floor's rolling resistance crr (a load that vanishes when
# the robot is lifted) and the viscous loss B, tied over the wheels; R_r
# (the yaw inertia) was tried there too: it is not identified. Stage 3,
# the driving runs: crr and B by the wheel angles of exp1..exp6, after a
# two-fold cross-validation (fit exp1-3, judge exp4-6 against their video,
# and the other way round) that says how well the model predicts driving
# runs it has not seen.
set -euo pipefail
cd "$(dirname "$0")/../../.."
kiwi=${1:-build/src/cli/kiwi}
d=data/udea-kiwi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$kiwi" fit --data "$d/stage1_1.txt@lifted=1,$d/stage1_2.txt@lifted=1,$d/stage1_3.txt@lifted=1" \
  --params params/udea-kiwi.csv --free ke_1,ke_2,ke_3,Tc_1,Tc_2,Tc_3 \
  --speed-weight 0 --angle-weight 1 --current-weight 0 --starts 1 \
  --out "$work/stage1.csv"
# kt_i = ke_i; the floor's loss starts from crr 0.01 and B 0.002 N m s
awk -F, 'BEGIN { OFS = "," }
  /^ke_/ { ke[substr($1, 4)] = $2 }
  { lines[NR] = $0 }
  END {
    for (n = 1; n <= NR; ++n) {
      split(lines[n], f, ",")
      if (f[1] ~ /^kt_/) {
        i = substr(f[1], 4)
        print f[1], ke[i], "N*m/A", "torque constant (wheel " i "): ke_" i \
          "'"'"'s value (SI: kt = ke; without currents the data set ke alone)"
      } else if (f[1] == "crr") {
        print f[1], 0.01, f[3], "rolling resistance: wheel torque crr N_i r_i"
      } else if (f[1] ~ /^B_[123]$/) {
        print f[1], 0.002, f[3], "viscous loss at the wheel"
      } else {
        print lines[n]
      }
    }
  }' "$work/stage1.csv" > "$work/stage1b.csv"
"$kiwi" fit --data "$d/stage2_1.txt,$d/stage2_2.txt" --params "$work/stage1b.csv" \
  --free crr,B_* --speed-weight 0 --angle-weight 1 --current-weight 0 \
  --starts 1 --out "$work/stage2.csv" | sed -n '1,3p'
"$kiwi" fit --data "$d/stage2_1.txt,$d/stage2_2.txt" --params "$work/stage2.csv" \
  --free R_r --speed-weight 0 --angle-weight 1 --current-weight 0 \
  --starts 1 --out "$work/stage2r.csv" | sed -n '1,2p'  # R_r: reported only
stage3() { # the runs, the output
  "$kiwi" fit --data "$1" --params "$work/stage2.csv" --free crr,B_* \
    --speed-weight 0 --angle-weight 1 --current-weight 0 --starts 1 \
    --out "$2" > "$2.log"
  sed -n '1,4p' "$2.log"
}
judge() { # the parameters, the runs' numbers
  for n in "${@:2}"; do
    "$kiwi" validate --data "$d/exp$n.txt" --pose "$d/traj_vid_$n.csv" \
      --params "$1" --format json |
      sed -n 's/^  "\(angle_pooled\|speed_pooled\|pose_final_mm\|pose_rms_mm\|pose_offset_s\)": \(.*\),\{0,1\}$/\1 \2/p' |
      tr '\n' ' ' | sed "s/^/exp$n: /"
    echo
  done
}
box() { # the training runs, then the held-out ones: an order-1 black box
  "$kiwi" ident --data "$1" --order 1 --out "$work/box.json" > /dev/null
  for n in "${@:2}"; do
    "$kiwi" validate --data "$d/exp$n.txt" --system "$work/box.json" \
      --format json | sed -n 's/^  "angle_pooled": \(.*\)$/\1/p' |
      sed "s/^/exp$n: order-1 black box: angle_pooled /"
  done
}
echo "== fold 1: fitted on exp1-3, judged on exp4-6"
stage3 "$d/exp1.txt,$d/exp2.txt,$d/exp3.txt" "$work/fold1.csv"
judge "$work/fold1.csv" 4 5 6
box "$d/exp1.txt,$d/exp2.txt,$d/exp3.txt" 4 5 6
echo "== fold 2: fitted on exp4-6, judged on exp1-3"
stage3 "$d/exp4.txt,$d/exp5.txt,$d/exp6.txt" "$work/fold2.csv"
judge "$work/fold2.csv" 1 2 3
box "$d/exp4.txt,$d/exp5.txt,$d/exp6.txt" 1 2 3
echo "== the shipped file: fitted on exp1-6"
stage3 "$d/exp1.txt,$d/exp2.txt,$d/exp3.txt,$d/exp4.txt,$d/exp5.txt,$d/exp6.txt" \
  "$work/stage3.csv"
{
  echo "name,value,unit,description"
  echo "# The udea-kiwi robot (data/udea-kiwi, params/udea-kiwi.csv for its"
  echo "# geometry) fitted by docs/validation/udea/make.sh: stage 1 (wheels"
  echo "# free, every run's speeds cleaned of spikes by kiwi's --despike 3) sets"
  echo "# ke_i; stage 3 (the driving runs exp1-6) the floor's rolling resistance"
  echo "# crr and the viscous loss B (stage 2, rotation on the floor, only their"
  echo "# start); stage 3's standard errors are in the descriptions, stage 1's in"
  echo "# docs/validation.md part 2. V_supply is the battery's nominal 22.2 V (not"
  echo "# logged); R, L, Theta, m_r and R_r are starting values (not identified)."
  grep -v -e '^name,' -e '^#' "$work/stage3.csv"
} > params/udea-kiwi-fitted.csv
echo "wrote params/udea-kiwi-fitted.csv"
echo "== the shipped file on the runs it was fitted to"
judge params/udea-kiwi-fitted.csv 1 2 3 4 5 6
# The figure of part 2 (held-out runs, each against the fold that never
# saw it), when the Python package is built and matplotlib is there.
py=/usr/bin/python3
if PYTHONPATH=build/python $py -c 'import kiwidrive, matplotlib' 2> /dev/null; then
  PYTHONPATH=build/python MPLBACKEND=Agg $py docs/validation/udea/figures.py \
    "$kiwi" docs/figures/udea_angles.png "$d/exp4.txt:$work/fold1.csv" \
    "$d/exp6.txt:$work/fold1.csv" "$d/exp3.txt:$work/fold2.csv"
else
  echo "no figure: build the Python package (build/python) with matplotlib"
fi
