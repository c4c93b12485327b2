# The freestanding core (kiwi/core.h) on its own: a static library
# libkiwicore.a for firmware, built with nothing of the rest of
# libkiwidrive. For a Cortex-M4F with Debian's gcc-arm-none-eabi and
# libnewlib-arm-none-eabi:
#   cmake -S src/core -B build-m4 -DCMAKE_TOOLCHAIN_FILE=src/core/cortex-m4f.cmake
#   cmake --build build-m4
# -DKIWI_CORE_SINGLE=ON builds it in float (kiwi_core_real = float).
# libkiwidrive compiles the same sources into itself (the top-level
# CMakeLists.txt); this project is for targets without the library.
cmake_minimum_required(VERSION 3.16)
project(kiwi_core C)

option(KIWI_CORE_SINGLE "kiwi_core_real is float (single-precision FPUs)" OFF)

add_library(kiwicore STATIC
  core_kinematics.c
  core_law.c
  core_lti.c
  core_odometry.c)
target_include_directories(kiwicore
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../../include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
set_target_properties(kiwicore PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
# freestanding: no builtins assumed, no contraction into fused
# multiply-adds (so that a target with FMA gives the host's bits), every
# warning an error; -fstack-usage leaves each function's frame in a .su
# file beside its object
target_compile_options(kiwicore PRIVATE -ffreestanding -ffp-contract=off
  -fstack-usage -Wall -Wextra -Wpedantic -Werror -Wdouble-promotion
  -Wconversion -Wshadow)
if(KIWI_CORE_SINGLE)
  target_compile_definitions(kiwicore PUBLIC KIWI_CORE_SINGLE)
endif()
