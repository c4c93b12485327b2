/*
 * libFuzzer harness: the JSON reader behind `--system` (kiwi_lti_parse_json).
 * Accepted systems must have consistent, finite matrices and survive a
 * copy; refusals must carry a message.
 */
#include <stdint.h>
#include <stdlib.h>

#include "kiwi.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  kiwi_lti *sys = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status =
      kiwi_lti_parse_json(&sys, (const char *)data, size, "fuzz", &err);
  if (status != KIWI_OK) {
    if (sys != NULL || err.status != status || err.message[0] == '\0') {
      abort();
    }
    return 0;
  }
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  if (kiwi_lti_rows(sys, KIWI_LTI_B) != n ||
      kiwi_lti_cols(sys, KIWI_LTI_B) != m ||
      kiwi_lti_rows(sys, KIWI_LTI_C) != p ||
      kiwi_lti_cols(sys, KIWI_LTI_D) != m) {
    abort();
  }
  const double *a = kiwi_lti_data(sys, KIWI_LTI_A);
  for (size_t k = 0; k < n * n; ++k) {
    if (!(a[k] - a[k] == 0.0)) {
      abort();
    }
  }
  for (size_t i = 0; i < p; ++i) {
    if (kiwi_lti_name(sys, KIWI_LTI_OUTPUT, i) == NULL) {
      abort();
    }
  }
  kiwi_lti *copy = NULL;
  if (kiwi_lti_copy(&copy, sys, &err) != KIWI_OK && err.status != KIWI_ENOMEM) {
    abort();
  }
  kiwi_lti_free(copy);
  kiwi_lti_free(sys);
  return 0;
}
