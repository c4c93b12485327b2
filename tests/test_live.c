/*
 * The live simulation: advancing in chunks equals one batch simulation of
 * the same held inputs; pause, resume and reset do what they say; and a
 * producer thread can feed it while a consumer thread advances and reads.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdatomic.h>
#include <stdlib.h>
#include <pthread.h>
#include <sched.h>

#include "kiwi.h"
#include "test_util.h"

/* Inputs changed at 0.1 s and 0.25 s, advanced in 50 chunks of 10 ms and
 * read after each: the same as kiwi_lti_simulate on the held table. */
static void chunks_equal_batch(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  kiwi_live *live = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_live_create(&live, sys, NULL, &err), KIWI_OK);
  assert_int_equal(kiwi_live_state_count(live), 9);
  assert_int_equal(kiwi_live_input_count(live), 3);
  assert_int_equal(kiwi_live_output_count(live), 12);
  const double times[3] = {0.0, 0.1, 0.25};
  const double values[9] = {12, 0, -12, 6, 6, 6, -4, 9, 2};
  enum { CHUNKS = 50 };
  static double t[CHUNKS + 1], live_y[(CHUNKS + 1) * 12],
      batch_y[(CHUNKS + 1) * 12];
  t[0] = 0.0;
  assert_int_equal(kiwi_live_set_input(live, values, 3, &err), KIWI_OK);
  for (size_t k = 1; k <= CHUNKS; ++k) {
    if (k == 11) {
      assert_int_equal(kiwi_live_set_input(live, values + 3, 3, &err), KIWI_OK);
    }
    if (k == 26) {
      assert_int_equal(kiwi_live_set_input(live, values + 6, 3, &err), KIWI_OK);
    }
    assert_int_equal(kiwi_live_advance(live, 0.01, &err), KIWI_OK);
    assert_int_equal(
        kiwi_live_read(live, &t[k], NULL, 0, live_y + 12 * k, 12, &err),
        KIWI_OK);
    assert_close(t[k], 0.01 * (double)k, 1e-13);
    t[k] = 0.01 * (double)k; /* the batch wants the exact grid */
  }
  memset(live_y, 0, 12 * sizeof(double));
  kiwi_input in = kiwi_input_table(KIWI_INPUT_HOLD, times, values, 3);
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &in, t, CHUNKS + 1, NULL,
                                     batch_y, sizeof batch_y / sizeof *batch_y,
                                     NULL, 0, &err),
                   KIWI_OK);
  assert_true(kiwi_test_response_error(live_y, batch_y, 1, 12, CHUNKS + 1) <
              1e-7);
  kiwi_live_free(live);
  kiwi_lti_free(sys);
}

static void pause_resume_reset(void **state) {
  (void)state;
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  kiwi_live *live = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_live_create_extended(&live, p, NULL, NULL, &err),
                   KIWI_OK);
  assert_int_equal(kiwi_live_output_count(live), 15);
  const double straight[3] = {12, 0, -12};
  assert_int_equal(kiwi_live_set_input(live, straight, 3, &err), KIWI_OK);
  assert_int_equal(kiwi_live_advance(live, 0.5, &err), KIWI_OK);
  double t = -1, y[15], before[15];
  assert_int_equal(kiwi_live_read(live, &t, NULL, 0, before, 15, &err),
                   KIWI_OK);
  assert_close(t, 0.5, 1e-15);
  assert_true(before[12] > 1e-3); /* it went along x */
  kiwi_live_pause(live);
  assert_true(kiwi_live_paused(live));
  assert_int_equal(kiwi_live_advance(live, 1.0, &err), KIWI_OK);
  assert_int_equal(kiwi_live_read(live, &t, NULL, 0, y, 15, &err), KIWI_OK);
  assert_close(t, 0.5, 1e-15); /* the clock stood still */
  assert_close(y[12], before[12], 0);
  kiwi_live_resume(live);
  assert_false(kiwi_live_paused(live));
  assert_int_equal(kiwi_live_advance(live, 0.5, &err), KIWI_OK);
  assert_int_equal(kiwi_live_read(live, &t, NULL, 0, y, 15, &err), KIWI_OK);
  assert_close(t, 1.0, 1e-15);
  assert_true(y[12] > 1.5 * before[12]);
  kiwi_live_reset(live);
  double x[12];
  assert_int_equal(kiwi_live_read(live, &t, x, 12, y, 15, &err), KIWI_OK);
  assert_true(t == 0.0 && x[3] == 0.0 && y[12] == 0.0);
  assert_int_equal(kiwi_live_advance(live, 0.2, &err), KIWI_OK);
  assert_int_equal(kiwi_live_read(live, &t, x, 12, y, 15, &err), KIWI_OK);
  assert_close(t, 0.2, 1e-15);
  assert_true(y[12] == 0.0 && x[3] == 0.0); /* inputs are zero again */
  kiwi_live_free(live);
  kiwi_params_free(p);
}

typedef struct shared_run {
  kiwi_live *live;
  atomic_int done;
  atomic_int sets;
} shared_run;

static void *producer(void *arg) {
  shared_run *run = arg;
  double u[3];
  for (int k = 0; !atomic_load(&run->done); ++k) {
    u[0] = 12.0 * (k % 3 - 1);
    u[1] = 6.0;
    u[2] = -u[0];
    if (kiwi_live_set_input(run->live, u, 3, NULL) != KIWI_OK) {
      return arg; /* non-NULL: failed */
    }
    if (k % 50 == 49) {
      kiwi_live_pause(run->live);
      kiwi_live_resume(run->live);
    }
    if (k == 500) {
      kiwi_live_reset(run->live);
    }
    atomic_fetch_add(&run->sets, 1);
    sched_yield();
  }
  return NULL;
}

/* A producer thread sets inputs, pauses, resumes and resets while this
 * thread advances and reads: no deadlock, and every read is whole (finite,
 * time never beyond what was advanced). */
static void producer_and_consumer(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  shared_run run;
  run.live = NULL;
  atomic_init(&run.done, 0);
  atomic_init(&run.sets, 0);
  assert_int_equal(kiwi_live_create(&run.live, sys, NULL, NULL), KIWI_OK);
  pthread_t thread;
  assert_int_equal(pthread_create(&thread, NULL, producer, &run), 0);
  double advanced = 0.0;
  /* at least 2000 advances, and on until the producer has been through
   * its reset (set 500) and more: a scheduler may run one thread long
   * before the other (valgrind runs one at a time) */
  for (int k = 0; k < 2000 || atomic_load(&run.sets) < 600; ++k) {
    assert_true(k < 5000000);
    sched_yield();
    kiwi_error err = KIWI_ERROR_INIT;
    assert_int_equal(kiwi_live_advance(run.live, 1e-3, &err), KIWI_OK);
    advanced += 1e-3;
    double t, y[12];
    assert_int_equal(kiwi_live_read(run.live, &t, NULL, 0, y, 12, &err),
                     KIWI_OK);
    assert_true(t >= 0.0 && t <= advanced + 1e-9);
    for (int i = 0; i < 12; ++i) {
      assert_true(isfinite(y[i]));
    }
  }
  atomic_store(&run.done, 1);
  void *result = &run;
  assert_int_equal(pthread_join(thread, &result), 0);
  assert_null(result);
  assert_true(atomic_load(&run.sets) >= 600);
  kiwi_live_free(run.live);
  kiwi_lti_free(sys);
}

/* The extended model started anywhere on the floor: a state and pose set
 * while running is what readers see at once, and the run from it equals
 * kiwi_extended_simulate from that initial state. */
static void starts_from_a_set_state(void **state) {
  (void)state;
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_create_ethon(&p, &err), KIWI_OK);
  kiwi_live *live = NULL;
  assert_int_equal(kiwi_live_create_extended(&live, p, NULL, NULL, &err),
                   KIWI_OK);
  const double u[3] = {6, -3, 2};
  double x0[12] = {0.1, 0.2, 0.3, 1, -2, 3, 0.1, -0.2, 0.05, 0, 0, 0};
  x0[KIWI_EXTENDED_STATE_X] = 1.5;
  x0[KIWI_EXTENDED_STATE_Y] = -2.0;
  x0[KIWI_EXTENDED_STATE_PHI_Z] = 1.0;
  assert_int_equal(kiwi_live_advance(live, 0.05, &err), KIWI_OK); /* moves */
  assert_int_equal(kiwi_live_set_input(live, u, 3, &err), KIWI_OK);
  assert_int_equal(kiwi_live_set_state(live, x0, 12, &err), KIWI_OK);
  double t = -1, x[12], y[15];
  assert_int_equal(kiwi_live_read(live, &t, x, 12, y, 15, &err), KIWI_OK);
  assert_memory_equal(x, x0, sizeof x0);
  assert_true(y[KIWI_EXTENDED_OUTPUT_X] == 1.5);
  assert_true(y[KIWI_EXTENDED_OUTPUT_PHI_Z] == 1.0);
  enum { CHUNKS = 20 };
  static double times[CHUNKS + 1], live_y[(CHUNKS + 1) * 15],
      batch_y[(CHUNKS + 1) * 15];
  double t0 = t;
  for (size_t k = 0; k <= CHUNKS; ++k) {
    if (k > 0) {
      assert_int_equal(kiwi_live_advance(live, 0.01, &err), KIWI_OK);
    }
    assert_int_equal(
        kiwi_live_read(live, &times[k], NULL, 0, live_y + 15 * k, 15, &err),
        KIWI_OK);
    assert_close(times[k] - t0, 0.01 * (double)k, 1e-12);
    times[k] = 0.01 * (double)k;
  }
  kiwi_input in = KIWI_INPUT_INIT;
  in.values = u;
  assert_int_equal(kiwi_extended_simulate(p, NULL, x0, &in, times, CHUNKS + 1,
                                          NULL, batch_y, 15 * (CHUNKS + 1),
                                          NULL, 0, &err),
                   KIWI_OK);
  assert_true(kiwi_test_response_error(live_y, batch_y, 1, 15, CHUNKS + 1) <
              1e-7);
  /* a reset forgets a state set before it */
  assert_int_equal(kiwi_live_set_state(live, x0, 12, &err), KIWI_OK);
  kiwi_live_reset(live);
  assert_int_equal(kiwi_live_advance(live, 0.0, &err), KIWI_OK);
  assert_int_equal(kiwi_live_read(live, &t, x, 12, NULL, 0, &err), KIWI_OK);
  assert_true(t == 0.0 && x[KIWI_EXTENDED_STATE_X] == 0.0);
  /* bad states */
  assert_int_equal(kiwi_live_set_state(live, x0, 9, &err), KIWI_ECOUNT);
  assert_message_has(err.message,
                     "kiwi_live_set_state: 9 values for 12 states");
  x0[10] = (double)NAN;
  assert_int_equal(kiwi_live_set_state(live, x0, 12, &err), KIWI_EARG);
  assert_message_has(err.message, "x[10] is not finite");
  assert_int_equal(kiwi_live_set_state(NULL, x0, 12, &err), KIWI_EARG);
  assert_int_equal(kiwi_live_set_state(live, NULL, 12, &err), KIWI_EARG);
  kiwi_live_free(live);
  kiwi_params_free(p);
}

static void bad_arguments(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  kiwi_live *live = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_live_create(&live, NULL, NULL, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_live_create: sys is NULL");
  assert_int_equal(kiwi_live_create(NULL, sys, NULL, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_live_create: out is NULL");
  kiwi_sim_options bad = KIWI_SIM_OPTIONS_INIT;
  bad.rtol = -1.0;
  assert_int_equal(kiwi_live_create(&live, sys, &bad, &err), KIWI_EARG);
  assert_message_has(err.message, "finite rtol > 0");
  assert_null(live);
  assert_int_equal(kiwi_live_create_extended(&live, NULL, NULL, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "kiwi_live_create_extended: params is NULL");
  assert_int_equal(kiwi_live_create(&live, sys, NULL, &err), KIWI_OK);
  double u[3] = {1, 2, (double)NAN};
  assert_int_equal(kiwi_live_set_input(live, u, 3, &err), KIWI_EARG);
  assert_message_has(err.message, "u[2] is not finite");
  assert_int_equal(kiwi_live_set_input(live, u, 2, &err), KIWI_ECOUNT);
  assert_message_has(err.message, "2 inputs given, the system has 3");
  assert_int_equal(kiwi_live_advance(live, -1.0, &err), KIWI_EARG);
  assert_message_has(err.message, "need a finite dt >= 0");
  assert_int_equal(kiwi_live_advance(live, (double)INFINITY, &err), KIWI_EARG);
  double x[9];
  assert_int_equal(kiwi_live_read(live, NULL, x, 8, NULL, 0, &err), KIWI_ESIZE);
  assert_message_has(err.message, "need x_capacity >= 9");
  assert_int_equal(kiwi_live_read(NULL, NULL, NULL, 0, NULL, 0, &err),
                   KIWI_EARG);
  kiwi_live_pause(NULL); /* harmless */
  kiwi_live_reset(NULL);
  assert_false(kiwi_live_paused(NULL));
  kiwi_live_free(NULL);
  kiwi_live_free(live);
  kiwi_lti_free(sys);
}

/* An input the model cannot integrate (1e308 V) fails that advance only:
 * the simulation goes back to its last good state and input and goes on.
 * An advance below the clock's resolution moves the time alone. */
static void survives_bad_inputs(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  kiwi_live *live = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_live_create(&live, sys, NULL, &err), KIWI_OK);
  const double good[3] = {1, 0, 0}, huge[3] = {1e308, 0, 0};
  assert_int_equal(kiwi_live_set_input(live, good, 3, &err), KIWI_OK);
  assert_int_equal(kiwi_live_advance(live, 0.01, &err), KIWI_OK);
  double t = 0.0, y[12], before[12];
  assert_int_equal(kiwi_live_read(live, &t, NULL, 0, before, 12, &err),
                   KIWI_OK);
  assert_int_equal(kiwi_live_set_input(live, huge, 3, &err), KIWI_OK);
  assert_int_equal(kiwi_live_advance(live, 0.01, &err), KIWI_ENUMERIC);
  assert_message_has(err.message, "kiwi_live_advance: CVODE");
  assert_int_equal(kiwi_live_read(live, &t, NULL, 0, y, 12, &err), KIWI_OK);
  assert_close(t, 0.01, 0);
  assert_array_close(y, before, 12, 0.0);
  /* on with the good input: the same as if 1e308 had never come */
  int status = kiwi_live_advance(live, 0.01, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  assert_int_equal(kiwi_live_read(live, &t, NULL, 0, y, 12, &err), KIWI_OK);
  assert_close(t, 0.02, 1e-15);
  assert_true(y[3] > before[3] && isfinite(y[3])); /* dphi_1 still rising */
  /* too small to integrate: the time moves, nothing fails */
  assert_int_equal(kiwi_live_advance(live, 1e-320, &err), KIWI_OK);
  kiwi_live_free(live);
  assert_int_equal(kiwi_live_create(&live, sys, NULL, &err), KIWI_OK);
  assert_int_equal(kiwi_live_advance(live, 1e-320, &err), KIWI_OK);
  assert_int_equal(kiwi_live_read(live, &t, NULL, 0, y, 12, &err), KIWI_OK);
  assert_true(t == 1e-320);
  kiwi_live_free(live);
  kiwi_lti_free(sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(survives_bad_inputs),
      cmocka_unit_test(chunks_equal_batch),
      cmocka_unit_test(pause_resume_reset),
      cmocka_unit_test(producer_and_consumer),
      cmocka_unit_test(starts_from_a_set_state),
      cmocka_unit_test(bad_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
