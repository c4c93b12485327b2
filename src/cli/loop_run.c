/*
 * The sampled-data loop of `kiwi loop` and `kiwi plot --kind loop`: the
 * controller file sampled at T (or read at its own T), the references from
 * their table, the run through kiwi_loop_simulate (kiwi/loop.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "kiwi/grid.h"

/* The law at T: discrete with that sampling time, or continuous and
 * sampled by Tustin. */
static int cli_loop_law(const cli_options *options, kiwi_lti **law, double *ts,
                        kiwi_error *err) {
  kiwi_lti *read = NULL;
  int status = kiwi_lti_load_json(&read, options->controller, err);
  if (status != KIWI_OK) {
    return status;
  }
  double own = kiwi_lti_ts(read);
  if (own > 0.0) {
    if (options->has_ts && fabs(options->ts - own) > 1e-12 * own) {
      kiwi_lti_free(read);
      return cli_error(err, KIWI_EARG,
                       "--ts %g s: the controller is sampled every %g s",
                       options->ts, own);
    }
    *ts = own;
    *law = read;
    return KIWI_OK;
  }
  if (!options->has_ts) {
    kiwi_lti_free(read);
    return cli_error(err, KIWI_EARG,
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

/* The plant, the law and their sizes; KIWI_OK or a library status. */
static int cli_loop_setup(const cli_options *options, cli_closed_loop *run) {
  kiwi_error *err = &run->err;
  int status = cli_load_simulated(options, &run->sys, &run->params, err);
  if (status == KIWI_OK && kiwi_lti_ts(run->sys) != 0.0) {
    status = cli_error(err, KIWI_EARG,
                       "the plant is sampled: kiwi loop runs a "
                       "continuous one");
  }
  if (status == KIWI_OK) {
    status = cli_loop_law(options, &run->law, &run->ts, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  run->q = kiwi_lti_output_count(run->sys);
  size_t inputs = kiwi_lti_input_count(run->law);
  if (inputs < run->q) {
    return cli_error(err, KIWI_EARG,
                     "the controller has %zu inputs, fewer than the "
                     "plant's %zu outputs it measures",
                     inputs, run->q);
  }
  run->nr = inputs - run->q;
  run->p = run->q + (options->extended ? 3 : 0);
  run->m = kiwi_lti_output_count(run->law);
  return KIWI_OK;
}

/* The run's loop options from the command line's; *quantised is malloc'd
 * (or NULL) for the caller to free. */
static int cli_loop_options(const cli_options *options,
                            const cli_closed_loop *run, kiwi_loop_options *o,
                            size_t **quantised, kiwi_error *err) {
  kiwi_loop_options defaults = KIWI_LOOP_OPTIONS_INIT;
  *o = defaults;
  *quantised = NULL;
  if (options->has_delay) {
    o->delay = (size_t)options->delay;
    if ((double)o->delay != options->delay) {
      return cli_error(err, KIWI_EARG, "--delay %g: a whole number of samples",
                       options->delay);
    }
  }
  o->quantum = options->has_quantum ? options->quantum : 0.0;
  if (options->quantised != NULL) {
    if (!(o->quantum > 0.0)) {
      return cli_error(err, KIWI_EARG,
                       "--quantised %s: give the step with --quantum",
                       options->quantised);
    }
    int status =
        cli_signal_list(run->sys, KIWI_LTI_OUTPUT, options->quantised,
                        "--quantised", quantised, &o->quantised_count, err);
    if (status != KIWI_OK) {
      return status;
    }
    o->quantised = *quantised;
  }
  o->sim.rtol = options->has_rtol ? options->rtol : o->sim.rtol;
  o->sim.atol = options->has_atol ? options->atol : o->sim.atol;
  return KIWI_OK;
}

int cli_loop_simulate(const cli_options *options, const char *who,
                      cli_closed_loop *run) {
  memset(run, 0, sizeof *run);
  run->err = (kiwi_error)KIWI_ERROR_INIT;
  if (options->controller == NULL) {
    fprintf(stderr, "%s: --controller C.json is required\n", who);
    return KIWI_EXIT_USAGE;
  }
  kiwi_error *err = &run->err;
  int status = cli_loop_setup(options, run);
  if (status != KIWI_OK) {
    return cli_fail(err, status);
  }
  if (run->nr > 0 && options->reference == NULL) {
    fprintf(stderr,
            "%s: the controller has %zu reference inputs: give "
            "--reference R.csv\n",
            who, run->nr);
    return KIWI_EXIT_USAGE;
  }
  if (options->reference != NULL) {
    int exit_status = cli_read_table(options->reference, run->nr + 1,
                                     &run->times, &run->values, &run->rows);
    if (exit_status != KIWI_EXIT_OK) {
      return exit_status;
    }
  }
  run->t_end = options->has_t_end ? options->t_end
               : run->rows > 0    ? run->times[run->rows - 1]
                                  : 0.0;
  run->samples = kiwi_grid_count(0.0, run->t_end, run->ts);
  if (!(run->t_end > 0.0) || run->samples == 0 || run->samples > 10000001u) {
    status = cli_error(err, KIWI_EARG,
                       "a run of %g s at %g s a sample: give --t-end > 0 "
                       "(at most 1e7 samples)",
                       run->t_end, run->ts);
  }
  kiwi_loop_options o;
  size_t *quantised = NULL;
  if (status == KIWI_OK) {
    status = cli_loop_options(options, run, &o, &quantised, err);
  }
  if (status == KIWI_OK) {
    run->y = malloc((run->samples * (run->p + run->m) + 1) * sizeof(double));
    if (run->y == NULL) {
      status = cli_error(err, KIWI_ENOMEM, "cannot allocate %zu samples",
                         run->samples);
    }
    run->u = run->y + run->samples * run->p;
  }
  if (status == KIWI_OK) {
    kiwi_input ref =
        kiwi_input_table(KIWI_INPUT_HOLD, run->times, run->values, run->rows);
    kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
    ext.saturation = options->saturation;
    ext.friction = options->friction;
    status = kiwi_loop_simulate(options->extended ? NULL : run->sys,
                                options->extended ? run->params : NULL, &ext,
                                run->law, run->nr, run->nr > 0 ? &ref : NULL,
                                run->samples, &o, run->y, run->samples * run->p,
                                run->u, run->samples * run->m, err);
  }
  free(quantised);
  return status == KIWI_OK ? KIWI_EXIT_OK : cli_fail(err, status);
}

void cli_loop_reference(const cli_closed_loop *run, double t, double *r) {
  size_t row = 0;
  while (row + 1 < run->rows && run->times[row + 1] <= t) {
    ++row;
  }
  for (size_t i = 0; i < run->nr; ++i) {
    r[i] = run->rows > 0 ? run->values[row * run->nr + i] : 0.0;
  }
}

void cli_loop_free(cli_closed_loop *run) {
  free(run->y);
  free(run->times);
  free(run->values);
  kiwi_lti_free(run->law);
  kiwi_lti_free(run->sys);
  kiwi_params_free(run->params);
  memset(run, 0, sizeof *run);
}
