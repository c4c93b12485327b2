/*
 * `kiwi lqr`, `kiwi kalman`, `kiwi place`: state feedback and estimator
 * gains of a system (kiwi/design.h), as text or JSON.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* A matrix as JSON rows, or as a text block headed `label`. */
static void cli_design_matrix(cli_format format, const char *label,
                              const double *M, size_t rows, size_t cols) {
  if (format == KIWI_FORMAT_JSON) {
    printf("  \"%s\": [", label);
    for (size_t i = 0; i < rows; ++i) {
      fputs(i == 0 ? "\n    [" : ",\n    [", stdout);
      for (size_t j = 0; j < cols; ++j) {
        fputs(j == 0 ? "" : ", ", stdout);
        cli_json_number(stdout, M[i * cols + j]);
      }
      fputc(']', stdout);
    }
    fputs("\n  ]", stdout);
    return;
  }
  printf("%s (%zu x %zu):\n", label, rows, cols);
  for (size_t i = 0; i < rows; ++i) {
    for (size_t j = 0; j < cols; ++j) {
      printf(" %14.6g", M[i * cols + j]);
    }
    fputc('\n', stdout);
  }
  fputc('\n', stdout);
}

static void cli_design_poles(cli_format format, const double *poles, size_t n) {
  if (format == KIWI_FORMAT_JSON) {
    fputs("  \"poles\": ", stdout);
    cli_json_complex(stdout, poles, n);
    return;
  }
  puts("Closed-loop poles:");
  for (size_t k = 0; k < n; ++k) {
    char text[64];
    printf("  %s\n",
           cli_text_complex(text, sizeof text, poles[2 * k], poles[2 * k + 1]));
  }
}

static int cli_lqr_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  int status = cli_load_system(options, &sys, &err);
  if (status != KIWI_OK) {
    return cli_fail(&err, status);
  }
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys);
  double *Q =
      malloc((2 * n * n + m * m + 2 * n * m + 2 * n + 1) * sizeof(double));
  if (Q == NULL) {
    kiwi_lti_free(sys);
    return cli_fail(&err, KIWI_ENOMEM);
  }
  double *R = Q + n * n, *N = R + m * m, *K = N + n * m, *S = K + m * n;
  double *poles = S + n * n;
  const char *keys[3] = {"Q", "R", "N"}, *named[2] = {"--q-diag", "--r-diag"};
  int has_n = 0;
  status = cli_weights(options, keys, named, n, m, Q, R, N, &has_n, &err);
  kiwi_riccati_report report = KIWI_RICCATI_REPORT_INIT;
  if (status == KIWI_OK) {
    status = kiwi_lti_lqr(sys, Q, R, has_n ? N : NULL, K, m * n, S, n * n,
                          poles, n, &report, &err);
  }
  if (status == KIWI_OK) {
    cli_format f = options->format;
    if (f == KIWI_FORMAT_JSON) {
      fputs("{\n", stdout);
    } else {
      printf("LQR of %s (%s): residual %.3g\n\n", cli_source(options),
             kiwi_lti_ts(sys) > 0.0 ? "discrete" : "continuous",
             report.residual);
    }
    cli_design_matrix(f, "K", K, m, n);
    fputs(f == KIWI_FORMAT_JSON ? ",\n" : "", stdout);
    cli_design_matrix(f, "S", S, n, n);
    fputs(f == KIWI_FORMAT_JSON ? ",\n" : "", stdout);
    cli_design_poles(f, poles, n);
    if (f == KIWI_FORMAT_JSON) {
      fputs(",\n  \"residual\": ", stdout);
      cli_json_number(stdout, report.residual);
      fputs("\n}\n", stdout);
    }
  }
  free(Q);
  kiwi_lti_free(sys);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

static int cli_kalman_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  int status = cli_load_system(options, &sys, &err);
  if (status != KIWI_OK) {
    return cli_fail(&err, status);
  }
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  double *Qn = malloc((m * m + p * p + m * p + n * p + n * n + 2 * n + 1) *
                      sizeof(double));
  if (Qn == NULL) {
    kiwi_lti_free(sys);
    return cli_fail(&err, KIWI_ENOMEM);
  }
  double *Rn = Qn + m * m, *Nn = Rn + p * p, *L = Nn + m * p, *P = L + n * p;
  double *poles = P + n * n;
  const char *keys[3] = {"Qn", "Rn", "Nn"};
  const char *named[2] = {"--qn-diag", "--rn-diag"};
  int has_n = 0;
  status = cli_weights(options, keys, named, m, p, Qn, Rn, Nn, &has_n, &err);
  kiwi_kalman_form form =
      options->form != NULL && strcmp(options->form, "filter") == 0
          ? KIWI_KALMAN_FILTER
          : KIWI_KALMAN_PREDICTOR;
  if (status == KIWI_OK && form == KIWI_KALMAN_FILTER &&
      !(kiwi_lti_ts(sys) > 0.0)) {
    /* a continuous estimator x_hat' = A x_hat + B u + L (y - C x_hat - D u)
     * has one gain, the predictor's form; "filter" was reported for it */
    status = cli_error(&err, KIWI_EARG,
                       "--form filter: the system is continuous, whose "
                       "Kalman gain has one form (x_hat' = A x_hat + B u "
                       "+ L (y - C x_hat - D u), reported as predictor); "
                       "sample it (kiwi c2d) for a filter form");
  }
  if (status == KIWI_OK) {
    kiwi_kalman_options kalman = KIWI_KALMAN_OPTIONS_INIT;
    kalman.form = form;
    status = kiwi_lti_kalman(sys, Qn, Rn, has_n ? Nn : NULL, &kalman, L, n * p,
                             P, n * n, poles, n, NULL, &err);
  }
  if (status == KIWI_OK) {
    cli_format f = options->format;
    if (f == KIWI_FORMAT_JSON) {
      fputs("{\n", stdout);
    } else {
      printf("Kalman gain of %s (%s, %s form)\n\n", cli_source(options),
             kiwi_lti_ts(sys) > 0.0 ? "discrete" : "continuous",
             kiwi_kalman_form_name(form));
    }
    cli_design_matrix(f, "L", L, n, p);
    fputs(f == KIWI_FORMAT_JSON ? ",\n" : "", stdout);
    cli_design_matrix(f, "P", P, n, n);
    fputs(f == KIWI_FORMAT_JSON ? ",\n" : "", stdout);
    cli_design_poles(f, poles, n);
    if (f == KIWI_FORMAT_JSON) {
      printf(",\n  \"form\": \"%s\"\n}\n", kiwi_kalman_form_name(form));
    }
  }
  free(Qn);
  kiwi_lti_free(sys);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

static int cli_place_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  double *want = NULL;
  size_t count = 0;
  int status = cli_pole_list(options->poles, &want, &count, &err);
  if (status == KIWI_OK) {
    status = cli_load_system(options, &sys, &err);
  }
  size_t n = sys != NULL ? kiwi_lti_state_count(sys) : 0,
         m = sys != NULL ? kiwi_lti_input_count(sys) : 0;
  double *K =
      status == KIWI_OK ? malloc((m * n + 2 * n + 1) * sizeof(double)) : NULL;
  if (status == KIWI_OK && K == NULL) {
    status = cli_error(&err, KIWI_ENOMEM, "out of memory");
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_place(sys, want, count, K, m * n, K + m * n, n, &err);
  }
  if (status == KIWI_OK) {
    cli_format f = options->format;
    if (f == KIWI_FORMAT_JSON) {
      fputs("{\n", stdout);
    } else {
      printf("Pole placement on %s\n\n", cli_source(options));
    }
    cli_design_matrix(f, "K", K, m, n);
    fputs(f == KIWI_FORMAT_JSON ? ",\n" : "", stdout);
    cli_design_poles(f, K + m * n, n);
    fputs(f == KIWI_FORMAT_JSON ? "\n}\n" : "", stdout);
  }
  free(K);
  free(want);
  kiwi_lti_free(sys);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

/* `kiwi lqr`: the options. */
static const cli_option cli_lqr_options[] = {
    CLI_TEXT("--q-diag", "Q1,..", q_diag, "empty value for", 0,
             "the diagonal of Q, one value per state (default: Q = I)"),
    CLI_TEXT("--r-diag", "R1,..", r_diag, "empty value for", 0,
             "the diagonal of R, one value per input (default: R = I)"),
    CLI_OPT_WEIGHTS("the \"Q\", \"R\" and optional \"N\" (cross term) "
                    "matrices as JSON, in place of the diagonals"),
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("text (default), or json: {\"K\": [[..]], \"S\": [[..]] "
                   "(the Riccati solution), \"poles\": [[re, im], ..] (of "
                   "A - B K), \"residual\": r (relative)}"),
};

const cli_command cli_lqr = {
    .name = "lqr",
    .summary = "linear-quadratic regulator K, S and the closed-loop poles",
    .intro =
        "The linear-quadratic regulator u = -K x of the system: the "
        "continuous LQR, or the discrete one (dlqr) for a sampled --system.",
    .options = cli_lqr_options,
    .option_count = CLI_LENGTH(cli_lqr_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_lqr_run,
    .max_states = CLI_MAX_STATES,
};

/* `kiwi kalman`: the options. */
static const cli_option cli_kalman_options[] = {
    CLI_TEXT("--qn-diag", "Q1,..", q_diag, "empty value for", 0,
             "the process noise intensities, one per input (default: "
             "Qn = I)"),
    CLI_TEXT("--rn-diag", "R1,..", r_diag, "empty value for", 0,
             "the measurement noise intensities, one per output (default: "
             "Rn = I)"),
    CLI_OPT_WEIGHTS("the \"Qn\", \"Rn\" and optional \"Nn\" matrices as "
                    "JSON, in place of the diagonals"),
    CLI_WORD("--form", "filter|predictor", form, cli_forms,
             "--form is filter or predictor, not", 0,
             "for a sampled system: predictor (default; x[k+1] = A x + B u "
             "+ L (y - C x - D u)) or filter (the measurement update "
             "x[k|k] = x[k|k-1] + L (y - ..), MATLAB's M); a continuous "
             "system has one form, reported as predictor"),
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("text (default), or json: {\"L\": [[..]], \"P\": "
                   "[[..]], \"poles\": [..] (of A - L C, the predictor's), "
                   "\"form\": \"predictor\" or \"filter\"}"),
};

const cli_command cli_kalman = {
    .name = "kalman",
    .summary = "Kalman estimator gain L, P and the estimator poles",
    .intro = "The Kalman estimator gain L: process noise enters through the "
             "system's B (one noise channel per input, intensity Qn), "
             "measurement noise is on every output (Rn), as python-control's "
             "lqe(A, B, C, QN, RN).",
    .options = cli_kalman_options,
    .option_count = CLI_LENGTH(cli_kalman_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_kalman_run,
    .max_states = CLI_MAX_STATES,
};

/* `kiwi place`: the options. */
static const cli_option cli_place_options[] = {
    CLI_TEXT("--poles", "RE[:IM],..", poles, "empty value for", CLI_REQUIRED,
             "the n poles wanted; a complex pole is RE:IM and its conjugate "
             "must follow it"),
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("text (default), or json: {\"K\": [[..]], \"poles\": "
                   "[[re, im], ..] (those of A - B K)}"),
};

const cli_command cli_place = {
    .name = "place",
    .summary = "state feedback K placing the closed-loop poles",
    .intro = "Pole placement (SLICOT SB01BD): K such that A - B K has the n "
             "poles given.",
    .exit_note = "(1 also for an ill-conditioned or uncontrollable placement)",
    .options = cli_place_options,
    .option_count = CLI_LENGTH(cli_place_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_place_run,
    .max_states = CLI_MAX_STATES,
};
