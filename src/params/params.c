/*
 * kiwi_params handles: creation, copy, and access by name.
 */
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "params/params_internal.h"

static int kiwi__params_alloc(kiwi_params **out, const char *who,
                              kiwi_error *err) {
  *out = malloc(sizeof **out);
  if (*out == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate a parameter set",
                      who);
  }
  return KIWI_OK;
}

int kiwi_params_create_ethon(kiwi_params **out, kiwi_error *err) {
  KIWI__REQUIRE(out, "kiwi_params_create_ethon", err);
  int status = kiwi__params_alloc(out, "kiwi_params_create_ethon", err);
  if (status == KIWI_OK) {
    for (int i = 0; i < KIWI__P_COUNT; ++i) {
      (*out)->value[i] = kiwi__param_table[i].ethon;
    }
  }
  return status;
}

int kiwi_params_copy(kiwi_params **out, const kiwi_params *src,
                     kiwi_error *err) {
  KIWI__BEGIN_CREATE(out, "kiwi_params_copy", err);
  KIWI__REQUIRE(src, "kiwi_params_copy", err);
  int status = kiwi__params_alloc(out, "kiwi_params_copy", err);
  if (status == KIWI_OK) {
    **out = *src;
  }
  return status;
}

void kiwi_params_free(kiwi_params *params) { free(params); }

/* Index of `name` for the API functions, or a failure recorded in err. */
static int kiwi__params_lookup(const void *params, const char *name,
                               const char *who, kiwi_error *err) {
  KIWI__REQUIRE(params, who, err);
  KIWI__REQUIRE(name, who, err);
  int index = kiwi__param_find(name, strlen(name));
  if (index < 0) {
    char quoted[80];
    return kiwi__fail(err, KIWI_EPARAM, "%s: %s: unknown parameter", who,
                      kiwi__quote(quoted, sizeof quoted, name, strlen(name)));
  }
  return index;
}

int kiwi_params_get(const kiwi_params *params, const char *name, double *value,
                    kiwi_error *err) {
  int index = kiwi__params_lookup(params, name, "kiwi_params_get", err);
  if (index < 0) {
    return index;
  }
  KIWI__REQUIRE(value, "kiwi_params_get", err);
  *value = params->value[index];
  return KIWI_OK;
}

/* Shared by both setters: unit 0 is SI. */
static int kiwi__params_set(kiwi_params *params, const char *name, double value,
                            const char *unit, const char *who,
                            kiwi_error *err) {
  int index = kiwi__params_lookup(params, name, who, err);
  if (index < 0) {
    return index;
  }
  if (index != KIWI__P_WHEELS && !kiwi_params_applies(params, (size_t)index)) {
    return kiwi__fail(err, KIWI_EPARAM,
                      "%s: %s: not a parameter of this robot (%s)", who, name,
                      kiwi__params_wheels(params) == 0
                          ? "the Kiwi of l and beta; set wheels first for a "
                            "general layout"
                          : "a general layout: its wheels' own values, not "
                            "l, beta, r or the unindexed ones");
  }
  int u = 0;
  if (unit != NULL) {
    u = kiwi__param_unit_find((size_t)index, unit, strlen(unit));
    if (u < 0) {
      char quoted[80];
      char accepted[64];
      kiwi__param_unit_list((size_t)index, accepted, sizeof accepted);
      return kiwi__fail(err, KIWI_EPARAM,
                        "%s: %s: unit '%s' not accepted (use %s)", who, name,
                        kiwi__quote(quoted, sizeof quoted, unit, strlen(unit)),
                        accepted);
    }
  }
  char why[200];
  double si = 0.0;
  if (kiwi__param_convert((size_t)index, u, value, &si, why, sizeof why) != 0) {
    return kiwi__fail(err, KIWI_EPARAM, "%s: %s: %s", who, name, why);
  }
  params->value[index] = si;
  return KIWI_OK;
}

int kiwi_params_set(kiwi_params *params, const char *name, double value,
                    kiwi_error *err) {
  return kiwi__params_set(params, name, value, NULL, "kiwi_params_set", err);
}

int kiwi_params_set_with_unit(kiwi_params *params, const char *name,
                              double value, const char *unit, kiwi_error *err) {
  if (unit == NULL) {
    return kiwi__fail(err, KIWI_EARG,
                      "kiwi_params_set_with_unit: unit is NULL");
  }
  return kiwi__params_set(params, name, value, unit,
                          "kiwi_params_set_with_unit", err);
}
