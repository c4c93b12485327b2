/*
 * The core's wheel kinematics (kiwi/core.h): the paper's Kiwi drive in
 * closed form, any base from the host's matrices, and the two products.
 * The library's kiwi_kinematics_jacobian and kiwi_kinematics_body read
 * their matrices from kiwi_core_kinematics_kiwi, so that robot and PC use
 * the same numbers.
 */
#include <math.h>

#include "core/core_internal.h"
#include "kiwi/core.h"

int kiwi_core_kinematics_kiwi(kiwi_core_kinematics *k, double radius, double l,
                              double beta, const char **why) {
  if (k == NULL) {
    return kiwi__core_refuse(why, "kiwi_core_kinematics_kiwi: k is NULL");
  }
  /* written so that NaN fails each test */
  if (!(radius > 0.0) || !(radius < HUGE_VAL)) {
    return kiwi__core_refuse(
        why, "kiwi_core_kinematics_kiwi: radius must be finite and > 0 m");
  }
  if (!(l > 0.0) || !(l < HUGE_VAL)) {
    return kiwi__core_refuse(
        why, "kiwi_core_kinematics_kiwi: l must be finite and > 0 m");
  }
  if (!(beta > 0.0) || !(beta < 1.5707963267948966)) {
    return kiwi__core_refuse(
        why, "kiwi_core_kinematics_kiwi: beta must be in (0, pi / 2) rad");
  }
  double s = sin(beta), c = cos(beta);
  /* J: phi_ni' = -(t_i . v + l omega) / r, t_i the rolling direction of
   * wheel i at theta_i = +beta, pi, -beta; rows wheels, columns xi', eta',
   * omega */
  const double rows[9] = {-s, c, l, 0.0, -1.0, l, s, c, l};
  for (int i = 0; i < 9; ++i) {
    k->to_wheels[i] = (kiwi_core_real)(-rows[i] / radius);
  }
  /* T4 = J^-1: xi' = r (w1 - w3) / (2 s), eta' = -r (w1 - 2 w2 + w3) /
   * (2 (1 + c)), omega = -r (w1 + 2 c w2 + w3) / (2 l (1 + c)) */
  double q = radius / (2.0 * (1.0 + c)); /* m */
  const double body[9] = {
      radius / (2.0 * s), 0.0,   -radius / (2.0 * s), -q, 2.0 * q, -q, -q / l,
      -2.0 * c * q / l,   -q / l};
  for (int i = 0; i < 9; ++i) {
    k->to_body[i] = (kiwi_core_real)body[i];
  }
  k->wheels = 3;
  return KIWI_CORE_OK;
}

int kiwi_core_kinematics_set(kiwi_core_kinematics *k, size_t wheels,
                             const kiwi_core_real *to_wheels,
                             const kiwi_core_real *to_body, const char **why) {
  if (k == NULL || to_wheels == NULL || to_body == NULL) {
    return kiwi__core_refuse(
        why, "kiwi_core_kinematics_set: k, to_wheels or to_body is NULL");
  }
  if (wheels < 1 || wheels > KIWI_CORE_MAX_WHEELS) {
    return kiwi__core_refuse(why,
                             "kiwi_core_kinematics_set: wheels must be 1 to "
                             "KIWI_CORE_MAX_WHEELS");
  }
  for (size_t i = 0; i < 3 * wheels; ++i) {
    if (!kiwi__core_finite(to_wheels[i]) || !kiwi__core_finite(to_body[i])) {
      return kiwi__core_refuse(
          why, "kiwi_core_kinematics_set: to_wheels or to_body has a value "
               "that is not finite");
    }
  }
  for (size_t i = 0; i < 3 * wheels; ++i) {
    k->to_wheels[i] = to_wheels[i];
    k->to_body[i] = to_body[i];
  }
  k->wheels = wheels;
  return KIWI_CORE_OK;
}

void kiwi_core_body_to_wheels(const kiwi_core_kinematics *k,
                              const kiwi_core_real body[3],
                              kiwi_core_real *wheels) {
  for (size_t i = 0; i < k->wheels; ++i) {
    const kiwi_core_real *row = k->to_wheels + 3 * i;
    wheels[i] = row[0] * body[0] + row[1] * body[1] + row[2] * body[2];
  }
}

void kiwi_core_wheels_to_body(const kiwi_core_kinematics *k,
                              const kiwi_core_real *wheels,
                              kiwi_core_real body[3]) {
  size_t n = k->wheels;
  for (size_t r = 0; r < 3; ++r) {
    kiwi_core_real sum = 0;
    for (size_t j = 0; j < n; ++j) {
      sum += k->to_body[r * n + j] * wheels[j];
    }
    body[r] = sum;
  }
}
