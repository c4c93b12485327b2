/*
 * Thread safety: several threads at once, each with its own parameters,
 * model, analyses, sampled model, real-time stepper and CVODE simulation.
 * The library keeps no global mutable state, so every thread must get,
 * bit for bit, what the same work gives on one thread. Run under
 * ThreadSanitizer in CI (-DKIWI_SANITIZE=thread -DKIWI_CLONES=OFF), which
 * also checks the data-race freedom of the live-mode test. With a BLAS
 * that is not thread-safe (a single-threaded OpenBLAS, kiwi/blas.h) the
 * tests say so and skip; kiwi_blas_thread_safe is checked beside them.
 */
#include <pthread.h>
#include <string.h>

#include "kiwi.h"
#include "test_util.h"
#include "../needs_slicot.h"

enum { THREADS = 4, ROUNDS = 3, STEPS = 2000, SAMPLES = 6 };

/* Everything one piece of work computes, compared bit for bit. */
typedef struct results {
  double poles[18], zeros[18], magnitude[36 * 8], phase[36 * 8];
  double sampled[81], tustin[81], stepped[12], simulated[SAMPLES * 12];
  size_t zero_count;
  int controllable, observable;
} results;

/* The work of one robot, its mass set by `robot` so that threads differ. */
static int work(int robot, results *r) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *params = NULL;
  kiwi_lti *sys = NULL, *zoh = NULL, *tustin = NULL;
  kiwi_transfer *transfer = NULL;
  kiwi_stepper *stepper = NULL;
  memset(r, 0, sizeof *r);
  int status = kiwi_params_create_ethon(&params, &err);
  if (status == KIWI_OK) {
    status = kiwi_params_set(params, "m_r", 30.0 + 5.0 * robot, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_model_create(&sys, params, &err);
  }
  kiwi_structure structure = KIWI_STRUCTURE_INIT;
  if (status == KIWI_OK) {
    status = kiwi_lti_structure(sys, NULL, &structure, &err);
    r->controllable = structure.controllable;
    r->observable = structure.observable;
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_poles(sys, r->poles, 9, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_zeros(sys, NULL, r->zeros, 9, &r->zero_count, NULL, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_transfer_create(&transfer, sys, NULL, &err);
  }
  double w[8];
  if (status == KIWI_OK) {
    status = kiwi_grid_logspace(w, 8, 0.1, 1e4, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_bode(sys, w, 8, r->magnitude, r->phase, 36 * 8, &err);
  }
  kiwi_c2d_options options;
  kiwi_c2d_options_init(&options, KIWI_C2D_OPTIONS_VERSION);
  if (status == KIWI_OK) {
    status = kiwi_lti_c2d(&zoh, sys, 1e-3, &options, &err);
  }
  options.method = KIWI_C2D_TUSTIN;
  if (status == KIWI_OK) {
    status = kiwi_lti_c2d(&tustin, sys, 1e-3, &options, &err);
  }
  if (status == KIWI_OK) {
    memcpy(r->sampled, kiwi_lti_data(zoh, KIWI_LTI_A), sizeof r->sampled);
    memcpy(r->tustin, kiwi_lti_data(tustin, KIWI_LTI_A), sizeof r->tustin);
    status = kiwi_stepper_create(&stepper, zoh, &err);
  }
  if (status == KIWI_OK) {
    for (int k = 0; k < STEPS; ++k) {
      const double u[3] = {12.0 * sin(1e-3 * k), 6.0, -6.0};
      kiwi_stepper_step(stepper, u, r->stepped);
    }
    const double volts[3] = {12.0, 0.0, -12.0};
    const double t[SAMPLES] = {0.0, 0.05, 0.1, 0.2, 0.3, 0.5};
    kiwi_input input = kiwi_input_constant(volts);
    status = kiwi_lti_simulate(
        sys, NULL, &input, t, SAMPLES, NULL, r->simulated,
        sizeof r->simulated / sizeof *r->simulated, NULL, 0, &err);
  }
  if (status != KIWI_OK) {
    print_error("robot %d: %s\n", robot, err.message);
  }
  kiwi_stepper_free(stepper);
  kiwi_transfer_free(transfer);
  kiwi_lti_free(tustin);
  kiwi_lti_free(zoh);
  kiwi_lti_free(sys);
  kiwi_params_free(params);
  return status;
}

typedef struct worker {
  pthread_t thread;
  int robot;
  const results *expected;
  int status, mismatches;
} worker;

static void *run_worker(void *arg) {
  worker *w = arg;
  results r;
  for (int round = 0; round < ROUNDS; ++round) {
    w->status = work(w->robot, &r);
    if (w->status != KIWI_OK) {
      return NULL;
    }
    w->mismatches += memcmp(&r, w->expected, sizeof r) != 0;
  }
  return NULL;
}

/* A single-threaded OpenBLAS corrupts concurrent calls (kiwi/blas.h):
 * nothing of the library's to test there. */
static int blas_allows_threads(void) {
  if (!kiwi_blas_thread_safe()) {
    print_message("skipped: the loaded BLAS (%s) is not thread-safe\n",
                  kiwi_blas_name());
    return 0;
  }
  return 1;
}

static void threads_agree_with_one_thread(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  if (!blas_allows_threads()) {
    skip();
  }
  static results expected[THREADS];
  for (int k = 0; k < THREADS; ++k) {
    assert_int_equal(work(k, &expected[k]), KIWI_OK);
  }
  assert_true(expected[0].controllable && expected[0].observable);
  /* different robots really differ, so a mix-up would show */
  assert_true(expected[0].poles[8] != expected[1].poles[8] ||
              expected[0].poles[6] != expected[1].poles[6]);
  worker workers[THREADS];
  for (int k = 0; k < THREADS; ++k) {
    workers[k] = (worker){.robot = k, .expected = &expected[k]};
    assert_int_equal(
        pthread_create(&workers[k].thread, NULL, run_worker, &workers[k]), 0);
  }
  for (int k = 0; k < THREADS; ++k) {
    assert_int_equal(pthread_join(workers[k].thread, NULL), 0);
  }
  for (int k = 0; k < THREADS; ++k) {
    assert_int_equal(workers[k].status, KIWI_OK);
    assert_int_equal(workers[k].mismatches, 0);
  }
}

/* One model shared read-only by all threads (const use is documented as
 * safe), each with its own stepper and simulation. */
static void *shared_reader(void *arg) {
  const kiwi_lti *sys = arg;
  kiwi_lti *zoh = NULL;
  kiwi_stepper *stepper = NULL;
  double poles[18], y[12] = {0};
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_lti_poles(sys, poles, 9, &err);
  if (status == KIWI_OK) {
    status = kiwi_lti_c2d(&zoh, sys, 1e-3, NULL, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_stepper_create(&stepper, zoh, &err);
  }
  if (status == KIWI_OK) {
    const double u[3] = {1.0, 2.0, 3.0};
    for (int k = 0; k < STEPS; ++k) {
      kiwi_stepper_step(stepper, u, y);
    }
  }
  kiwi_stepper_free(stepper);
  kiwi_lti_free(zoh);
  return status == KIWI_OK && isfinite(y[0]) ? arg : NULL;
}

static void one_model_read_by_many(void **state) {
  (void)state;
  if (!blas_allows_threads()) {
    skip();
  }
  kiwi_lti *sys = kiwi_test_model(NULL);
  pthread_t threads[THREADS];
  for (int k = 0; k < THREADS; ++k) {
    assert_int_equal(pthread_create(&threads[k], NULL, shared_reader, sys), 0);
  }
  for (int k = 0; k < THREADS; ++k) {
    void *result = NULL;
    assert_int_equal(pthread_join(threads[k], &result), 0);
    assert_ptr_equal(result, sys);
  }
  kiwi_lti_free(sys);
}

/* The reference BLAS is thread-safe; a single-threaded OpenBLAS says it is
 * not (CI runs the suite with both). */
static void blas_is_asked(void **state) {
  (void)state;
  const char *name = kiwi_blas_name();
  assert_non_null(name);
  if (strstr(name, "SINGLE_THREADED") != NULL) {
    assert_false(kiwi_blas_thread_safe());
  } else if (strncmp(name, "OpenBLAS", 8) != 0) {
    assert_true(kiwi_blas_thread_safe());
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(blas_is_asked),
      cmocka_unit_test(threads_agree_with_one_thread),
      cmocka_unit_test(one_model_read_by_many),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
