/*
 * Status codes and versions.
 */
#include "kiwi.h"
#include "test_util.h"

static void status_texts(void **state) {
  (void)state;
  assert_string_equal(kiwi_status_text(KIWI_OK), "success");
  assert_string_equal(kiwi_status_text(KIWI_EPARAM), "invalid parameter");
  assert_string_equal(kiwi_status_text(12345), "unknown status");
  assert_string_equal(kiwi_status_name(KIWI_ESIZE), "KIWI_ESIZE");
  assert_string_equal(kiwi_status_name(-999), "KIWI_UNKNOWN");
  /* the pinned values */
  assert_int_equal(KIWI_EARG, -1);
  assert_int_equal(KIWI_ENOMEM, -2);
  assert_int_equal(KIWI_EIO, -3);
  assert_int_equal(KIWI_EPARSE, -4);
  assert_int_equal(KIWI_EPARAM, -5);
  assert_int_equal(KIWI_ESINGULAR, -6);
  assert_int_equal(KIWI_ENUMERIC, -7);
  assert_int_equal(KIWI_ESIZE, -8);
  assert_int_equal(KIWI_ECOUNT, -9);
  assert_int_equal(KIWI_ESTOPPED, -10);
  for (int s = KIWI_STATUS_LAST_; s <= 0; ++s) {
    assert_string_not_equal(kiwi_status_text(s), "unknown status");
  }
}

static void versions(void **state) {
  (void)state;
  assert_int_equal(kiwi_version_number(), KIWI_VERSION_NUMBER);
  assert_string_equal(kiwi_version_string(), KIWI_VERSION_STRING);
  char expected[32];
  snprintf(expected, sizeof expected, "%d.%d.%d", KIWI_VERSION_MAJOR,
           KIWI_VERSION_MINOR, KIWI_VERSION_PATCH);
  assert_string_equal(kiwi_version_string(), expected);
  assert_int_equal(KIWI_VERSION_NUMBER, KIWI_VERSION_MAJOR * 1000000 +
                                            KIWI_VERSION_MINOR * 1000 +
                                            KIWI_VERSION_PATCH);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(status_texts),
      cmocka_unit_test(versions),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
