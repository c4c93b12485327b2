/*
 * kiwi sweep's output file: opened without truncating until this run
 * holds its lock, and, with --resume, checked row by row against the
 * sweep before a byte is kept.
 *
 * Two runs on one file spliced their rows (31,329 lines for 30,001): a
 * regular file is locked (POSIX fcntl, whole file, exclusive) for the
 * whole run, and a second run is refused while the first holds it. A
 * file from another sweep with the same column names was resumed into:
 * each kept row must have the sweep's shape, its sample number, a status
 * name, numbers where numbers go, and the very parameters this sweep
 * draws for that sample (kiwi_sweep_draw: the draws are a function of the
 * specification, its seed and the sample, and %.17g reads back exactly);
 * and the last complete row computed without failure is computed again
 * and must give its metrics to 1e-9 (another parameter file or run data
 * with the same draws). No identity line is written into the file: the
 * CSV stays the one documented, which every CSV reader takes as it is.
 * /dev/null and pipes are written but not locked, synced or resumed.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

/* The longest row the check reads, bytes: 25 per value is %.17g's most. */
#define CLI_SWEEP_LINE_ROOM(columns) (64 + 32 * (columns))

/* Relative agreement of a recomputed metric with the file's. */
#define CLI_SWEEP_RECOMPUTE_TOL 1e-9

void cli_sweep_header(FILE *out, const kiwi_sweep *s) {
  fputs("sample,status", out);
  for (size_t k = 0; k < kiwi_sweep_column_count(s); ++k) {
    fprintf(out, ",%s", kiwi_sweep_column_name(s, k));
  }
  fputc('\n', out);
}

/* Whether `name` is what cli_sweep_format writes as a status. */
static int cli_sweep_status_name(const char *name, int *status) {
  if (strcmp(name, "ok") == 0) {
    *status = KIWI_OK;
    return 1;
  }
  for (int code = -1; code >= -10; --code) {
    if (strcmp(name, kiwi_status_name(code)) == 0) {
      *status = code;
      return 1;
    }
  }
  *status = KIWI_ENUMERIC;
  return strcmp(name, kiwi_status_name(-1000)) == 0; /* a caller's code */
}

/* A field as a number: empty is NaN (no value), else the whole field must
 * be a finite %.17g number. */
static int cli_sweep_number(const char *field, double *value) {
  if (*field == '\0') {
    *value = (double)NAN;
    return 1;
  }
  char *end = NULL;
  errno = 0;
  *value = strtod(field, &end);
  return end != field && *end == '\0' && errno == 0 && isfinite(*value);
}

/* Row `row` of the file (its text `line`, newline cut) against the sweep:
 * its values into values (column_count), its status into *status. */
static int cli_sweep_check_row(char *line, uint64_t row, const kiwi_sweep *s,
                               double *values, double *drawn, int *status,
                               const char *path, kiwi_error *err) {
  size_t columns = kiwi_sweep_column_count(s);
  size_t varied = kiwi_sweep_varied_count(s);
  char *fields[2] = {line, NULL};
  char *cursor = strchr(line, ',');
  if (cursor != NULL) {
    *cursor++ = '\0';
    fields[1] = cursor;
    cursor = strchr(cursor, ',');
  }
  if (cursor != NULL) {
    *cursor++ = '\0';
  }
  char expect[32];
  snprintf(expect, sizeof expect, "%llu", (unsigned long long)row);
  if (fields[1] == NULL || strcmp(fields[0], expect) != 0) {
    return cli_error(err, KIWI_EARG,
                     "--resume: %s: line %llu is not sample %llu: not "
                     "this sweep's file",
                     path, (unsigned long long)row + 2,
                     (unsigned long long)row);
  }
  if (!cli_sweep_status_name(fields[1], status)) {
    return cli_error(err, KIWI_EARG,
                     "--resume: %s: line %llu: status '%.40s' is "
                     "neither ok nor a status name",
                     path, (unsigned long long)row + 2, fields[1]);
  }
  size_t k = 0;
  for (; cursor != NULL && k < columns; ++k) {
    char *next = strchr(cursor, ',');
    if (next != NULL) {
      *next++ = '\0';
    }
    if (!cli_sweep_number(cursor, &values[k]) ||
        (k < varied && isnan(values[k])) ||
        (k >= varied && *status != KIWI_OK && !isnan(values[k]))) {
      return cli_error(err, KIWI_EARG,
                       "--resume: %s: line %llu, column %s: '%.40s' is "
                       "not what this sweep writes there",
                       path, (unsigned long long)row + 2,
                       kiwi_sweep_column_name(s, k), cursor);
    }
    cursor = next;
  }
  if (k != columns || cursor != NULL) {
    return cli_error(err, KIWI_EARG,
                     "--resume: %s: line %llu has %s than the %zu "
                     "values of this sweep's rows",
                     path, (unsigned long long)row + 2,
                     k != columns ? "fewer" : "more", columns);
  }
  int got = kiwi_sweep_draw(s, row, drawn, varied, err);
  for (size_t j = 0; got == KIWI_OK && j < varied; ++j) {
    if (values[j] != drawn[j]) {
      return cli_error(err, KIWI_EARG,
                       "--resume: %s: line %llu: %s is %.17g where this "
                       "sweep draws %.17g for sample %llu: the file comes "
                       "from another specification or seed; not "
                       "resuming into it",
                       path, (unsigned long long)row + 2,
                       kiwi_sweep_column_name(s, j), values[j], drawn[j],
                       (unsigned long long)row);
    }
  }
  return got;
}

/* Sample `row`, whose values the file gives, computed again: its metrics
 * must agree to CLI_SWEEP_RECOMPUTE_TOL. */
static int cli_sweep_recompute(const kiwi_sweep *s, uint64_t row,
                               const double *values, double *again,
                               const char *path, kiwi_error *err) {
  size_t columns = kiwi_sweep_column_count(s);
  int own = KIWI_OK;
  int status = kiwi_sweep_sample(s, row, again, columns, &own, err);
  for (size_t k = kiwi_sweep_varied_count(s); status == KIWI_OK && k < columns;
       ++k) {
    double a = values[k], b = again[k];
    int same = (isnan(a) && isnan(b)) ||
               fabs(a - b) <= CLI_SWEEP_RECOMPUTE_TOL *
                                  fmax(fmax(fabs(a), fabs(b)), 1e-300);
    if (own != KIWI_OK || !same) {
      return cli_error(err, KIWI_EARG,
                       "--resume: %s: sample %llu computed again gives "
                       "%s = %.17g where the file has %.17g: the file "
                       "comes from another parameter file, data or "
                       "library; not resuming into it",
                       path, (unsigned long long)row,
                       kiwi_sweep_column_name(s, k), b, a);
    }
  }
  return status;
}

/* The rows of `in` checked; the complete ones counted into *rows and the
 * bytes they take (with the header) into *keep, a partial last line left
 * out; 0 rows and bytes when not even the header is whole. */
static int cli_sweep_scan(FILE *in, const char *path, const kiwi_sweep *s,
                          uint64_t *rows, off_t *keep, kiwi_error *err) {
  *rows = 0;
  *keep = 0;
  char *header = NULL, *line = NULL;
  size_t header_room = 0, line_room = 0, columns = kiwi_sweep_column_count(s);
  FILE *expect = open_memstream(&header, &header_room);
  if (expect == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  cli_sweep_header(expect, s);
  fclose(expect);
  double *values = malloc((3 * columns + 1) * sizeof(double));
  int status = header != NULL && values != NULL
                   ? KIWI_OK
                   : cli_error(err, KIWI_ENOMEM, "out of memory");
  double *drawn = values + columns, *again = drawn + columns;
  uint64_t last_ok = UINT64_MAX;
  double *last = NULL; /* the last ok row's values, in `again` first */
  ssize_t length = 0;
  off_t at = 0;
  int first = 1;
  while (status == KIWI_OK && (length = getline(&line, &line_room, in)) > 0) {
    int whole = line[length - 1] == '\n';
    if (first) {
      first = 0;
      if (strncmp(line, header, (size_t)length) != 0 ||
          (whole && (size_t)length != strlen(header))) {
        status = cli_error(err, KIWI_EARG,
                           "--resume: %s: its header is not this "
                           "sweep's; not resuming into it",
                           path);
      } else if (whole) {
        *keep = at += length;
      }
      continue;
    }
    if (!whole) {
      break; /* a row cut by a kill: written again */
    }
    if ((size_t)length > CLI_SWEEP_LINE_ROOM(columns)) {
      status = cli_error(err, KIWI_EARG,
                         "--resume: %s: line %llu is longer than any "
                         "row of this sweep",
                         path, (unsigned long long)*rows + 2);
      break;
    }
    if (*rows >= kiwi_sweep_sample_count(s)) {
      status = cli_error(err, KIWI_EARG,
                         "--resume: %s: more rows than the sweep has", path);
      break;
    }
    line[length - 1] = '\0';
    int own = KIWI_OK;
    status =
        cli_sweep_check_row(line, *rows, s, values, drawn, &own, path, err);
    if (status == KIWI_OK && own == KIWI_OK) {
      last_ok = *rows;
      memcpy(again, values, columns * sizeof(double));
      last = again;
    }
    ++*rows;
    *keep = at += length;
  }
  if (status == KIWI_OK && ferror(in)) {
    status =
        cli_error(err, KIWI_EIO, "--resume: %s: %s", path, strerror(errno));
  }
  if (status == KIWI_OK && last != NULL) {
    memcpy(values, last, columns * sizeof(double));
    status = cli_sweep_recompute(s, last_ok, values, again, path, err);
  }
  free(line);
  free(header);
  free(values);
  return status;
}

/* Holds an exclusive lock on the whole of fd's file for this process, or
 * says that another run holds it. */
static int cli_sweep_lock(int fd, const char *path, kiwi_error *err) {
  struct flock lock;
  memset(&lock, 0, sizeof lock);
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET; /* l_start 0, l_len 0: the whole file */
  if (fcntl(fd, F_SETLK, &lock) == 0) {
    return KIWI_OK;
  }
  if (errno == EACCES || errno == EAGAIN) {
    return cli_error(err, KIWI_EARG,
                     "--out %s: another kiwi sweep is writing this file "
                     "(it holds its lock); wait for it, or write "
                     "elsewhere",
                     path);
  }
  return cli_error(err, CLI_EWRITE, "--out %s: cannot lock it: %s", path,
                   strerror(errno));
}

int cli_sweep_open_out(const char *path, int resume, const kiwi_sweep *s,
                       FILE **file, int *sync_fd, uint64_t *first,
                       kiwi_error *err) {
  *file = NULL;
  *sync_fd = -1;
  *first = 0;
  struct stat info;
  int exists = stat(path, &info) == 0;
  int regular = !exists || S_ISREG(info.st_mode);
  if (resume && !regular) {
    return cli_error(err, KIWI_EARG,
                     "--resume: %s is not a regular file: there is "
                     "nothing to resume from a pipe or a device",
                     path);
  }
  /* never O_TRUNC: another run's file is cut only after its lock is ours */
  int fd = open(path, regular ? O_RDWR | O_CREAT : O_WRONLY, 0666);
  if (fd < 0) {
    return cli_error(err, CLI_EWRITE, "--out %s: %s", path, strerror(errno));
  }
  int status =
      regular && (fstat(fd, &info) != 0 || !S_ISREG(info.st_mode))
          ? cli_error(err, KIWI_EARG, "--out %s changed under the run", path)
          : KIWI_OK;
  if (status == KIWI_OK && regular) {
    status = cli_sweep_lock(fd, path, err);
  }
  FILE *out = NULL;
  if (status == KIWI_OK) {
    out = fdopen(fd, regular ? "r+b" : "wb");
    status =
        out != NULL ? KIWI_OK : cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  off_t keep = 0;
  if (status == KIWI_OK && resume) {
    status = cli_sweep_scan(out, path, s, first, &keep, err);
  }
  if (status == KIWI_OK && regular &&
      (fflush(out) != 0 || ftruncate(fd, keep) != 0 ||
       fseeko(out, keep, SEEK_SET) != 0)) {
    status = cli_error(err, CLI_EWRITE, "--out %s: %s", path, strerror(errno));
  }
  if (status != KIWI_OK) {
    if (out != NULL) {
      fclose(out);
    } else {
      close(fd);
    }
    return status;
  }
  if (keep == 0) {
    *first = 0;
    cli_sweep_header(out, s);
  }
  *file = out;
  *sync_fd = regular ? fd : -1;
  return KIWI_OK;
}
