/*
 * `kiwi margin` and `kiwi norm`: stability margins of one loop and the
 * size of a system (kiwi/margin.h, kiwi/norm.h).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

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

/* `kiwi margin`: the options. */
static const cli_option cli_margin_options[] = {
    CLI_TEXT("--input", "J", signal_input, "empty value for", 0,
             "the loop's input: a name such as u_1, or a 1-based index "
             "(may be left out for a SISO system)"),
    CLI_TEXT("--output", "I", signal_output, "empty value for", 0,
             "the loop's output: a name such as dphi_1, or a 1-based index"),
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("text (default), or json: {\"gain_margin_db\": g, "
                   "\"phase_margin_deg\": p, \"w_gain\": wg, \"w_phase\": "
                   "wp, \"delay_margin\": d} (rad/s, s); null where a "
                   "margin is infinite (no crossing) and at its frequency"),
};

const cli_command cli_margin = {
    .name = "margin",
    .summary = "gain, phase and delay margins of one loop",
    .intro = "Gain, phase and delay margins of the pair from input J to output "
             "I taken as a loop closed with unity negative feedback. The gain "
             "margin is read at w_gain, the phase crossover where the phase is "
             "-180 deg (MATLAB's Wcg); the phase margin at w_phase, the gain "
             "crossover where |L| = 1 (MATLAB's Wcp); the delay margin is the "
             "least phase margin over all gain crossovers divided by their "
             "frequency. Crossings are computed as zeros, not only searched on "
             "a grid (docs/control.md).",
    .options = cli_margin_options,
    .option_count = CLI_LENGTH(cli_margin_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_margin_run,
    .max_states = CLI_MAX_STATES,
};

/* `kiwi norm`: the options. */
static const cli_option cli_norm_options[] = {
    CLI_WORD("--kind", "h2|hinf", norm_kind, cli_norms,
             "--kind is h2 or hinf, not", 0,
             "the H2 norm (SLICOT AB13BD) or the H-infinity norm and the "
             "frequency of its peak (SLICOT AB13DD; the default)"),
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("text (default), or json: {\"h2\": x} or {\"hinf\": x, "
                   "\"w_peak\": w}"),
};

const cli_command cli_norm = {
    .name = "norm",
    .summary = "H2 or H-infinity norm",
    .intro = "The H2 or H-infinity norm of the system. An unstable system, and "
             "a continuous one with D != 0 for H2, has an infinite norm "
             "(\"inf\").",
    .options = cli_norm_options,
    .option_count = CLI_LENGTH(cli_norm_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_norm_run,
    .max_states = CLI_MAX_STATES,
};
