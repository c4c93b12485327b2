/*
 * `kiwi d2c`: the continuous system a sampled one came from, in the form
 * `--system` reads back.
 */
#include <stdio.h>

#include "cli.h"

static int cli_d2c_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL, *continuous = NULL;
  kiwi_c2d_options d2c = KIWI_C2D_OPTIONS_INIT;
  int status = KIWI_OK;
  if (options->method != NULL) {
    status = kiwi_c2d_method_parse(options->method, &d2c.method, &err);
  }
  d2c.prewarp = options->prewarp;
  if (status == KIWI_OK) {
    status = cli_load_system(options, &sys, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_d2c(&continuous, sys, &d2c, &err);
  }
  if (status == KIWI_OK) {
    status = cli_print_system(continuous, options->format, cli_source(options),
                              NULL, &err);
  }
  kiwi_lti_free(continuous);
  kiwi_lti_free(sys);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

/* `kiwi d2c`: the options. */
static const cli_option cli_d2c_options[] = {
    CLI_OPT_SYSTEM(0, "the sampled system (\"ts\" > 0), as "
                      "kiwi c2d --format json writes it"),
    CLI_OPT_METHOD("zoh|tustin|prewarp",
                   "zoh (default: the matrix logarithm), tustin, or prewarp "
                   "(Tustin prewarped at W0)"),
    CLI_OPT_PREWARP("the frequency in rad/s (0 < W0 < pi/T) the sampling "
                    "was prewarped at; required with --method prewarp"),
    CLI_OPT_FORMAT("text (default), json (the keys of kiwi model --format "
                   "json, ts 0) or csv"),
};

const cli_command cli_d2c = {
    .name = "d2c",
    .summary = "continuous model of a sampled one: zoh, tustin, prewarp",
    .intro =
        "The continuous system whose sampling, by the method given, is the "
        "discrete system of FILE.json: the inverse of kiwi c2d for these "
        "methods.",
    .outro =
        "A sampled system with an eigenvalue on the closed negative real "
        "axis (zoh) or at -1 (tustin, prewarp) has no continuous original: "
        "exit 2.",
    .options = cli_d2c_options,
    .option_count = CLI_LENGTH(cli_d2c_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_d2c_run,
    .max_states = CLI_MAX_STATES,
};
