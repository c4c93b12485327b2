/*
 * kiwi_lti_lqi: the system extended by the integrals of the chosen
 * outputs' errors, and the LQR of the extended system.
 */
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "design/design_internal.h"

int kiwi_lti_lqi(const kiwi_lti *sys, const size_t *outputs, size_t q,
                 const double *Q, const double *R, const double *N, double *K,
                 size_t k_capacity, double *poles, size_t poles_capacity,
                 kiwi_riccati_report *report, kiwi_error *err) {
  const char *who = "kiwi_lti_lqi";
  KIWI__REQUIRE(sys, who, err);
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys), na = n + q;
  if (KIWI__IS_SIZE_QUERY(K, k_capacity)) {
    return kiwi__size_answer(m * na, 0, who, err);
  }
  if (q == 0 || outputs == NULL) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: no outputs to integrate (outputs %s, q = %zu)", who,
                      outputs == NULL ? "NULL" : "given", q);
  }
  for (size_t k = 0; k < q; ++k) {
    if (outputs[k] >= p) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: outputs[%zu] = %zu: the system has %zu outputs",
                        who, k, outputs[k], p);
    }
  }
  if (report != NULL) {
    int status =
        kiwi__check_version(report->version, KIWI_RICCATI_REPORT_VERSION,
                            "kiwi_riccati_report", who, err);
    if (status != KIWI_OK) {
      return status;
    }
  }
  int status =
      kiwi__check_design_outputs(m, na, na, K, k_capacity, "K", NULL, 0, "",
                                 poles, poles_capacity, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  double *Aa = calloc(na * na + na * m + 1, sizeof(double));
  if (Aa == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *Ba = Aa + na * na;
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C);
  const double *D = kiwi_lti_data(sys, KIWI_LTI_D);
  double ts = kiwi_lti_ts(sys);
  /* continuous: x_i' = -C_sel x - D_sel u (+ r); discrete: x_i[k+1] =
   * x_i[k] - T (C_sel x + D_sel u) (+ T r) */
  double step = ts > 0.0 ? ts : 1.0;
  for (size_t i = 0; i < n; ++i) {
    memcpy(Aa + i * na, A + i * n, n * sizeof(double));
    memcpy(Ba + i * m, B + i * m, m * sizeof(double));
  }
  for (size_t k = 0; k < q; ++k) {
    size_t row = n + k, out = outputs[k];
    for (size_t j = 0; j < n; ++j) {
      Aa[row * na + j] = -step * C[out * n + j];
    }
    if (ts > 0.0) {
      Aa[row * na + row] = 1.0;
    }
    for (size_t j = 0; j < m; ++j) {
      Ba[row * m + j] = -step * D[out * m + j];
    }
  }
  static const char *conditions[2] = {
      "the system extended by the integrators is not stabilisable (an "
      "integrated output that no input can hold, or a zero at s = 0 / z = 1)",
      "a mode the weights leave out is unstable or on the stability "
      "boundary (weight every integrator)"};
  status = kiwi__lqr_matrices(na, m, ts, Aa, Ba, Q, R, N, conditions, K, NULL,
                              poles, report, who, err);
  free(Aa);
  return status;
}
