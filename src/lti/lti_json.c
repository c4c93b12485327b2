/*
 * Reading a system from JSON: {"A": [[..]], "B": [[..]], "C": [[..]],
 * "D": [[..]], "ts": T}, the shape `kiwi model --format json` prints. D may
 * be left out (zero), ts too (continuous); "states", "inputs", "outputs"
 * and "state_units", "input_units", "output_units" name the signals when
 * present; other members are ignored, so that outputs with extra members
 * (a discretisation method, say) read back.
 */
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "base/file_read.h"
#include "base/json.h"
#include "kiwi/lti.h"
#include "kiwi/matrix.h"

typedef struct kiwi__matrix {
  size_t rows, cols;
  double *data; /* row-major */
} kiwi__matrix;

/* A matrix as an array of rows. `empty` allows no rows ([]) or rows with
 * no entries ([[], []]): the matrices of a system without states. */
static int kiwi__read_matrix(const kiwi__json *value, const char *name,
                             int empty, const char *source, kiwi__matrix *out,
                             kiwi_error *err) {
  out->data = NULL;
  out->rows = out->cols = 0;
  if (value->type != KIWI__JSON_ARRAY || (value->count == 0 && !empty)) {
    return kiwi__fail(err, KIWI_EPARSE,
                      "%s:%zu: \"%s\": expected a non-empty array of rows "
                      "(got %s)",
                      source, value->line, name,
                      value->type == KIWI__JSON_ARRAY
                          ? "an empty array"
                          : kiwi__json_type_name(value->type));
  }
  size_t rows = value->count, cols = 0;
  if (value->items == NULL && rows > 0) { /* numbers, not rows */
    return kiwi__fail(err, KIWI_EPARSE,
                      "%s:%zu: \"%s\": row 1: expected a non-empty array "
                      "of numbers (got a number)",
                      source, value->line, name);
  }
  for (size_t i = 0; i < rows; ++i) {
    const kiwi__json *row = &value->items[i];
    if (row->type != KIWI__JSON_ARRAY || (row->count == 0 && !empty)) {
      return kiwi__fail(err, KIWI_EPARSE,
                        "%s:%zu: \"%s\": row %zu: expected a non-empty array "
                        "of numbers (got %s)",
                        source, row->line, name, i + 1,
                        row->type == KIWI__JSON_ARRAY
                            ? "an empty array"
                            : kiwi__json_type_name(row->type));
    }
    if (i == 0) {
      cols = row->count;
    } else if (row->count != cols) {
      return kiwi__fail(err, KIWI_EPARSE,
                        "%s:%zu: \"%s\": row %zu has %zu entries, row 1 has "
                        "%zu (ragged matrix)",
                        source, row->line, name, i + 1, row->count, cols);
    }
    if (rows > KIWI_LTI_MAX_DIM || cols > KIWI_LTI_MAX_DIM) {
      return kiwi__fail(err, KIWI_EPARSE,
                        "%s:%zu: \"%s\": %zu x %zu is larger than %u x %u",
                        source, value->line, name, rows, cols, KIWI_LTI_MAX_DIM,
                        KIWI_LTI_MAX_DIM);
    }
  }
  out->data = malloc((rows * cols > 0 ? rows * cols : 1) * sizeof(double));
  if (out->data == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: \"%s\": out of memory", source,
                      name);
  }
  for (size_t i = 0; i < rows; ++i) {
    for (size_t j = 0; j < cols; ++j) {
      const kiwi__json *entry = NULL;
      if (!kiwi__json_element(&value->items[i], j, &out->data[i * cols + j],
                              &entry)) {
        free(out->data);
        out->data = NULL;
        return kiwi__fail(err, KIWI_EPARSE,
                          "%s:%zu: \"%s\"(%zu,%zu): expected a finite number "
                          "(got %s)",
                          source, entry->line, name, i + 1, j + 1,
                          kiwi__json_type_name(entry->type));
      }
    }
  }
  out->rows = rows;
  out->cols = cols;
  return KIWI_OK;
}

static int kiwi__check_shape(const kiwi__matrix *m, const char *name,
                             size_t rows, size_t cols, const char *why,
                             const kiwi__json *where, const char *source,
                             kiwi_error *err) {
  if (m->rows != rows || m->cols != cols) {
    return kiwi__fail(err, KIWI_EPARSE,
                      "%s:%zu: \"%s\" is %zu x %zu, expected %zu x %zu (%s)",
                      source, where->line, name, m->rows, m->cols, rows, cols,
                      why);
  }
  return KIWI_OK;
}

/* Optional names or units of one signal kind. */
static int kiwi__read_names(kiwi_lti *sys, const kiwi__json *root,
                            const char *key, kiwi_lti_signal kind, size_t count,
                            int units, const char *source, kiwi_error *err) {
  const kiwi__json *list = kiwi__json_member(root, key);
  if (list == NULL) {
    return KIWI_OK;
  }
  if (list->type != KIWI__JSON_ARRAY || list->count != count ||
      (count > 0 && list->items == NULL)) {
    return kiwi__fail(err, KIWI_EPARSE,
                      "%s:%zu: \"%s\": expected an array of %zu strings",
                      source, list->line, key, count);
  }
  for (size_t k = 0; k < count; ++k) {
    const kiwi__json *item = &list->items[k];
    char text[KIWI_LTI_MAX_NAME + 1];
    if (item->type != KIWI__JSON_STRING || item->length > KIWI_LTI_MAX_NAME) {
      return kiwi__fail(err, KIWI_EPARSE,
                        "%s:%zu: \"%s\"[%zu]: expected a string of at most %u "
                        "bytes",
                        source, item->line, key, k + 1, KIWI_LTI_MAX_NAME);
    }
    memcpy(text, item->text, item->length);
    text[item->length] = '\0';
    /* the handle's own strings are replaced: copy the one that stays */
    char kept[KIWI_LTI_MAX_NAME + 1];
    strcpy(kept,
           units ? kiwi_lti_name(sys, kind, k) : kiwi_lti_unit(sys, kind, k));
    kiwi_error inner = KIWI_ERROR_INIT;
    if (kiwi_lti_set_name(sys, kind, k, units ? kept : text,
                          units ? text : kept, &inner) != KIWI_OK) {
      return kiwi__fail(err, KIWI_EPARSE, "%s:%zu: \"%s\"[%zu]: %s", source,
                        item->line, key, k + 1, inner.message);
    }
  }
  return KIWI_OK;
}

/* The shapes of the matrices read: A square, B one row per state, C one
 * column per state, D outputs by inputs; without states, B and C empty. */
static int kiwi__check_shapes(const kiwi__matrix m[4],
                              const kiwi__json *const values[4], int stateless,
                              size_t n, size_t nu, size_t ny,
                              const char *source, kiwi_error *err) {
  int status = KIWI_OK;
  if (status == KIWI_OK && stateless) {
    /* B: no rows; C: no rows, or ny rows of nothing */
    if (m[1].rows != 0) {
      status = kiwi__fail(err, KIWI_EPARSE,
                          "%s:%zu: \"B\" has %zu rows, expected none (A is "
                          "empty: no states)",
                          source, values[1]->line, m[1].rows);
    } else if (m[2].cols != 0 || (m[2].rows != 0 && m[2].rows != ny)) {
      status = kiwi__fail(err, KIWI_EPARSE,
                          "%s:%zu: \"C\" is %zu x %zu, expected %zu x 0 or [] "
                          "(no states)",
                          source, values[2]->line, m[2].rows, m[2].cols, ny);
    }
  }
  if (status == KIWI_OK && !stateless) {
    status = kiwi__check_shape(&m[0], "A", n, n, "A must be square", values[0],
                               source, err);
  }
  if (status == KIWI_OK && !stateless) {
    status = kiwi__check_shape(&m[1], "B", n, nu, "one row per state",
                               values[1], source, err);
  }
  if (status == KIWI_OK && !stateless) {
    status = kiwi__check_shape(&m[2], "C", ny, n, "one column per state",
                               values[2], source, err);
  }
  if (status == KIWI_OK && values[3] != NULL) {
    status =
        kiwi__check_shape(&m[3], "D", ny, nu, "outputs of C by inputs of B",
                          values[3], source, err);
  }
  return status;
}

/* The sampling time "ts" (s; 0 when absent: continuous) into *ts. */
static int kiwi__read_ts(const kiwi__json *root, double *ts, const char *source,
                         kiwi_error *err) {
  *ts = 0.0;
  const kiwi__json *ts_value = kiwi__json_member(root, "ts");
  if (ts_value == NULL) {
    return KIWI_OK;
  }
  if (ts_value->type != KIWI__JSON_NUMBER || ts_value->number < 0.0 ||
      (ts_value->number > 0.0 && ts_value->number < KIWI_LTI_MIN_TS)) {
    return kiwi__fail(err, KIWI_EPARSE,
                      "%s:%zu: \"ts\": expected the sampling time in s, "
                      "0 (continuous) or >= %g",
                      source, ts_value->line, KIWI_LTI_MIN_TS);
  }
  *ts = ts_value->number;
  return KIWI_OK;
}

static int kiwi__lti_from_tree(kiwi_lti **out, const kiwi__json *root,
                               const char *source, kiwi_error *err) {
  if (root->type != KIWI__JSON_OBJECT) {
    return kiwi__fail(err, KIWI_EPARSE,
                      "%s:%zu: expected an object {\"A\": .., \"B\": .., "
                      "\"C\": .., \"D\": .., \"ts\": ..} (got %s)",
                      source, root->line, kiwi__json_type_name(root->type));
  }
  /* a member given twice is refused by the reader itself */
  /* A, B and C, or only D for a static gain (no states): then A and B may
   * be [] and C [] or rows of [] */
  static const char *const names[4] = {"A", "B", "C", "D"};
  const kiwi__json *values[4];
  kiwi__matrix m[4] = {{0, 0, NULL}, {0, 0, NULL}, {0, 0, NULL}, {0, 0, NULL}};
  for (int k = 0; k < 4; ++k) {
    values[k] = kiwi__json_member(root, names[k]);
  }
  const kiwi__json *a = values[0];
  int stateless = (a == NULL && values[3] != NULL) ||
                  (a != NULL && a->type == KIWI__JSON_ARRAY && a->count == 0);
  int status = KIWI_OK;
  for (int k = 0; k < 4 && status == KIWI_OK; ++k) {
    if (values[k] == NULL) {
      if (k == 3 && stateless) {
        status = kiwi__fail(err, KIWI_EPARSE,
                            "%s: member \"D\" is missing: a system without "
                            "states is its D",
                            source);
      } else if (k < 3 && !stateless) {
        status = kiwi__fail(err, KIWI_EPARSE, "%s: member \"%s\" is missing",
                            source, names[k]);
      }
      continue;
    }
    status = kiwi__read_matrix(values[k], names[k], stateless && k < 3, source,
                               &m[k], err);
  }
  size_t n = m[0].rows, nu = stateless ? m[3].cols : m[1].cols,
         ny = stateless ? m[3].rows : m[2].rows;
  if (status == KIWI_OK) {
    status = kiwi__check_shapes(m, values, stateless, n, nu, ny, source, err);
  }
  double ts = 0.0;
  if (status == KIWI_OK) {
    status = kiwi__read_ts(root, &ts, source, err);
  }
  kiwi_lti *sys = NULL;
  if (status == KIWI_OK) {
    kiwi_error inner = KIWI_ERROR_INIT;
    status = kiwi_lti_create(&sys, n, nu, ny, ts, m[0].data, m[1].data,
                             m[2].data, m[3].data, &inner);
    if (status != KIWI_OK) {
      status = kiwi__fail(err, status, "%s: %s", source, inner.message);
    }
  }
  static const char *const name_keys[3] = {"states", "inputs", "outputs"};
  static const char *const unit_keys[3] = {"state_units", "input_units",
                                           "output_units"};
  const size_t counts[3] = {n, nu, ny};
  for (int kind = 0; kind < 3 && status == KIWI_OK; ++kind) {
    status = kiwi__read_names(sys, root, name_keys[kind], (kiwi_lti_signal)kind,
                              counts[kind], 0, source, err);
    if (status == KIWI_OK) {
      status =
          kiwi__read_names(sys, root, unit_keys[kind], (kiwi_lti_signal)kind,
                           counts[kind], 1, source, err);
    }
  }
  for (int k = 0; k < 4; ++k) {
    free(m[k].data);
  }
  if (status != KIWI_OK) {
    kiwi_lti_free(sys);
    return status;
  }
  *out = sys;
  return KIWI_OK;
}

int kiwi_lti_parse_json(kiwi_lti **out, const char *text, size_t length,
                        const char *source, kiwi_error *err) {
  KIWI__BEGIN_CREATE(out, "kiwi_lti_parse_json", err);
  if (text == NULL && length > 0) {
    return kiwi__fail(err, KIWI_EARG, "kiwi_lti_parse_json: text is NULL");
  }
  char name[KIWI__NAME_ROOM];
  source = kiwi__display_name(name, sizeof name,
                              source != NULL ? source : "<memory>");
  kiwi__json *root = NULL;
  int status =
      kiwi__json_parse(text, length, source, KIWI_LTI_MAX_DIM, &root, err);
  if (status == KIWI_OK) {
    status = kiwi__lti_from_tree(out, root, source, err);
  }
  kiwi__json_free(root);
  return status;
}

static int kiwi__lti_read_into(void *out, const char *text, size_t length,
                               const char *source, kiwi_error *err) {
  return kiwi_lti_parse_json((kiwi_lti **)out, text, length, source, err);
}

int kiwi_lti_load_json(kiwi_lti **out, const char *path, kiwi_error *err) {
  if (out != NULL) {
    *out = NULL;
  }
  return kiwi__load_file(out, path, KIWI_LTI_MAX_JSON_SIZE, "system file",
                         kiwi__lti_read_into, "kiwi_lti_load_json", err);
}

/* kiwi_matrix_load_json's parser, for kiwi__load_file. */
typedef struct kiwi__matrix_request {
  const char *key;
  size_t rows, cols, capacity;
  double *out;
  int *found;
} kiwi__matrix_request;

static int kiwi__matrix_read_into(void *out, const char *text, size_t length,
                                  const char *source, kiwi_error *err) {
  kiwi__matrix_request *q = out;
  char name[KIWI__NAME_ROOM];
  source = kiwi__display_name(name, sizeof name, source);
  kiwi__json *root = NULL;
  int status =
      kiwi__json_parse(text, length, source, KIWI_LTI_MAX_DIM, &root, err);
  if (status == KIWI_OK && root->type != KIWI__JSON_OBJECT) {
    status = kiwi__fail(err, KIWI_EPARSE, "%s:%zu: expected an object (got %s)",
                        source, root->line, kiwi__json_type_name(root->type));
  }
  const kiwi__json *value =
      status == KIWI_OK ? kiwi__json_member(root, q->key) : NULL;
  if (status == KIWI_OK && value == NULL) {
    if (q->found != NULL) {
      *q->found = 0;
    } else {
      status =
          kiwi__fail(err, KIWI_EPARSE, "%s: no member \"%s\"", source, q->key);
    }
  } else if (status == KIWI_OK) {
    kiwi__matrix m;
    status = kiwi__read_matrix(value, q->key, 0, source, &m, err);
    if (status == KIWI_OK && (m.rows != q->rows || m.cols != q->cols)) {
      status = kiwi__fail(
          err, KIWI_EPARSE, "%s:%zu: \"%s\" is %zu x %zu; %zu x %zu expected",
          source, value->line, q->key, m.rows, m.cols, q->rows, q->cols);
    }
    if (status == KIWI_OK) {
      memcpy(q->out, m.data, q->rows * q->cols * sizeof(double));
      if (q->found != NULL) {
        *q->found = 1;
      }
    }
    free(m.data);
  }
  kiwi__json_free(root);
  return status;
}

int kiwi_matrix_load_json(const char *path, const char *key, size_t rows,
                          size_t cols, double *out, size_t capacity, int *found,
                          kiwi_error *err) {
  const char *who = "kiwi_matrix_load_json";
  KIWI__REQUIRE(key, who, err);
  int status = kiwi__check_buffer(out, capacity, rows * cols, "out", "doubles",
                                  who, err);
  if (status != KIWI_OK) {
    return status;
  }
  kiwi__matrix_request q = {key, rows, cols, capacity, out, found};
  return kiwi__load_file(&q, path, KIWI_LTI_MAX_JSON_SIZE, "JSON file",
                         kiwi__matrix_read_into, who, err);
}
