/*
 * The paper's qualitative validation of the model, printed as checks:
 *   1. driving block 2 (the wheel on the eta axis) has no effect on xi';
 *   2. all three driving blocks produce the same rotation omega;
 *   3. one motor drives the others a little through the mechanics: the
 *      peak of wheel 2's speed over wheel 1's under an impulse on motor 1
 *      (docs/model.md section 7: about 8 %; the paper says about 10 %);
 *   4. the electrical time constant is far below the mechanical one.
 * Step and impulse responses by CVODE, poles by LAPACK.
 */
#include <kiwi.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

enum { IN = 3, OUT = 12, V_XI = 9, OMEGA = 11, DPHI_1 = 3, DPHI_2 = 4 };

/* The largest |y| of input j's response of one output. */
static double peak(const double *y, size_t steps, int j, int output) {
  double largest = 0.0;
  for (size_t k = 0; k < steps; ++k) {
    largest =
        fmax(largest, fabs(y[((size_t)j * OUT + (size_t)output) * steps + k]));
  }
  return largest;
}

static double final(const double *y, size_t steps, int j, int output) {
  return y[((size_t)j * OUT + (size_t)output) * steps + steps - 1];
}

int main(int argc, char **argv) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *robot = NULL;
  kiwi_lti *model = NULL;
  int status = argc > 1 ? kiwi_params_load(&robot, argv[1], &err)
                        : kiwi_params_create_ethon(&robot, &err);
  if (status == KIWI_OK) {
    status = kiwi_model_create(&model, robot, &err);
  }
  const double t_end = 0.5, dt = 1e-3; /* s */
  size_t steps = 0, capacity = IN * OUT * 501;
  double *y = malloc(2 * capacity * sizeof(double)), *h = y + capacity;
  double poles[2 * 9];
  if (status == KIWI_OK && y == NULL) {
    status = KIWI_ENOMEM;
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_step_response(model, t_end, dt, NULL, y, capacity, &steps,
                                    &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_impulse_response(model, t_end, dt, NULL, h, capacity,
                                       NULL, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_poles(model, poles, 18, &err);
  }
  if (status != KIWI_OK) {
    fprintf(stderr, "validation: %s\n",
            err.message[0] ? err.message : kiwi_status_text(status));
    return 1;
  }
  /* 1: u_2 on xi', against the effect of u_1 */
  double own = peak(y, steps, 1, V_XI), other = peak(y, steps, 0, V_XI);
  printf("1. block 2 on xi': peak %.3g m/s per V (block 1: %.3g): %s\n", own,
         other, own < 1e-12 * other ? "no effect, ok" : "FAILED");
  /* 2: omega at steady state from each block */
  double w[3];
  for (int j = 0; j < 3; ++j) {
    w[j] = final(y, steps, j, OMEGA);
  }
  double spread = fmax(fabs(w[0] - w[1]), fabs(w[0] - w[2])) / fabs(w[0]);
  printf("2. omega per V from blocks 1, 2, 3: %.6f %.6f %.6f rad/s: %s\n", w[0],
         w[1], w[2], spread < 1e-6 ? "equal, ok" : "FAILED");
  /* 3: the cross effect of motor 1 on wheel 2 */
  double ratio = peak(h, steps, 0, DPHI_2) / peak(h, steps, 0, DPHI_1);
  printf("3. cross effect: wheel 2 peaks at %.1f %% of wheel 1 under an "
         "impulse on motor 1: %s\n",
         100.0 * ratio, ratio > 0.0 && ratio < 0.5 ? "small, ok" : "FAILED");
  /* 4: electrical against mechanical time constants */
  double fastest = 0.0, slowest = (double)INFINITY;
  for (int k = 0; k < 9; ++k) {
    double rate = -poles[2 * k];
    if (rate > 1e-9) {
      fastest = fmax(fastest, rate);
      slowest = fmin(slowest, rate);
    }
  }
  printf("4. time constants: electrical %.3g ms, mechanical %.3g ms, ratio "
         "%.0f: %s\n",
         1e3 / fastest, 1e3 / slowest, fastest / slowest,
         fastest / slowest > 10.0 ? "separated, ok" : "FAILED");
  free(y);
  kiwi_model_free(model);
  kiwi_params_free(robot);
  return 0;
}
