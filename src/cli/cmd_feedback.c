/*
 * `kiwi feedback`: a system closed by a controller (kiwi/connect.h),
 * printed as a system.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char cli_feedback_usage[] =
    "Usage: kiwi feedback --controller C.json [--sign -1|+1] [--inputs "
    "J,..]\n"
    "                     [--outputs I,..] [--params FILE | --system "
    "FILE.json]\n"
    "                     [--format text|json|csv]\n"
    "\n"
    "The plant (the Kiwi model of FILE, default the built-in Ethon, or any\n"
    "--system) with the controller C.json around it: the plant's outputs\n"
    "--outputs (names or 1-based indices; default all) drive the "
    "controller,\n"
    "whose outputs enter the plant's inputs --inputs (default all) as u = "
    "v\n"
    "+ sign z (sign -1, negative feedback, by default). The closed loop has\n"
    "the plant's inputs and outputs; the JSON reads back with --system.\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n";

static int cli_feedback_run(const cli_options *options) {
  if (options->controller == NULL) {
    fputs("kiwi feedback: --controller C.json is required\nTry 'kiwi "
          "feedback --help'.\n",
          stderr);
    return KIWI_EXIT_USAGE;
  }
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *plant = NULL, *ctrl = NULL, *loop = NULL;
  size_t *inputs = NULL, *outputs = NULL, r = 0, q = 0;
  int sign = -1;
  int status = KIWI_OK;
  if (options->has_sign) {
    if (options->sign != -1.0 && options->sign != 1.0) {
      status = cli_error(&err, KIWI_EARG, "--sign %g: -1 or +1", options->sign);
    }
    sign = options->sign > 0.0 ? 1 : -1;
  }
  if (status == KIWI_OK) {
    status = cli_load_system(options, &plant, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_load_json(&ctrl, options->controller, &err);
  }
  if (status == KIWI_OK && options->fb_inputs != NULL) {
    status = cli_signal_list(plant, KIWI_LTI_INPUT, options->fb_inputs,
                             "--inputs", &inputs, &r, &err);
  }
  if (status == KIWI_OK && options->fb_outputs != NULL) {
    status = cli_signal_list(plant, KIWI_LTI_OUTPUT, options->fb_outputs,
                             "--outputs", &outputs, &q, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_feedback(&loop, plant, ctrl, sign, inputs, r, outputs, q,
                               &err);
  }
  if (status == KIWI_OK) {
    status = cli_print_system(loop, options->format, cli_source(options), NULL,
                              &err);
  }
  free(inputs);
  free(outputs);
  kiwi_lti_free(loop);
  kiwi_lti_free(ctrl);
  kiwi_lti_free(plant);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

const cli_command cli_feedback = {
    "feedback",         "the system closed by a controller, as a system",
    cli_feedback_usage, KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV,
    KIWI_FORMAT_TEXT,   KIWI_OPT_PARAMS | KIWI_OPT_SYSTEM | KIWI_OPT_FEEDBACK,
    cli_feedback_run,   0};
