/*
 * `kiwi timing`: when the logged speeds answer the logged set-points. For
 * every set-point change of every run (a row whose set-points differ from
 * the row before; the first row when the run starts moving from rest),
 * the rows until a changed motor's logged speed moves by more than a
 * quantum, and the interval of dead times that the answer allows: after
 * the last row that had not moved, at or before the first that has. The
 * one dead time that most intervals hold is what a model with a constant
 * delay should take; the rest shows how far the log's own timing strays.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define CLI_TIMING_ROWS 10 /* answers later than this are not counted */

/* One answer: the dead times in (lo, hi], s, and the rows it took. */
typedef struct cli_answer {
  double lo, hi;
  size_t rows;
} cli_answer;

typedef struct cli_answers {
  cli_answer *at;
  size_t count, capacity;
} cli_answers;

static int cli_answer_add(cli_answers *a, cli_answer one) {
  if (a->count == a->capacity) {
    size_t room = a->capacity ? 2 * a->capacity : 256;
    cli_answer *grown = realloc(a->at, room * sizeof *grown);
    if (grown == NULL) {
      return KIWI_ENOMEM;
    }
    a->at = grown;
    a->capacity = room;
  }
  a->at[a->count++] = one;
  return KIWI_OK;
}

/* The answers of run r into *a; their rows printed as the run's record. */
static int cli_timing_run(const cli_options *options, const cli_runs *runs,
                          size_t r, cli_answers *a, kiwi_error *err) {
  const kiwi_measurement *m = runs->data[r];
  size_t rows = kiwi_measurement_row_count(m), index = 0;
  const double *t = kiwi_measurement_time(m);
  const double *sp[KIWI_RUN_MAX_MOTORS], *w[KIWI_RUN_MAX_MOTORS];
  size_t motors = runs->columns.motors; /* the lists', else three */
  int status = KIWI_OK;
  for (size_t j = 0; status == KIWI_OK && j < motors; ++j) {
    status = kiwi_measurement_find(m, cli_run_column(runs, 0, j), &index, err);
    sp[j] = status == KIWI_OK ? kiwi_measurement_values(m, index) : NULL;
    if (status == KIWI_OK) {
      status =
          kiwi_measurement_find(m, cli_run_column(runs, 1, j), &index, err);
      w[j] = status == KIWI_OK ? kiwi_measurement_values(m, index) : NULL;
    }
  }
  double quantum = runs->columns.speed_quantum;
  int json = options->format == KIWI_FORMAT_JSON;
  if (json && status == KIWI_OK) {
    fputs(r ? ",\n    {\"file\": " : "\n    {\"file\": ", stdout);
    cli_json_string(stdout, runs->files[r]);
    fputs(", \"rows\": [", stdout);
  }
  size_t shown = 0;
  for (size_t k = 0; status == KIWI_OK && k < rows; ++k) {
    /* step[j]: the change of motor j's set-point at row k, rad/s (a run
     * that starts moving steps from rest) */
    double step[KIWI_RUN_MAX_MOTORS] = {0.0};
    int any = 0;
    for (size_t j = 0; j < motors; ++j) {
      step[j] =
          k > 0 ? sp[j][k] - sp[j][k - 1] : (w[j][0] == 0.0 ? sp[j][0] : 0.0);
      any |= step[j] != 0.0;
    }
    size_t answer = 0;
    for (size_t i = k + 1;
         any && answer == 0 && i < rows && i <= k + CLI_TIMING_ROWS; ++i) {
      for (size_t j = 0; j < motors; ++j) {
        /* moved by more than a quantum the way the set-point went: noise
         * on a moving wheel goes either way */
        double moved = step[j] > 0.0 ? w[j][i] - w[j][k] : w[j][k] - w[j][i];
        if (step[j] != 0.0 && moved > quantum) {
          answer = i;
        }
      }
    }
    if (answer == 0) {
      continue;
    }
    cli_answer one = {t[answer - 1] - t[k], t[answer] - t[k], answer - k};
    if (cli_answer_add(a, one) != KIWI_OK) {
      status = cli_error(err, KIWI_ENOMEM, "out of memory");
    }
    if (json && status == KIWI_OK) {
      printf("%s%zu", shown++ > 0 ? ", " : "", one.rows);
    }
  }
  if (json && status == KIWI_OK) {
    fputs("]}", stdout);
  }
  return status;
}

static int cli_timing_run_all(const cli_options *options) {
  cli_runs runs;
  int exit_status = cli_load_runs(options, &runs);
  if (exit_status != KIWI_EXIT_OK) {
    return exit_status;
  }
  kiwi_error err = KIWI_ERROR_INIT;
  cli_answers a = {NULL, 0, 0};
  int json = options->format == KIWI_FORMAT_JSON;
  fputs(json ? "{\n  \"runs\": [" : "", stdout);
  int status = KIWI_OK;
  for (size_t r = 0; status == KIWI_OK && r < runs.count; ++r) {
    status = cli_timing_run(options, &runs, r, &a, &err);
  }
  size_t histogram[CLI_TIMING_ROWS + 1] = {0}, best = 0;
  double delay = (double)NAN;
  for (size_t k = 0; k < a.count; ++k) {
    ++histogram[a.at[k].rows];
  }
  /* the dead time most answers allow, to the ms: the middle of the first
   * stretch of dead times that allow the most (an answer only bounds its
   * dead time: after the last row that had not moved, by the first that
   * has) */
  int first_ms = 0, last_ms = 0;
  for (int ms = 1; ms <= 1000; ++ms) {
    double d = 1e-3 * ms;
    size_t held = 0;
    for (size_t k = 0; k < a.count; ++k) {
      held += a.at[k].lo < d && d <= a.at[k].hi;
    }
    if (held > best) {
      best = held;
      first_ms = last_ms = ms;
    } else if (held == best && best > 0 && last_ms == ms - 1) {
      last_ms = ms;
    }
  }
  if (best > 0) {
    delay = 1e-3 * (0.5 * (double)(first_ms + last_ms));
  }
  double explained = a.count > 0 ? (double)best / (double)a.count : (double)NAN;
  if (status == KIWI_OK && json) {
    printf("\n  ],\n  \"changes\": %zu,\n  \"rows_histogram\": [", a.count);
    for (size_t k = 1; k <= CLI_TIMING_ROWS; ++k) {
      printf("%s%zu", k > 1 ? ", " : "", histogram[k]);
    }
    fputs("],\n  \"delay\": ", stdout);
    cli_json_number(stdout, delay);
    fputs(",\n  \"explained\": ", stdout);
    cli_json_number(stdout, explained);
    fputs("\n}\n", stdout);
  } else if (status == KIWI_OK) {
    printf("%zu set-point changes in %zu runs; rows until the speed "
           "answers:\n",
           a.count, runs.count);
    for (size_t k = 1; k <= CLI_TIMING_ROWS; ++k) {
      if (histogram[k] > 0) {
        printf("  %2zu rows: %5zu (%5.1f %%)\n", k, histogram[k],
               100.0 * (double)histogram[k] / (double)a.count);
      }
    }
    printf("A constant dead time of %.3f s explains %zu of them (%.1f %%)\n",
           delay, best, 100.0 * explained);
  }
  free(a.at);
  cli_runs_free(&runs);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

/* `kiwi timing`: the options. */
static const cli_option cli_timing_options[] = {
    CLI_OPT_DATA(CLI_REQUIRED),
    CLI_OPT_RUN_LAYOUT,
    CLI_OPT_FORMAT("text (default), or json: {\"changes\", "
                   "\"rows_histogram\": [count of 1, 2, .. 10 rows], "
                   "\"delay\" (s), \"explained\" (fraction), \"runs\": "
                   "[{\"file\", \"rows\": [..]}]}"),
};

const cli_command cli_timing = {
    .name = "timing",
    .summary =
        "when the logged speeds answer the set-points: the logs' dead time",
    .intro =
        "For every set-point change of the runs (a row whose set-points "
        "differ from the row before, or the first row of a run that starts "
        "moving from rest), counts the rows until a changed motor's logged "
        "speed moves by more than its quantum, and the dead times that "
        "answer allows (after the last row that had not moved, at or "
        "before the first that has). Prints the histogram of the rows, the "
        "dead time that the most answers allow (to the ms) and the share "
        "of them it explains. No model is involved: this is the logs' own "
        "timing (docs/validation.md).",
    .options = cli_timing_options,
    .option_count = CLI_LENGTH(cli_timing_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_timing_run_all,
};
