/*
 * Kinematics of the Kiwi drive (docs/model.md section 2). Rolling without slip
 * along the rolling direction t_i = (-sin theta_i, cos theta_i), free
 * rollers along the shaft, and a positive wheel speed moving the wheel
 * centre along -t_i give
 *     phi_ni' = -(t_i . v + l omega) / r,
 * i.e. w = J b. T4 = J^-1 is written in closed form (in the core,
 * src/core/core_kinematics.c), so a layout that is valid (0 < beta < 90
 * deg, l > 0, r > 0: guaranteed by kiwi_params) never needs a numerical
 * inverse.
 */
#include <math.h>
#include <stddef.h>

#include "base/error.h"
#include "kiwi/core.h"
#include "kiwi/kinematics.h"
#include "params/params_internal.h"

static int kiwi__need(const void *pointer, const char *who, const char *what,
                      kiwi_error *err) {
  if (pointer == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who, what);
  }
  return KIWI_OK;
}

/* J and T4 (either may be NULL) from the core's closed form, which the
 * robot's firmware uses too (kiwi/core.h). The geometry of a valid handle
 * always passes its checks. */
static int kiwi__kiwi_matrices(const kiwi_params *params, double *J, double *T4,
                               const char *who, kiwi_error *err) {
  kiwi_core_kinematics k;
  const char *why = "";
  if (kiwi_core_kinematics_kiwi(
          &k, params->value[KIWI__P_RADIUS], params->value[KIWI__P_L],
          params->value[KIWI__P_BETA], &why) != KIWI_CORE_OK) {
    return kiwi__fail(err, KIWI_EPARAM, "%s: %s", who, why); /* not reached */
  }
  for (int i = 0; i < 9; ++i) {
    if (J != NULL) {
      J[i] = k.to_wheels[i];
    }
    if (T4 != NULL) {
      T4[i] = k.to_body[i];
    }
  }
  return KIWI_OK;
}

int kiwi_kinematics_jacobian(const kiwi_params *params, double J[9],
                             kiwi_error *err) {
  const char *who = "kiwi_kinematics_jacobian";
  if (kiwi__need(params, who, "params", err) || kiwi__need(J, who, "J", err)) {
    return KIWI_EARG;
  }
  if (kiwi__params_need_kiwi(params, who, err)) {
    return KIWI_EPARAM;
  }
  return kiwi__kiwi_matrices(params, J, NULL, who, err);
}

int kiwi_kinematics_body(const kiwi_params *params, double T4[9],
                         kiwi_error *err) {
  const char *who = "kiwi_kinematics_body";
  if (kiwi__need(params, who, "params", err) ||
      kiwi__need(T4, who, "T4", err)) {
    return KIWI_EARG;
  }
  if (kiwi__params_need_kiwi(params, who, err)) {
    return KIWI_EPARAM;
  }
  return kiwi__kiwi_matrices(params, NULL, T4, who, err);
}

int kiwi_kinematics_global(const kiwi_params *params, double phi_z, double T[9],
                           kiwi_error *err) {
  const char *who = "kiwi_kinematics_global";
  if (kiwi__need(T, who, "T", err)) {
    return KIWI_EARG;
  }
  if (!isfinite(phi_z)) {
    return kiwi__fail(err, KIWI_EARG, "%s: phi_z is not finite", who);
  }
  double T4[9];
  int status = kiwi_kinematics_body(params, T4, err);
  if (status != KIWI_OK) {
    return status;
  }
  double cz = cos(phi_z);
  double sz = sin(phi_z);
  for (int j = 0; j < 3; ++j) {
    T[j] = cz * T4[j] - sz * T4[3 + j];
    T[3 + j] = sz * T4[j] + cz * T4[3 + j];
    T[6 + j] = T4[6 + j];
  }
  return KIWI_OK;
}

static void kiwi__apply(const double M[9], const double x[3], double y[3]) {
  double x0 = x[0], x1 = x[1], x2 = x[2]; /* x and y may alias */
  for (int i = 0; i < 3; ++i) {
    y[i] = M[3 * i] * x0 + M[3 * i + 1] * x1 + M[3 * i + 2] * x2;
  }
}

int kiwi_kinematics_wheels_to_body(const kiwi_params *params,
                                   const double wheels[3], double body[3],
                                   kiwi_error *err) {
  const char *who = "kiwi_kinematics_wheels_to_body";
  if (kiwi__need(wheels, who, "wheels", err) ||
      kiwi__need(body, who, "body", err)) {
    return KIWI_EARG;
  }
  double T4[9];
  int status = kiwi_kinematics_body(params, T4, err);
  if (status == KIWI_OK) {
    kiwi__apply(T4, wheels, body);
  }
  return status;
}

int kiwi_kinematics_body_to_wheels(const kiwi_params *params,
                                   const double body[3], double wheels[3],
                                   kiwi_error *err) {
  const char *who = "kiwi_kinematics_body_to_wheels";
  if (kiwi__need(body, who, "body", err) ||
      kiwi__need(wheels, who, "wheels", err)) {
    return KIWI_EARG;
  }
  double J[9];
  int status = kiwi_kinematics_jacobian(params, J, err);
  if (status == KIWI_OK) {
    kiwi__apply(J, body, wheels);
  }
  return status;
}

/* Rotation of the planar part of v by `angle` rad; the third entry stays. */
static int kiwi__rotate(double angle, const double v[3], double out[3],
                        const char *who, kiwi_error *err) {
  if (kiwi__need(v, who, "input vector", err) ||
      kiwi__need(out, who, "output vector", err)) {
    return KIWI_EARG;
  }
  if (!isfinite(angle)) {
    return kiwi__fail(err, KIWI_EARG, "%s: phi_z is not finite", who);
  }
  double c = cos(angle), s = sin(angle);
  double a = v[0], b = v[1];
  out[0] = c * a - s * b;
  out[1] = s * a + c * b;
  out[2] = v[2];
  return KIWI_OK;
}

int kiwi_kinematics_body_to_global(double phi_z, const double body[3],
                                   double global[3], kiwi_error *err) {
  return kiwi__rotate(phi_z, body, global, "kiwi_kinematics_body_to_global",
                      err);
}

int kiwi_kinematics_global_to_body(double phi_z, const double global[3],
                                   double body[3], kiwi_error *err) {
  return kiwi__rotate(-phi_z, global, body, "kiwi_kinematics_global_to_body",
                      err);
}
