/*
 * `kiwi body-law`: the Kiwi robot's ready body-velocity controller
 * (kiwi_body_law, kiwi/control_laws.h) as a system, for kiwi loop, kiwi plot
 * --kind loop, kiwi feedback or robot software that reads JSON.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "kiwi/control_laws.h"

kiwi_body_options cli_body_options(const cli_options *options,
                                   const char *design) {
  kiwi_body_options o = KIWI_BODY_OPTIONS_INIT;
  if (design != NULL) {
    o.design = strcmp(design, "pi") == 0    ? KIWI_BODY_PI
               : strcmp(design, "lqg") == 0 ? KIWI_BODY_LQG
                                            : KIWI_BODY_LQI;
  }
  o.bandwidth = options->has_bandwidth ? options->bandwidth : o.bandwidth;
  o.speed_noise =
      options->has_speed_noise ? options->speed_noise : o.speed_noise;
  o.voltage_noise =
      options->has_voltage_noise ? options->voltage_noise : o.voltage_noise;
  return o;
}

static int cli_body_law_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *params = NULL;
  kiwi_lti *law = NULL;
  kiwi_body_options o = cli_body_options(options, options->design);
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

/* `kiwi body-law`: the options. */
static const cli_option cli_body_law_options[] = {
    CLI_WORD("--design", "pi|lqi|lqg", design, cli_designs,
             "--design is pi, lqi or lqg, not", 0,
             "pi: inverse kinematics and a PI per wheel on its speed, tuned "
             "from the model (crossover --bandwidth); lqi (the default): "
             "LQR with integral action on the coupled speed model, "
             "measuring wheel speeds and currents; lqg: the LQI gains on a "
             "Kalman estimate from the wheel speeds alone"),
    CLI_OPT_TS(0, "the sampling time in s (default 0.001)"),
    CLI_NUMBER("--bandwidth", "W", bandwidth, 0.0, DBL_MAX, 1,
               "--bandwidth needs a frequency > 0 in rad/s, not", 0,
               "pi: the crossover in rad/s (default 5 x the slowest "
               "mechanical pole)"),
    CLI_NUMBER("--speed-noise", "S", speed_noise, 0.0, DBL_MAX, 1,
               "--speed-noise needs a deviation > 0 in rad/s, not", 0,
               "lqg: the measurement noise's standard deviation in rad/s "
               "(default 0.05)"),
    CLI_NUMBER("--voltage-noise", "V", voltage_noise, 0.0, DBL_MAX, 1,
               "--voltage-noise needs a deviation > 0 in V, not", 0,
               "lqg: the process noise's standard deviation in V (default "
               "0.5)"),
    CLI_OPT_PARAMS(0, "the robot's parameter file (default: the built-in "
                      "MOGI Ethon)"),
    CLI_OPT_FORMAT("text (default), json (reads back with --controller and "
                   "--system) or csv"),
};

const cli_command cli_body_law = {
    .name = "body-law",
    .summary =
        "the robot's body-velocity controller (PI, LQI, LQG) as a system",
    .intro = "The body-velocity controller of the robot of FILE (default: the "
             "built-in Ethon) sampled every T s: inputs the references r_v_xi, "
             "r_v_eta (m/s) and r_omega (rad/s), then the model's outputs "
             "(12 for a Kiwi, 3 N + 3 for a layout of N wheels); outputs the "
             "voltages u_1..u_N. The JSON reads back with "
             "--controller (kiwi loop, kiwi plot --kind loop) and --system.",
    .options = cli_body_law_options,
    .option_count = CLI_LENGTH(cli_body_law_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_body_law_run,
};
