/*
 * `kiwi c2d`: a sampled model, in the form `--system` reads back.
 */
#include <stdio.h>

#include "cli.h"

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

/* `kiwi c2d`: the options. */
static const cli_option cli_c2d_options[] = {
    CLI_OPT_TS(CLI_REQUIRED, "sampling time in s (> 0)"),
    CLI_OPT_METHOD("M", "zoh (default), foh, tustin, prewarp, matched, "
                        "impulse, euler or backward (docs/sampling.md)"),
    CLI_OPT_PREWARP("the frequency in rad/s (0 < W0 < pi/T) that prewarp "
                    "keeps exact; required with --method prewarp, refused "
                    "otherwise"),
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("text (default); json: the keys of kiwi model --format "
                   "json (\"A\", \"B\", \"C\", \"D\", \"ts\", "
                   "\"states\", ..) and \"method\", so that the output "
                   "reads back with --system; csv: as kiwi model's"),
};

const cli_command cli_c2d = {
    .name = "c2d",
    .summary = "sampled (discrete) model: " KIWI_C2D_METHOD_LIST,
    .intro = "Samples the continuous model of FILE (a Kiwi or any layout) "
             "(default: the built-in "
             "MOGI Ethon), or any continuous system given as JSON, every T "
             "seconds.",
    .options = cli_c2d_options,
    .option_count = CLI_LENGTH(cli_c2d_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_c2d_run,
    .max_states = CLI_MAX_STATES,
};
