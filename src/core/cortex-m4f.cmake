# CMake toolchain file: a Cortex-M4F (FPv4-SP, hard float ABI) with
# Debian's arm-none-eabi-gcc and newlib; static libraries only, since
# there is nothing to run a test program on.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(KIWI_CORTEX_M4F_FLAGS
  "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -O2 -ffunction-sections -fdata-sections")
set(CMAKE_C_FLAGS_INIT "${KIWI_CORTEX_M4F_FLAGS}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
