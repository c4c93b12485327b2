/*
 * kiwi_lti_simulate: the LTI system as a plant for the CVODE driver; its
 * Jacobian is A, exactly.
 */

#include "base/error.h"
#include "kiwi/discrete_response.h"
#include "kiwi/simulate.h"
#include "sim/plant.h"

int kiwi_sim_options_init(kiwi_sim_options *options, unsigned version) {
  static const kiwi_sim_options defaults = KIWI_SIM_OPTIONS_INIT;
  return kiwi__init_versioned(options, &defaults, sizeof defaults, version,
                              KIWI_SIM_OPTIONS_VERSION, "kiwi_sim_options",
                              "kiwi_sim_options_init");
}

int kiwi_input_init(kiwi_input *input, unsigned version) {
  static const kiwi_input defaults = KIWI_INPUT_INIT;
  return kiwi__init_versioned(input, &defaults, sizeof defaults, version,
                              KIWI_INPUT_VERSION, "kiwi_input",
                              "kiwi_input_init");
}

/* y = M1 a + M2 b for row-major M1 (rows x na) and M2 (rows x nb) */
static void kiwi__affine(const double *M1, const double *a, size_t na,
                         const double *M2, const double *b, size_t nb,
                         size_t rows, double *y) {
  for (size_t i = 0; i < rows; ++i) {
    double sum = 0.0;
    for (size_t j = 0; j < na; ++j) {
      sum += M1[i * na + j] * a[j];
    }
    for (size_t j = 0; j < nb; ++j) {
      sum += M2[i * nb + j] * b[j];
    }
    y[i] = sum;
  }
}

static void kiwi__lti_rhs(const void *model, const double *x, const double *u,
                          double *dx) {
  const kiwi_lti *sys = model;
  kiwi__affine(kiwi_lti_data(sys, KIWI_LTI_A), x, kiwi_lti_state_count(sys),
               kiwi_lti_data(sys, KIWI_LTI_B), u, kiwi_lti_input_count(sys),
               kiwi_lti_state_count(sys), dx);
}

static void kiwi__lti_jacobian(const void *model, const double *x, double *J,
                               size_t ld) {
  (void)x;
  const kiwi_lti *sys = model;
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  size_t n = kiwi_lti_state_count(sys);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      J[j * ld + i] = A[i * n + j];
    }
  }
}

static void kiwi__lti_output(const void *model, const double *x,
                             const double *u, double *y) {
  const kiwi_lti *sys = model;
  kiwi__affine(kiwi_lti_data(sys, KIWI_LTI_C), x, kiwi_lti_state_count(sys),
               kiwi_lti_data(sys, KIWI_LTI_D), u, kiwi_lti_input_count(sys),
               kiwi_lti_output_count(sys), y);
}

void kiwi__lti_plant(kiwi__plant *plant, const kiwi_lti *sys) {
  kiwi__plant lti = {kiwi_lti_state_count(sys),
                     kiwi_lti_input_count(sys),
                     kiwi_lti_output_count(sys),
                     sys,
                     kiwi__lti_rhs,
                     kiwi__lti_jacobian,
                     kiwi__lti_output,
                     0,
                     NULL};
  *plant = lti;
}

int kiwi_lti_simulate(const kiwi_lti *sys, const double *x0,
                      const kiwi_input *input, const double *t, size_t count,
                      const kiwi_sim_options *options, double *y,
                      size_t y_capacity, double *x, size_t x_capacity,
                      kiwi_error *err) {
  const char *who = "kiwi_lti_simulate";
  if (sys == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: sys is NULL", who);
  }
  if (kiwi_lti_ts(sys) != 0.0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the system is discrete: use kiwi_lti_dlsim", who);
  }
  kiwi__plant plant;
  kiwi__lti_plant(&plant, sys);
  return kiwi__simulate_plant(&plant, x0, input, t, count, options, y,
                              y_capacity, x, x_capacity, who, err);
}
