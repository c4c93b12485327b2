/*
 * The Lagrangian mass matrix (docs/model.md section 3, paper eqs. 21-24). Only
 * the body's kinetic energy enters; on a flat floor it is
 *     T = 1/2 m_r (x'^2 + y'^2) + 1/4 m_r R_r^2 phi_z'^2,
 * which a rotation about z does not change, so with b = T4 w
 *     M = T4^T diag(m_r, m_r, m_r R_r^2 / 2) T4     (kg*m^2),
 * independent of phi_z. Wheel and rotor inertias are in Theta_i instead.
 */
#include "base/error.h"
#include "kiwi/kinematics.h"
#include "kiwi/model.h"
#include "params/params_internal.h"

int kiwi_model_mass_matrix(const kiwi_params *params, double M[9],
                           kiwi_error *err) {
  if (params == NULL || M == NULL) {
    return kiwi__fail(err, KIWI_EARG, "kiwi_model_mass_matrix: %s is NULL",
                      params == NULL ? "params" : "M");
  }
  double T4[9];
  int status = kiwi_kinematics_body(params, T4, err);
  if (status != KIWI_OK) {
    return status;
  }
  double m = kiwi__carried_mass(params); /* 0 when lifted */
  double radius = params->value[KIWI__P_BODY_R];
  const double inertia[3] = {m, m, 0.5 * m * radius * radius};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k) {
        sum += T4[3 * k + i] * inertia[k] * T4[3 * k + j];
      }
      M[3 * i + j] = sum;
    }
  }
  return KIWI_OK;
}
