/*
 * `kiwi ident`: black-box identification of a robot's drive from measured
 * runs (kiwi_run_identify: one subspace model per motor, set-point to
 * speed), for comparison with the grey-box `kiwi fit`.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

#define CLI_IDENT_TS 0.03 /* s: the Robotino 2 logs' mean row spacing */

static int cli_write_system(const char *path, const kiwi_lti *sys,
                            kiwi_error *err) {
  int size = kiwi_lti_write_json(sys, NULL, 0, NULL, err);
  if (size < 0) {
    return size;
  }
  char *text = malloc((size_t)size);
  if (text == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  int status = kiwi_lti_write_json(sys, text, (size_t)size, NULL, err);
  FILE *out = status >= 0 ? fopen(path, "w") : NULL;
  if (status >= 0 && out == NULL) {
    status = cli_error(err, CLI_EWRITE, "--out %s: cannot write it", path);
  } else if (out != NULL) {
    int bad = fputs(text, out) < 0;
    bad |= fclose(out) != 0;
    status = bad ? cli_error(err, CLI_EWRITE, "--out %s: write failed", path)
                 : KIWI_OK;
  }
  free(text);
  return status;
}

static void cli_print_motors(const cli_options *options,
                             const kiwi_subspace_report *reports, size_t m,
                             double ts) {
  int json = options->format == KIWI_FORMAT_JSON;
  if (json) {
    fputs("{\n  \"ts\": ", stdout);
    cli_json_number(stdout, ts);
    fputs(",\n  \"motors\": [", stdout);
  } else {
    printf("Black-box model, motor by motor, sampled every %g s\n", ts);
  }
  for (size_t j = 0; j < m; ++j) {
    const kiwi_subspace_report *r = &reports[j];
    size_t shown = r->singular_value_count < KIWI_SUBSPACE_REPORT_SV
                       ? r->singular_value_count
                       : KIWI_SUBSPACE_REPORT_SV;
    if (json) {
      printf("%s\n    {\"order\": %zu, \"suggested_order\": %zu, "
             "\"block_rows\": %zu, \"samples\": %zu, \"singular_values\": [",
             j ? "," : "", r->order, r->suggested_order, r->block_rows,
             r->samples);
    } else {
      printf("  motor %zu: order %zu (the singular values suggest %zu), %zu "
             "block rows, %zu samples%s\n    singular values:",
             j + 1, r->order, r->suggested_order, r->block_rows, r->samples,
             r->qr_fallback ? ", QR compression" : "");
    }
    for (size_t k = 0; k < shown; ++k) {
      if (json) {
        fputs(k ? ", " : "", stdout);
        cli_json_number(stdout, r->leading_singular_values[k]);
      } else {
        printf(" %.3g", r->leading_singular_values[k]);
      }
    }
    fputs(json ? "]}" : "\n", stdout);
  }
  fputs(json ? "\n  ],\n  \"fit\": ["
             : "\nRun   speed error beyond quantisation "
               "(% of RMS): pooled, per motor\n",
        stdout);
}

static int cli_ident_run(const cli_options *options) {
  cli_runs runs;
  int exit_status = cli_load_runs(options, &runs);
  if (exit_status != KIWI_EXIT_OK) {
    return exit_status;
  }
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_subspace_options so = KIWI_SUBSPACE_OPTIONS_INIT;
  so.order = options->has_order ? options->order : 0;
  so.block_rows = options->has_block_rows ? options->block_rows : 0;
  if (options->subspace_method != NULL && options->subspace_method[0] == 'm') {
    so.method = KIWI_SUBSPACE_MOESP;
  }
  double ts = options->has_ts ? options->ts : CLI_IDENT_TS;
  kiwi_subspace_report reports[KIWI_RUN_MAX_MOTORS];
  for (size_t j = 0; j < KIWI_RUN_MAX_MOTORS; ++j) {
    reports[j] = (kiwi_subspace_report)KIWI_SUBSPACE_REPORT_INIT;
  }
  size_t m = runs.columns.motors; /* the lists', else three */
  kiwi_lti *sys = NULL;
  int status =
      kiwi_run_identify(&sys, (const kiwi_measurement *const *)runs.data,
                        runs.count, &runs.columns, ts, &so, reports, &err);
  if (status == KIWI_OK && options->out_path != NULL) {
    status = cli_write_system(options->out_path, sys, &err);
  }
  if (status == KIWI_OK) {
    cli_print_motors(options, reports, m, ts);
  }
  int json = options->format == KIWI_FORMAT_JSON;
  for (size_t r = 0; status == KIWI_OK && r < runs.count; ++r) {
    kiwi_run_fit fit;
    status = cli_compare_system(sys, &runs, r, &fit, NULL, &err);
    if (status == KIWI_OK && json) {
      fputs(r ? ",\n    {\"file\": " : "\n    {\"file\": ", stdout);
      cli_json_string(stdout, runs.files[r]);
      fputs(", \"speed_beyond_quantisation\": [", stdout);
      for (size_t k = 0; k < m; ++k) {
        fputs(k ? ", " : "", stdout);
        cli_json_number(stdout, fit.motor_floor_removed[k]);
      }
      fputs("], \"speed_pooled\": ", stdout);
      cli_json_number(stdout, fit.pooled[0]);
      fputc('}', stdout);
    } else if (status == KIWI_OK) {
      printf("  %s\n    %.2f %%:", runs.files[r], 100 * fit.pooled[0]);
      for (size_t k = 0; k < m; ++k) {
        printf(" %.1f", 100 * fit.motor_floor_removed[k]);
      }
      fputs(" %\n", stdout);
    }
  }
  if (status == KIWI_OK && json) {
    fputs("\n  ]\n}\n", stdout);
  }
  kiwi_lti_free(sys);
  cli_runs_free(&runs);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

/* `kiwi ident`: the options. */
static const cli_option cli_ident_options[] = {
    CLI_OPT_DATA(CLI_REQUIRED),
    CLI_NUMBER("--ts", "T", ts, 0.0, 60.0, 1,
               "--ts needs a sampling time > 0 and <= 60 in s, not", 0,
               "the resampling time in s (default 0.03: set-points held, "
               "speeds linear between rows)"),
    CLI_COUNT("--order", "N", order, 1.0, 199.0,
              "--order needs a whole number from 1 to 199, not", 0,
              "each motor's model order (default: from the singular values, "
              "where they drop most)"),
    CLI_COUNT("--block-rows", "S", block_rows, 2.0, 200.0,
              "--block-rows needs a whole number from 2 to 200, not", 0,
              "block rows of the subspace method (default 15)"),
    CLI_WORD("--method", "n4sid|moesp", subspace_method, cli_subspace_methods,
             "--method is n4sid or moesp, not", 0,
             "the subspace method (SLICOT IB01AD/IB01BD; default n4sid)"),
    CLI_TEXT("--out", "SYSTEM.json", out_path, "empty file name for", 0,
             "write the three motors as one system (3 inputs, 3 outputs) "
             "that --system reads"),
    CLI_OPT_RUN_LAYOUT,
    CLI_OPT_FORMAT("text (default) or json (below)"),
};

const cli_command cli_ident = {
    .name = "ident",
    .summary =
        "black-box identification from measured runs (subspace, N4SID/MOESP)",
    .intro = "Identifies, motor by motor, a discrete model of each motor's "
             "speed set-point to its measured speed (motor-shaft rad/s) from "
             "the runs, resampled every --ts s, by a subspace method. Prints "
             "each motor's order and leading singular values and the speed "
             "errors on each run as kiwi validate measures them, e.g. for kiwi "
             "validate --system SYSTEM.json --data RUN.csv. The black box has "
             "no currents and no physics: it is the reference the grey-box fit "
             "should beat.",
    .outro =
        "JSON: {\"ts\", \"motors\": [{\"order\", \"suggested_order\", "
        "\"block_rows\", \"samples\", \"singular_values\": [..]}, ..], "
        "\"fit\": [per run: {\"file\", \"speed_beyond_quantisation\": [3], "
        "\"speed_pooled\"}]}.",
    .options = cli_ident_options,
    .option_count = CLI_LENGTH(cli_ident_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_ident_run,
};
