/*
 * `kiwi feedback`: a system closed by a controller (kiwi/connect.h),
 * printed as a system.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static int cli_feedback_run(const cli_options *options) {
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

/* `kiwi feedback`: the options. */
static const cli_option cli_feedback_options[] = {
    CLI_OPT_CONTROLLER(CLI_REQUIRED, "the controller, a system as JSON"),
    CLI_NUMBER("--sign", "-1|+1", sign, -1.0, 1.0, 0, "--sign is -1 or +1, not",
               0, "u = v + sign z (default -1: negative feedback)"),
    CLI_TEXT("--inputs", "J,..", fb_inputs, "empty value for", 0,
             "the plant's inputs the controller's outputs enter (names or "
             "1-based indices; default all)"),
    CLI_TEXT("--outputs", "I,..", fb_outputs, "empty value for", 0,
             "the plant's outputs that drive the controller (default all)"),
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("text (default), json (reads back with --system) or "
                   "csv"),
};

const cli_command cli_feedback = {
    .name = "feedback",
    .summary = "the system closed by a controller, as a system",
    .intro = "The plant (the model of FILE (a Kiwi or any layout), default the "
             "built-in Ethon, or "
             "any --system) with the controller C.json around it: the plant's "
             "outputs --outputs drive the controller, whose outputs enter the "
             "plant's inputs --inputs as u = v + sign z. The closed loop has "
             "the plant's inputs and outputs.",
    .options = cli_feedback_options,
    .option_count = CLI_LENGTH(cli_feedback_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_feedback_run,
};
