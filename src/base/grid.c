/*
 * The sample grids (kiwi/grid.h): log-spaced frequencies, and the one rule
 * for output time grids: t_k = t0 + k dt up to the last sample not after
 * t_end, and t_end itself when it is a whole number of steps within
 * rounding.
 */
#include <float.h>
#include <math.h>

#include "base/error.h"
#include "kiwi/grid.h"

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

int kiwi_grid_logspace(double *w, size_t count, double w_min, double w_max,
                       kiwi_error *err) {
  if (w == NULL || count == 0) {
    return kiwi__fail(err, KIWI_EARG, "kiwi_grid_logspace: %s",
                      w == NULL ? "w is NULL" : "count is 0");
  }
  if (!(isfinite(w_min) && isfinite(w_max) && w_min > 0.0 && w_max >= w_min)) {
    return kiwi__fail(
        err, KIWI_EARG,
        "kiwi_grid_logspace: need 0 < w_min <= w_max, finite (got "
        "%g and %g rad/s)",
        w_min, w_max);
  }
  double a = log10(w_min), b = log10(w_max);
  for (size_t k = 0; k < count; ++k) {
    w[k] = count == 1
               ? w_min
               : pow(10.0, a + (b - a) * (double)k / (double)(count - 1));
  }
  w[0] = w_min;
  if (count > 1) {
    w[count - 1] = w_max;
  }
  return KIWI_OK;
}
