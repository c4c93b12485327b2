/*
 * `kiwi crossval`: how well a fit predicts runs it has never seen. The
 * runs' directions of travel are split into K folds; each fold's runs are
 * predicted by a fit on the others (kiwi_fit), and, with --black-box N,
 * by an order-N black box identified on the same runs (kiwi_run_identify),
 * so that both are judged on the same unseen runs.
 *
 * A fold holds whole directions: every run in a direction (on every
 * surface, at every speed) is in the same fold, so that nothing the fit
 * learns about a direction reaches the runs that judge it. The runs are
 * grouped for the table by their @group=NAME, or else by the start of
 * their file name up to the first '_' ("gray" of gray_exp00.csv), and by
 * the speed of their set-points to the cm/s.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_crossval.h"

/* Folds by direction: the distinct directions in order, fold = their rank
 * modulo K, so that each fold spans the whole circle. */
static size_t cli_cv_folds(cli_cv_run *cv, size_t count, size_t k) {
  size_t distinct = 0;
  for (size_t r = 0; r < count; ++r) {
    size_t rank = 0;
    for (size_t s = 0; s < count; ++s) { /* the distinct smaller ones */
      int smaller = cv[s].direction < cv[r].direction;
      for (size_t t = 0; smaller && t < s; ++t) {
        smaller = cv[t].direction != cv[s].direction;
      }
      rank += smaller ? 1u : 0u;
    }
    cv[r].fold = rank % k;
    distinct = rank + 1 > distinct ? rank + 1 : distinct;
  }
  return distinct; /* how many directions */
}

/* The runs of fold `fold` (or not), as a list for a fit or an ident. */
static size_t cli_cv_select(const cli_runs *runs, const cli_cv_run *cv,
                            size_t fold, int in, kiwi_fit_run *fit,
                            const kiwi_measurement **data) {
  size_t count = 0;
  for (size_t r = 0; r < runs->count; ++r) {
    if ((cv[r].fold == fold) == (in != 0)) {
      fit[count] = runs->runs[r];
      data[count++] = runs->data[r];
    }
  }
  return count;
}

/* One fold: the fit (and the black box) on the others, its runs validated
 * into cv[].error; the fold's JSON or text record printed. */
static int cli_cv_fold(const cli_options *options, const kiwi_params *start,
                       const cli_runs *runs, cli_cv_run *cv, size_t fold,
                       const char *const *names, size_t n, kiwi_fit_run *fit,
                       const kiwi_measurement **data, kiwi_error *err) {
  size_t train = cli_cv_select(runs, cv, fold, 0, fit, data);
  kiwi_fit_options o = KIWI_FIT_OPTIONS_INIT;
  o.starts = options->has_starts ? options->starts : 1;
  o.current_weight =
      options->has_current_weight ? options->current_weight : o.current_weight;
  kiwi_run_columns columns =
      cli_columns_for(runs, kiwi_layout_wheel_count(start));
  o.columns = &columns;
  o.threads = options->has_threads ? options->threads : 0;
  o.pose_weight = options->has_pose_weight ? options->pose_weight : 0.0;
  o.speed_weight = options->has_speed_weight ? options->speed_weight : 1.0;
  o.angle_weight = options->has_angle_weight ? options->angle_weight : 0.0;
  o.pixel = options->has_pixel ? options->pixel : 0.0;
  kiwi_fit_report report = KIWI_FIT_REPORT_INIT;
  kiwi_params *fitted = NULL;
  kiwi_lti *box = NULL;
  int status =
      train == 0
          ? cli_error(err, KIWI_EARG, "fold %zu: no runs to fit on", fold)
          : kiwi_fit(&fitted, start, fit, train, names, n, &o, &report, err);
  if (status == KIWI_OK && options->has_black_box) {
    kiwi_subspace_options so = KIWI_SUBSPACE_OPTIONS_INIT;
    so.order = options->black_box;
    status = kiwi_run_identify(&box, (const kiwi_measurement *const *)data,
                               train, &columns, 0.03, &so, NULL, err);
  }
  for (size_t r = 0; status == KIWI_OK && r < runs->count; ++r) {
    if (cv[r].fold != fold) {
      continue;
    }
    kiwi_params *own = NULL;
    kiwi_run_fit grey = KIWI_RUN_FIT_INIT, black = KIWI_RUN_FIT_INIT;
    status = cli_fitted_for(fitted, &report, names, n, runs->runs[r].group,
                            &own, err);
    if (status == KIWI_OK) {
      status = cli_compare_run(own, runs, r, &grey, NULL, err);
    }
    if (status == KIWI_OK && box != NULL) {
      status = cli_compare_system(box, runs, r, &black, NULL, err);
    }
    kiwi_params_free(own);
    cv[r].error[0] = grey.pooled[0];
    cv[r].error[1] = grey.pooled[1];
    cv[r].error[2] = box != NULL ? black.pooled[0] : (double)NAN;
  }
  if (status == KIWI_OK) {
    cli_cv_print_fold(options, runs, cv, fold, train, names, n, &report);
  }
  kiwi_params_free(fitted);
  kiwi_lti_free(box);
  return status;
}

static int cli_crossval_run(const cli_options *options) {
  cli_runs runs;
  int exit_status = cli_load_runs(options, &runs);
  if (exit_status != KIWI_EXIT_OK) {
    return exit_status;
  }
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *start = NULL;
  const char *names[KIWI_FIT_MAX_FREE];
  size_t n = 0, k = options->has_folds ? options->folds : 5;
  char *copy = NULL;
  cli_cv_run *cv = calloc(runs.count + 1, sizeof *cv);
  kiwi_fit_run *fit = malloc((runs.count + 1) * sizeof *fit);
  const kiwi_measurement **data = malloc((runs.count + 1) * sizeof *data);
  int status = cv != NULL && fit != NULL && data != NULL
                   ? cli_free_list(options->free_list, names, &n, &copy, &err)
                   : cli_error(&err, KIWI_ENOMEM, "out of memory");
  if (status == KIWI_OK) {
    status = cli_load_params(options, &start, &err);
  }
  for (size_t r = 0; status == KIWI_OK && r < runs.count; ++r) {
    status = cli_run_describe(start, &runs, r, &cv[r], &err);
  }
  size_t directions = status == KIWI_OK ? cli_cv_folds(cv, runs.count, k) : 0;
  if (status == KIWI_OK && directions < k) {
    status = cli_error(&err, KIWI_EARG,
                       "--folds %zu: more folds than the %zu directions of "
                       "travel of the runs (a fold holds whole "
                       "directions)",
                       k, directions);
  }
  if (status == KIWI_OK) {
    fputs(options->format == KIWI_FORMAT_JSON ? "{\n  \"folds\": [" : "",
          stdout);
  }
  for (size_t f = 0; status == KIWI_OK && f < k; ++f) {
    status =
        cli_cv_fold(options, start, &runs, cv, f, names, n, fit, data, &err);
  }
  if (status == KIWI_OK) {
    cli_cv_print_pooled(options, cv, runs.count,
                        "Pooled over the folds (runs never fitted on)");
  }
  free(cv);
  free(fit);
  free(data);
  free(copy);
  kiwi_params_free(start);
  cli_runs_free(&runs);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

/* `kiwi crossval`: the options. */
static const cli_option cli_crossval_options[] = {
    CLI_OPT_DATA(CLI_REQUIRED),
    CLI_OPT_FREE("the parameters fitted, as kiwi fit takes them"),
    CLI_OPT_PARAMS(0, "the robot's parameter file, the start (default: the "
                      "built-in MOGI Ethon)"),
    CLI_COUNT("--folds", "K", folds, 2.0, 50.0,
              "--folds needs a whole number from 2 to 50, not", 0,
              "folds of directions (default 5)"),
    CLI_COUNT("--black-box", "N", black_box, 1.0, 20.0,
              "--black-box needs an order from 1 to 20, not", 0,
              "also an order-N black box (kiwi ident) per fold"),
    CLI_OPT_STARTS("Levenberg-Marquardt starts per fold (default 1)"),
    CLI_OPT_CURRENT_WEIGHT,
    CLI_OPT_POSE_WEIGHT,
    CLI_OPT_ANGLE_WEIGHTS,
    CLI_OPT_PIXEL("the camera's m per pixel for --pose-weight (default "
                  "0.00184)"),
    CLI_OPT_THREADS("runs simulated at once (default: every core)"),
    CLI_OPT_RUN_LAYOUT,
    CLI_OPT_FORMAT("text (default) or json (below)"),
};

const cli_command cli_crossval = {
    .name = "crossval",
    .summary =
        "cross-validated fit: each fold of directions predicted by a fit on "
        "the others",
    .intro =
        "Cross-validates kiwi fit: the runs' directions of travel (of "
        "their set-points, in the robot frame) split into K folds (every "
        "run of a direction in the same fold, whatever its surface or "
        "speed), and each fold's runs validated against a fit --free (as "
        "kiwi fit takes it, NAME@GROUP included) on the other folds, from "
        "FILE (default the built-in Ethon). --black-box N also identifies "
        "an order-N black box (kiwi ident) on the same training runs and "
        "validates it on the same held-out ones. Prints each fold's errors "
        "and the pooled table per group (a run's @group=NAME, else its "
        "file name up to the first '_') and speed (of its set-points, "
        "m/s): the median and the largest speed error beyond quantisation, "
        "the median current error, and against the black box. A file may "
        "be a glob pattern ('driving/gray_*.csv').",
    .outro = "JSON: {\"folds\": [{\"fold\", \"train\", \"test\", \"params\": "
             "{NAME: value}, \"runs\": [{\"file\", \"group\", \"speed\", "
             "\"direction_deg\", \"speed_pooled\", \"current_pooled\", "
             "\"black_box_speed_pooled\"}]}], \"pooled\": [{\"group\", "
             "\"speed\", \"runs\", \"speed_median\", \"speed_max\", "
             "\"current_median\", \"black_box_speed_median\", "
             "\"better_than_black_box\"}]} (errors as fractions).",
    .options = cli_crossval_options,
    .option_count = CLI_LENGTH(cli_crossval_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_crossval_run,
};
