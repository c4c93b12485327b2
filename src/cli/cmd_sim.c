/*
 * `kiwi sim --input FILE.csv`: the outputs of a continuous system driven
 * by a table of inputs, through CVODE, with the table's times as the
 * integrator's stopping points.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "kiwi/grid.h"

static const char cli_sim_usage[] =
    "Usage: kiwi sim --input FILE.csv [--hold zoh|linear] [--t-end T]\n"
    "                [--dt DT] [--rtol R] [--atol A]\n"
    "                [--extended] [--saturation] [--friction]\n"
    "                [--params FILE | --system FILE.json]\n"
    "\n"
    "Simulates the Kiwi model of FILE (default: the built-in MOGI Ethon), or\n"
    "any continuous system given as JSON, from x = 0 at the table's first\n"
    "time, driven by the inputs in FILE.csv: a header row t,u_1,u_2,u_3 (t\n"
    "and one column per input; the names are free) and one row per time in\n"
    "s, strictly increasing. Blank lines and lines starting with # are\n"
    "skipped.\n"
    "\n"
    "  --input F   the input table, required\n"
    "  --hold H    zoh (default): each row holds until the next time;\n"
    "              linear: straight lines between the rows\n"
    "  --t-end T   the last time in s (default: the table's last time); the\n"
    "              last row holds after it\n"
    "  --dt DT     the output grid in s from the first time (default: the\n"
    "              table's own times, and T when it is later)\n"
    "  --rtol R    CVODE's relative tolerance (default 1e-9)\n"
    "  --atol A    CVODE's absolute tolerance on every state (default 1e-12)\n"
    "  --extended  the extended model of the robot (not of a --system): adds\n"
    "              the global pose x, y (m) and phi_z (rad) to the outputs\n"
    "  --saturation  (implies --extended) clip every motor voltage to\n"
    "              +-V_supply of the parameter file\n"
    "  --friction  (implies --extended) Coulomb friction Tc_i, with a\n"
    "              Stribeck peak where Ts_i > 0 (see docs/simulation.md)\n"
    "\n"
    "Prints CSV: a header row t, then the output names, and a row per time.\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage (a bad\n"
    "table names its line).\n";

static void cli_sim_print(const kiwi_lti *sys, int extended, const double *t,
                          const double *y, size_t count) {
  size_t p = cli_signal_header(stdout, sys, extended);
  for (size_t k = 0; k < count; ++k) {
    cli_signal_row(stdout, t[k], y + k * p, p);
  }
}

static int cli_sim_run(const cli_options *options) {
  cli_run run;
  if (options->input_path == NULL) {
    fputs("kiwi sim: --input FILE.csv is required\nTry 'kiwi sim --help'.\n",
          stderr);
    return KIWI_EXIT_USAGE;
  }
  int exit_status = cli_simulate_table(options, &run);
  if (exit_status == KIWI_EXIT_OK) {
    cli_sim_print(run.sys, options->extended, run.t, run.y, run.count);
    exit_status = cli_finish();
  }
  cli_run_free(&run);
  return exit_status;
}

const cli_command cli_sim = {"sim",
                             "simulation driven by a table of inputs (CVODE)",
                             cli_sim_usage,
                             KIWI_FORMAT_CSV,
                             KIWI_FORMAT_CSV,
                             KIWI_OPT_PARAMS | KIWI_OPT_SYSTEM | KIWI_OPT_SIM |
                                 KIWI_OPT_TABLE | KIWI_OPT_EXTENDED,
                             cli_sim_run,
                             CLI_MAX_STATES};
