/*
 * `kiwi model`: the state-space matrices of the Kiwi model.
 */
#include <stdio.h>

#include "cli.h"

static const char cli_model_usage[] =
    "Usage: kiwi model [--params FILE | --system FILE.json]\n"
    "                  [--format text|json|csv]\n"
    "\n"
    "Prints the continuous state-space model x' = A x + B u, y = C x + D u\n"
    "of the robot in FILE (default: the built-in MOGI Ethon): 9 states\n"
    "(wheel angles rad, wheel speeds rad/s, motor currents A), 3 inputs\n"
    "(motor voltages V) and 12 outputs (the states, then xi' and eta' in m/s\n"
    "and omega in rad/s, in the robot frame).\n"
    "\n"
    "  --params FILE   parameter file (CSV: name,value,unit,description)\n"
    "  --system FILE   any state-space system as JSON (the json format "
    "below):\n"
    "                  printed as read, e.g. to check or normalise it\n"
    "  --format F      text (default): labelled matrices;\n"
    "                  json: {\"A\", \"B\", \"C\", \"D\" (arrays of rows), "
    "\"ts\",\n"
    "                  \"states\", \"inputs\", \"outputs\" (names) and their "
    "units};\n"
    "                  csv: one row per entry: "
    "matrix,row,col,row_name,col_name,value\n"
    "\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n";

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

const cli_command cli_model = {
    "model",          "print the state-space matrices A, B, C, D",
    cli_model_usage,  KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV,
    KIWI_FORMAT_TEXT, KIWI_OPT_PARAMS | KIWI_OPT_SYSTEM,
    cli_model_run,    0};
