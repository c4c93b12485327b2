/*
 * `kiwi plot --kind sweep`: a metric of a kiwi sweep file as a heat map
 * over two of its columns (a grid of two varied parameters), the mean of
 * the samples at each grid point, the failed ones left out.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/open_regular.h"
#include "cli.h"

#define CLI_SWEEP_AXIS 1000 /* distinct values along an axis */

typedef struct cli_axis {
  double value[CLI_SWEEP_AXIS];
  size_t count;
} cli_axis;

/* The index of v on the axis, added (kept sorted) when new; -1 when full. */
static long cli_axis_index(cli_axis *a, double v, int add) {
  size_t k = 0;
  while (k < a->count && a->value[k] < v) {
    ++k;
  }
  if (k < a->count && a->value[k] == v) {
    return (long)k;
  }
  if (!add || a->count == CLI_SWEEP_AXIS) {
    return -1;
  }
  memmove(a->value + k + 1, a->value + k, (a->count - k) * sizeof(double));
  a->value[k] = v;
  ++a->count;
  return (long)k;
}

/* Field `want` (0-based) of a CSV line, NUL-terminated into field. */
static int cli_csv_field(const char *line, size_t want, char *field,
                         size_t room) {
  for (size_t k = 0; k < want; ++k) {
    line = strchr(line, ',');
    if (line == NULL) {
      return 0;
    }
    ++line;
  }
  size_t length = strcspn(line, ",\n\r");
  if (length >= room) {
    return 0;
  }
  memcpy(field, line, length);
  field[length] = '\0';
  return 1;
}

/* The columns named in "X,Y,Z" found in the header line. */
static int cli_sweep_columns(const char *header, const char *names,
                             size_t column[3], kiwi_error *err) {
  char want[3][64];
  const char *at = names;
  for (int k = 0; k < 3; ++k) {
    size_t length = strcspn(at, ",");
    if (length == 0 || length >= sizeof want[k] ||
        (k < 2 && at[length] != ',') || (k == 2 && at[length] != '\0')) {
      return cli_error(err, KIWI_EARG,
                       "--outputs X,Y,Z: three column names of the sweep "
                       "file (two axes and the value)");
    }
    memcpy(want[k], at, length);
    want[k][length] = '\0';
    at += length + 1;
  }
  for (int k = 0; k < 3; ++k) {
    char field[256];
    size_t c = 0;
    while (cli_csv_field(header, c, field, sizeof field) &&
           strcmp(field, want[k]) != 0) {
      ++c;
    }
    if (!cli_csv_field(header, c, field, sizeof field)) {
      return cli_error(err, KIWI_EARG,
                       "--outputs: the sweep file has no column '%s'", want[k]);
    }
    column[k] = c;
  }
  return KIWI_OK;
}

/* The mean of column z at each (x, y) of the file's rows that are ok. */
static int cli_sweep_grid(FILE *in, const size_t column[3], cli_axis *x,
                          cli_axis *y, double **sum, size_t **count,
                          kiwi_error *err) {
  char line[65536];
  long where = ftell(in);
  for (int pass = 0; pass < 2; ++pass) { /* the axes, then the values */
    if (pass == 1) {
      *sum = calloc(x->count * y->count + 1, sizeof(double));
      *count = calloc(x->count * y->count + 1, sizeof(size_t));
      if (*sum == NULL || *count == NULL) {
        return cli_error(err, KIWI_ENOMEM, "out of memory");
      }
      fseek(in, where, SEEK_SET);
    }
    while (fgets(line, sizeof line, in) != NULL) {
      char status[64], f[3][64];
      if (!cli_csv_field(line, 1, status, sizeof status) ||
          strcmp(status, "ok") != 0) {
        continue;
      }
      double v[3];
      int ok = 1;
      for (int k = 0; ok && k < 3; ++k) {
        char *end = NULL;
        ok = cli_csv_field(line, column[k], f[k], sizeof f[k]) &&
             f[k][0] != '\0';
        v[k] = ok ? strtod(f[k], &end) : 0.0;
        ok = ok && *end == '\0' && isfinite(v[k]);
      }
      if (!ok) {
        continue; /* no value here */
      }
      long i = cli_axis_index(x, v[0], pass == 0);
      long j = cli_axis_index(y, v[1], pass == 0);
      if (i < 0 || j < 0) {
        return cli_error(err, KIWI_EARG,
                         "--kind sweep: more than %d values along an "
                         "axis: not a grid",
                         CLI_SWEEP_AXIS);
      }
      if (pass == 1) {
        (*sum)[(size_t)i * y->count + (size_t)j] += v[2];
        ++(*count)[(size_t)i * y->count + (size_t)j];
      }
    }
  }
  if (x->count < 2 || y->count < 2) {
    return cli_error(err, KIWI_EARG,
                     "--kind sweep: the axes need two values each "
                     "among the ok rows (found %zu and %zu)",
                     x->count, y->count);
  }
  return KIWI_OK;
}

int cli_plot_sweep(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  if (options->input_path == NULL || options->outputs == NULL) {
    fputs("kiwi plot: --kind sweep needs --input SWEEP.csv and --outputs "
          "X,Y,Z\n",
          stderr);
    return KIWI_EXIT_USAGE;
  }
  int not_regular = 0; /* a FIFO must not hang the plot */
  FILE *in = kiwi__open_regular(options->input_path, &not_regular);
  int status = in != NULL    ? KIWI_OK
               : not_regular ? cli_error(&err, KIWI_EARG, "--input %s: %s",
                                         options->input_path, KIWI__NOT_REGULAR)
                             : cli_error(&err, KIWI_EIO, "--input %s: %s",
                                         options->input_path, strerror(errno));
  char header[65536];
  size_t column[3] = {0, 0, 0};
  if (status == KIWI_OK && fgets(header, sizeof header, in) == NULL) {
    status =
        cli_error(&err, KIWI_EARG, "--input %s: empty", options->input_path);
  }
  if (status == KIWI_OK) {
    status = cli_sweep_columns(header, options->outputs, column, &err);
  }
  cli_axis *axes = calloc(2, sizeof *axes);
  double *sum = NULL;
  size_t *count = NULL;
  if (status == KIWI_OK && axes == NULL) {
    status = cli_error(&err, KIWI_ENOMEM, "out of memory");
  }
  if (status == KIWI_OK) {
    status = cli_sweep_grid(in, column, &axes[0], &axes[1], &sum, &count, &err);
  }
  cli_gnuplot plot;
  FILE *gp = cli_plot_open(options, &status, &plot, &err);
  if (status == KIWI_OK) {
    char names[3][256];
    for (int k = 0; k < 3; ++k) {
      cli_csv_field(header, column[k], names[k], sizeof names[k]);
    }
    fputs("$grid << EOD\n", gp);
    for (size_t i = 0; i < axes[0].count; ++i) {
      for (size_t j = 0; j < axes[1].count; ++j) {
        size_t c = count[i * axes[1].count + j];
        if (c > 0) {
          fprintf(gp, "%.10g %.10g %.10g\n", axes[0].value[i], axes[1].value[j],
                  sum[i * axes[1].count + j] / (double)c);
        } else {
          fprintf(gp, "%.10g %.10g NaN\n", axes[0].value[i], axes[1].value[j]);
        }
      }
      fputc('\n', gp);
    }
    char labels[3][1024];
    for (int k = 0; k < 3; ++k) { /* every axis with its unit */
      const char *unit = kiwi_sweep_column_unit(names[k]);
      snprintf(labels[k], sizeof labels[k], "%s (%s)", names[k],
               unit == NULL ? "unit not known" : unit);
    }
    fprintf(gp,
            "EOD\nset view map\nset pm3d map corners2color c1\nset autoscale "
            "xfix\nset autoscale yfix\nset title '%s over %s and %s (mean of "
            "the samples at each point)'\nset xlabel '%s'\nset ylabel '%s'\n"
            "set cblabel '%s'\n%s\nsplot $grid using 1:2:3 with pm3d "
            "notitle\n",
            names[2], names[0], names[1], labels[0], labels[1], labels[2],
            CLI_GNUPLOT_VIRIDIS);
    status = cli_gnuplot_close(&plot, &err);
  }
  if (in != NULL) {
    fclose(in);
  }
  free(axes);
  free(sum);
  free(count);
  if (status == KIWI_OK) {
    cli_plot_wrote(options);
  }
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}
