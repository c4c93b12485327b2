/*
 * The frequency grid of --w, --w-min, --w-max, --points and the response on
 * it, shared by kiwi bode, nyquist, sigma and their plots (cli.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define CLI_DEFAULT_POINTS 400u
#include "kiwi/grid.h"

/* The frequencies of --w, or NULL after printing the usage error. */
static double *cli_w_list(const char *list, size_t *count) {
  size_t n = 1;
  for (const char *c = list; *c; ++c) {
    n += *c == ',';
  }
  double *w = malloc(n * sizeof(double));
  if (w == NULL) {
    fputs("kiwi: out of memory\n", stderr);
    return NULL;
  }
  const char *at = list;
  for (size_t k = 0; k < n; ++k) {
    size_t length = strcspn(at, ",");
    const char *end = at + length;
    if (cli_decimal(at, length, &w[k]) != 0 || !isfinite(w[k]) || w[k] < 0.0) {
      fprintf(stderr,
              "kiwi: --w: entry %zu is not a frequency >= 0 in rad/s: '%.*s'\n",
              k + 1, (int)strcspn(at, ","), at);
      free(w);
      return NULL;
    }
    at = end + (*end == ',');
  }
  *count = n;
  return w;
}

int cli_w_grid(const kiwi_lti *sys, const cli_options *options, double **w,
               size_t *count, kiwi_error *err) {
  *w = NULL;
  *count = 0;
  if (options->w_list != NULL) {
    *w = cli_w_list(options->w_list, count);
    return *w == NULL ? KIWI_EARG : KIWI_OK; /* reported already */
  }
  double w_min = options->w_min, w_max = options->w_max;
  int status = KIWI_OK;
  if (!options->has_range) {
    status = kiwi_lti_frequency_range(sys, &w_min, &w_max, err);
  }
  size_t points = options->has_points ? options->points : CLI_DEFAULT_POINTS;
  double *grid = status == KIWI_OK ? malloc(points * sizeof(double)) : NULL;
  if (status == KIWI_OK && grid == NULL) {
    status =
        cli_error(err, KIWI_ENOMEM, "cannot allocate %zu frequencies", points);
  }
  if (status == KIWI_OK) {
    status = kiwi_grid_logspace(grid, points, w_min, w_max, err);
  }
  if (status != KIWI_OK) {
    free(grid);
    return status;
  }
  *w = grid;
  *count = points;
  return KIWI_OK;
}

int cli_respond(const kiwi_lti *sys, const cli_options *options,
                cli_response *r, kiwi_error *err) {
  memset(r, 0, sizeof *r);
  r->pairs = kiwi_lti_output_count(sys) * kiwi_lti_input_count(sys);
  int status = cli_w_grid(sys, options, &r->w, &r->count, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t size = r->pairs * r->count;
  r->re = malloc(4 * size * sizeof(double));
  if (r->re == NULL) {
    snprintf(err->message, sizeof err->message,
             "out of memory for %zu "
             "frequencies",
             r->count);
    return KIWI_ENOMEM;
  }
  r->im = r->re + size;
  r->mag = r->im + size;
  r->phase = r->mag + size;
  status = kiwi_lti_freqresp(sys, r->w, r->count, r->re, r->im, size, err);
  if (status == KIWI_OK) {
    status = kiwi_freqresp_bode(r->re, r->im, r->pairs, r->count, r->mag,
                                r->phase, size, err);
  }
  return status;
}
