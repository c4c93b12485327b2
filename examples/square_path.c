/*
 * Drive a square in the global frame with the extended model (which
 * integrates the pose) and print where the robot is at each corner.
 *
 * An omnidirectional robot needs no turning for a square: it keeps its
 * heading and changes the direction of travel. The voltages for a wanted
 * body velocity v come from the steady-state (DC) gain G of the linear
 * model, v = G u, so u = G^-1 v; each leg lasts 4 s, far longer than the
 * mechanical time constant (about 1/30 s), so the robot reaches each
 * corner at the commanded speed and the square closes.
 */
#include <kiwi.h>
#include <math.h>
#include <stdio.h>

/* x = M^-1 b for a 3 x 3 row-major M, by Cramer's rule (fine at 3 x 3). */
static int solve3(const double M[9], const double b[3], double x[3]) {
  double det = M[0] * (M[4] * M[8] - M[5] * M[7]) -
               M[1] * (M[3] * M[8] - M[5] * M[6]) +
               M[2] * (M[3] * M[7] - M[4] * M[6]);
  if (fabs(det) < 1e-300) {
    return -1;
  }
  for (int k = 0; k < 3; ++k) {
    double C[9];
    for (int i = 0; i < 9; ++i) {
      C[i] = (i % 3 == k) ? b[i / 3] : M[i];
    }
    x[k] = (C[0] * (C[4] * C[8] - C[5] * C[7]) -
            C[1] * (C[3] * C[8] - C[5] * C[6]) +
            C[2] * (C[3] * C[7] - C[4] * C[6])) /
           det;
  }
  return 0;
}

int main(void) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *robot = NULL;
  kiwi_lti *model = NULL;
  double gain[12 * 3];
  int status = kiwi_params_create_ethon(&robot, &err);
  if (status == KIWI_OK) {
    status = kiwi_model_create(&model, robot, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_dc_gain(model, NULL, gain, 36, NULL, &err);
  }
  if (status != KIWI_OK) {
    fprintf(stderr, "square_path: %s\n", err.message);
    return 1;
  }
  /* rows 9..11 of G: body velocity (m/s, m/s, rad/s) per volt */
  double G[9];
  for (int i = 0; i < 9; ++i) {
    G[i] = gain[(9 + i / 3) * 3 + i % 3];
  }
  const double speed = 0.005, leg = 4.0; /* m/s, s */
  const double legs[4][3] = {
      {speed, 0, 0}, {0, speed, 0}, {-speed, 0, 0}, {0, -speed, 0}};
  double times[5], volts[5 * 3] = {0};
  for (int k = 0; k < 4; ++k) {
    times[k] = leg * k;
    if (solve3(G, legs[k], volts + 3 * k) != 0) {
      fprintf(stderr, "square_path: the DC gain is singular\n");
      return 1;
    }
  }
  times[4] = 4 * leg; /* then stop: zero volts */
  printf("leg 1 voltages: %.4f %.4f %.4f V\n", volts[0], volts[1], volts[2]);

  kiwi_input input = kiwi_input_table(KIWI_INPUT_HOLD, times, volts, 5);
  const double t[6] = {0, leg, 2 * leg, 3 * leg, 4 * leg, 5 * leg};
  double y[6 * KIWI_EXTENDED_OUTPUTS];
  status = kiwi_extended_simulate(robot, NULL, NULL, &input, t, 6, NULL, y,
                                  sizeof y / sizeof *y, NULL, 0, &err);
  if (status != KIWI_OK) {
    fprintf(stderr, "square_path: %s\n", err.message);
    return 1;
  }
  for (int k = 0; k < 6; ++k) {
    const double *pose = y + (size_t)k * KIWI_EXTENDED_OUTPUTS + 12;
    printf("t = %4.1f s: x = %8.5f m, y = %8.5f m, phi_z = %9.2e rad\n", t[k],
           pose[0], pose[1], pose[2]);
  }
  const double *end = y + 5 * KIWI_EXTENDED_OUTPUTS + 12;
  printf("side %.5f m; back at the start: %s\n", speed * leg,
         fabs(end[0]) < 1e-6 && fabs(end[1]) < 1e-6 ? "yes" : "no");
  kiwi_model_free(model);
  kiwi_params_free(robot);
  return 0;
}
