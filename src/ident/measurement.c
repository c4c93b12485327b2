/*
 * Measured data (kiwi/measurement.h): a delimited text of header rows and
 * rows of numbers into times (s) and named columns.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "base/decimal.h"
#include "base/error.h"
#include "base/file_read.h"
#include "kiwi/measurement.h"

struct kiwi_measurement {
  size_t rows, columns;
  double *t;      /* rows, s */
  double *values; /* columns x rows, column-major */
  char **names, **units;
};

int kiwi_measurement_format_init(kiwi_measurement_format *format,
                                 unsigned version) {
  static const kiwi_measurement_format defaults = KIWI_MEASUREMENT_FORMAT_INIT;
  return kiwi__init_versioned(format, &defaults, sizeof defaults, version,
                              KIWI_MEASUREMENT_FORMAT_VERSION,
                              "kiwi_measurement_format",
                              "kiwi_measurement_format_init");
}

void kiwi_measurement_free(kiwi_measurement *m) {
  if (m == NULL) {
    return;
  }
  for (size_t k = 0; m->names != NULL && k < m->columns; ++k) {
    free(m->names[k]);
    free(m->units != NULL ? m->units[k] : NULL);
  }
  free(m->names);
  free(m->units);
  free(m->t);
  free(m->values);
  free(m);
}

/* A new measurement with room for rows x columns and its name arrays. */
static kiwi_measurement *kiwi__measurement_new(size_t rows, size_t columns) {
  kiwi_measurement *m = calloc(1, sizeof *m);
  if (m == NULL) {
    return NULL;
  }
  m->rows = rows;
  m->columns = columns;
  m->t = malloc((rows + 1) * sizeof(double));
  m->values = malloc((rows * columns + 1) * sizeof(double));
  m->names = calloc(columns + 1, sizeof(char *));
  m->units = calloc(columns + 1, sizeof(char *));
  if (m->t == NULL || m->values == NULL || m->names == NULL ||
      m->units == NULL) {
    kiwi_measurement_free(m);
    return NULL;
  }
  return m;
}

static char *kiwi__copy_text(const char *text, size_t length) {
  char *copy = malloc(length + 1);
  if (copy != NULL) {
    memcpy(copy, text, length);
    copy[length] = '\0';
  }
  return copy;
}

/* ---- the text: lines and fields ------------------------------------------ */

typedef struct kiwi__field {
  const char *at;
  size_t length;
} kiwi__field;

/* The fields of the line [at, at + length) split at `delimiter`, spaces
 * around each trimmed, into fields (at most `capacity`); with `trailing`,
 * the empty field after a final delimiter is dropped (the Robotino logs
 * end every row with one). Returns the count, or capacity + 1 when there
 * are more. */
static size_t kiwi__split(const char *at, size_t length, char delimiter,
                          int trailing, kiwi__field *fields, size_t capacity) {
  size_t count = 0, start = 0;
  for (size_t k = 0; k <= length; ++k) {
    if (k < length && at[k] != delimiter) {
      continue;
    }
    if (trailing && k == length && start == length && count > 0) {
      break; /* the final delimiter's empty field */
    }
    if (count == capacity) {
      return capacity + 1;
    }
    size_t a = start, b = k;
    while (a < b && (at[a] == ' ' || at[a] == '\t')) {
      ++a;
    }
    while (b > a && (at[b - 1] == ' ' || at[b - 1] == '\t')) {
      --b;
    }
    fields[count].at = at + a;
    fields[count].length = b - a;
    ++count;
    start = k + 1;
  }
  return count;
}

/* The next line from *at (without '\n' and a '\r' before it). */
static const char *kiwi__next_line(const char **at, const char *end,
                                   size_t *length) {
  const char *line = *at;
  const char *newline = memchr(line, '\n', (size_t)(end - line));
  const char *stop = newline != NULL ? newline : end;
  *at = newline != NULL ? newline + 1 : end;
  *length = (size_t)(stop - line);
  if (*length > 0 && line[*length - 1] == '\r') {
    --*length;
  }
  return line;
}

static int kiwi__field_is(const kiwi__field *f, const char *text) {
  return f->length == strlen(text) && memcmp(f->at, text, f->length) == 0;
}

/* ---- parsing ------------------------------------------------------------- */

typedef struct kiwi__layout {
  char delimiter;
  int trailing;      /* the name row ends with a delimiter: every row may */
  size_t columns;    /* fields a row, the time's included */
  size_t time;       /* the time's field */
  double scale;      /* s per time unit */
  int drop_repeated; /* a row of the previous row's time is dropped */
  kiwi__field *names, *units;
} kiwi__layout;

/* The time's seconds per unit from the format or the unit row. */
static int kiwi__check_time_unit(const kiwi_measurement_format *f,
                                 const kiwi__layout *l, const char *source,
                                 kiwi_error *err) {
  if (f->time_scale > 0.0 || l->units == NULL) {
    return 0;
  }
  const kiwi__field *u = &l->units[l->time];
  static const struct {
    const char *name;
    double scale;
  } known[4] = {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"", 1.0}};
  for (int k = 0; k < 4; ++k) {
    if (kiwi__field_is(u, known[k].name)) {
      return 0;
    }
  }
  return kiwi__fail(err, KIWI_EPARSE,
                    "%s:%zu: the time's unit '%.*s' is not s, ms or us: give "
                    "the format's time_scale",
                    source, f->unit_row, (int)(u->length < 32 ? u->length : 32),
                    u->at);
}

static double kiwi__scale_of(const kiwi_measurement_format *f,
                             const kiwi__layout *l) {
  if (f->time_scale > 0.0) {
    return f->time_scale;
  }
  if (l->units != NULL && kiwi__field_is(&l->units[l->time], "ms")) {
    return 1e-3;
  }
  if (l->units != NULL && kiwi__field_is(&l->units[l->time], "us")) {
    return 1e-6;
  }
  return 1.0;
}

/* The header rows into l: the names (distinct, the time's among them) and
 * the units. */
/* The name row's columns: each named, no name twice, and one of them the
 * time column (its index into l->time). */
static int kiwi__check_names(const kiwi_measurement_format *f, kiwi__layout *l,
                             size_t name_row, const char *source,
                             kiwi_error *err) {
  l->time = l->columns;
  for (size_t k = 0; k < l->columns; ++k) {
    if (l->names[k].length == 0) {
      return kiwi__fail(err, KIWI_EPARSE, "%s:%zu: column %zu has no name",
                        source, name_row, k + 1);
    }
    for (size_t j = 0; j < k; ++j) {
      if (l->names[j].length == l->names[k].length &&
          memcmp(l->names[j].at, l->names[k].at, l->names[k].length) == 0) {
        char shown[72];
        kiwi__quote(shown, sizeof shown, l->names[k].at, l->names[k].length);
        return kiwi__fail(err, KIWI_EPARSE,
                          "%s:%zu: two columns are named '%s'", source,
                          name_row, shown);
      }
    }
    if (kiwi__field_is(&l->names[k], f->time_column)) {
      l->time = k;
    }
  }
  if (l->time == l->columns) {
    char shown[72];
    kiwi__quote(shown, sizeof shown, f->time_column, strlen(f->time_column));
    return kiwi__fail(err, KIWI_EPARSE, "%s:%zu: no time column named '%s'",
                      source, name_row, shown);
  }
  return KIWI_OK;
}

static int kiwi__header(const kiwi_measurement_format *f, const char **at,
                        const char *end, kiwi__layout *l, const char *source,
                        kiwi_error *err) {
  size_t name_row = f->name_row != 0 ? f->name_row : f->header_rows;
  const size_t cap = KIWI_MEASUREMENT_MAX_COLUMNS + 1;
  const char *name_line = NULL, *unit_line = NULL;
  size_t name_length = 0, unit_length = 0;
  for (size_t row = 1; row <= f->header_rows; ++row) {
    if (*at >= end) {
      return kiwi__fail(err, KIWI_EPARSE,
                        "%s: %zu lines, fewer than the %zu header rows", source,
                        row - 1, f->header_rows);
    }
    size_t length = 0;
    const char *line = kiwi__next_line(at, end, &length);
    if (row == name_row) {
      name_line = line;
      name_length = length;
    } else if (row == f->unit_row) {
      unit_line = line;
      unit_length = length;
    }
  }
  l->delimiter = f->delimiter;
  if (l->delimiter == 0) {
    l->delimiter = memchr(name_line, ';', name_length)    ? ';'
                   : memchr(name_line, '\t', name_length) ? '\t'
                                                          : ',';
  }
  l->names = malloc(cap * sizeof(kiwi__field));
  l->units = unit_line != NULL ? malloc(cap * sizeof(kiwi__field)) : NULL;
  if (l->names == NULL || (unit_line != NULL && l->units == NULL)) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", source);
  }
  size_t end_at = name_length;
  while (end_at > 0 &&
         (name_line[end_at - 1] == ' ' ||
          (name_line[end_at - 1] == '\t' && l->delimiter != '\t'))) {
    --end_at;
  }
  l->trailing = end_at > 0 && name_line[end_at - 1] == l->delimiter;
  l->columns = kiwi__split(name_line, name_length, l->delimiter, l->trailing,
                           l->names, cap);
  size_t units = unit_line != NULL
                     ? kiwi__split(unit_line, unit_length, l->delimiter,
                                   l->trailing, l->units, cap)
                     : 0;
  if (l->names == NULL || l->columns < 2 || l->columns > cap - 1) {
    return kiwi__fail(err, KIWI_EPARSE,
                      "%s:%zu: the name row needs a time and 1 to %u columns",
                      source, name_row, KIWI_MEASUREMENT_MAX_COLUMNS - 1);
  }
  if (l->units != NULL && units != l->columns) {
    return kiwi__fail(err, KIWI_EPARSE, "%s:%zu: %zu units for %zu columns",
                      source, f->unit_row, units, l->columns);
  }
  int status = kiwi__check_names(f, l, name_row, source, err);
  if (status != KIWI_OK) {
    return status;
  }
  status = kiwi__check_time_unit(f, l, source, err);
  l->drop_repeated = f->version >= 2u && f->drop_repeated_times;
  l->scale = kiwi__scale_of(f, l);
  return status;
}

/* The names and units of the layout into m (the time left out). */
static int kiwi__name_columns(kiwi_measurement *m, const kiwi__layout *l) {
  for (size_t k = 0, c = 0; k < l->columns; ++k) {
    if (k == l->time) {
      continue;
    }
    m->names[c] = kiwi__copy_text(l->names[k].at, l->names[k].length);
    m->units[c] = l->units != NULL
                      ? kiwi__copy_text(l->units[k].at, l->units[k].length)
                      : kiwi__copy_text("", 0);
    if (m->names[c] == NULL || m->units[c] == NULL) {
      return -1;
    }
    ++c;
  }
  return 0;
}

/* The data rows into m (rows counted on the way; m has room for all). */
static int kiwi__data(kiwi_measurement *m, const kiwi__layout *l,
                      const char *at, const char *end, size_t line_number,
                      const char *source, kiwi_error *err) {
  kiwi__field *fields = malloc((l->columns + 1) * sizeof(kiwi__field));
  if (fields == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", source);
  }
  size_t rows = 0, capacity = m->rows;
  int status = KIWI_OK, repeated = 0;
  while (status == KIWI_OK && at < end) {
    size_t length = 0;
    const char *line = kiwi__next_line(&at, end, &length);
    ++line_number;
    if (length == 0) {
      continue; /* a blank line */
    }
    size_t count = kiwi__split(line, length, l->delimiter, l->trailing, fields,
                               l->columns);
    if (count != l->columns) {
      status = kiwi__fail(err, KIWI_EPARSE, "%s:%zu: %s fields for %zu columns",
                          source, line_number,
                          count > l->columns ? "more" : "fewer", l->columns);
      break;
    }
    for (size_t k = 0, c = 0; status == KIWI_OK && k < l->columns; ++k) {
      double v = 0.0;
      if (kiwi__parse_decimal(fields[k].at, fields[k].length, &v) != 0 ||
          !isfinite(v)) {
        status = kiwi__fail(
            err, KIWI_EPARSE, "%s:%zu: column '%.*s': '%.*s' is not a number",
            source, line_number, (int)(l->names[k].length % 64), l->names[k].at,
            (int)(fields[k].length % 64), fields[k].at);
      } else if (k == l->time) {
        m->t[rows] = v * l->scale;
        if (!isfinite(m->t[rows])) {
          status = kiwi__fail(err, KIWI_EPARSE,
                              "%s:%zu: time %.17g times the time_scale %g is "
                              "not a finite number of seconds",
                              source, line_number, v, l->scale);
        } else if (rows > 0 && l->drop_repeated &&
                   m->t[rows] == m->t[rows - 1]) {
          repeated = 1; /* the row is dropped: the next overwrites it */
        } else if (rows > 0 && !(m->t[rows] > m->t[rows - 1])) {
          status =
              kiwi__fail(err, KIWI_EPARSE,
                         "%s:%zu: time %.17g is not after the previous "
                         "row's %.17g",
                         source, line_number, v, m->t[rows - 1] / l->scale);
        }
      } else {
        m->values[c++ * capacity + rows] = v;
      }
    }
    rows += !repeated;
    repeated = 0;
  }
  free(fields);
  if (status == KIWI_OK && rows == 0) {
    status = kiwi__fail(err, KIWI_EPARSE, "%s: no data rows", source);
  }
  if (status == KIWI_OK && rows < capacity) { /* pack the columns */
    for (size_t c = 1; c < m->columns; ++c) {
      memmove(m->values + c * rows, m->values + c * capacity,
              rows * sizeof(double));
    }
  }
  m->rows = rows;
  return status;
}

int kiwi_measurement_parse(kiwi_measurement **out, const char *text,
                           size_t length, const char *source,
                           const kiwi_measurement_format *format,
                           kiwi_error *err) {
  const char *who = "kiwi_measurement_parse";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(text, who, err);
  kiwi_measurement_format defaults = KIWI_MEASUREMENT_FORMAT_INIT;
  const kiwi_measurement_format *f = format != NULL ? format : &defaults;
  int status = kiwi__check_version(f->version, KIWI_MEASUREMENT_FORMAT_VERSION,
                                   "kiwi_measurement_format", who, err);
  if (status != KIWI_OK) {
    return status;
  }
  const char *name = source != NULL ? source : "measurement";
  size_t name_row = f->name_row != 0 ? f->name_row : f->header_rows;
  if (f->header_rows == 0 || f->header_rows > 64 || name_row > f->header_rows ||
      f->unit_row > f->header_rows || f->unit_row == name_row ||
      f->time_column == NULL || f->time_column[0] == '\0' ||
      !(f->time_scale >= 0.0) || !isfinite(f->time_scale)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the format needs 1 to 64 header_rows, name_row and "
                      "unit_row (different) among them, a time_column and a "
                      "time_scale >= 0",
                      who);
  }
  kiwi__layout layout;
  memset(&layout, 0, sizeof layout);
  const char *at = text, *end = text + length;
  status = kiwi__header(f, &at, end, &layout, name, err);
  /* room for the data rows, not the lines: 2 M blank lines under one row
   * of 4,095 columns asked for 65 GB */
  size_t rows = 0;
  for (const char *c = at; status == KIWI_OK && c < end;) {
    size_t line_length = 0;
    (void)kiwi__next_line(&c, end, &line_length);
    rows += line_length > 0;
  }
  kiwi_measurement *m = NULL;
  if (status == KIWI_OK) {
    m = kiwi__measurement_new(rows > 0 ? rows : 1, layout.columns - 1);
    if (m == NULL || kiwi__name_columns(m, &layout) != 0) {
      status = kiwi__fail(err, KIWI_ENOMEM,
                          "%s: no memory for %zu rows of %zu columns", name,
                          rows, layout.columns);
    }
  }
  if (status == KIWI_OK) {
    status = kiwi__data(m, &layout, at, end, f->header_rows, name, err);
  }
  free(layout.names);
  free(layout.units);
  if (status != KIWI_OK) {
    kiwi_measurement_free(m);
    return status;
  }
  *out = m;
  return KIWI_OK;
}

int kiwi_measurement_load(kiwi_measurement **out, const char *path,
                          const kiwi_measurement_format *format,
                          kiwi_error *err) {
  const char *who = "kiwi_measurement_load";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(path, who, err);
  char *text = NULL;
  size_t length = 0;
  int status = kiwi__read_file(path, KIWI_MEASUREMENT_MAX_BYTES, "measurement",
                               &text, &length, err);
  if (status == KIWI_OK) {
    status = kiwi_measurement_parse(out, text, length, path, format, err);
  }
  free(text);
  return status;
}

int kiwi_measurement_create(kiwi_measurement **out, size_t rows, size_t columns,
                            const double *t, const double *values,
                            const char *const *names, const char *const *units,
                            kiwi_error *err) {
  const char *who = "kiwi_measurement_create";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(t, who, err);
  KIWI__REQUIRE(values, who, err);
  KIWI__REQUIRE(names, who, err);
  if (rows == 0 || columns == 0 || columns > KIWI_MEASUREMENT_MAX_COLUMNS) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: rows = %zu, columns = %zu: need at least one of "
                      "each (at most %u columns)",
                      who, rows, columns, KIWI_MEASUREMENT_MAX_COLUMNS);
  }
  for (size_t i = 0; i < rows; ++i) {
    if (!isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1]))) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: t[%zu] = %g: times must be finite and increase "
                        "strictly",
                        who, i, t[i]);
    }
  }
  if (rows > (SIZE_MAX / sizeof(double) - 1) / columns) {
    return kiwi__fail(err, KIWI_ENOMEM,
                      "%s: %zu rows of %zu columns: more "
                      "than memory can address",
                      who, rows, columns);
  }
  for (size_t k = 0; k < columns; ++k) { /* as kiwi_measurement_parse */
    for (size_t i = 0; i < rows; ++i) {
      if (!isfinite(values[k * rows + i])) {
        return kiwi__fail(err, KIWI_EARG,
                          "%s: values[%zu] (column %zu, row %zu) = %g: every "
                          "value must be finite",
                          who, k * rows + i, k + 1, i + 1,
                          values[k * rows + i]);
      }
    }
  }
  for (size_t k = 0; k < columns; ++k) {
    if (names[k] == NULL || names[k][0] == '\0') {
      return kiwi__fail(err, KIWI_EARG, "%s: names[%zu] is empty", who, k);
    }
    for (size_t j = 0; j < k; ++j) {
      if (strcmp(names[j], names[k]) == 0) {
        return kiwi__fail(err, KIWI_EARG, "%s: two columns are named '%s'", who,
                          names[k]);
      }
    }
  }
  kiwi_measurement *m = kiwi__measurement_new(rows, columns);
  int ok = m != NULL;
  for (size_t k = 0; ok && k < columns; ++k) {
    const char *unit = units != NULL && units[k] != NULL ? units[k] : "";
    m->names[k] = kiwi__copy_text(names[k], strlen(names[k]));
    m->units[k] = kiwi__copy_text(unit, strlen(unit));
    ok = m->names[k] != NULL && m->units[k] != NULL;
  }
  if (!ok) {
    kiwi_measurement_free(m);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  memcpy(m->t, t, rows * sizeof(double));
  memcpy(m->values, values, rows * columns * sizeof(double));
  *out = m;
  return KIWI_OK;
}

size_t kiwi_measurement_row_count(const kiwi_measurement *m) {
  return m != NULL ? m->rows : 0;
}

size_t kiwi_measurement_column_count(const kiwi_measurement *m) {
  return m != NULL ? m->columns : 0;
}

const double *kiwi_measurement_time(const kiwi_measurement *m) {
  return m != NULL ? m->t : NULL;
}

const double *kiwi_measurement_values(const kiwi_measurement *m, size_t k) {
  return m != NULL && k < m->columns ? m->values + k * m->rows : NULL;
}

const char *kiwi_measurement_name(const kiwi_measurement *m, size_t k) {
  return m != NULL && k < m->columns ? m->names[k] : NULL;
}

const char *kiwi_measurement_unit(const kiwi_measurement *m, size_t k) {
  return m != NULL && k < m->columns ? m->units[k] : NULL;
}

int kiwi_measurement_find(const kiwi_measurement *m, const char *name,
                          size_t *index, kiwi_error *err) {
  const char *who = "kiwi_measurement_find";
  KIWI__REQUIRE(m, who, err);
  KIWI__REQUIRE(name, who, err);
  KIWI__REQUIRE(index, who, err);
  for (size_t k = 0; k < m->columns; ++k) {
    if (strcmp(m->names[k], name) == 0) {
      *index = k;
      return KIWI_OK;
    }
  }
  return kiwi__fail(
      err, KIWI_EARG, "%s: no column named '%s' (the first are %s%s%s%s%s)",
      who, name, m->names[0], m->columns > 1 ? ", " : "",
      m->columns > 1 ? m->names[1] : "", m->columns > 2 ? ", " : "",
      m->columns > 2 ? m->names[2] : "");
}
