/*
 * The floor's loads on the wheels (floor.h): rolling resistance and
 * roller friction from the normal loads, as torques at the wheels.
 */
#include <math.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/kinematics.h"
#include "kiwi/layout.h"
#include "params/params_internal.h"
#include "sim/floor.h"

/* N_i from sum N_i = W, sum N_i p_i = W c (Cramer's rule on the 3 x 3
 * system of the contact points p_i = l n_i). */
static int kiwi__normal_loads(double axis[3][2], double l, double weight,
                              double xc, double yc, double normal[3]) {
  double px[3], py[3];
  for (int i = 0; i < 3; ++i) {
    px[i] = l * axis[i][0];
    py[i] = l * axis[i][1];
  }
  /* det [1 1 1; px; py] and the columns replaced by [1; xc; yc] */
  double det = (px[1] * py[2] - px[2] * py[1]) -
               (px[0] * py[2] - px[2] * py[0]) +
               (px[0] * py[1] - px[1] * py[0]);
  if (!(fabs(det) > 0.0)) {
    return -1;
  }
  for (int i = 0; i < 3; ++i) {
    double qx[3] = {px[0], px[1], px[2]}, qy[3] = {py[0], py[1], py[2]};
    qx[i] = xc;
    qy[i] = yc;
    double di = (qx[1] * qy[2] - qx[2] * qy[1]) -
                (qx[0] * qy[2] - qx[2] * qy[0]) +
                (qx[0] * qy[1] - qx[1] * qy[0]);
    normal[i] = weight * di / det;
  }
  return 0;
}

int kiwi__floor_setup(kiwi__floor *f, const kiwi_params *params,
                      const char *who, kiwi_error *err) {
  const double *v = params->value;
  memset(f, 0, sizeof *f);
  int status = kiwi_kinematics_body(params, f->T4, err);
  if (status != KIWI_OK) {
    return status;
  }
  const double beta = v[KIWI__P_BETA];
  const double theta[3] = {beta, 3.14159265358979323846, -beta};
  for (int i = 0; i < 3; ++i) {
    f->axis[i][0] = cos(theta[i]);
    f->axis[i][1] = sin(theta[i]);
  }
  f->axis[1][1] = 0.0; /* sin(pi) exactly */
  double normal[3];
  double weight = kiwi__carried_mass(params) * v[KIWI__P_G]; /* 0: lifted */
  if (kiwi__normal_loads(f->axis, v[KIWI__P_L], weight, v[KIWI__P_X_COM],
                         v[KIWI__P_Y_COM], normal) != 0) {
    return kiwi__fail(err, KIWI_ESINGULAR,
                      "%s: the wheels' contact points are on one line: no "
                      "normal loads",
                      who);
  }
  for (int i = 0; i < 3; ++i) {
    if (!(normal[i] >= 0.0)) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: x_com = %g m, y_com = %g m: the centre of mass "
                        "lies outside the wheels' triangle (wheel %d would "
                        "carry %g N)",
                        who, v[KIWI__P_X_COM], v[KIWI__P_Y_COM], i + 1,
                        normal[i]);
    }
    f->rolling[i] = v[KIWI__P_CRR] * normal[i] * v[KIWI__P_RADIUS];
    f->coulomb[i] = v[KIWI__P_MU_ROLL] * normal[i];
  }
  f->v_roller = v[KIWI__P_V_ROLL];
  f->b_roller = v[KIWI__P_B_ROLL];
  f->w_coulomb = v[KIWI__P_W_COULOMB];
  f->slip[0] = v[KIWI__P_SLIP_XI];
  f->slip[1] = v[KIWI__P_SLIP_ETA];
  f->slip[2] = v[KIWI__P_SLIP_OM];
  return KIWI_OK;
}

/* N_i = W / N + g . d_i, d_i = p_i - mean p, with S g = W (c - mean p),
 * S = sum d_i d_i' (the Lagrange conditions of min sum N_i^2 under the
 * three equilibrium equations). */
int kiwi__layout_normal_loads(const kiwi_params *params, double *normal,
                              const char *who, kiwi_error *err) {
  const double *v = params->value;
  size_t n = kiwi_layout_wheel_count(params);
  double p[KIWI_LAYOUT_MAX_WHEELS][2], mean[2] = {0.0, 0.0};
  for (size_t i = 0; i < n; ++i) {
    kiwi_wheel wheel;
    int status = kiwi_layout_wheel(params, i, &wheel, err);
    if (status != KIWI_OK) {
      return status;
    }
    p[i][0] = wheel.x;
    p[i][1] = wheel.y;
    mean[0] += wheel.x / (double)n;
    mean[1] += wheel.y / (double)n;
  }
  double S[3] = {0.0, 0.0, 0.0}; /* Sxx, Sxy, Syy, m^2 */
  for (size_t i = 0; i < n; ++i) {
    double dx = p[i][0] - mean[0], dy = p[i][1] - mean[1];
    S[0] += dx * dx;
    S[1] += dx * dy;
    S[2] += dy * dy;
  }
  double det = S[0] * S[2] - S[1] * S[1], scale = S[0] + S[2];
  if (!(det > 1e-12 * scale * scale)) {
    return kiwi__fail(err, KIWI_ESINGULAR,
                      "%s: the wheels' contact points (x_i, y_i) are on one "
                      "line: no normal loads",
                      who);
  }
  double weight = kiwi__carried_mass(params) * v[KIWI__P_G]; /* 0: lifted */
  double cx = v[KIWI__P_X_COM] - mean[0], cy = v[KIWI__P_Y_COM] - mean[1];
  double gx = weight * (S[2] * cx - S[1] * cy) / det;
  double gy = weight * (S[0] * cy - S[1] * cx) / det;
  for (size_t i = 0; i < n; ++i) {
    normal[i] = weight / (double)n + gx * (p[i][0] - mean[0]) +
                gy * (p[i][1] - mean[1]);
    if (!(normal[i] >= -1e-12 * weight)) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: x_com = %g m, y_com = %g m: the centre of mass "
                        "lies outside the wheels' support (wheel %zu would "
                        "carry %g N)",
                        who, v[KIWI__P_X_COM], v[KIWI__P_Y_COM], i + 1,
                        normal[i]);
    }
    normal[i] = fmax(normal[i], 0.0);
  }
  return KIWI_OK;
}

void kiwi__floor_torques(const kiwi__floor *f, const double w[3], double tau[3],
                         double *jac) {
  const double *T4 = f->T4;
  double v[2], force[2] = {0.0, 0.0}, dW[4] = {0.0, 0.0, 0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    v[k] = T4[3 * k] * w[0] + T4[3 * k + 1] * w[1] + T4[3 * k + 2] * w[2];
  }
  for (int i = 0; i < 3; ++i) {
    const double *n = f->axis[i];
    double s = n[0] * v[0] + n[1] * v[1]; /* the rollers' slide, m/s */
    double h = tanh(s / f->v_roller);
    double along = -(f->coulomb[i] * h + f->b_roller * s); /* N along n_i */
    double slope = -(f->coulomb[i] * (1.0 - h * h) / f->v_roller + f->b_roller);
    for (int k = 0; k < 2; ++k) {
      force[k] += along * n[k];
      for (int m = 0; m < 2; ++m) {
        dW[2 * k + m] += slope * n[k] * n[m];
      }
    }
  }
  for (int i = 0; i < 3; ++i) {
    /* the rollers' generalized force on wheel i is (T4' W)_i; a load is
     * its negative */
    double q = T4[i] * force[0] + T4[3 + i] * force[1];
    double h = tanh(w[i] / f->w_coulomb);
    tau[i] = f->rolling[i] * h - q;
    for (int j = 0; jac != NULL && j < 3; ++j) {
      double dq = 0.0; /* (T4' dW T4)_ij over the two planar rows */
      for (int k = 0; k < 2; ++k) {
        for (int m = 0; m < 2; ++m) {
          dq += T4[3 * k + i] * dW[2 * k + m] * T4[3 * m + j];
        }
      }
      jac[3 * i + j] =
          (i == j ? f->rolling[i] * (1.0 - h * h) / f->w_coulomb : 0.0) - dq;
    }
  }
}
