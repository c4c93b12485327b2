/*
 * kiwi_lti: the general state-space container. One allocation holds the
 * four matrices, another the names and units, so copying and freeing are
 * simple and a system never has half its parts.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "kiwi/lti.h"
#include "lti/lti_internal.h"

#define KIWI__LABEL (KIWI_LTI_MAX_NAME + 1u)

struct kiwi_lti {
  size_t n, m, p;
  double ts;         /* s; 0 = continuous */
  double *matrix[4]; /* A, B, C, D, row-major, inside `storage` */
  double *storage;
  char *labels; /* (n + m + p) names, then as many units */
};

static size_t kiwi__rows(size_t n, size_t p, int which) {
  return which == KIWI_LTI_A || which == KIWI_LTI_B ? n : p;
}

static size_t kiwi__cols(size_t n, size_t m, int which) {
  return which == KIWI_LTI_A || which == KIWI_LTI_C ? n : m;
}

static size_t kiwi__signal_offset(const kiwi_lti *sys, kiwi_lti_signal kind) {
  return kind == KIWI_LTI_STATE
             ? 0
             : (kind == KIWI_LTI_INPUT ? sys->n : sys->n + sys->m);
}

static size_t kiwi__signal_count(const kiwi_lti *sys, kiwi_lti_signal kind) {
  return kind == KIWI_LTI_STATE ? sys->n
                                : (kind == KIWI_LTI_INPUT ? sys->m : sys->p);
}

static char *kiwi__label(const kiwi_lti *sys, kiwi_lti_signal kind,
                         size_t index, int unit) {
  size_t total = sys->n + sys->m + sys->p;
  size_t slot = kiwi__signal_offset(sys, kind) + index + (unit ? total : 0);
  return sys->labels + slot * KIWI__LABEL;
}

/* "x1", "u12", ...: written by hand, since snprintf costs more than the
 * rest of a small discretisation */
static void kiwi__default_names(kiwi_lti *sys, int kinds) {
  static const char prefix[3] = {'x', 'u', 'y'};
  for (int kind = 0; kind < kinds; ++kind) { /* states, inputs, outputs */
    size_t count = kiwi__signal_count(sys, (kiwi_lti_signal)kind);
    for (size_t i = 0; i < count; ++i) {
      char *name = kiwi__label(sys, (kiwi_lti_signal)kind, i, 0);
      char digits[24];
      size_t length = 0;
      for (size_t v = i + 1; v > 0; v /= 10) {
        digits[length++] = (char)('0' + v % 10);
      }
      name[0] = prefix[kind];
      for (size_t d = 0; d < length; ++d) {
        name[1 + d] = digits[length - 1 - d];
      }
      name[1 + length] = '\0';
      kiwi__label(sys, (kiwi_lti_signal)kind, i, 1)[0] = '\0';
    }
  }
}

void kiwi__lti_copy_names(kiwi_lti *dst, const kiwi_lti *src,
                          kiwi_lti_signal kind) {
  size_t count = kiwi__signal_count(dst, kind);
  if (count != kiwi__signal_count(src, kind)) {
    return;
  }
  for (int unit = 0; unit < 2; ++unit) {
    memcpy(kiwi__label(dst, kind, 0, unit), kiwi__label(src, kind, 0, unit),
           count * KIWI__LABEL);
  }
}

/* The empty system of the given sizes, matrices unset; names defaulted
 * when `default_names` (else the caller writes every label). */
static int kiwi__lti_alloc(kiwi_lti **out, size_t n, size_t m, size_t p,
                           double ts, int default_names, const char *who,
                           kiwi_error *err) {
  kiwi_lti *sys = calloc(1, sizeof *sys);
  size_t count = n * n + n * m + p * n + p * m;
  size_t labels = 2 * (n + m + p) * KIWI__LABEL;
  if (sys != NULL) {
    sys->storage = malloc((count > 0 ? count : 1) * sizeof(double));
    sys->labels = malloc(labels);
  }
  if (sys == NULL || sys->storage == NULL || sys->labels == NULL) {
    kiwi_lti_free(sys);
    return kiwi__fail(err, KIWI_ENOMEM,
                      "%s: cannot allocate a %zu x %zu x %zu system", who, n, m,
                      p);
  }
  sys->n = n;
  sys->m = m;
  sys->p = p;
  sys->ts = ts;
  double *next = sys->storage;
  for (int k = 0; k < 4; ++k) {
    sys->matrix[k] = next;
    next += kiwi__rows(n, p, k) * kiwi__cols(n, m, k);
  }
  if (default_names) {
    kiwi__default_names(sys, 3);
  }
  *out = sys;
  return KIWI_OK;
}

/* kiwi_lti_create, with the names of `from` (inputs, outputs, and the
 * states when keep_states) when it is not NULL. */
static int kiwi__lti_make(kiwi_lti **out, size_t n, size_t m, size_t p,
                          double ts, const double *A, const double *B,
                          const double *C, const double *D,
                          const kiwi_lti *from, int keep_states,
                          const char *who, kiwi_error *err) {
  KIWI__BEGIN_CREATE(out, who, err);
  const size_t dims[3] = {n, m, p};
  const char *dim_names[3] = {"n (states)", "m (inputs)", "p (outputs)"};
  for (int k = 0; k < 3; ++k) {
    size_t least = k == 0 ? 0 : 1; /* n = 0: a static gain y = D u */
    if (dims[k] < least || dims[k] > KIWI_LTI_MAX_DIM) {
      return kiwi__fail(err, KIWI_EARG, "%s: %s = %zu: must be %zu to %u", who,
                        dim_names[k], dims[k], least, KIWI_LTI_MAX_DIM);
    }
  }
  if (!isfinite(ts) || ts < 0.0 || (ts > 0.0 && ts < KIWI_LTI_MIN_TS)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: ts = %g: the sampling time must be 0 (continuous) "
                      "or a finite number of seconds >= %g",
                      who, ts, KIWI_LTI_MIN_TS);
  }
  const double *given[4] = {A, B, C, D};
  static const char names[4] = {'A', 'B', 'C', 'D'};
  for (int k = 0; k < 4; ++k) {
    size_t rows = kiwi__rows(n, p, k), cols = kiwi__cols(n, m, k);
    if (given[k] == NULL) {
      if (k == KIWI_LTI_D || rows * cols == 0) {
        continue;
      }
      return kiwi__fail(err, KIWI_EARG, "%s: %c is NULL", who, names[k]);
    }
    /* one pass that vectorises (an OR of comparisons, no early exit),
     * then the entry named only when there is one */
    int bad = 0;
    for (size_t i = 0; i < rows * cols; ++i) {
      bad |= !(fabs(given[k][i]) <= DBL_MAX);
    }
    for (size_t i = 0; bad && i < rows * cols; ++i) {
      if (!isfinite(given[k][i])) {
        return kiwi__fail(err, KIWI_EARG, "%s: %c(%zu,%zu) is not finite (%g)",
                          who, names[k], i / cols + 1, i % cols + 1,
                          given[k][i]);
      }
    }
  }
  kiwi_lti *sys = NULL;
  int status = kiwi__lti_alloc(&sys, n, m, p, ts, from == NULL, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  if (from != NULL) { /* states defaulted unless kept, the rest copied */
    kiwi__default_names(sys, keep_states ? 0 : 1);
    for (int kind = keep_states ? 0 : 1; kind < 3; ++kind) {
      kiwi__lti_copy_names(sys, from, (kiwi_lti_signal)kind);
    }
  }
  for (int k = 0; k < 4; ++k) {
    size_t count = kiwi__rows(n, p, k) * kiwi__cols(n, m, k);
    if (given[k] != NULL && count > 0) {
      memcpy(sys->matrix[k], given[k], count * sizeof(double));
    } else {
      for (size_t i = 0; i < count; ++i) {
        sys->matrix[k][i] = 0.0;
      }
    }
  }
  *out = sys;
  return KIWI_OK;
}

int kiwi_lti_create(kiwi_lti **out, size_t n, size_t m, size_t p, double ts,
                    const double *A, const double *B, const double *C,
                    const double *D, kiwi_error *err) {
  return kiwi__lti_make(out, n, m, p, ts, A, B, C, D, NULL, 0,
                        "kiwi_lti_create", err);
}

int kiwi__lti_create_like(kiwi_lti **out, const kiwi_lti *from, size_t n,
                          double ts, const double *A, const double *B,
                          const double *C, const double *D, int keep_states,
                          const char *who, kiwi_error *err) {
  return kiwi__lti_make(out, n, from->m, from->p, ts, A, B, C, D, from,
                        keep_states, who, err);
}

int kiwi_lti_copy(kiwi_lti **out, const kiwi_lti *src, kiwi_error *err) {
  KIWI__BEGIN_CREATE(out, "kiwi_lti_copy", err);
  KIWI__REQUIRE(src, "kiwi_lti_copy", err);
  kiwi_lti *sys = NULL;
  int status = kiwi__lti_alloc(&sys, src->n, src->m, src->p, src->ts, 0,
                               "kiwi_lti_copy", err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = src->n, m = src->m, p = src->p;
  memcpy(sys->storage, src->storage,
         (n * n + n * m + p * n + p * m) * sizeof(double));
  memcpy(sys->labels, src->labels, 2 * (n + m + p) * KIWI__LABEL);
  *out = sys;
  return KIWI_OK;
}

void kiwi_lti_free(kiwi_lti *sys) {
  if (sys != NULL) {
    free(sys->storage);
    free(sys->labels);
    free(sys);
  }
}

size_t kiwi_lti_state_count(const kiwi_lti *sys) { return sys ? sys->n : 0; }
size_t kiwi_lti_input_count(const kiwi_lti *sys) { return sys ? sys->m : 0; }
size_t kiwi_lti_output_count(const kiwi_lti *sys) { return sys ? sys->p : 0; }
double kiwi_lti_ts(const kiwi_lti *sys) { return sys ? sys->ts : 0.0; }

static int kiwi__valid_matrix(kiwi_lti_matrix which) {
  return which >= KIWI_LTI_A && which <= KIWI_LTI_D;
}

size_t kiwi_lti_rows(const kiwi_lti *sys, kiwi_lti_matrix which) {
  return sys && kiwi__valid_matrix(which)
             ? kiwi__rows(sys->n, sys->p, (int)which)
             : 0;
}

size_t kiwi_lti_cols(const kiwi_lti *sys, kiwi_lti_matrix which) {
  return sys && kiwi__valid_matrix(which)
             ? kiwi__cols(sys->n, sys->m, (int)which)
             : 0;
}

const double *kiwi_lti_data(const kiwi_lti *sys, kiwi_lti_matrix which) {
  return sys && kiwi__valid_matrix(which) ? sys->matrix[which] : NULL;
}

int kiwi_lti_get(const kiwi_lti *sys, kiwi_lti_matrix which, double *dst,
                 size_t capacity, kiwi_error *err) {
  const char *who = "kiwi_lti_get";
  KIWI__REQUIRE(sys, who, err);
  if (!kiwi__valid_matrix(which)) {
    return kiwi__fail(err, KIWI_EARG, "%s: which = %d is not a matrix", who,
                      (int)which);
  }
  size_t count = kiwi_lti_rows(sys, which) * kiwi_lti_cols(sys, which);
  if (KIWI__IS_SIZE_QUERY(dst, capacity)) {
    return kiwi__size_answer(count, 0, who, err);
  }
  int checked =
      kiwi__check_buffer(dst, capacity, count, "dst", "doubles", who, err);
  if (checked != KIWI_OK) {
    return checked;
  }
  memcpy(dst, sys->matrix[which], count * sizeof(double));
  return KIWI_OK;
}

static int kiwi__valid_signal(const kiwi_lti *sys, kiwi_lti_signal kind,
                              size_t index) {
  return sys != NULL && kind >= KIWI_LTI_STATE && kind <= KIWI_LTI_OUTPUT &&
         index < kiwi__signal_count(sys, kind);
}

const char *kiwi_lti_name(const kiwi_lti *sys, kiwi_lti_signal kind,
                          size_t index) {
  return kiwi__valid_signal(sys, kind, index) ? kiwi__label(sys, kind, index, 0)
                                              : NULL;
}

const char *kiwi_lti_unit(const kiwi_lti *sys, kiwi_lti_signal kind,
                          size_t index) {
  return kiwi__valid_signal(sys, kind, index) ? kiwi__label(sys, kind, index, 1)
                                              : NULL;
}

int kiwi_lti_index(const kiwi_lti *sys, kiwi_lti_signal kind, const char *name,
                   size_t *index, kiwi_error *err) {
  const char *who = "kiwi_lti_index";
  static const char *const kinds[3] = {"state", "input", "output"};
  if (sys == NULL || name == NULL || index == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      sys == NULL ? "sys" : (name == NULL ? "name" : "index"));
  }
  if ((unsigned)kind > (unsigned)KIWI_LTI_OUTPUT) {
    return kiwi__fail(err, KIWI_EARG, "%s: kind = %d is not a signal kind", who,
                      (int)kind);
  }
  size_t count = kiwi__signal_count(sys, kind);
  for (size_t k = 0; k < count; ++k) {
    if (strcmp(kiwi__label(sys, kind, k, 0), name) == 0) {
      *index = k;
      return KIWI_OK;
    }
  }
  char quoted[96];
  return kiwi__fail(
      err, KIWI_EARG, "%s: no %s is named \"%s\" (of %zu)", who, kinds[kind],
      kiwi__quote(quoted, sizeof quoted, name, strlen(name)), count);
}

/* 1 if every byte of text is allowed: printable ASCII, none of `banned`. */
static int kiwi__clean(const char *text, const char *banned) {
  for (const char *c = text; *c != '\0'; ++c) {
    if (*c < 0x20 || *c > 0x7e || strchr(banned, *c) != NULL) {
      return 0;
    }
  }
  return 1;
}

int kiwi_lti_set_name(kiwi_lti *sys, kiwi_lti_signal kind, size_t index,
                      const char *name, const char *unit, kiwi_error *err) {
  const char *who = "kiwi_lti_set_name";
  if (sys == NULL || name == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      sys == NULL ? "sys" : "name");
  }
  if (!kiwi__valid_signal(sys, kind, index)) {
    return kiwi__fail(err, KIWI_EARG, "%s: no signal %zu of kind %d", who,
                      index, (int)kind);
  }
  if (unit == NULL) {
    unit = "";
  }
  size_t name_length = strlen(name), unit_length = strlen(unit);
  if (name_length == 0 || name_length > KIWI_LTI_MAX_NAME ||
      !kiwi__clean(name, " ,\"'\\")) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: name must be 1 to %u printable ASCII characters "
                      "without spaces, commas, quotes or backslashes",
                      who, KIWI_LTI_MAX_NAME);
  }
  if (unit_length > KIWI_LTI_MAX_NAME || !kiwi__clean(unit, ",\"'\\")) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: unit must be at most %u printable ASCII characters "
                      "without commas, quotes or backslashes",
                      who, KIWI_LTI_MAX_NAME);
  }
  memcpy(kiwi__label(sys, kind, index, 0), name, name_length + 1);
  memcpy(kiwi__label(sys, kind, index, 1), unit, unit_length + 1);
  return KIWI_OK;
}
