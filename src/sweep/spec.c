/*
 * A sweep's specification (kiwi/sweep.h, docs/sweeps.md) read from JSON:
 * every key checked, every problem said with the line it is on.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "base/file_read.h"
#include "base/json.h"
#include "sweep/metrics.h"
#include "sweep/sweep_internal.h"

#define KIWI__SWEEP_MAX_FILE (1u << 20)
#define KIWI__SWEEP_MAX_SEED 9007199254740991.0 /* 2^53 - 1: exact */

/* The parse's context: the origin for messages. */
typedef struct kiwi__spec_reader {
  const char *origin;
  kiwi_error *err;
} kiwi__spec_reader;

static int kiwi__spec_fail(const kiwi__spec_reader *r, const kiwi__json *at,
                           const char *key, const char *what) {
  return kiwi__fail(r->err, KIWI_EPARSE, "%s:%zu: %s: %s", r->origin,
                    at != NULL ? at->line : (size_t)1, key, what);
}

static int kiwi__is_key(const kiwi__json *key, const char *name) {
  return key->length == strlen(name) &&
         memcmp(key->text, name, key->length) == 0;
}

/* A whole number in [lo, hi] into *value. */
static int kiwi__spec_whole(const kiwi__spec_reader *r, const kiwi__json *v,
                            const char *key, double lo, double hi,
                            double *value) {
  if (v->type != KIWI__JSON_NUMBER || v->number != floor(v->number) ||
      v->number < lo || v->number > hi) {
    char what[96];
    snprintf(what, sizeof what, "a whole number from %.17g to %.17g", lo, hi);
    return kiwi__spec_fail(r, v, key, what);
  }
  *value = v->number;
  return KIWI_OK;
}

int kiwi__sweep_add_column(kiwi_sweep *s, const char *name, size_t length,
                           kiwi_error *err) {
  if (length == 0 || length >= KIWI__SWEEP_NAME) {
    return kiwi__fail(err, KIWI_EARG, "sweep: a column name of 1 to %d bytes",
                      KIWI__SWEEP_NAME - 1);
  }
  for (size_t k = 0; k < s->column_count; ++k) { /* one name, one column */
    if (strlen(s->columns[k]) == length &&
        memcmp(s->columns[k], name, length) == 0) {
      return kiwi__fail(err, KIWI_EARG,
                        "sweep: a column named '%.*s' exists already (column "
                        "%zu): every column of the file needs its own name",
                        (int)length, name, k + 3);
    }
  }
  if (s->column_count == s->column_room) {
    size_t room = s->column_room ? 2 * s->column_room : 32;
    void *grown = realloc(s->columns, room * sizeof *s->columns);
    if (grown == NULL) {
      return kiwi__fail(err, KIWI_ENOMEM, "sweep: out of memory");
    }
    s->columns = grown;
    s->column_room = room;
  }
  memcpy(s->columns[s->column_count], name, length);
  s->columns[s->column_count++][length] = '\0';
  return KIWI_OK;
}

/* The value of parameter `name` in the base, if the base uses it: 0, or -1
 * for a name that is not one of its parameters. */
static int kiwi__spec_base_value(const kiwi_params *base, const char *name,
                                 double *value) {
  size_t index = 0;
  while (index < kiwi_params_name_count() &&
         strcmp(kiwi_params_name(index), name) != 0) {
    ++index;
  }
  return kiwi_params_get(base, name, value, NULL) == KIWI_OK &&
                 kiwi_params_applies(base, index)
             ? 0
             : -1;
}

/* One member of "vary": NAME: {"uniform": [a, b]} and the like. */
static int kiwi__spec_vary(const kiwi__spec_reader *r, kiwi_sweep *s,
                           const kiwi__json *key, const kiwi__json *v) {
  char name[32];
  if (key->length == 0 || key->length >= sizeof name) {
    return kiwi__spec_fail(r, key, "vary", "a parameter name of 1 to 31 bytes");
  }
  memcpy(name, key->text, key->length);
  name[key->length] = '\0';
  char where[48];
  snprintf(where, sizeof where, "vary.%s", name);
  double base = 0.0;
  if (kiwi__spec_base_value(s->base, name, &base) != 0) {
    return kiwi__spec_fail(r, key, where,
                           "not a parameter of this robot (kiwi params "
                           "lists them)");
  }
  /* a name varied twice is a key twice: the JSON reader refuses it */
  if (s->vary_count == KIWI_SWEEP_MAX_VARY) {
    return kiwi__spec_fail(r, key, where, "more than 64 parameters varied");
  }
  if (v->type != KIWI__JSON_OBJECT || v->count != 1) {
    return kiwi__spec_fail(
        r, v, where,
        "one of {\"uniform\": [a, b]}, {\"normal\": [mean, "
        "deviation]}, {\"normal_rel\": d}, {\"grid\": [..]}");
  }
  kiwi__vary *d = &s->vary[s->vary_count];
  memset(d, 0, sizeof *d);
  memcpy(d->name, name, key->length + 1);
  d->base = base;
  const kiwi__json *kind = &v->keys[0], *arg = &v->items[0];
  int pair =
      arg->type == KIWI__JSON_ARRAY && arg->count == 2 && arg->numbers != NULL;
  if (kiwi__is_key(kind, "uniform")) {
    if (!pair || !(arg->numbers[0] <= arg->numbers[1])) {
      return kiwi__spec_fail(r, arg, where,
                             "uniform needs [low, high], low <= high");
    }
    d->draw = KIWI__DRAW_UNIFORM;
  } else if (kiwi__is_key(kind, "normal")) {
    if (!pair || !(arg->numbers[1] >= 0.0)) {
      return kiwi__spec_fail(r, arg, where,
                             "normal needs [mean, deviation], deviation >= 0");
    }
    d->draw = KIWI__DRAW_NORMAL;
  } else if (kiwi__is_key(kind, "normal_rel")) {
    if (arg->type != KIWI__JSON_NUMBER || !(arg->number >= 0.0)) {
      return kiwi__spec_fail(r, arg, where,
                             "normal_rel needs a relative deviation >= 0");
    }
    d->draw = KIWI__DRAW_NORMAL_REL;
    d->a = arg->number;
  } else if (kiwi__is_key(kind, "grid")) {
    if (arg->type != KIWI__JSON_ARRAY || arg->count == 0 ||
        arg->numbers == NULL) {
      return kiwi__spec_fail(r, arg, where, "grid needs a list of numbers");
    }
    d->draw = KIWI__DRAW_GRID;
    d->count = arg->count;
    d->values = malloc(arg->count * sizeof(double));
    if (d->values == NULL) {
      return kiwi__fail(r->err, KIWI_ENOMEM, "sweep: out of memory");
    }
    memcpy(d->values, arg->numbers, arg->count * sizeof(double));
  } else {
    return kiwi__spec_fail(r, kind, where,
                           "the distributions are uniform, normal, "
                           "normal_rel and grid");
  }
  if (pair) {
    d->a = arg->numbers[0];
    d->b = arg->numbers[1];
  }
  ++s->vary_count;
  return kiwi__sweep_add_column(s, name, key->length, r->err);
}

static int kiwi__spec_metrics(const kiwi__spec_reader *r, kiwi_sweep *s,
                              const kiwi__json *v) {
  if (v->type != KIWI__JSON_ARRAY || (v->count > 0 && v->items == NULL)) {
    return kiwi__spec_fail(r, v, "metrics",
                           "a list of names: poles, dc_gain, step, "
                           "validate, margin");
  }
  for (size_t k = 0; k < v->count; ++k) {
    const kiwi__json *m = &v->items[k];
    unsigned bit = m->type == KIWI__JSON_STRING
                       ? kiwi__metric_bit(m->text, m->length)
                       : 0u;
    if (bit == 0) {
      return kiwi__spec_fail(r, m, "metrics",
                             "the metrics are poles, dc_gain, step, "
                             "validate and margin");
    }
    if (s->metrics & bit) {
      return kiwi__spec_fail(r, m, "metrics", "a metric named twice");
    }
    s->metrics |= bit;
  }
  return KIWI_OK;
}

/* Grid strides (the last grid fastest), the counts and the columns. */
static int kiwi__spec_finish(const kiwi__spec_reader *r, kiwi_sweep *s,
                             const kiwi__json *root) {
  uint64_t points = 1;
  for (size_t k = s->vary_count; k-- > 0;) {
    kiwi__vary *d = &s->vary[k];
    if (d->draw != KIWI__DRAW_GRID) {
      continue;
    }
    d->stride = points;
    if ((double)points * (double)d->count > KIWI_SWEEP_MAX_GRID) {
      return kiwi__spec_fail(r, root, "vary", "more than 10^6 grid points");
    }
    points *= d->count;
  }
  s->points = points;
  if ((double)points * (double)s->draws > KIWI_SWEEP_MAX_SAMPLES) {
    return kiwi__spec_fail(r, root, "samples",
                           "more than 10^9 samples (grid points x samples)");
  }
  s->total = points * s->draws;
  for (unsigned bit = 1; bit < (1u << KIWI__METRIC_COUNT); bit <<= 1) {
    const char *const *names = NULL;
    size_t count = (s->metrics & bit) ? kiwi__metric_columns(bit, &names) : 0;
    for (size_t k = 0; k < count; ++k) {
      int status =
          kiwi__sweep_add_column(s, names[k], strlen(names[k]), r->err);
      if (status != KIWI_OK) {
        return status;
      }
    }
    s->builtin_columns += count;
  }
  return KIWI_OK;
}

/* "data": the measured run of the validate metric, in the Robotino 2 logs'
 * layout when its first line holds a ';', else a CSV with a header row. */
static int kiwi__spec_data(const kiwi__spec_reader *r, kiwi_sweep *s,
                           const kiwi__json *root) {
  const kiwi__json *data = kiwi__json_member(root, "data");
  int wanted = (s->metrics & KIWI__METRIC_VALIDATE) != 0;
  if (data == NULL) {
    return wanted ? kiwi__spec_fail(r, root, "metrics",
                                    "validate needs \"data\": a measured run")
                  : KIWI_OK;
  }
  if (!wanted) {
    return kiwi__spec_fail(r, data, "data",
                           "only the validate metric reads a measured run");
  }
  if (data->type != KIWI__JSON_STRING || data->length == 0 ||
      data->length > 4095) {
    return kiwi__spec_fail(r, data, "data", "a file name of 1 to 4095 bytes");
  }
  char path[4096];
  memcpy(path, data->text, data->length);
  path[data->length] = '\0';
  char *text = NULL;
  size_t length = 0;
  int status = kiwi__read_file(path, KIWI_MEASUREMENT_MAX_BYTES, "measured run",
                               &text, &length, r->err);
  if (status == KIWI_OK) {
    const char *end = memchr(text, '\n', length); /* not NUL-terminated */
    size_t line = end != NULL ? (size_t)(end - text) : length;
    kiwi_measurement_format robotino = KIWI_MEASUREMENT_FORMAT_ROBOTINO2;
    int semicolon = memchr(text, ';', line) != NULL;
    status = kiwi_measurement_parse(&s->data, text, length, path,
                                    semicolon ? &robotino : NULL, r->err);
  }
  free(text);
  return status;
}

static int kiwi__spec_read(kiwi_sweep *s, const kiwi__json *root,
                           const kiwi__spec_reader *r) {
  if (root->type != KIWI__JSON_OBJECT) {
    return kiwi__spec_fail(r, root, "sweep", "a JSON object");
  }
  const kiwi__json *params = kiwi__json_member(root, "params");
  int status = KIWI_OK;
  if (params == NULL) {
    status = kiwi_params_create_ethon(&s->base, r->err);
  } else if (params->type != KIWI__JSON_STRING || params->length == 0 ||
             params->length > 4095) {
    return kiwi__spec_fail(r, params, "params",
                           "a file name of 1 to 4095 bytes");
  } else {
    char path[4096];
    memcpy(path, params->text, params->length);
    path[params->length] = '\0';
    status = kiwi_params_load(&s->base, path, r->err);
  }
  s->draws = 1;
  for (size_t k = 0; status == KIWI_OK && k < root->count; ++k) {
    const kiwi__json *key = &root->keys[k], *v = &root->items[k];
    double number = 0.0;
    if (kiwi__is_key(key, "params") || kiwi__is_key(key, "data")) {
      continue;
    } else if (kiwi__is_key(key, "samples")) {
      status =
          kiwi__spec_whole(r, v, "samples", 1, KIWI_SWEEP_MAX_SAMPLES, &number);
      s->draws = (uint64_t)number;
    } else if (kiwi__is_key(key, "seed")) {
      status = kiwi__spec_whole(r, v, "seed", 0, KIWI__SWEEP_MAX_SEED, &number);
      s->seed = (uint64_t)number;
    } else if (kiwi__is_key(key, "vary")) {
      if (v->type != KIWI__JSON_OBJECT) {
        return kiwi__spec_fail(r, v, "vary", "an object: NAME: distribution");
      }
      for (size_t j = 0; status == KIWI_OK && j < v->count; ++j) {
        status = kiwi__spec_vary(r, s, &v->keys[j], &v->items[j]);
      }
    } else if (kiwi__is_key(key, "metrics")) {
      status = kiwi__spec_metrics(r, s, v);
    } else {
      return kiwi__spec_fail(r, key, "sweep",
                             "unknown key (the keys are params, samples, "
                             "seed, vary, metrics, data)");
    }
  }
  if (status == KIWI_OK) {
    status = kiwi__spec_data(r, s, root);
  }
  return status == KIWI_OK ? kiwi__spec_finish(r, s, root) : status;
}

int kiwi_sweep_parse(kiwi_sweep **out, const char *text, size_t length,
                     const char *origin, kiwi_error *err) {
  const char *who = "kiwi_sweep_parse";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(text, who, err);
  kiwi__spec_reader r = {origin != NULL ? origin : "sweep", err};
  kiwi__json *root = NULL;
  int status = kiwi__json_parse(text, length, r.origin, 1u << 20, &root, err);
  kiwi_sweep *s = status == KIWI_OK ? calloc(1, sizeof *s) : NULL;
  if (status == KIWI_OK && s == NULL) {
    status = kiwi__fail(err, KIWI_ENOMEM, "%s: out of memory", who);
  }
  if (status == KIWI_OK) {
    status = kiwi__spec_read(s, root, &r);
  }
  kiwi__json_free(root);
  if (status != KIWI_OK) {
    kiwi_sweep_free(s);
    return status;
  }
  *out = s;
  return KIWI_OK;
}

static int kiwi__sweep_parse_file(void *out, const char *text, size_t length,
                                  const char *source, kiwi_error *err) {
  return kiwi_sweep_parse(out, text, length, source, err);
}

int kiwi_sweep_load(kiwi_sweep **out, const char *path, kiwi_error *err) {
  KIWI__BEGIN_CREATE(out, "kiwi_sweep_load", err);
  return kiwi__load_file(out, path, KIWI__SWEEP_MAX_FILE, "sweep specification",
                         kiwi__sweep_parse_file, "kiwi_sweep_load", err);
}

void kiwi_sweep_free(kiwi_sweep *sweep) {
  if (sweep == NULL) {
    return;
  }
  for (size_t k = 0; k < sweep->vary_count; ++k) {
    free(sweep->vary[k].values);
  }
  kiwi_params_free(sweep->base);
  kiwi_measurement_free(sweep->data);
  free(sweep->columns);
  free(sweep);
}

int kiwi_sweep_add_metric(kiwi_sweep *sweep, const char *const *names,
                          size_t count, kiwi_sweep_metric_fn metric, void *user,
                          kiwi_error *err) {
  const char *who = "kiwi_sweep_add_metric";
  KIWI__REQUIRE(sweep, who, err);
  KIWI__REQUIRE(names, who, err);
  KIWI__REQUIRE(metric, who, err);
  if (count == 0 || count > 64 || sweep->user_count == KIWI__SWEEP_MAX_USER) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: count %zu: 1 to 64 columns, and at most %d metrics",
                      who, count, KIWI__SWEEP_MAX_USER);
  }
  size_t before = sweep->column_count;
  for (size_t k = 0; k < count; ++k) {
    size_t length = names[k] != NULL ? strlen(names[k]) : 0;
    int ok = length > 0 && length < KIWI__SWEEP_NAME;
    for (size_t c = 0; ok && c < length; ++c) {
      char ch = names[k][c];
      ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
           (ch >= '0' && ch <= '9') || ch == '_' || ch == '.';
    }
    int status = ok ? kiwi__sweep_add_column(sweep, names[k], length, err)
                    : kiwi__fail(err, KIWI_EARG,
                                 "%s: names[%zu]: 1 to 63 characters of "
                                 "[A-Za-z0-9_.]",
                                 who, k);
    if (status != KIWI_OK) {
      sweep->column_count = before;
      return status;
    }
  }
  sweep->user[sweep->user_count++] = (kiwi__user_metric){metric, user, count};
  return KIWI_OK;
}

uint64_t kiwi_sweep_sample_count(const kiwi_sweep *sweep) {
  return sweep != NULL ? sweep->total : 0;
}

size_t kiwi_sweep_column_count(const kiwi_sweep *sweep) {
  return sweep != NULL ? sweep->column_count : 0;
}

size_t kiwi_sweep_varied_count(const kiwi_sweep *sweep) {
  return sweep != NULL ? sweep->vary_count : 0;
}

const char *kiwi_sweep_column_name(const kiwi_sweep *sweep, size_t k) {
  return sweep != NULL && k < sweep->column_count ? sweep->columns[k] : NULL;
}
