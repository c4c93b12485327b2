/*
 * Build the Ethon and the Robotino models from their parameter files and
 * print them: sizes, poles, and the A matrix with its state names.
 *
 * Run from the repository root (the files are in params/), or give the
 * parameter files as arguments.
 */
#include <kiwi.h>
#include <stdio.h>

static int show(const char *path) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *robot = NULL;
  kiwi_lti *model = NULL;
  double poles[2 * 9];
  int status = kiwi_params_load(&robot, path, &err);
  if (status == KIWI_OK) {
    status = kiwi_model_create(&model, robot, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_poles(model, poles, 18, &err);
  }
  if (status != KIWI_OK) {
    fprintf(stderr, "models: %s\n", err.message);
    kiwi_params_free(robot);
    return 1;
  }
  size_t n = kiwi_lti_state_count(model);
  printf("%s: %zu states, %zu inputs, %zu outputs\npoles (1/s):", path, n,
         kiwi_lti_input_count(model), kiwi_lti_output_count(model));
  for (size_t k = 0; k < n; ++k) {
    printf(" %.4g", poles[2 * k]);
    if (poles[2 * k + 1] != 0.0) {
      printf("%+.4gi", poles[2 * k + 1]);
    }
  }
  printf("\nA:\n%8s", "");
  for (size_t j = 0; j < n; ++j) {
    printf(" %10s", kiwi_lti_name(model, KIWI_LTI_STATE, j));
  }
  const double *A = kiwi_lti_data(model, KIWI_LTI_A);
  for (size_t i = 0; i < n; ++i) {
    printf("\n%-8s", kiwi_lti_name(model, KIWI_LTI_STATE, i));
    for (size_t j = 0; j < n; ++j) {
      printf(" %10.4g", A[i * n + j]);
    }
  }
  printf("\n\n");
  kiwi_model_free(model);
  kiwi_params_free(robot);
  return 0;
}

int main(int argc, char **argv) {
  static const char *const defaults[2] = {"params/ethon.csv",
                                          "params/robotino.csv"};
  int failures = 0;
  if (argc > 1) {
    for (int k = 1; k < argc; ++k) {
      failures += show(argv[k]);
    }
  } else {
    failures = show(defaults[0]) + show(defaults[1]);
  }
  return failures == 0 ? 0 : 1;
}
