/*
 * Spikes out of measured columns (kiwi/measurement.h): the Hampel
 * identifier, each value against the median and the median absolute
 * deviation of its window, on a copy made through the public API.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/measurement.h"

int kiwi_hampel_options_init(kiwi_hampel_options *options, unsigned version) {
  static const kiwi_hampel_options defaults = KIWI_HAMPEL_OPTIONS_INIT;
  return kiwi__init_versioned(
      options, &defaults, sizeof defaults, version, KIWI_HAMPEL_OPTIONS_VERSION,
      "kiwi_hampel_options", "kiwi_hampel_options_init");
}

static int kiwi__compare_doubles(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The median of count values, sorted in place. */
static double kiwi__median(double *v, size_t count) {
  qsort(v, count, sizeof *v, kiwi__compare_doubles);
  return count % 2 ? v[count / 2] : 0.5 * (v[count / 2 - 1] + v[count / 2]);
}

/* One column, x (rows) into y; window has room for 2 h + 1 values. */
static size_t kiwi__hampel_column(const double *x, double *y, size_t rows,
                                  const kiwi_hampel_options *o,
                                  double *window) {
  size_t h = o->half_width, replaced = 0;
  for (size_t i = 0; i < rows; ++i) {
    size_t lo = i > h ? i - h : 0, hi = i + h < rows ? i + h + 1 : rows;
    size_t n = hi - lo;
    memcpy(window, x + lo, n * sizeof *window);
    double median = kiwi__median(window, n);
    for (size_t k = 0; k < n; ++k) {
      window[k] = fabs(window[k] - median);
    }
    double mad = kiwi__median(window, n);
    double limit = fmax(o->k * 1.4826 * mad, o->min_deviation);
    y[i] = x[i];
    if (fabs(x[i] - median) > limit) {
      y[i] = median;
      ++replaced;
    }
  }
  return replaced;
}

static int kiwi__hampel_check(const kiwi_hampel_options *o, const char *who,
                              kiwi_error *err) {
  int status = kiwi__check_version(o->version, KIWI_HAMPEL_OPTIONS_VERSION,
                                   "kiwi_hampel_options", who, err);
  if (status != KIWI_OK) {
    return status;
  }
  if (o->half_width < 1 || o->half_width > 100000) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: options->half_width = %zu: 1 to 100000 values on "
                      "each side",
                      who, o->half_width);
  }
  if (!(o->k > 0.0) || !isfinite(o->k)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: options->k = %g: a finite threshold > 0 (robust "
                      "standard deviations)",
                      who, o->k);
  }
  if (!(o->min_deviation >= 0.0) || !isfinite(o->min_deviation)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: options->min_deviation = %g: a finite departure "
                      ">= 0 in the column's unit",
                      who, o->min_deviation);
  }
  return KIWI_OK;
}

/* Every column of m into values (column-major), the named ones cleaned. */
static int kiwi__hampel_fill(const kiwi_measurement *m,
                             const char *const *columns, size_t count,
                             const kiwi_hampel_options *o, double *values,
                             size_t *replaced, const char *who,
                             kiwi_error *err) {
  size_t rows = kiwi_measurement_row_count(m);
  size_t cols = kiwi_measurement_column_count(m);
  for (size_t k = 0; k < cols; ++k) {
    memcpy(values + k * rows, kiwi_measurement_values(m, k),
           rows * sizeof *values);
  }
  double *window = malloc((2 * o->half_width + 1) * sizeof *window);
  if (window == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate the window", who);
  }
  int status = KIWI_OK;
  for (size_t c = 0; status == KIWI_OK && c < count; ++c) {
    size_t k = 0;
    if (columns[c] == NULL) {
      status = kiwi__fail(err, KIWI_EARG, "%s: columns[%zu] is NULL", who, c);
    } else {
      status = kiwi_measurement_find(m, columns[c], &k, err);
    }
    if (status == KIWI_OK) {
      *replaced += kiwi__hampel_column(kiwi_measurement_values(m, k),
                                       values + k * rows, rows, o, window);
    }
  }
  free(window);
  return status;
}

int kiwi_measurement_hampel(kiwi_measurement **out, const kiwi_measurement *m,
                            const char *const *columns, size_t count,
                            const kiwi_hampel_options *options,
                            size_t *replaced, kiwi_error *err) {
  const char *who = "kiwi_measurement_hampel";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(m, who, err);
  KIWI__REQUIRE(columns, who, err);
  if (count == 0) {
    return kiwi__fail(err, KIWI_EARG, "%s: count = 0: name a column", who);
  }
  kiwi_hampel_options defaults = KIWI_HAMPEL_OPTIONS_INIT;
  const kiwi_hampel_options *o = options != NULL ? options : &defaults;
  int status = kiwi__hampel_check(o, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t rows = kiwi_measurement_row_count(m);
  size_t cols = kiwi_measurement_column_count(m), total = 0;
  double *values = malloc((rows * cols + 1) * sizeof *values);
  const char **names = malloc((2 * cols + 1) * sizeof *names);
  if (values == NULL || names == NULL) {
    free(values);
    free(names);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate the copy", who);
  }
  for (size_t k = 0; k < cols; ++k) {
    names[k] = kiwi_measurement_name(m, k);
    names[cols + k] = kiwi_measurement_unit(m, k);
  }
  status = kiwi__hampel_fill(m, columns, count, o, values, &total, who, err);
  if (status == KIWI_OK) {
    status = kiwi_measurement_create(out, rows, cols, kiwi_measurement_time(m),
                                     values, names, names + cols, err);
  }
  if (status == KIWI_OK && replaced != NULL) {
    *replaced = total;
  }
  free(values);
  free(names);
  return status;
}
