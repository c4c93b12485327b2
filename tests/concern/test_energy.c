/*
 * Energy balance of docs/model.md section 4. With
 *   E = 1/2 sum L_i i_i^2 + 1/2 phi'^T (Theta / n + M) phi'
 * the model must give
 *   dE/dt = sum u_i i_i - sum R_i i_i^2 - phi'^T (B / n) phi'
 *           + sum (kt_i - ke_i) / n  i_i phi_i'
 * (the last term vanishes when kt_i = ke_i in SI). Checked pointwise at
 * random states and along a trajectory integrated by the implicit midpoint
 * rule, which carries a quadratic balance over exactly to each step.
 */
#include <lapacke.h>
#include <stdlib.h>

#include "kiwi.h"
#include "test_util.h"

#ifndef KIWI_SOURCE_DIR
#error "KIWI_SOURCE_DIR must name the source tree"
#endif

typedef struct robot {
  kiwi_params *params;
  kiwi_lti *sys;
  double Q[81]; /* E = 1/2 x^T Q x */
  double R[3], Bv[3], kt[3], ke[3], n;
} robot;

static double value(const kiwi_params *p, const char *name, int wheel) {
  char full[16];
  if (wheel > 0) {
    snprintf(full, sizeof full, "%s_%d", name, wheel);
  } else {
    snprintf(full, sizeof full, "%s", name);
  }
  double v = 0.0;
  assert_int_equal(kiwi_params_get(p, full, &v, NULL), KIWI_OK);
  return v;
}

static void robot_init(robot *r, int equal_constants) {
  char path[1024];
  snprintf(path, sizeof path, "%s/tests/data/asymmetric.csv", KIWI_SOURCE_DIR);
  assert_int_equal(kiwi_params_load(&r->params, path, NULL), KIWI_OK);
  for (int i = 1; i <= 3; ++i) {
    if (equal_constants) {
      char name[16];
      snprintf(name, sizeof name, "kt_%d", i);
      assert_int_equal(
          kiwi_params_set(r->params, name, value(r->params, "ke", i), NULL),
          KIWI_OK);
    }
    r->R[i - 1] = value(r->params, "R", i);
    r->Bv[i - 1] = value(r->params, "B", i);
    r->kt[i - 1] = value(r->params, "kt", i);
    r->ke[i - 1] = value(r->params, "ke", i);
  }
  r->n = value(r->params, "n_1", 0) * value(r->params, "n_2", 0);
  assert_int_equal(kiwi_model_create(&r->sys, r->params, NULL), KIWI_OK);
  double M[9];
  assert_int_equal(kiwi_model_mass_matrix(r->params, M, NULL), KIWI_OK);
  memset(r->Q, 0, sizeof r->Q);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r->Q[9 * (3 + i) + 3 + j] = M[3 * i + j];
    }
    r->Q[9 * (3 + i) + 3 + i] += value(r->params, "Theta", i + 1) / r->n;
    r->Q[9 * (6 + i) + 6 + i] = value(r->params, "L", i + 1);
  }
}

static void robot_free(robot *r) {
  kiwi_lti_free(r->sys);
  kiwi_params_free(r->params);
}

static double energy(const robot *r, const double x[9]) {
  double e = 0.0;
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 9; ++j) {
      e += 0.5 * x[i] * r->Q[9 * i + j] * x[j];
    }
  }
  return e;
}

/* The right-hand side of the balance: power in, minus losses. */
static double power(const robot *r, const double x[9], const double u[3]) {
  double p = 0.0;
  for (int i = 0; i < 3; ++i) {
    double w = x[3 + i], current = x[6 + i];
    p += u[i] * current - r->R[i] * current * current -
         r->Bv[i] / r->n * w * w + (r->kt[i] - r->ke[i]) / r->n * current * w;
  }
  return p;
}

/* dE/dt = x^T Q x' with x' = A x + B u. */
static double energy_rate(const robot *r, const double x[9],
                          const double u[3]) {
  const double *A = kiwi_lti_data(r->sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(r->sys, KIWI_LTI_B);
  double dx[9], rate = 0.0;
  for (int i = 0; i < 9; ++i) {
    dx[i] = 0.0;
    for (int j = 0; j < 9; ++j) {
      dx[i] += A[9 * i + j] * x[j];
    }
    for (int j = 0; j < 3; ++j) {
      dx[i] += B[3 * i + j] * u[j];
    }
  }
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 9; ++j) {
      rate += x[i] * r->Q[9 * i + j] * dx[j];
    }
  }
  return rate;
}

static double uniform(unsigned *seed) {
  *seed = *seed * 1103515245u + 12345u;
  return ((*seed >> 8) & 0xffff) / 32768.0 - 1.0;
}

static void balance_at_random_states(void **state) {
  (void)state;
  for (int equal = 0; equal <= 1; ++equal) {
    robot r;
    robot_init(&r, equal);
    unsigned seed = 7;
    for (int trial = 0; trial < 200; ++trial) {
      double x[9], u[3];
      for (int i = 0; i < 9; ++i) {
        x[i] = (i < 6 ? 20.0 : 3.0) * uniform(&seed);
      }
      for (int i = 0; i < 3; ++i) {
        u[i] = 24.0 * uniform(&seed);
      }
      double expected = power(&r, x, u);
      double scale = 0.0;
      for (int i = 0; i < 3; ++i) {
        scale += fabs(u[i] * x[6 + i]) + r.R[i] * x[6 + i] * x[6 + i];
      }
      assert_close(energy_rate(&r, x, u) / scale, expected / scale, 1e-12);
    }
    robot_free(&r);
  }
}

/* Implicit midpoint: (I - h A / 2) x1 = (I + h A / 2) x0 + h B u. Then
 * E(x1) - E(x0) = h * power(midpoint) exactly, for any step h. */
static void balance_along_trajectory(void **state) {
  (void)state;
  robot r;
  robot_init(&r, 1);
  const double *A = kiwi_lti_data(r.sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(r.sys, KIWI_LTI_B);
  double h = 1e-4; /* s */
  double left[81], lu[81];
  for (int k = 0; k < 81; ++k) {
    left[k] = -0.5 * h * A[k] + (k % 10 == 0 ? 1.0 : 0.0);
  }
  memcpy(lu, left, sizeof lu);
  lapack_int pivots[9];
  assert_int_equal(LAPACKE_dgetrf(LAPACK_ROW_MAJOR, 9, 9, lu, 9, pivots), 0);
  double x[9] = {0};
  double e0 = energy(&r, x), supplied = 0.0;
  for (int step = 0; step < 3000; ++step) {
    double t = step * h;
    double u[3] = {12.0 * sin(20.0 * t), t < 0.1 ? 24.0 : -6.0,
                   6.0 * cos(35.0 * t)};
    double next[9];
    for (int i = 0; i < 9; ++i) {
      next[i] = x[i];
      for (int j = 0; j < 9; ++j) {
        next[i] += 0.5 * h * A[9 * i + j] * x[j];
      }
      for (int j = 0; j < 3; ++j) {
        next[i] += h * B[3 * i + j] * u[j];
      }
    }
    assert_int_equal(
        LAPACKE_dgetrs(LAPACK_ROW_MAJOR, 'N', 9, 1, lu, 9, pivots, next, 1), 0);
    double mid[9];
    for (int i = 0; i < 9; ++i) {
      mid[i] = 0.5 * (x[i] + next[i]);
    }
    supplied += h * power(&r, mid, u);
    memcpy(x, next, sizeof x);
  }
  double e1 = energy(&r, x);
  assert_true(e1 - e0 > 1e-3); /* the robot really moved */
  assert_close((e1 - e0) / e1, supplied / e1, 1e-10);
  robot_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(balance_at_random_states),
      cmocka_unit_test(balance_along_trajectory),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
