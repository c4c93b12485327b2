/*
 * Private: a sweep's specification, shared by its parser (spec.c) and its
 * runner (sweep.c).
 */
#ifndef KIWI_SRC_SWEEP_INTERNAL_H
#define KIWI_SRC_SWEEP_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "kiwi/measurement.h"
#include "kiwi/sweep.h"

typedef enum kiwi__draw {
  KIWI__DRAW_UNIFORM,    /* a + (b - a) u */
  KIWI__DRAW_NORMAL,     /* a + b z */
  KIWI__DRAW_NORMAL_REL, /* the file's value (1 + a z) */
  KIWI__DRAW_GRID        /* values[g], a factor of the full factorial */
} kiwi__draw;

typedef struct kiwi__vary {
  char name[32];
  kiwi__draw draw;
  double a, b, base; /* base: the file's value (SI) */
  double *values;    /* grid */
  size_t count;      /* grid values */
  uint64_t stride;   /* grid: index = (point / stride) % count */
} kiwi__vary;

#define KIWI__SWEEP_MAX_USER 16
#define KIWI__SWEEP_NAME 64

typedef struct kiwi__user_metric {
  kiwi_sweep_metric_fn fn;
  void *user;
  size_t count;
} kiwi__user_metric;

struct kiwi_sweep {
  kiwi_params *base;
  kiwi_measurement *data;              /* the validate metric's run, or NULL */
  uint64_t draws, seed, points, total; /* total = points x draws */
  size_t vary_count;
  kiwi__vary vary[KIWI_SWEEP_MAX_VARY];
  unsigned metrics; /* KIWI__METRIC_* bits */
  size_t builtin_columns;
  size_t user_count;
  kiwi__user_metric user[KIWI__SWEEP_MAX_USER];
  size_t column_count, column_room;
  char (*columns)[KIWI__SWEEP_NAME];
};

/* Appends a column name (copied; at most KIWI__SWEEP_NAME - 1 bytes). */
int kiwi__sweep_add_column(kiwi_sweep *s, const char *name, size_t length,
                           kiwi_error *err);

#endif /* KIWI_SRC_SWEEP_INTERNAL_H */
