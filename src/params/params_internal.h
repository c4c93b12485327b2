/*
 * Private: the parameter table and the layout of a kiwi_params handle.
 */
#ifndef KIWI_SRC_PARAMS_INTERNAL_H
#define KIWI_SRC_PARAMS_INTERNAL_H

#include <stddef.h>

#include "kiwi/params.h"

/* The most wheels a general layout has; the motor blocks have this many
 * entries (the Kiwi's are the first 3). */
#define KIWI__WHEELS_MAX 8

/* Index of every parameter in kiwi_params.value and in the table. */
enum kiwi__param_index {
  KIWI__P_L = 0,                                  /* l, m */
  KIWI__P_BETA,                                   /* beta, rad */
  KIWI__P_RADIUS,                                 /* r, m */
  KIWI__P_MASS,                                   /* m_r, kg */
  KIWI__P_BODY_R,                                 /* R_r, m */
  KIWI__P_HEIGHT,                                 /* h_r, m */
  KIWI__P_M_WHEEL,                                /* m_wheel, kg */
  KIWI__P_G,                                      /* g, m/s^2 */
  KIWI__P_IND1,                                   /* L_1..L_3, H */
  KIWI__P_RES1 = KIWI__P_IND1 + KIWI__WHEELS_MAX, /* R_1..R_3, ohm */
  KIWI__P_KT1 = KIWI__P_RES1 + KIWI__WHEELS_MAX,  /* kt_1..kt_3, N*m/A */
  KIWI__P_KE1 = KIWI__P_KT1 + KIWI__WHEELS_MAX,   /* ke_1..ke_3, V*s/rad */
  KIWI__P_N1 = KIWI__P_KE1 + KIWI__WHEELS_MAX,    /* n_1 */
  KIWI__P_N2,                                     /* n_2 */
  KIWI__P_THETA1,                                 /* Theta_1..Theta_3, kg*m^2 */
  KIWI__P_DAMP1 = KIWI__P_THETA1 + KIWI__WHEELS_MAX, /* B_1..B_3, N*m*s/rad */
  /* optional, used only by the extended simulator (kiwi/extended.h) */
  KIWI__P_V_SUPPLY =
      KIWI__P_DAMP1 + KIWI__WHEELS_MAX,         /* V_supply, V (0: no limit) */
  KIWI__P_TC1,                                  /* Tc_1..Tc_8, N*m */
  KIWI__P_TS1 = KIWI__P_TC1 + KIWI__WHEELS_MAX, /* Ts_1..Ts_8, N*m (0: no
                                                   Stribeck) */
  KIWI__P_W_STRIBECK = KIWI__P_TS1 + KIWI__WHEELS_MAX, /* w_stribeck, rad/s */
  KIWI__P_W_COULOMB,                                   /* w_coulomb, rad/s */
  /* optional: the robot's own speed loop, for measured runs (kiwi/run.h) */
  KIWI__P_KP_SPEED,   /* kp_speed, V*s/rad (per motor-shaft rad/s) */
  KIWI__P_KI_SPEED,   /* ki_speed, V/rad */
  KIWI__P_T_SPEED,    /* T_speed, s: its sampling period */
  KIWI__P_T_DEAD,     /* t_dead, s: set-point to motor controller */
  KIWI__P_KFF_SPEED,  /* kff_speed, V*s/rad: set-point feedforward */
  KIWI__P_IMAX_SPEED, /* imax_speed, V: integral action's limit (0: none) */
  KIWI__P_LEAK_SPEED, /* leak_speed, 1/s: the integral's leak (0: none) */
  KIWI__P_V_DEADBAND, /* v_deadband, V: voltage the motor drive loses */
  /* the floor's loads (extended model, floor effect; docs/model.md) */
  KIWI__P_CRR,      /* crr: rolling resistance coefficient */
  KIWI__P_MU_ROLL,  /* mu_roller: roller friction coefficient */
  KIWI__P_V_ROLL,   /* v_roller, m/s: its slide speed scale */
  KIWI__P_B_ROLL,   /* b_roller, N*s/m: viscous roller friction */
  KIWI__P_X_COM,    /* x_com, m: centre of mass ahead of S along xi */
  KIWI__P_Y_COM,    /* y_com, m: along eta */
  KIWI__P_SLIP_XI,  /* slip_xi: body velocity lost to slip along xi */
  KIWI__P_SLIP_ETA, /* slip_eta: along eta */
  KIWI__P_SLIP_OM,  /* slip_omega: of the turning rate */
  /* a general layout (docs/model.md section 9); wheels = 0: the Kiwi */
  KIWI__P_WHEELS,                                     /* wheels, 3..8 */
  KIWI__P_X1,                                         /* x_1..x_8, m */
  KIWI__P_Y1 = KIWI__P_X1 + KIWI__WHEELS_MAX,         /* y_1..y_8, m */
  KIWI__P_DRIVE1 = KIWI__P_Y1 + KIWI__WHEELS_MAX,     /* drive_1..8, rad */
  KIWI__P_GAMMA1 = KIWI__P_DRIVE1 + KIWI__WHEELS_MAX, /* gamma_1..8, rad */
  KIWI__P_R1 = KIWI__P_GAMMA1 + KIWI__WHEELS_MAX,     /* r_1..r_8, m */
  KIWI__P_GEAR1 = KIWI__P_R1 + KIWI__WHEELS_MAX,      /* gear_1..8 */
  KIWI__P_L_ALL = KIWI__P_GEAR1 + KIWI__WHEELS_MAX,   /* L, H */
  KIWI__P_R_ALL,                                      /* R, ohm */
  KIWI__P_KT_ALL,                                     /* kt, N*m/A */
  KIWI__P_KE_ALL,                                     /* ke, V*s/rad */
  KIWI__P_THETA_ALL,                                  /* Theta, kg*m^2 */
  KIWI__P_B_ALL,                                      /* B, N*m*s/rad */
  /* appended after the layouts, so that every earlier index stays */
  KIWI__P_LIFTED, /* lifted: 1 off the floor (wheels free), 0 on it */
  KIWI__P_COUNT
};

struct kiwi_params {
  double value[KIWI__P_COUNT]; /* SI units, always within bounds */
};

/* The mass the wheels carry, kg: m_r, or 0 for a robot that stands off the
 * floor with its wheels spinning free (lifted = 1), whose body then takes
 * part in nothing: no mass, no inertia, no normal loads. */
static inline double kiwi__carried_mass(const kiwi_params *params) {
  return params->value[KIWI__P_LIFTED] != 0.0 ? 0.0
                                              : params->value[KIWI__P_MASS];
}

typedef enum kiwi__bound {
  KIWI__BOUND_POSITIVE,    /* > 0 */
  KIWI__BOUND_NONNEGATIVE, /* >= 0 */
  KIWI__BOUND_HALF_RIGHT,  /* strictly between 0 and a right angle */
  KIWI__BOUND_ANY,         /* finite, of either sign */
  KIWI__BOUND_FRACTION,    /* 0 <= value < 1 */
  KIWI__BOUND_ABS_RIGHT,   /* strictly between -90 and 90 deg */
  KIWI__BOUND_WHEELS,      /* a whole number from 3 to KIWI__WHEELS_MAX */
  KIWI__BOUND_FLAG         /* 0 or 1 */
} kiwi__bound;

/* A unit a file may give a parameter in. */
typedef struct kiwi__unit {
  const char *name; /* as written in the file, e.g. "V/rpm"; NULL ends */
  double to_si;     /* SI value = file value * to_si */
  double right;     /* a right angle in this unit (angles only) */
} kiwi__unit;

typedef struct kiwi__param_def {
  const char *name;
  const char *description;
  int required;
  kiwi__bound bound;
  double ethon;        /* built-in value (Table A1), SI */
  double fallback;     /* value of an optional parameter left out, SI */
  kiwi__unit units[3]; /* units[0] is the SI unit */
} kiwi__param_def;

extern const kiwi__param_def kiwi__param_table[KIWI__P_COUNT];

/* Table index of the parameter named by `length` bytes at `name`, or -1. */
int kiwi__param_find(const char *name, size_t length);

/* Index into the units of parameter `index` of the named unit, or -1. */
int kiwi__param_unit_find(size_t index, const char *unit, size_t length);

/* Writes the units parameter `index` accepts, e.g. "rad or deg". */
void kiwi__param_unit_list(size_t index, char *dst, size_t cap);

/*
 * Checks `value` (given in unit `unit` of parameter `index`) against the
 * bounds. Returns 0 and stores the SI value in *si when it is valid;
 * otherwise returns -1 and writes why into why[cap], e.g.
 * "must be > 0 (got -1.7 ohm)".
 */
int kiwi__param_convert(size_t index, int unit, double value, double *si,
                        char *why, size_t cap);

/* The wheels of a general layout, or 0 for the paper's Kiwi. */
int kiwi__params_wheels(const kiwi_params *params);

/* After a file is read: a Kiwi file must give no layout parameter; a
 * layout file gets its unindexed motor values copied to the wheels without
 * their own, and must describe every wheel (params_layout.c). `line` is the
 * file's last, for the messages. */
int kiwi__params_layout_finish(kiwi_params *params, const size_t *given_on,
                               const char *source, size_t line,
                               kiwi_error *err);

/* A layout set (one made by kiwi_params_set, say) whose every wheel has a
 * radius and motor values > 0; KIWI_EPARAM naming the first that has not. */
int kiwi__params_layout_check(const kiwi_params *params, const char *who,
                              kiwi_error *err);

/* KIWI_OK for the paper's Kiwi; KIWI_EPARAM naming `who` for a general
 * layout, in the functions that take the Kiwi alone (its closed-form
 * kinematics, the extended model, the measured runs, the body laws). */
int kiwi__params_need_kiwi(const kiwi_params *params, const char *who,
                           kiwi_error *err);

/* Fills a handle with the defaults of optional parameters, zero elsewhere. */
void kiwi__params_set_fallbacks(kiwi_params *params);

#endif /* KIWI_SRC_PARAMS_INTERNAL_H */
