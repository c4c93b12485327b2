/*
 * The real-time stepper, the batch, and discrete responses: equal to the
 * defining recursion, to closed forms, and free of allocation in the step
 * (counted: this test links the static library with malloc wrapped).
 */
#include <stdlib.h>
#include <string.h>

#include "kiwi.h"
#include "test_util.h"

/* ---- allocation counting (-Wl,--wrap=malloc,...) ---------------------- */
void *__real_malloc(size_t size);
void *__real_calloc(size_t count, size_t size);
void *__real_realloc(void *p, size_t size);
void __real_free(void *p);
void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t count, size_t size);
void *__wrap_realloc(void *p, size_t size);
void __wrap_free(void *p);

static long allocations;
void *__wrap_malloc(size_t size) {
  ++allocations;
  return __real_malloc(size);
}
void *__wrap_calloc(size_t count, size_t size) {
  ++allocations;
  return __real_calloc(count, size);
}
void *__wrap_realloc(void *p, size_t size) {
  ++allocations;
  return __real_realloc(p, size);
}
void __wrap_free(void *p) {
  if (p != NULL) {
    ++allocations;
  }
  __real_free(p);
}

static kiwi_lti *ethon_zoh(double ts) {
  kiwi_lti *sys = kiwi_test_model(NULL), *d = NULL;
  assert_int_equal(kiwi_lti_c2d(&d, sys, ts, NULL, NULL), KIWI_OK);
  kiwi_lti_free(sys);
  return d;
}

/* y = C x + D u, x = A x + B u, written out naively */
static void reference_step(const kiwi_lti *sys, double *x, const double *u,
                           double *y) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A),
               *B = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C),
               *D = kiwi_lti_data(sys, KIWI_LTI_D);
  double next[64];
  for (size_t i = 0; i < p; ++i) {
    y[i] = 0.0;
    for (size_t j = 0; j < n; ++j)
      y[i] += C[i * n + j] * x[j];
    for (size_t j = 0; j < m; ++j)
      y[i] += D[i * m + j] * u[j];
  }
  for (size_t i = 0; i < n; ++i) {
    next[i] = 0.0;
    for (size_t j = 0; j < n; ++j)
      next[i] += A[i * n + j] * x[j];
    for (size_t j = 0; j < m; ++j)
      next[i] += B[i * m + j] * u[j];
  }
  memcpy(x, next, n * sizeof(double));
}

static void matches_the_recursion(void **state) {
  (void)state;
  kiwi_lti *d = ethon_zoh(1e-3);
  kiwi_stepper *st = NULL;
  assert_int_equal(kiwi_stepper_create(&st, d, NULL), KIWI_OK);
  assert_int_equal(kiwi_stepper_state_count(st), 9);
  assert_int_equal(kiwi_stepper_input_count(st), 3);
  assert_int_equal(kiwi_stepper_output_count(st), 12);
  double x[9] = {0}, y[12], y_ref[12];
  for (int k = 0; k < 2000; ++k) {
    double u[3] = {24.0 * sin(0.01 * k), k < 1000 ? 12.0 : -5.0,
                   6.0 * cos(0.037 * k)};
    kiwi_stepper_step(st, u, y);
    reference_step(d, x, u, y_ref);
    for (int i = 0; i < 12; ++i) {
      assert_close(y[i], y_ref[i], 1e-12);
    }
  }
  for (int i = 0; i < 9; ++i) {
    assert_close(kiwi_stepper_state(st)[i], x[i], 1e-12);
  }
  /* reset, to zero and to a given state */
  kiwi_stepper_reset(st, NULL);
  assert_true(kiwi_stepper_state(st)[4] == 0.0);
  const double x0[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  kiwi_stepper_reset(st, x0);
  const double zero[3] = {0, 0, 0};
  kiwi_stepper_step(st, zero, y);
  for (int i = 0; i < 9; ++i) {
    assert_true(y[i] == x0[i]); /* the first nine outputs copy the state */
  }
  kiwi_stepper_step(st, zero, NULL); /* y may be NULL */
  kiwi_stepper_free(st);
  kiwi_lti_free(d);
}

/* kiwi_stepper_output reads y = C x + D u of the current state, equal to
 * what the next step writes and to the naive C x + D u, without moving the
 * state; on zoh (D = 0) and Tustin (D != 0, no output a copy) models. */
static void output_without_a_step(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  kiwi_c2d_options tustin;
  assert_int_equal(kiwi_c2d_options_init(&tustin, KIWI_C2D_OPTIONS_VERSION),
                   KIWI_OK);
  tustin.method = KIWI_C2D_TUSTIN;
  kiwi_lti *models[2] = {ethon_zoh(1e-3), NULL};
  assert_int_equal(kiwi_lti_c2d(&models[1], sys, 1e-3, &tustin, NULL), KIWI_OK);
  for (int which = 0; which < 2; ++which) {
    kiwi_stepper *st = NULL;
    assert_int_equal(kiwi_stepper_create(&st, models[which], NULL), KIWI_OK);
    double x[9] = {0}, y_ref[12], y_read[12], y_step[12], scratch[9];
    for (int k = 0; k < 200; ++k) {
      double u[3] = {10.0 * sin(0.05 * k), 3.0, -2.0 * cos(0.02 * k)};
      long before = allocations;
      kiwi_stepper_output(st, u, y_read);
      assert_int_equal(allocations, before);
      memcpy(scratch, x, sizeof x);
      reference_step(models[which], scratch, u, y_ref); /* y of x, u */
      kiwi_stepper_step(st, u, y_step);
      for (int i = 0; i < 12; ++i) {
        assert_close(y_read[i], y_ref[i], 1e-12);
        assert_close(y_read[i], y_step[i], 1e-12);
      }
      memcpy(x, scratch, sizeof x);
    }
    if (which == 0) { /* D = 0: u may be NULL */
      double y_null[12];
      kiwi_stepper_output(st, NULL, y_null);
      const double zero[3] = {0, 0, 0};
      kiwi_stepper_output(st, zero, y_read);
      assert_memory_equal(y_null, y_read, sizeof y_read);
    }
    kiwi_stepper_free(st);
    kiwi_lti_free(models[which]);
  }
  kiwi_lti_free(sys);
}

/* A first-order lag x' = -x / tau + u / tau, y = x: its zoh step response
 * is exactly 1 - e^(-kT / tau) at the sampling instants. */
static void step_equals_continuous_at_samples(void **state) {
  (void)state;
  double tau = 0.05, T = 0.01;
  const double A[1] = {-1.0 / tau}, B[1] = {1.0 / tau}, C[1] = {1.0};
  kiwi_lti *sys = NULL, *d = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 1, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  assert_int_equal(kiwi_lti_c2d(&d, sys, T, NULL, NULL), KIWI_OK);
  double y[50];
  assert_int_equal(kiwi_lti_dstep(d, 50, y, 50, NULL), KIWI_OK);
  for (int k = 0; k < 50; ++k) {
    assert_close(y[k], 1.0 - exp(-k * T / tau), 1e-14);
  }
  /* an underdamped oscillator: y(t) = 1 - e^(-t)(cos 2t + sin(2t) / 2) */
  const double A2[4] = {0, 1, -5, -2}, B2[2] = {0, 5}, C2[2] = {1, 0};
  kiwi_lti *osc = NULL, *od = NULL;
  assert_int_equal(kiwi_lti_create(&osc, 2, 1, 1, 0.0, A2, B2, C2, NULL, NULL),
                   KIWI_OK);
  assert_int_equal(kiwi_lti_c2d(&od, osc, 0.1, NULL, NULL), KIWI_OK);
  assert_int_equal(kiwi_lti_dstep(od, 50, y, 50, NULL), KIWI_OK);
  for (int k = 0; k < 50; ++k) {
    double t = 0.1 * k;
    assert_close(y[k], 1.0 - exp(-t) * (cos(2 * t) + sin(2 * t) / 2.0), 1e-13);
  }
  kiwi_lti_free(od);
  kiwi_lti_free(osc);
  kiwi_lti_free(d);
  kiwi_lti_free(sys);
}

/* The Kiwi model: its discrete step from u_1 reaches the steady wheel
 * speed of 0.013029 rad/s per V; the impulse shows the cross effect. */
static void kiwi_responses(void **state) {
  (void)state;
  kiwi_lti *d = ethon_zoh(1e-3);
  size_t steps = 1000; /* 1 s: thirty mechanical time constants */
  double *y = malloc(3 * 12 * steps * sizeof(double));
  assert_non_null(y);
  assert_int_equal(kiwi_lti_dstep(d, steps, y, 3 * 12 * steps, NULL), KIWI_OK);
  /* [input][output][step]: input 0, output 3 (dphi_1), last step */
  assert_close(y[(0 * 12 + 3) * steps + steps - 1], 0.0130293, 1e-5);
  assert_close(y[(0 * 12 + 4) * steps + steps - 1], 0.0, 1e-9);
  assert_close(y[(1 * 12 + 4) * steps + steps - 1], 0.0130293, 1e-5);
  /* v_xi from u_2 stays 0 all the way */
  for (size_t k = 0; k < steps; ++k) {
    assert_true(fabs(y[(1 * 12 + 9) * steps + k]) < 1e-18);
  }
  assert_int_equal(kiwi_lti_dimpulse(d, steps, y, 3 * 12 * steps, NULL),
                   KIWI_OK);
  double main_peak = 0.0, cross_peak = 0.0;
  for (size_t k = 0; k < steps; ++k) {
    main_peak = fmax(main_peak, fabs(y[(0 * 12 + 3) * steps + k]));
    cross_peak = fmax(cross_peak, fabs(y[(0 * 12 + 4) * steps + k]));
  }
  /* docs/model.md section 7: the cross effect peaks at about 8 % */
  assert_close(cross_peak / main_peak, 0.08, 0.15);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_dstep(d, steps, y, 10, &err), KIWI_ESIZE);
  assert_message_has(err.message, "kiwi_lti_dstep: y holds 10 doubles");
  assert_int_equal(kiwi_lti_dstep(d, steps, NULL, 0, &err),
                   (int)(3 * 12 * steps)); /* size query */
  assert_int_equal(kiwi_lti_dstep(d, 0, y, 10, &err), KIWI_EARG);
  free(y);
  kiwi_lti_free(d);
}

static void dlsim_matches_stepper(void **state) {
  (void)state;
  kiwi_lti *d = ethon_zoh(1e-3);
  double u[300], y[1200], xf[9], y2[12];
  for (int k = 0; k < 300; ++k) {
    u[k] = sin(0.1 * k) * (k % 3 + 1);
  }
  const double x0[9] = {0.1, 0, 0, 1, 2, 3, 0, 0, 0};
  assert_int_equal(kiwi_lti_dlsim(d, x0, u, 100, y, sizeof y / sizeof *y, xf,
                                  sizeof xf / sizeof *xf, NULL),
                   KIWI_OK);
  kiwi_stepper *st = NULL;
  assert_int_equal(kiwi_stepper_create(&st, d, NULL), KIWI_OK);
  kiwi_stepper_reset(st, x0);
  for (int k = 0; k < 100; ++k) {
    kiwi_stepper_step(st, u + 3 * k, y2);
    for (int i = 0; i < 12; ++i) {
      assert_true(y2[i] == y[12 * k + i]);
    }
  }
  assert_memory_equal(xf, kiwi_stepper_state(st), sizeof xf);
  kiwi_error err = KIWI_ERROR_INIT;
  u[7] = (double)NAN;
  assert_int_equal(
      kiwi_lti_dlsim(d, NULL, u, 100, y, sizeof y / sizeof *y, NULL, 0, &err),
      KIWI_EARG);
  assert_message_has(err.message, "kiwi_lti_dlsim: u[2][1] is not finite");
  kiwi_stepper_free(st);
  kiwi_lti_free(d);
}

/* Each copy of a batch is the stepper run alone. */
static void batch_equals_steppers(void **state) {
  (void)state;
  kiwi_lti *d = ethon_zoh(1e-3);
  enum { COPIES = 7, STEPS = 300 };
  kiwi_batch *b = NULL;
  assert_int_equal(kiwi_batch_create(&b, d, COPIES, NULL), KIWI_OK);
  assert_int_equal(kiwi_batch_copy_count(b), COPIES);
  kiwi_stepper *st[COPIES];
  for (int c = 0; c < COPIES; ++c) {
    assert_int_equal(kiwi_stepper_create(&st[c], d, NULL), KIWI_OK);
  }
  double u[3 * COPIES], y[12 * COPIES], u1[3], y1[12];
  for (int k = 0; k < STEPS; ++k) {
    for (int c = 0; c < COPIES; ++c) {
      for (int j = 0; j < 3; ++j) {
        u[j * COPIES + c] = sin(0.01 * k * (c + 1) + j);
      }
    }
    kiwi_batch_step(b, u, y);
    for (int c = 0; c < COPIES; ++c) {
      for (int j = 0; j < 3; ++j) {
        u1[j] = u[j * COPIES + c];
      }
      kiwi_stepper_step(st[c], u1, y1);
      for (int i = 0; i < 12; ++i) {
        assert_close(y[i * COPIES + c], y1[i], 1e-13);
      }
    }
  }
  kiwi_batch_reset(b);
  assert_true(kiwi_batch_states(b)[5 * COPIES + 3] == 0.0);
  for (int c = 0; c < COPIES; ++c) {
    kiwi_stepper_free(st[c]);
  }
  kiwi_batch_free(b);
  kiwi_lti_free(d);
}

/* kiwi_stepper_run (which steps the Kiwi model in its own loop) gives
 * kiwi_stepper_step's outputs and final state bit for bit, and leaves
 * kiwi_stepper_output where a step would. */
static void run_equals_steps(void **state) {
  (void)state;
  kiwi_lti *d = ethon_zoh(1e-3);
  enum { STEPS = 500 };
  static double u[3 * STEPS], y_run[12 * STEPS], y_step[12 * STEPS];
  for (int k = 0; k < 3 * STEPS; ++k) {
    u[k] = 12.0 * sin(0.01 * k);
  }
  kiwi_stepper *a = NULL, *b = NULL;
  assert_int_equal(kiwi_stepper_create(&a, d, NULL), KIWI_OK);
  assert_int_equal(kiwi_stepper_create(&b, d, NULL), KIWI_OK);
  const double x0[9] = {0.1, -0.2, 0.3, 1.0, -2.0, 0.5, 0.01, 0.02, -0.03};
  kiwi_stepper_reset(a, x0);
  kiwi_stepper_reset(b, x0);
  kiwi_stepper_run(a, u, y_run, STEPS / 2);
  kiwi_stepper_run(a, u + 3 * (STEPS / 2), y_run + 12 * (STEPS / 2),
                   STEPS - STEPS / 2);
  for (int k = 0; k < STEPS; ++k) {
    kiwi_stepper_step(b, u + 3 * k, y_step + 12 * k);
  }
  assert_memory_equal(y_run, y_step, sizeof y_run);
  assert_memory_equal(kiwi_stepper_state(a), kiwi_stepper_state(b),
                      9 * sizeof(double));
  double ya[12], yb[12];
  kiwi_stepper_output(a, u, ya);
  kiwi_stepper_output(b, u, yb);
  assert_memory_equal(ya, yb, sizeof ya);
  kiwi_stepper_run(a, u, NULL, 3); /* no outputs wanted */
  kiwi_stepper_run(b, u, NULL, 3);
  assert_memory_equal(kiwi_stepper_state(a), kiwi_stepper_state(b),
                      9 * sizeof(double));
  kiwi_stepper_free(a);
  kiwi_stepper_free(b);
  kiwi_lti_free(d);
}

/* A copy's result does not depend on where it sits: 31 copies run in a
 * tile of 16, one of 8, one of 4 and three alone; all driven alike, they
 * agree bit for bit, and with the same copy in a batch of one. */
static void batch_tiles_agree(void **state) {
  (void)state;
  kiwi_lti *d = ethon_zoh(1e-3);
  enum { COPIES = 31, STEPS = 200 };
  kiwi_batch *b = NULL, *one = NULL;
  assert_int_equal(kiwi_batch_create(&b, d, COPIES, NULL), KIWI_OK);
  assert_int_equal(kiwi_batch_create(&one, d, 1, NULL), KIWI_OK);
  static double u[3 * COPIES], y[12 * COPIES];
  double u1[3], y1[12];
  for (int k = 0; k < STEPS; ++k) {
    for (int j = 0; j < 3; ++j) {
      u1[j] = 12.0 * sin(0.05 * k + j);
      for (int c = 0; c < COPIES; ++c) {
        u[j * COPIES + c] = u1[j];
      }
    }
    kiwi_batch_step(b, u, y);
    kiwi_batch_step(one, u1, y1);
    for (int c = 0; c < COPIES; ++c) {
      for (int i = 0; i < 12; ++i) {
        assert_true(y[i * COPIES + c] == y1[i]);
      }
    }
  }
  kiwi_batch_free(one);
  kiwi_batch_free(b);
  kiwi_lti_free(d);
}

/* The responses run side by side (three inputs at once) equal the
 * one-input sequence responses of kiwi_lti_dlsim to rounding. */
static void responses_equal_dlsim(void **state) {
  (void)state;
  kiwi_lti *d = ethon_zoh(1e-3);
  enum { STEPS = 700 };
  static double y[3 * 12 * STEPS], u[3 * STEPS], one[12 * STEPS];
  for (int pulse = 0; pulse < 2; ++pulse) {
    assert_int_equal(pulse ? kiwi_lti_dimpulse(d, STEPS, y, sizeof y / 8, NULL)
                           : kiwi_lti_dstep(d, STEPS, y, sizeof y / 8, NULL),
                     KIWI_OK);
    static double all[3 * 12 * STEPS]; /* dlsim's, [input][step][output] */
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < STEPS; ++k) {
        for (int q = 0; q < 3; ++q) {
          u[3 * k + q] = q == j && (!pulse || k == 0) ? 1.0 : 0.0;
        }
      }
      assert_int_equal(
          kiwi_lti_dlsim(d, NULL, u, STEPS, one, 12 * STEPS, NULL, 0, NULL),
          KIWI_OK);
      memcpy(all + j * 12 * STEPS, one, sizeof one);
    }
    /* each output against its largest value over every input: v_xi from
     * u_2 is zero by symmetry, 1e-20 of rounding noise in one of them */
    for (int i = 0; i < 12; ++i) {
      double scale = 0.0;
      for (int q = 0; q < 3 * STEPS; ++q) {
        scale = fmax(scale, fabs(all[12 * q + i]));
      }
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < STEPS; ++k) {
          assert_true(fabs(y[(j * 12 + i) * STEPS + k] -
                           all[(j * STEPS + k) * 12 + i]) <= 1e-14 * scale);
        }
      }
    }
  }
  kiwi_lti_free(d);
}

/* A saved kiwi_batch_states pointer shows every step's state, and writes
 * through it count (it used to go stale: two buffers swapped); one copy's
 * state in and out; NULL handles are harmless. */
static void batch_state_is_stable(void **state) {
  (void)state;
  kiwi_lti *d = ethon_zoh(1e-3);
  enum { COPIES = 3 };
  kiwi_batch *b = NULL;
  kiwi_stepper *st = NULL;
  assert_int_equal(kiwi_batch_create(&b, d, COPIES, NULL), KIWI_OK);
  assert_int_equal(kiwi_stepper_create(&st, d, NULL), KIWI_OK);
  double *x = kiwi_batch_states(b);
  const double x0[9] = {0.1, 0, 0, 1, 2, 3, 0.5, 0, -0.5};
  for (int i = 0; i < 9; ++i) {
    x[i * COPIES + 1] = x0[i]; /* copy 1, through the saved pointer */
  }
  kiwi_stepper_reset(st, x0);
  double u[3 * COPIES] = {0}, u1[3] = {0}, got[9];
  for (int k = 0; k < 5; ++k) {
    kiwi_batch_step(b, u, NULL);
    kiwi_stepper_step(st, u1, NULL);
    assert_true(kiwi_batch_states(b) == x);
    for (int i = 0; i < 9; ++i) {
      assert_close(x[i * COPIES + 1], kiwi_stepper_state(st)[i], 1e-14);
    }
  }
  assert_int_equal(kiwi_batch_get_state(b, 1, got, 9, NULL), KIWI_OK);
  assert_array_close(got, kiwi_stepper_state(st), 9, 1e-14);
  assert_int_equal(kiwi_batch_set_state(b, 2, x0, 9, NULL), KIWI_OK);
  assert_true(x[4 * COPIES + 2] == 2.0);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_batch_get_state(b, 3, got, 9, &err), KIWI_EARG);
  assert_message_has(err.message, "copy 3 of 3");
  assert_int_equal(kiwi_batch_get_state(b, 0, got, 8, &err), KIWI_ESIZE);
  const double bad[9] = {0, 0, 0, (double)NAN, 0, 0, 0, 0, 0};
  assert_int_equal(kiwi_batch_set_state(b, 0, bad, 9, &err), KIWI_EARG);
  assert_message_has(err.message, "x[3] is not finite");
  /* NULL handles: accessors and resets return quietly */
  kiwi_stepper_reset(NULL, NULL);
  kiwi_batch_reset(NULL);
  assert_null(kiwi_batch_states(NULL));
  assert_int_equal(kiwi_batch_copy_count(NULL), 0);
  assert_null(kiwi_stepper_state(NULL));
  assert_int_equal(kiwi_stepper_state_count(NULL), 0);
  assert_int_equal(kiwi_stepper_input_count(NULL), 0);
  assert_int_equal(kiwi_stepper_output_count(NULL), 0);
  assert_int_equal(kiwi_batch_get_state(NULL, 0, got, 9, &err), KIWI_EARG);
  assert_int_equal(kiwi_c2d_method_parse("zoh", NULL, &err), KIWI_EARG);
  assert_message_has(err.message, "method is NULL");
  kiwi_stepper_free(st);
  kiwi_batch_free(b);
  kiwi_lti_free(d);
}

/* No allocation in kiwi_stepper_step, kiwi_stepper_run, kiwi_batch_step. */
static void steps_do_not_allocate(void **state) {
  (void)state;
  kiwi_lti *d = ethon_zoh(1e-3);
  kiwi_stepper *st = NULL;
  kiwi_batch *b = NULL;
  assert_int_equal(kiwi_stepper_create(&st, d, NULL), KIWI_OK);
  assert_int_equal(kiwi_batch_create(&b, d, 64, NULL), KIWI_OK);
  double u[3 * 64] = {1.0, 2.0, 3.0}, y[12 * 64], us[30] = {1.0}, ys[120];
  long before = allocations;
  assert_true(before > 0); /* the wrapping works: creation allocated */
  for (int k = 0; k < 10000; ++k) {
    kiwi_stepper_step(st, u, y);
  }
  kiwi_stepper_run(st, us, ys, 10);
  kiwi_stepper_reset(st, NULL);
  for (int k = 0; k < 1000; ++k) {
    kiwi_batch_step(b, u, y);
  }
  assert_int_equal(allocations, before);
  kiwi_batch_free(b);
  kiwi_stepper_free(st);
  kiwi_lti_free(d);
}

static void bad_arguments(void **state) {
  (void)state;
  const double A[1] = {-1}, B[1] = {1}, C[1] = {1};
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 1, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  kiwi_stepper *st = (kiwi_stepper *)&st;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_stepper_create(&st, sys, &err), KIWI_EARG);
  assert_null(st);
  assert_message_has(err.message, "the system is continuous (ts = 0)");
  kiwi_batch *b = NULL;
  assert_int_equal(kiwi_batch_create(&b, sys, 0, &err), KIWI_EARG);
  assert_message_has(err.message, "copies = 0");
  assert_int_equal(kiwi_stepper_create(&st, NULL, &err), KIWI_EARG);
  kiwi_stepper_free(NULL);
  kiwi_batch_free(NULL);
  kiwi_lti_free(sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(matches_the_recursion),
      cmocka_unit_test(step_equals_continuous_at_samples),
      cmocka_unit_test(kiwi_responses),
      cmocka_unit_test(dlsim_matches_stepper),
      cmocka_unit_test(output_without_a_step),
      cmocka_unit_test(batch_equals_steppers),
      cmocka_unit_test(batch_tiles_agree),
      cmocka_unit_test(run_equals_steps),
      cmocka_unit_test(responses_equal_dlsim),
      cmocka_unit_test(batch_state_is_stable),
      cmocka_unit_test(steps_do_not_allocate),
      cmocka_unit_test(bad_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
