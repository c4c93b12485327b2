/*
 * The body-velocity laws (kiwi/control_laws.h) of the Kiwi or of any
 * layout (kiwi/layout.h) as discrete systems: inverse kinematics and a PI
 * per wheel; LQI on the coupled speed model (the speed states and currents
 * measured); LQG, the same LQI gains on a Kalman estimate from the wheel
 * speeds alone, the integral of the body velocity the wheel speeds give by
 * least squares.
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
#include "kiwi/layout.h"
#include "kiwi/model.h"
#include "kiwi/sampling.h"

int kiwi_body_options_init(kiwi_body_options *options, unsigned version) {
  static const kiwi_body_options defaults = KIWI_BODY_OPTIONS_INIT;
  return kiwi__init_versioned(options, &defaults, sizeof defaults, version,
                              KIWI_BODY_OPTIONS_VERSION, "kiwi_body_options",
                              "kiwi_body_options_init");
}

enum { NW = KIWI_LAYOUT_MAX_WHEELS, NS = 3 + NW, NYM = 3 * NW + 3 };

/* What the laws need of the plant, the Kiwi's or any layout's model: its
 * n wheels (and voltages), ny outputs, and the ns = 3 + n "speed" states
 * that follow the three positions (the Kiwi's wheel speeds and currents, a
 * layout's body velocity and currents), each equal to one model output. */
typedef struct kiwi__body_plant {
  size_t n, ny, ns;
  size_t dphi, body; /* the first wheel-speed and body-velocity outputs */
  size_t state_output[NS];
  double H[NW * 3];   /* wheel speeds of a body velocity (n x 3) */
  double Hls[3 * NW]; /* body velocity of wheel speeds, least squares */
  int layout;
} kiwi__body_plant;

static int kiwi__body_plant_read(const kiwi_params *params,
                                 kiwi__body_plant *pl, kiwi_error *err) {
  pl->n = kiwi_layout_wheel_count(params);
  pl->layout = kiwi__params_wheels(params) != 0; /* no l: a layout */
  size_t n = pl->n;
  pl->ny = 3 * n + 3;
  pl->ns = 3 + n;
  pl->dphi = pl->layout ? n : KIWI_MODEL_OUTPUT_DPHI_1;
  pl->body = pl->layout ? 3 * n : KIWI_MODEL_OUTPUT_V_XI;
  for (size_t k = 0; k < pl->ns; ++k) { /* Kiwi: outputs 3..8 */
    pl->state_output[k] = !pl->layout ? 3 + k
                          : k < 3     ? 3 * n + k
                                      : 2 * n + (k - 3);
  }
  int status = kiwi_layout_jacobian(params, pl->H, NW * 3, err);
  for (size_t j = 0; status == KIWI_OK && j < n; ++j) {
    double w[NW] = {0}, b[3];
    w[j] = 1.0;
    status = kiwi_layout_wheels_to_body(params, w, n, b, err);
    for (size_t k = 0; k < 3; ++k) {
      pl->Hls[k * n + j] = b[k];
    }
  }
  return status;
}

/* The model without its positions: the ns speed states, the n voltages,
 * and three or n of the model's outputs from `first` on (the body
 * velocities or the wheel speeds), sampled by zoh at ts. */
static int kiwi__speed_model(kiwi_lti **out, const kiwi_params *params,
                             const kiwi__body_plant *pl, double ts,
                             size_t first, size_t count, kiwi_error *err) {
  kiwi_lti *full = NULL, *speeds = NULL;
  int status = kiwi_model_create(&full, params, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t nx = 3 + pl->ns, n = pl->n, ns = pl->ns;
  const double *A = kiwi_lti_data(full, KIWI_LTI_A);
  const double *B = kiwi_lti_data(full, KIWI_LTI_B);
  const double *C = kiwi_lti_data(full, KIWI_LTI_C);
  double a[NS * NS], b[NS * NW], c[NW * NS];
  for (size_t i = 0; i < ns; ++i) {
    for (size_t j = 0; j < ns; ++j) {
      a[i * ns + j] = A[(i + 3) * nx + j + 3];
    }
    for (size_t j = 0; j < n; ++j) {
      b[i * n + j] = B[(i + 3) * n + j];
    }
    for (size_t j = 0; j < count; ++j) {
      c[j * ns + i] = C[(j + first) * nx + i + 3];
    }
  }
  status = kiwi_lti_create(&speeds, ns, n, count, 0.0, a, b, c, NULL, err);
  kiwi_lti_free(full);
  if (status == KIWI_OK) {
    status = kiwi_lti_c2d(out, speeds, ts, NULL, err);
  }
  kiwi_lti_free(speeds);
  return status;
}

/* K = [Kx Ki] (n x (ns + 3), row-major) of the LQI on the sampled speed
 * model: u = -Kx s - Ki x_i, x_i[k+1] = x_i + T (r - v). The speeds weigh
 * q_speed per wheel speed: a layout's body velocity b by q_speed H^T H. */
static int kiwi__body_lqi_gain(const kiwi_params *params,
                               const kiwi__body_plant *pl, double ts,
                               const kiwi_body_options *o, double *K,
                               kiwi_error *err) {
  kiwi_lti *model = NULL;
  int status = kiwi__speed_model(&model, params, pl, ts, pl->body, 3, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t nq = pl->ns + 3, n = pl->n;
  double Q[(NS + 3) * (NS + 3)] = {0}, R[NW * NW] = {0};
  for (size_t k = 0; k < nq; ++k) {
    Q[k * nq + k] =
        k < 3 ? o->q_speed : (k < pl->ns ? o->q_current : o->q_integral);
  }
  for (size_t a = 0; pl->layout && a < 3; ++a) {
    for (size_t b = 0; b < 3; ++b) {
      double sum = 0.0;
      for (size_t i = 0; i < n; ++i) {
        sum += pl->H[3 * i + a] * pl->H[3 * i + b];
      }
      Q[a * nq + b] = o->q_speed * sum;
    }
  }
  for (size_t k = 0; k < n; ++k) {
    R[k * n + k] = o->r_voltage;
  }
  const size_t body[3] = {0, 1, 2};
  status =
      kiwi_lti_lqi(model, body, 3, Q, R, NULL, K, n * nq, NULL, 0, NULL, err);
  kiwi_lti_free(model);
  return status;
}

/* The LQI law: x_i[k+1] = x_i + T (r - v), u = -Ki x_i - Kx s, with the
 * speed states s read from the model's outputs that equal them. */
static int kiwi__body_lqi(kiwi_lti **out, const kiwi_params *params,
                          const kiwi__body_plant *pl, double ts,
                          const kiwi_body_options *o, kiwi_error *err) {
  double K[NW * (NS + 3)];
  int status = kiwi__body_lqi_gain(params, pl, ts, o, K, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = pl->n, nq = pl->ns + 3, m = 3 + pl->ny;
  double A[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, B[3 * (3 + NYM)] = {0};
  double C[NW * 3], D[NW * (3 + NYM)] = {0};
  for (size_t i = 0; i < 3; ++i) {
    B[i * m + i] = ts;                 /* + T r */
    B[i * m + 3 + pl->body + i] = -ts; /* - T v */
  }
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < 3; ++j) {
      C[i * 3 + j] = -K[i * nq + pl->ns + j];
    }
    for (size_t j = 0; j < pl->ns; ++j) {
      D[i * m + 3 + pl->state_output[j]] = -K[i * nq + j];
    }
  }
  return kiwi_lti_create(out, 3, m, n, ts, A, B, C, D, err);
}

/* The LQG law: the LQI gains on x_f = x_hat + M (y_w - Cw x_hat), the
 * current (filter-form) Kalman estimate of the speed states from the n
 * wheel speeds y_w alone, with the voltages' noise as process noise.
 * States [x_hat (ns); x_i (3)]:
 *   u = -Kx x_f - Ki x_i,  x_hat+ = Ad x_f + Bd u,  x_f = E x_hat + M y_w,
 *   E = I - M Cw,  x_i+ = x_i + T (r - Hls y_w).
 * The integral is of the measured body velocity (Hls: the body velocity of
 * the wheel speeds, least squares for more than three), not of the
 * estimate: friction the model does not know biases the estimate, and an
 * integral of it would hold that bias as a tracking error. */
typedef struct kiwi__lqg_parts {
  const double *Ad, *Bd, *Cw; /* the wheel-speed model, sampled */
  const double *K, *M;        /* n x (ns + 3) and ns x n */
} kiwi__lqg_parts;

static void kiwi__body_lqg_matrices(const kiwi__body_plant *pl,
                                    const kiwi__lqg_parts *p, double ts,
                                    double *A, double *B, double *C,
                                    double *D) {
  size_t n = pl->n, ns = pl->ns, nq = ns + 3, m = 3 + pl->ny;
  double Kx[NW * NS], Ki[NW * 3], E[NS * NS], F[NS * NS], FE[NS * NS];
  double BKi[NS * 3], FM[NS * NW], KE[NW * NS], KM[NW * NW], MC[NS * NS];
  for (size_t i = 0; i < n; ++i) {
    memcpy(Kx + i * ns, p->K + i * nq, ns * sizeof(double));
    memcpy(Ki + i * 3, p->K + i * nq + ns, 3 * sizeof(double));
  }
  kiwi__matmul(p->M, p->Cw, MC, ns, n, ns); /* E = I - M Cw */
  for (size_t k = 0; k < ns * ns; ++k) {
    E[k] = (k % (ns + 1) == 0) - MC[k];
  }
  kiwi__matmul(p->Bd, Kx, F, ns, n, ns); /* F = Ad - Bd Kx */
  for (size_t k = 0; k < ns * ns; ++k) {
    F[k] = p->Ad[k] - F[k];
  }
  kiwi__matmul(F, E, FE, ns, ns, ns);     /* x_hat+ from x_hat */
  kiwi__matmul(p->Bd, Ki, BKi, ns, n, 3); /* x_hat+ from x_i: -Bd Ki */
  kiwi__matmul(F, p->M, FM, ns, ns, n);   /* x_hat+ from y_w */
  kiwi__matmul(Kx, E, KE, n, ns, ns);     /* u from x_hat: -Kx E */
  kiwi__matmul(Kx, p->M, KM, n, ns, n);   /* u from y_w: -Kx M */
  size_t w = 3 + pl->dphi;                /* y_w's first column of B, D */
  for (size_t i = 0; i < ns; ++i) {
    for (size_t j = 0; j < ns; ++j) {
      A[i * nq + j] = FE[i * ns + j];
    }
    for (size_t j = 0; j < 3; ++j) {
      A[i * nq + ns + j] = -BKi[i * 3 + j];
    }
    for (size_t j = 0; j < n; ++j) {
      B[i * m + w + j] = FM[i * n + j];
    }
  }
  for (size_t i = 0; i < 3; ++i) { /* x_i+ = x_i + T (r - Hls y_w) */
    A[(ns + i) * nq + ns + i] = 1.0;
    B[(ns + i) * m + i] = ts;
    for (size_t j = 0; j < n; ++j) {
      B[(ns + i) * m + w + j] = -ts * pl->Hls[i * n + j];
    }
  }
  for (size_t i = 0; i < n; ++i) { /* u = -Kx E x_hat - Ki x_i - Kx M y_w */
    for (size_t j = 0; j < ns; ++j) {
      C[i * nq + j] = -KE[i * ns + j];
    }
    for (size_t j = 0; j < 3; ++j) {
      C[i * nq + ns + j] = -Ki[i * 3 + j];
    }
    for (size_t j = 0; j < n; ++j) {
      D[i * m + w + j] = -KM[i * n + j];
    }
  }
}

static int kiwi__body_lqg(kiwi_lti **out, const kiwi_params *params,
                          const kiwi__body_plant *pl, double ts,
                          const kiwi_body_options *o, kiwi_error *err) {
  size_t n = pl->n, ns = pl->ns, nq = ns + 3, m = 3 + pl->ny;
  double K[NW * (NS + 3)], M[NS * NW];
  int status = kiwi__body_lqi_gain(params, pl, ts, o, K, err);
  kiwi_lti *wheels = NULL;
  if (status == KIWI_OK) {
    status = kiwi__speed_model(&wheels, params, pl, ts, pl->dphi, n, err);
  }
  if (status == KIWI_OK) {
    double Qn[NW * NW] = {0}, Rn[NW * NW] = {0};
    for (size_t k = 0; k < n; ++k) {
      Qn[k * n + k] = o->voltage_noise * o->voltage_noise;
      Rn[k * n + k] = o->speed_noise * o->speed_noise;
    }
    kiwi_kalman_options kalman = KIWI_KALMAN_OPTIONS_INIT;
    kalman.form = KIWI_KALMAN_FILTER;
    status = kiwi_lti_kalman(wheels, Qn, Rn, NULL, &kalman, M, ns * n, NULL, 0,
                             NULL, 0, NULL, err);
  }
  if (status != KIWI_OK) {
    kiwi_lti_free(wheels);
    return status;
  }
  double A[(NS + 3) * (NS + 3)] = {0}, B[(NS + 3) * (3 + NYM)] = {0};
  double C[NW * (NS + 3)], D[NW * (3 + NYM)] = {0};
  kiwi__lqg_parts parts = {kiwi_lti_data(wheels, KIWI_LTI_A),
                           kiwi_lti_data(wheels, KIWI_LTI_B),
                           kiwi_lti_data(wheels, KIWI_LTI_C), K, M};
  kiwi__body_lqg_matrices(pl, &parts, ts, A, B, C, D);
  kiwi_lti_free(wheels);
  return kiwi_lti_create(out, nq, m, n, ts, A, B, C, D, err);
}

/* The body laws' names: references r_v_xi, r_v_eta, r_omega (with their
 * units), then the model's outputs, then the voltages u_1..u_n. */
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
  size_t ny = status == KIWI_OK ? kiwi_lti_output_count(model) : 0;
  for (size_t k = 0; status == KIWI_OK && k < ny; ++k) {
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
static int kiwi__tune_pi(const kiwi_params *params, const kiwi__body_plant *pl,
                         double bandwidth, double *kp, double *ki,
                         kiwi_error *err) {
  kiwi_lti *model = NULL;
  int status = kiwi_model_create(&model, params, err);
  size_t nx = 3 + pl->ns, n = pl->n;
  double gain[NYM * NW], poles[2 * (3 + NS)];
  if (status == KIWI_OK) {
    status = kiwi_lti_dc_gain(model, NULL, gain, pl->ny * n, NULL, err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_poles(model, poles, nx, err);
  }
  kiwi_lti_free(model);
  if (status != KIWI_OK) {
    return status;
  }
  double p = (double)INFINITY;
  for (size_t k = 0; k < nx; ++k) {
    double size = hypot(poles[2 * k], poles[2 * k + 1]);
    if (size > 1e-9 && size < p) {
      p = size;
    }
  }
  double g = gain[pl->dphi * n + 0];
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
static int kiwi__body_pi(kiwi_lti **out, const kiwi_params *params,
                         const kiwi__body_plant *pl, double ts,
                         const kiwi_body_options *o, kiwi_error *err) {
  size_t n = pl->n;
  double S[NW * NYM] = {0};
  for (size_t k = 0; k < n; ++k) {
    S[k * pl->ny + pl->dphi + k] = 1.0;
  }
  double kp0 = o->kp, ki0 = o->ki;
  if (kp0 == 0.0 && ki0 == 0.0) {
    int status = kiwi__tune_pi(params, pl, o->bandwidth, &kp0, &ki0, err);
    if (status != KIWI_OK) {
      return status;
    }
  }
  double kp[NW], ki[NW];
  for (size_t k = 0; k < n; ++k) {
    kp[k] = kp0;
    ki[k] = ki0;
  }
  return kiwi__pi_block(out, n, 3, pl->ny, pl->H, S, kp, ki, ts, err);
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
  kiwi__body_plant plant;
  status = kiwi__body_plant_read(params, &plant, err);
  if (status != KIWI_OK) {
    return status;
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
                 ? kiwi__body_lqi(out, params, &plant, ts, o, err)
                 : kiwi__body_lqg(out, params, &plant, ts, o, err);
  } else if (o->design == KIWI_BODY_PI) {
    status = kiwi__body_pi(out, params, &plant, ts, o, err);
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
