/*
 * Private: magnitude (dB) and phase (degrees, not unwrapped) of `count`
 * frequency-response points, four at a time with no libm call
 * (bode_points.c). mag_db and phase_deg may be re and im themselves.
 */
#ifndef KIWI_SRC_BODE_POINTS_H
#define KIWI_SRC_BODE_POINTS_H

#include <stddef.h>

/* mag_db[k] = 10 log10(re[k]^2 + im[k]^2) (20 log10 |.| when the square
 * would underflow or overflow, -inf for 0), phase_deg[k] = atan2(im[k],
 * re[k]) in degrees, in (-180, 180]. */
void kiwi__bode_points(const double *re, const double *im, size_t count,
                       double *mag_db, double *phase_deg);

#endif /* KIWI_SRC_BODE_POINTS_H */
