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

static void cli_sim_print(const kiwi_lti *sys, int extended, const double *t,
                          const double *y, size_t count) {
  size_t p = cli_signal_header(stdout, sys, extended);
  for (size_t k = 0; k < count; ++k) {
    cli_signal_row(stdout, t[k], y + k * p, p);
  }
}

static int cli_sim_run(const cli_options *options) {
  cli_run run;
  int exit_status = cli_simulate_table(options, &run);
  if (exit_status == KIWI_EXIT_OK) {
    cli_sim_print(run.sys, options->extended, run.t, run.y, run.count);
    exit_status = cli_finish();
  }
  cli_run_free(&run);
  return exit_status;
}

/* `kiwi sim`: the options. */
static const cli_option cli_sim_options[] = {
    CLI_OPT_INPUT_TABLE(CLI_REQUIRED, "the input table ('-': standard input)"),
    CLI_OPT_HOLD,
    CLI_OPT_T_END("T", "the last time in s (default: the table's last time); "
                       "the last row holds after it"),
    CLI_OPT_DT("the output grid in s from the first time (default: the "
               "table's own times, and T when it is later)"),
    CLI_OPT_RTOL,
    CLI_OPT_ATOL,
    CLI_OPT_EXTENDED,
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("csv, the only one"),
};

const cli_command cli_sim = {
    .name = "sim",
    .summary = "simulation driven by a table of inputs (CVODE)",
    .intro =
        "Simulates the model of FILE (a Kiwi or any layout) (default: the "
        "built-in MOGI "
        "Ethon), or any continuous system given as JSON, from x = 0 at the "
        "table's first time, driven by the inputs in FILE.csv: a header "
        "row t,u_1,u_2,u_3 (t and one column per input; the names are "
        "free) and one row per time in s, strictly increasing. Blank lines "
        "and lines starting with # are skipped.",
    .outro = "Prints CSV: a header row t, then the output names, and a row per "
             "time.",
    .exit_note = "(a bad table names its line)",
    .options = cli_sim_options,
    .option_count = CLI_LENGTH(cli_sim_options),
    .formats = KIWI_FORMAT_CSV,
    .default_format = KIWI_FORMAT_CSV,
    .run = cli_sim_run,
    .max_states = CLI_MAX_STATES,
};
