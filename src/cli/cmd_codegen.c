/*
 * `kiwi codegen`: the sampled plant or a designed body-velocity law as a
 * self-contained C99 source and header pair for firmware
 * (codegen_write.c).
 */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "kiwi/control_laws.h"

/* A C identifier of 1 to 40 characters, so that NAME_STATES and the rest
 * are identifiers too. */
static int cli_identifier(const char *name) {
  size_t length = strlen(name);
  if (length == 0 || length > 40 || isdigit((unsigned char)name[0])) {
    return 0;
  }
  for (size_t k = 0; k < length; ++k) {
    if (!isalnum((unsigned char)name[k]) && name[k] != '_') {
      return 0;
    }
  }
  return 1;
}

/* The plant of the options sampled at --ts (a discrete --system as it
 * is, when its sampling time is --ts). */
static int cli_codegen_plant(const cli_options *options, kiwi_lti **out,
                             char *what, size_t size, kiwi_error *err) {
  kiwi_c2d_options c2d = KIWI_C2D_OPTIONS_INIT;
  int status = options->method != NULL
                   ? kiwi_c2d_method_parse(options->method, &c2d.method, err)
                   : KIWI_OK;
  c2d.prewarp = options->prewarp;
  kiwi_lti *sys = NULL;
  if (status == KIWI_OK) {
    status = cli_load_system(options, &sys, err);
  }
  double ts = status == KIWI_OK ? kiwi_lti_ts(sys) : 0.0;
  if (status == KIWI_OK && ts != 0.0 && ts != options->ts) {
    status = cli_error(err, KIWI_EARG,
                       "--system is sampled every %.17g s, not --ts %.17g", ts,
                       options->ts);
  } else if (status == KIWI_OK && ts != 0.0) {
    status = kiwi_lti_copy(out, sys, err);
  } else if (status == KIWI_OK) {
    status = kiwi_lti_c2d(out, sys, options->ts, &c2d, err);
  }
  (void)snprintf(what, size, "the plant: the model of %s, %s at %.17g s",
                 cli_source(options),
                 ts != 0.0 ? "sampled as given"
                           : kiwi_c2d_method_name(c2d.method),
                 options->ts);
  kiwi_lti_free(sys);
  return status;
}

/* The body-velocity law of --law (kiwi_body_law), as kiwi body-law makes
 * it. */
static int cli_codegen_law(const cli_options *options, kiwi_lti **out,
                           char *what, size_t size, kiwi_error *err) {
  if (options->system_path != NULL) {
    return cli_error(err, KIWI_EARG,
                     "--law %s designs from a robot's --params, not a "
                     "--system (--law plant writes any system)",
                     options->law);
  }
  kiwi_body_options o = cli_body_options(options, options->law);
  kiwi_params *params = NULL;
  int status = cli_load_params(options, &params, err);
  if (status == KIWI_OK) {
    status = kiwi_body_law(out, params, options->ts, &o, err);
  }
  (void)snprintf(what, size,
                 "the %s body-velocity law of %s at %.17g s (kiwi body-law "
                 "--design %s; bandwidth %g rad/s, speed noise %g rad/s, "
                 "voltage noise %g V, 0 = the defaults)",
                 options->law, cli_source(options), options->ts, options->law,
                 options->has_bandwidth ? options->bandwidth : 0.0,
                 options->has_speed_noise ? options->speed_noise : 0.0,
                 options->has_voltage_noise ? options->voltage_noise : 0.0);
  kiwi_params_free(params);
  return status;
}

/* --limit's anti-windup gain W of the law (kiwi_lti_antiwindup), malloc'd
 * into *w. */
static int cli_codegen_antiwindup(const cli_options *options,
                                  const kiwi_lti *law, double **w,
                                  kiwi_error *err) {
  if (strcmp(options->law, "plant") == 0) {
    return cli_error(err, KIWI_EARG,
                     "--limit clips a law's voltages: it needs --law pi, lqi "
                     "or lqg, not plant");
  }
  size_t count = kiwi_lti_state_count(law) * kiwi_lti_output_count(law);
  *w = malloc((count + 1) * sizeof(double));
  if (*w == NULL) {
    return cli_error(err, KIWI_ENOMEM, "cannot allocate the gain W");
  }
  double radius = 0.0;
  return kiwi_lti_antiwindup(law, *w, count, &radius, err);
}

static int cli_codegen_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  if (!cli_identifier(options->prefix)) {
    fprintf(stderr,
            "kiwi codegen: --prefix '%s': a C identifier of 1 to 40 letters, "
            "digits and '_', not starting with a digit\n",
            options->prefix);
    return KIWI_EXIT_USAGE;
  }
  char what[1400];
  kiwi_lti *sys = NULL;
  int status = strcmp(options->law, "plant") == 0
                   ? cli_codegen_plant(options, &sys, what, sizeof what, &err)
                   : cli_codegen_law(options, &sys, what, sizeof what, &err);
  double *w = NULL;
  if (status == KIWI_OK && options->has_limit) {
    status = cli_codegen_antiwindup(options, sys, &w, &err);
  }
  cli_codegen_spec spec = {sys,
                           options->prefix,
                           options->single,
                           what,
                           options->has_limit ? options->limit : 0.0,
                           w};
  if (status == KIWI_OK) {
    status = cli_codegen_write(&spec, options->out_path, &err);
  }
  free(w);
  if (status == KIWI_OK) {
    fprintf(stderr, "kiwi codegen: wrote %s/%s.h and %s/%s.c\n",
            options->out_path, options->prefix, options->out_path,
            options->prefix);
  }
  kiwi_lti_free(sys);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

/* `kiwi codegen`: the options. */
static const cli_option cli_codegen_options[] = {
    CLI_WORD("--law", "plant|pi|lqi|lqg", law, cli_laws,
             "--law is plant, pi, lqi or lqg, not", CLI_REQUIRED,
             "plant: the model sampled at T (in: the voltages, out: the "
             "model's outputs); pi, lqi, lqg: the body-velocity law of "
             "kiwi body-law --design (in: the references, then the "
             "measurements; out: the voltages)"),
    CLI_OPT_TS(CLI_REQUIRED, "the sampling time in s"),
    CLI_TEXT("--out", "DIR", out_path, "empty folder name for", CLI_REQUIRED,
             "the folder to write NAME.h and NAME.c into (made if missing)"),
    CLI_TEXT("--prefix", "NAME", prefix, "empty name for", CLI_REQUIRED,
             "the C prefix of every name: NAME_STATES, NAME_state, "
             "NAME_init, NAME_step"),
    CLI_FLAG("--float", single, 0,
             "float constants and arithmetic (single-precision FPUs) "
             "instead of double"),
    CLI_NUMBER("--limit", "V", limit, 0.0, DBL_MAX, 1,
               "--limit needs a voltage > 0 in V, not", 0,
               "a law: clip each voltage to +-V and pull the law's state "
               "back while one is clipped (anti-windup W = C^+, "
               "kiwi_lti_antiwindup; as kiwi_core_law_step)"),
    CLI_OPT_METHOD("M", "plant: the sampling method (default zoh; "
                        "docs/sampling.md)"),
    CLI_OPT_PREWARP("plant: the frequency in rad/s that --method prewarp "
                    "keeps exact"),
    CLI_NUMBER("--bandwidth", "W", bandwidth, 0.0, DBL_MAX, 1,
               "--bandwidth needs a frequency > 0 in rad/s, not", 0,
               "pi: the crossover in rad/s (as kiwi body-law)"),
    CLI_NUMBER("--speed-noise", "S", speed_noise, 0.0, DBL_MAX, 1,
               "--speed-noise needs a deviation > 0 in rad/s, not", 0,
               "lqg: the measurement noise in rad/s (as kiwi body-law)"),
    CLI_NUMBER("--voltage-noise", "V", voltage_noise, 0.0, DBL_MAX, 1,
               "--voltage-noise needs a deviation > 0 in V, not", 0,
               "lqg: the process noise in V (as kiwi body-law)"),
    CLI_OPT_MODEL,
};

const cli_command cli_codegen = {
    .name = "codegen",
    .summary = "the sampled plant or a body-velocity law as C99 for firmware",
    .intro = "Writes DIR/NAME.h and DIR/NAME.c: a self-contained C99 pair "
             "(no allocation, no library call) with the sizes NAME_STATES, "
             "NAME_INPUTS, NAME_OUTPUTS, a NAME_state struct, NAME_init "
             "(the state zero) and NAME_step(s, in, out), which computes "
             "out = C x + D in and then x = A x + B in, in double or with "
             "--float in float. The plant is the model of FILE (default: "
             "the built-in Ethon) or a --system sampled at T; a law is the "
             "robot's body-velocity controller as kiwi body-law designs it.",
    .options = cli_codegen_options,
    .option_count = CLI_LENGTH(cli_codegen_options),
    .formats = KIWI_FORMAT_TEXT,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_codegen_run,
};
