/*
 * Fleets with KLU against the dense solver: wall time per simulated second
 * and peak memory for N robots, each configuration in its own process so
 * that the peak (getrusage's ru_maxrss) is its own.
 *
 *   bench_fleet            all of N = 1, 10, 100, 1000, 10000 (KLU) and
 *                          N = 1, 10, 100, 300 (dense; about 40 s in all)
 *   bench_fleet N klu|dense   one configuration, one line
 *
 * The run: 1 s of simulated time, every robot a different Ethon variant
 * (R_1 from 1.5 to 1.9 ohm) with its own inputs, which jump at 0.5 s; the
 * outputs at 11 times; default tolerances.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "bench_util.h"
#include "kiwi.h"

static int kiwi_bench_one(size_t robots, kiwi_fleet_solver solver) {
  kiwi_params **params = malloc(robots * sizeof *params);
  double *values = malloc(2 * 3 * robots * sizeof(double));
  double *y = malloc(11 * 12 * robots * sizeof(double));
  if (params == NULL || values == NULL || y == NULL) {
    return 1;
  }
  kiwi_error err = KIWI_ERROR_INIT;
  for (size_t r = 0; r < robots; ++r) {
    if (kiwi_params_create_ethon(&params[r], &err) != KIWI_OK ||
        kiwi_params_set(params[r], "R_1",
                        1.5 + 0.4 * (double)r / (double)robots,
                        &err) != KIWI_OK) {
      fprintf(stderr, "%s\n", err.message);
      return 1;
    }
  }
  for (size_t k = 0; k < 6 * robots; ++k) {
    values[k] = 12.0 * sin((double)k);
  }
  double start = kiwi_bench_now();
  kiwi_fleet *fleet = NULL;
  if (kiwi_fleet_create(&fleet, (const kiwi_params *const *)params, robots,
                        &err) != KIWI_OK) {
    fprintf(stderr, "%s\n", err.message);
    return 1;
  }
  double built = kiwi_bench_now();
  const double times[2] = {0.0, 0.5};
  double t[11];
  for (int k = 0; k < 11; ++k) {
    t[k] = 0.1 * k;
  }
  kiwi_input in = kiwi_input_table(KIWI_INPUT_HOLD, times, values, 2);
  if (kiwi_fleet_simulate(
          fleet, &(kiwi_fleet_options){KIWI_FLEET_OPTIONS_VERSION, solver},
          NULL, &in, t, 11, NULL, y, 11 * 12 * robots, NULL, 0,
          &err) != KIWI_OK) {
    fprintf(stderr, "%s\n", err.message);
    return 1;
  }
  double done = kiwi_bench_now();
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  printf("%-6s N = %6zu: %9.3f ms per simulated second (%8.3f us per robot),"
         " set-up %7.2f ms, peak RSS %8.1f MB\n",
         solver == KIWI_FLEET_KLU ? "KLU" : "dense", robots,
         1e3 * (done - built), 1e6 * (done - built) / (double)robots,
         1e3 * (built - start), (double)usage.ru_maxrss / 1024.0);
  kiwi_fleet_free(fleet);
  for (size_t r = 0; r < robots; ++r) {
    kiwi_params_free(params[r]);
  }
  free(params);
  free(values);
  free(y);
  return 0;
}

int main(int argc, char **argv) {
  if (argc == 3) {
    size_t robots = (size_t)strtoul(argv[1], NULL, 10);
    return kiwi_bench_one(robots, strcmp(argv[2], "dense") == 0
                                      ? KIWI_FLEET_DENSE
                                      : KIWI_FLEET_KLU);
  }
  static const struct {
    const char *robots, *solver;
  } runs[] = {{"1", "klu"},    {"10", "klu"},    {"100", "klu"},
              {"1000", "klu"}, {"10000", "klu"}, {"1", "dense"},
              {"10", "dense"}, {"100", "dense"}, {"300", "dense"}};
  for (size_t k = 0; k < sizeof runs / sizeof runs[0]; ++k) {
    char command[4096];
    snprintf(command, sizeof command, "'%s' %s %s", argv[0], runs[k].robots,
             runs[k].solver);
    fflush(stdout);
    if (system(command) != 0) {
      return 1;
    }
  }
  return 0;
}
