/*
 * `kiwi analyze`: controllability, observability, poles, zeros, stability,
 * damping and DC gain of a system.
 */
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

typedef struct cli_analysis {
  kiwi_structure structure;
  kiwi_stability stability;
  size_t on_boundary, zero_count, normal_rank, infinite;
  double *poles, *zeros, *wn, *zeta, *dc_gain;
} cli_analysis;

static int cli_analyse(const kiwi_lti *sys, cli_analysis *a, kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys),
         pm = kiwi_lti_output_count(sys) * kiwi_lti_input_count(sys);
  a->poles = malloc((6 * n + pm) * sizeof(double));
  if (a->poles == NULL) {
    err->status = KIWI_ENOMEM;
    snprintf(err->message, sizeof err->message, "kiwi analyze: out of memory");
    return KIWI_ENOMEM;
  }
  a->zeros = a->poles + 2 * n;
  a->wn = a->zeros + 2 * n;
  a->zeta = a->wn + n;
  a->dc_gain = a->zeta + n;
  a->structure.version = KIWI_STRUCTURE_VERSION;
  int status = kiwi_lti_structure(sys, NULL, &a->structure, err);
  if (status == KIWI_OK) {
    status = kiwi_lti_poles(sys, a->poles, n, err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_zeros(sys, NULL, a->zeros, n, &a->zero_count,
                            &a->normal_rank, err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_stability(sys, NULL, &a->stability, &a->on_boundary, err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_damping(sys, a->wn, a->zeta, n, err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_dc_gain(sys, NULL, a->dc_gain, pm, &a->infinite, err);
  }
  return status;
}

static const char *cli_yes(int value) { return value ? "yes" : "no"; }
static const char *cli_bool(int value) { return value ? "true" : "false"; }

static void cli_analyze_json(const kiwi_lti *sys, const cli_analysis *a) {
  FILE *out = stdout;
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  const kiwi_structure *s = &a->structure;
  fprintf(out, "{\n  \"order\": %zu,\n  \"ts\": %.17g,\n", n, kiwi_lti_ts(sys));
  fprintf(out, "  \"controllable\": %s,\n  \"observable\": %s,\n",
          cli_bool(s->controllable), cli_bool(s->observable));
  fprintf(out, "  \"stabilizable\": %s,\n  \"detectable\": %s,\n",
          cli_bool(s->stabilizable), cli_bool(s->detectable));
  fprintf(out, "  \"ctrb_rank\": %zu,\n  \"obsv_rank\": %zu,\n", s->ctrb_rank,
          s->obsv_rank);
  fputs("  \"poles\": ", out);
  cli_json_complex(out, a->poles, n);
  fputs(",\n  \"zeros\": ", out);
  cli_json_complex(out, a->zeros, a->zero_count);
  fprintf(out, ",\n  \"stability\": \"%s\",\n  \"normal_rank\": %zu,\n",
          kiwi_stability_name(a->stability), a->normal_rank);
  const char *keys[2] = {"wn", "zeta"};
  const double *values[2] = {a->wn, a->zeta};
  for (int k = 0; k < 2; ++k) {
    fprintf(out, "  \"%s\": [", keys[k]);
    for (size_t i = 0; i < n; ++i) {
      fputs(i == 0 ? "" : ", ", out);
      cli_json_number(out, values[k][i]);
    }
    fputs("],\n", out);
  }
  fputs("  \"dc_gain\": ", out);
  cli_print_matrix(out, KIWI_FORMAT_JSON, 'G', a->dc_gain, p, m, sys,
                   KIWI_LTI_OUTPUT, KIWI_LTI_INPUT);
  fputs("\n}\n", out);
}

static void cli_analyze_text(const kiwi_lti *sys, const char *source,
                             const cli_analysis *a) {
  FILE *out = stdout;
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  double ts = kiwi_lti_ts(sys);
  const kiwi_structure *s = &a->structure;
  fprintf(out, "Analysis of %s: ", source);
  if (ts > 0.0) {
    fprintf(out, "discrete (ts = %g s)", ts);
  } else {
    fputs("continuous", out);
  }
  fprintf(out, ", %zu states, %zu inputs, %zu outputs\n\n", n, m, p);
  fprintf(out, "Controllable   %-4s (rank %zu of %zu, staircase form)\n",
          cli_yes(s->controllable), s->ctrb_rank, n);
  fprintf(out, "Observable     %-4s (rank %zu of %zu)\n",
          cli_yes(s->observable), s->obsv_rank, n);
  fprintf(out, "Stabilizable   %s\nDetectable     %s\n",
          cli_yes(s->stabilizable), cli_yes(s->detectable));
  fprintf(out, "Stability      %s", kiwi_stability_name(a->stability));
  if (a->on_boundary > 0) {
    fprintf(out, " (%zu pole%s on the %s)", a->on_boundary,
            a->on_boundary == 1 ? "" : "s",
            ts > 0.0 ? "unit circle" : "imaginary axis");
  }
  fprintf(out, "\n\nPoles (%zu)%*s%14s %10s\n", n, 28, "", "wn (rad/s)",
          "zeta");
  for (size_t k = 0; k < n; ++k) {
    char text[64];
    fprintf(out, "  %-36s %14.6g %10.4g\n",
            cli_text_complex(text, sizeof text, a->poles[2 * k],
                             a->poles[2 * k + 1]),
            a->wn[k], a->zeta[k]);
  }
  fprintf(out, "\nZeros (%zu)%s\n", a->zero_count,
          a->zero_count ? "" : ": none");
  for (size_t k = 0; k < a->zero_count; ++k) {
    char text[64];
    fprintf(out, "  %s\n",
            cli_text_complex(text, sizeof text, a->zeros[2 * k],
                             a->zeros[2 * k + 1]));
  }
  fprintf(out, "Normal rank of the transfer matrix: %zu\n", a->normal_rank);
  fprintf(out, "\nDC gain%s\n", a->infinite ? " (inf: an integrator)" : "");
  cli_matrix_table(out, a->dc_gain, p, m, sys, KIWI_LTI_OUTPUT, KIWI_LTI_INPUT);
}

static int cli_analyze_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  int status = cli_load_system(options, &sys, &err);
  if (status != KIWI_OK) {
    return cli_fail(&err, status);
  }
  cli_analysis a;
  status = cli_analyse(sys, &a, &err);
  if (status == KIWI_OK) {
    if (options->format == KIWI_FORMAT_JSON) {
      cli_analyze_json(sys, &a);
    } else {
      cli_analyze_text(sys, cli_source(options), &a);
    }
  }
  if (status != KIWI_ENOMEM) {
    free(a.poles);
  }
  kiwi_lti_free(sys);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

/* `kiwi analyze`: the options. */
static const cli_option cli_analyze_options[] = {
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("text (default), or json with the keys \"controllable\", "
                   "\"observable\", \"stabilizable\", \"detectable\" "
                   "(booleans), \"ctrb_rank\", \"obsv_rank\", \"poles\" and "
                   "\"zeros\" (arrays of [re, im]), \"stability\", and also "
                   "\"order\", \"ts\", \"normal_rank\", \"wn\" and "
                   "\"zeta\" (per pole) and \"dc_gain\" ([output][input]). An "
                   "infinite value (the DC gain through an integrator, wn of a "
                   "discrete pole at z = 0) is the string \"inf\" or \"-inf\": "
                   "JSON has no infinity, and the sign is the one G takes as "
                   "s -> 0+ (z -> 1+)"),
};

const cli_command cli_analyze = {
    .name = "analyze",
    .summary =
        "controllability, observability, poles, zeros, stability, DC gain",
    .intro =
        "Analyses the model of FILE (a Kiwi or any layout) (default: the "
        "built-in MOGI "
        "Ethon) or any state-space system given as JSON ({\"A\", \"B\", "
        "\"C\", \"D\", \"ts\"}, as 'kiwi model --format json' prints it): "
        "controllability and observability (orthogonal staircase forms), "
        "stabilizability and detectability, poles, invariant zeros (SLICOT "
        "AB08ND), stability (stable, marginal or unstable), natural "
        "frequency and damping of each pole, and the DC gain of every pair "
        "(from each pair's minimal realisation). A system without states "
        "(only \"D\") is a static gain.",
    .options = cli_analyze_options,
    .option_count = CLI_LENGTH(cli_analyze_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_analyze_run,
    .max_states = CLI_MAX_STATES,
};
