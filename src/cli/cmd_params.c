/*
 * `kiwi params`: validate a parameter file and print it in SI units.
 */
#include <stdio.h>

#include "cli.h"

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

/* `kiwi params`: the options. */
static const cli_option cli_params_options[] = {
    CLI_OPT_PARAMS(0, "the parameter file (CSV: name,value,unit,description; "
                      "'-' reads standard input)"),
    CLI_OPT_FORMAT("text (default): an aligned table; json: {\"NAME\": "
                   "{\"value\": V, \"unit\": U}, ..}; csv: a parameter file "
                   "in SI units, readable by --params"),
};

const cli_command cli_params = {
    .name = "params",
    .summary = "validate a parameter file and print it in SI units",
    .intro = "Validates the parameter file FILE (default: the built-in MOGI "
             "Ethon) and prints every parameter in SI units.",
    .options = cli_params_options,
    .option_count = CLI_LENGTH(cli_params_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_params_run,
};
