/*
 * Benchmark of the core: reading a parameter file, building its model (the
 * Kiwi's 9 states or a layout's 6 + N), and the kinematic conversions of
 * wheel speeds to body velocity (the Kiwi's closed form; any layout's
 * least squares). Prints the median time per call over batches, and the
 * peak resident memory of the process.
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

typedef struct context {
  const char *path;
  char *text;
  size_t length;
  kiwi_params *params;
  double sink;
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

int main(int argc, char **argv) {
  context ctx = {argc > 1 ? argv[1] : "params/ethon.csv", NULL, 0, NULL, 0.0};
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
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  printf("%-34s %9ld KiB\n", "peak resident memory", usage.ru_maxrss);
  kiwi_params_free(ctx.params);
  free(ctx.text);
  return ctx.sink == 12345.678 ? 3 : 0; /* keep the results alive */
}
