/*
 * Writing a system as JSON (kiwi_lti_write_json): the document
 * kiwi_lti_parse_json reads back and `kiwi model --format json` prints.
 * Numbers are %.17g, which reads back to the same double.
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "kiwi/lti.h"

/* Text appended to a caller's buffer while counting every byte, so that a
 * buffer too small (or none) still yields the length needed, as snprintf
 * does. */
typedef struct kiwi__text {
  char *at;
  size_t capacity, length;
} kiwi__text;

static void kiwi__put(kiwi__text *t, const char *format, ...)
    KIWI__PRINTF(2, 3);

static void kiwi__put(kiwi__text *t, const char *format, ...) {
  char piece[64]; /* a number or a fixed word: %.17g needs 24 bytes */
  va_list args;
  va_start(args, format);
  int written = vsnprintf(piece, sizeof piece, format, args);
  va_end(args);
  size_t count = written > 0 ? (size_t)written : 0;
  if (count >= sizeof piece) {
    count = sizeof piece - 1; /* never: the formats are short */
  }
  for (size_t k = 0; k < count; ++k, ++t->length) {
    if (t->length + 1 < t->capacity) {
      t->at[t->length] = piece[k];
    }
  }
}

static void kiwi__put_string(kiwi__text *t, const char *text) {
  kiwi__put(t, "\"");
  for (const unsigned char *c = (const unsigned char *)text; *c != '\0'; ++c) {
    if (*c == '"' || *c == '\\') {
      kiwi__put(t, "\\%c", *c);
    } else if (*c < 0x20) {
      kiwi__put(t, "\\u%04x", *c);
    } else {
      kiwi__put(t, "%c", *c);
    }
  }
  kiwi__put(t, "\"");
}

static void kiwi__put_matrix(kiwi__text *t, const kiwi_lti *sys,
                             kiwi_lti_matrix which) {
  const double *data = kiwi_lti_data(sys, which);
  size_t rows = kiwi_lti_rows(sys, which), cols = kiwi_lti_cols(sys, which);
  kiwi__put(t, "  \"%c\": [", "ABCD"[which]);
  for (size_t i = 0; i < rows; ++i) {
    kiwi__put(t, i == 0 ? "\n    [" : ",\n    [");
    for (size_t j = 0; j < cols; ++j) {
      kiwi__put(t, "%s%.17g", j == 0 ? "" : ", ", data[i * cols + j]);
    }
    kiwi__put(t, "]");
  }
  kiwi__put(t, "\n  ],\n");
}

static void kiwi__put_names(kiwi__text *t, const kiwi_lti *sys,
                            kiwi_lti_signal kind, int units) {
  static const char *const keys[2][3] = {
      {"states", "inputs", "outputs"},
      {"state_units", "input_units", "output_units"}};
  size_t count = kind == KIWI_LTI_STATE   ? kiwi_lti_state_count(sys)
                 : kind == KIWI_LTI_INPUT ? kiwi_lti_input_count(sys)
                                          : kiwi_lti_output_count(sys);
  kiwi__put(t, ",\n  \"%s\": [", keys[units][kind]);
  for (size_t i = 0; i < count; ++i) {
    kiwi__put(t, "%s", i == 0 ? "" : ", ");
    kiwi__put_string(t, units ? kiwi_lti_unit(sys, kind, i)
                              : kiwi_lti_name(sys, kind, i));
  }
  kiwi__put(t, "]");
}

int kiwi_lti_write_json(const kiwi_lti *sys, char *text, size_t capacity,
                        size_t *length, kiwi_error *err) {
  const char *who = "kiwi_lti_write_json";
  if (sys == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: sys is NULL", who);
  }
  if (text == NULL && capacity > 0) {
    return kiwi__check_buffer(text, capacity, 0, "text", "bytes", who, err);
  }
  kiwi__text t = {text, capacity, 0};
  kiwi__put(&t, "{\n");
  for (int k = 0; k < 4; ++k) {
    kiwi__put_matrix(&t, sys, (kiwi_lti_matrix)k);
  }
  kiwi__put(&t, "  \"ts\": %.17g", kiwi_lti_ts(sys));
  for (int units = 0; units < 2; ++units) {
    for (int kind = 0; kind < 3; ++kind) {
      kiwi__put_names(&t, sys, (kiwi_lti_signal)kind, units);
    }
  }
  kiwi__put(&t, "\n}\n");
  if (KIWI__IS_SIZE_QUERY(text, capacity)) {
    return kiwi__size_answer(t.length + 1, 0, who, err);
  }
  if (t.length + 1 > capacity) {
    text[capacity - 1] = '\0';
    return kiwi__fail(err, KIWI_ESIZE, "%s: text holds %zu bytes, %zu needed",
                      who, capacity, t.length + 1);
  }
  text[t.length] = '\0';
  if (length != NULL) {
    *length = t.length;
  }
  return KIWI_OK;
}
