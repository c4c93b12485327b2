/*
 * Benchmark of controller design and the real-time controller: LQR and
 * discrete LQR of the Kiwi model (Q = I, R = I), the discrete Kalman gain,
 * a margin computation, each body law's design, and kiwi_controller_step
 * for each body law (PI, LQI, LQG) in steps per second.
 *
 *   ./build/bench/bench_control [params/ethon.csv] [ts]
 */
#define _POSIX_C_SOURCE 200809L

#include <kiwi.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench_util.h"

typedef struct design_case {
  const kiwi_lti *continuous, *sampled, *loop;
  const kiwi_params *params;
  double ts;
  double K[27], S[81];
  kiwi_body_design design;
} design_case;

static int lqr(void *context) {
  design_case *c = context;
  static const double Q[81] = {1,        [10] = 1, [20] = 1, [30] = 1, [40] = 1,
                               [50] = 1, [60] = 1, [70] = 1, [80] = 1};
  static const double R[9] = {1, [4] = 1, [8] = 1};
  return kiwi_lti_lqr(c->continuous, Q, R, NULL, c->K, 27, c->S, 81, NULL, 0,
                      NULL, NULL);
}

static int dlqr(void *context) {
  design_case *c = context;
  static const double Q[81] = {1,        [10] = 1, [20] = 1, [30] = 1, [40] = 1,
                               [50] = 1, [60] = 1, [70] = 1, [80] = 1};
  static const double R[9] = {1, [4] = 1, [8] = 1};
  return kiwi_lti_lqr(c->sampled, Q, R, NULL, c->K, 27, c->S, 81, NULL, 0, NULL,
                      NULL);
}

/* process noise through B (1 V^2), every output measured (1e-4) */
static int kalman(void *context) {
  design_case *c = context;
  static double Rn[144];
  static const double Qn[9] = {1, [4] = 1, [8] = 1};
  for (int k = 0; k < 12; ++k) {
    Rn[13 * k] = 1e-4;
  }
  static double L[108];
  kiwi_kalman_options kalman = KIWI_KALMAN_OPTIONS_INIT;
  kalman.form = KIWI_KALMAN_FILTER;
  return kiwi_lti_kalman(c->sampled, Qn, Rn, NULL, &kalman, L, 108, NULL, 0,
                         NULL, 0, NULL, NULL);
}

static int margin(void *context) {
  design_case *c = context;
  kiwi_margins m = KIWI_MARGINS_INIT;
  return kiwi_lti_margin(c->loop, 0, KIWI_MODEL_OUTPUT_DPHI_1, &m, NULL);
}

static int body_design(void *context) {
  design_case *c = context;
  kiwi_body_options o = KIWI_BODY_OPTIONS_INIT;
  o.design = c->design;
  kiwi_lti *law = NULL;
  int status = kiwi_body_law(&law, c->params, c->ts, &o, NULL);
  kiwi_lti_free(law);
  return status;
}

/* The PI per wheel (kp = 3000, ki = 10 kp) before the model, sampled. */
static kiwi_lti *pi_loop(const kiwi_lti *model, double ts) {
  const double A[9] = {0}, B[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double C[9] = {3e4, 0, 0, 0, 3e4, 0, 0, 0, 3e4};
  const double D[9] = {3e3, 0, 0, 0, 3e3, 0, 0, 0, 3e3};
  kiwi_lti *pi = NULL, *loop = NULL, *sampled = NULL;
  if (kiwi_lti_create(&pi, 3, 3, 3, 0.0, A, B, C, D, NULL) == KIWI_OK &&
      kiwi_lti_series(&loop, pi, model, NULL) == KIWI_OK) {
    (void)kiwi_lti_c2d(&sampled, loop, ts, NULL, NULL);
  }
  kiwi_lti_free(pi);
  kiwi_lti_free(loop);
  return sampled;
}

int main(int argc, char **argv) {
  kiwi_params *p = NULL;
  kiwi_lti *sys = NULL, *d = NULL;
  double ts = 0.0;
  kiwi_error err = KIWI_ERROR_INIT;
  if (kiwi_bench_sampled_model(argc, argv, "bench_control", &p, &sys, &d,
                               &ts) != 0) {
    return 2;
  }
  kiwi_lti *loop = pi_loop(sys, ts);
  if (loop == NULL) {
    fprintf(stderr, "bench_control: cannot build the PI loop\n");
    return 2;
  }
  design_case c = {sys, d, loop, p, ts, {0}, {0}, KIWI_BODY_PI};
  printf("%-44s %10.1f us\n", "LQR of the 9-state model (SB02OD + Newton)",
         1e6 * kiwi_bench_seconds(lqr, &c, 50));
  printf("%-44s %10.1f us\n", "discrete LQR of the zoh model",
         1e6 * kiwi_bench_seconds(dlqr, &c, 50));
  printf("%-44s %10.1f us\n", "discrete Kalman gain, 12 outputs",
         1e6 * kiwi_bench_seconds(kalman, &c, 50));
  printf("%-44s %10.1f us\n", "margins of a sampled PI loop",
         1e6 * kiwi_bench_seconds(margin, &c, 50));
  static const char *const names[3] = {"PI", "LQI", "LQG"};
  for (int k = 0; k < 3; ++k) {
    c.design = (kiwi_body_design)k;
    char label[64];
    snprintf(label, sizeof label, "design of the %s body law", names[k]);
    printf("%-44s %10.1f us\n", label,
           1e6 * kiwi_bench_seconds(body_design, &c, 20));
  }
  for (int k = 0; k < 3; ++k) {
    kiwi_body_options o = KIWI_BODY_OPTIONS_INIT;
    o.design = (kiwi_body_design)k;
    kiwi_lti *law = NULL;
    kiwi_controller *ctl = NULL;
    if (kiwi_body_law(&law, p, ts, &o, &err) != KIWI_OK ||
        kiwi_controller_create(&ctl, law, 3, &err) != KIWI_OK) {
      fprintf(stderr, "bench_control: %s\n", err.message);
      return 2;
    }
    double r[3] = {0.01, 0.0, 0.0}, y[12] = {0}, u[3], sink = 0.0;
    double t[KIWI_BENCH_BATCHES];
    enum { STEPS = 1000000 };
    for (int b = 0; b < KIWI_BENCH_BATCHES; ++b) {
      double start = kiwi_bench_now();
      for (int s = 0; s < STEPS; ++s) {
        y[KIWI_MODEL_OUTPUT_DPHI_1] = 1e-3 * (double)(s & 15);
        kiwi_controller_step(ctl, r, y, u);
        sink += u[0];
      }
      t[b] = (kiwi_bench_now() - start) / STEPS;
      kiwi_controller_reset(ctl, NULL);
    }
    double per = kiwi_bench_median(t);
    char label[64];
    snprintf(label, sizeof label, "controller step, %s body law (%zu states)",
             names[k], kiwi_controller_state_count(ctl));
    printf("%-44s %10.1f million steps/s (%.0f ns; check %.3g)\n", label,
           1e-6 / per, 1e9 * per, sink);
    kiwi_controller_free(ctl);
    kiwi_lti_free(law);
  }
  kiwi_lti_free(loop);
  kiwi_lti_free(d);
  kiwi_lti_free(sys);
  kiwi_params_free(p);
  return 0;
}
