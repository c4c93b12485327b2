/*
 * `kiwi body-law`: the Kiwi robot's ready body-velocity controller
 * (kiwi_body_law, kiwi/control_laws.h) as a system, for kiwi loop, kiwi plot
 * --kind loop, kiwi feedback or robot software that reads JSON.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "kiwi/control_laws.h"

static const char cli_body_law_usage[] =
    "Usage: kiwi body-law [--design pi|lqi|lqg] [--ts T] [--bandwidth W]\n"
    "                     [--speed-noise S] [--voltage-noise V] [--params "
    "FILE]\n"
    "                     [--format text|json|csv]\n"
    "\n"
    "The body-velocity controller of the robot of FILE (default: the\n"
    "built-in Ethon) sampled every T s (default 0.001): inputs the\n"
    "references r_v_xi, r_v_eta (m/s) and r_omega (rad/s), then the model's\n"
    "12 outputs; outputs the voltages u_1..u_3. The JSON reads back with\n"
    "--controller (kiwi loop, kiwi plot --kind loop) and --system.\n"
    "\n"
    "  --design pi    inverse kinematics and a PI per wheel on its speed,\n"
    "                 tuned from the model (crossover --bandwidth, rad/s;\n"
    "                 default 5 x the slowest mechanical pole)\n"
    "  --design lqi   LQR with integral action on the coupled speed model,\n"
    "                 measuring wheel speeds and currents (the default)\n"
    "  --design lqg   the LQI gains on a Kalman estimate from the wheel\n"
    "                 speeds alone: --speed-noise (rad/s, default 0.05) and\n"
    "                 --voltage-noise (V, default 0.5) are the standard\n"
    "                 deviations of the measurement and process noise\n"
    "\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n";

static int cli_body_law_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *params = NULL;
  kiwi_lti *law = NULL;
  kiwi_body_options o = KIWI_BODY_OPTIONS_INIT;
  if (options->design != NULL) {
    o.design = strcmp(options->design, "pi") == 0    ? KIWI_BODY_PI
               : strcmp(options->design, "lqg") == 0 ? KIWI_BODY_LQG
                                                     : KIWI_BODY_LQI;
  }
  o.bandwidth = options->has_bandwidth ? options->bandwidth : o.bandwidth;
  o.speed_noise =
      options->has_speed_noise ? options->speed_noise : o.speed_noise;
  o.voltage_noise =
      options->has_voltage_noise ? options->voltage_noise : o.voltage_noise;
  int status = cli_load_params(options, &params, &err);
  if (status == KIWI_OK) {
    status = kiwi_body_law(&law, params, options->has_ts ? options->ts : 0.001,
                           &o, &err);
  }
  if (status == KIWI_OK) {
    status =
        cli_print_system(law, options->format, cli_source(options), NULL, &err);
  }
  kiwi_lti_free(law);
  kiwi_params_free(params);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

const cli_command cli_body_law = {
    "body-law",
    "the robot's body-velocity controller (PI, LQI, LQG) as a system",
    cli_body_law_usage,
    KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV,
    KIWI_FORMAT_TEXT,
    KIWI_OPT_PARAMS | KIWI_OPT_BODY,
    cli_body_law_run,
    0};
