/*
 * Which parameters a set uses: the paper's Kiwi (no `wheels`: l, beta, r
 * and three motors) or a general layout (`wheels` = N: each wheel's
 * contact point, driving direction, roller angle, radius, gear and motor;
 * docs/model.md section 9). A layout file may give a motor value once,
 * unindexed (`L`), for every wheel that has none of its own (`L_i`); the
 * reader copies it to those wheels, so that the model reads one value per
 * wheel.
 */
#include <stdio.h>
#include <string.h>

#include "base/error.h"
#include "base/quote.h"
#include "params/params_internal.h"

/* The per-wheel blocks: first index and entries. */
typedef struct kiwi__block {
  int first, count;
  int all; /* the unindexed default's index, or -1 */
} kiwi__block;

static const kiwi__block kiwi__blocks[] = {
    {KIWI__P_IND1, KIWI__WHEELS_MAX, KIWI__P_L_ALL},
    {KIWI__P_RES1, KIWI__WHEELS_MAX, KIWI__P_R_ALL},
    {KIWI__P_KT1, KIWI__WHEELS_MAX, KIWI__P_KT_ALL},
    {KIWI__P_KE1, KIWI__WHEELS_MAX, KIWI__P_KE_ALL},
    {KIWI__P_THETA1, KIWI__WHEELS_MAX, KIWI__P_THETA_ALL},
    {KIWI__P_DAMP1, KIWI__WHEELS_MAX, KIWI__P_B_ALL},
    {KIWI__P_X1, KIWI__WHEELS_MAX, -1},
    {KIWI__P_Y1, KIWI__WHEELS_MAX, -1},
    {KIWI__P_DRIVE1, KIWI__WHEELS_MAX, -1},
    {KIWI__P_GAMMA1, KIWI__WHEELS_MAX, -1},
    {KIWI__P_R1, KIWI__WHEELS_MAX, KIWI__P_RADIUS},
    {KIWI__P_GEAR1, KIWI__WHEELS_MAX, -1},
    {KIWI__P_TC1, KIWI__WHEELS_MAX, -1},
    {KIWI__P_TS1, KIWI__WHEELS_MAX, -1}};
#define KIWI__BLOCKS (sizeof kiwi__blocks / sizeof kiwi__blocks[0])

/* The wheel (1-based) of a per-wheel parameter, its block in *block; 0 for
 * a parameter of the whole robot. */
static int kiwi__wheel_of(int index, const kiwi__block **block) {
  for (size_t b = 0; b < KIWI__BLOCKS; ++b) {
    const kiwi__block *k = &kiwi__blocks[b];
    if (index >= k->first && index < k->first + k->count) {
      if (block != NULL) {
        *block = k;
      }
      return index - k->first + 1;
    }
  }
  return 0;
}

/* A parameter only a general layout has (its geometry, wheels 4-8, the
 * unindexed motor values). */
static int kiwi__layout_only(int index) {
  const kiwi__block *block = NULL;
  int wheel = kiwi__wheel_of(index, &block);
  if (wheel > 3) {
    return 1;
  }
  if (index >= KIWI__P_WHEELS && index != KIWI__P_LIFTED) {
    return 1; /* wheels, x_i .. gear_i, L .. B (lifted, after them, is
                 every robot's) */
  }
  return 0;
}

int kiwi__params_wheels(const kiwi_params *params) {
  return (int)params->value[KIWI__P_WHEELS];
}

int kiwi_params_applies(const kiwi_params *params, size_t index) {
  if (params == NULL || index >= KIWI__P_COUNT) {
    return 0;
  }
  int i = (int)index, wheels = kiwi__params_wheels(params);
  if (wheels == 0) {
    return !kiwi__layout_only(i);
  }
  const kiwi__block *block = NULL;
  int wheel = kiwi__wheel_of(i, &block);
  if (wheel > 0) {
    return wheel <= wheels;
  }
  return i != KIWI__P_L && i != KIWI__P_BETA && i != KIWI__P_RADIUS &&
         !(i >= KIWI__P_L_ALL && i <= KIWI__P_B_ALL);
}

/* A Kiwi file with a layout parameter in it: refused, naming the line. */
static int kiwi__refuse_in_kiwi(const size_t *given_on, const char *source,
                                kiwi_error *err) {
  for (int i = 0; i < KIWI__P_COUNT; ++i) {
    if (given_on[i] != 0 && kiwi__layout_only(i)) {
      return kiwi__fail(err, KIWI_EPARAM,
                        "%s:%zu: %s: a parameter of the general layouts; "
                        "give `wheels` (3 to 8) to describe one, or leave "
                        "it out for the paper's Kiwi (l, beta)",
                        source, given_on[i], kiwi__param_table[i].name);
    }
  }
  return KIWI_OK;
}

/* A layout file: nothing beyond its wheels, nothing of the Kiwi's own
 * geometry, and the unindexed values copied to the wheels without one. */
static int kiwi__spread_defaults(kiwi_params *params, const size_t *given_on,
                                 const char *source, kiwi_error *err) {
  int wheels = kiwi__params_wheels(params);
  for (int i = 0; i < KIWI__P_COUNT; ++i) {
    const kiwi__block *block = NULL;
    int wheel = kiwi__wheel_of(i, &block);
    if (given_on[i] != 0 &&
        (wheel > wheels || i == KIWI__P_L || i == KIWI__P_BETA)) {
      return kiwi__fail(err, KIWI_EPARAM,
                        "%s:%zu: %s: not a parameter of this layout "
                        "(wheels = %d%s)",
                        source, given_on[i], kiwi__param_table[i].name, wheels,
                        wheel > wheels ? "" : "; l and beta are the Kiwi's");
    }
    if (wheel > 0 && given_on[i] == 0 && block->all >= 0) {
      params->value[i] = params->value[block->all];
    }
  }
  return KIWI_OK;
}

int kiwi__params_layout_check(const kiwi_params *params, const char *who,
                              kiwi_error *err) {
  int wheels = kiwi__params_wheels(params);
  static const int positive[] = {KIWI__P_R1,  KIWI__P_IND1, KIWI__P_RES1,
                                 KIWI__P_KT1, KIWI__P_KE1,  KIWI__P_THETA1};
  static const char *const fallback[] = {"r", "L", "R", "kt", "ke", "Theta"};
  for (int w = 0; w < wheels; ++w) {
    for (size_t k = 0; k < sizeof positive / sizeof positive[0]; ++k) {
      if (!(params->value[positive[k] + w] > 0.0)) {
        return kiwi__fail(err, KIWI_EPARAM,
                          "%s: wheel %d has no %s: give %s or %s", who, w + 1,
                          kiwi__param_table[positive[k] + w].name,
                          kiwi__param_table[positive[k] + w].name, fallback[k]);
      }
    }
  }
  return KIWI_OK;
}

/* The geometry every wheel of a layout file must give. */
static int kiwi__require_geometry(const kiwi_params *params,
                                  const size_t *given_on, const char *source,
                                  size_t line, kiwi_error *err) {
  static const int needed[] = {KIWI__P_X1, KIWI__P_Y1, KIWI__P_DRIVE1,
                               KIWI__P_DAMP1};
  static const int robot[] = {KIWI__P_MASS, KIWI__P_BODY_R, KIWI__P_N1};
  for (size_t k = 0; k < sizeof robot / sizeof robot[0]; ++k) {
    if (given_on[robot[k]] == 0) {
      return kiwi__fail(err, KIWI_EPARAM,
                        "%s:%zu: %s: required parameter is missing (end of "
                        "file)",
                        source, line, kiwi__param_table[robot[k]].name);
    }
  }
  int wheels = kiwi__params_wheels(params);
  for (int w = 0; w < wheels; ++w) {
    for (size_t k = 0; k < sizeof needed / sizeof needed[0]; ++k) {
      int i = needed[k] + w;
      int defaulted = needed[k] == KIWI__P_DAMP1 && given_on[KIWI__P_B_ALL];
      if (given_on[i] == 0 && !defaulted) {
        return kiwi__fail(err, KIWI_EPARAM,
                          "%s:%zu: %s: required parameter is missing for "
                          "wheel %d of %d (end of file)",
                          source, line, kiwi__param_table[i].name, w + 1,
                          wheels);
      }
    }
  }
  return KIWI_OK;
}

int kiwi__params_layout_finish(kiwi_params *params, const size_t *given_on,
                               const char *source, size_t line,
                               kiwi_error *err) {
  if (kiwi__params_wheels(params) == 0) {
    return kiwi__refuse_in_kiwi(given_on, source, err);
  }
  int status = kiwi__spread_defaults(params, given_on, source, err);
  if (status == KIWI_OK) {
    status = kiwi__require_geometry(params, given_on, source, line, err);
  }
  if (status == KIWI_OK) {
    char who[KIWI__NAME_ROOM + 32];
    (void)snprintf(who, sizeof who, "%s:%zu", source, line);
    status = kiwi__params_layout_check(params, who, err);
  }
  return status;
}

int kiwi__params_need_kiwi(const kiwi_params *params, const char *who,
                           kiwi_error *err) {
  int wheels = kiwi__params_wheels(params);
  if (wheels == 0) {
    return KIWI_OK;
  }
  return kiwi__fail(err, KIWI_EPARAM,
                    "%s: the parameters describe a general layout of %d "
                    "wheels, not the Kiwi of l and beta; this takes the Kiwi "
                    "alone so far (kiwi/layout.h has the kinematics and the "
                    "linear model of any layout)",
                    who, wheels);
}
