/*
 * The 9-state model (docs/model.md sections 4-5, paper eqs. 28-37). Per wheel,
 * with n = n_1 n_2 (wheel speed / motor speed):
 *     L_i i_i' = u_i - R_i i_i - (ke_i / n) phi_i'
 *     (Theta I + n M) phi'' = Kt i - B phi'
 * so with Mt = diag(Theta_i) + n M (symmetric positive definite, since M is
 * and Theta_i > 0), A5 = -Mt^-1 diag(B_i) and A6 = Mt^-1 diag(kt_i), found
 * by one Cholesky solve with two right-hand-side blocks.
 */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/kinematics.h"
#include "kiwi/layout.h"
#include "kiwi/model.h"
#include "model/model_internal.h"
#include "params/params_internal.h"

enum {
  NX = KIWI_MODEL_STATES,
  NU = KIWI_MODEL_INPUTS,
  NY = KIWI_MODEL_OUTPUTS
};

double kiwi__inertia_factor(double Mt[9]) {
  /* 1-norm of the symmetric Mt, for its condition number */
  double norm = 0.0;
  for (int j = 0; j < 3; ++j) {
    norm = fmax(norm, fabs(Mt[j]) + fabs(Mt[3 + j]) + fabs(Mt[6 + j]));
  }
  double rcond = 0.0;
  lapack_int info = LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'U', 3, Mt, 3);
  if (info == 0) {
    info = LAPACKE_dpocon(LAPACK_ROW_MAJOR, 'U', 3, Mt, 3, norm, &rcond);
  }
  return info == 0 ? rcond : 0.0;
}

/* The Cholesky factor of Mt = diag(Theta_i) + n M (row-major, upper);
 * KIWI_ESINGULAR when Mt is too ill-conditioned for its solves to be
 * accurate. */
static int kiwi__factor_inertia(const kiwi_params *params, double Mt[9],
                                kiwi_error *err) {
  double M[9];
  int status = kiwi_model_mass_matrix(params, M, err);
  if (status != KIWI_OK) {
    return status;
  }
  const double *v = params->value;
  double n = v[KIWI__P_N1] * v[KIWI__P_N2];
  for (int k = 0; k < 9; ++k) {
    Mt[k] = n * M[k];
  }
  for (int i = 0; i < 3; ++i) {
    Mt[4 * i] += v[KIWI__P_THETA1 + i];
  }
  double rcond = kiwi__inertia_factor(Mt);
  if (!(rcond >= KIWI__MIN_RCOND)) {
    /* Mt grows like 1/beta^2 as beta -> 0 (wheels 1 and 3 on one axis):
     * the usual cause. A factorisation that fails is the extreme case. */
    return kiwi__fail(err, KIWI_ESINGULAR,
                      "kiwi_model_create: the layout is nearly singular: the "
                      "driving-block inertia Theta + n M has reciprocal "
                      "condition number %.3g (< %g), so A would lose more "
                      "than 6 digits (beta = %.17g rad; beta -> 0 is "
                      "singular)",
                      rcond, KIWI__MIN_RCOND, v[KIWI__P_BETA]);
  }
  return KIWI_OK;
}

/* X = Mt^-1 X for `columns` right-hand sides (row-major, 3 x columns). */
static int kiwi__solve_inertia(const kiwi_params *params, double *X,
                               int columns, kiwi_error *err) {
  double Mt[9];
  int status = kiwi__factor_inertia(params, Mt, err);
  if (status != KIWI_OK) {
    return status;
  }
  lapack_int info =
      LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'U', 3, columns, Mt, 3, X, columns);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "kiwi_model_create: LAPACK dpotrs info = %d", (int)info);
  }
  return KIWI_OK;
}

/* [A5 A6] = Mt^-1 [-diag(B) diag(kt)], 3 x 6 row-major. */
static int kiwi__mechanics(const kiwi_params *params, double A56[18],
                           kiwi_error *err) {
  const double *v = params->value;
  memset(A56, 0, 18 * sizeof(double));
  for (int i = 0; i < 3; ++i) {
    A56[6 * i + i] = -v[KIWI__P_DAMP1 + i];
    A56[6 * i + 3 + i] = v[KIWI__P_KT1 + i];
  }
  return kiwi__solve_inertia(params, A56, 6, err);
}

int kiwi__model_inverse_inertia(const kiwi_params *params, double Minv[9],
                                kiwi_error *err) {
  memset(Minv, 0, 9 * sizeof(double));
  for (int i = 0; i < 3; ++i) {
    Minv[4 * i] = 1.0;
  }
  return kiwi__solve_inertia(params, Minv, 3, err);
}

/* Names and units of every signal: the same for every parameter set. */
static int kiwi__name_signals(kiwi_lti *sys, kiwi_error *err) {
  static const char *const kinds[3] = {"phi_", "dphi_", "i_"};
  static const char *const units[3] = {"rad", "rad/s", "A"};
  static const char *const body[3] = {"v_xi", "v_eta", "omega"};
  static const char *const body_units[3] = {"m/s", "m/s", "rad/s"};
  int status = KIWI_OK;
  for (int row = 0; row < NX + NU && status == KIWI_OK; ++row) {
    char name[16];
    if (row < NX) {
      (void)snprintf(name, sizeof name, "%s%d", kinds[row / 3], row % 3 + 1);
      status = kiwi_lti_set_name(sys, KIWI_LTI_STATE, (size_t)row, name,
                                 units[row / 3], err);
      if (status == KIWI_OK) {
        status = kiwi_lti_set_name(sys, KIWI_LTI_OUTPUT, (size_t)row, name,
                                   units[row / 3], err);
      }
    } else {
      int i = row - NX;
      (void)snprintf(name, sizeof name, "u_%d", i + 1);
      status =
          kiwi_lti_set_name(sys, KIWI_LTI_INPUT, (size_t)i, name, "V", err);
      if (status == KIWI_OK) {
        status = kiwi_lti_set_name(sys, KIWI_LTI_OUTPUT, (size_t)(NX + i),
                                   body[i], body_units[i], err);
      }
    }
  }
  return status;
}

/* Extreme but valid parameters (L_i near the smallest double, say) can
 * overflow an entry; that is a numerical failure, not a bad argument. */
static int kiwi__check_finite(const double *matrix, size_t rows, size_t cols,
                              char name, kiwi_error *err) {
  for (size_t k = 0; k < rows * cols; ++k) {
    if (!isfinite(matrix[k])) {
      return kiwi__fail(err, KIWI_ENUMERIC,
                        "kiwi_model_create: %c(%zu,%zu) overflows for these "
                        "parameters",
                        name, k / cols + 1, k % cols + 1);
    }
  }
  return KIWI_OK;
}

int kiwi_model_create(kiwi_lti **out, const kiwi_params *params,
                      kiwi_error *err) {
  KIWI__BEGIN_CREATE(out, "kiwi_model_create", err);
  KIWI__REQUIRE(params, "kiwi_model_create", err);
  if (kiwi__params_wheels(params) != 0) {
    return kiwi_layout_model(out, params, err); /* a general layout */
  }
  double A56[18], T4[9];
  int status = kiwi__mechanics(params, A56, err);
  if (status == KIWI_OK) {
    status = kiwi_kinematics_body(params, T4, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  const double *v = params->value;
  double n = v[KIWI__P_N1] * v[KIWI__P_N2];
  double A[NX * NX] = {0}, B[NX * NU] = {0}, C[NY * NX] = {0};
  for (int i = 0; i < 3; ++i) {
    double L = v[KIWI__P_IND1 + i];
    A[NX * i + 3 + i] = 1.0; /* phi_i' */
    for (int j = 0; j < 6; ++j) {
      A[NX * (3 + i) + 3 + j] = A56[6 * i + j];
    }
    A[NX * (6 + i) + 3 + i] = -v[KIWI__P_KE1 + i] / (n * L);
    A[NX * (6 + i) + 6 + i] = -v[KIWI__P_RES1 + i] / L;
    B[NU * (6 + i) + i] = 1.0 / L;
    for (int j = 0; j < 3; ++j) {
      C[NX * (NX + i) + 3 + j] = T4[3 * i + j];
    }
  }
  for (int i = 0; i < NX; ++i) {
    C[NX * i + i] = 1.0;
  }
  if (kiwi__check_finite(A, NX, NX, 'A', err) ||
      kiwi__check_finite(B, NX, NU, 'B', err) ||
      kiwi__check_finite(C, NY, NX, 'C', err)) {
    return KIWI_ENUMERIC;
  }
  kiwi_lti *sys = NULL;
  status = kiwi_lti_create(&sys, NX, NU, NY, 0.0, A, B, C, NULL, err);
  if (status == KIWI_OK) {
    status = kiwi__name_signals(sys, err);
  }
  if (status != KIWI_OK) {
    kiwi_lti_free(sys);
    return status;
  }
  *out = sys;
  return KIWI_OK;
}

void kiwi_model_free(kiwi_lti *model) { kiwi_lti_free(model); }
