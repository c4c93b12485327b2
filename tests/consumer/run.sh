#!/bin/sh
# Installs the build into a scratch prefix, then builds tests/consumer/main.c
# against it the two ways a user would: find_package(kiwi) with CMake, and
# CMake, the shared library alone, with SUNDIALS, PkgConfig (so LAPACK,
# BLAS) and Threads hidden: its package must not need them
cmake -S "$source" -B "$scratch/cmake-shared" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_C_COMPILER="$cc" -DKIWI_CONSUMER_SHARED_ONLY=ON \
      -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON \
      -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON \
      -DCMAKE_DISABLE_FIND_PACKAGE_Threads=ON >/dev/null
cmake --build "$scratch/cmake-shared" >/dev/null
LD_LIBRARY_PATH=$libdir "$scratch/cmake-shared/consumer_shared"

# pkg-config kiwi; shared and static each; and runs every program.
# Usage: run.sh BUILD_DIR CONSUMER_SOURCE_DIR SCRATCH_DIR C_COMPILER
set -eu
build=$1 source=$2 scratch=$3 cc=$4
rm -rf "$scratch"
prefix=$scratch/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
libdir=$(ls -d "$prefix"/lib*/pkgconfig | head -n 1 | xargs dirname)

# the tree holds what was promised
for f in include/kiwi.h include/kiwi/export.h include/kiwi/version.h \
         include/kiwi/params.h bin/kiwi; do
  test -e "$prefix/$f" || { echo "missing $f in the install"; exit 1; }
done
test -e "$libdir/libkiwidrive.a" && test -e "$libdir/libkiwidrive.so" \
  && test -e "$libdir/pkgconfig/kiwi.pc" && test -e "$libdir/cmake/kiwi/kiwiConfig.cmake" \
  || { echo "library, kiwi.pc or the CMake package is missing"; exit 1; }
"$prefix/bin/kiwi" model --format json >/dev/null

# CMake
cmake -S "$source" -B "$scratch/cmake" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_C_COMPILER="$cc" >/dev/null
cmake --build "$scratch/cmake" >/dev/null
LD_LIBRARY_PATH=$libdir "$scratch/cmake/consumer_shared"
"$scratch/cmake/consumer_static"

# pkg-config
export PKG_CONFIG_PATH=$libdir/pkgconfig
"$cc" -std=c11 -o "$scratch/pc_shared" "$source/main.c" $(pkg-config --cflags --libs kiwi)
LD_LIBRARY_PATH=$libdir "$scratch/pc_shared"
"$cc" -std=c11 -o "$scratch/pc_static" "$source/main.c" -DKIWI_STATIC_DEFINE \
      $(pkg-config --cflags kiwi) "$libdir/libkiwidrive.a" $(pkg-config --static --libs-only-l kiwi | sed 's/-lkiwidrive//')
"$scratch/pc_static"
echo "consumer: CMake (shared without the dependencies' packages too) and pkg-config, shared and static: OK"
