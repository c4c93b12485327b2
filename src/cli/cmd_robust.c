/*
 * `kiwi margin` and `kiwi norm`: stability margins of one loop and the
 * size of a system (kiwi/margin.h, kiwi/norm.h).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char cli_margin_usage[] =
    "Usage: kiwi margin --input J --output I [--params FILE | --system "
    "FILE.json]\n"
    "                   [--format text|json]\n"
    "\n"
    "Gain, phase and delay margins of the pair from input J to output I (a\n"
    "name such as u_1 / dphi_1, or a 1-based index; both may be left out "
    "for\n"
    "a SISO system) taken as a loop closed with unity negative feedback.\n"
    "The gain margin is read at w_gain, the phase crossover where the phase\n"
    "is -180 deg (MATLAB's Wcg); the phase margin at w_phase, the gain\n"
    "crossover where |L| = 1 (MATLAB's Wcp); the delay margin is the least\n"
    "phase margin over all gain crossovers divided by their frequency.\n"
    "Crossings are computed as zeros, not only searched on a grid\n"
    "(docs/control.md).\n"
    "JSON: {\"gain_margin_db\": g, \"phase_margin_deg\": p, \"w_gain\": wg,\n"
    "\"w_phase\": wp, \"delay_margin\": d} (rad/s, s); null where a margin "
    "is\n"
    "infinite (no crossing) and at its frequency.\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n";

static const char cli_norm_usage[] =
    "Usage: kiwi norm [--kind h2|hinf] [--params FILE | --system FILE.json]\n"
    "                 [--format text|json]\n"
    "\n"
    "The H2 norm (SLICOT AB13BD) or the H-infinity norm and the frequency "
    "of\n"
    "its peak (SLICOT AB13DD; the default). An unstable system, and a\n"
    "continuous one with D != 0 for H2, has an infinite norm (\"inf\").\n"
    "JSON: {\"h2\": x} or {\"hinf\": x, \"w_peak\": w}.\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n";

/* A value for JSON: null where it is not finite (no crossing). */
static void cli_margin_number(double value) {
  if (isfinite(value)) {
    printf("%.17g", value);
  } else {
    fputs("null", stdout);
  }
}

static int cli_margin_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  int status = cli_load_system(options, &sys, &err);
  size_t input = 0, output = 0;
  if (status == KIWI_OK) {
    int siso =
        kiwi_lti_input_count(sys) == 1 && kiwi_lti_output_count(sys) == 1;
    if ((options->signal_input == NULL || options->signal_output == NULL) &&
        !siso) {
      kiwi_lti_free(sys);
      fputs("kiwi margin: --input J and --output I are required for a MIMO "
            "system\nTry 'kiwi margin --help'.\n",
            stderr);
      return KIWI_EXIT_USAGE;
    }
    if (options->signal_input != NULL) {
      status = cli_signal(sys, KIWI_LTI_INPUT, options->signal_input, "--input",
                          &input, &err);
    }
    if (status == KIWI_OK && options->signal_output != NULL) {
      status = cli_signal(sys, KIWI_LTI_OUTPUT, options->signal_output,
                          "--output", &output, &err);
    }
  }
  kiwi_margins m = KIWI_MARGINS_INIT;
  if (status == KIWI_OK) {
    status = kiwi_lti_margin(sys, input, output, &m, &err);
  }
  if (status == KIWI_OK && options->format == KIWI_FORMAT_JSON) {
    const double values[5] = {m.gain_margin_db, m.phase_margin, m.w_gain,
                              m.w_phase, m.delay_margin};
    const char *keys[5] = {"gain_margin_db", "phase_margin_deg", "w_gain",
                           "w_phase", "delay_margin"};
    fputs("{", stdout);
    for (int k = 0; k < 5; ++k) {
      printf("%s\n  \"%s\": ", k == 0 ? "" : ",", keys[k]);
      cli_margin_number(values[k]);
    }
    fputs("\n}\n", stdout);
  } else if (status == KIWI_OK) {
    printf("Margins of %s -> %s (%s)\n",
           kiwi_lti_name(sys, KIWI_LTI_INPUT, input),
           kiwi_lti_name(sys, KIWI_LTI_OUTPUT, output), cli_source(options));
    /* a margin without its crossing says so, not "inf dB at nan rad/s" */
    if (isfinite(m.gain_margin_db)) {
      printf("  gain margin   %.6g dB at %.6g rad/s (phase crossover)\n",
             m.gain_margin_db, m.w_gain);
    } else {
      printf("  gain margin   infinite (no phase crossover)\n");
    }
    if (isfinite(m.phase_margin)) {
      printf("  phase margin  %.6g deg at %.6g rad/s (gain crossover)\n",
             m.phase_margin, m.w_phase);
    } else {
      printf("  phase margin  infinite (no gain crossover)\n");
    }
    if (isfinite(m.delay_margin)) {
      printf("  delay margin  %.6g s\n", m.delay_margin);
    } else {
      printf("  delay margin  infinite\n");
    }
  }
  kiwi_lti_free(sys);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

static int cli_norm_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  int status = cli_load_system(options, &sys, &err);
  int h2 = options->norm_kind != NULL && strcmp(options->norm_kind, "h2") == 0;
  double value = 0.0, peak = 0.0;
  if (status == KIWI_OK) {
    status = h2 ? kiwi_lti_norm_h2(sys, &value, &err)
                : kiwi_lti_norm_hinf(sys, &value, &peak, &err);
  }
  if (status == KIWI_OK && options->format == KIWI_FORMAT_JSON) {
    printf("{\n  \"%s\": ", h2 ? "h2" : "hinf");
    cli_json_number(stdout, value);
    if (!h2) {
      fputs(",\n  \"w_peak\": ", stdout);
      cli_json_number(stdout, peak);
    }
    fputs("\n}\n", stdout);
  } else if (status == KIWI_OK) {
    if (h2) {
      printf("H2 norm of %s: %.10g\n", cli_source(options), value);
    } else {
      printf("H-infinity norm of %s: %.10g at %.6g rad/s\n",
             cli_source(options), value, peak);
    }
  }
  kiwi_lti_free(sys);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

const cli_command cli_margin = {
    "margin",         "gain, phase and delay margins of one loop",
    cli_margin_usage, KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    KIWI_FORMAT_TEXT, KIWI_OPT_PARAMS | KIWI_OPT_SYSTEM | KIWI_OPT_MARGIN,
    cli_margin_run,   CLI_MAX_STATES};

const cli_command cli_norm = {
    "norm",           "H2 or H-infinity norm",
    cli_norm_usage,   KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    KIWI_FORMAT_TEXT, KIWI_OPT_PARAMS | KIWI_OPT_SYSTEM | KIWI_OPT_NORM,
    cli_norm_run,     CLI_MAX_STATES};
