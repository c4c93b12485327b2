/*
 * Writing a system as JSON (kiwi_lti_write_json): the document
 * kiwi_lti_parse_json reads back and `kiwi model --format json` prints,
 * through the one JSON writer (base/json_write.h).
 */
#include <stdio.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "base/json_write.h"
#include "kiwi/lti.h"

static void kiwi__put_matrix(kiwi__sink *t, const kiwi_lti *sys,
                             kiwi_lti_matrix which) {
  const double *data = kiwi_lti_data(sys, which);
  size_t rows = kiwi_lti_rows(sys, which), cols = kiwi_lti_cols(sys, which);
  kiwi__sink_printf(t, "  \"%c\": [", "ABCD"[which]);
  for (size_t i = 0; i < rows; ++i) {
    kiwi__sink_puts(t, i == 0 ? "\n    [" : ",\n    [");
    for (size_t j = 0; j < cols; ++j) {
      kiwi__sink_puts(t, j == 0 ? "" : ", ");
      kiwi__json_write_number(t, data[i * cols + j]);
    }
    kiwi__sink_puts(t, "]");
  }
  kiwi__sink_puts(t, "\n  ],\n");
}

static void kiwi__put_names(kiwi__sink *t, const kiwi_lti *sys,
                            kiwi_lti_signal kind, int units) {
  static const char *const keys[2][3] = {
      {"states", "inputs", "outputs"},
      {"state_units", "input_units", "output_units"}};
  size_t count = kind == KIWI_LTI_STATE   ? kiwi_lti_state_count(sys)
                 : kind == KIWI_LTI_INPUT ? kiwi_lti_input_count(sys)
                                          : kiwi_lti_output_count(sys);
  kiwi__sink_printf(t, ",\n  \"%s\": [", keys[units][kind]);
  for (size_t i = 0; i < count; ++i) {
    kiwi__sink_puts(t, i == 0 ? "" : ", ");
    kiwi__json_write_string(t, units ? kiwi_lti_unit(sys, kind, i)
                                     : kiwi_lti_name(sys, kind, i));
  }
  kiwi__sink_puts(t, "]");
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
  kiwi__sink t = kiwi__sink_buffer(text, capacity);
  kiwi__sink_puts(&t, "{\n");
  for (int k = 0; k < 4; ++k) {
    kiwi__put_matrix(&t, sys, (kiwi_lti_matrix)k);
  }
  kiwi__sink_puts(&t, "  \"ts\": ");
  kiwi__json_write_number(&t, kiwi_lti_ts(sys));
  for (int units = 0; units < 2; ++units) {
    for (int kind = 0; kind < 3; ++kind) {
      kiwi__put_names(&t, sys, (kiwi_lti_signal)kind, units);
    }
  }
  kiwi__sink_puts(&t, "\n}\n");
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
