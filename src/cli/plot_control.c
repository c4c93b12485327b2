/*
 * The control pictures of `kiwi plot`: the singular values of a system's
 * frequency response (--kind sigma: a loop's sensitivity, complementary
 * sensitivity, or any system) and a sampled-data closed-loop run against
 * its references (--kind loop, the run of kiwi loop).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "kiwi/grid.h"

/* The block of sys from --inputs to --outputs (all when not given). */
static int cli_block(const cli_options *options, const kiwi_lti *sys,
                     kiwi_lti **out, kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys), mi = m, po = p;
  size_t *in = NULL, *outs = NULL;
  int status = KIWI_OK;
  if (options->inputs != NULL) {
    status = cli_signal_list(sys, KIWI_LTI_INPUT, options->inputs, "--inputs",
                             &in, &mi, err);
  }
  if (status == KIWI_OK && options->outputs != NULL) {
    status = cli_signal_list(sys, KIWI_LTI_OUTPUT, options->outputs,
                             "--outputs", &outs, &po, err);
  }
  double *B = status == KIWI_OK
                  ? malloc((n * mi + po * n + po * mi + 1) * sizeof(double))
                  : NULL;
  if (status == KIWI_OK && B == NULL) {
    status = cli_error(err, KIWI_ENOMEM, "cannot allocate");
  }
  if (status == KIWI_OK) {
    double *C = B + n * mi, *D = C + po * n;
    const double *b = kiwi_lti_data(sys, KIWI_LTI_B),
                 *c = kiwi_lti_data(sys, KIWI_LTI_C),
                 *d = kiwi_lti_data(sys, KIWI_LTI_D);
    for (size_t i = 0; i < po; ++i) {
      size_t row = outs != NULL ? outs[i] : i;
      memcpy(C + i * n, c + row * n, n * sizeof(double));
      for (size_t j = 0; j < mi; ++j) {
        D[i * mi + j] = d[row * m + (in != NULL ? in[j] : j)];
      }
    }
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < mi; ++j) {
        B[i * mi + j] = b[i * m + (in != NULL ? in[j] : j)];
      }
    }
    status = kiwi_lti_create(out, n, mi, po, kiwi_lti_ts(sys),
                             kiwi_lti_data(sys, KIWI_LTI_A), B, C, D, err);
  }
  free(B);
  free(in);
  free(outs);
  return status;
}

int cli_plot_sigma(const cli_options *options, const kiwi_lti *whole,
                   kiwi_error *err) {
  double *w = NULL, *sv = NULL;
  size_t count = 0;
  kiwi_lti *sys = NULL;
  int status = cli_block(options, whole, &sys, err);
  if (status == KIWI_OK) {
    status = cli_w_grid(sys, options, &w, &count, err);
  }
  if (status == KIWI_EARG && err->message[0] == '\0') {
    status = cli_error(err, KIWI_EARG, "bad --w list");
  }
  /* the size query gives min(p, m) x count doubles */
  int k = status == KIWI_OK ? kiwi_lti_sigma(sys, w, count, NULL, 0, err) : 0;
  size_t values = k > 0 ? (size_t)k / count : 0;
  if (status == KIWI_OK && values == 0) {
    status = k < 0 ? k
                   : cli_error(err, KIWI_EARG,
                               "the system has no inputs or no outputs: "
                               "no singular values");
  }
  if (status == KIWI_OK) {
    sv = malloc(values * count * sizeof(double));
    status = sv != NULL ? kiwi_lti_sigma(sys, w, count, sv, values * count, err)
                        : cli_error(err, KIWI_ENOMEM, "cannot allocate");
  }
  int any = 0; /* a zero singular value has no decibels */
  for (size_t at = 0; status == KIWI_OK && at < values * count; ++at) {
    any |= sv[at] > 0.0;
  }
  if (status == KIWI_OK && !any) { /* gnuplot would fail on NaN alone */
    status = cli_error(err, KIWI_EARG,
                       "every singular value of %s is 0 at every "
                       "frequency (a zero system): no decibels to plot",
                       cli_source(options));
  }
  cli_gnuplot plot;
  FILE *gp = cli_plot_open(options, &status, &plot, err);
  if (status == KIWI_OK) {
    fprintf(gp,
            "set title 'Singular values of %s'\nset logscale x\n"
            "set format x '%%g'\nset xlabel 'w (rad/s)'\n"
            "set ylabel 'singular value (dB)'\n$data << EOD\n",
            cli_source(options));
    for (size_t f = 0; f < count; ++f) {
      fprintf(gp, "%.10g", w[f]);
      for (size_t i = 0; i < values; ++i) {
        double s = sv[i * count + f];
        /* a zero singular value has no decibels: gnuplot skips NaN */
        fprintf(gp, " %.10g", s > 0.0 ? 20.0 * log10(s) : (double)NAN);
      }
      fputc('\n', gp);
    }
    fputs("EOD\nplot ", gp);
    for (size_t i = 0; i < values; ++i) {
      fprintf(gp, "%s$data using 1:%zu with lines lw 2 title 'sigma_%zu%s'",
              i == 0 ? "" : ", ", i + 2, i + 1,
              i == 0 ? " (largest)" : (i + 1 == values ? " (smallest)" : ""));
    }
    fputc('\n', gp);
    status = cli_gnuplot_close(&plot, err);
  }
  free(sv);
  free(w);
  kiwi_lti_free(sys);
  return status;
}

/* The reference input of output i: the law's input named "r_" + the
 * output's name, or -1. */
static long cli_reference_of(const cli_closed_loop *run, size_t i) {
  const char *name = kiwi_lti_name(run->sys, KIWI_LTI_OUTPUT, i);
  for (size_t j = 0; j < run->nr; ++j) {
    const char *r = kiwi_lti_name(run->law, KIWI_LTI_INPUT, j);
    if (strncmp(r, "r_", 2) == 0 && strcmp(r + 2, name) == 0) {
      return (long)j;
    }
  }
  return -1;
}

/* Which of the plant's outputs to draw: --outputs, else those with a
 * reference of their name, else all of them. */
static int cli_loop_outputs(const cli_options *options,
                            const cli_closed_loop *run, int *drawn,
                            kiwi_error *err) {
  size_t count = 0;
  if (options->outputs != NULL) {
    size_t *chosen = NULL;
    int status = cli_signal_list(run->sys, KIWI_LTI_OUTPUT, options->outputs,
                                 "--outputs", &chosen, &count, err);
    for (size_t k = 0; status == KIWI_OK && k < count; ++k) {
      drawn[chosen[k]] = 1;
    }
    free(chosen);
    return status;
  }
  for (size_t i = 0; i < run->q; ++i) {
    drawn[i] = cli_reference_of(run, i) >= 0;
    count += (size_t)drawn[i];
  }
  for (size_t i = 0; count == 0 && i < run->q; ++i) {
    drawn[i] = 1;
  }
  return KIWI_OK;
}

/* The run's data block: t, the drawn outputs with their references (NaN
 * where an output has none), the law's outputs. */
static void cli_loop_data(FILE *gp, const cli_closed_loop *run,
                          const int *drawn, double *r) {
  fputs("$data << EOD\n", gp);
  for (size_t k = 0; k < run->samples; ++k) {
    double t = kiwi_grid_time(0.0, run->t_end, run->ts, k);
    cli_loop_reference(run, t, r);
    fprintf(gp, "%.10g", t);
    for (size_t i = 0; i < run->q; ++i) {
      long j = cli_reference_of(run, i);
      if (drawn[i]) {
        fprintf(gp, " %.10g %.10g", run->y[k * run->p + i],
                j >= 0 ? r[j] : (double)NAN);
      }
    }
    for (size_t i = 0; i < run->m; ++i) {
      fprintf(gp, " %.10g", run->u[k * run->m + i]);
    }
    fputc('\n', gp);
  }
  fputs("EOD\n", gp);
}

int cli_plot_loop(const cli_options *options) {
  cli_closed_loop run;
  int exit_status = cli_loop_simulate(options, "kiwi plot", &run);
  if (exit_status != KIWI_EXIT_OK) {
    cli_loop_free(&run);
    return exit_status;
  }
  kiwi_error *err = &run.err;
  int *drawn = calloc(run.q + 1, sizeof(int));
  double *r = malloc((run.nr + 1) * sizeof(double));
  int status = drawn != NULL && r != NULL
                   ? cli_loop_outputs(options, &run, drawn, err)
                   : cli_error(err, KIWI_ENOMEM, "cannot allocate");
  cli_gnuplot plot;
  FILE *gp = cli_plot_open(options, &status, &plot, err);
  if (status == KIWI_OK) {
    cli_loop_data(gp, &run, drawn, r);
    fprintf(gp,
            "set multiplot layout 2,1 title 'Closed loop of %s, sampled every "
            "%g s'\nset ylabel 'output (its unit)'\nplot ",
            cli_source(options), run.ts);
    size_t column = 2, lines = 0;
    for (size_t i = 0; i < run.q; ++i) {
      if (!drawn[i]) {
        continue;
      }
      const char *name = kiwi_lti_name(run.sys, KIWI_LTI_OUTPUT, i);
      fprintf(gp, "%s$data using 1:%zu with lines lw 2 lc %zu title '%s'",
              lines++ == 0 ? "" : ", ", column, i % 8 + 1, name);
      if (cli_reference_of(&run, i) >= 0) {
        fprintf(gp,
                ", $data using 1:%zu with lines lw 1 dt 2 lc %zu title "
                "'r_%s'",
                column + 1, i % 8 + 1, name);
      }
      column += 2;
    }
    fputs("\nset ylabel \"controller's outputs (their units)\"\nset xlabel 't "
          "(s)'\nplot ",
          gp);
    for (size_t i = 0; i < run.m; ++i) {
      fprintf(gp, "%s$data using 1:%zu with steps lw 1 title '%s'",
              i == 0 ? "" : ", ", column + i,
              kiwi_lti_name(run.law, KIWI_LTI_OUTPUT, i));
    }
    fputs("\nunset multiplot\n", gp);
    status = cli_gnuplot_close(&plot, err);
  }
  free(drawn);
  free(r);
  exit_status = status == KIWI_OK ? KIWI_EXIT_OK : cli_fail(err, status);
  if (status == KIWI_OK) {
    cli_plot_wrote(options);
  }
  cli_loop_free(&run);
  return exit_status == KIWI_EXIT_OK ? cli_finish() : exit_status;
}
