/*
 * Fleets (kiwi/fleet.h): N Kiwi models side by side as one plant for the
 * CVODE driver. The CSR pattern of the block-diagonal Jacobian is built
 * once from the nonzeros of each robot's A; since the system is linear the
 * Jacobian callback only copies it.
 */
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/fleet.h"
#include "kiwi/model.h"
#include "sim/plant.h"

enum { NX = 9, NU = 3, NY = 12 };

struct kiwi_fleet {
  size_t robots, nnz;
  double *A, *B, *C;     /* robots x (81, 27, 108), row-major blocks */
  sunindextype *rows;    /* 9 N + 1 row pointers */
  sunindextype *columns; /* nnz column indices */
  double *values;        /* nnz */
};

void kiwi_fleet_free(kiwi_fleet *fleet) {
  if (fleet != NULL) {
    free(fleet->A);
    free(fleet->rows);
    free(fleet->columns);
    free(fleet->values);
    free(fleet);
  }
}

size_t kiwi_fleet_robot_count(const kiwi_fleet *fleet) {
  return fleet != NULL ? fleet->robots : 0;
}

size_t kiwi_fleet_nonzero_count(const kiwi_fleet *fleet) {
  return fleet != NULL ? fleet->nnz : 0;
}

/* Copies robot r's model into the fleet. */
static int kiwi__fleet_robot(kiwi_fleet *fleet, size_t r,
                             const kiwi_params *params, kiwi_error *err) {
  if (params == NULL) {
    return kiwi__fail(err, KIWI_EARG, "kiwi_fleet_create: params[%zu] is NULL",
                      r);
  }
  kiwi_lti *sys = NULL;
  int status = kiwi_model_create(&sys, params, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t wheels = kiwi_lti_input_count(sys);
  if (kiwi_lti_state_count(sys) != NX || wheels != NU) {
    kiwi_lti_free(sys);
    return kiwi__fail(err, KIWI_EPARAM,
                      "kiwi_fleet_create: params[%zu] is a layout of %zu "
                      "wheels: a fleet holds three-wheel robots (9 states, "
                      "3 inputs, 12 outputs each)",
                      r, wheels);
  }
  memcpy(fleet->A + r * NX * NX, kiwi_lti_data(sys, KIWI_LTI_A),
         NX * NX * sizeof(double));
  memcpy(fleet->B + r * NX * NU, kiwi_lti_data(sys, KIWI_LTI_B),
         NX * NU * sizeof(double));
  memcpy(fleet->C + r * NY * NX, kiwi_lti_data(sys, KIWI_LTI_C),
         NY * NX * sizeof(double));
  kiwi_lti_free(sys);
  return KIWI_OK;
}

/* An entry of the pattern: a nonzero, or on the diagonal. CVODE forms
 * I - gamma J in place when every diagonal entry is in the pattern;
 * without them SUNMatScaleAddI_Sparse rebuilds the matrix each time at a
 * cost that grows faster than nnz (78% of the run time at N = 300). */
static int kiwi__fleet_entry(const double *A, size_t row, size_t column) {
  return A[row * NX + column] != 0.0 || row == column;
}

/* The CSR form of blkdiag(A_0, ..., A_N-1): nonzeros and the diagonal. */
static int kiwi__fleet_pattern(kiwi_fleet *fleet, kiwi_error *err) {
  size_t n = NX * fleet->robots, nnz = 0;
  for (size_t r = 0; r < fleet->robots; ++r) {
    for (size_t i = 0; i < NX; ++i) {
      for (size_t j = 0; j < NX; ++j) {
        nnz += (size_t)kiwi__fleet_entry(fleet->A + r * NX * NX, i, j);
      }
    }
  }
  fleet->rows = malloc((n + 1) * sizeof(sunindextype));
  fleet->columns = malloc((nnz + 1) * sizeof(sunindextype));
  fleet->values = malloc((nnz + 1) * sizeof(double));
  if (fleet->rows == NULL || fleet->columns == NULL || fleet->values == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM,
                      "kiwi_fleet_create: cannot allocate a %zu-entry "
                      "Jacobian",
                      nnz);
  }
  size_t at = 0;
  for (size_t i = 0; i < n; ++i) {
    size_t r = i / NX, row = i % NX;
    const double *a = fleet->A + r * NX * NX + row * NX;
    fleet->rows[i] = (sunindextype)at;
    for (size_t j = 0; j < NX; ++j) {
      if (kiwi__fleet_entry(fleet->A + r * NX * NX, row, j)) {
        fleet->columns[at] = (sunindextype)(r * NX + j);
        fleet->values[at++] = a[j];
      }
    }
  }
  fleet->rows[n] = (sunindextype)at;
  fleet->nnz = nnz;
  return KIWI_OK;
}

int kiwi_fleet_create(kiwi_fleet **out, const kiwi_params *const *params,
                      size_t robots, kiwi_error *err) {
  const char *who = "kiwi_fleet_create";
  if (out == NULL || params == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      out == NULL ? "out" : "params");
  }
  *out = NULL;
  if (robots == 0 || robots > (size_t)1 << 26) {
    return kiwi__fail(err, KIWI_EARG, "%s: robots = %zu: need 1 .. 2^26", who,
                      robots);
  }
  kiwi_fleet *fleet = calloc(1, sizeof *fleet);
  double *blocks =
      malloc(robots * (NX * NX + NX * NU + NY * NX) * sizeof(double));
  if (fleet == NULL || blocks == NULL) {
    free(fleet);
    free(blocks);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate %zu robots", who,
                      robots);
  }
  fleet->robots = robots;
  fleet->A = blocks;
  fleet->B = blocks + robots * NX * NX;
  fleet->C = fleet->B + robots * NX * NU;
  int status = KIWI_OK;
  for (size_t r = 0; status == KIWI_OK && r < robots; ++r) {
    status = kiwi__fleet_robot(fleet, r, params[r], err);
  }
  if (status == KIWI_OK) {
    status = kiwi__fleet_pattern(fleet, err);
  }
  if (status != KIWI_OK) {
    kiwi_fleet_free(fleet);
    return status;
  }
  *out = fleet;
  return KIWI_OK;
}

static void kiwi__fleet_rhs(const void *model, const double *x, const double *u,
                            double *dx) {
  const kiwi_fleet *f = model;
  for (size_t r = 0; r < f->robots; ++r) {
    const double *A = f->A + r * NX * NX, *B = f->B + r * NX * NU;
    const double *xr = x + r * NX, *ur = u + r * NU;
    for (size_t i = 0; i < NX; ++i) {
      double sum =
          B[i * NU] * ur[0] + B[i * NU + 1] * ur[1] + B[i * NU + 2] * ur[2];
      for (size_t j = 0; j < NX; ++j) {
        sum += A[i * NX + j] * xr[j];
      }
      dx[r * NX + i] = sum;
    }
  }
}

static void kiwi__fleet_dense_jacobian(const void *model, const double *x,
                                       double *J, size_t ld) {
  (void)x;
  const kiwi_fleet *f = model;
  size_t n = NX * f->robots;
  for (size_t j = 0; j < n; ++j) {
    memset(J + j * ld, 0, n * sizeof(double));
  }
  for (size_t r = 0; r < f->robots; ++r) {
    const double *A = f->A + r * NX * NX;
    for (size_t i = 0; i < NX; ++i) {
      for (size_t j = 0; j < NX; ++j) {
        J[(r * NX + j) * ld + r * NX + i] = A[i * NX + j];
      }
    }
  }
}

static void kiwi__fleet_sparse_jacobian(const void *model, const double *x,
                                        sunindextype *rows,
                                        sunindextype *columns, double *values) {
  (void)x;
  const kiwi_fleet *f = model;
  memcpy(rows, f->rows, (NX * f->robots + 1) * sizeof(sunindextype));
  memcpy(columns, f->columns, f->nnz * sizeof(sunindextype));
  memcpy(values, f->values, f->nnz * sizeof(double));
}

/* The Kiwi model has D = 0: y_r = C_r x_r. */
static void kiwi__fleet_output(const void *model, const double *x,
                               const double *u, double *y) {
  (void)u;
  const kiwi_fleet *f = model;
  for (size_t r = 0; r < f->robots; ++r) {
    const double *C = f->C + r * NY * NX, *xr = x + r * NX;
    for (size_t i = 0; i < NY; ++i) {
      double sum = 0.0;
      for (size_t j = 0; j < NX; ++j) {
        sum += C[i * NX + j] * xr[j];
      }
      y[r * NY + i] = sum;
    }
  }
}

int kiwi_fleet_options_init(kiwi_fleet_options *options, unsigned version) {
  static const kiwi_fleet_options defaults = KIWI_FLEET_OPTIONS_INIT;
  return kiwi__init_versioned(options, &defaults, sizeof defaults, version,
                              KIWI_FLEET_OPTIONS_VERSION, "kiwi_fleet_options",
                              "kiwi_fleet_options_init");
}

int kiwi_fleet_simulate(const kiwi_fleet *fleet,
                        const kiwi_fleet_options *options, const double *x0,
                        const kiwi_input *input, const double *t, size_t count,
                        const kiwi_sim_options *sim, double *y,
                        size_t y_capacity, double *x, size_t x_capacity,
                        kiwi_error *err) {
  const char *who = "kiwi_fleet_simulate";
  if (fleet == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: fleet is NULL", who);
  }
  kiwi_fleet_options defaults = KIWI_FLEET_OPTIONS_INIT;
  const kiwi_fleet_options *opt = options != NULL ? options : &defaults;
  int status = kiwi__check_version(opt->version, KIWI_FLEET_OPTIONS_VERSION,
                                   "kiwi_fleet_options", who, err);
  if (status != KIWI_OK) {
    return status;
  }
  kiwi_fleet_solver solver = opt->solver;
  if (solver != KIWI_FLEET_KLU && solver != KIWI_FLEET_DENSE) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: solver = %d: KIWI_FLEET_KLU or KIWI_FLEET_DENSE",
                      who, (int)solver);
  }
  if (solver == KIWI_FLEET_DENSE && fleet->robots > 2000) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: %zu robots are too many for the dense solver "
                      "(at most 2000): use KIWI_FLEET_KLU",
                      who, fleet->robots);
  }
  int sparse = solver == KIWI_FLEET_KLU;
  kiwi__plant plant = {NX * fleet->robots,
                       NU * fleet->robots,
                       NY * fleet->robots,
                       fleet,
                       kiwi__fleet_rhs,
                       kiwi__fleet_dense_jacobian,
                       kiwi__fleet_output,
                       sparse ? fleet->nnz : 0,
                       sparse ? kiwi__fleet_sparse_jacobian : NULL};
  return kiwi__simulate_plant(&plant, x0, input, t, count, sim, y, y_capacity,
                              x, x_capacity, who, err);
}
