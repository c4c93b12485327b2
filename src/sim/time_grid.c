/*
 * The one rule for output grids (kiwi/simulate.h): t_k = t0 + k dt up to
 * the last sample not after t_end, and t_end itself when it is a whole
 * number of steps within rounding.
 */
#include <float.h>
#include <math.h>

#include "kiwi/simulate.h"

/* Rounding of the quotient (t_end - t0) / dt: a few ulps of it (the
 * subtraction, the division, and the decimal inputs each round once). */
#define KIWI__GRID_SLACK (8.0 * DBL_EPSILON)

/* Above this many samples the arithmetic of k dt no longer separates
 * neighbours reliably; such a grid is refused (count 0). */
#define KIWI__GRID_MAX 1e15

size_t kiwi_grid_count(double t0, double t_end, double dt) {
  if (!(isfinite(t0) && isfinite(t_end) && isfinite(dt)) || !(dt > 0.0) ||
      t_end < t0) {
    return 0;
  }
  double q = (t_end - t0) / dt;
  if (!(q < KIWI__GRID_MAX)) {
    return 0;
  }
  double whole = floor(q);
  if (whole + 1.0 - q <= KIWI__GRID_SLACK * fmax(1.0, q)) {
    whole += 1.0; /* t_end is that sample, to rounding */
  }
  return (size_t)whole + 1;
}

double kiwi_grid_time(double t0, double t_end, double dt, size_t k) {
  size_t count = kiwi_grid_count(t0, t_end, dt);
  double t = t0 + (double)k * dt;
  if (count > 0 && k + 1 == count &&
      fabs(t - t_end) <= KIWI__GRID_SLACK * fmax(fabs(t), fabs(t_end)) +
                             KIWI__GRID_SLACK * dt) {
    return t_end;
  }
  return t;
}
