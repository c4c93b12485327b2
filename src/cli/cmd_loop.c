/*
 * `kiwi loop`: a discrete controller run against the continuous
 * drivetrain (kiwi/loop.h), the run printed as CSV.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char kiwi_cli_loop_usage[] =
    "Usage: kiwi loop --controller C.json [--ts T] [--delay D] [--quantum "
    "Q]\n"
    "                 [--reference R.csv] [--t-end T_END] [--rtol R] "
    "[--atol A]\n"
    "                 [--extended] [--saturation] [--friction]\n"
    "                 [--params FILE | --system FILE.json]\n"
    "\n"
    "Runs the controller C.json (a system whose first inputs are "
    "references\n"
    "and the rest the plant's outputs, whose outputs are the plant's "
    "inputs;\n"
    "discrete at T, or continuous and sampled at --ts by Tustin) every T\n"
    "seconds against the continuous plant: the Kiwi model of FILE (default\n"
    "the built-in Ethon; with --extended its extended model, saturation\n"
    "and friction as in kiwi sim) or a --system, integrated by CVODE.\n"
    "\n"
    "  --reference R  the references: a header t,r_1,.. and rows, held\n"
    "                 between their times (required when the controller has\n"
    "                 reference inputs)\n"
    "  --delay D      samples between a measurement and its voltage taking\n"
    "                 effect (default 0)\n"
    "  --quantum Q    every measurement rounded to a multiple of Q "
    "(default 0:\n"
    "                 none)\n"
    "  --t-end T_END  the run's length in s (default: the reference's last\n"
    "                 time)\n"
    "\n"
    "Prints CSV: t, the plant's outputs (true values), then the "
    "controller's\n"
    "outputs (the voltages applied from t on), a row per sample.\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n";

/* The law at T: discrete with that sampling time, or continuous and
 * sampled by Tustin. */
static int kiwi_cli_loop_law(const kiwi_cli_options *options, kiwi_lti **law,
                             double *ts, kiwi_error *err) {
  kiwi_lti *read = NULL;
  int status = kiwi_lti_load_json(&read, options->controller, err);
  if (status != KIWI_OK) {
    return status;
  }
  double own = kiwi_lti_ts(read);
  if (own > 0.0) {
    if (options->has_ts && fabs(options->ts - own) > 1e-12 * own) {
      kiwi_lti_free(read);
      return kiwi_cli_error(err, KIWI_EARG,
                            "--ts %g s: the controller is sampled every %g s",
                            options->ts, own);
    }
    *ts = own;
    *law = read;
    return KIWI_OK;
  }
  if (!options->has_ts) {
    kiwi_lti_free(read);
    return kiwi_cli_error(err, KIWI_EARG,
                          "the controller is continuous: give --ts to "
                          "sample it");
  }
  kiwi_c2d_options tustin = KIWI_C2D_OPTIONS_INIT;
  tustin.method = KIWI_C2D_TUSTIN;
  status = kiwi_lti_c2d(law, read, options->ts, &tustin, err);
  kiwi_lti_free(read);
  *ts = options->ts;
  return status;
}

static int kiwi_cli_loop_run(const kiwi_cli_options *options) {
  if (options->controller == NULL) {
    fputs("kiwi loop: --controller C.json is required\nTry 'kiwi loop "
          "--help'.\n",
          stderr);
    return KIWI_EXIT_USAGE;
  }
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL, *law = NULL;
  kiwi_params *params = NULL;
  double ts = 0.0, *times = NULL, *values = NULL, *y = NULL;
  size_t rows = 0;
  int status = kiwi_cli_load_simulated(options, &sys, &params, &err);
  if (status == KIWI_OK && kiwi_lti_ts(sys) != 0.0) {
    status = kiwi_cli_error(&err, KIWI_EARG,
                            "the plant is sampled: kiwi loop runs a "
                            "continuous one");
  }
  if (status == KIWI_OK) {
    status = kiwi_cli_loop_law(options, &law, &ts, &err);
  }
  size_t q = sys != NULL ? kiwi_lti_output_count(sys) : 0;
  size_t inputs = law != NULL ? kiwi_lti_input_count(law) : 0;
  if (status == KIWI_OK && inputs < q) {
    status = kiwi_cli_error(&err, KIWI_EARG,
                            "the controller has %zu inputs, fewer than the "
                            "plant's %zu outputs it measures",
                            inputs, q);
  }
  size_t nr = inputs - q;
  if (status != KIWI_OK) {
    kiwi_lti_free(law);
    kiwi_lti_free(sys);
    kiwi_params_free(params);
    return kiwi_cli_fail(&err, status);
  }
  if (nr > 0 && options->reference == NULL) {
    kiwi_lti_free(law);
    kiwi_lti_free(sys);
    kiwi_params_free(params);
    fprintf(stderr,
            "kiwi loop: the controller has %zu reference inputs: give "
            "--reference R.csv\n",
            nr);
    return KIWI_EXIT_USAGE;
  }
  if (options->reference != NULL) {
    int exit_status =
        kiwi_cli_read_table(options->reference, nr + 1, &times, &values, &rows);
    if (exit_status != KIWI_EXIT_OK) {
      kiwi_lti_free(law);
      kiwi_lti_free(sys);
      kiwi_params_free(params);
      return exit_status;
    }
  }
  double t_end = options->has_t_end ? options->t_end
                 : rows > 0         ? times[rows - 1]
                                    : 0.0;
  size_t samples = kiwi_grid_count(0.0, t_end, ts);
  if (!(t_end > 0.0) || samples == 0 || samples > 10000001u) {
    status = kiwi_cli_error(&err, KIWI_EARG,
                            "a run of %g s at %g s a sample: give --t-end > 0 "
                            "(at most 1e7 samples)",
                            t_end, ts);
  }
  size_t p = q + (options->extended ? 3 : 0);
  size_t m = kiwi_lti_output_count(law);
  if (status == KIWI_OK) {
    y = malloc((samples * (p + m) + 1) * sizeof(double));
    if (y == NULL) {
      status = kiwi_cli_error(&err, KIWI_ENOMEM, "cannot allocate %zu samples",
                              samples);
    }
  }
  if (status == KIWI_OK) {
    kiwi_input ref = kiwi_input_table(KIWI_INPUT_HOLD, times, values, rows);
    kiwi_loop_options o = KIWI_LOOP_OPTIONS_INIT;
    if (options->has_delay) {
      o.delay = (size_t)options->delay;
      if ((double)o.delay != options->delay) {
        status = kiwi_cli_error(&err, KIWI_EARG,
                                "--delay %g: a whole number of samples",
                                options->delay);
      }
    }
    o.quantum = options->has_quantum ? options->quantum : 0.0;
    o.sim.rtol = options->has_rtol ? options->rtol : o.sim.rtol;
    o.sim.atol = options->has_atol ? options->atol : o.sim.atol;
    kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
    ext.saturation = options->saturation;
    ext.friction = options->friction;
    if (status == KIWI_OK) {
      status = kiwi_loop_simulate(
          options->extended ? NULL : sys, options->extended ? params : NULL,
          &ext, law, nr, nr > 0 ? &ref : NULL, samples, &o, y, samples * p,
          y + samples * p, samples * m, &err);
    }
  }
  if (status == KIWI_OK) { /* t, the plant's outputs, the controller's */
    static const char *const pose[3] = {"x", "y", "phi_z"};
    fputc('t', stdout);
    for (size_t i = 0; i < p; ++i) {
      printf(",%s",
             i < q ? kiwi_lti_name(sys, KIWI_LTI_OUTPUT, i) : pose[i - q]);
    }
    for (size_t i = 0; i < m; ++i) {
      printf(",%s", kiwi_lti_name(law, KIWI_LTI_OUTPUT, i));
    }
    fputc('\n', stdout);
    for (size_t k = 0; k < samples; ++k) {
      printf("%.17g", kiwi_grid_time(0.0, t_end, ts, k));
      for (size_t i = 0; i < p; ++i) {
        printf(",%.17g", y[k * p + i]);
      }
      for (size_t i = 0; i < m; ++i) {
        printf(",%.17g", y[samples * p + k * m + i]);
      }
      fputc('\n', stdout);
    }
  }
  free(y);
  free(times);
  free(values);
  kiwi_lti_free(law);
  kiwi_lti_free(sys);
  kiwi_params_free(params);
  return status == KIWI_OK ? kiwi_cli_finish() : kiwi_cli_fail(&err, status);
}

const kiwi_cli_command kiwi_cli_loop = {
    "loop",
    "a discrete controller run against the continuous drivetrain",
    kiwi_cli_loop_usage,
    KIWI_FORMAT_CSV,
    KIWI_FORMAT_CSV,
    KIWI_OPT_PARAMS | KIWI_OPT_SYSTEM | KIWI_OPT_LOOP | KIWI_OPT_EXTENDED,
    kiwi_cli_loop_run,
    0};
