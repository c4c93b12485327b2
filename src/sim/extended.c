/*
 * The extended simulator (kiwi/extended.h): the linear driving blocks plus
 * input saturation, smoothed Coulomb/Stribeck friction and the global pose,
 * as a plant for the CVODE driver. The model's mechanical equation is the
 * motor side's, Mt phi'' = Kt i - B phi' (docs/model.md section 4: its load
 * term n M phi'' is the wheel's torque seen through the gear), so a
 * friction torque tau at the wheel enters as n tau:
 * Mt phi'' = Kt i - B phi' - n tau(phi'), its effect on the accelerations
 * Mt^-1 n tau, with Mt^-1 from the model layer
 * (kiwi__model_inverse_inertia).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/extended.h"
#include "kiwi/kinematics.h"
#include "kiwi/model.h"
#include "model/model_internal.h"
#include "params/params_internal.h"
#include "sim/extended_plant.h"
#include "sim/floor.h"

enum { NX = 9, NU = 3, NY = 12, NE = 12, NP = 15 };

typedef struct kiwi__extended {
  double A[NX * NX], B[NX * NU], C[NY * NX]; /* the linear model */
  double T4[9];   /* body velocity (m/s, m/s, rad/s) per wheel speed */
  double Minv[9]; /* Mt^-1: wheel acceleration per wheel torque, 1/(kg m^2) */
  double v_limit; /* V; INFINITY: no saturation */
  int friction;
  double tc[3], ts[3];          /* N*m at the wheel */
  double n;                     /* n_1 n_2: wheel speed / motor speed */
  double w_stribeck, w_coulomb; /* rad/s */
  int floor_on;                 /* the floor's loads and slip */
  kiwi__floor floor;
} kiwi__extended;

int kiwi_extended_options_init(kiwi_extended_options *options,
                               unsigned version) {
  static const kiwi_extended_options defaults = KIWI_EXTENDED_OPTIONS_INIT;
  return kiwi__init_versioned(options, &defaults, sizeof defaults, version,
                              KIWI_EXTENDED_OPTIONS_VERSION,
                              "kiwi_extended_options",
                              "kiwi_extended_options_init");
}

double kiwi__friction_torque(double w, double tc, double ts, double w_coulomb,
                             double w_stribeck, double *slope) {
  double h = tanh(w / w_coulomb);
  double dh = (1.0 - h * h) / w_coulomb;
  double g = tc, dg = 0.0;
  if (ts > 0.0) {
    double r = w / w_stribeck, bump = exp(-r * r);
    g += (ts - tc) * bump;
    dg = (ts - tc) * bump * (-2.0 * r / w_stribeck);
  }
  *slope = dg * h + g * dh;
  return g * h;
}

/* The friction torque of wheel i at speed w (rad/s) and its derivative. */
static double kiwi__friction(const kiwi__extended *e, size_t i, double w,
                             double *slope) {
  return kiwi__friction_torque(w, e->tc[i], e->ts[i], e->w_coulomb,
                               e->w_stribeck, slope);
}

/* The part of body velocity i (xi', eta', omega) that moves the pose:
 * 1 - its slip with the floor on, else 1. */
static double kiwi__pose_gain(const kiwi__extended *e, size_t i) {
  return e->floor_on ? 1.0 - e->floor.slip[i] : 1.0;
}

static void kiwi__ext_rhs(const void *model, const double *x, const double *u,
                          double *dx) {
  const kiwi__extended *e = model;
  double v[NU], tau[3] = {0.0, 0.0, 0.0}, slope;
  for (size_t j = 0; j < NU; ++j) {
    v[j] = fmin(fmax(u[j], -e->v_limit), e->v_limit);
  }
  for (size_t i = 0; e->friction && i < 3; ++i) {
    tau[i] = kiwi__friction(e, i, x[3 + i], &slope);
  }
  if (e->floor_on) {
    double load[3];
    kiwi__floor_torques(&e->floor, x + 3, load, NULL);
    for (size_t i = 0; i < 3; ++i) {
      tau[i] += load[i];
    }
  }
  for (size_t i = 0; i < NX; ++i) {
    double sum = 0.0;
    for (size_t j = 0; j < NX; ++j) {
      sum += e->A[i * NX + j] * x[j];
    }
    for (size_t j = 0; j < NU; ++j) {
      sum += e->B[i * NU + j] * v[j];
    }
    dx[i] = sum;
  }
  for (size_t i = 0; i < 3; ++i) {
    for (size_t j = 0; j < 3; ++j) {
      dx[3 + i] -= e->Minv[3 * i + j] * e->n * tau[j];
    }
  }
  double b[3], c = cos(x[11]), s = sin(x[11]);
  for (size_t i = 0; i < 3; ++i) {
    b[i] =
        kiwi__pose_gain(e, i) * (e->T4[3 * i] * x[3] + e->T4[3 * i + 1] * x[4] +
                                 e->T4[3 * i + 2] * x[5]);
  }
  dx[9] = c * b[0] - s * b[1];
  dx[10] = s * b[0] + c * b[1];
  dx[11] = b[2];
}

static void kiwi__ext_jacobian(const void *model, const double *x, double *J,
                               size_t ld) {
  const kiwi__extended *e = model;
  for (size_t j = 0; j < NE; ++j) {
    memset(J + j * ld, 0, NE * sizeof(double));
  }
  for (size_t i = 0; i < NX; ++i) {
    for (size_t j = 0; j < NX; ++j) {
      J[j * ld + i] = e->A[i * NX + j];
    }
  }
  for (size_t j = 0; e->friction && j < 3; ++j) {
    double slope;
    (void)kiwi__friction(e, j, x[3 + j], &slope);
    for (size_t i = 0; i < 3; ++i) {
      J[(3 + j) * ld + 3 + i] -= e->Minv[3 * i + j] * e->n * slope;
    }
  }
  if (e->floor_on) { /* d/dw_j of -Minv n tau_floor(w) */
    double load[3], dload[9];
    kiwi__floor_torques(&e->floor, x + 3, load, dload);
    for (size_t j = 0; j < 3; ++j) {
      for (size_t i = 0; i < 3; ++i) {
        double sum = 0.0;
        for (size_t k = 0; k < 3; ++k) {
          sum += e->Minv[3 * i + k] * dload[3 * k + j];
        }
        J[(3 + j) * ld + 3 + i] -= e->n * sum;
      }
    }
  }
  double g[3] = {kiwi__pose_gain(e, 0), kiwi__pose_gain(e, 1),
                 kiwi__pose_gain(e, 2)};
  double b[2], c = cos(x[11]), s = sin(x[11]);
  for (size_t i = 0; i < 2; ++i) {
    b[i] = g[i] * (e->T4[3 * i] * x[3] + e->T4[3 * i + 1] * x[4] +
                   e->T4[3 * i + 2] * x[5]);
  }
  for (size_t j = 0; j < 3; ++j) {
    J[(3 + j) * ld + 9] = c * g[0] * e->T4[j] - s * g[1] * e->T4[3 + j];
    J[(3 + j) * ld + 10] = s * g[0] * e->T4[j] + c * g[1] * e->T4[3 + j];
    J[(3 + j) * ld + 11] = g[2] * e->T4[6 + j];
  }
  J[11 * ld + 9] = -s * b[0] - c * b[1];
  J[11 * ld + 10] = c * b[0] - s * b[1];
}

/* The Kiwi model has D = 0: the outputs are C x, then the pose. */
static void kiwi__ext_output(const void *model, const double *x,
                             const double *u, double *y) {
  (void)u;
  const kiwi__extended *e = model;
  for (size_t i = 0; i < NY; ++i) {
    double sum = 0.0;
    for (size_t j = 0; j < NX; ++j) {
      sum += e->C[i * NX + j] * x[j];
    }
    y[i] = sum;
  }
  memcpy(y + NY, x + NX, 3 * sizeof(double));
}

/* What every extended model checks first: the options' version, and
 * V_supply for saturation. */
static int kiwi__extended_check(const kiwi_params *params,
                                const kiwi_extended_options *ext,
                                const char *who, kiwi_error *err) {
  int checked = kiwi__check_version(ext->version, KIWI_EXTENDED_OPTIONS_VERSION,
                                    "kiwi_extended_options", who, err);
  if (checked != KIWI_OK) {
    return checked;
  }
  if (ext->saturation && !(params->value[KIWI__P_V_SUPPLY] > 0.0)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: saturation needs the parameter V_supply > 0 "
                      "(it is 0: not given)",
                      who);
  }
  return KIWI_OK;
}

static int kiwi__extended_setup(kiwi__extended *e, const kiwi_params *params,
                                const kiwi_extended_options *ext,
                                const char *who, kiwi_error *err) {
  const double *v = params->value;
  int status = kiwi__extended_check(params, ext, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  kiwi_lti *sys = NULL;
  status = kiwi_model_create(&sys, params, err);
  if (status == KIWI_OK) {
    status = kiwi_kinematics_body(params, e->T4, err);
  }
  if (status != KIWI_OK) {
    kiwi_lti_free(sys);
    return status;
  }
  memcpy(e->A, kiwi_lti_data(sys, KIWI_LTI_A), sizeof e->A);
  memcpy(e->B, kiwi_lti_data(sys, KIWI_LTI_B), sizeof e->B);
  memcpy(e->C, kiwi_lti_data(sys, KIWI_LTI_C), sizeof e->C);
  kiwi_lti_free(sys);
  status = kiwi__model_inverse_inertia(params, e->Minv, err);
  if (status != KIWI_OK) {
    return status;
  }
  for (size_t i = 0; i < 3; ++i) {
    e->tc[i] = v[KIWI__P_TC1 + i];
    e->ts[i] = v[KIWI__P_TS1 + i];
  }
  e->n = v[KIWI__P_N1] * v[KIWI__P_N2];
  e->v_limit = ext->saturation ? v[KIWI__P_V_SUPPLY] : (double)INFINITY;
  e->friction = ext->friction != 0;
  e->w_stribeck = v[KIWI__P_W_STRIBECK];
  e->w_coulomb = v[KIWI__P_W_COULOMB];
  /* the floor field came with version 2 of the options */
  e->floor_on = ext->version >= 2u && ext->floor != 0;
  return e->floor_on ? kiwi__floor_setup(&e->floor, params, who, err) : KIWI_OK;
}

int kiwi__extended_plant(kiwi__plant *plant, void **storage,
                         const kiwi_params *params,
                         const kiwi_extended_options *ext, const char *who,
                         kiwi_error *err) {
  if (params == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: params is NULL", who);
  }
  if (kiwi__params_wheels(params) != 0) { /* a general layout */
    kiwi_extended_options off = KIWI_EXTENDED_OPTIONS_INIT;
    const kiwi_extended_options *o = ext != NULL ? ext : &off;
    int status = kiwi__extended_check(params, o, who, err);
    return status == KIWI_OK
               ? kiwi__layout_plant(plant, storage, params, o, who, err)
               : status;
  }
  kiwi__extended *e = malloc(sizeof *e);
  if (e == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate the model", who);
  }
  kiwi_extended_options off = KIWI_EXTENDED_OPTIONS_INIT;
  int status =
      kiwi__extended_setup(e, params, ext != NULL ? ext : &off, who, err);
  if (status != KIWI_OK) {
    free(e);
    return status;
  }
  kiwi__plant extended = {
      NE, NU,  NP, e, kiwi__ext_rhs, kiwi__ext_jacobian, kiwi__ext_output,
      0,  NULL};
  *plant = extended;
  *storage = e;
  return KIWI_OK;
}

/* The drive plant: the extended model's wheel speeds and currents
 * (states 3..8), whose equations use neither the wheel angles nor the
 * pose, as states, inputs and outputs. Its Jacobian is 6 x 6, not
 * 12 x 12: an eighth of the LU that CVODE factors after every restart of
 * a sampled loop (kiwi_run_simulate's 10 ms). */
enum { ND = 6, DRIVE_AT = 3 };

static void kiwi__drive_rhs(const void *model, const double *x, const double *u,
                            double *dx) {
  double full[NE] = {0}, dfull[NE];
  memcpy(full + DRIVE_AT, x, ND * sizeof(double));
  kiwi__ext_rhs(model, full, u, dfull);
  memcpy(dx, dfull + DRIVE_AT, ND * sizeof(double));
}

static void kiwi__drive_jacobian(const void *model, const double *x, double *J,
                                 size_t ld) {
  double full[NE] = {0}, Jfull[NE * NE];
  memcpy(full + DRIVE_AT, x, ND * sizeof(double));
  kiwi__ext_jacobian(model, full, Jfull, NE);
  for (size_t j = 0; j < ND; ++j) { /* column-major blocks */
    memcpy(J + j * ld, Jfull + (DRIVE_AT + j) * NE + DRIVE_AT,
           ND * sizeof(double));
  }
}

static void kiwi__drive_output(const void *model, const double *x,
                               const double *u, double *y) {
  (void)model;
  (void)u;
  memcpy(y, x, ND * sizeof(double));
}

int kiwi__drive_plant(kiwi__plant *plant, void **storage,
                      const kiwi_params *params,
                      const kiwi_extended_options *ext, const char *who,
                      kiwi_error *err) {
  int status = kiwi__extended_plant(plant, storage, params, ext, who, err);
  if (status == KIWI_OK && kiwi__params_wheels(params) != 0) {
    kiwi__layout_drive(plant, *storage); /* a general layout */
  } else if (status == KIWI_OK) {
    kiwi__plant drive = {ND,
                         NU,
                         ND,
                         *storage,
                         kiwi__drive_rhs,
                         kiwi__drive_jacobian,
                         kiwi__drive_output,
                         0,
                         NULL};
    *plant = drive;
  }
  return status;
}

int kiwi_extended_simulate(const kiwi_params *params,
                           const kiwi_extended_options *ext, const double *x0,
                           const kiwi_input *input, const double *t,
                           size_t count, const kiwi_sim_options *sim, double *y,
                           size_t y_capacity, double *x, size_t x_capacity,
                           kiwi_error *err) {
  const char *who = "kiwi_extended_simulate";
  kiwi__plant plant;
  void *storage = NULL;
  int status = kiwi__extended_plant(&plant, &storage, params, ext, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  status = kiwi__simulate_plant(&plant, x0, input, t, count, sim, y, y_capacity,
                                x, x_capacity, who, err);
  free(storage);
  return status;
}
