/*
 * The linear model of a general layout (docs/model.md section 9): states
 * x = (q, b, i) with q the body displacement, b = q' its velocity and i
 * the N motor currents. With H the wheel-speed matrix (w = H b), n_i each
 * wheel's gear (wheel speed / motor speed) and M_b = diag(m_r, m_r,
 * m_r R_r^2 / 2),
 *     Mt b' = H^T diag(kt_i / n_i) i - H^T diag(B_i / n_i) H b,
 *     Mt = M_b + H^T diag(Theta_i / n_i) H        (symmetric positive
 *                                                  definite for rank 3)
 *     L_i i_i' = u_i - R_i i_i - (ke_i / n_i) (H b)_i,
 * which for the Kiwi is the paper's (Theta + n M) phi'' = Kt i - B phi'
 * multiplied by H^T / n, with phi' = H b.
 */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/layout.h"
#include "model/model_internal.h"
#include "params/params_internal.h"

enum { KIWI__NMAX = KIWI_LAYOUT_MAX_WHEELS };

/* Each wheel's values the model needs, SI. */
typedef struct kiwi__drive {
  size_t n;
  double H[3 * KIWI__NMAX];
  double gear[KIWI__NMAX], theta[KIWI__NMAX], damp[KIWI__NMAX];
  double kt[KIWI__NMAX], ke[KIWI__NMAX], L[KIWI__NMAX], R[KIWI__NMAX];
} kiwi__drive;

static int kiwi__drive_read(const kiwi_params *params, kiwi__drive *d,
                            kiwi_error *err) {
  const char *who = "kiwi_layout_model";
  d->n = kiwi_layout_wheel_count(params);
  int status = kiwi__layout_jacobian(params, d->H, who, err);
  const double *v = params->value;
  for (size_t i = 0; i < d->n && status == KIWI_OK; ++i) {
    kiwi_wheel w;
    status = kiwi_layout_wheel(params, i, &w, err);
    d->gear[i] = w.gear;
    d->theta[i] = v[KIWI__P_THETA1 + i];
    d->damp[i] = v[KIWI__P_DAMP1 + i];
    d->kt[i] = v[KIWI__P_KT1 + i];
    d->ke[i] = v[KIWI__P_KE1 + i];
    d->L[i] = v[KIWI__P_IND1 + i];
    d->R[i] = v[KIWI__P_RES1 + i];
  }
  return status;
}

/* H^T diag(s) H (3 x 3) and H^T diag(s) (3 x n) into dst rows of `stride`. */
static void kiwi__weighted(const kiwi__drive *d, const double *s, int square,
                           double *dst, size_t stride) {
  size_t cols = square ? 3 : d->n;
  for (size_t a = 0; a < 3; ++a) {
    for (size_t b = 0; b < cols; ++b) {
      double sum = 0.0;
      for (size_t i = 0; i < d->n; ++i) {
        double right = square ? d->H[3 * i + b] : (i == b ? 1.0 : 0.0);
        sum += d->H[3 * i + a] * s[i] * right;
      }
      dst[stride * a + b] = sum;
    }
  }
}

/* The Cholesky factor of Mt = M_b + H^T diag(Theta_i / n_i) H (row-major,
 * upper); KIWI_ESINGULAR when too ill-conditioned for accurate solves. */
static int kiwi__body_inertia(const kiwi_params *params, const kiwi__drive *d,
                              double Mt[9], kiwi_error *err) {
  double s[KIWI__NMAX] = {0};
  for (size_t i = 0; i < d->n; ++i) {
    s[i] = d->theta[i] / d->gear[i];
  }
  kiwi__weighted(d, s, 1, Mt, 3);
  double m = kiwi__carried_mass(params), rr = params->value[KIWI__P_BODY_R];
  Mt[0] += m;
  Mt[4] += m;
  Mt[8] += 0.5 * m * rr * rr;
  double rcond = kiwi__inertia_factor(Mt);
  if (!(rcond >= KIWI__MIN_RCOND)) {
    return kiwi__fail(err, KIWI_ESINGULAR,
                      "kiwi_layout_model: the body inertia M_b + H^T "
                      "diag(Theta_i / n_i) H has reciprocal condition number "
                      "%.3g (< %g): A would lose more than 6 digits",
                      rcond, KIWI__MIN_RCOND);
  }
  return KIWI_OK;
}

/* X = Mt^-1 X for `columns` right-hand sides (3 x columns, row-major). */
static int kiwi__body_solve(const kiwi_params *params, const kiwi__drive *d,
                            double *X, size_t columns, kiwi_error *err) {
  double Mt[9];
  int status = kiwi__body_inertia(params, d, Mt, err);
  if (status != KIWI_OK) {
    return status;
  }
  lapack_int info =
      LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'U', 3, (lapack_int)columns, Mt, 3, X,
                     (lapack_int)columns);
  return info == 0 ? KIWI_OK
                   : kiwi__fail(err, KIWI_ENUMERIC,
                                "kiwi_layout_model: LAPACK dpotrs info = %d",
                                (int)info);
}

/* [A_bb A_bi] = Mt^-1 [-H^T diag(B/n) H, H^T diag(kt/n)] (3 x (3 + n)). */
static int kiwi__body_rows(const kiwi_params *params, const kiwi__drive *d,
                           double *rows, kiwi_error *err) {
  double s[KIWI__NMAX] = {0};
  size_t stride = 3 + d->n;
  for (size_t i = 0; i < d->n; ++i) {
    s[i] = -d->damp[i] / d->gear[i];
  }
  kiwi__weighted(d, s, 1, rows, stride);
  for (size_t i = 0; i < d->n; ++i) {
    s[i] = d->kt[i] / d->gear[i];
  }
  kiwi__weighted(d, s, 0, rows + 3, stride);
  return kiwi__body_solve(params, d, rows, stride, err);
}

int kiwi__layout_body_gain(const kiwi_params *params, double *G, double *H,
                           kiwi_error *err) {
  kiwi__drive d;
  int status = kiwi__drive_read(params, &d, err);
  if (status != KIWI_OK) {
    return status;
  }
  double ones[KIWI__NMAX];
  for (size_t i = 0; i < d.n; ++i) {
    ones[i] = 1.0;
  }
  kiwi__weighted(&d, ones, 0, G, d.n); /* H^T */
  memcpy(H, d.H, 3 * d.n * sizeof(double));
  return kiwi__body_solve(params, &d, G, d.n, err);
}

/* The signals' names and units. */
static int kiwi__layout_names(kiwi_lti *sys, size_t n, kiwi_error *err) {
  static const char *const body[6] = {"q_xi", "q_eta", "q_phi",
                                      "v_xi", "v_eta", "omega"};
  static const char *const body_units[6] = {"m",   "m",   "rad",
                                            "m/s", "m/s", "rad/s"};
  static const char *const kinds[3] = {"phi_", "dphi_", "i_"};
  static const char *const units[3] = {"rad", "rad/s", "A"};
  int status = KIWI_OK;
  for (size_t k = 0; k < 6 && status == KIWI_OK; ++k) {
    status =
        kiwi_lti_set_name(sys, KIWI_LTI_STATE, k, body[k], body_units[k], err);
  }
  for (size_t k = 0; k < 3 && status == KIWI_OK; ++k) {
    status = kiwi_lti_set_name(sys, KIWI_LTI_OUTPUT, 3 * n + k, body[3 + k],
                               body_units[3 + k], err);
  }
  for (size_t i = 0; i < n && status == KIWI_OK; ++i) {
    char name[32];
    (void)snprintf(name, sizeof name, "i_%zu", i + 1);
    status = kiwi_lti_set_name(sys, KIWI_LTI_STATE, 6 + i, name, "A", err);
    (void)snprintf(name, sizeof name, "u_%zu", i + 1);
    if (status == KIWI_OK) {
      status = kiwi_lti_set_name(sys, KIWI_LTI_INPUT, i, name, "V", err);
    }
    for (size_t k = 0; k < 3 && status == KIWI_OK; ++k) {
      (void)snprintf(name, sizeof name, "%s%zu", kinds[k], i + 1);
      status = kiwi_lti_set_name(sys, KIWI_LTI_OUTPUT, k * n + i, name,
                                 units[k], err);
    }
  }
  return status;
}

/* A, B, C of the model from the body rows (caller-zeroed arrays). */
static void kiwi__layout_matrices(const kiwi__drive *d, const double *rows,
                                  double *A, double *B, double *C) {
  size_t n = d->n, nx = 6 + n, nu = n;
  for (size_t k = 0; k < 3; ++k) {
    A[nx * k + 3 + k] = 1.0; /* q' = b */
    for (size_t j = 0; j < 3 + n; ++j) {
      A[nx * (3 + k) + 3 + j] = rows[(3 + n) * k + j];
    }
    C[nx * (3 * n + k) + 3 + k] = 1.0; /* the body velocity */
  }
  for (size_t i = 0; i < n; ++i) {
    double back = d->ke[i] / (d->gear[i] * d->L[i]);
    for (size_t k = 0; k < 3; ++k) {
      A[nx * (6 + i) + 3 + k] = -back * d->H[3 * i + k];
      C[nx * i + k] = d->H[3 * i + k];           /* phi_i = (H q)_i */
      C[nx * (n + i) + 3 + k] = d->H[3 * i + k]; /* dphi_i = (H b)_i */
    }
    A[nx * (6 + i) + 6 + i] = -d->R[i] / d->L[i];
    B[nu * (6 + i) + i] = 1.0 / d->L[i];
    C[nx * (2 * n + i) + 6 + i] = 1.0; /* i_i */
  }
}

int kiwi_layout_model(kiwi_lti **out, const kiwi_params *params,
                      kiwi_error *err) {
  KIWI__BEGIN_CREATE(out, "kiwi_layout_model", err);
  KIWI__REQUIRE(params, "kiwi_layout_model", err);
  kiwi__drive d;
  double rows[3 * (3 + KIWI__NMAX)];
  int status = kiwi__drive_read(params, &d, err);
  if (status == KIWI_OK) {
    status = kiwi__body_rows(params, &d, rows, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  size_t nx = 6 + d.n, nu = d.n, ny = 3 * d.n + 3;
  double *A = calloc(nx * nx + nx * nu + ny * nx, sizeof(double));
  if (A == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "kiwi_layout_model: out of memory");
  }
  double *B = A + nx * nx, *C = B + nx * nu;
  kiwi__layout_matrices(&d, rows, A, B, C);
  for (size_t k = 0; k < nx * nx + nx * nu + ny * nx && status == KIWI_OK;
       ++k) {
    if (!isfinite(A[k])) { /* extreme but valid values can overflow */
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "kiwi_layout_model: the matrices overflow for these "
                          "parameters");
    }
  }
  kiwi_lti *sys = NULL;
  if (status == KIWI_OK) {
    status = kiwi_lti_create(&sys, nx, nu, ny, 0.0, A, B, C, NULL, err);
  }
  free(A);
  if (status == KIWI_OK) {
    status = kiwi__layout_names(sys, d.n, err);
  }
  if (status != KIWI_OK) {
    kiwi_lti_free(sys);
    return status;
  }
  *out = sys;
  return KIWI_OK;
}
