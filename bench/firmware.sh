#!/usr/bin/env bash
# Figures for firmware engineers (docs/embedded.md): runs the firmware test
# (tests/firmware/run.sh: code size, stack, instructions on QEMU's
# mps2-an386) and times the same generated steps on the host.
#   bash bench/firmware.sh [BUILD_DIR]   (default build)
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$src/build}" && pwd)
work="$build/bench-firmware"
bash "$src/tests/firmware/run.sh" "$build/src/cli/kiwi" "$src" "$work" cc |
  sed -n '/^code size/,$p'
cc -std=c99 -O2 -ffp-contract=off -I"$work/gen" -o "$work/step_time" \
  "$src/bench/firmware_step_time.c" "$work"/gen/ld.c "$work"/gen/lf.c \
  "$work"/gen/pd.c "$work"/gen/pf.c
"$work/step_time"
