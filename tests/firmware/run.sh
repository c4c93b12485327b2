#!/usr/bin/env bash
# The firmware test (docs/embedded.md): generates the Robotino's LQI law
# (clipped at 24 V) and its plant at 10 ms with kiwi codegen in double and
# float, builds fw_main.c for the host and, with the core cross-built by
# src/core's CMake project, for QEMU's mps2-an386 (Cortex-M4F), runs both
# and compares their output byte for byte (lines starting '#' are the
# target's own figures). Writes the figures for docs/embedded.md into
# WORK/figures.txt.
#   run.sh KIWI SOURCE_DIR WORK_DIR HOST_CC
set -euo pipefail
kiwi=$1 src=$2 work=$3 cc=$4
here="$src/tests/firmware"
params="$src/params/robotino.csv"
rm -rf "$work"
mkdir -p "$work/gen"
cd "$work"

for precision in double single; do
  flag="" p=d
  if [ $precision = single ]; then flag=--float p=f; fi
  "$kiwi" codegen --params "$params" --law plant --ts 0.01 --out gen \
    --prefix "p$p" $flag 2>/dev/null
  "$kiwi" codegen --params "$params" --law lqi --ts 0.01 --limit 24 \
    --out gen --prefix "l$p" $flag 2>/dev/null
done
# the geometry, to 17 digits
geometry() {
  "$kiwi" params --params "$params" --format json |
    sed -n "s/^ *\"$1\": {\"value\": \([^,]*\),.*/\1/p"
}
defs="-DFW_R=$(geometry r) -DFW_L=$(geometry l) -DFW_BETA=$(geometry beta)"
strict="-std=c99 -O2 -ffp-contract=off -Wall -Wextra -Wpedantic -Werror"
"$cc" $strict -Igen -o fw_bound "$here/fw_bound.c" gen/ld.c gen/pd.c -lm
bound=$(./fw_bound)
defs="$defs -DFW_FLOAT_BOUND=$bound"
includes="-Igen -I$src/include -I$src/src -I$here"
single="-DKIWI_FW_SINGLE -DKIWI_CORE_SINGLE"
core=$(ls "$src"/src/core/core_*.c)

# the host
"$cc" $strict $defs $includes -o host_double "$here/fw_main.c" \
  "$here/fw_io_host.c" $core gen/ld.c gen/pd.c -lm
"$cc" $strict $defs $single $includes -o host_single "$here/fw_main.c" \
  "$here/fw_io_host.c" $core gen/ld.c gen/pd.c gen/lf.c gen/pf.c -lm

# the target: the core by its own CMake project and toolchain file
m4="-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
for precision in double single; do
  option=OFF
  if [ $precision = single ]; then option=ON; fi
  cmake -S "$src/src/core" -B "core_$precision" \
    -DCMAKE_TOOLCHAIN_FILE="$src/src/core/cortex-m4f.cmake" \
    -DKIWI_CORE_SINGLE=$option >/dev/null
  cmake --build "core_$precision" >/dev/null
done
# freestanding: the core needs nothing but sin and cos of the C library
# (and the compiler's own soft-float helpers, __aeabi_*, for double)
for precision in double single; do
  archive="core_$precision/libkiwicore.a"
  arm-none-eabi-nm --defined-only "$archive" | awk 'NF == 3 {print $3}' |
    sort -u > defined_$precision
  extra=$(arm-none-eabi-nm -u "$archive" | awk 'NF == 2 {print $2}' |
    sort -u | comm -23 - defined_$precision |
    grep -v -E '^(sinf?|cosf?|__aeabi_[a-z0-9]+)$' || true)
  if [ -n "$extra" ]; then
    echo "FAILED: the $precision core needs more than sin and cos: $extra"
    exit 1
  fi
  echo "$precision core: needs only sin, cos and the compiler's helpers"
done
link="-nostartfiles -T $here/mps2_an386.ld --specs=nosys.specs -Wl,--gc-sections"
arm-none-eabi-gcc $m4 $strict -ffunction-sections -fdata-sections \
  -fstack-usage $defs $includes -o fw_double.elf "$here/fw_main.c" \
  "$here/fw_io_mps2.c" "$here/startup_mps2.c" gen/ld.c gen/pd.c \
  core_double/libkiwicore.a $link -lm
arm-none-eabi-gcc $m4 $strict -ffunction-sections -fdata-sections \
  $defs $single $includes -o fw_single.elf "$here/fw_main.c" \
  "$here/fw_io_mps2.c" "$here/startup_mps2.c" gen/ld.c gen/pd.c gen/lf.c \
  gen/pf.c core_single/libkiwicore.a $link -lm

# the figures: text, data and bss of each part (arm-none-eabi-size, -O2),
# and the frame of each step function (-fstack-usage)
mkdir -p objects
for source in gen/ld.c gen/lf.c gen/pd.c gen/pf.c; do
  arm-none-eabi-gcc $m4 $strict -ffunction-sections -fdata-sections \
    -fstack-usage -Igen -c "$source" -o "objects/$(basename "$source" .c).o"
done
{
  echo "code size (arm-none-eabi-size, Cortex-M4F, -O2):"
  arm-none-eabi-size objects/*.o core_double/CMakeFiles/kiwicore.dir/*.obj \
    core_single/CMakeFiles/kiwicore.dir/*.obj | sed "s|$work/||"
  echo "stack frames (-fstack-usage, bytes):"
  cat objects/*.su core_double/CMakeFiles/kiwicore.dir/*.su \
    core_single/CMakeFiles/kiwicore.dir/*.su |
    sed -e "s|^.*/||" -e 's/\t/ /g'
} > figures.txt

status=0
for precision in double single; do
  ./host_$precision > host_$precision.txt
  # -icount shift=0: one instruction a nanosecond of virtual time, which
  # SysTick counts (fw_io_mps2.c); not cycle-accurate
  rm -f qemu_$precision.txt
  timeout 900 qemu-system-arm -M mps2-an386 -nographic -monitor none \
    -serial none -chardev file,id=out,path=qemu_$precision.txt \
    -semihosting-config enable=on,target=native,chardev=out \
    -icount shift=0 -kernel fw_$precision.elf
  # every line but the target's figures ('#') and the pose ('~') byte for
  # byte; the pose within 1e-5 of its size (sin and cos of two C libraries)
  grep -v '^[#~]' host_$precision.txt > host_$precision.exact
  grep -v '^[#~]' qemu_$precision.txt > qemu_$precision.exact
  if cmp -s host_$precision.exact qemu_$precision.exact; then
    echo "$precision: the emulated Cortex-M4 prints the host's bytes"
  else
    echo "$precision: FAILED: the emulated Cortex-M4 and the host differ:"
    diff host_$precision.exact qemu_$precision.exact | head -20
    status=1
  fi
  if paste -d ' ' <(grep '^~' host_$precision.txt) \
      <(grep '^~' qemu_$precision.txt) | awk '
      { for (i = 3; i <= 5; ++i) { a = $i; b = $(i + 5); d = a - b;
          if (d < 0) d = -d; s = (b < 0 ? -b : b); if (s < 1) s = 1;
          if (d > 1e-5 * s || $2 != $7) bad = 1 } ++n }
      END { exit (bad || n != 10) }'; then
    echo "$precision: the pose agrees within 1e-5"
  else
    echo "$precision: FAILED: the pose differs by more than 1e-5"
    status=1
  fi
  grep -q '^result: passed' qemu_$precision.txt || status=1
  cat qemu_$precision.txt
  grep '^#' qemu_$precision.txt | sed "s/^# /$precision: /" >> figures.txt
done
cat figures.txt
exit $status
