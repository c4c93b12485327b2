/*
 * A track on its own clock (kiwi/run.h: a video's, as data/udea-kiwi's
 * traj_vid_N.csv): resampled at a run's times, and its clock offset and
 * the robot's starting heading found from the run's own odometry, without
 * the model.
 */
#include <math.h>
#include <stdlib.h>

#include "base/buffer.h"
#include "base/error.h"
#include "kiwi/run.h"

/* The track's time, x and y, malloc'd into *out (3 x rows: t, x, y),
 * checked: at least two rows, increasing times. */
static int kiwi__track(const kiwi_measurement *track,
                       const char *const names[2], double **out, size_t *count,
                       const char *who, kiwi_error *err) {
  static const char *const defaults[2] = KIWI_TRACK_NAMES;
  const char *const *n = names != NULL ? names : defaults;
  size_t rows = kiwi_measurement_row_count(track), index[2] = {0, 0};
  int status = KIWI_OK;
  for (int k = 0; status == KIWI_OK && k < 2; ++k) {
    status = kiwi_measurement_find(track, n[k], &index[k], err);
  }
  if (status == KIWI_OK && rows < 2) {
    status = kiwi__fail(err, KIWI_EARG,
                        "%s: the track has %zu rows: two or more", who, rows);
  }
  double *log = status == KIWI_OK ? malloc(3 * rows * sizeof(double)) : NULL;
  if (status == KIWI_OK && log == NULL) {
    status = kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  const double *t = kiwi_measurement_time(track);
  for (size_t i = 0; status == KIWI_OK && i < rows; ++i) {
    if (i > 0 && !(t[i] > t[i - 1])) {
      status = kiwi__fail(err, KIWI_EARG,
                          "%s: the track's times do not increase at row %zu "
                          "(%g s after %g s)",
                          who, i + 1, t[i], t[i - 1]);
    }
    log[i] = t[i];
    log[rows + i] = kiwi_measurement_values(track, index[0])[i];
    log[2 * rows + i] = kiwi_measurement_values(track, index[1])[i];
  }
  if (status != KIWI_OK) {
    free(log);
    log = NULL;
  }
  *out = log;
  *count = rows;
  return status;
}

/* The track (kiwi__track's) at the run's times t + offset into xy (rows
 * x 2; NaN outside its span); returns how many are inside. */
static size_t kiwi__track_at(const double *log, size_t count, double offset,
                             const double *t, size_t rows, double *xy) {
  size_t inside = 0, k = 0;
  for (size_t i = 0; i < rows; ++i) {
    double at = t[i] + offset;
    if (!(at >= log[0] && at <= log[count - 1])) {
      xy[2 * i] = xy[2 * i + 1] = (double)NAN;
      continue;
    }
    while (k + 2 < count && log[k + 1] < at) {
      ++k;
    }
    while (k > 0 && log[k] > at) { /* the run's times need not increase */
      --k;
    }
    double f = (at - log[k]) / (log[k + 1] - log[k]);
    for (size_t c = 0; c < 2; ++c) {
      const double *v = log + (c + 1) * count;
      xy[2 * i + c] = v[k] + f * (v[k + 1] - v[k]);
    }
    ++inside;
  }
  return inside;
}

int kiwi_run_track_resample(const kiwi_measurement *track,
                            const char *const names[2], double offset,
                            const double *t, size_t rows, double *xy,
                            size_t capacity, size_t *inside, kiwi_error *err) {
  const char *who = "kiwi_run_track_resample";
  KIWI__REQUIRE(track, who, err);
  if (KIWI__IS_SIZE_QUERY(xy, capacity)) {
    return kiwi__size_answer(2 * rows, 0, who, err);
  }
  KIWI__REQUIRE(t, who, err);
  int status =
      kiwi__check_buffer(xy, capacity, 2 * rows, "xy", "doubles", who, err);
  if (status == KIWI_OK && !isfinite(offset)) {
    status =
        kiwi__fail(err, KIWI_EARG, "%s: offset = %g s: finite", who, offset);
  }
  double *log = NULL;
  size_t count = 0;
  if (status == KIWI_OK) {
    status = kiwi__track(track, names, &log, &count, who, err);
  }
  if (status == KIWI_OK) {
    size_t n = kiwi__track_at(log, count, offset, t, rows, xy);
    if (inside != NULL) {
      *inside = n;
    }
  }
  free(log);
  return status;
}

/* The mean squared distance between the odometry `path` (from the origin,
 * rows x 3), started at the track's position at t[0] + offset and turned
 * about it by the least-squares heading (into *heading), and the track at
 * t + offset over the rows inside it (in *inside); `at` is scratch (rows
 * x 2). INFINITY when the track does not hold t[0] + offset. */
static double kiwi__offset_cost(const double *log, size_t count,
                                const double *path, const double *t,
                                size_t rows, double offset, double *at,
                                size_t *inside, double *heading) {
  *inside = kiwi__track_at(log, count, offset, t, rows, at);
  if (isnan(at[0])) {
    return (double)INFINITY;
  }
  double sc = 0.0, ss = 0.0; /* the rotation that best maps path to track */
  for (size_t i = 0; i < rows; ++i) {
    if (!isnan(at[2 * i])) {
      double px = path[3 * i], py = path[3 * i + 1];
      double vx = at[2 * i] - at[0], vy = at[2 * i + 1] - at[1];
      sc += px * vx + py * vy;
      ss += px * vy - py * vx;
    }
  }
  *heading = atan2(ss, sc);
  double c = cos(*heading), s = sin(*heading), sum = 0.0;
  for (size_t i = 0; i < rows; ++i) {
    if (!isnan(at[2 * i])) {
      double dx = at[0] + c * path[3 * i] - s * path[3 * i + 1] - at[2 * i];
      double dy = at[1] + s * path[3 * i] + c * path[3 * i + 1] - at[2 * i + 1];
      sum += dx * dx + dy * dy;
    }
  }
  return *inside > 0 ? sum / (double)*inside : (double)INFINITY;
}

/* The grid's best offset guess + k step: its k (|k| <= steps) and its
 * cost; INFINITY when no offset keeps half the rows inside. */
static long kiwi__offset_grid(const double *log, size_t count,
                              const double *path, const double *t, size_t rows,
                              double guess, double step, long steps, double *at,
                              double *best_cost) {
  long best = 0;
  *best_cost = (double)INFINITY;
  for (long k = -steps; k <= steps; ++k) {
    size_t inside = 0;
    double heading = 0.0;
    double cost =
        kiwi__offset_cost(log, count, path, t, rows, guess + (double)k * step,
                          at, &inside, &heading);
    if (2 * inside >= rows && cost < *best_cost) {
      *best_cost = cost;
      best = k;
    }
  }
  return best;
}

/* The parabola through the grid's best offset b (cost best_cost) and its
 * neighbours, kept when it is no worse: the offset, the heading there and
 * the RMS distance into the outputs (heading and rms may be NULL). */
static void kiwi__offset_refine(const double *log, size_t count,
                                const double *path, const double *t,
                                size_t rows, double b, double step,
                                double best_cost, double *at, double *offset,
                                double *heading, double *rms) {
  size_t in = 0;
  double h = 0.0;
  double c0 =
      kiwi__offset_cost(log, count, path, t, rows, b - step, at, &in, &h);
  double c2 =
      kiwi__offset_cost(log, count, path, t, rows, b + step, at, &in, &h);
  double curve = c0 - 2.0 * best_cost + c2, shift = 0.0;
  if (isfinite(c0) && isfinite(c2) && curve > 0.0) {
    shift = 0.5 * (c0 - c2) / curve; /* within +-1/2 a step */
  }
  double refined = b + shift * step;
  double cost =
      kiwi__offset_cost(log, count, path, t, rows, refined, at, &in, &h);
  if (!(cost <= best_cost)) { /* the grid's own best */
    refined = b;
    cost = kiwi__offset_cost(log, count, path, t, rows, b, at, &in, &h);
  }
  *offset = refined;
  if (heading != NULL) {
    *heading = h;
  }
  if (rms != NULL) {
    *rms = sqrt(cost);
  }
}

int kiwi_run_clock_offset(const kiwi_params *params,
                          const kiwi_measurement *run,
                          const kiwi_run_columns *columns,
                          const kiwi_measurement *track,
                          const char *const names[2], double guess,
                          double max_offset, double *offset, double *heading,
                          double *rms, kiwi_error *err) {
  const char *who = "kiwi_run_clock_offset";
  KIWI__REQUIRE(params, who, err);
  KIWI__REQUIRE(run, who, err);
  KIWI__REQUIRE(track, who, err);
  KIWI__REQUIRE(offset, who, err);
  if (!(max_offset > 0.0 && max_offset <= KIWI_RUN_MAX_SPAN) ||
      !(fabs(guess) <= KIWI_RUN_MAX_SPAN)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: guess = %g s, max_offset = %g s: max_offset > 0, "
                      "both at most %g s in size",
                      who, guess, max_offset, KIWI_RUN_MAX_SPAN);
  }
  size_t rows = kiwi_measurement_row_count(run), count = 0;
  double *work = malloc((5 * rows + 1) * sizeof(double)), *log = NULL;
  if (work == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  double *path = work, *at = work + 3 * rows;
  int status =
      kiwi_run_odometry(params, run, columns, NULL, path, 3 * rows, err);
  double travelled = 0.0;
  for (size_t i = 0; status == KIWI_OK && i < rows; ++i) {
    travelled = fmax(travelled, hypot(path[3 * i], path[3 * i + 1]));
  }
  if (status == KIWI_OK && travelled < 0.01) {
    status = kiwi__fail(err, KIWI_ENUMERIC,
                        "%s: the run's odometry moves %.3g m: too little to "
                        "match against the track",
                        who, travelled);
  }
  if (status == KIWI_OK) {
    status = kiwi__track(track, names, &log, &count, who, err);
  }
  const double *t = kiwi_measurement_time(run);
  const double step = 0.005; /* s */
  double best_cost = (double)INFINITY;
  long best =
      status == KIWI_OK
          ? kiwi__offset_grid(log, count, path, t, rows, guess, step,
                              (long)ceil(max_offset / step), at, &best_cost)
          : 0;
  if (status == KIWI_OK && !isfinite(best_cost)) {
    status = kiwi__fail(err, KIWI_EARG,
                        "%s: no offset within %g +- %g s puts half the run's "
                        "rows inside the track",
                        who, guess, max_offset);
  }
  if (status == KIWI_OK) {
    kiwi__offset_refine(log, count, path, t, rows, guess + (double)best * step,
                        step, best_cost, at, offset, heading, rms);
  }
  free(log);
  free(work);
  return status;
}
