/*
 * libFuzzer harness: the parameter-file parser (kiwi_params_parse), and
 * the model and kinematics built from whatever it accepts (a Kiwi or a
 * general layout). Every input must give either a handle and a model of
 * 6 + N states (9 for the Kiwi), or a status with a message; nothing else.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "kiwi.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  kiwi_params *params = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status =
      kiwi_params_parse(&params, (const char *)data, size, "fuzz", &err);
  if (status != KIWI_OK) {
    /* a refusal always says what was wrong */
    if (params != NULL || err.status != status || err.message[0] == '\0') {
      abort();
    }
    return 0;
  }
  size_t wheels = kiwi_layout_wheel_count(params);
  double H[3 * KIWI_LAYOUT_MAX_WHEELS], speeds[KIWI_LAYOUT_MAX_WHEELS];
  const double body[3] = {0.1, -0.2, 0.3};
  if (kiwi_layout_jacobian(params, H, sizeof H / sizeof H[0], &err) ==
          KIWI_OK &&
      kiwi_layout_body_to_wheels(params, body, speeds, wheels, &err) ==
          KIWI_OK) {
    double back[3];
    (void)kiwi_layout_wheels_to_body(params, speeds, wheels, back, &err);
  }
  kiwi_lti *model = NULL;
  status = kiwi_model_create(&model, params, &err);
  if (status == KIWI_OK) {
    if (kiwi_lti_state_count(model) != 6 + wheels) {
      abort();
    }
    /* every entry of a model that was accepted is finite */
    static const kiwi_lti_matrix which[] = {KIWI_LTI_A, KIWI_LTI_B, KIWI_LTI_C,
                                            KIWI_LTI_D};
    for (size_t w = 0; w < 4; ++w) {
      const double *m = kiwi_lti_data(model, which[w]);
      size_t count =
          kiwi_lti_rows(model, which[w]) * kiwi_lti_cols(model, which[w]);
      for (size_t k = 0; k < count; ++k) {
        if (!(m[k] - m[k] == 0.0)) {
          abort();
        }
      }
    }
  } else if (err.message[0] == '\0') {
    abort();
  }
  kiwi_lti_free(model);
  kiwi_params_free(params);
  return 0;
}
