/*
 * `kiwi params`: validate a parameter file and print it in SI units.
 */
#include <stdio.h>

#include "cli.h"

static const char cli_params_usage[] =
    "Usage: kiwi params [--params FILE] [--format text|json|csv]\n"
    "\n"
    "Validates the parameter file FILE (default: the built-in MOGI Ethon)\n"
    "and prints every parameter in SI units.\n"
    "\n"
    "  --params FILE   parameter file (CSV: name,value,unit,description)\n"
    "  --format F      text (default): an aligned table;\n"
    "                  json: {\"NAME\": {\"value\": V, \"unit\": U}, ...};\n"
    "                  csv: a parameter file in SI units, readable by "
    "--params\n"
    "\n"
    "Exit status: 0 success, 2 bad input or usage.\n";

static int cli_params_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *params = NULL;
  int status = cli_load_params(options, &params, &err);
  if (status != KIWI_OK) {
    return cli_fail(&err, status);
  }
  cli_params_write(stdout, params, options->format, cli_source(options), NULL);
  kiwi_params_free(params);
  return cli_finish();
}

const cli_command cli_params = {
    "params",         "validate a parameter file and print it in SI units",
    cli_params_usage, KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV,
    KIWI_FORMAT_TEXT, KIWI_OPT_PARAMS,
    cli_params_run,   0};
