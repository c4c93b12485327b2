/* A program outside the project that uses the installed libkiwidrive. */
#include <kiwi.h>
#include <stdio.h>

int main(void) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *params = NULL;
  kiwi_lti *model = NULL;
  if (kiwi_params_create_ethon(&params, &err) != KIWI_OK ||
      kiwi_model_create(&model, params, &err) != KIWI_OK) {
    fprintf(stderr, "%s\n", err.message);
    return 1;
  }
  /* B(7,1) = 1 / L_1 = 1 / 0.000201 H */
  double b = kiwi_lti_data(model, KIWI_LTI_B)[6 * 3 + 0];
  printf("libkiwidrive %s: %zu states, 1/L_1 = %.6f 1/H\n",
         kiwi_version_string(), kiwi_lti_state_count(model), b);
  kiwi_lti_free(model);
  kiwi_params_free(params);
  return kiwi_version_number() == KIWI_VERSION_NUMBER && b > 4975.12 &&
                 b < 4975.13
             ? 0
             : 1;
}
