/*
 * Fleets (kiwi/fleet.h): robots side by side as one plant for the CVODE
 * driver, each a Kiwi (9 states, 3 inputs, 12 outputs) or a layout of N
 * wheels (6 + N, N, 3 N + 3; kiwi/layout.h), in any mix. The CSR pattern
 * of the block-diagonal Jacobian is built once from the nonzeros of each
 * robot's A; since the system is linear the Jacobian callback only copies
 * it.
 */
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/fleet.h"
#include "kiwi/layout.h"
#include "kiwi/model.h"
#include "sim/plant.h"

/* Robot r's sizes, where its signals start in the fleet's vectors, and
 * its matrices (row-major, in the fleet's one block store). */
typedef struct kiwi__fleet_robot {
  size_t n, m, p;    /* states, inputs, outputs */
  size_t x, u, y;    /* first state, input, output in the fleet's */
  double *A, *B, *C; /* n x n, n x m, p x n */
} kiwi__fleet_robot;

struct kiwi_fleet {
  size_t robots, nnz;
  size_t states, inputs, outputs; /* the fleet's totals */
  kiwi__fleet_robot *robot;       /* robots of them */
  double *blocks;                 /* every robot's A, B, C */
  sunindextype *rows;             /* states + 1 row pointers */
  sunindextype *columns;          /* nnz column indices */
  double *values;                 /* nnz */
};

void kiwi_fleet_free(kiwi_fleet *fleet) {
  if (fleet != NULL) {
    free(fleet->robot);
    free(fleet->blocks);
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

int kiwi_fleet_offsets(const kiwi_fleet *fleet, size_t robot, size_t offsets[3],
                       kiwi_error *err) {
  const char *who = "kiwi_fleet_offsets";
  if (fleet == NULL || offsets == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      fleet == NULL ? "fleet" : "offsets");
  }
  if (robot > fleet->robots) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: robot %zu: the fleet has %zu (0 to %zu; %zu: the "
                      "totals)",
                      who, robot, fleet->robots, fleet->robots - 1,
                      fleet->robots);
  }
  if (robot == fleet->robots) {
    offsets[0] = fleet->states;
    offsets[1] = fleet->inputs;
    offsets[2] = fleet->outputs;
  } else {
    offsets[0] = fleet->robot[robot].x;
    offsets[1] = fleet->robot[robot].u;
    offsets[2] = fleet->robot[robot].y;
  }
  return KIWI_OK;
}

/* Robot r's sizes from its wheels (checked again against its model) and
 * its place after the robots before it. */
static int kiwi__fleet_size(kiwi_fleet *fleet, size_t r,
                            const kiwi_params *params, size_t *doubles,
                            kiwi_error *err) {
  if (params == NULL) {
    return kiwi__fail(err, KIWI_EARG, "kiwi_fleet_create: params[%zu] is NULL",
                      r);
  }
  size_t wheels = kiwi_layout_wheel_count(params);
  kiwi__fleet_robot *robot = &fleet->robot[r];
  robot->n = 6 + wheels;
  robot->m = wheels;
  robot->p = 3 * wheels + 3;
  robot->x = fleet->states;
  robot->u = fleet->inputs;
  robot->y = fleet->outputs;
  fleet->states += robot->n;
  fleet->inputs += robot->m;
  fleet->outputs += robot->p;
  *doubles += robot->n * (robot->n + robot->m) + robot->p * robot->n;
  return KIWI_OK;
}

/* Copies robot r's model into its blocks. */
static int kiwi__fleet_robot_model(kiwi_fleet *fleet, size_t r,
                                   const kiwi_params *params, kiwi_error *err) {
  kiwi_lti *sys = NULL;
  int status = kiwi_model_create(&sys, params, err);
  if (status != KIWI_OK) {
    return status;
  }
  kiwi__fleet_robot *robot = &fleet->robot[r];
  if (kiwi_lti_state_count(sys) != robot->n ||
      kiwi_lti_input_count(sys) != robot->m ||
      kiwi_lti_output_count(sys) != robot->p) { /* a model of another form */
    kiwi_lti_free(sys);
    return kiwi__fail(err, KIWI_EPARAM,
                      "kiwi_fleet_create: params[%zu]: a model of %zu states "
                      "and %zu inputs, not the %zu and %zu of its wheels",
                      r, kiwi_lti_state_count(sys), kiwi_lti_input_count(sys),
                      robot->n, robot->m);
  }
  memcpy(robot->A, kiwi_lti_data(sys, KIWI_LTI_A),
         robot->n * robot->n * sizeof(double));
  memcpy(robot->B, kiwi_lti_data(sys, KIWI_LTI_B),
         robot->n * robot->m * sizeof(double));
  memcpy(robot->C, kiwi_lti_data(sys, KIWI_LTI_C),
         robot->p * robot->n * sizeof(double));
  kiwi_lti_free(sys);
  return KIWI_OK;
}

/* An entry of the pattern: a nonzero, or on the diagonal. CVODE forms
 * I - gamma J in place when every diagonal entry is in the pattern;
 * without them SUNMatScaleAddI_Sparse rebuilds the matrix each time at a
 * cost that grows faster than nnz (78% of the run time at N = 300). */
static int kiwi__fleet_entry(const kiwi__fleet_robot *robot, size_t row,
                             size_t column) {
  return robot->A[row * robot->n + column] != 0.0 || row == column;
}

/* The CSR form of blkdiag(A_0, ..., A_N-1): nonzeros and the diagonal. */
static int kiwi__fleet_pattern(kiwi_fleet *fleet, kiwi_error *err) {
  size_t n = fleet->states, nnz = 0;
  for (size_t r = 0; r < fleet->robots; ++r) {
    const kiwi__fleet_robot *robot = &fleet->robot[r];
    for (size_t i = 0; i < robot->n; ++i) {
      for (size_t j = 0; j < robot->n; ++j) {
        nnz += (size_t)kiwi__fleet_entry(robot, i, j);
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
  for (size_t r = 0; r < fleet->robots; ++r) {
    const kiwi__fleet_robot *robot = &fleet->robot[r];
    for (size_t row = 0; row < robot->n; ++row) {
      fleet->rows[robot->x + row] = (sunindextype)at;
      for (size_t j = 0; j < robot->n; ++j) {
        if (kiwi__fleet_entry(robot, row, j)) {
          fleet->columns[at] = (sunindextype)(robot->x + j);
          fleet->values[at++] = robot->A[row * robot->n + j];
        }
      }
    }
  }
  fleet->rows[n] = (sunindextype)at;
  fleet->nnz = nnz;
  return KIWI_OK;
}

/* The robots' sizes, one block store for their matrices, the models. */
static int kiwi__fleet_fill(kiwi_fleet *fleet, const kiwi_params *const *params,
                            kiwi_error *err) {
  size_t doubles = 0;
  int status = KIWI_OK;
  for (size_t r = 0; status == KIWI_OK && r < fleet->robots; ++r) {
    status = kiwi__fleet_size(fleet, r, params[r], &doubles, err);
  }
  fleet->blocks = status == KIWI_OK ? malloc(doubles * sizeof(double)) : NULL;
  if (status == KIWI_OK && fleet->blocks == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM,
                      "kiwi_fleet_create: cannot allocate %zu robots",
                      fleet->robots);
  }
  double *at = fleet->blocks;
  for (size_t r = 0; status == KIWI_OK && r < fleet->robots; ++r) {
    kiwi__fleet_robot *robot = &fleet->robot[r];
    robot->A = at;
    robot->B = robot->A + robot->n * robot->n;
    robot->C = robot->B + robot->n * robot->m;
    at = robot->C + robot->p * robot->n;
    status = kiwi__fleet_robot_model(fleet, r, params[r], err);
  }
  return status;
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
  kiwi__fleet_robot *robot = calloc(robots, sizeof *robot);
  if (fleet == NULL || robot == NULL) {
    free(fleet);
    free(robot);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate %zu robots", who,
                      robots);
  }
  fleet->robots = robots;
  fleet->robot = robot;
  int status = kiwi__fleet_fill(fleet, params, err);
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
    const kiwi__fleet_robot *robot = &f->robot[r];
    size_t n = robot->n, m = robot->m;
    const double *xr = x + robot->x, *ur = u + robot->u;
    for (size_t i = 0; i < n; ++i) {
      double sum = 0.0;
      for (size_t j = 0; j < m; ++j) {
        sum += robot->B[i * m + j] * ur[j];
      }
      for (size_t j = 0; j < n; ++j) {
        sum += robot->A[i * n + j] * xr[j];
      }
      dx[robot->x + i] = sum;
    }
  }
}

static void kiwi__fleet_dense_jacobian(const void *model, const double *x,
                                       double *J, size_t ld) {
  (void)x;
  const kiwi_fleet *f = model;
  for (size_t j = 0; j < f->states; ++j) {
    memset(J + j * ld, 0, f->states * sizeof(double));
  }
  for (size_t r = 0; r < f->robots; ++r) {
    const kiwi__fleet_robot *robot = &f->robot[r];
    size_t n = robot->n, at = robot->x;
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) {
        J[(at + j) * ld + at + i] = robot->A[i * n + j];
      }
    }
  }
}

static void kiwi__fleet_sparse_jacobian(const void *model, const double *x,
                                        sunindextype *rows,
                                        sunindextype *columns, double *values) {
  (void)x;
  const kiwi_fleet *f = model;
  memcpy(rows, f->rows, (f->states + 1) * sizeof(sunindextype));
  memcpy(columns, f->columns, f->nnz * sizeof(sunindextype));
  memcpy(values, f->values, f->nnz * sizeof(double));
}

/* Every model has D = 0: y_r = C_r x_r. */
static void kiwi__fleet_output(const void *model, const double *x,
                               const double *u, double *y) {
  (void)u;
  const kiwi_fleet *f = model;
  for (size_t r = 0; r < f->robots; ++r) {
    const kiwi__fleet_robot *robot = &f->robot[r];
    const double *xr = x + robot->x;
    for (size_t i = 0; i < robot->p; ++i) {
      double sum = 0.0;
      for (size_t j = 0; j < robot->n; ++j) {
        sum += robot->C[i * robot->n + j] * xr[j];
      }
      y[robot->y + i] = sum;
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
  if (solver == KIWI_FLEET_DENSE && fleet->states > 18000) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: %zu states are too many for the dense solver "
                      "(at most 18000, 2000 Kiwis): use KIWI_FLEET_KLU",
                      who, fleet->states);
  }
  int sparse = solver == KIWI_FLEET_KLU;
  kiwi__plant plant = {fleet->states,
                       fleet->inputs,
                       fleet->outputs,
                       fleet,
                       kiwi__fleet_rhs,
                       kiwi__fleet_dense_jacobian,
                       kiwi__fleet_output,
                       sparse ? fleet->nnz : 0,
                       sparse ? kiwi__fleet_sparse_jacobian : NULL};
  return kiwi__simulate_plant(&plant, x0, input, t, count, sim, y, y_capacity,
                              x, x_capacity, who, err);
}
