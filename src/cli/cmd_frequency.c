/*
 * `kiwi bode` and `kiwi nyquist`: the frequency response of every
 * input-output pair on a given or logarithmic grid.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "kiwi/grid.h"

static void cli_json_cube(FILE *out, const char *key, const double *data,
                          size_t p, size_t m, size_t count) {
  fprintf(out, ",\n  \"%s\": [", key);
  for (size_t i = 0; i < p; ++i) {
    fputs(i ? ",\n    [" : "\n    [", out);
    for (size_t j = 0; j < m; ++j) {
      fputs(j ? ",\n      [" : "\n      [", out);
      for (size_t k = 0; k < count; ++k) {
        fputs(k ? ", " : "", out);
        cli_json_number(out, data[(i * m + j) * count + k]);
      }
      fputc(']', out);
    }
    fputs("\n    ]", out);
  }
  fputs("\n  ]", out);
}

static void cli_response_print(const kiwi_lti *sys, const cli_response *r,
                               cli_format format) {
  FILE *out = stdout;
  size_t p = kiwi_lti_output_count(sys), m = kiwi_lti_input_count(sys);
  if (format == KIWI_FORMAT_JSON) {
    fputs("{\n  \"w\": [", out);
    for (size_t k = 0; k < r->count; ++k) {
      fprintf(out, "%s%.17g", k ? ", " : "", r->w[k]);
    }
    fputs("],\n  \"outputs\": ", out);
    cli_json_names(out, sys, KIWI_LTI_OUTPUT, 0);
    fputs(",\n  \"inputs\": ", out);
    cli_json_names(out, sys, KIWI_LTI_INPUT, 0);
    cli_json_cube(out, "re", r->re, p, m, r->count);
    cli_json_cube(out, "im", r->im, p, m, r->count);
    cli_json_cube(out, "mag_db", r->mag, p, m, r->count);
    cli_json_cube(out, "phase_deg", r->phase, p, m, r->count);
    fputs("\n}\n", out);
    return;
  }
  fputs("output,input,w,re,im,mag_db,phase_deg\n", out);
  for (size_t i = 0; i < p; ++i) {
    for (size_t j = 0; j < m; ++j) {
      for (size_t k = 0; k < r->count; ++k) {
        size_t at = (i * m + j) * r->count + k;
        fprintf(out, "%s,%s,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                kiwi_lti_name(sys, KIWI_LTI_OUTPUT, i),
                kiwi_lti_name(sys, KIWI_LTI_INPUT, j), r->w[k], r->re[at],
                r->im[at], r->mag[at], r->phase[at]);
      }
    }
  }
}

static int cli_frequency_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  cli_response r;
  memset(&r, 0, sizeof r);
  int status = cli_load_system(options, &sys, &err);
  if (status == KIWI_OK) {
    status = cli_respond(sys, options, &r, &err);
  }
  if (status == KIWI_OK) {
    cli_response_print(sys, &r, options->format);
  }
  free(r.w);
  free(r.re);
  kiwi_lti_free(sys);
  if (status == KIWI_EARG && err.message[0] == '\0') {
    return KIWI_EXIT_USAGE; /* a --w entry, reported already */
  }
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

/* `kiwi bode` and `kiwi nyquist`: the options. */
static const cli_option cli_frequency_options[] = {
    CLI_OPT_MODEL,
    CLI_OPT_FREQUENCIES,
    CLI_OPT_FORMAT("csv (default): output,input,w,re,im,mag_db,phase_deg, one "
                   "row per pair and frequency; json: {\"w\": [..], \"re\": R, "
                   "\"im\": I, \"mag_db\": M, \"phase_deg\": P}, each indexed "
                   "[output][input][w], with \"outputs\" and \"inputs\" "
                   "(names)"),
};

const cli_command cli_bode = {
    .name = "bode",
    .summary = "frequency response as magnitude (dB) and phase (deg)",
    .intro = "The frequency response H(jw) (H(e^(jwT)) for a discrete system) "
             "of every input-output pair of the model of FILE (a Kiwi or any "
             "layout) (default: "
             "the built-in MOGI Ethon) or of any system given as JSON, as "
             "magnitude and phase (Bode plot).",
    .outro = "Magnitudes are in dB, phases in degrees, unwrapped along w. A "
             "response that is exactly 0 has mag_db -inf (null in JSON).",
    .exit_note = "(a frequency at a pole of the system is bad input)",
    .options = cli_frequency_options,
    .option_count = CLI_LENGTH(cli_frequency_options),
    .formats = KIWI_FORMAT_CSV | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_CSV,
    .run = cli_frequency_run,
    .max_states = CLI_MAX_STATES,
};

const cli_command cli_nyquist = {
    .name = "nyquist",
    .summary = "frequency response as real and imaginary parts",
    .intro = "The frequency response H(jw) (H(e^(jwT)) for a discrete system) "
             "of every input-output pair of the model of FILE (a Kiwi or any "
             "layout) (default: "
             "the built-in MOGI Ethon) or of any system given as JSON, as real "
             "and imaginary parts (Nyquist plot).",
    .outro = "Magnitudes are in dB, phases in degrees, unwrapped along w. A "
             "response that is exactly 0 has mag_db -inf (null in JSON).",
    .exit_note = "(a frequency at a pole of the system is bad input)",
    .options = cli_frequency_options,
    .option_count = CLI_LENGTH(cli_frequency_options),
    .formats = KIWI_FORMAT_CSV | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_CSV,
    .run = cli_frequency_run,
    .max_states = CLI_MAX_STATES,
};
