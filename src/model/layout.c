/*
 * Kinematics of a general layout (docs/model.md section 9): each wheel's
 * geometry, the wheel-speed matrix H (w = H b), its rank, and the
 * least-squares body velocity of measured wheel speeds. The Kiwi's H is
 * kinematics.c's closed-form J, so that the two models agree exactly.
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "base/constants.h"
#include "base/error.h"
#include "kiwi/kinematics.h"
#include "kiwi/layout.h"
#include "model/model_internal.h"
#include "params/params_internal.h"

/* Below this ratio of the least to the largest singular value of H (its
 * angular column scaled by the layout's size) a layout is refused: it can
 * drive one body velocity only by wheel speeds 1e9 times the others. */
#define KIWI__MIN_RANK_RATIO 1e-9

size_t kiwi_layout_wheel_count(const kiwi_params *params) {
  if (params == NULL) {
    return 0;
  }
  int wheels = kiwi__params_wheels(params);
  return wheels == 0 ? 3u : (size_t)wheels;
}

/* cos and sin of `angle` (rad), exact at the multiples of 45 deg, so that
 * symmetric layouts give exact zeros and equal magnitudes. */
static void kiwi__cos_sin(double angle, double *c, double *s) {
  static const double h = 0.70710678118654752440; /* sqrt(1/2) */
  static const double cs[8][2] = {{1, 0},  {h, h},   {0, 1},  {-h, h},
                                  {-1, 0}, {-h, -h}, {0, -1}, {h, -h}};
  double k = nearbyint(angle / (KIWI__PI / 4.0));
  if (fabs(angle - k * (KIWI__PI / 4.0)) <=
      8.0 * DBL_EPSILON * fmax(1.0, fabs(angle))) {
    int eighth = (int)fmod(k, 8.0);
    eighth = eighth < 0 ? eighth + 8 : eighth;
    *c = cs[eighth][0];
    *s = cs[eighth][1];
    return;
  }
  *c = cos(angle);
  *s = sin(angle);
}

/* The Kiwi's wheel i: at l from the centre at +beta, pi, -beta, driving
 * clockwise about it (kinematics.h). */
static void kiwi__kiwi_wheel(const double *v, size_t i, kiwi_wheel *w) {
  double l = v[KIWI__P_L], beta = v[KIWI__P_BETA];
  static const double side[3] = {1.0, 0.0, -1.0}; /* +beta, pi, -beta */
  w->x = i == 1 ? -l : l * cos(beta);
  w->y = side[i] * l * sin(beta);
  w->drive = i == 1 ? KIWI__PI / 2.0 : side[i] * beta - KIWI__PI / 2.0;
  w->gamma = 0.0;
  w->r = v[KIWI__P_RADIUS];
  w->gear = v[KIWI__P_N1] * v[KIWI__P_N2];
}

int kiwi_layout_wheel(const kiwi_params *params, size_t index,
                      kiwi_wheel *wheel, kiwi_error *err) {
  KIWI__REQUIRE(params, "kiwi_layout_wheel", err);
  KIWI__REQUIRE(wheel, "kiwi_layout_wheel", err);
  size_t count = kiwi_layout_wheel_count(params);
  if (index >= count) {
    return kiwi__fail(err, KIWI_EARG,
                      "kiwi_layout_wheel: index %zu: the layout has %zu "
                      "wheels",
                      index, count);
  }
  const double *v = params->value;
  if (kiwi__params_wheels(params) == 0) {
    kiwi__kiwi_wheel(v, index, wheel);
    return KIWI_OK;
  }
  wheel->x = v[KIWI__P_X1 + index];
  wheel->y = v[KIWI__P_Y1 + index];
  wheel->drive = v[KIWI__P_DRIVE1 + index];
  wheel->gamma = v[KIWI__P_GAMMA1 + index];
  wheel->r = v[KIWI__P_R1 + index];
  double gear = v[KIWI__P_GEAR1 + index];
  wheel->gear = gear > 0.0 ? gear : v[KIWI__P_N1] * v[KIWI__P_N2];
  return KIWI_OK;
}

/* Row i of H: (d + tan(gamma) d_perp) . (v + omega k x p) / r. */
static void kiwi__row(const kiwi_wheel *w, double row[3]) {
  double c, s, cg, sg;
  kiwi__cos_sin(w->drive, &c, &s);
  kiwi__cos_sin(w->gamma, &cg, &sg);
  double t = sg / cg;    /* tan(gamma), exact 0 and +-1 */
  double ex = c - t * s; /* d + t d_perp, d_perp = (-s, c) */
  double ey = s + t * c;
  row[0] = ex / w->r;
  row[1] = ey / w->r;
  row[2] = (w->x * ey - w->y * ex) / w->r; /* (k x p) . e = x e_y - y e_x */
}

/* The body velocity H cannot produce, for the message: the right singular
 * vector of its least singular value, angular part rescaled to rad/s. */
static int kiwi__rank_check(const double *H, size_t n, double size,
                            const char *who, kiwi_error *err) {
  double A[3 * KIWI_LAYOUT_MAX_WHEELS], sv[3], U[1], VT[9], work[8];
  for (size_t i = 0; i < n; ++i) {
    A[3 * i] = H[3 * i];
    A[3 * i + 1] = H[3 * i + 1];
    A[3 * i + 2] = H[3 * i + 2] / size; /* per m of the layout's size */
  }
  lapack_int info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'A', (lapack_int)n, 3,
                                   A, 3, sv, U, 1, VT, 3, work);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC, "%s: LAPACK dgesvd info = %d", who,
                      (int)info);
  }
  if (sv[2] > KIWI__MIN_RANK_RATIO * sv[0]) {
    return KIWI_OK;
  }
  const double *d = VT + 6; /* the least singular value's direction */
  return kiwi__fail(err, KIWI_EPARAM,
                    "%s: the layout cannot drive the body velocity "
                    "(v_xi, v_eta, omega) = (%.3g m/s, %.3g m/s, %.3g rad/s): "
                    "its wheel-speed matrix has rank < 3 (least singular "
                    "value %.3g of %.3g)",
                    who, fabs(d[0]) < 1e-12 ? 0.0 : d[0],
                    fabs(d[1]) < 1e-12 ? 0.0 : d[1],
                    fabs(d[2]) < 1e-12 ? 0.0 : d[2] / size, sv[2], sv[0]);
}

int kiwi__layout_jacobian(const kiwi_params *params, double *H, const char *who,
                          kiwi_error *err) {
  if (kiwi__params_wheels(params) == 0) {
    return kiwi_kinematics_jacobian(params, H, err);
  }
  int status = kiwi__params_layout_check(params, who, err);
  size_t n = kiwi_layout_wheel_count(params);
  double size = 0.0;
  for (size_t i = 0; i < n && status == KIWI_OK; ++i) {
    kiwi_wheel w;
    status = kiwi_layout_wheel(params, i, &w, err);
    kiwi__row(&w, H + 3 * i);
    size = fmax(size, hypot(w.x, w.y));
    if (status == KIWI_OK && !(isfinite(H[3 * i]) && isfinite(H[3 * i + 1]) &&
                               isfinite(H[3 * i + 2]) && isfinite(size))) {
      status = kiwi__fail(err, KIWI_EPARAM,
                          "%s: wheel %zu: its row of H overflows (x_%zu = "
                          "%.3g m, y_%zu = %.3g m, r_%zu = %.3g m)",
                          who, i + 1, i + 1, w.x, i + 1, w.y, i + 1, w.r);
    }
  }
  if (status == KIWI_OK) {
    status = kiwi__rank_check(H, n, size > 0.0 ? size : 1.0, who, err);
  }
  return status;
}

int kiwi_layout_jacobian(const kiwi_params *params, double *H, size_t capacity,
                         kiwi_error *err) {
  const char *who = "kiwi_layout_jacobian";
  KIWI__REQUIRE(params, who, err);
  KIWI__REQUIRE(H, who, err);
  size_t n = kiwi_layout_wheel_count(params);
  if (capacity < 3 * n) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: capacity %zu: H of %zu wheels needs %zu values", who,
                      capacity, n, 3 * n);
  }
  return kiwi__layout_jacobian(params, H, who, err);
}

int kiwi_layout_body_to_wheels(const kiwi_params *params, const double body[3],
                               double *wheels, size_t count, kiwi_error *err) {
  const char *who = "kiwi_layout_body_to_wheels";
  KIWI__REQUIRE(params, who, err);
  KIWI__REQUIRE(body, who, err);
  KIWI__REQUIRE(wheels, who, err);
  size_t n = kiwi_layout_wheel_count(params);
  if (count < n) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: count %zu: the layout has %zu wheels", who, count,
                      n);
  }
  for (size_t k = 0; k < 3; ++k) {
    if (!isfinite(body[k])) {
      return kiwi__fail(err, KIWI_EARG, "%s: body[%zu] is not finite", who, k);
    }
  }
  double H[3 * KIWI_LAYOUT_MAX_WHEELS];
  int status = kiwi__layout_jacobian(params, H, who, err);
  double b0 = body[0], b1 = body[1], b2 = body[2]; /* may alias wheels */
  for (size_t i = 0; i < n && status == KIWI_OK; ++i) {
    wheels[i] = H[3 * i] * b0 + H[3 * i + 1] * b1 + H[3 * i + 2] * b2;
  }
  return status;
}

int kiwi_layout_wheels_to_body(const kiwi_params *params, const double *wheels,
                               size_t count, double body[3], kiwi_error *err) {
  const char *who = "kiwi_layout_wheels_to_body";
  KIWI__REQUIRE(params, who, err);
  KIWI__REQUIRE(wheels, who, err);
  KIWI__REQUIRE(body, who, err);
  size_t n = kiwi_layout_wheel_count(params);
  if (count != n) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: count %zu: the layout has %zu wheels", who, count,
                      n);
  }
  double H[3 * KIWI_LAYOUT_MAX_WHEELS], w[KIWI_LAYOUT_MAX_WHEELS];
  for (size_t i = 0; i < n; ++i) {
    if (!isfinite(wheels[i])) {
      return kiwi__fail(err, KIWI_EARG, "%s: wheels[%zu] is not finite", who,
                        i);
    }
    w[i] = wheels[i];
  }
  int status = kiwi__layout_jacobian(params, H, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  lapack_int info =
      LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', (lapack_int)n, 3, 1, H, 3, w, 1);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC, "%s: LAPACK dgels info = %d", who,
                      (int)info);
  }
  memcpy(body, w, 3 * sizeof(double));
  return KIWI_OK;
}
