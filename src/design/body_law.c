/*
 * The Kiwi robot's body-velocity laws (kiwi/controller.h) as discrete
 * systems: inverse kinematics and a PI per wheel; LQI on the coupled speed
 * model (wheel speeds and currents measured); LQG, the same LQI gains on a
 * Kalman current estimate from the wheel speeds alone.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "params/params_internal.h"
#include "numeric/dense.h"
#include "design/control_laws.h"
#include "kiwi/analysis.h"
#include "kiwi/control_laws.h"
#include "kiwi/design.h"
#include "kiwi/kinematics.h"
#include "kiwi/model.h"
#include "kiwi/sampling.h"

int kiwi_body_options_init(kiwi_body_options *options, unsigned version) {
  static const kiwi_body_options defaults = KIWI_BODY_OPTIONS_INIT;
  return kiwi__init_versioned(options, &defaults, sizeof defaults, version,
                              KIWI_BODY_OPTIONS_VERSION, "kiwi_body_options",
                              "kiwi_body_options_init");
}

/* J (3 x 3, row-major): wheel speeds (rad/s) of body velocities. */
static int kiwi__inverse_kinematics(const kiwi_params *params, double J[9],
                                    kiwi_error *err) {
  for (int k = 0; k < 3; ++k) {
    double body[3] = {0, 0, 0}, wheels[3];
    body[k] = 1.0;
    int status = kiwi_kinematics_body_to_wheels(params, body, wheels, err);
    if (status != KIWI_OK) {
      return status;
    }
    for (int i = 0; i < 3; ++i) {
      J[i * 3 + k] = wheels[i];
    }
  }
  return KIWI_OK;
}

/* The model without its wheel angles: the speeds and currents (states
 * 3..8), the voltages, and three of the model's outputs from `first` on
 * (KIWI_MODEL_OUTPUT_V_XI: the body velocities; _DPHI_1: the wheel
 * speeds), sampled by zoh at ts. */
static int kiwi__speed_model(kiwi_lti **out, const kiwi_params *params,
                             double ts, int first, kiwi_error *err) {
  kiwi_lti *full = NULL, *speeds = NULL;
  int status = kiwi_model_create(&full, params, err);
  if (status != KIWI_OK) {
    return status;
  }
  const double *A = kiwi_lti_data(full, KIWI_LTI_A);
  const double *B = kiwi_lti_data(full, KIWI_LTI_B);
  const double *C = kiwi_lti_data(full, KIWI_LTI_C);
  double a[36], b[18], c[18];
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      a[i * 6 + j] = A[(i + 3) * 9 + j + 3];
    }
    for (int j = 0; j < 3; ++j) {
      b[i * 3 + j] = B[(i + 3) * 3 + j];
      c[j * 6 + i] = C[(j + first) * 9 + i + 3];
    }
  }
  status = kiwi_lti_create(&speeds, 6, 3, 3, 0.0, a, b, c, NULL, err);
  kiwi_lti_free(full);
  if (status == KIWI_OK) {
    status = kiwi_lti_c2d(out, speeds, ts, NULL, err);
  }
  kiwi_lti_free(speeds);
  return status;
}

/* K = [Kx Ki] (3 x 9, row-major) of the LQI on the sampled speed model:
 * u = -Kx [speeds; currents] - Ki x_i, x_i[k+1] = x_i + T (r - v). */
static int kiwi__body_lqi_gain(const kiwi_params *params, double ts,
                               const kiwi_body_options *o, double K[27],
                               kiwi_error *err) {
  kiwi_lti *model = NULL;
  int status =
      kiwi__speed_model(&model, params, ts, KIWI_MODEL_OUTPUT_V_XI, err);
  if (status != KIWI_OK) {
    return status;
  }
  double Q[81] = {0}, R[9] = {0};
  for (int k = 0; k < 9; ++k) {
    Q[k * 10] = k < 3 ? o->q_speed : (k < 6 ? o->q_current : o->q_integral);
  }
  for (int k = 0; k < 3; ++k) {
    R[k * 4] = o->r_voltage;
  }
  const size_t body[3] = {0, 1, 2};
  status = kiwi_lti_lqi(model, body, 3, Q, R, NULL, K, 27, NULL, 0, NULL, err);
  kiwi_lti_free(model);
  return status;
}

/* The LQI law: x_i[k+1] = x_i + T (r - v), u = -Ki x_i - Kx [speeds;
 * currents], from the measurements' outputs 3..8 and 9..11. */
static int kiwi__body_lqi(kiwi_lti **out, const kiwi_params *params, double ts,
                          const kiwi_body_options *o, kiwi_error *err) {
  double K[27];
  int status = kiwi__body_lqi_gain(params, ts, o, K, err);
  if (status != KIWI_OK) {
    return status;
  }
  double A[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, B[45] = {0}, C[9], D[45] = {0};
  for (int i = 0; i < 3; ++i) {
    B[i * 15 + i] = ts;                               /* + T r */
    B[i * 15 + 3 + KIWI_MODEL_OUTPUT_V_XI + i] = -ts; /* - T v */
    for (int j = 0; j < 3; ++j) {
      C[i * 3 + j] = -K[i * 9 + 6 + j];
    }
    for (int j = 0; j < 6; ++j) { /* - Kx on outputs 3..8 */
      D[i * 15 + 3 + KIWI_MODEL_OUTPUT_DPHI_1 + j] = -K[i * 9 + j];
    }
  }
  return kiwi_lti_create(out, 3, 15, 3, ts, A, B, C, D, err);
}

/* The LQG law: the LQI gains on x_f = x_hat + M (y_w - Cw x_hat), the
 * current (filter-form) Kalman estimate of the speeds and currents from
 * the wheel speeds y_w (outputs 3..5) alone, with the voltages' noise as
 * process noise. States [x_hat (6); x_i (3)]:
 *   u = -Kx x_f - Ki x_i,  x_hat+ = Ad x_f + Bd u,  x_f = E x_hat + M y_w,
 *   E = I - M Cw,  x_i+ = x_i + T (r - Cw_v y_w).
 * The integral is of the measured body velocity (Cw_v: the wheel-speed
 * columns of Cv; the body velocity depends on nothing else), not of the
 * estimate: friction the model does not know biases the estimate, and an
 * integral of it would hold that bias as a tracking error. */
/* The LQG law's matrices (9 states: the estimate and the integrals; 15
 * inputs: the references and the model's outputs; 3 voltages) from the
 * LQI gain K (3 x 9), the filter gain M (6 x 3) and the speed models. */
static void kiwi__body_lqg_matrices(const kiwi_lti *wheels,
                                    const kiwi_lti *body, const double K[27],
                                    const double M[18], double ts, double A[81],
                                    double B[135], double C[27], double D[45]) {
  const double *Ad = kiwi_lti_data(wheels, KIWI_LTI_A);
  const double *Bd = kiwi_lti_data(wheels, KIWI_LTI_B);
  const double *Cv = kiwi_lti_data(body, KIWI_LTI_C);
  double Kx[18], Ki[9]; /* K = [Kx Ki], 3 x 6 and 3 x 3 */
  for (int i = 0; i < 3; ++i) {
    memcpy(Kx + i * 6, K + i * 9, 6 * sizeof(double));
    memcpy(Ki + i * 3, K + i * 9 + 6, 3 * sizeof(double));
  }
  double E[36], F[36], FE[36], BKi[18], FM[18], KE[18], KM[9];
  for (int i = 0; i < 6; ++i) { /* E = I - M Cw, Cw = [I 0] */
    for (int j = 0; j < 6; ++j) {
      E[i * 6 + j] = (i == j) - (j < 3 ? M[i * 3 + j] : 0.0);
    }
  }
  kiwi__matmul(Bd, Kx, F, 6, 3, 6); /* F = Ad - Bd Kx */
  for (int k = 0; k < 36; ++k) {
    F[k] = Ad[k] - F[k];
  }
  kiwi__matmul(F, E, FE, 6, 6, 6);            /* x_hat+ from x_hat */
  kiwi__matmul(Bd, Ki, BKi, 6, 3, 3);         /* x_hat+ from x_i: -Bd Ki */
  kiwi__matmul(F, M, FM, 6, 6, 3);            /* x_hat+ from y_w */
  kiwi__matmul(Kx, E, KE, 3, 6, 6);           /* u from x_hat: -Kx E */
  kiwi__matmul(Kx, M, KM, 3, 6, 3);           /* u from y_w: -Kx M */
  const int w = 3 + KIWI_MODEL_OUTPUT_DPHI_1; /* y_w's first column of B, D */
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      A[i * 9 + j] = FE[i * 6 + j];
    }
    for (int j = 0; j < 3; ++j) {
      A[i * 9 + 6 + j] = -BKi[i * 3 + j];
      B[i * 15 + w + j] = FM[i * 3 + j];
    }
  }
  for (int i = 0; i < 3; ++i) { /* x_i+ = x_i + T (r - Cw_v y_w) */
    A[(6 + i) * 9 + 6 + i] = 1.0;
    B[(6 + i) * 15 + i] = ts;
    for (int j = 0; j < 3; ++j) {
      B[(6 + i) * 15 + w + j] = -ts * Cv[i * 6 + j];
    }
  }
  for (int i = 0; i < 3; ++i) { /* u = -Kx E x_hat - Ki x_i - Kx M y_w */
    for (int j = 0; j < 6; ++j) {
      C[i * 9 + j] = -KE[i * 6 + j];
    }
    for (int j = 0; j < 3; ++j) {
      C[i * 9 + 6 + j] = -Ki[i * 3 + j];
      D[i * 15 + w + j] = -KM[i * 3 + j];
    }
  }
}

static int kiwi__body_lqg(kiwi_lti **out, const kiwi_params *params, double ts,
                          const kiwi_body_options *o, kiwi_error *err) {
  double K[27], M[18];
  int status = kiwi__body_lqi_gain(params, ts, o, K, err);
  kiwi_lti *wheels = NULL, *body = NULL;
  if (status == KIWI_OK) {
    status =
        kiwi__speed_model(&wheels, params, ts, KIWI_MODEL_OUTPUT_DPHI_1, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__speed_model(&body, params, ts, KIWI_MODEL_OUTPUT_V_XI, err);
  }
  if (status == KIWI_OK) {
    double Qn[9] = {0}, Rn[9] = {0};
    for (int k = 0; k < 3; ++k) {
      Qn[k * 4] = o->voltage_noise * o->voltage_noise;
      Rn[k * 4] = o->speed_noise * o->speed_noise;
    }
    kiwi_kalman_options kalman = KIWI_KALMAN_OPTIONS_INIT;
    kalman.form = KIWI_KALMAN_FILTER;
    status = kiwi_lti_kalman(wheels, Qn, Rn, NULL, &kalman, M, 18, NULL, 0,
                             NULL, 0, NULL, err);
  }
  if (status != KIWI_OK) {
    kiwi_lti_free(wheels);
    kiwi_lti_free(body);
    return status;
  }
  double A[81] = {0}, B[135] = {0}, C[27], D[45] = {0};
  kiwi__body_lqg_matrices(wheels, body, K, M, ts, A, B, C, D);
  kiwi_lti_free(wheels);
  kiwi_lti_free(body);
  return kiwi_lti_create(out, 9, 15, 3, ts, A, B, C, D, err);
}

/* The body laws' names: references r_v_xi, r_v_eta, r_omega (with their
 * units), then the model's outputs, then the voltages u_1..u_3. */
static int kiwi__body_names(kiwi_lti *law, const kiwi_params *params,
                            kiwi_error *err) {
  static const char *const references[3][2] = {
      {"r_v_xi", "m/s"}, {"r_v_eta", "m/s"}, {"r_omega", "rad/s"}};
  kiwi_lti *model = NULL;
  int status = kiwi__law_names(law, 3, err);
  if (status == KIWI_OK) {
    status = kiwi_model_create(&model, params, err);
  }
  for (size_t k = 0; status == KIWI_OK && k < 3; ++k) {
    status = kiwi_lti_set_name(law, KIWI_LTI_INPUT, k, references[k][0],
                               references[k][1], err);
  }
  for (size_t k = 0; status == KIWI_OK && k < KIWI_MODEL_OUTPUTS; ++k) {
    status = kiwi_lti_set_name(law, KIWI_LTI_INPUT, 3 + k,
                               kiwi_lti_name(model, KIWI_LTI_OUTPUT, k),
                               kiwi_lti_unit(model, KIWI_LTI_OUTPUT, k), err);
  }
  kiwi_lti_free(model);
  return status;
}

/* PI gains of wheel 1 from the model: its speed per volt g (the DC gain of
 * dphi_1 / u_1) and the slowest mechanical pole p make G ~ g p / (s + p);
 * ki / kp = p cancels the pole and kp = w_c / (g p) crosses over at w_c
 * (0: 5 p). */
static int kiwi__tune_pi(const kiwi_params *params, double bandwidth,
                         double *kp, double *ki, kiwi_error *err) {
  kiwi_lti *model = NULL;
  int status = kiwi_model_create(&model, params, err);
  double gain[36], poles[18];
  if (status == KIWI_OK) {
    status = kiwi_lti_dc_gain(model, NULL, gain, 36, NULL, err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_poles(model, poles, 9, err);
  }
  kiwi_lti_free(model);
  if (status != KIWI_OK) {
    return status;
  }
  double p = (double)INFINITY;
  for (int k = 0; k < 9; ++k) {
    double size = hypot(poles[2 * k], poles[2 * k + 1]);
    if (size > 1e-9 && size < p) {
      p = size;
    }
  }
  double g = gain[KIWI_MODEL_OUTPUT_DPHI_1 * 3 + 0];
  if (!(g > 0.0) || !isfinite(p)) {
    return kiwi__fail(err, KIWI_EARG,
                      "kiwi_body_law: the model has no positive speed per "
                      "volt to tune a PI on (give kp and ki)");
  }
  double wc = bandwidth > 0.0 ? bandwidth : 5.0 * p;
  *kp = wc / (g * p);
  *ki = *kp * p;
  return KIWI_OK;
}

/* Inverse kinematics to wheel-speed references, a PI per wheel. */
static int kiwi__body_pi(kiwi_lti **out, const kiwi_params *params, double ts,
                         const kiwi_body_options *o, kiwi_error *err) {
  double J[9], S[36] = {0};
  int status = kiwi__inverse_kinematics(params, J, err);
  if (status != KIWI_OK) {
    return status;
  }
  for (int k = 0; k < 3; ++k) {
    S[k * 12 + KIWI_MODEL_OUTPUT_DPHI_1 + k] = 1.0;
  }
  double kp0 = o->kp, ki0 = o->ki;
  if (kp0 == 0.0 && ki0 == 0.0) {
    status = kiwi__tune_pi(params, o->bandwidth, &kp0, &ki0, err);
    if (status != KIWI_OK) {
      return status;
    }
  }
  const double kp[3] = {kp0, kp0, kp0}, ki[3] = {ki0, ki0, ki0};
  return kiwi__pi_block(out, 3, 3, 12, J, S, kp, ki, ts, err);
}

int kiwi_body_law(kiwi_lti **out, const kiwi_params *params, double ts,
                  const kiwi_body_options *options, kiwi_error *err) {
  const char *who = "kiwi_body_law";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(params, who, err);
  if (kiwi__params_need_kiwi(params, who, err) != KIWI_OK) {
    return KIWI_EPARAM;
  }
  kiwi_body_options defaults = KIWI_BODY_OPTIONS_INIT;
  const kiwi_body_options *o = options != NULL ? options : &defaults;
  int status = kiwi__check_version(o->version, KIWI_BODY_OPTIONS_VERSION,
                                   "kiwi_body_options", who, err);
  if (status != KIWI_OK) {
    return status;
  }
  if (!(ts > 0.0) || !isfinite(ts)) {
    return kiwi__fail(err, KIWI_EARG, "%s: ts = %g s: need ts > 0", who, ts);
  }
  if (o->design == KIWI_BODY_LQI || o->design == KIWI_BODY_LQG) {
    /* their squares are the covariances: both must be finite and > 0
     * (1e300 V squared overflowed, and Kalman's "Qn" took the blame) */
    const double largest = 1e150, smallest = 1e-150;
    if (o->design == KIWI_BODY_LQG &&
        !(o->voltage_noise >= smallest && o->speed_noise >= smallest &&
          o->voltage_noise <= largest && o->speed_noise <= largest)) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: voltage_noise = %g V, speed_noise = %g rad/s: "
                        "the LQG's noise levels must lie in [1e-150, 1e150] "
                        "(their squares are the noise covariances)",
                        who, o->voltage_noise, o->speed_noise);
    }
    status = o->design == KIWI_BODY_LQI
                 ? kiwi__body_lqi(out, params, ts, o, err)
                 : kiwi__body_lqg(out, params, ts, o, err);
  } else if (o->design == KIWI_BODY_PI) {
    status = kiwi__body_pi(out, params, ts, o, err);
  } else {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: design = %d: KIWI_BODY_PI, KIWI_BODY_LQI or "
                      "KIWI_BODY_LQG",
                      who, (int)o->design);
  }
  if (status == KIWI_OK) {
    status = kiwi__body_names(*out, params, err);
  }
  if (status != KIWI_OK) {
    kiwi_lti_free(*out);
    *out = NULL;
  }
  return status;
}
