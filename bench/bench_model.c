/*
 * Benchmark of the core: reading a parameter file, building its model (the
 * Kiwi's 9 states or a layout's 6 + N), the kinematic conversions of
 * wheel speeds to body velocity (the Kiwi's closed form; any layout's
 * least squares), and a measured run of its N motors inside their speed
 * loop (kiwi_run_simulate: 10 s of set-point steps logged every 30 ms; a
 * file without a loop gets kp_speed 0.05 V s/rad). Prints the median
 * time per call over batches, and the peak resident memory of the
 * process.
 *
 *   ./build/bench/bench_model [params/ethon.csv | params/youbot-base.csv]
 */
#define _POSIX_C_SOURCE 200809L

#include <kiwi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "bench_util.h"

enum { RUN_ROWS = 334 }; /* 10 s every 30 ms */

typedef struct context {
  const char *path;
  char *text;
  size_t length;
  kiwi_params *params;
  double sink;
  kiwi_measurement *run; /* set-point steps of every motor */
  double *speed;         /* RUN_ROWS x N */
} context;

static int parse_text(void *c) {
  context *ctx = c;
  kiwi_params *p = NULL;
  int status = kiwi_params_parse(&p, ctx->text, ctx->length, ctx->path, NULL);
  kiwi_params_free(p);
  return status;
}

static int load_file(void *c) {
  context *ctx = c;
  kiwi_params *p = NULL;
  int status = kiwi_params_load(&p, ctx->path, NULL);
  kiwi_params_free(p);
  return status;
}

static int build_model(void *c) {
  context *ctx = c;
  kiwi_lti *sys = NULL;
  int status = kiwi_model_create(&sys, ctx->params, NULL);
  if (status == KIWI_OK) {
    ctx->sink += kiwi_lti_data(sys, KIWI_LTI_A)[30];
  }
  kiwi_lti_free(sys);
  return status;
}

static int wheels_to_body(void *c) {
  context *ctx = c;
  double wheels[3] = {ctx->sink, 1.0, -1.0}, body[3];
  int status = kiwi_kinematics_wheels_to_body(ctx->params, wheels, body, NULL);
  ctx->sink = 1e-9 * body[0];
  return status;
}

static int layout_wheels_to_body(void *c) {
  context *ctx = c;
  double wheels[KIWI_LAYOUT_MAX_WHEELS] = {ctx->sink, 1.0, -1.0, 0.5,
                                           0.25,      2.0, 1.5,  -0.5};
  double body[3];
  int status = kiwi_layout_wheels_to_body(
      ctx->params, wheels, kiwi_layout_wheel_count(ctx->params), body, NULL);
  ctx->sink = 1e-9 * body[0];
  return status;
}

static int measured_run(void *c) {
  context *ctx = c;
  size_t cells = RUN_ROWS * kiwi_layout_wheel_count(ctx->params);
  int status = kiwi_run_simulate(ctx->params, ctx->run, NULL, ctx->speed, cells,
                                 ctx->speed + cells, cells, NULL);
  ctx->sink = 1e-9 * ctx->speed[cells - 1];
  return status;
}

/* The run of measured_run: every motor's set-point stepping between
 * +-100 rad/s each second, its speed and current columns zero (unused). */
static int make_run(context *ctx) {
  static const char *const names[24] = {
      "m1setvel", "m2setvel", "m3setvel", "m4setvel", "m5setvel", "m6setvel",
      "m7setvel", "m8setvel", "m1vel",    "m2vel",    "m3vel",    "m4vel",
      "m5vel",    "m6vel",    "m7vel",    "m8vel",    "m1cur",    "m2cur",
      "m3cur",    "m4cur",    "m5cur",    "m6cur",    "m7cur",    "m8cur"};
  static double t[RUN_ROWS], values[24 * RUN_ROWS];
  for (size_t i = 0; i < RUN_ROWS; ++i) {
    t[i] = 0.03 * (double)i;
    for (size_t j = 0; j < 8; ++j) {
      values[j * RUN_ROWS + i] = ((size_t)t[i] + j) % 2 ? 100.0 : -100.0;
    }
  }
  double kp = 0.0;
  (void)kiwi_params_get(ctx->params, "kp_speed", &kp, NULL);
  ctx->speed = malloc(2 * 8 * RUN_ROWS * sizeof(double));
  int status = ctx->speed != NULL ? KIWI_OK : KIWI_ENOMEM;
  if (status == KIWI_OK && kp == 0.0) {
    status = kiwi_params_set(ctx->params, "kp_speed", 0.05, NULL);
  }
  return status == KIWI_OK ? kiwi_measurement_create(&ctx->run, RUN_ROWS, 24, t,
                                                     values, names, NULL, NULL)
                           : status;
}

int main(int argc, char **argv) {
  context ctx = {
      argc > 1 ? argv[1] : "params/ethon.csv", NULL, 0, NULL, 0.0, NULL, NULL};
  FILE *file = fopen(ctx.path, "rb");
  if (file == NULL) {
    fprintf(stderr,
            "bench_model: cannot open %s (run from the source tree "
            "or give the file)\n",
            ctx.path);
    return 2;
  }
  ctx.text = malloc(KIWI_PARAMS_MAX_FILE_SIZE);
  ctx.length =
      ctx.text ? fread(ctx.text, 1, KIWI_PARAMS_MAX_FILE_SIZE, file) : 0;
  fclose(file);
  kiwi_error err = KIWI_ERROR_INIT;
  if (ctx.text == NULL || kiwi_params_load(&ctx.params, ctx.path, &err)) {
    fprintf(stderr, "bench_model: %s\n", err.message);
    return 2;
  }
  printf("libkiwidrive %s, %s\n", kiwi_version_string(), ctx.path);
  printf("%-34s %12s\n", "task", "median");
  printf("%-34s %9.3f us\n", "parse parameter text (memory)",
         1e6 * kiwi_bench_seconds(parse_text, &ctx, 2000));
  printf("%-34s %9.3f us\n", "load parameter file (disk)",
         1e6 * kiwi_bench_seconds(load_file, &ctx, 500));
  size_t wheels = kiwi_layout_wheel_count(ctx.params);
  double is_layout = 0.0;
  (void)kiwi_params_get(ctx.params, "wheels", &is_layout, NULL);
  printf("%-34s %9.3f us  (%zu states)\n", "build the model",
         1e6 * kiwi_bench_seconds(build_model, &ctx, 20000), 6 + wheels);
  if (is_layout == 0.0) {
    printf("%-34s %9.3f ns\n", "wheel speeds -> body velocity",
           1e9 * kiwi_bench_seconds(wheels_to_body, &ctx, 1000000));
  }
  printf("%-34s %9.3f ns\n", "the same by least squares (layout)",
         1e9 * kiwi_bench_seconds(layout_wheels_to_body, &ctx, 200000));
  if (make_run(&ctx) != KIWI_OK) {
    fprintf(stderr, "bench_model: cannot build the run\n");
    return 2;
  }
  printf("%-34s %9.3f ms  (%zu motors)\n", "measured run, 10 s, speed loop",
         1e3 * kiwi_bench_seconds(measured_run, &ctx, 1), wheels);
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  printf("%-34s %9ld KiB\n", "peak resident memory", usage.ru_maxrss);
  kiwi_params_free(ctx.params);
  kiwi_measurement_free(ctx.run);
  free(ctx.speed);
  free(ctx.text);
  return ctx.sink == 12345.678 ? 3 : 0; /* keep the results alive */
}
