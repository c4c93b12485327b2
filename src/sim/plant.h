/*
 * Private: the plant interface of the CVODE driver, and the driver. A plant
 * is x' = rhs(x, u), y = output(x, u) with n states, m inputs and p
 * outputs, and its Jacobian d rhs / dx; the linear system, the extended
 * model (sim/extended_plant.h) and the fleet are plants. No plant is named
 * here.
 */
#ifndef KIWI_SRC_SIM_PLANT_H
#define KIWI_SRC_SIM_PLANT_H

#include <stddef.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_types.h>

#include "kiwi/simulate.h"

typedef struct kiwi__plant {
  size_t n, m, p;
  const void *model;
  /* dx = f(x, u) */
  void (*rhs)(const void *model, const double *x, const double *u, double *dx);
  /* J = df/dx, column-major n x n with leading dimension ld */
  void (*jacobian)(const void *model, const double *x, double *J, size_t ld);
  /* y = g(x, u) */
  void (*output)(const void *model, const double *x, const double *u,
                 double *y);
  /* nnz > 0: the Jacobian is sparse instead, nnz entries in CSR form
   * (row pointers n + 1, column indices and values nnz), solved by KLU */
  size_t nnz;
  void (*sparse_jacobian)(const void *model, const double *x,
                          sunindextype *rows, sunindextype *columns,
                          double *values);
} kiwi__plant;

/*
 * The one pair of CVODE callbacks for every plant (sim/plant_cvode.c):
 * user_data is a kiwi__plant_binding, whose `input` (NULL: u as it
 * stands) fills u at time t before the rhs reads it. The driver binds its
 * input schedule, the live simulation its active input.
 */
typedef struct kiwi__plant_binding {
  const kiwi__plant *plant;
  double *u; /* m values, what the rhs uses */
  /* u(t) into u: 0, or a CVODE rhs status (> 0 recoverable, < 0 fatal) */
  int (*input)(void *context, double t, double *u);
  void *context;
} kiwi__plant_binding;

int kiwi__plant_rhs(sunrealtype t, N_Vector x, N_Vector dx, void *data);
int kiwi__plant_jacobian(sunrealtype t, N_Vector x, N_Vector fx, SUNMatrix J,
                         void *data, N_Vector t1, N_Vector t2, N_Vector t3);

/*
 * kiwi_lti_simulate for any plant: checks the input, times and options, then
 * integrates piece by piece between the input's discontinuities. `who`
 * names the public function in messages.
 */
int kiwi__simulate_plant(const kiwi__plant *plant, const double *x0,
                         const kiwi_input *input, const double *t, size_t count,
                         const kiwi_sim_options *options, double *y,
                         size_t y_capacity, double *x, size_t x_capacity,
                         const char *who, kiwi_error *err);

/* KIWI_OK, or KIWI_EARG naming what is wrong with the input: its version,
 * kind, values (m per row, finite), table times or breaks. */
int kiwi__check_input(size_t m, const kiwi_input *in, const char *who,
                      kiwi_error *err);

/* The checked input's value at t (right-continuous: a held table takes a
 * row's value from its time on) into u (m values): 0, or the callback's
 * non-zero status. */
int kiwi__input_at(const kiwi_input *in, size_t m, double t, double *u);

/* KIWI_OK, or KIWI_EARG naming what is wrong with the tolerances, the
 * step limit or the version. */
int kiwi__check_sim_options(const kiwi_sim_options *opt, const char *who,
                            kiwi_error *err);

/* The plant of the continuous `sys` (kept by pointer, not copied). */
void kiwi__lti_plant(kiwi__plant *plant, const kiwi_lti *sys);

#endif /* KIWI_SRC_SIM_PLANT_H */
