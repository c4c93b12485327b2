/*
 * The sweep's built-in metrics (src/sweep/metrics.h), of the Kiwi model or
 * any layout's (kiwi/layout.h: its first three wheels where a metric names
 * wheels 1 to 3, its every motor in validate and margin):
 *   poles:   the slowest and the fastest pole's real part (1/s) and the
 *            smallest damping ratio, of the poles away from s = 0 (the
 *            wheel angles' integrators are left out);
 *   dc_gain: wheel 1's speed per volt of u_1 at steady state (rad/s/V);
 *   step:    a 1 V step on u_1: wheel 1's speed's 10-90 % rise time and
 *            2 % settling time (s) and overshoot (%), the peak of |i_1|
 *            (A), and the steady wheel speeds (rad/s) and body velocities
 *            (m/s, rad/s). The response is the exact one at 2000 samples
 *            of a zero-order-hold recursion (a step is constant between
 *            samples) over 10 time constants of the slowest pole; the
 *            crossings are interpolated between samples;
 *   validate: a measured run (the specification's "data") simulated with
 *            the sample's parameters, speed loop included (kiwi/run.h):
 *            the pooled speed and current errors beyond the logs'
 *            quantisation, as kiwi validate reports them (fractions);
 *   margin:  the robot's own speed loop (kp_speed, ki_speed: a PI per
 *            motor on its shaft speed, continuous, without its dead
 *            time) around the model: motor 1's gain (dB) and phase (deg)
 *            margins, the phase crossover (rad/s) and the delay margin
 *            (s), the other loops closed; compare the delay margin with
 *            t_dead.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/analysis.h"
#include "kiwi/connect.h"
#include "kiwi/layout.h"
#include "kiwi/margin.h"
#include "kiwi/model.h"
#include "kiwi/run.h"
#include "kiwi/sweep.h"
#include "kiwi/sampling.h"
#include "kiwi/stepper.h"
#include "sweep/metrics.h"

/* The outputs the metrics read, of u_1 alone: wheel speeds, i_1, body
 * velocities (a 1-input, 7-output system: 7 channels' DC gains instead of
 * the 36 of the whole model). */
enum { KIWI__SUB_DPHI_1 = 0, KIWI__SUB_I_1 = 3, KIWI__SUB_OUTPUTS = 7 };

#define KIWI__STEP_SAMPLES 2000u
#define KIWI__ZERO_POLE 1e-9 /* of the largest |pole|: an integrator */

static const char *const kiwi__poles_columns[3] = {
    "pole_slowest", "pole_fastest", "damping_min"};
static const char *const kiwi__dc_columns[1] = {"dc_gain"};
static const char *const kiwi__validate_columns[2] = {"validate_speed",
                                                      "validate_current"};
static const char *const kiwi__margin_columns[4] = {
    "margin_gain_db", "margin_phase_deg", "margin_w_phase", "margin_delay"};
static const char *const kiwi__step_columns[10] = {
    "step_rise",   "step_settling", "step_overshoot", "step_peak_current",
    "step_dphi_1", "step_dphi_2",   "step_dphi_3",    "step_v_xi",
    "step_v_eta",  "step_omega"};

/* Each built-in column's unit (docs/sweeps.md's table). */
static const struct {
  const char *column, *unit;
} kiwi__column_units[] = {
    {"pole_slowest", "1/s"},     {"pole_fastest", "1/s"},
    {"damping_min", "1"},        {"dc_gain", "rad/s/V"},
    {"validate_speed", "1"},     {"validate_current", "1"},
    {"margin_gain_db", "dB"},    {"margin_phase_deg", "deg"},
    {"margin_w_phase", "rad/s"}, {"margin_delay", "s"},
    {"step_rise", "s"},          {"step_settling", "s"},
    {"step_overshoot", "%"},     {"step_peak_current", "A"},
    {"step_dphi_1", "rad/s"},    {"step_dphi_2", "rad/s"},
    {"step_dphi_3", "rad/s"},    {"step_v_xi", "m/s"},
    {"step_v_eta", "m/s"},       {"step_omega", "rad/s"}};

const char *kiwi_sweep_column_unit(const char *column) {
  if (column == NULL) {
    return NULL;
  }
  for (size_t k = 0; k < sizeof kiwi__column_units / sizeof *kiwi__column_units;
       ++k) {
    if (strcmp(column, kiwi__column_units[k].column) == 0) {
      return kiwi__column_units[k].unit;
    }
  }
  for (size_t k = 0; k < kiwi_params_name_count(); ++k) {
    if (strcmp(column, kiwi_params_name(k)) == 0) {
      return kiwi_params_unit(k);
    }
  }
  return NULL;
}

unsigned kiwi__metric_bit(const char *name, size_t length) {
  static const char *const names[KIWI__METRIC_COUNT] = {
      "poles", "dc_gain", "step", "validate", "margin"};
  for (unsigned k = 0; k < KIWI__METRIC_COUNT; ++k) {
    if (strlen(names[k]) == length && memcmp(names[k], name, length) == 0) {
      return 1u << k;
    }
  }
  return 0;
}

size_t kiwi__metric_columns(unsigned bit, const char *const **names) {
  switch (bit) {
  case KIWI__METRIC_POLES:
    *names = kiwi__poles_columns;
    return 3;
  case KIWI__METRIC_DC_GAIN:
    *names = kiwi__dc_columns;
    return 1;
  case KIWI__METRIC_VALIDATE:
    *names = kiwi__validate_columns;
    return 2;
  case KIWI__METRIC_MARGIN:
    *names = kiwi__margin_columns;
    return 4;
  default:
    *names = kiwi__step_columns;
    return 10;
  }
}

/* The poles' measures; *slowest gets the slowest pole's real part. */
static int kiwi__poles_metric(const kiwi_lti *sys, double out[3],
                              double *slowest, kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys);
  double *p = malloc((2 * n + 1) * sizeof(double));
  if (p == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "poles: out of memory");
  }
  int status = kiwi_lti_poles(sys, p, n, err);
  double largest = 0.0;
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    largest = fmax(largest, hypot(p[2 * k], p[2 * k + 1]));
  }
  out[0] = -(double)INFINITY;
  out[1] = (double)INFINITY;
  out[2] = (double)INFINITY;
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    double size = hypot(p[2 * k], p[2 * k + 1]);
    if (!(size > KIWI__ZERO_POLE * largest)) {
      continue;
    }
    out[0] = fmax(out[0], p[2 * k]);
    out[1] = fmin(out[1], p[2 * k]);
    out[2] = fmin(out[2], -p[2 * k] / size); /* the damping ratio */
  }
  *slowest = out[0];
  free(p);
  return status;
}

/* Time (s) where the samples y[k-1], y[k] (dt apart) cross level. */
static double kiwi__crossing(const double *y, size_t k, double dt,
                             double level) {
  double f = y[k] != y[k - 1] ? (level - y[k - 1]) / (y[k] - y[k - 1]) : 1.0;
  return dt * ((double)(k - 1) + fmin(1.0, fmax(0.0, f)));
}

/* Rise, settling, overshoot and peak current of the 1 V step on u_1. */
static int kiwi__step_metric(const kiwi_lti *sys, double slowest, double y_ss,
                             double out[4], kiwi_error *err) {
  for (int k = 0; k < 4; ++k) {
    out[k] = (double)NAN;
  }
  if (!(slowest < 0.0) || !isfinite(y_ss) || y_ss == 0.0) {
    return KIWI_OK; /* it never settles: nothing to time */
  }
  double dt = 10.0 / -slowest / KIWI__STEP_SAMPLES;
  kiwi_lti *d = NULL;
  kiwi_stepper *stepper = NULL;
  double *w = malloc((KIWI__STEP_SAMPLES + 1 + kiwi_lti_output_count(sys)) *
                     sizeof(double));
  int status = w != NULL ? kiwi_lti_c2d(&d, sys, dt, NULL, err)
                         : kiwi__fail(err, KIWI_ENOMEM, "step: out of memory");
  if (status == KIWI_OK) {
    status = kiwi_stepper_create(&stepper, d, err);
  }
  if (status == KIWI_OK) {
    double *y = w + KIWI__STEP_SAMPLES + 1, peak = 0.0, top = -(double)INFINITY;
    const double u[1] = {1.0};
    for (size_t k = 0; k <= KIWI__STEP_SAMPLES; ++k) {
      kiwi_stepper_step(stepper, u, y);
      w[k] = y[KIWI__SUB_DPHI_1] / y_ss; /* normalised: 1 at rest */
      peak = fmax(peak, fabs(y[KIWI__SUB_I_1]));
      top = fmax(top, w[k]);
    }
    size_t k10 = 1, k90 = 1, last = 0;
    while (k10 <= KIWI__STEP_SAMPLES && w[k10] < 0.1) {
      ++k10;
    }
    while (k90 <= KIWI__STEP_SAMPLES && w[k90] < 0.9) {
      ++k90;
    }
    for (size_t k = 0; k <= KIWI__STEP_SAMPLES; ++k) {
      if (fabs(w[k] - 1.0) > 0.02) {
        last = k;
      }
    }
    if (k90 <= KIWI__STEP_SAMPLES) {
      out[0] =
          kiwi__crossing(w, k90, dt, 0.9) - kiwi__crossing(w, k10, dt, 0.1);
    }
    if (last < KIWI__STEP_SAMPLES) {
      double level = w[last] > 1.0 ? 1.02 : 0.98;
      out[1] = kiwi__crossing(w, last + 1, dt, level);
    }
    out[2] = 100.0 * fmax(0.0, top - 1.0);
    out[3] = peak;
  }
  kiwi_stepper_free(stepper);
  kiwi_lti_free(d);
  free(w);
  return status;
}

/* The outputs of a model of N wheels (3 N + 3: angles, speeds, currents,
 * then the body velocity; the Kiwi's KIWI_MODEL_OUTPUT_* for N = 3) that
 * the metrics read: wheels 1 to 3's speeds, i_1, the body velocity. */
static void kiwi__sub_rows(size_t wheels, size_t rows[KIWI__SUB_OUTPUTS]) {
  size_t at[KIWI__SUB_OUTPUTS] = {wheels,        wheels + 1, wheels + 2,
                                  2 * wheels,    3 * wheels, 3 * wheels + 1,
                                  3 * wheels + 2};
  memcpy(rows, at, sizeof at);
}

static int kiwi__u1_system(const kiwi_lti *sys, kiwi_lti **sub,
                           kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys);
  size_t rows[KIWI__SUB_OUTPUTS];
  kiwi__sub_rows(m, rows);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C);
  const double *D = kiwi_lti_data(sys, KIWI_LTI_D);
  double *b = malloc((n + KIWI__SUB_OUTPUTS * (n + 1)) * sizeof(double));
  if (b == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "metrics: out of memory");
  }
  double *c = b + n, *d = c + KIWI__SUB_OUTPUTS * n;
  for (size_t i = 0; i < n; ++i) {
    b[i] = B[i * m];
  }
  for (size_t k = 0; k < KIWI__SUB_OUTPUTS; ++k) {
    memcpy(c + k * n, C + rows[k] * n, n * sizeof(double));
    d[k] = D[rows[k] * m];
  }
  int status = kiwi_lti_create(sub, n, 1, KIWI__SUB_OUTPUTS, 0.0,
                               kiwi_lti_data(sys, KIWI_LTI_A), b, c, d, err);
  free(b);
  return status;
}

int kiwi__metrics_compute(unsigned mask, const kiwi_lti *sys, double *out,
                          kiwi_error *err) {
  double poles[3], slowest = (double)NAN, gain[KIWI__SUB_OUTPUTS];
  int status = KIWI_OK;
  if (mask & (KIWI__METRIC_POLES | KIWI__METRIC_STEP)) {
    status = kiwi__poles_metric(sys, poles, &slowest, err);
  }
  kiwi_lti *sub = NULL;
  if (status == KIWI_OK &&
      (mask & (KIWI__METRIC_DC_GAIN | KIWI__METRIC_STEP))) {
    status = kiwi__u1_system(sys, &sub, err);
    if (status == KIWI_OK) {
      status = kiwi_lti_dc_gain(sub, NULL, gain, KIWI__SUB_OUTPUTS, NULL, err);
    }
  }
  size_t at = 0;
  if (status == KIWI_OK && (mask & KIWI__METRIC_POLES)) {
    memcpy(out + at, poles, sizeof poles);
    at += 3;
  }
  if (status == KIWI_OK && (mask & KIWI__METRIC_DC_GAIN)) {
    out[at++] = gain[KIWI__SUB_DPHI_1];
  }
  if (status == KIWI_OK && (mask & KIWI__METRIC_STEP)) {
    status =
        kiwi__step_metric(sub, slowest, gain[KIWI__SUB_DPHI_1], out + at, err);
    static const int steady[6] = {0, 1, 2, 4, 5, 6}; /* of the 7 outputs */
    for (int k = 0; k < 6; ++k) {
      out[at + 4 + (size_t)k] = gain[steady[k]];
    }
  }
  kiwi_lti_free(sub);
  return status;
}

int kiwi__validate_metric(const kiwi_params *params,
                          const kiwi_measurement *run, double out[2],
                          kiwi_error *err) {
  size_t rows = kiwi_measurement_row_count(run);
  size_t cells = kiwi_layout_wheel_count(params) * rows;
  double *series = malloc((2 * cells + 1) * sizeof(double));
  if (series == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "validate: out of memory");
  }
  kiwi_run_columns columns = KIWI_RUN_COLUMNS_INIT; /* the robot's motors */
  columns.motors = kiwi_layout_wheel_count(params);
  int status = kiwi_run_simulate(params, run, &columns, series, cells,
                                 series + cells, cells, err);
  kiwi_run_fit fit = KIWI_RUN_FIT_INIT;
  if (status == KIWI_OK) {
    status = kiwi_run_compare(run, &columns, series, series + cells, &fit, err);
  }
  out[0] = fit.pooled[0];
  out[1] = fit.pooled[1];
  free(series);
  return status;
}

/* The plant of the speed loops: the model's voltages to each wheel's
 * motor-shaft speed dphi_i / gear_i (rad/s), on the states that drive
 * (3 .. n - 1: the wheel speeds or body velocity, and the currents). The
 * first three states (the Kiwi's wheel angles, a layout's displacement)
 * integrate the others and nothing reads them: leaving them out is exact,
 * and keeps three poles at s = 0 that the speeds cannot see out of the
 * loop, where rounding (it differs between BLAS) could move them off
 * w = 0. */
static int kiwi__shaft_plant(const kiwi_params *params, const kiwi_lti *sys,
                             kiwi_lti **plant, kiwi_error *err) {
  enum { DROP = 3 };
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys);
  size_t k = n - DROP;
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C);
  double *a = malloc((k * k + k * m + m * k + m * m + 1) * sizeof(double));
  if (a == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "margin: out of memory");
  }
  double *b = a + k * k, *c = b + k * m, *d = c + m * k;
  memset(d, 0, m * m * sizeof(double));
  for (size_t i = 0; i < k; ++i) {
    memcpy(a + i * k, A + (DROP + i) * n + DROP, k * sizeof(double));
    memcpy(b + i * m, B + (DROP + i) * m, m * sizeof(double));
  }
  int status = KIWI_OK;
  for (size_t i = 0; status == KIWI_OK && i < m; ++i) {
    kiwi_wheel wheel;
    status = kiwi_layout_wheel(params, i, &wheel, err);
    for (size_t j = 0; status == KIWI_OK && j < k; ++j) {
      c[i * k + j] = C[(m + i) * n + DROP + j] / wheel.gear; /* speeds */
    }
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_create(plant, k, m, m, 0.0, a, b, c, d, err);
  }
  free(a);
  return status;
}

int kiwi__margin_metric(const kiwi_params *params, const kiwi_lti *sys,
                        double out[4], kiwi_error *err) {
  double kp = 0.0, ki = 0.0;
  int status = kiwi_params_get(params, "kp_speed", &kp, err);
  if (status == KIWI_OK) {
    status = kiwi_params_get(params, "ki_speed", &ki, err);
  }
  if (status == KIWI_OK && !(kp > 0.0)) {
    return kiwi__fail(err, KIWI_EARG,
                      "margin: kp_speed is 0: no speed loop to measure");
  }
  if (status != KIWI_OK) {
    return status;
  }
  /* the PIs: x' = e, u = ki x + kp e, one a motor side by side */
  enum { MAX = KIWI_LAYOUT_MAX_WHEELS };
  size_t m = kiwi_lti_input_count(sys);
  double pa[MAX * MAX] = {0}, pb[MAX * MAX] = {0}, pc[MAX * MAX] = {0},
                  pd[MAX * MAX] = {0};
  for (size_t k = 0; k < m; ++k) {
    pb[(m + 1) * k] = 1.0;
    pc[(m + 1) * k] = ki;
    pd[(m + 1) * k] = kp;
  }
  kiwi_lti *pi = NULL, *plant = NULL, *loop = NULL;
  status = kiwi_lti_create(&pi, m, m, m, 0.0, pa, pb, pc, pd, err);
  if (status == KIWI_OK) {
    status = kiwi__shaft_plant(params, sys, &plant, err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_series(&loop, pi, plant, err);
  }
  kiwi_margins margins[MAX];
  for (size_t k = 0; k < MAX; ++k) {
    margins[k] = (kiwi_margins)KIWI_MARGINS_INIT;
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_loop_margins(loop, margins, m, err);
  }
  out[0] = margins[0].gain_margin_db;
  out[1] = margins[0].phase_margin;
  out[2] = margins[0].w_phase;
  out[3] = margins[0].delay_margin;
  kiwi_lti_free(pi);
  kiwi_lti_free(plant);
  kiwi_lti_free(loop);
  return status;
}
