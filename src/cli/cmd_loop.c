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

static const char cli_loop_usage[] =
    "Usage: kiwi loop --controller C.json [--ts T] [--delay D]\n"
    "                 [--quantum Q [--quantised NAME,..]]\n"
    "                 [--reference R.csv] [--t-end T_END] [--rtol R] "
    "[--atol A]\n"
    "                 [--extended] [--saturation] [--friction]\n"
    "                 [--params FILE | --system FILE.json]\n"
    "\n"
    "Runs the controller C.json (a system whose first inputs are "
    "references\n"
    "and the rest the plant's outputs, whose outputs are the plant's "
    "inputs;\n"
    "discrete at T, or continuous and sampled at --ts by Tustin) every T\n"
    "seconds against the continuous plant: the Kiwi model of FILE (default\n"
    "the built-in Ethon; with --extended its extended model, saturation\n"
    "and friction as in kiwi sim) or a --system, integrated by CVODE.\n"
    "\n"
    "  --reference R  the references: a header t,r_1,.. and rows, held\n"
    "                 between their times (required when the controller has\n"
    "                 reference inputs)\n"
    "  --delay D      samples between a measurement and its voltage taking\n"
    "                 effect (default 0)\n"
    "  --quantum Q    measurements rounded to a multiple of Q (default 0:\n"
    "                 none)\n"
    "  --quantised L  the outputs --quantum rounds (names or 1-based\n"
    "                 indices; default all), e.g. dphi_1,dphi_2,dphi_3\n"
    "  --t-end T_END  the run's length in s (default: the reference's last\n"
    "                 time)\n"
    "\n"
    "Prints CSV: t, the plant's outputs (true values), then the "
    "controller's\n"
    "outputs (the voltages applied from t on), a row per sample.\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n";

static int cli_loop_run(const cli_options *options) {
  if (options->controller == NULL) {
    fputs("kiwi loop: --controller C.json is required\nTry 'kiwi loop "
          "--help'.\n",
          stderr);
    return KIWI_EXIT_USAGE;
  }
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

const cli_command cli_loop = {
    "loop",
    "a discrete controller run against the continuous drivetrain",
    cli_loop_usage,
    KIWI_FORMAT_CSV,
    KIWI_FORMAT_CSV,
    KIWI_OPT_PARAMS | KIWI_OPT_SYSTEM | KIWI_OPT_LOOP | KIWI_OPT_EXTENDED,
    cli_loop_run,
    0};
