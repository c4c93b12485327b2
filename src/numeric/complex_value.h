/*
 * Private: a complex number from its parts. C11's CMPLX is missing under
 * Clang with glibc (glibc defines it for GCC only), and re + im * I turns
 * an infinite part into NaN; C11 lays a double complex out as double[2]
 * (6.2.5p13), so the parts are written there.
 */
#ifndef KIWI_SRC_NUMERIC_COMPLEX_VALUE_H
#define KIWI_SRC_NUMERIC_COMPLEX_VALUE_H

#include <complex.h>
#include <string.h>

static inline double complex kiwi__complex(double re, double im) {
  double parts[2] = {re, im};
  double complex z;
  memcpy(&z, parts, sizeof z);
  return z;
}

#endif /* KIWI_SRC_NUMERIC_COMPLEX_VALUE_H */
