/*
 * The measured runs of `kiwi fit` and `kiwi validate`: --data
 * FILE[@NAME=VALUE..][,FILE..] read with the layout the options give (or
 * the Robotino 2 logs' when the first line holds a ';').
 */
#define _POSIX_C_SOURCE 200809L

#include <glob.h>
#include <stdlib.h>
#include <string.h>

#include "base/open_regular.h"
#include "cli.h"

void cli_runs_free(cli_runs *runs) {
  for (size_t r = 0; r < runs->count; ++r) {
    kiwi_measurement_free(runs->data[r]);
    free(runs->files[r]);
    for (size_t k = 0; k < runs->runs[r].fixed_count; ++k) {
      free(runs->fixed[r].names[k]);
    }
    free(runs->fixed[r].group);
  }
  free(runs->data);
  free(runs->files);
  free(runs->runs);
  free(runs->fixed);
  free(runs->column_text);
  memset(runs, 0, sizeof *runs);
}

/* Room for one run more (zeroed). */
static int cli_runs_grow(cli_runs *runs, kiwi_error *err) {
  if (runs->count < runs->capacity) {
    return KIWI_OK;
  }
  if (runs->count == CLI_MAX_RUNS) {
    return cli_error(err, KIWI_EARG, "--data: at most %d files", CLI_MAX_RUNS);
  }
  size_t room = runs->capacity ? 2 * runs->capacity : 16;
  room = room < CLI_MAX_RUNS ? room : CLI_MAX_RUNS;
  kiwi_measurement **data = realloc(runs->data, room * sizeof *data);
  runs->data = data != NULL ? data : runs->data;
  char **files = realloc(runs->files, room * sizeof *files);
  runs->files = files != NULL ? files : runs->files;
  kiwi_fit_run *fit = realloc(runs->runs, room * sizeof *fit);
  runs->runs = fit != NULL ? fit : runs->runs;
  cli_fixed *fixed = realloc(runs->fixed, room * sizeof *fixed);
  runs->fixed = fixed != NULL ? fixed : runs->fixed;
  if (data == NULL || files == NULL || fit == NULL || fixed == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  for (size_t r = runs->capacity; r < room; ++r) {
    data[r] = NULL;
    files[r] = NULL;
    memset(&fit[r], 0, sizeof fit[r]);
    memset(&fixed[r], 0, sizeof fixed[r]);
  }
  runs->capacity = room;
  return KIWI_OK;
}

/* The names of a list option (3 to KIWI_RUN_MAX_MOTORS, one per motor)
 * into names (pointers into *store), their count into *count. */
static int cli_motor_names(const char *list, const char *option,
                           const char *names[KIWI_RUN_MAX_MOTORS],
                           size_t *count, char **store) {
  size_t length = strlen(list);
  char *copy = malloc(length + 1);
  if (copy == NULL) {
    return -1;
  }
  memcpy(copy, list, length + 1);
  size_t n = 0;
  int empty = 0;
  for (char *at = copy; n <= KIWI_RUN_MAX_MOTORS;) {
    if (n < KIWI_RUN_MAX_MOTORS) {
      names[n] = at;
    }
    ++n;
    char *comma = strchr(at, ',');
    empty |= at[0] == '\0' || at == comma;
    if (comma == NULL) {
      break;
    }
    *comma = '\0';
    at = comma + 1;
  }
  if (n < 3 || n > KIWI_RUN_MAX_MOTORS || empty) {
    free(copy);
    fprintf(stderr,
            "kiwi: %s needs one column name per motor: 3 to %u names, "
            "comma-separated, none empty\n",
            option, KIWI_RUN_MAX_MOTORS);
    return 1;
  }
  *count = n;
  *store = copy;
  return 0;
}

/* Motor j's slot for kind k (0 set-point, 1 speed, 2 current, 3
 * voltage). */
static const char **cli_column_slot(kiwi_run_columns *c, int k, size_t j) {
  if (k == 3) {
    return &c->voltage[j];
  }
  const char **first[3] = {c->setpoint, c->speed, c->current};
  const char **more[3] = {c->more_setpoint, c->more_speed, c->more_current};
  return j < 3 ? &first[k][j] : &more[k][j - 3];
}

const char *cli_run_column(const cli_runs *runs, int kind, size_t motor) {
  kiwi_run_columns c = runs->columns; /* the names, not their storage */
  return *cli_column_slot(&c, kind, motor);
}

kiwi_run_columns cli_columns_for(const cli_runs *runs, size_t motors) {
  kiwi_run_columns c = runs->columns;
  if (!runs->motors_given && motors > 0) {
    c.motors = motors;
  }
  return c;
}

/* The columns of the options (default: the Robotino 2 names). */
static int cli_run_columns(const cli_options *o, cli_runs *runs) {
  kiwi_run_columns defaults = KIWI_RUN_COLUMNS_INIT;
  runs->columns = defaults;
  const char *lists[4] = {o->setpoints, o->speeds, o->currents, o->voltages};
  static const char *const options[4] = {"--setpoints", "--speeds",
                                         "--currents", "--voltages"};
  runs->columns.voltage_scale = o->has_voltage_scale ? o->voltage_scale : 0.0;
  /* one store for all four lists: the names point into it */
  size_t total = 0;
  for (int k = 0; k < 4; ++k) {
    total += lists[k] != NULL ? strlen(lists[k]) + 1 : 0;
  }
  runs->column_text = malloc(total + 1);
  if (runs->column_text == NULL) {
    fputs("kiwi: out of memory\n", stderr);
    return KIWI_EXIT_NUMERIC;
  }
  char *at = runs->column_text;
  for (int k = 0; k < 4; ++k) {
    if (lists[k] == NULL) {
      continue;
    }
    char *store = NULL;
    const char *names[KIWI_RUN_MAX_MOTORS];
    size_t count = 0;
    int bad = cli_motor_names(lists[k], options[k], names, &count, &store);
    if (bad != 0) {
      return bad < 0 ? KIWI_EXIT_NUMERIC : KIWI_EXIT_USAGE;
    }
    if (runs->motors_given && count != runs->columns.motors) {
      free(store);
      fprintf(stderr,
              "kiwi: %s names %zu motors, an earlier list %zu: every list "
              "names one column per motor\n",
              options[k], count, runs->columns.motors);
      return KIWI_EXIT_USAGE;
    }
    runs->motors_given = 1;
    runs->columns.motors = count;
    size_t length = strlen(lists[k]) + 1;
    memcpy(at, store, length); /* the same bytes, the NULs included */
    for (size_t j = 0; j < count; ++j) {
      *cli_column_slot(&runs->columns, k, j) = at + (names[j] - store);
    }
    free(store);
    at += length;
  }
  return KIWI_EXIT_OK;
}

/* Whether a header line of comma-separated names holds `name` (spaces
 * around a name ignored). */
static int cli_header_has(const char *line, const char *name) {
  size_t length = strlen(name);
  const char *at = line;
  for (;;) {
    at += strspn(at, " \t");
    size_t field = strcspn(at, ",\r\n");
    size_t trimmed = field;
    while (trimmed > 0 && (at[trimmed - 1] == ' ' || at[trimmed - 1] == '\t')) {
      --trimmed;
    }
    if (trimmed == length && strncmp(at, name, length) == 0) {
      return 1;
    }
    if (at[field] != ',') {
      return 0;
    }
    at += field + 1;
  }
}

/* The layout of a file: the options', or detected from its first line: a
 * ';' is the Robotino 2 logs', the names u1 and w1 the udea-kiwi logs'
 * (KIWI_MEASUREMENT_FORMAT_UDEA: a repeated time stamp dropped). */
static void cli_run_format(const cli_options *o, const char *path,
                           kiwi_measurement_format *f) {
  kiwi_measurement_format plain = KIWI_MEASUREMENT_FORMAT_INIT;
  kiwi_measurement_format robotino = KIWI_MEASUREMENT_FORMAT_ROBOTINO2;
  *f = plain;
  /* not fopen: a FIFO without a writer would hang here, before the
   * library's reader refuses it as not a regular file */
  int not_regular = 0;
  FILE *file = kiwi__open_regular(path, &not_regular);
  char line[4096];
  if (file != NULL && fgets(line, sizeof line, file) != NULL) {
    if (strchr(line, ';') != NULL) {
      *f = robotino;
    } else if (cli_header_has(line, "u1") && cli_header_has(line, "w1")) {
      kiwi_measurement_format udea = KIWI_MEASUREMENT_FORMAT_UDEA;
      *f = udea;
    }
  }
  if (file != NULL) {
    fclose(file);
  }
  if (o->delimiter != NULL) {
    f->delimiter = o->delimiter[0] == 'c'   ? ','
                   : o->delimiter[0] == 's' ? ';'
                                            : '\t';
  }
  if (o->has_header_rows) {
    f->header_rows = o->header_rows;
    f->name_row = 0;
    f->unit_row = f->unit_row <= o->header_rows && f->unit_row < o->header_rows
                      ? f->unit_row
                      : 0;
  }
  if (o->has_unit_row) {
    f->unit_row = o->unit_row;
  }
  if (o->time_column != NULL) {
    f->time_column = o->time_column;
  }
  if (o->time_unit != NULL) {
    f->time_scale = strcmp(o->time_unit, "ms") == 0   ? 1e-3
                    : strcmp(o->time_unit, "us") == 0 ? 1e-6
                                                      : 1.0;
  }
}

/* FILE@NAME=VALUE@..: the file, and the run's own values. */
static int cli_one_run(const cli_options *o, const char *item, size_t length,
                       cli_runs *runs, kiwi_error *err) {
  int grown = cli_runs_grow(runs, err);
  if (grown != KIWI_OK) {
    return grown;
  }
  size_t r = runs->count;
  char *text = malloc(length + 1);
  if (text == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  memcpy(text, item, length);
  text[length] = '\0';
  char *at = strchr(text, '@');
  if (at != NULL) {
    *at++ = '\0';
  }
  runs->files[r] = text;
  runs->count = r + 1;
  kiwi_fit_run *run = &runs->runs[r];
  while (at != NULL) {
    char *next = strchr(at, '@');
    if (next != NULL) {
      *next++ = '\0';
    }
    char *equals = strchr(at, '=');
    double value = 0.0;
    if (equals != NULL && equals - at == 5 && strncmp(at, "group", 5) == 0) {
      /* @group=NAME: the run's group, for free values NAME@GROUP */
      size_t glen = strlen(equals + 1);
      if (glen == 0 || glen > 31 || runs->fixed[r].group != NULL) {
        return cli_error(err, KIWI_EARG,
                         "--data %s: '@%s': one @group=NAME of 1 to 31 "
                         "bytes",
                         text, at);
      }
      runs->fixed[r].group = malloc(glen + 1);
      if (runs->fixed[r].group == NULL) {
        return cli_error(err, KIWI_ENOMEM, "out of memory");
      }
      memcpy(runs->fixed[r].group, equals + 1, glen + 1);
      run->group = runs->fixed[r].group;
      at = next;
      continue;
    }
    if (equals == NULL || equals == at || cli_number(equals + 1, &value) != 0) {
      return cli_error(err, KIWI_EARG,
                       "--data %s: '@%s' is not NAME=VALUE (a number in "
                       "SI units)",
                       text, at);
    }
    if (run->fixed_count == CLI_MAX_FIXED) {
      return cli_error(err, KIWI_EARG, "--data %s: at most %d @NAME=VALUE",
                       text, CLI_MAX_FIXED);
    }
    *equals = '\0';
    size_t k = run->fixed_count++;
    runs->fixed[r].names[k] = malloc(strlen(at) + 1);
    if (runs->fixed[r].names[k] == NULL) {
      return cli_error(err, KIWI_ENOMEM, "out of memory");
    }
    strcpy(runs->fixed[r].names[k], at);
    runs->fixed[r].values[k] = value;
    at = next;
  }
  run->fixed_names = (const char *const *)runs->fixed[r].names;
  run->fixed_values = runs->fixed[r].values;
  kiwi_measurement_format f;
  cli_run_format(o, text, &f);
  int status = kiwi_measurement_load(&runs->data[r], text, &f, err);
  run->data = runs->data[r];
  return status;
}

/* One --data item: a file, or a glob pattern (with * ? or [) whose
 * matches, in order, are each a run with the item's @NAME=VALUE. */
static int cli_item_runs(const cli_options *o, const char *item, size_t length,
                         cli_runs *runs, kiwi_error *err) {
  size_t name = strcspn(item, "@");
  name = name < length ? name : length;
  if (strcspn(item, "*?[") >= name) {
    return cli_one_run(o, item, length, runs, err);
  }
  char *pattern = malloc(name + 1);
  if (pattern == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  memcpy(pattern, item, name);
  pattern[name] = '\0';
  glob_t found;
  int got = glob(pattern, GLOB_ERR, NULL, &found);
  int status = got == 0
                   ? KIWI_OK
                   : cli_error(err, KIWI_EARG, "--data %s: %s", pattern,
                               got == GLOB_NOMATCH ? "no file matches it"
                                                   : "cannot read its folders");
  for (size_t k = 0; status == KIWI_OK && k < found.gl_pathc; ++k) {
    const char *path = found.gl_pathv[k];
    size_t plen = strlen(path), rest = length - name;
    char *with = malloc(plen + rest + 1); /* the match and the @values */
    if (with == NULL) {
      status = cli_error(err, KIWI_ENOMEM, "out of memory");
      break;
    }
    memcpy(with, path, plen);
    memcpy(with + plen, item + name, rest);
    with[plen + rest] = '\0';
    status = cli_one_run(o, with, plen + rest, runs, err);
    free(with);
  }
  if (got == 0) {
    globfree(&found);
  }
  free(pattern);
  return status;
}

/* The udea-kiwi logs (data/udea-kiwi): when no column list was given and
 * the first run has u1..u3 and w1..w3 but not the Robotino's m1vel, the
 * runs are driven by their duty cycles u1..u3 (% of V_supply), their
 * speeds w1..w3 (rad/s, 2.38 rad/s steps) in the sense of the robot's own
 * layout (params/udea-kiwi-fitted.csv), and no currents were logged. */
static void cli_recognise_udea(cli_runs *runs) {
  static const char *const u[3] = {"u1", "u2", "u3"};
  static const char *const w[3] = {"w1", "w2", "w3"};
  if (runs->motors_given || runs->count == 0) {
    return;
  }
  size_t index = 0;
  const kiwi_measurement *m = runs->data[0];
  if (kiwi_measurement_find(m, "m1vel", &index, NULL) == KIWI_OK) {
    return;
  }
  for (int j = 0; j < 3; ++j) {
    if (kiwi_measurement_find(m, u[j], &index, NULL) != KIWI_OK ||
        kiwi_measurement_find(m, w[j], &index, NULL) != KIWI_OK) {
      return;
    }
  }
  kiwi_run_columns *c = &runs->columns;
  for (int j = 0; j < 3; ++j) {
    c->voltage[j] = u[j];
    c->speed[j] = w[j];
    c->current[j] = NULL;
  }
  c->motors = 3;
  c->speed_sign = 1.0;
  c->speed_quantum = 2.38;
  runs->udea = 1;
}

int cli_load_runs(const cli_options *o, cli_runs *runs) {
  memset(runs, 0, sizeof *runs);
  if (o->data == NULL) {
    fputs("kiwi: --data FILE[,FILE..] is required\n", stderr);
    return KIWI_EXIT_USAGE;
  }
  int exit_status = cli_run_columns(o, runs);
  if (exit_status != KIWI_EXIT_OK) {
    cli_runs_free(runs);
    return exit_status;
  }
  kiwi_error err = KIWI_ERROR_INIT;
  int status = KIWI_OK;
  for (const char *at = o->data; status == KIWI_OK && *at != '\0';) {
    size_t length = strcspn(at, ",");
    if (length == 0) {
      status = cli_error(&err, KIWI_EARG, "--data: an empty file name");
    } else {
      status = cli_item_runs(o, at, length, runs, &err);
    }
    at += length + (at[length] == ',');
  }
  if (status != KIWI_OK) {
    cli_runs_free(runs);
    return cli_fail(&err, status);
  }
  cli_recognise_udea(runs);
  double k = o->has_despike ? o->despike : runs->udea ? CLI_DESPIKE_UDEA : 0.0;
  status = k > 0.0 ? cli_despike_runs(runs, k, &err) : KIWI_OK;
  if (status != KIWI_OK) {
    cli_runs_free(runs);
    return cli_fail(&err, status);
  }
  return KIWI_EXIT_OK;
}
