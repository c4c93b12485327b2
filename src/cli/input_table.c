/*
 * Reading an input table for `kiwi sim`: CSV with a header row
 *     t,u_1,u_2,u_3
 * then one row per sample time. Blank lines and lines starting with '#'
 * are skipped; CR-LF line ends are accepted. Every refusal names the file
 * and the line, so that a user can go straight to it, and quotes what it
 * refuses with its control bytes escaped. A table is a regular file or
 * standard input ("-"), of at most CLI_TABLE_MAX_ROWS rows of at most
 * CLI_TABLE_MAX_LINE bytes; reading is linear in its size.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "base/open_regular.h"

/* A growing buffer of doubles. */
typedef struct cli_doubles {
  double *data;
  size_t size, capacity;
} cli_doubles;

static int cli_push(cli_doubles *v, double value) {
  if (v->size == v->capacity) {
    size_t capacity = v->capacity == 0 ? 64 : 2 * v->capacity;
    double *data = realloc(v->data, capacity * sizeof(double));
    if (data == NULL) {
      return -1;
    }
    v->data = data;
    v->capacity = capacity;
  }
  v->data[v->size++] = value;
  return 0;
}

static size_t cli_count_fields(const char *line) {
  size_t fields = 1;
  for (; *line != '\0'; ++line) {
    fields += *line == ',';
  }
  return fields;
}

static int cli_blank(const char *line) {
  line += strspn(line, " \t");
  return *line == '\0' || *line == '#';
}

/* Strips blanks around a field in place; returns its start. */
static char *cli_trim(char *field) {
  field += strspn(field, " \t");
  size_t length = strlen(field);
  while (length > 0 &&
         (field[length - 1] == ' ' || field[length - 1] == '\t')) {
    field[--length] = '\0';
  }
  return field;
}

/* Parses one data row into times/values; returns 0 or prints why not. */
static int cli_table_row(const char *path, long number, char *line,
                         size_t columns, cli_doubles *times,
                         cli_doubles *values, long *previous_line) {
  size_t fields = cli_count_fields(line);
  if (fields != columns) {
    fprintf(stderr,
            "kiwi: %s:%ld: expected %zu columns (t and %zu inputs), got %zu\n",
            path, number, columns, columns - 1, fields);
    return KIWI_EXIT_USAGE;
  }
  char *field = line;
  for (size_t column = 0; column < columns; ++column) {
    char *comma = strchr(field, ',');
    if (comma != NULL) {
      *comma = '\0';
    }
    char *text = cli_trim(field);
    double value = 0.0;
    if (cli_number(text, &value) != 0) {
      char quoted[64];
      fprintf(stderr, "kiwi: %s:%ld: column %zu: not a finite number: %s\n",
              path, number, column + 1,
              cli_quote(quoted, sizeof quoted, text, strlen(text)));
      return KIWI_EXIT_USAGE;
    }
    if (column == 0 && times->size > 0 &&
        !(value > times->data[times->size - 1])) {
      fprintf(stderr,
              "kiwi: %s:%ld: times must increase: t = %.10g s is not after "
              "t = %.10g s on line %ld\n",
              path, number, value, times->data[times->size - 1],
              *previous_line);
      return KIWI_EXIT_USAGE;
    }
    if (cli_push(column == 0 ? times : values, value) != 0) {
      fprintf(stderr, "kiwi: %s:%ld: out of memory\n", path, number);
      return KIWI_EXIT_NUMERIC;
    }
    field = comma != NULL ? comma + 1 : field + strlen(field);
  }
  *previous_line = number;
  return KIWI_EXIT_OK;
}

static int cli_table_header(const char *path, long number, char *line,
                            size_t columns) {
  size_t fields = cli_count_fields(line);
  char *comma = strchr(line, ',');
  if (comma != NULL) {
    *comma = '\0';
  }
  const char *first = cli_trim(line);
  if (strcmp(first, "t") != 0) {
    char quoted[64];
    fprintf(stderr,
            "kiwi: %s:%ld: the header row starts with t (the time in s), "
            "not %s\n",
            path, number,
            cli_quote(quoted, sizeof quoted, first, strlen(first)));
    return KIWI_EXIT_USAGE;
  }
  if (fields != columns) {
    fprintf(stderr,
            "kiwi: %s:%ld: header has %zu columns; the system needs %zu "
            "(t and %zu inputs)\n",
            path, number, fields, columns, columns - 1);
    return KIWI_EXIT_USAGE;
  }
  return KIWI_EXIT_OK;
}

int cli_read_table(const char *path, size_t columns, double **times,
                   double **values, size_t *count) {
  int stdin_table = strcmp(path, "-") == 0, not_regular = 0;
  FILE *file = stdin_table ? stdin : kiwi__open_regular(path, &not_regular);
  if (file == NULL) {
    fprintf(stderr, "kiwi: %s: %s%s\n", path,
            not_regular ? KIWI__NOT_REGULAR : "cannot open: ",
            not_regular ? "" : strerror(errno));
    return KIWI_EXIT_USAGE;
  }
  int status =
      cli_read_table_stream(file, stdin_table ? "standard input" : path,
                            columns, times, values, count);
  if (!stdin_table) {
    fclose(file);
  }
  return status;
}

int cli_read_table_stream(FILE *file, const char *path, size_t columns,
                          double **times, double **values, size_t *count) {
  cli_doubles t = {NULL, 0, 0}, u = {NULL, 0, 0};
  char *line = NULL;
  size_t capacity = 0;
  long number = 0, previous_line = 0, length = 0;
  int header_seen = 0, status = KIWI_EXIT_OK;
  int has_nul = 0;
  while (status == KIWI_EXIT_OK &&
         (length = cli_read_line(file, &line, &capacity, CLI_TABLE_MAX_LINE,
                                 &has_nul)) >= 0 &&
         !has_nul) {
    ++number;
    if (cli_blank(line)) {
      continue;
    }
    if (!header_seen) {
      status = cli_table_header(path, number, line, columns);
      header_seen = 1;
    } else if (t.size == CLI_TABLE_MAX_ROWS) {
      fprintf(stderr, "kiwi: %s:%ld: more than %u rows\n", path, number,
              CLI_TABLE_MAX_ROWS);
      status = KIWI_EXIT_USAGE;
    } else {
      status =
          cli_table_row(path, number, line, columns, &t, &u, &previous_line);
    }
  }
  if (status == KIWI_EXIT_OK && has_nul) {
    fprintf(stderr, "kiwi: %s:%ld: a NUL byte (is this a text file?)\n", path,
            number + 1);
    status = KIWI_EXIT_USAGE;
  }
  if (status == KIWI_EXIT_OK && length == -4) {
    fprintf(stderr, "kiwi: %s:%ld: longer than %u bytes\n", path, number + 1,
            CLI_TABLE_MAX_LINE);
    status = KIWI_EXIT_USAGE;
  }
  if (status == KIWI_EXIT_OK && length == -2) {
    fprintf(stderr, "kiwi: %s:%ld: out of memory\n", path, number + 1);
    status = KIWI_EXIT_NUMERIC;
  }
  if (status == KIWI_EXIT_OK && ferror(file)) {
    fprintf(stderr, "kiwi: %s: cannot read: %s\n", path, strerror(errno));
    status = KIWI_EXIT_USAGE;
  }
  if (status == KIWI_EXIT_OK && t.size == 0) {
    fprintf(stderr,
            "kiwi: %s:%ld: no data rows (want a header t,u_1,... "
            "and at least one row)\n",
            path, number);
    status = KIWI_EXIT_USAGE;
  }
  free(line);
  if (status != KIWI_EXIT_OK) {
    free(t.data);
    free(u.data);
    return status;
  }
  *times = t.data;
  *values = u.data;
  *count = t.size;
  return KIWI_EXIT_OK;
}
