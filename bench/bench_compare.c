/*
 * libkiwidrive's side of bench/compare: the tasks that the SciPy and Octave
 * scripts beside it run the same way, each timed over repeated runs (the
 * median), with the results written for comparison.
 *   bench_compare OUT_DIR [REPEATS [BUDGET_S]]      (from the repository root)
 * Writes OUT_DIR/times.csv (task,median_s,runs) and OUT_DIR/<task>.txt,
 * one series of numbers per line. The tasks (bench/compare.md):
 *   model     params/ethon.csv to A, B, C, D
 *   zoh       c2d at T = 1 ms: Ad, then the Markov parameters Dd, Cd Bd, Cd Ad
 * Bd tustin    the same by Tustin freqresp  1000 frequencies, logspace(-1, 5)
 * rad/s, all 36 pairs step      10 s step responses on a 0.1 ms grid, each
 * input (CVODE) dsteps    10^6 steps of the zoh model with u_j = 12 sin(2 pi
 * f_j k T) ctrb_obsv controllability and observability of Ethon and Robotino
 *   lqr       continuous LQR of the model, Q = I (9), R = I (3): K, then S
 *   dlqr      the same on the zoh model at 1 ms
 *   margin    gain and phase margins (and their frequencies) of wheel 1's
 *             loop under a PI per wheel (kp = 3000 V s/rad, ki = 10 kp),
 *             sampled by zoh at 1 ms: u_1 -> dphi_1
 *   bode      the freqresp grid as magnitude (dB) and unwrapped phase (deg)
 *   batch     1024 robots' zoh models, 1000 steps side by side, robot c
 *             driven by u_j = 12 sin(2 pi f_j k T) (1 + c / 1024)
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_util.h"
#include "kiwi.h"

enum {
  FREQS = 1000,
  STEP_POINTS = 100001,
  DSTEPS = 1000000,
  KEEP_EVERY = 1000,
  ROBOTS = 1024,     /* the batch task: robots ... */
  BATCH_STEPS = 1000 /* ... and steps */
};
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const double kTs = 1e-3;                      /* s */
static const double kFrequency[3] = {0.5, 0.8, 1.3}; /* Hz */

static void die(const char *what, const kiwi_error *err) {
  fprintf(stderr, "bench_compare: %s: %s\n", what, err ? err->message : "");
  exit(1);
}

/* Runs task(context) at least 3 and at most `repeats` times, stopping once
 * `budget` seconds have gone by; returns the median time. */
typedef struct timing {
  int repeats;
  double budget; /* s */
  FILE *times;
} timing;

static void timed(timing *tm, const char *name, void (*task)(void *),
                  void *context) {
  double *seconds = malloc((size_t)tm->repeats * sizeof(double));
  if (seconds == NULL) {
    die("out of memory", NULL);
  }
  int runs = 0;
  double spent = 0.0;
  while (runs < tm->repeats && (runs < 3 || spent < tm->budget)) {
    double start = kiwi_bench_now();
    task(context);
    seconds[runs] = kiwi_bench_now() - start;
    spent += seconds[runs++];
  }
  qsort(seconds, (size_t)runs, sizeof(double), kiwi_bench_by_value);
  double median = runs % 2 ? seconds[runs / 2]
                           : 0.5 * (seconds[runs / 2 - 1] + seconds[runs / 2]);
  fprintf(tm->times, "%s,%.9g,%d\n", name, median, runs);
  printf("  %-10s %12.3e s (median of %d)\n", name, median, runs);
  free(seconds);
}

static FILE *result_file(const char *dir, const char *task) {
  char path[4096];
  snprintf(path, sizeof path, "%s/%s.txt", dir, task);
  FILE *f = fopen(path, "w");
  if (f == NULL) {
    fprintf(stderr, "bench_compare: cannot write %s\n", path);
    exit(1);
  }
  return f;
}

/* One series: `count` values `stride` apart, on one line. */
static void series(FILE *f, const double *values, size_t count, size_t stride) {
  for (size_t k = 0; k < count; ++k) {
    fprintf(f, k ? " %.17g" : "%.17g", values[k * stride]);
  }
  fputc('\n', f);
}

/* ---- the tasks ---------------------------------------------------------- */

typedef struct work {
  kiwi_lti *model, *zoh, *tustin;
  double w[FREQS], *re, *im, *step, *u, *y;
  kiwi_structure structure[2];
  kiwi_lti *robots[2];
  double K[27], S[81], dK[27], dS[81]; /* lqr, dlqr */
  kiwi_lti *pi_loop;                   /* the margin task's sampled loop */
  kiwi_margins margins;
  double *mag, *phase; /* bode: 36 x FREQS each */
  double *bu, *by;     /* batch: BATCH_STEPS x 3 x ROBOTS, 12 x ROBOTS */
} work;

static void task_model(void *context) {
  work *wk = context;
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti_free(wk->model);
  wk->model = NULL;
  if (kiwi_params_load(&p, "params/ethon.csv", &err) != KIWI_OK ||
      kiwi_model_create(&wk->model, p, &err) != KIWI_OK) {
    die("model", &err);
  }
  kiwi_params_free(p);
}

static void sample(work *wk, kiwi_lti **out, kiwi_c2d_method method) {
  kiwi_c2d_options o;
  kiwi_c2d_options_init(&o, KIWI_C2D_OPTIONS_VERSION);
  o.method = method;
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti_free(*out);
  *out = NULL;
  if (kiwi_lti_c2d(out, wk->model, kTs, &o, &err) != KIWI_OK) {
    die("c2d", &err);
  }
}
static void task_zoh(void *context) {
  work *wk = context;
  sample(wk, &wk->zoh, KIWI_C2D_ZOH);
}
static void task_tustin(void *context) {
  work *wk = context;
  sample(wk, &wk->tustin, KIWI_C2D_TUSTIN);
}

static void task_freqresp(void *context) {
  work *wk = context;
  kiwi_error err = KIWI_ERROR_INIT;
  if (kiwi_lti_freqresp(wk->model, wk->w, FREQS, wk->re, wk->im, 36 * FREQS,
                        &err) != KIWI_OK) {
    die("freqresp", &err);
  }
}

static void task_step(void *context) {
  work *wk = context;
  kiwi_error err = KIWI_ERROR_INIT;
  if (kiwi_lti_step_response(wk->model, 10.0, 1e-4, NULL, wk->step,
                             (size_t)36 * STEP_POINTS, NULL, &err) != KIWI_OK) {
    die("step", &err);
  }
}

static void task_dsteps(void *context) {
  work *wk = context;
  kiwi_stepper *st = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  if (kiwi_stepper_create(&st, wk->zoh, &err) != KIWI_OK) {
    die("stepper", &err);
  }
  kiwi_stepper_run(st, wk->u, wk->y, DSTEPS);
  kiwi_stepper_free(st);
}

static void task_ctrb_obsv(void *context) {
  work *wk = context;
  kiwi_error err = KIWI_ERROR_INIT;
  for (int k = 0; k < 2; ++k) {
    wk->structure[k].version = KIWI_STRUCTURE_VERSION;
    if (kiwi_lti_structure(wk->robots[k], NULL, &wk->structure[k], &err) !=
        KIWI_OK) {
      die("structure", &err);
    }
  }
}

static void regulator(const kiwi_lti *sys, double *K, double *S) {
  double Q[81] = {0}, R[9] = {0};
  for (int k = 0; k < 9; ++k) {
    Q[10 * k] = 1.0;
  }
  for (int k = 0; k < 3; ++k) {
    R[4 * k] = 1.0;
  }
  kiwi_error err = KIWI_ERROR_INIT;
  if (kiwi_lti_lqr(sys, Q, R, NULL, K, 27, S, 81, NULL, 0, NULL, &err) !=
      KIWI_OK) {
    die("lqr", &err);
  }
}
static void task_lqr(void *context) {
  work *wk = context;
  regulator(wk->model, wk->K, wk->S);
}
static void task_dlqr(void *context) {
  work *wk = context;
  regulator(wk->zoh, wk->dK, wk->dS);
}

/* The PI per wheel (kp, ki = 10 kp) before the model, sampled at 1 ms. */
static kiwi_lti *pi_loop(const kiwi_lti *model, double kp) {
  const double A[9] = {0}, B[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double C[9] = {0}, D[9] = {0};
  for (int k = 0; k < 3; ++k) {
    C[4 * k] = 10.0 * kp;
    D[4 * k] = kp;
  }
  kiwi_lti *pi = NULL, *loop = NULL, *sampled = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  if (kiwi_lti_create(&pi, 3, 3, 3, 0.0, A, B, C, D, &err) != KIWI_OK ||
      kiwi_lti_series(&loop, pi, model, &err) != KIWI_OK ||
      kiwi_lti_c2d(&sampled, loop, kTs, NULL, &err) != KIWI_OK) {
    die("the PI loop", &err);
  }
  kiwi_lti_free(pi);
  kiwi_lti_free(loop);
  return sampled;
}
static void task_margin(void *context) {
  work *wk = context;
  kiwi_error err = KIWI_ERROR_INIT;
  wk->margins.version = KIWI_MARGINS_VERSION;
  if (kiwi_lti_margin(wk->pi_loop, 0, KIWI_MODEL_OUTPUT_DPHI_1, &wk->margins,
                      &err) != KIWI_OK) {
    die("margin", &err);
  }
}

static void task_bode(void *context) {
  work *wk = context;
  kiwi_error err = KIWI_ERROR_INIT;
  if (kiwi_lti_bode(wk->model, wk->w, FREQS, wk->mag, wk->phase, 36 * FREQS,
                    &err) != KIWI_OK) {
    die("bode", &err);
  }
}

static void task_batch(void *context) {
  work *wk = context;
  kiwi_batch *b = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  if (kiwi_batch_create(&b, wk->zoh, ROBOTS, &err) != KIWI_OK) {
    die("batch", &err);
  }
  for (size_t k = 0; k < BATCH_STEPS; ++k) {
    kiwi_batch_step(b, wk->bu + k * 3 * ROBOTS, wk->by);
  }
  kiwi_batch_free(b);
}

/* Ad, then Dd, Cd Bd, Cd Ad Bd (12 x 3 each): the Markov parameters, which
 * do not depend on the realisation the tool chose. */
static void write_sampled(const char *dir, const char *task,
                          const kiwi_lti *d) {
  FILE *f = result_file(dir, task);
  const double *A = kiwi_lti_data(d, KIWI_LTI_A),
               *B = kiwi_lti_data(d, KIWI_LTI_B);
  const double *C = kiwi_lti_data(d, KIWI_LTI_C),
               *D = kiwi_lti_data(d, KIWI_LTI_D);
  for (size_t i = 0; i < 9; ++i) {
    series(f, A + 9 * i, 9, 1);
  }
  double AB[27] = {0}, CB[36] = {0}, CAB[36] = {0};
  for (size_t i = 0; i < 9; ++i)
    for (size_t j = 0; j < 3; ++j)
      for (size_t k = 0; k < 9; ++k)
        AB[3 * i + j] += A[9 * i + k] * B[3 * k + j];
  for (size_t i = 0; i < 12; ++i)
    for (size_t j = 0; j < 3; ++j)
      for (size_t k = 0; k < 9; ++k) {
        CB[3 * i + j] += C[9 * i + k] * B[3 * k + j];
        CAB[3 * i + j] += C[9 * i + k] * AB[3 * k + j];
      }
  for (size_t i = 0; i < 12; ++i) {
    series(f, D + 3 * i, 3, 1);
  }
  for (size_t i = 0; i < 12; ++i) {
    series(f, CB + 3 * i, 3, 1);
  }
  for (size_t i = 0; i < 12; ++i) {
    series(f, CAB + 3 * i, 3, 1);
  }
  fclose(f);
}

static void write_results(const char *dir, work *wk) {
  FILE *f = result_file(dir, "model");
  static const kiwi_lti_matrix which[4] = {KIWI_LTI_A, KIWI_LTI_B, KIWI_LTI_C,
                                           KIWI_LTI_D};
  for (size_t w = 0; w < 4; ++w) {
    size_t rows = kiwi_lti_rows(wk->model, which[w]);
    size_t cols = kiwi_lti_cols(wk->model, which[w]);
    for (size_t i = 0; i < rows; ++i) {
      series(f, kiwi_lti_data(wk->model, which[w]) + i * cols, cols, 1);
    }
  }
  fclose(f);
  write_sampled(dir, "zoh", wk->zoh);
  write_sampled(dir, "tustin", wk->tustin);
  /* per pair (output i, input j): the real parts, then the imaginary */
  f = result_file(dir, "freqresp");
  for (size_t pair = 0; pair < 36; ++pair) {
    series(f, wk->re + pair * FREQS, FREQS, 1);
    series(f, wk->im + pair * FREQS, FREQS, 1);
  }
  fclose(f);
  /* per input j and output i: every 100th sample (t = 0, 10 ms, ...) */
  f = result_file(dir, "step");
  for (size_t j = 0; j < 3; ++j) {
    for (size_t i = 0; i < 12; ++i) {
      series(f, wk->step + (j * 12 + i) * STEP_POINTS, STEP_POINTS / 100 + 1,
             100);
    }
  }
  fclose(f);
  /* per output: every 1000th step */
  f = result_file(dir, "dsteps");
  for (size_t i = 0; i < 12; ++i) {
    series(f, wk->y + i, DSTEPS / KEEP_EVERY, 12 * KEEP_EVERY);
  }
  fclose(f);
  /* K rows, then S rows */
  const char *regulators[2] = {"lqr", "dlqr"};
  for (int r = 0; r < 2; ++r) {
    f = result_file(dir, regulators[r]);
    const double *K = r == 0 ? wk->K : wk->dK, *S = r == 0 ? wk->S : wk->dS;
    for (size_t i = 0; i < 3; ++i) {
      series(f, K + 9 * i, 9, 1);
    }
    for (size_t i = 0; i < 9; ++i) {
      series(f, S + 9 * i, 9, 1);
    }
    fclose(f);
  }
  /* per pair: the magnitudes (dB), then the phases (degrees) */
  f = result_file(dir, "bode");
  for (size_t pair = 0; pair < 36; ++pair) {
    series(f, wk->mag + pair * FREQS, FREQS, 1);
    series(f, wk->phase + pair * FREQS, FREQS, 1);
  }
  fclose(f);
  /* per output: the last step's value of every robot */
  f = result_file(dir, "batch");
  for (size_t i = 0; i < 12; ++i) {
    series(f, wk->by + i * ROBOTS, ROBOTS, 1);
  }
  fclose(f);
  /* each on its own line: gain margin, phase margin, w_gain, w_phase */
  f = result_file(dir, "margin");
  fprintf(f, "%.17g\n%.17g\n%.17g\n%.17g\n", wk->margins.gain_margin,
          wk->margins.phase_margin, wk->margins.w_gain, wk->margins.w_phase);
  fclose(f);
  /* controllable, observable: Ethon, then Robotino */
  f = result_file(dir, "ctrb_obsv");
  for (int k = 0; k < 2; ++k) {
    fprintf(f, "%d %d\n", wk->structure[k].controllable,
            wk->structure[k].observable);
  }
  fclose(f);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: bench_compare OUT_DIR [REPEATS [BUDGET_S]]\n");
    return 2;
  }
  const char *dir = argv[1];
  timing tm = {argc > 2 ? atoi(argv[2]) : 21, argc > 3 ? atof(argv[3]) : 5.0,
               NULL};
  if (tm.repeats < 3 || !(tm.budget > 0.0)) {
    fprintf(stderr, "bench_compare: REPEATS >= 3 and BUDGET_S > 0, please\n");
    return 2;
  }
  char path[4096];
  snprintf(path, sizeof path, "%s/times.csv", dir);
  tm.times = fopen(path, "w");
  if (tm.times == NULL) {
    fprintf(stderr, "bench_compare: cannot write %s\n", path);
    return 1;
  }
  fprintf(tm.times, "task,median_s,runs\n");
  printf("libkiwidrive %s\n", kiwi_version_string());

  work wk;
  memset(&wk, 0, sizeof wk);
  wk.re = malloc(36 * FREQS * sizeof(double));
  wk.im = malloc(36 * FREQS * sizeof(double));
  wk.step = malloc((size_t)36 * STEP_POINTS * sizeof(double));
  wk.u = malloc((size_t)3 * DSTEPS * sizeof(double));
  wk.y = malloc((size_t)12 * DSTEPS * sizeof(double));
  wk.mag = malloc(36 * FREQS * sizeof(double));
  wk.phase = malloc(36 * FREQS * sizeof(double));
  wk.bu = malloc((size_t)BATCH_STEPS * 3 * ROBOTS * sizeof(double));
  wk.by = malloc((size_t)12 * ROBOTS * sizeof(double));
  if (!wk.re || !wk.im || !wk.step || !wk.u || !wk.y || !wk.mag || !wk.phase ||
      !wk.bu || !wk.by) {
    die("out of memory", NULL);
  }
  kiwi_error err = KIWI_ERROR_INIT;
  for (size_t k = 0; k < FREQS; ++k) {
    wk.w[k] = pow(10.0, -1.0 + 6.0 * (double)k / (FREQS - 1));
  }
  for (size_t k = 0; k < DSTEPS; ++k) {
    for (size_t j = 0; j < 3; ++j) {
      wk.u[3 * k + j] =
          12.0 * sin(2.0 * M_PI * kFrequency[j] * (double)k * kTs);
    }
  }
  for (size_t k = 0; k < BATCH_STEPS; ++k) {
    for (size_t j = 0; j < 3; ++j) {
      for (size_t c = 0; c < ROBOTS; ++c) {
        wk.bu[(k * 3 + j) * ROBOTS + c] =
            12.0 * sin(2.0 * M_PI * kFrequency[j] * (double)k * kTs) *
            (1.0 + (double)c / ROBOTS);
      }
    }
  }
  const char *robots[2] = {"params/ethon.csv", "params/robotino.csv"};
  for (int k = 0; k < 2; ++k) {
    kiwi_params *p = NULL;
    if (kiwi_params_load(&p, robots[k], &err) != KIWI_OK ||
        kiwi_model_create(&wk.robots[k], p, &err) != KIWI_OK) {
      die(robots[k], &err);
    }
    kiwi_params_free(p);
  }

  timed(&tm, "model", task_model, &wk);
  timed(&tm, "zoh", task_zoh, &wk);
  timed(&tm, "tustin", task_tustin, &wk);
  timed(&tm, "freqresp", task_freqresp, &wk);
  timed(&tm, "step", task_step, &wk);
  timed(&tm, "dsteps", task_dsteps, &wk);
  timed(&tm, "ctrb_obsv", task_ctrb_obsv, &wk);
  timed(&tm, "lqr", task_lqr, &wk);
  timed(&tm, "dlqr", task_dlqr, &wk);
  wk.pi_loop = pi_loop(wk.model, 3000.0);
  timed(&tm, "margin", task_margin, &wk);
  timed(&tm, "bode", task_bode, &wk);
  timed(&tm, "batch", task_batch, &wk);
  fclose(tm.times);
  write_results(dir, &wk);

  kiwi_lti_free(wk.robots[0]);
  kiwi_lti_free(wk.robots[1]);
  kiwi_lti_free(wk.model);
  kiwi_lti_free(wk.zoh);
  kiwi_lti_free(wk.tustin);
  kiwi_lti_free(wk.pi_loop);
  free(wk.re);
  free(wk.im);
  free(wk.step);
  free(wk.u);
  free(wk.y);
  free(wk.mag);
  free(wk.phase);
  free(wk.bu);
  free(wk.by);
  return 0;
}
