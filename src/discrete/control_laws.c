/*
 * Ready-made control laws (kiwi/controller.h) as discrete systems: a PI
 * per channel, and the Kiwi robot's body-velocity laws (inverse kinematics
 * and a PI per wheel, or LQI on the coupled speed model).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/analysis.h"
#include "kiwi/controller.h"
#include "kiwi/design.h"
#include "kiwi/kinematics.h"
#include "kiwi/model.h"
#include "kiwi/sampling.h"

/* Names "r_1".., "y_1".. and "u_1".. (inputs, outputs), units left empty. */
static int kiwi__law_names(kiwi_lti *law, size_t references, kiwi_error *err) {
  int status = KIWI_OK;
  size_t inputs = kiwi_lti_input_count(law);
  for (size_t k = 0; status == KIWI_OK && k < inputs; ++k) {
    char name[32];
    (void)snprintf(name, sizeof name, "%s_%zu", k < references ? "r" : "y",
                   k < references ? k + 1 : k - references + 1);
    status = kiwi_lti_set_name(law, KIWI_LTI_INPUT, k, name, NULL, err);
  }
  for (size_t k = 0; status == KIWI_OK && k < kiwi_lti_output_count(law); ++k) {
    char name[32];
    (void)snprintf(name, sizeof name, "u_%zu", k + 1);
    status = kiwi_lti_set_name(law, KIWI_LTI_OUTPUT, k, name, "V", err);
  }
  return status;
}

/* The law x[k+1] = x + T (F r - S y), u = diag(ki) x + diag(kp) (F r - S
 * y) of c channels with references nr (F: c x nr) and measurements ny
 * (S: c x ny). */
static int kiwi__pi_block(kiwi_lti **out, size_t c, size_t nr, size_t ny,
                          const double *F, const double *S, const double *kp,
                          const double *ki, double ts, kiwi_error *err) {
  size_t m = nr + ny;
  double *A = calloc(c * c + c * m + c * c + c * m + 1, sizeof(double));
  if (A == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "kiwi_controller_pi_law: no memory");
  }
  double *B = A + c * c, *C = B + c * m, *D = C + c * c;
  for (size_t i = 0; i < c; ++i) {
    A[i * c + i] = 1.0;
    C[i * c + i] = ki[i];
    for (size_t j = 0; j < nr; ++j) {
      B[i * m + j] = ts * F[i * nr + j];
      D[i * m + j] = kp[i] * F[i * nr + j];
    }
    for (size_t j = 0; j < ny; ++j) {
      B[i * m + nr + j] = -ts * S[i * ny + j];
      D[i * m + nr + j] = -kp[i] * S[i * ny + j];
    }
  }
  int status = kiwi_lti_create(out, c, m, c, ts, A, B, C, D, err);
  free(A);
  if (status == KIWI_OK) {
    status = kiwi__law_names(*out, nr, err);
  }
  if (status != KIWI_OK) {
    kiwi_lti_free(*out);
    *out = NULL;
  }
  return status;
}

int kiwi_controller_pi_law(kiwi_lti **out, size_t channels, const double *kp,
                           const double *ki, const size_t *measured,
                           size_t measurements, double ts, kiwi_error *err) {
  const char *who = "kiwi_controller_pi_law";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(kp, who, err);
  KIWI__REQUIRE(ki, who, err);
  KIWI__REQUIRE(measured, who, err);
  if (channels == 0 || !(ts > 0.0)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: channels = %zu, ts = %g s: need at least one "
                      "channel and ts > 0",
                      who, channels, ts);
  }
  for (size_t k = 0; k < channels; ++k) {
    if (measured[k] >= measurements) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: measured[%zu] = %zu of %zu measurements", who, k,
                        measured[k], measurements);
    }
  }
  double *F =
      calloc(channels * channels + channels * measurements + 1, sizeof(double));
  if (F == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  double *S = F + channels * channels;
  for (size_t k = 0; k < channels; ++k) {
    F[k * channels + k] = 1.0;
    S[k * measurements + measured[k]] = 1.0;
  }
  int status = kiwi__pi_block(out, channels, channels, measurements, F, S, kp,
                              ki, ts, err);
  free(F);
  return status;
}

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
 * 3..8), the voltages, the body velocities (outputs 9..11), sampled by zoh
 * at ts. */
static int kiwi__speed_model(kiwi_lti **out, const kiwi_params *params,
                             double ts, kiwi_error *err) {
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
      c[j * 6 + i] = C[(j + 9) * 9 + i + 3];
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

/* The LQI law: x_i[k+1] = x_i + T (r - v), u = -Ki x_i - Kx [speeds;
 * currents], from the measurements' outputs 3..8 and 9..11. */
static int kiwi__body_lqi(kiwi_lti **out, const kiwi_params *params, double ts,
                          const kiwi_body_options *o, kiwi_error *err) {
  kiwi_lti *model = NULL;
  int status = kiwi__speed_model(&model, params, ts, err);
  if (status != KIWI_OK) {
    return status;
  }
  double Q[81] = {0}, R[9] = {0}, K[27];
  for (int k = 0; k < 9; ++k) {
    Q[k * 10] = k < 3 ? o->q_speed : (k < 6 ? o->q_current : o->q_integral);
  }
  for (int k = 0; k < 3; ++k) {
    R[k * 4] = o->r_voltage;
  }
  const size_t body[3] = {0, 1, 2};
  status = kiwi_lti_lqi(model, body, 3, Q, R, NULL, K, 27, NULL, 0, NULL, err);
  kiwi_lti_free(model);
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
  status = kiwi_lti_create(out, 3, 15, 3, ts, A, B, C, D, err);
  if (status == KIWI_OK) {
    status = kiwi__law_names(*out, 3, err);
  }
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

int kiwi_body_law(kiwi_lti **out, const kiwi_params *params, double ts,
                  const kiwi_body_options *options, kiwi_error *err) {
  const char *who = "kiwi_body_law";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(params, who, err);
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
  if (o->design == KIWI_BODY_LQI) {
    return kiwi__body_lqi(out, params, ts, o, err);
  }
  if (o->design != KIWI_BODY_PI) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: design = %d: KIWI_BODY_PI or KIWI_BODY_LQI", who,
                      (int)o->design);
  }
  double J[9], S[36] = {0};
  status = kiwi__inverse_kinematics(params, J, err);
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
