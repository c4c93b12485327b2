/*
 * Quick start: build the Ethon model and print how fast each wheel turns
 * at steady state per volt on its own motor (docs/model.md section 7: 0.013029
 * rad/s/V), then what body velocity the wheel speeds (1, 0, -1) rad/s give.
 *
 * The README's ten-line example, with error handling.
 */
#include <kiwi.h>
#include <stdio.h>

int main(int argc, char **argv) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *robot = NULL;
  kiwi_lti *model = NULL;
  int status = argc > 1 ? kiwi_params_load(&robot, argv[1], &err)
                        : kiwi_params_create_ethon(&robot, &err);
  if (status == KIWI_OK) {
    status = kiwi_model_create(&model, robot, &err);
  }
  if (status != KIWI_OK) {
    fprintf(stderr, "quickstart: %s\n", err.message);
    kiwi_params_free(robot);
    return 1;
  }
  printf("%zu states, %zu inputs, %zu outputs\n", kiwi_lti_state_count(model),
         kiwi_lti_input_count(model), kiwi_lti_output_count(model));

  /* One decoupled wheel at steady state: kt u = (R B + kt ke / n) w. */
  double kt, ke, R, B, n1, n2;
  kiwi_params_get(robot, "kt_1", &kt, NULL);
  kiwi_params_get(robot, "ke_1", &ke, NULL);
  kiwi_params_get(robot, "R_1", &R, NULL);
  kiwi_params_get(robot, "B_1", &B, NULL);
  kiwi_params_get(robot, "n_1", &n1, NULL);
  kiwi_params_get(robot, "n_2", &n2, NULL);
  printf("steady wheel speed: %.6f rad/s per V\n",
         kt / (R * B + kt * ke / (n1 * n2)));

  const double wheels[3] = {1.0, 0.0, -1.0}; /* rad/s */
  double body[3];
  kiwi_kinematics_wheels_to_body(robot, wheels, body, NULL);
  printf("wheels (1, 0, -1) rad/s: xi' = %.6f m/s, eta' = %.6f m/s, "
         "omega = %.6f rad/s\n",
         body[0], body[1], body[2]);

  kiwi_model_free(model);
  kiwi_params_free(robot);
  return 0;
}
