/* The example of README.md, verbatim: kept here so that it is compiled and
 * run by the test suite (from the source directory, for params/). */
#include <kiwi.h>
#include <stdio.h>

int main(void) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *robot = NULL;
  kiwi_lti *model = NULL;
  if (kiwi_params_load(&robot, "params/robotino.csv", &err) != KIWI_OK ||
      kiwi_model_create(&model, robot, &err) != KIWI_OK) {
    fprintf(stderr, "%s\n", err.message); /* e.g. "params/x.csv:7: R_2: must be
                                             > 0 (got -1.7 ohm)" */
    kiwi_params_free(robot);
    return 1;
  }
  const double *A = kiwi_lti_data(model, KIWI_LTI_A); /* 9 x 9, row-major */
  printf("A(4,4) = %g 1/s\n", A[3 * 9 + 3]);
  kiwi_model_free(model);
  kiwi_params_free(robot);
  return 0;
}
