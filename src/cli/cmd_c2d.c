/*
 * `kiwi c2d`: a sampled model, in the form `--system` reads back.
 */
#include <stdio.h>

#include "cli.h"

static const char cli_c2d_usage[] =
    "Usage: kiwi c2d --ts T [--method M] [--prewarp W0]\n"
    "                [--params FILE | --system FILE.json]\n"
    "                [--format text|json]\n"
    "\n"
    "Samples the continuous Kiwi model of FILE (default: the built-in MOGI\n"
    "Ethon), or any continuous system given as JSON, every T seconds.\n"
    "\n"
    "  --ts T        sampling time in s (> 0), required\n"
    "  --method M    zoh (default), foh, tustin, prewarp, matched, impulse,\n"
    "                euler or backward (see docs/sampling.md)\n"
    "  --prewarp W0  the frequency in rad/s (0 < W0 < pi/T) that prewarp "
    "keeps\n"
    "                exact; required with --method prewarp, refused otherwise\n"
    "  --format F    text (default), or json: the keys of kiwi model --format\n"
    "                json (\"A\", \"B\", \"C\", \"D\", \"ts\", \"states\", "
    "...) and\n"
    "                \"method\", so that the output reads back with --system\n"
    "\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n";

static int cli_c2d_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL, *sampled = NULL;
  kiwi_c2d_options c2d = KIWI_C2D_OPTIONS_INIT;
  int status = KIWI_OK;
  if (options->method != NULL) {
    status = kiwi_c2d_method_parse(options->method, &c2d.method, &err);
  }
  c2d.prewarp = options->prewarp;
  if (status == KIWI_OK) {
    status = cli_load_system(options, &sys, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_c2d(&sampled, sys, options->ts, &c2d, &err);
  }
  if (status == KIWI_OK) {
    status = cli_print_system(sampled, options->format, cli_source(options),
                              kiwi_c2d_method_name(c2d.method), &err);
  }
  kiwi_lti_free(sampled);
  kiwi_lti_free(sys);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

const cli_command cli_c2d = {"c2d",
                             "sampled (discrete) model: " KIWI_C2D_METHOD_LIST,
                             cli_c2d_usage,
                             KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON |
                                 KIWI_FORMAT_CSV,
                             KIWI_FORMAT_TEXT,
                             KIWI_OPT_PARAMS | KIWI_OPT_SYSTEM | KIWI_OPT_C2D,
                             cli_c2d_run,
                             CLI_MAX_STATES};
