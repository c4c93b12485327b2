/*
 * `kiwi model`: the state-space matrices of the Kiwi model.
 */
#include <stdio.h>

#include "cli.h"

static int cli_model_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  int status = cli_load_system(options, &sys, &err);
  if (status != KIWI_OK) {
    return cli_fail(&err, status);
  }
  status =
      cli_print_system(sys, options->format, cli_source(options), NULL, &err);
  kiwi_lti_free(sys);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

/* `kiwi model`: the options. */
static const cli_option cli_model_options[] = {
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("text (default): labelled matrices; json: {\"A\", \"B\", "
                   "\"C\", \"D\" (arrays of rows), \"ts\", \"states\", "
                   "\"inputs\", \"outputs\" (names) and their units}; csv: "
                   "one row per entry: matrix,row,col,row_name,col_name,value"),
};

const cli_command cli_model = {
    .name = "model",
    .summary = "print the state-space matrices A, B, C, D",
    .intro =
        "Prints the continuous state-space model x' = A x + B u, y = C x + "
        "D u of the robot in FILE (default: the built-in MOGI Ethon): 9 "
        "states (wheel angles rad, wheel speeds rad/s, motor currents A), "
        "3 inputs (motor voltages V) and 12 outputs (the states, then xi' "
        "and eta' in m/s and omega in rad/s, in the robot frame). A "
        "--system is printed as read, e.g. to check or normalise it.",
    .options = cli_model_options,
    .option_count = CLI_LENGTH(cli_model_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_model_run,
};
