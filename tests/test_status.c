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
  assert_int_equal(KIWI_EUNAVAILABLE, -11);
  for (int s = KIWI_STATUS_LAST_; s <= 0; ++s) {
    assert_string_not_equal(kiwi_status_text(s), "unknown status");
  }
}

/* Every struct a caller fills: _init(struct, version) accepts versions 1
 * to the current one and refuses others with a status; every function
 * taking the struct accepts any version from 1 to the current one. */
static void struct_versions(void **state) {
  (void)state;
  kiwi_analysis_options a;
  kiwi_c2d_options c;
  kiwi_sim_options s;
  kiwi_extended_options e;
  kiwi_input in;
  kiwi_fleet_options f;
  assert_int_equal(kiwi_analysis_options_init(&a, 1), KIWI_OK);
  assert_int_equal(kiwi_c2d_options_init(&c, 1), KIWI_OK);
  assert_int_equal(kiwi_sim_options_init(&s, 1), KIWI_OK);
  assert_int_equal(kiwi_extended_options_init(&e, 1), KIWI_OK);
  assert_int_equal(kiwi_input_init(&in, 1), KIWI_OK);
  assert_int_equal(kiwi_fleet_options_init(&f, 1), KIWI_OK);
  assert_int_equal(a.version, 1);
  assert_int_equal(kiwi_analysis_options_init(&a, 0), KIWI_EARG);
  assert_int_equal(kiwi_c2d_options_init(&c, KIWI_C2D_OPTIONS_VERSION + 1),
                   KIWI_EARG);
  assert_int_equal(kiwi_sim_options_init(NULL, 1), KIWI_EARG);
  assert_int_equal(kiwi_input_init(&in, 99), KIWI_EARG);
  assert_int_equal(kiwi_fleet_options_init(&f, 0), KIWI_EARG);
  /* a struct of a version the library knows is taken, one it does not is
   * refused with the struct named */
  kiwi_lti *sys = kiwi_test_model(NULL);
  kiwi_structure st = KIWI_STRUCTURE_INIT;
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_analysis_options_init(&a, KIWI_ANALYSIS_OPTIONS_VERSION);
  assert_int_equal(kiwi_lti_structure(sys, &a, &st, &err), KIWI_OK);
  a.version = 0;
  assert_int_equal(kiwi_lti_structure(sys, &a, &st, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_analysis_options version 0: this "
                                  "library knows versions 1 to");
  st.version = 5;
  assert_int_equal(kiwi_lti_structure(sys, NULL, &st, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_structure version 5");
  const double u[3] = {1, 1, 1}, t[2] = {0.0, 0.01};
  double y[24];
  kiwi_input_init(&in, KIWI_INPUT_VERSION);
  in.values = u;
  assert_int_equal(
      kiwi_lti_simulate(sys, NULL, &in, t, 2, NULL, y, 24, NULL, 0, &err),
      KIWI_OK);
  in.version = 2;
  assert_int_equal(
      kiwi_lti_simulate(sys, NULL, &in, t, 2, NULL, y, 24, NULL, 0, &err),
      KIWI_EARG);
  assert_message_has(err.message, "kiwi_input version 2");
  kiwi_lti_free(sys);
}

/* Every required output buffer: NULL with capacity 0 returns the capacity
 * needed and writes nothing (snprintf's rule). */
static void size_queries(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  kiwi_error err = KIWI_ERROR_INIT;
  const double u[3] = {1, 1, 1}, t[4] = {0.0, 0.01, 0.02, 0.03};
  kiwi_input in = KIWI_INPUT_INIT;
  in.values = u;
  assert_int_equal(
      kiwi_lti_simulate(sys, NULL, &in, t, 4, NULL, NULL, 0, NULL, 0, &err),
      4 * 12);
  assert_int_equal(
      kiwi_lti_step_response(sys, 0.1, 0.01, NULL, NULL, 0, NULL, &err),
      3 * 12 * 11);
  assert_int_equal(kiwi_lti_dc_gain(sys, NULL, NULL, 0, NULL, &err), 36);
  kiwi_lti *d = NULL;
  assert_int_equal(kiwi_lti_c2d(&d, sys, 0.001, NULL, &err), KIWI_OK);
  assert_int_equal(kiwi_lti_dlsim(d, NULL, u, 1, NULL, 0, NULL, 0, &err), 12);
  double y[12], x[9];
  assert_int_equal(kiwi_lti_dlsim(d, NULL, u, 1, y, 12, x, 8, &err),
                   KIWI_ESIZE);
  assert_message_has(err.message,
                     "kiwi_lti_dlsim: x_final holds 8 doubles, 9 needed");
  assert_int_equal(kiwi_lti_dlsim(sys, NULL, u, 1, y, 12, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "the system is continuous");
  assert_int_equal(kiwi_lti_dstep(d, 5, NULL, 0, &err), 3 * 12 * 5);
  kiwi_batch *batch = NULL;
  assert_int_equal(kiwi_batch_create(&batch, d, 2, &err), KIWI_OK);
  assert_int_equal(kiwi_batch_get_state(batch, 1, NULL, 0, &err), 9);
  kiwi_batch_free(batch);
  const double re[2] = {1, 2}, im[2] = {0, 1};
  assert_int_equal(kiwi_freqresp_bode(re, im, 1, 2, NULL, NULL, 0, &err), 2);
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, &err), KIWI_OK);
  const kiwi_params *one[1] = {p};
  kiwi_fleet *fleet = NULL;
  assert_int_equal(kiwi_fleet_create(&fleet, one, 1, &err), KIWI_OK);
  assert_int_equal(kiwi_fleet_simulate(fleet, NULL, NULL, &in, t, 4, NULL, NULL,
                                       0, NULL, 0, &err),
                   4 * 12);
  kiwi_fleet_free(fleet);
  kiwi_params_free(p);
  kiwi_lti_free(d);
  kiwi_lti_free(sys);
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
      cmocka_unit_test(struct_versions),
      cmocka_unit_test(size_queries),
      cmocka_unit_test(versions),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
