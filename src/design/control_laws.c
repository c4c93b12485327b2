/*
 * The PI law per channel (kiwi/controller.h) as a discrete system, and the
 * block the body-velocity PI law is made of (discrete/body_law.c).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "design/control_laws.h"
#include "kiwi/control_laws.h"

int kiwi__law_names(kiwi_lti *law, size_t references, kiwi_error *err) {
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

int kiwi__pi_block(kiwi_lti **out, size_t c, size_t nr, size_t ny,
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
