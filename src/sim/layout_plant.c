/*
 * The extended model of a general layout (docs/model.md section 9): the
 * (6 + N)-state linear model of kiwi_layout_model plus the voltage limit,
 * each wheel's smoothed Coulomb/Stribeck friction and the global pose, as
 * a plant of the CVODE driver. A torque tau_i that wheel i loses to
 * friction enters the body equation as Mt b' = ... - H^T tau, so
 * b' -= G tau with G = Mt^-1 H^T (kiwi__layout_body_gain). States: the
 * linear model's, then the pose x, y (m) and phi_z (rad); outputs: the
 * linear model's 3 N + 3, then the pose. The floor's load of a layout
 * is its rolling resistance, crr N_i r_i tanh(w_i / w_coulomb) at wheel
 * i, with the normal loads N_i of kiwi__layout_normal_loads (zero when
 * the robot is lifted); the roller friction and the slip (mu_roller,
 * b_roller, slip_*) use the Kiwi's roller geometry and are refused.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/layout.h"
#include "model/model_internal.h"
#include "params/params_internal.h"
#include "sim/extended_plant.h"
#include "sim/floor.h"

enum { NMAX = KIWI_LAYOUT_MAX_WHEELS, LMAX = 6 + NMAX };

typedef struct kiwi__layout_ext {
  size_t n, nl; /* wheels; linear states 6 + n */
  double A[LMAX * LMAX], B[LMAX * NMAX], C[(3 * NMAX + 3) * LMAX];
  double G[3 * NMAX], H[3 * NMAX]; /* Mt^-1 H^T (3 x n), H (n x 3) */
  double v_limit;                  /* V; INFINITY: none */
  int friction, floor;
  double tc[NMAX], ts[NMAX];    /* N*m at the wheel */
  double rolling[NMAX];         /* crr N_i r_i, N*m at the wheel */
  double w_stribeck, w_coulomb; /* rad/s */
} kiwi__layout_ext;

/* The torque wheel i loses at speed w (rad/s), and its slope: its own
 * friction, as the Kiwi's (kiwi__friction_torque), and the floor's
 * rolling resistance. */
static double kiwi__lx_friction(const kiwi__layout_ext *e, size_t i, double w,
                                double *slope) {
  double tau = 0.0;
  *slope = 0.0;
  if (e->friction) {
    tau = kiwi__friction_torque(w, e->tc[i], e->ts[i], e->w_coulomb,
                                e->w_stribeck, slope);
  }
  if (e->floor) {
    double h = tanh(w / e->w_coulomb);
    tau += e->rolling[i] * h;
    *slope += e->rolling[i] * (1.0 - h * h) / e->w_coulomb;
  }
  return tau;
}

static double kiwi__lx_wheel(const kiwi__layout_ext *e, size_t i,
                             const double *b) {
  return e->H[3 * i] * b[0] + e->H[3 * i + 1] * b[1] + e->H[3 * i + 2] * b[2];
}

static void kiwi__lx_rhs(const void *model, const double *x, const double *u,
                         double *dx) {
  const kiwi__layout_ext *e = model;
  size_t n = e->n, nl = e->nl;
  for (size_t r = 0; r < nl; ++r) {
    double sum = 0.0;
    for (size_t c = 0; c < nl; ++c) {
      sum += e->A[r * nl + c] * x[c];
    }
    for (size_t c = 0; c < n; ++c) {
      sum += e->B[r * n + c] * fmin(fmax(u[c], -e->v_limit), e->v_limit);
    }
    dx[r] = sum;
  }
  for (size_t i = 0; (e->friction || e->floor) && i < n; ++i) {
    double slope,
        tau = kiwi__lx_friction(e, i, kiwi__lx_wheel(e, i, x + 3), &slope);
    for (size_t k = 0; k < 3; ++k) {
      dx[3 + k] -= e->G[n * k + i] * tau;
    }
  }
  double c = cos(x[nl + 2]), s = sin(x[nl + 2]);
  dx[nl] = c * x[3] - s * x[4];
  dx[nl + 1] = s * x[3] + c * x[4];
  dx[nl + 2] = x[5];
}

/* Column-major into J (leading dimension ld), as the driver wants. */
static void kiwi__lx_jacobian(const void *model, const double *x, double *J,
                              size_t ld) {
  const kiwi__layout_ext *e = model;
  size_t n = e->n, nl = e->nl, ne = nl + 3;
  for (size_t j = 0; j < ne; ++j) {
    memset(J + j * ld, 0, ne * sizeof(double));
  }
  for (size_t r = 0; r < nl; ++r) {
    for (size_t c = 0; c < nl; ++c) {
      J[c * ld + r] = e->A[r * nl + c];
    }
  }
  for (size_t i = 0; (e->friction || e->floor) && i < n; ++i) {
    double slope;
    (void)kiwi__lx_friction(e, i, kiwi__lx_wheel(e, i, x + 3), &slope);
    for (size_t k = 0; k < 3; ++k) {   /* d(b'_k) / d(b_j) */
      for (size_t j = 0; j < 3; ++j) { /* -G_ki tau_i' H_ij */
        J[(3 + j) * ld + 3 + k] -= e->G[n * k + i] * slope * e->H[3 * i + j];
      }
    }
  }
  double c = cos(x[nl + 2]), s = sin(x[nl + 2]);
  J[3 * ld + nl] = c;
  J[4 * ld + nl] = -s;
  J[3 * ld + nl + 1] = s;
  J[4 * ld + nl + 1] = c;
  J[5 * ld + nl + 2] = 1.0;
  J[(nl + 2) * ld + nl] = -s * x[3] - c * x[4];
  J[(nl + 2) * ld + nl + 1] = c * x[3] - s * x[4];
}

static void kiwi__lx_output(const void *model, const double *x, const double *u,
                            double *y) {
  (void)u;
  const kiwi__layout_ext *e = model;
  size_t nl = e->nl, ny = 3 * e->n + 3;
  for (size_t r = 0; r < ny; ++r) {
    double sum = 0.0;
    for (size_t c = 0; c < nl; ++c) {
      sum += e->C[r * nl + c] * x[c];
    }
    y[r] = sum;
  }
  memcpy(y + ny, x + nl, 3 * sizeof(double));
}

/* The floor's rolling resistance at each wheel; the Kiwi's roller and
 * slip terms refused by name. */
static int kiwi__lx_floor(kiwi__layout_ext *e, const kiwi_params *params,
                          const char *who, kiwi_error *err) {
  static const struct {
    int index;
    const char *name;
  } kiwi_only[] = {{KIWI__P_MU_ROLL, "mu_roller"},
                   {KIWI__P_B_ROLL, "b_roller"},
                   {KIWI__P_SLIP_XI, "slip_xi"},
                   {KIWI__P_SLIP_ETA, "slip_eta"},
                   {KIWI__P_SLIP_OM, "slip_omega"}};
  for (size_t k = 0; k < sizeof kiwi_only / sizeof kiwi_only[0]; ++k) {
    double value = params->value[kiwi_only[k].index];
    if (value != 0.0) {
      return kiwi__fail(err, KIWI_EPARAM,
                        "%s: %s = %g: the roller friction and the slip take "
                        "the Kiwi's rollers (l, beta); a layout's floor is its "
                        "rolling resistance, crr (set %s to 0)",
                        who, kiwi_only[k].name, value, kiwi_only[k].name);
    }
  }
  double normal[NMAX];
  int status = kiwi__layout_normal_loads(params, normal, who, err);
  for (size_t i = 0; status == KIWI_OK && i < kiwi_layout_wheel_count(params);
       ++i) {
    kiwi_wheel wheel;
    status = kiwi_layout_wheel(params, i, &wheel, err);
    e->rolling[i] = params->value[KIWI__P_CRR] * normal[i] * wheel.r;
  }
  return status;
}

static int kiwi__lx_setup(kiwi__layout_ext *e, const kiwi_params *params,
                          const kiwi_extended_options *ext, const char *who,
                          kiwi_error *err) {
  const double *v = params->value;
  e->floor = ext->version >= 2u && ext->floor != 0;
  int status = e->floor ? kiwi__lx_floor(e, params, who, err) : KIWI_OK;
  if (status != KIWI_OK) {
    return status;
  }
  kiwi_lti *sys = NULL;
  status = kiwi_layout_model(&sys, params, err);
  if (status == KIWI_OK) {
    status = kiwi__layout_body_gain(params, e->G, e->H, err);
  }
  if (status == KIWI_OK) {
    e->n = kiwi_layout_wheel_count(params);
    e->nl = 6 + e->n;
    size_t ny = 3 * e->n + 3;
    memcpy(e->A, kiwi_lti_data(sys, KIWI_LTI_A),
           e->nl * e->nl * sizeof(double));
    memcpy(e->B, kiwi_lti_data(sys, KIWI_LTI_B), e->nl * e->n * sizeof(double));
    memcpy(e->C, kiwi_lti_data(sys, KIWI_LTI_C), ny * e->nl * sizeof(double));
  }
  kiwi_lti_free(sys);
  for (size_t i = 0; status == KIWI_OK && i < e->n; ++i) {
    e->tc[i] = v[KIWI__P_TC1 + i];
    e->ts[i] = v[KIWI__P_TS1 + i];
  }
  e->v_limit = ext->saturation ? v[KIWI__P_V_SUPPLY] : (double)INFINITY;
  e->friction = ext->friction != 0;
  e->w_stribeck = v[KIWI__P_W_STRIBECK];
  e->w_coulomb = v[KIWI__P_W_COULOMB];
  return status;
}

int kiwi__layout_plant(kiwi__plant *plant, void **storage,
                       const kiwi_params *params,
                       const kiwi_extended_options *ext, const char *who,
                       kiwi_error *err) {
  kiwi__layout_ext *e = malloc(sizeof *e);
  if (e == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate the model", who);
  }
  int status = kiwi__lx_setup(e, params, ext, who, err);
  if (status != KIWI_OK) {
    free(e);
    return status;
  }
  kiwi__plant layout = {
      e->nl + 3,       e->n, 3 * e->n + 6, e, kiwi__lx_rhs, kiwi__lx_jacobian,
      kiwi__lx_output, 0,    NULL};
  *plant = layout;
  *storage = e;
  return KIWI_OK;
}

/* The drive plant of a layout: the body velocity and the N currents
 * (states 3 .. 6 + N of the linear model), whose equations use neither
 * the displacement, the wheel angles nor the pose; outputs the N wheel
 * speeds (rad/s), then the N currents (A). */
static void kiwi__lx_drive_rhs(const void *model, const double *x,
                               const double *u, double *dx) {
  const kiwi__layout_ext *e = model;
  double full[LMAX + 3] = {0}, dfull[LMAX + 3];
  memcpy(full + 3, x, (e->nl - 3) * sizeof(double));
  kiwi__lx_rhs(model, full, u, dfull);
  memcpy(dx, dfull + 3, (e->nl - 3) * sizeof(double));
}

static void kiwi__lx_drive_jacobian(const void *model, const double *x,
                                    double *J, size_t ld) {
  const kiwi__layout_ext *e = model;
  size_t ne = e->nl + 3, nd = e->nl - 3;
  double full[LMAX + 3] = {0}, Jfull[(LMAX + 3) * (LMAX + 3)];
  memcpy(full + 3, x, nd * sizeof(double));
  kiwi__lx_jacobian(model, full, Jfull, ne);
  for (size_t j = 0; j < nd; ++j) { /* column-major blocks */
    memcpy(J + j * ld, Jfull + (3 + j) * ne + 3, nd * sizeof(double));
  }
}

static void kiwi__lx_drive_output(const void *model, const double *x,
                                  const double *u, double *y) {
  const kiwi__layout_ext *e = model;
  double full[LMAX + 3] = {0}, yfull[3 * NMAX + 6];
  memcpy(full + 3, x, (e->nl - 3) * sizeof(double));
  kiwi__lx_output(model, full, u, yfull);
  memcpy(y, yfull + e->n, 2 * e->n * sizeof(double));
}

void kiwi__layout_drive(kiwi__plant *plant, const void *model) {
  const kiwi__layout_ext *e = model;
  kiwi__plant drive = {e->n + 3,
                       e->n,
                       2 * e->n,
                       e,
                       kiwi__lx_drive_rhs,
                       kiwi__lx_drive_jacobian,
                       kiwi__lx_drive_output,
                       0,
                       NULL};
  *plant = drive;
}
