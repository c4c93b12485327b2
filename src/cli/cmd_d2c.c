/*
 * `kiwi d2c`: the continuous system a sampled one came from, in the form
 * `--system` reads back.
 */
#include <stdio.h>

#include "cli.h"

static const char cli_d2c_usage[] =
    "Usage: kiwi d2c --system FILE.json [--method zoh|tustin|prewarp]\n"
    "                [--prewarp W0] [--format text|json|csv]\n"
    "\n"
    "The continuous system whose sampling, by the method given, is the\n"
    "discrete system of FILE.json (\"ts\" > 0, as 'kiwi c2d --format json'\n"
    "writes it): the inverse of kiwi c2d for these methods.\n"
    "\n"
    "  --method M    zoh (default: the matrix logarithm), tustin, or prewarp\n"
    "                (Tustin prewarped at W0)\n"
    "  --prewarp W0  the frequency in rad/s (0 < W0 < pi/T) the sampling was\n"
    "                prewarped at; required with --method prewarp\n"
    "  --format F    text (default), json (the keys of kiwi model --format\n"
    "                json, ts 0) or csv\n"
    "\n"
    "A sampled system with an eigenvalue on the closed negative real axis\n"
    "(zoh) or at -1 (tustin, prewarp) has no continuous original: exit 2.\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n";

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

const cli_command cli_d2c = {
    "d2c",
    "continuous model of a sampled one: zoh, tustin, prewarp",
    cli_d2c_usage,
    KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV,
    KIWI_FORMAT_TEXT,
    KIWI_OPT_SYSTEM | KIWI_OPT_D2C,
    cli_d2c_run,
    CLI_MAX_STATES};
