/*
 * `kiwi tf` and `kiwi zpk`: every input-output pair as a transfer function
 * (numerator and denominator, highest power first) or in zero-pole-gain
 * form, from the library's per-channel minimal realisations.
 */
#include <math.h>
#include <stdio.h>

#include "cli.h"

static void cli_json_array(FILE *out, const double *values, size_t count) {
  fputc('[', out);
  for (size_t k = 0; k < count; ++k) {
    fputs(k == 0 ? "" : ", ", out);
    cli_json_number(out, values[k]);
  }
  fputc(']', out);
}

void cli_text_polynomial(FILE *out, const double *c, size_t degree, char var) {
  int first = 1;
  for (size_t k = 0; k <= degree; ++k) {
    size_t power = degree - k;
    if (c[k] == 0.0 && !(degree == 0)) {
      continue;
    }
    double magnitude = fabs(c[k]);
    fputs(first ? (c[k] < 0.0 ? "-" : "") : (c[k] < 0.0 ? " - " : " + "), out);
    if (magnitude != 1.0 || power == 0) {
      fprintf(out, "%.6g", magnitude);
      if (power > 0) {
        fputc(' ', out);
      }
    }
    if (power == 1) {
      fputc(var, out);
    } else if (power > 1) {
      fprintf(out, "%c^%zu", var, power);
    }
    first = 0;
  }
}

void cli_text_roots(FILE *out, const double *pairs, size_t count) {
  if (count == 0) {
    fputs("none", out);
  }
  for (size_t k = 0; k < count; ++k) {
    char text[64];
    fprintf(
        out, "%s%s", k ? ", " : "",
        cli_text_complex(text, sizeof text, pairs[2 * k], pairs[2 * k + 1]));
  }
}

static void cli_channel(FILE *out, const kiwi_transfer *t, size_t i, size_t j,
                        int zpk, cli_format format, char var) {
  if (zpk) {
    kiwi_zpk_view v;
    (void)kiwi_transfer_zpk(t, i, j, &v, NULL);
    if (format == KIWI_FORMAT_JSON) {
      fputs("{\"zeros\": ", out);
      cli_json_complex(out, v.zeros, v.zero_count);
      fputs(", \"poles\": ", out);
      cli_json_complex(out, v.poles, v.pole_count);
      fputs(", \"gain\": ", out);
      cli_json_number(out, v.gain);
      fputc('}', out);
    } else {
      fprintf(out, "  gain  %.10g\n  zeros ", v.gain);
      cli_text_roots(out, v.zeros, v.zero_count);
      fputs("\n  poles ", out);
      cli_text_roots(out, v.poles, v.pole_count);
      fputc('\n', out);
    }
  } else {
    kiwi_tf_view v;
    (void)kiwi_transfer_tf(t, i, j, &v, NULL);
    if (format == KIWI_FORMAT_JSON) {
      fputs("{\"num\": ", out);
      cli_json_array(out, v.num, v.num_degree + 1);
      fputs(", \"den\": ", out);
      cli_json_array(out, v.den, v.den_degree + 1);
      fputc('}', out);
    } else {
      fputs("  num  ", out);
      cli_text_polynomial(out, v.num, v.num_degree, var);
      fputs("\n  den  ", out);
      cli_text_polynomial(out, v.den, v.den_degree, var);
      fputc('\n', out);
    }
  }
}

static void cli_transfer_print(const kiwi_lti *sys, const kiwi_transfer *t,
                               int zpk, cli_format format, const char *source) {
  FILE *out = stdout;
  size_t p = kiwi_transfer_output_count(t), m = kiwi_transfer_input_count(t);
  double ts = kiwi_transfer_ts(t);
  char var = ts > 0.0 ? 'z' : 's';
  if (format == KIWI_FORMAT_JSON) {
    fprintf(out, "{\n  \"ts\": %.17g,\n  \"outputs\": ", ts);
    cli_json_names(out, sys, KIWI_LTI_OUTPUT, 0);
    fputs(",\n  \"inputs\": ", out);
    cli_json_names(out, sys, KIWI_LTI_INPUT, 0);
    fprintf(out, ",\n  \"%s\": [", zpk ? "zpk" : "tf");
    for (size_t i = 0; i < p; ++i) {
      fputs(i ? ",\n    [" : "\n    [", out);
      for (size_t j = 0; j < m; ++j) {
        fputs(j ? ",\n      " : "\n      ", out);
        cli_channel(out, t, i, j, zpk, format, var);
      }
      fputs("\n    ]", out);
    }
    fputs("\n  ]\n}\n", out);
    return;
  }
  fprintf(out, "%s of %s (%s):\n",
          zpk ? "Zero-pole-gain form" : "Transfer functions", source,
          ts > 0.0 ? "discrete, in z" : "continuous, in s");
  for (size_t i = 0; i < p; ++i) {
    for (size_t j = 0; j < m; ++j) {
      fprintf(out, "\n%s / %s:\n", kiwi_lti_name(sys, KIWI_LTI_OUTPUT, i),
              kiwi_lti_name(sys, KIWI_LTI_INPUT, j));
      cli_channel(out, t, i, j, zpk, format, var);
    }
  }
}

static int cli_transfer_run(const cli_options *options, int zpk) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  kiwi_transfer *t = NULL;
  int status = cli_load_system(options, &sys, &err);
  if (status == KIWI_OK) {
    status = kiwi_transfer_create(&t, sys, NULL, &err);
  }
  if (status == KIWI_OK) {
    cli_transfer_print(sys, t, zpk, options->format, cli_source(options));
  }
  kiwi_transfer_free(t);
  kiwi_lti_free(sys);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

static int cli_tf_run(const cli_options *options) {
  return cli_transfer_run(options, 0);
}

static int cli_zpk_run(const cli_options *options) {
  return cli_transfer_run(options, 1);
}

/* `kiwi tf`: the options. */
static const cli_option cli_tf_options[] = {
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("text (default), or json: {\"tf\": [[{\"num\": [..], "
                   "\"den\": [..]}, ..], ..]} indexed [output][input], with "
                   "\"outputs\", \"inputs\" and \"ts\""),
};

const cli_command cli_tf = {
    .name = "tf",
    .summary = "transfer function num(s) / den(s) of every input-output pair",
    .intro =
        "Prints every input-output pair of the model of FILE (a Kiwi or any "
        "layout) "
        "(default: the built-in MOGI Ethon) or of any system given as JSON "
        "as num(s) / den(s), den monic, highest power first. Each pair is "
        "computed on its own minimal realisation: the states on a path "
        "from its input to its output, reduced by orthogonal staircases "
        "(see docs/analysis.md); a pair with no path is exactly its D "
        "entry. A coefficient beyond double precision is refused (exit 1).",
    .options = cli_tf_options,
    .option_count = CLI_LENGTH(cli_tf_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_tf_run,
    .max_states = CLI_MAX_STATES,
};

/* `kiwi zpk`: the options. */
static const cli_option cli_zpk_options[] = {
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("text (default), or json: {\"zpk\": [[{\"zeros\": [[re, "
                   "im], ..], \"poles\": [[re, im], ..], \"gain\": k}, ..], "
                   "..]} indexed [output][input], with \"outputs\", "
                   "\"inputs\" and \"ts\""),
};

const cli_command cli_zpk = {
    .name = "zpk",
    .summary = "zeros, poles and gain of every input-output pair",
    .intro =
        "Prints every input-output pair of the model of FILE (a Kiwi or any "
        "layout) "
        "(default: the built-in MOGI Ethon) or of any system given as JSON "
        "as k prod(s - z) / prod(s - p). Each pair is computed on its own "
        "minimal realisation: the states on a path from its input to its "
        "output, reduced by orthogonal staircases (see docs/analysis.md); "
        "a pair with no path is exactly its D entry. A coefficient beyond "
        "double precision is refused (exit 1).",
    .options = cli_zpk_options,
    .option_count = CLI_LENGTH(cli_zpk_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_zpk_run,
    .max_states = CLI_MAX_STATES,
};
