/*
 * A fleet of 50 Ethon robots whose motors differ within their tolerances
 * (winding resistance R_i +-10 %, torque constant kt_i +-5 %), all driven
 * with the same "straight along xi" voltages (12, 0, -12) V for 2 s, in one
 * CVODE system solved with SuiteSparse KLU.
 *
 * Identical robots would all drive straight; with mismatched motors the
 * wheels no longer cancel sideways and the robots drift in eta and turn:
 * the spread of their body velocities shows how much.
 */
#include <kiwi.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

enum { ROBOTS = 50 };

/* A repeatable number in [-1, 1] (no global state: the seed is the
 * caller's). */
static double spread(unsigned *seed) {
  *seed = *seed * 1103515245u + 12345u;
  return (double)((*seed >> 8) & 0xFFFFu) / 32767.5 - 1.0;
}

int main(void) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *robots[ROBOTS] = {NULL};
  unsigned seed = 2026;
  int status = KIWI_OK;
  for (int r = 0; status == KIWI_OK && r < ROBOTS; ++r) {
    status = kiwi_params_create_ethon(&robots[r], &err);
    for (int i = 1; status == KIWI_OK && i <= 3; ++i) {
      char name[8];
      double value;
      snprintf(name, sizeof name, "R_%d", i);
      kiwi_params_get(robots[r], name, &value, NULL);
      status = kiwi_params_set(robots[r], name,
                               value * (1 + 0.10 * spread(&seed)), &err);
      snprintf(name, sizeof name, "kt_%d", i);
      kiwi_params_get(robots[r], name, &value, NULL);
      if (status == KIWI_OK) {
        status = kiwi_params_set(robots[r], name,
                                 value * (1 + 0.05 * spread(&seed)), &err);
      }
    }
  }
  kiwi_fleet *fleet = NULL;
  if (status == KIWI_OK) {
    status = kiwi_fleet_create(&fleet, (const kiwi_params *const *)robots,
                               ROBOTS, &err);
  }
  double u[3 * ROBOTS], t[2] = {0.0, 2.0};
  static double y[2 * 12 * ROBOTS];
  for (int r = 0; r < ROBOTS; ++r) {
    u[3 * r] = 12.0, u[3 * r + 1] = 0.0, u[3 * r + 2] = -12.0;
  }
  kiwi_input input = kiwi_input_constant(u);
  if (status == KIWI_OK) {
    status = kiwi_fleet_simulate(fleet, NULL, NULL, &input, t, 2, NULL, y,
                                 sizeof y / sizeof *y, NULL, 0, &err);
  }
  if (status != KIWI_OK) {
    fprintf(stderr, "fleet_tolerances: %s\n", err.message);
    return 1;
  }
  /* outputs at t = 2 s: robot r's v_xi, v_eta, omega at 12 r + 9 .. 11 */
  double lo[3] = {(double)INFINITY, (double)INFINITY, (double)INFINITY};
  double hi[3] = {-(double)INFINITY, -(double)INFINITY, -(double)INFINITY};
  for (int r = 0; r < ROBOTS; ++r) {
    const double *v = y + 12 * ROBOTS + 12 * r + 9;
    for (int i = 0; i < 3; ++i) {
      lo[i] = fmin(lo[i], v[i]);
      hi[i] = fmax(hi[i], v[i]);
    }
  }
  printf("%d robots, %zu Jacobian entries, KLU\n", ROBOTS,
         kiwi_fleet_nonzero_count(fleet));
  printf("v_xi  from %.6f to %.6f m/s\n", lo[0], hi[0]);
  printf("v_eta from %.6f to %.6f m/s\n", lo[1], hi[1]);
  printf("omega from %.6f to %.6f rad/s\n", lo[2], hi[2]);
  printf("mismatched motors make robots drift sideways: %s\n",
         hi[1] - lo[1] > 1e-5 ? "yes" : "no");
  kiwi_fleet_free(fleet);
  for (int r = 0; r < ROBOTS; ++r) {
    kiwi_params_free(robots[r]);
  }
  return 0;
}
