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

static const char cli_ident_usage[] =
    "Usage: kiwi ident --data FILE[,FILE..] [--ts T] [--order N]\n"
    "                  [--block-rows S] [--method n4sid|moesp]\n"
    "                  [--out SYSTEM.json] [--format text|json]\n"
    "\n"
    "Identifies, motor by motor, a discrete model of each motor's speed\n"
    "set-point to its measured speed (motor-shaft rad/s) from the runs,\n"
    "resampled every --ts s (default 0.03: set-points held, speeds linear\n"
    "between rows), by a subspace method (SLICOT IB01AD/IB01BD; default\n"
    "n4sid), the order from the singular values (where they drop most)\n"
    "unless --order, with --block-rows S (default 15) block rows. Prints\n"
    "each motor's order and leading singular values and the speed errors\n"
    "on each run as kiwi validate measures them; --out writes the three\n"
    "motors as one system (3 inputs, 3 outputs) that --system reads, e.g.\n"
    "kiwi validate --system SYSTEM.json --data RUN.csv. The black box has\n"
    "no currents and no physics: it is the reference the grey-box fit\n"
    "should beat.\n"
    "\n" CLI_RUN_LAYOUT "\n"
    "JSON: {\"ts\", \"motors\": [{\"order\", \"suggested_order\",\n"
    "\"block_rows\", \"samples\", \"singular_values\": [..]}, ..], \"fit\":\n"
    "[per run: {\"file\", \"speed_beyond_quantisation\": [3],\n"
    "\"speed_pooled\"}]}.\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n";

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
                             const kiwi_subspace_report reports[3], double ts) {
  int json = options->format == KIWI_FORMAT_JSON;
  if (json) {
    fputs("{\n  \"ts\": ", stdout);
    cli_json_number(stdout, ts);
    fputs(",\n  \"motors\": [", stdout);
  } else {
    printf("Black-box model, motor by motor, sampled every %g s\n", ts);
  }
  for (int j = 0; j < 3; ++j) {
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
      printf("  motor %d: order %zu (the singular values suggest %zu), %zu "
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
  kiwi_subspace_report reports[3] = {KIWI_SUBSPACE_REPORT_INIT,
                                     KIWI_SUBSPACE_REPORT_INIT,
                                     KIWI_SUBSPACE_REPORT_INIT};
  kiwi_lti *sys = NULL;
  int status =
      kiwi_run_identify(&sys, (const kiwi_measurement *const *)runs.data,
                        runs.count, &runs.columns, ts, &so, reports, &err);
  if (status == KIWI_OK && options->out_path != NULL) {
    status = cli_write_system(options->out_path, sys, &err);
  }
  if (status == KIWI_OK) {
    cli_print_motors(options, reports, ts);
  }
  int json = options->format == KIWI_FORMAT_JSON;
  for (size_t r = 0; status == KIWI_OK && r < runs.count; ++r) {
    kiwi_run_fit fit;
    status = cli_compare_system(sys, &runs, r, &fit, NULL, &err);
    if (status == KIWI_OK && json) {
      fputs(r ? ",\n    {\"file\": " : "\n    {\"file\": ", stdout);
      cli_json_string(stdout, runs.files[r]);
      fputs(", \"speed_beyond_quantisation\": [", stdout);
      for (int k = 0; k < 3; ++k) {
        fputs(k ? ", " : "", stdout);
        cli_json_number(stdout, fit.floor_removed[k]);
      }
      fputs("], \"speed_pooled\": ", stdout);
      cli_json_number(stdout, fit.pooled[0]);
      fputc('}', stdout);
    } else if (status == KIWI_OK) {
      printf("  %s\n    %.2f %%: %.1f %.1f %.1f %%\n", runs.files[r],
             100 * fit.pooled[0], 100 * fit.floor_removed[0],
             100 * fit.floor_removed[1], 100 * fit.floor_removed[2]);
    }
  }
  if (status == KIWI_OK && json) {
    fputs("\n  ]\n}\n", stdout);
  }
  kiwi_lti_free(sys);
  cli_runs_free(&runs);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

const cli_command cli_ident = {
    "ident",
    "black-box identification from measured runs (subspace, N4SID/MOESP)",
    cli_ident_usage,
    KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    KIWI_FORMAT_TEXT,
    KIWI_OPT_RUN | KIWI_OPT_IDENT,
    cli_ident_run,
    0};
