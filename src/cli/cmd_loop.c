/*
 * `kiwi loop`: a discrete controller run against the continuous
 * drivetrain (kiwi/loop.h), the run printed as CSV.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "kiwi/grid.h"

static int cli_loop_run(const cli_options *options) {
  cli_closed_loop run;
  int exit_status = cli_loop_simulate(options, "kiwi loop", &run);
  if (exit_status == KIWI_EXIT_OK) { /* t, the plant's outputs, the law's */
    static const char *const pose[3] = {"x", "y", "phi_z"};
    fputc('t', stdout);
    for (size_t i = 0; i < run.p; ++i) {
      printf(",%s", i < run.q ? kiwi_lti_name(run.sys, KIWI_LTI_OUTPUT, i)
                              : pose[i - run.q]);
    }
    for (size_t i = 0; i < run.m; ++i) {
      printf(",%s", kiwi_lti_name(run.law, KIWI_LTI_OUTPUT, i));
    }
    fputc('\n', stdout);
    for (size_t k = 0; k < run.samples; ++k) {
      printf("%.17g", kiwi_grid_time(0.0, run.t_end, run.ts, k));
      for (size_t i = 0; i < run.p; ++i) {
        printf(",%.17g", run.y[k * run.p + i]);
      }
      for (size_t i = 0; i < run.m; ++i) {
        printf(",%.17g", run.u[k * run.m + i]);
      }
      fputc('\n', stdout);
    }
    exit_status = cli_finish();
  }
  cli_loop_free(&run);
  return exit_status;
}

/* `kiwi loop`: the options. */
static const cli_option cli_loop_options[] = {
    CLI_OPT_CONTROLLER(CLI_REQUIRED,
                       "the controller: a system whose first inputs are "
                       "references and the rest the plant's outputs, whose "
                       "outputs are the plant's inputs"),
    CLI_OPT_TS(0, "the sampling time in s of a continuous controller "
                  "(sampled by Tustin)"),
    CLI_OPT_DELAY("samples between a measurement and its voltage taking "
                  "effect (default 0)"),
    CLI_OPT_QUANTUM("measurements rounded to a multiple of Q (default 0: "
                    "none)"),
    CLI_OPT_QUANTISED("the outputs --quantum rounds (names or 1-based "
                      "indices; default all), e.g. dphi_1,dphi_2,dphi_3"),
    CLI_OPT_REFERENCE("the references: a header t,r_1,.. and rows, held "
                      "between their times (required when the controller has "
                      "reference inputs)"),
    CLI_OPT_T_END("T_END", "the run's length in s (default: the "
                           "reference's last time)"),
    CLI_OPT_RTOL,
    CLI_OPT_ATOL,
    CLI_OPT_EXTENDED,
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("csv, the only one"),
};

const cli_command cli_loop = {
    .name = "loop",
    .summary = "a discrete controller run against the continuous drivetrain",
    .intro =
        "Runs the controller C.json (discrete at T, or continuous and "
        "sampled at --ts by Tustin) every T seconds against the continuous "
        "plant: the model of FILE (a Kiwi or any layout) (default the built-in "
        "Ethon; with "
        "--extended its extended model, saturation and friction as in kiwi "
        "sim) or a --system, integrated by CVODE.",
    .outro = "Prints CSV: t, the plant's outputs (true values), then the "
             "controller's outputs (the voltages applied from t on), a row per "
             "sample.",
    .options = cli_loop_options,
    .option_count = CLI_LENGTH(cli_loop_options),
    .formats = KIWI_FORMAT_CSV,
    .default_format = KIWI_FORMAT_CSV,
    .run = cli_loop_run,
};
