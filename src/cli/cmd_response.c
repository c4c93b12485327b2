/*
 * `kiwi step` and `kiwi impulse`: the responses of every output to each
 * input on its own. Continuous systems go through CVODE
 * (kiwi_lti_step_response); sampled ones through the exact recursion
 * (kiwi_lti_dstep), on their own grid k ts.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "kiwi/discrete_response.h"
#include "kiwi/grid.h"

#define CLI_RESPONSE_USAGE(NAME, WHAT)                                         \
  "Usage: kiwi " NAME " [--t-end T] [--dt DT] [--rtol R] [--atol A]\n"         \
  "                [--params FILE | --system FILE.json] [--format csv|json]\n" \
  "\n" WHAT "\n"                                                               \
  "  --t-end T   the last time in s (default: 5 time constants of the\n"       \
  "              slowest decaying pole, or 10 s when every pole is at 0)\n"    \
  "  --dt DT     the output grid in s (default T/1000); for a sampled\n"       \
  "              system the grid is its own sampling time\n"                   \
  "  --rtol R    CVODE's relative tolerance (default 1e-9)\n"                  \
  "  --atol A    CVODE's absolute tolerance on every state (default 1e-12)\n"  \
  "  --format F  csv (default): columns input,t, then the output names;\n"     \
  "              json: {\"t\": [..], \"y\": Y, \"inputs\": [..], "             \
  "\"outputs\": "                                                              \
  "[..]}\n"                                                                    \
  "              with Y indexed [input][output][time]\n"                       \
  "\n"                                                                         \
  "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n"

static void cli_print_responses(const kiwi_lti *sys, cli_format format,
                                const double *y, size_t steps, const double *t,
                                const char *solver) {
  size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys);
  if (format == KIWI_FORMAT_JSON) {
    fputs("{\n  \"t\": [", stdout);
    for (size_t k = 0; k < steps; ++k) {
      fprintf(stdout, "%s%.17g", k == 0 ? "" : ", ", t[k]);
    }
    fputs("],\n  \"y\": [", stdout);
    for (size_t j = 0; j < m; ++j) {
      fputs(j == 0 ? "\n    [" : ",\n    [", stdout);
      for (size_t i = 0; i < p; ++i) {
        fputs(i == 0 ? "\n      [" : ",\n      [", stdout);
        for (size_t k = 0; k < steps; ++k) {
          if (k > 0) {
            fputs(", ", stdout);
          }
          cli_json_number(stdout, y[(j * p + i) * steps + k]);
        }
        fputc(']', stdout);
      }
      fputs("\n    ]", stdout);
    }
    fputs("\n  ],\n  \"inputs\": ", stdout);
    cli_json_names(stdout, sys, KIWI_LTI_INPUT, 0);
    fputs(",\n  \"outputs\": ", stdout);
    cli_json_names(stdout, sys, KIWI_LTI_OUTPUT, 0);
    fprintf(stdout, ",\n  \"solver\": \"%s\"\n}\n", solver);
    return;
  }
  fputs("input,t", stdout);
  for (size_t i = 0; i < p; ++i) {
    fprintf(stdout, ",%s", kiwi_lti_name(sys, KIWI_LTI_OUTPUT, i));
  }
  fputc('\n', stdout);
  for (size_t j = 0; j < m; ++j) {
    for (size_t k = 0; k < steps; ++k) {
      fprintf(stdout, "%s,%.17g", kiwi_lti_name(sys, KIWI_LTI_INPUT, j), t[k]);
      for (size_t i = 0; i < p; ++i) {
        fprintf(stdout, ",%.17g", y[(j * p + i) * steps + k]);
      }
      fputc('\n', stdout);
    }
  }
}

const char *cli_response_solver(const cli_options *options) {
  return options->has_rtol || options->has_atol ? "cvode" : "exact";
}

static int cli_response_run(const cli_options *options, int impulse) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  double *y = NULL;
  const double *t = NULL;
  size_t steps = 0;
  int status = cli_load_system(options, &sys, &err);
  if (status == KIWI_OK) {
    status = cli_responses(options, sys, impulse, &y, &steps, &t, &err);
  }
  if (status == KIWI_OK) {
    cli_print_responses(sys, options->format, y, steps, t,
                        kiwi_lti_ts(sys) > 0.0 ? "exact"
                                               : cli_response_solver(options));
  }
  free(y);
  kiwi_lti_free(sys);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

static int cli_step_run(const cli_options *options) {
  return cli_response_run(options, 0);
}

static int cli_impulse_run(const cli_options *options) {
  return cli_response_run(options, 1);
}

/* `kiwi step` and `kiwi impulse`: the options. */
static const cli_option cli_response_options[] = {
    CLI_OPT_RESPONSE_GRID,
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("csv (default): columns input,t, then the output names; "
                   "json: {\"t\": [..], \"y\": Y, \"inputs\": [..], "
                   "\"outputs\": [..]} with Y indexed [input][output][time]"),
};

const cli_command cli_step = {
    .name = "step",
    .summary = "step responses, one input at a time (CVODE)",
    .intro =
        "Step responses of the model of FILE (a Kiwi or any layout) (default: "
        "the built-in "
        "MOGI Ethon) or of any system given as JSON: for each input j, u_j "
        "= 1 from t = 0 and the other inputs 0, from x(0) = 0.",
    .options = cli_response_options,
    .option_count = CLI_LENGTH(cli_response_options),
    .formats = KIWI_FORMAT_CSV | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_CSV,
    .run = cli_step_run,
    .max_states = CLI_MAX_STATES,
};

const cli_command cli_impulse = {
    .name = "impulse",
    .summary = "impulse responses, one input at a time (CVODE)",
    .intro = "Impulse responses of the model of FILE (a Kiwi or any layout) "
             "(default: the "
             "built-in MOGI Ethon) or of any system given as JSON: for each "
             "input j, the free response from x(0) = B e_j, which is the "
             "response to u_j = delta(t) when D = 0 (a D term adds D e_j "
             "delta(t) at t = 0, which no sample holds). A sampled system gets "
             "the unit pulse u_j[0] = 1.",
    .options = cli_response_options,
    .option_count = CLI_LENGTH(cli_response_options),
    .formats = KIWI_FORMAT_CSV | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_CSV,
    .run = cli_impulse_run,
    .max_states = CLI_MAX_STATES,
};
