/**
 * @file
 * libkiwidrive: the sample grids every response, plot and simulation
 * uses: frequencies equally spaced on a log scale (rad/s), and the time
 * grid t0 + k dt (s) with its one rule for the last sample. Pure
 * arithmetic: no allocation, reentrant.
 */
#ifndef KIWI_GRID_H
#define KIWI_GRID_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** count frequencies from w_min to w_max (rad/s, 0 < w_min <= w_max),
 * equally spaced on a log scale; count >= 1 (count 1 gives w_min).
 * @param[out] w receives count frequencies, rad/s
 * @param count number of frequencies, >= 1
 * @param w_min lowest frequency, rad/s
 * @param w_max highest frequency, rad/s
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_grid_logspace(double *w, size_t count, double w_min,
                                   double w_max, kiwi_error *err);

/**
 * The time grid of every response and simulation command: the samples
 * t_k = t0 + k dt (k = 0, 1, ...) up to the last one not after t_end, and
 * t_end itself when (t_end - t0) / dt is a whole number within rounding (8
 * ulps): --t-end 0.0025 --dt 0.001 ends at 0.002, --t-end 0.3 --dt 0.1 at
 * 0.3. kiwi_grid_count gives the number of samples (0 for t_end < t0, a dt
 * <= 0, a non-finite argument or more than 1e15 samples); kiwi_grid_time
 * sample k (t0 + k dt; the last one t_end exactly when it is t_end to
 * rounding).
 * @param t0 first time, s
 * @param t_end last time, s
 * @param dt output step, s (> 0)
 * @return the number of samples (0 for t_end < t0, dt <= 0, a non-finite
 * argument or more than 1e15 samples)
 */
KIWI_EXPORT size_t kiwi_grid_count(double t0, double t_end, double dt);
/**
 * Sample k of the time grid of kiwi_grid_count, by the same rule.
 * @param t0 first time, s
 * @param t_end last time, s
 * @param dt output step, s (> 0)
 * @param k the sample (0-based)
 * @return sample k, s (t_end exactly for the last one when it falls on t_end)
 */
KIWI_EXPORT double kiwi_grid_time(double t0, double t_end, double dt, size_t k);

KIWI_END_DECLS

#endif /* KIWI_GRID_H */
