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

#define CLI_FREQUENCY_USAGE(name, what)                                        \
  "Usage: kiwi " name " [--params FILE | --system FILE.json]\n"                \
  "                  [--w W1,W2,... | --w-min A --w-max B] [--points N]\n"     \
  "                  [--format csv|json]\n"                                    \
  "\n"                                                                         \
  "The frequency response H(jw) (H(e^(jwT)) for a discrete system) of every\n" \
  "input-output pair of the Kiwi model of FILE (default: the built-in MOGI\n"  \
  "Ethon) or of any system given as JSON, " what ".\n"                         \
  "\n"                                                                         \
  "  --w LIST         the frequencies, rad/s, separated by commas\n"           \
  "  --w-min, --w-max a range in rad/s, log-spaced (default: two decades\n"    \
  "                   around the poles' and zeros' magnitudes, and up to "     \
  "the\n"                                                                      \
  "                   Nyquist frequency pi/T for a discrete system)\n"         \
  "  --points N       points of the range (default 400)\n"                     \
  "  --format F       csv (default): output,input,w,re,im,mag_db,phase_deg\n"  \
  "                   one row per pair and frequency; or json:\n"              \
  "                   {\"w\": [..], \"re\": R, \"im\": I, \"mag_db\": M,\n"    \
  "                   \"phase_deg\": P}, each indexed [output][input][w],\n"   \
  "                   with \"outputs\" and \"inputs\" (names)\n"               \
  "\n"                                                                         \
  "Magnitudes are in dB, phases in degrees, unwrapped along w. A response\n"   \
  "that is exactly 0 has mag_db -inf (null in JSON).\n"                        \
  "Exit status: 0 success, 1 numerical failure, 2 bad input or usage (a\n"     \
  "frequency at a pole of the system is bad input).\n"

static const char cli_bode_usage[] =
    CLI_FREQUENCY_USAGE("bode", "as magnitude and phase (Bode plot)");
static const char cli_nyquist_usage[] = CLI_FREQUENCY_USAGE(
    "nyquist", "as real and imaginary parts (Nyquist plot)");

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

const cli_command cli_bode = {
    "bode",
    "frequency response as magnitude (dB) and phase (deg)",
    cli_bode_usage,
    KIWI_FORMAT_CSV | KIWI_FORMAT_JSON,
    KIWI_FORMAT_CSV,
    KIWI_OPT_PARAMS | KIWI_OPT_SYSTEM | KIWI_OPT_FREQ,
    cli_frequency_run,
    CLI_MAX_STATES};

const cli_command cli_nyquist = {
    "nyquist",         "frequency response as real and imaginary parts",
    cli_nyquist_usage, KIWI_FORMAT_CSV | KIWI_FORMAT_JSON,
    KIWI_FORMAT_CSV,   KIWI_OPT_PARAMS | KIWI_OPT_SYSTEM | KIWI_OPT_FREQ,
    cli_frequency_run, CLI_MAX_STATES};
