/*
 * Parameters: the built-in Ethon set, the shipped files, access by name,
 * units and bounds on set.
 */
#include <stdlib.h>

#include "kiwi.h"
#include "test_util.h"

#ifndef KIWI_SOURCE_DIR
#error "KIWI_SOURCE_DIR must name the source tree"
#endif

/* The whole of a file of the source tree, NUL-terminated; free it. */
static char *slurp_source(const char *relative) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", KIWI_SOURCE_DIR, relative);
  FILE *file = fopen(path, "rb");
  assert_non_null(file);
  char *text = calloc(1, 1 << 16);
  assert_non_null(text);
  size_t got = fread(text, 1, (1 << 16) - 1, file);
  fclose(file);
  text[got] = '\0';
  return text;
}

/* Table A1, with the unit conversions of docs/model.md section 4. */
static void ethon_is_table_a1(void **state) {
  (void)state;
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  assert_close(kiwi_test_get(p, "l"), 0.294, 0);
  assert_close(kiwi_test_get(p, "beta"), 60.0 * M_PI / 180.0, 1e-16);
  assert_close(kiwi_test_get(p, "r"), 0.051, 0);
  assert_close(kiwi_test_get(p, "m_r"), 40.0, 0);
  assert_close(kiwi_test_get(p, "R_r"), 0.270, 0);
  assert_close(kiwi_test_get(p, "h_r"), 0.800, 0);
  assert_close(kiwi_test_get(p, "m_wheel"), 0.238, 0);
  assert_close(kiwi_test_get(p, "g"), 9.81, 0);
  assert_close(kiwi_test_get(p, "n_1"), 0.127, 0);
  assert_close(kiwi_test_get(p, "n_2"), 1.0, 0);
  const char *wheel[3] = {"1", "2", "3"};
  for (int i = 0; i < 3; ++i) {
    char name[16];
    snprintf(name, sizeof name, "L_%s", wheel[i]);
    assert_close(kiwi_test_get(p, name), 0.000201, 0);
    snprintf(name, sizeof name, "R_%s", wheel[i]);
    assert_close(kiwi_test_get(p, name), 1.7, 0);
    snprintf(name, sizeof name, "kt_%s", wheel[i]);
    assert_close(kiwi_test_get(p, name), 0.0222, 0);
    snprintf(name, sizeof name, "ke_%s", wheel[i]);
    /* 0.0023 V/rpm = 0.0023 * 60 / (2 pi) V s/rad = 0.021963 V s/rad */
    assert_close(kiwi_test_get(p, name), 0.0023 * 60.0 / (2.0 * M_PI), 1e-15);
    assert_close(kiwi_test_get(p, name), 0.021963, 2e-5);
    snprintf(name, sizeof name, "Theta_%s", wheel[i]);
    assert_close(kiwi_test_get(p, name), 0.024, 0);
    snprintf(name, sizeof name, "B_%s", wheel[i]);
    assert_close(kiwi_test_get(p, name), 1.0, 0);
  }
  kiwi_params_free(p);
}

/* params/ethon.csv holds exactly the built-in values. */
static void ethon_file_equals_builtin(void **state) {
  (void)state;
  kiwi_params *file = kiwi_test_load("params/ethon.csv");
  kiwi_params *builtin = NULL;
  assert_int_equal(kiwi_params_create_ethon(&builtin, NULL), KIWI_OK);
  for (size_t i = 0; i < kiwi_params_name_count(); ++i) {
    const char *name = kiwi_params_name(i);
    if (kiwi_test_get(file, name) != kiwi_test_get(builtin, name)) {
      print_error("%s differs: %.17g vs %.17g\n", name,
                  kiwi_test_get(file, name), kiwi_test_get(builtin, name));
      fail();
    }
  }
  kiwi_params_free(file);
  kiwi_params_free(builtin);
}

/* The Robotino file converts motor-side data with Theta = J_m / n. */
static void robotino_file(void **state) {
  (void)state;
  kiwi_params *p = kiwi_test_load("params/robotino.csv");
  double n = kiwi_test_get(p, "n_1") * kiwi_test_get(p, "n_2");
  assert_close(n, 1.0 / 16.0, 1e-15);
  assert_close(kiwi_test_get(p, "Theta_2"), 7.1e-6 / n, 1e-12);
  assert_close(kiwi_test_get(p, "B_3"), 2.2e-5 / n, 1e-12);
  assert_close(kiwi_test_get(p, "kt_1"), kiwi_test_get(p, "ke_1"), 0);
  assert_close(kiwi_test_get(p, "h_r"), 0.0, 0); /* optional, not given */
  assert_close(kiwi_test_get(p, "m_wheel"), 0.0, 0);
  kiwi_params_free(p);
}

/* beta in rad, ke in V*s/rad, n_2 given; and a spreadsheet-style file
 * (BOM, CRLF, spaces, reordered rows, commas in descriptions). */
static void other_units_and_layouts(void **state) {
  (void)state;
  kiwi_params *p = kiwi_test_load("tests/data/asymmetric.csv");
  assert_close(kiwi_test_get(p, "beta"), 0.9, 0);
  assert_close(kiwi_test_get(p, "ke_2"), 0.031, 0);
  assert_close(kiwi_test_get(p, "n_2"), 0.5, 0);
  assert_close(kiwi_test_get(p, "B_3"), 0.0, 0);
  assert_close(kiwi_test_get(p, "g"), 9.81, 0); /* optional: standard gravity */
  kiwi_params_free(p);
  p = kiwi_test_load("tests/data/spreadsheet.csv");
  assert_close(kiwi_test_get(p, "beta"), 75.0 * M_PI / 180.0, 1e-15);
  assert_close(kiwi_test_get(p, "L_1"), 4e-4, 0);
  assert_close(kiwi_test_get(p, "L_2"), 4e-4, 0);
  assert_close(kiwi_test_get(p, "m_r"), 20.0, 0);
  assert_close(kiwi_test_get(p, "n_1"), 0.1, 0);
  assert_close(kiwi_test_get(p, "ke_3"), 0.003 * 60.0 / (2.0 * M_PI), 1e-15);
  assert_close(kiwi_test_get(p, "n_2"), 1.0, 0); /* optional: default 1 */
  kiwi_params_free(p);
}

/* A value of any length: 200 digits after the point read as the number
 * they are (0.0222 then zeros), not "out of range". */
static void long_values(void **state) {
  (void)state;
  char *text = slurp_source("params/ethon.csv");
  char *at = strstr(text, "kt_1,0.0222,");
  assert_non_null(at);
  size_t head = (size_t)(at - text);
  size_t size = strlen(text) + 256;
  char *longer = malloc(size);
  assert_non_null(longer);
  char zeros[201];
  memset(zeros, '0', 200);
  zeros[200] = '\0';
  snprintf(longer, size, "%.*skt_1,0.0222%s,%s", (int)head, text, zeros,
           at + strlen("kt_1,0.0222,"));
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_params_parse(&p, longer, strlen(longer), "long.csv", &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  assert_close(kiwi_test_get(p, "kt_1"), 0.0222, 0);
  kiwi_params_free(p);
  free(longer);
  free(text);
}

/* Setting by name: SI values, other units, bounds; refused values leave the
 * handle as it was. */
static void set_and_get(void **state) {
  (void)state;
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  assert_int_equal(kiwi_params_set(p, "R_2", 2.5, &err), KIWI_OK);
  assert_close(kiwi_test_get(p, "R_2"), 2.5, 0);
  assert_close(kiwi_test_get(p, "R_1"), 1.7, 0); /* wheels are independent */

  assert_int_equal(kiwi_params_set(p, "R_2", -1.7, &err), KIWI_EPARAM);
  assert_int_equal(err.status, KIWI_EPARAM);
  assert_message_has(err.message, "R_2: must be > 0 (got -1.7 ohm)");
  assert_close(kiwi_test_get(p, "R_2"), 2.5, 0);

  assert_int_equal(kiwi_params_set(p, "B_1", 0.0, &err), KIWI_OK);
  assert_int_equal(kiwi_params_set(p, "B_1", -0.1, &err), KIWI_EPARAM);
  assert_message_has(err.message, "B_1: must be >= 0");
  assert_int_equal(kiwi_params_set(p, "L_1", (double)NAN, &err), KIWI_EPARAM);
  assert_message_has(err.message, "L_1: must be a finite number");
  assert_int_equal(kiwi_params_set(p, "L_1", (double)INFINITY, &err),
                   KIWI_EPARAM);

  assert_int_equal(kiwi_params_set_with_unit(p, "beta", 45.0, "deg", &err),
                   KIWI_OK);
  assert_close(kiwi_test_get(p, "beta"), M_PI / 4.0, 1e-16);
  assert_int_equal(kiwi_params_set_with_unit(p, "beta", 90.0, "deg", &err),
                   KIWI_EPARAM);
  assert_message_has(err.message, "beta: must be > 0 and < 90 deg");
  assert_int_equal(kiwi_params_set(p, "beta", M_PI / 2.0, &err), KIWI_EPARAM);
  assert_message_has(err.message,
                     "beta: must be > 0 and < 1.5707963267949 rad");
  assert_int_equal(kiwi_params_set(p, "beta", 0.0, &err), KIWI_EPARAM);
  assert_close(kiwi_test_get(p, "beta"), M_PI / 4.0, 1e-16);

  assert_int_equal(kiwi_params_set_with_unit(p, "ke_1", 0.0023, "V/rpm", &err),
                   KIWI_OK);
  assert_close(kiwi_test_get(p, "ke_1"), 0.021963382146681610, 1e-15);
  assert_int_equal(kiwi_params_set_with_unit(p, "ke_1", 1.0, "V/s", &err),
                   KIWI_EPARAM);
  assert_message_has(err.message,
                     "unit 'V/s' not accepted (use V*s/rad or V/rpm)");
  assert_int_equal(kiwi_params_set_with_unit(p, "ke_1", 1.0, NULL, &err),
                   KIWI_EARG);

  assert_int_equal(kiwi_params_set(p, "R_4", 1.0, &err), KIWI_EPARAM);
  assert_message_has(err.message, "R_4: not a parameter of this robot");
  double value = 0.0;
  assert_int_equal(kiwi_params_get(p, "r ", &value, &err), KIWI_EPARAM);
  assert_int_equal(kiwi_params_get(p, NULL, &value, &err), KIWI_EARG);
  assert_int_equal(kiwi_params_get(p, "r", NULL, &err), KIWI_EARG);
  assert_int_equal(kiwi_params_get(NULL, "r", &value, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_params_get: params is NULL");
  /* a NULL error record is allowed everywhere */
  assert_int_equal(kiwi_params_set(p, "R_2", -1.0, NULL), KIWI_EPARAM);
  kiwi_params_free(p);
}

static void copy_is_independent(void **state) {
  (void)state;
  kiwi_params *p = NULL, *q = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  assert_int_equal(kiwi_params_copy(&q, p, NULL), KIWI_OK);
  assert_int_equal(kiwi_params_set(q, "m_r", 12.0, NULL), KIWI_OK);
  assert_close(kiwi_test_get(p, "m_r"), 40.0, 0);
  assert_close(kiwi_test_get(q, "m_r"), 12.0, 0);
  kiwi_params_free(q);
  kiwi_params_free(p);
  assert_int_equal(kiwi_params_copy(&q, NULL, NULL), KIWI_EARG);
  assert_null(q);
  assert_int_equal(kiwi_params_copy(NULL, p, NULL), KIWI_EARG);
  assert_int_equal(kiwi_params_create_ethon(NULL, NULL), KIWI_EARG);
  kiwi_params_free(NULL);
}

static void name_table(void **state) {
  (void)state;
  /* the Kiwi's 54, the motors and friction of wheels 4 to 8 (40), wheels, the
   * six per-wheel layout blocks (48), the six unindexed motor values and
   * lifted (appended: every earlier index stays) */
  assert_int_equal(kiwi_params_name_count(), 150);
  assert_string_equal(kiwi_params_name(0), "l");
  assert_string_equal(kiwi_params_unit(1), "rad");
  assert_string_equal(kiwi_params_name(8 + 7), "L_8");
  assert_string_equal(kiwi_params_name(82), "imax_speed");
  assert_string_equal(kiwi_params_name(85), "crr");
  assert_string_equal(kiwi_params_name(93), "slip_omega");
  assert_string_equal(kiwi_params_name(94), "wheels");
  assert_string_equal(kiwi_params_name(148), "B");
  assert_string_equal(kiwi_params_name(149), "lifted");
  assert_null(kiwi_params_name(150));
  assert_null(kiwi_params_unit(150));
  assert_null(kiwi_params_description(150));
  assert_int_equal(kiwi_params_required(150), 0);
  int required = 0;
  for (size_t i = 0; i < kiwi_params_name_count(); ++i) {
    required += kiwi_params_required(i);
    assert_non_null(kiwi_params_description(i));
  }
  assert_int_equal(required, 24); /* all but h_r, m_wheel, g, n_2 and the
                                   * extended model's nine */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(ethon_is_table_a1),
      cmocka_unit_test(ethon_file_equals_builtin),
      cmocka_unit_test(robotino_file),
      cmocka_unit_test(other_units_and_layouts),
      cmocka_unit_test(long_values),
      cmocka_unit_test(set_and_get),
      cmocka_unit_test(copy_is_independent),
      cmocka_unit_test(name_table),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
