/*
 * The parameter table of docs/model.md section 6: names, units accepted in
 * files, physical bounds and the built-in MOGI Ethon values (paper Table A1).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "base/constants.h"
#include "params/params_internal.h"

/* Conversions to SI. */
#define KIWI__DEG (KIWI__PI / 180.0)        /* rad per deg */
#define KIWI__RPM (60.0 / (2.0 * KIWI__PI)) /* (V*s/rad) per (V/rpm) */

#define KIWI__SI(u)                                                            \
  { (u), 1.0, 0.0 }
#define KIWI__ONLY(u)                                                          \
  {                                                                            \
    KIWI__SI(u), {NULL, 0.0, 0.0}, { NULL, 0.0, 0.0 }                          \
  }

/* A per-wheel motor parameter: wheels 1-3 required in a Kiwi file (the
 * paper's robot), 4-8 for the general layouts (docs/model.md section 9),
 * where a wheel without its own value takes the unindexed one. */
#define KIWI__MOTOR(prefix, text, bound, ethon, units)                         \
  {prefix "1", text " (wheel 1)", 1, bound, ethon, 0.0, units},                \
      {prefix "2", text " (wheel 2)", 1, bound, ethon, 0.0, units},            \
      {prefix "3", text " (wheel 3)", 1, bound, ethon, 0.0, units},            \
      {prefix "4", text " (wheel 4)", 0, bound, 0.0, 0.0, units},              \
      {prefix "5", text " (wheel 5)", 0, bound, 0.0, 0.0, units},              \
      {prefix "6", text " (wheel 6)", 0, bound, 0.0, 0.0, units},              \
      {prefix "7", text " (wheel 7)", 0, bound, 0.0, 0.0, units}, {            \
    prefix "8", text " (wheel 8)", 0, bound, 0.0, 0.0, units                   \
  }

/* A per-wheel layout parameter, optional (0 when left out). */
#define KIWI__LAYOUT(prefix, text, bound, units)                               \
  {prefix "1", text " (wheel 1)", 0, bound, 0.0, 0.0, units},                  \
      {prefix "2", text " (wheel 2)", 0, bound, 0.0, 0.0, units},              \
      {prefix "3", text " (wheel 3)", 0, bound, 0.0, 0.0, units},              \
      {prefix "4", text " (wheel 4)", 0, bound, 0.0, 0.0, units},              \
      {prefix "5", text " (wheel 5)", 0, bound, 0.0, 0.0, units},              \
      {prefix "6", text " (wheel 6)", 0, bound, 0.0, 0.0, units},              \
      {prefix "7", text " (wheel 7)", 0, bound, 0.0, 0.0, units}, {            \
    prefix "8", text " (wheel 8)", 0, bound, 0.0, 0.0, units                   \
  }

/* An optional per-wheel parameter: `value` built in and when left out
 * (wheels 4-8: the general layouts'). */
#define KIWI__WHEEL_OPTIONAL(prefix, text, bound, value, units)                \
  {prefix "1", text " (wheel 1)", 0, bound, value, value, units},              \
      {prefix "2", text " (wheel 2)", 0, bound, value, value, units},          \
      {prefix "3", text " (wheel 3)", 0, bound, value, value, units},          \
      {prefix "4", text " (wheel 4)", 0, bound, value, value, units},          \
      {prefix "5", text " (wheel 5)", 0, bound, value, value, units},          \
      {prefix "6", text " (wheel 6)", 0, bound, value, value, units},          \
      {prefix "7", text " (wheel 7)", 0, bound, value, value, units}, {        \
    prefix "8", text " (wheel 8)", 0, bound, value, value, units               \
  }

#define KIWI__ANGLE_UNITS                                                      \
  {                                                                            \
    {"rad", 1.0, KIWI__PI / 2.0}, {"deg", KIWI__DEG, 90.0}, { NULL, 0, 0 }     \
  }

#define KIWI__SPEED_UNITS                                                      \
  {                                                                            \
    KIWI__SI("V*s/rad"), {"V/rpm", KIWI__RPM, 0.0}, { NULL, 0.0, 0.0 }         \
  }

const kiwi__param_def kiwi__param_table[KIWI__P_COUNT] = {
    {"l", "pitch-circle radius of the wheels", 1, KIWI__BOUND_POSITIVE, 0.294,
     0.0, KIWI__ONLY("m")},
    {"beta",
     "half angle between the wheel shafts 1 and 3",
     1,
     KIWI__BOUND_HALF_RIGHT,
     60.0 * KIWI__DEG,
     0.0,
     {{"rad", 1.0, KIWI__PI / 2.0}, {"deg", KIWI__DEG, 90.0}, {NULL, 0, 0}}},
    {"r", "wheel radius", 1, KIWI__BOUND_POSITIVE, 0.051, 0.0, KIWI__ONLY("m")},
    {"m_r", "robot mass", 1, KIWI__BOUND_POSITIVE, 40.0, 0.0, KIWI__ONLY("kg")},
    {"R_r", "robot radius (body inertia m_r R_r^2 / 2)", 1,
     KIWI__BOUND_POSITIVE, 0.270, 0.0, KIWI__ONLY("m")},
    {"h_r", "robot height (informational; 0 = not given)", 0,
     KIWI__BOUND_NONNEGATIVE, 0.800, 0.0, KIWI__ONLY("m")},
    {"m_wheel", "wheel mass (informational; 0 = not given)", 0,
     KIWI__BOUND_NONNEGATIVE, 0.238, 0.0, KIWI__ONLY("kg")},
    {"g", "gravitational acceleration (informational)", 0, KIWI__BOUND_POSITIVE,
     9.81, 9.81, KIWI__ONLY("m/s^2")},
    KIWI__MOTOR("L_", "motor inductance", KIWI__BOUND_POSITIVE, 0.000201,
                KIWI__ONLY("H")),
    KIWI__MOTOR("R_", "motor resistance", KIWI__BOUND_POSITIVE, 1.7,
                KIWI__ONLY("ohm")),
    KIWI__MOTOR("kt_", "motor torque constant", KIWI__BOUND_POSITIVE, 0.0222,
                KIWI__ONLY("N*m/A")),
    KIWI__MOTOR("ke_", "motor speed constant", KIWI__BOUND_POSITIVE,
                0.0023 * KIWI__RPM, KIWI__SPEED_UNITS),
    {"n_1", "gear ratio of the toothed belt (wheel speed / motor speed)", 1,
     KIWI__BOUND_POSITIVE, 0.127, 0.0, KIWI__ONLY("1")},
    {"n_2", "planetary gear ratio (wheel speed / motor speed)", 0,
     KIWI__BOUND_POSITIVE, 1.0, 1.0, KIWI__ONLY("1")},
    KIWI__MOTOR("Theta_", "resultant inertia of the driving block (eq. 29)",
                KIWI__BOUND_POSITIVE, 0.024, KIWI__ONLY("kg*m^2")),
    KIWI__MOTOR("B_", "resultant viscous loss of the driving block (eq. 29)",
                KIWI__BOUND_NONNEGATIVE, 1.0, KIWI__ONLY("N*m*s/rad")),
    /* the extended model's nonlinear effects: off unless given */
    {"V_supply",
     "supply voltage, the limit of every motor voltage "
     "(extended model; 0 = no limit)",
     0, KIWI__BOUND_NONNEGATIVE, 0.0, 0.0, KIWI__ONLY("V")},
    KIWI__WHEEL_OPTIONAL("Tc_",
                         "Coulomb friction torque at the wheel "
                         "(extended model)",
                         KIWI__BOUND_NONNEGATIVE, 0.0, KIWI__ONLY("N*m")),
    KIWI__WHEEL_OPTIONAL("Ts_",
                         "static friction torque at the wheel, the "
                         "Stribeck peak (extended model; 0 = no Stribeck "
                         "term)",
                         KIWI__BOUND_NONNEGATIVE, 0.0, KIWI__ONLY("N*m")),
    {"w_stribeck", "Stribeck speed of the wheel (extended model)", 0,
     KIWI__BOUND_POSITIVE, 0.1, 0.1, KIWI__ONLY("rad/s")},
    {"w_coulomb",
     "wheel speed over which the Coulomb torque changes sign, "
     "tanh(w / w_coulomb) (extended model)",
     0, KIWI__BOUND_POSITIVE, 0.01, 0.01, KIWI__ONLY("rad/s")},
    /* the robot's own speed loop around the drivetrain, for measured runs
     * (kiwi/run.h): not part of the model; 0 = not given */
    {"kp_speed",
     "speed loop: proportional gain, motor volts per motor-shaft rad/s "
     "(measured runs)",
     0, KIWI__BOUND_NONNEGATIVE, 0.0, 0.0, KIWI__ONLY("V*s/rad")},
    {"ki_speed",
     "speed loop: integral gain, motor volts per motor-shaft rad of "
     "accumulated speed error (measured runs)",
     0, KIWI__BOUND_NONNEGATIVE, 0.0, 0.0, KIWI__ONLY("V/rad")},
    {"T_speed", "speed loop: sampling period (measured runs)", 0,
     KIWI__BOUND_POSITIVE, 0.01, 0.01, KIWI__ONLY("s")},
    {"t_dead",
     "dead time from a logged set-point to the speed loop (measured runs)", 0,
     KIWI__BOUND_NONNEGATIVE, 0.0, 0.0, KIWI__ONLY("s")},
    {"kff_speed",
     "speed loop: set-point feedforward, motor volts per motor-shaft rad/s "
     "of set-point (measured runs)",
     0, KIWI__BOUND_NONNEGATIVE, 0.0, 0.0, KIWI__ONLY("V*s/rad")},
    {"imax_speed",
     "speed loop: limit of the integral action's voltage (measured runs; "
     "0 = no limit)",
     0, KIWI__BOUND_NONNEGATIVE, 0.0, 0.0, KIWI__ONLY("V")},
    {"leak_speed",
     "speed loop: leak of the integral, I' = e - leak_speed I (measured "
     "runs; 0 = a pure integral)",
     0, KIWI__BOUND_NONNEGATIVE, 0.0, 0.0, KIWI__ONLY("1/s")},
    {"v_deadband",
     "speed loop: voltage the motor drive loses, u - v_deadband sign(u) "
     "(measured runs; 0 = none)",
     0, KIWI__BOUND_NONNEGATIVE, 0.0, 0.0, KIWI__ONLY("V")},
    /* the floor's loads and slip (extended model, its floor effect) */
    {"crr",
     "rolling resistance: wheel torque crr N_i r per normal load N_i "
     "(extended model, floor; 0 = none)",
     0, KIWI__BOUND_NONNEGATIVE, 0.0, 0.0, KIWI__ONLY("1")},
    {"mu_roller",
     "roller friction along each wheel's shaft, mu_roller N_i "
     "tanh(s_i / v_roller) (extended model, floor; 0 = none)",
     0, KIWI__BOUND_NONNEGATIVE, 0.0, 0.0, KIWI__ONLY("1")},
    {"v_roller",
     "slide speed along the shaft over which the roller friction reaches "
     "mu_roller N_i (extended model, floor)",
     0, KIWI__BOUND_POSITIVE, 0.03, 0.03, KIWI__ONLY("m/s")},
    {"b_roller",
     "viscous roller friction along each wheel's shaft (extended model, "
     "floor; 0 = none)",
     0, KIWI__BOUND_NONNEGATIVE, 0.0, 0.0, KIWI__ONLY("N*s/m")},
    {"x_com",
     "centre of mass ahead of S along xi, which sets the normal loads N_i "
     "(extended model, floor)",
     0, KIWI__BOUND_ANY, 0.0, 0.0, KIWI__ONLY("m")},
    {"y_com", "centre of mass along eta (extended model, floor)", 0,
     KIWI__BOUND_ANY, 0.0, 0.0, KIWI__ONLY("m")},
    {"slip_xi",
     "fraction of the body velocity along xi lost to slip: the pose moves "
     "(1 - slip_xi) of it (extended model, floor; 0 = none)",
     0, KIWI__BOUND_FRACTION, 0.0, 0.0, KIWI__ONLY("1")},
    {"slip_eta", "fraction lost to slip along eta (extended model, floor)", 0,
     KIWI__BOUND_FRACTION, 0.0, 0.0, KIWI__ONLY("1")},
    {"slip_omega",
     "fraction of the turning rate lost to slip (extended model, floor)", 0,
     KIWI__BOUND_FRACTION, 0.0, 0.0, KIWI__ONLY("1")},
    /* the general layouts (docs/model.md section 9): a file that gives
     * `wheels` describes each wheel; one that does not is the Kiwi */
    {"wheels",
     "number of wheels of a general layout, 3 to 8 (0 = the paper's Kiwi "
     "layout of l and beta)",
     0, KIWI__BOUND_WHEELS, 0.0, 0.0, KIWI__ONLY("1")},
    KIWI__LAYOUT("x_", "contact point along the body's x axis", KIWI__BOUND_ANY,
                 KIWI__ONLY("m")),
    KIWI__LAYOUT("y_", "contact point along the body's y axis", KIWI__BOUND_ANY,
                 KIWI__ONLY("m")),
    KIWI__LAYOUT("drive_",
                 "direction the wheel pushes the body when its motor turns "
                 "forward, counter-clockwise from x",
                 KIWI__BOUND_ANY, KIWI__ANGLE_UNITS),
    KIWI__LAYOUT("gamma_",
                 "roller angle: 0 for an omni wheel, +-45 deg for mecanum "
                 "(Lynch and Park, section 13.2)",
                 KIWI__BOUND_ABS_RIGHT, KIWI__ANGLE_UNITS),
    KIWI__LAYOUT("r_", "wheel radius (0 = the value of r)",
                 KIWI__BOUND_POSITIVE, KIWI__ONLY("m")),
    KIWI__LAYOUT("gear_", "gear ratio, wheel speed / motor speed (0 = n_1 n_2)",
                 KIWI__BOUND_NONNEGATIVE, KIWI__ONLY("1")),
    {"L", "motor inductance of every wheel without L_i", 0,
     KIWI__BOUND_POSITIVE, 0.0, 0.0, KIWI__ONLY("H")},
    {"R", "motor resistance of every wheel without R_i", 0,
     KIWI__BOUND_POSITIVE, 0.0, 0.0, KIWI__ONLY("ohm")},
    {"kt", "motor torque constant of every wheel without kt_i", 0,
     KIWI__BOUND_POSITIVE, 0.0, 0.0, KIWI__ONLY("N*m/A")},
    {"ke", "motor speed constant of every wheel without ke_i", 0,
     KIWI__BOUND_POSITIVE, 0.0, 0.0, KIWI__SPEED_UNITS},
    {"Theta", "driving-block inertia of every wheel without Theta_i", 0,
     KIWI__BOUND_POSITIVE, 0.0, 0.0, KIWI__ONLY("kg*m^2")},
    {"B", "driving-block viscous loss of every wheel without B_i", 0,
     KIWI__BOUND_NONNEGATIVE, 0.0, 0.0, KIWI__ONLY("N*m*s/rad")},
    {"lifted",
     "1: the robot stands off the floor, its wheels spinning free (no body "
     "mass or inertia, no floor loads); 0: on the floor",
     0, KIWI__BOUND_FLAG, 0.0, 0.0, KIWI__ONLY("1")},
};

static int kiwi__same(const char *a, const char *b, size_t length) {
  return strlen(a) == length && memcmp(a, b, length) == 0;
}

int kiwi__param_find(const char *name, size_t length) {
  for (int i = 0; i < KIWI__P_COUNT; ++i) {
    if (kiwi__same(kiwi__param_table[i].name, name, length)) {
      return i;
    }
  }
  return -1;
}

int kiwi__param_unit_find(size_t index, const char *unit, size_t length) {
  const kiwi__unit *units = kiwi__param_table[index].units;
  for (int u = 0; u < 3 && units[u].name != NULL; ++u) {
    if (kiwi__same(units[u].name, unit, length)) {
      return u;
    }
  }
  return -1;
}

void kiwi__param_unit_list(size_t index, char *dst, size_t cap) {
  const kiwi__unit *units = kiwi__param_table[index].units;
  if (units[1].name == NULL) {
    (void)snprintf(dst, cap, "%s", units[0].name);
  } else {
    (void)snprintf(dst, cap, "%s or %s", units[0].name, units[1].name);
  }
}

int kiwi__param_convert(size_t index, int unit, double value, double *si,
                        char *why, size_t cap) {
  const kiwi__param_def *def = &kiwi__param_table[index];
  const kiwi__unit *u = &def->units[unit];
  int ok = isfinite(value);
  const char *rule = "must be a finite number";
  if (ok) {
    switch (def->bound) {
    case KIWI__BOUND_POSITIVE:
      ok = value > 0.0;
      rule = "must be > 0";
      break;
    case KIWI__BOUND_NONNEGATIVE:
      ok = value >= 0.0;
      rule = "must be >= 0";
      break;
    case KIWI__BOUND_HALF_RIGHT:
      ok = value > 0.0 && value < u->right;
      rule = NULL;
      break;
    case KIWI__BOUND_ANY:
      break;
    case KIWI__BOUND_ABS_RIGHT:
      ok = fabs(value) < u->right;
      rule = "must be strictly between minus and plus a right angle";
      break;
    case KIWI__BOUND_WHEELS:
      ok = value >= 3.0 && value <= KIWI__WHEELS_MAX && value == floor(value);
      rule = "must be a whole number from 3 to 8";
      break;
    case KIWI__BOUND_FRACTION:
      ok = value >= 0.0 && value < 1.0;
      rule = "must be >= 0 and < 1";
      break;
    case KIWI__BOUND_FLAG:
      ok = value == 0.0 || value == 1.0;
      rule = "must be 0 or 1";
      break;
    }
  }
  if (!ok) {
    if (rule == NULL) {
      (void)snprintf(why, cap,
                     "must be > 0 and < %.15g %s (a right angle; got %.15g %s)",
                     u->right, u->name, value, u->name);
    } else {
      (void)snprintf(why, cap, "%s (got %.15g %s)", rule, value, u->name);
    }
    return -1;
  }
  double converted = value * u->to_si;
  if (!isfinite(converted) || (converted == 0.0 && value != 0.0)) {
    (void)snprintf(why, cap,
                   "out of the range of double in SI units (got "
                   "%.15g %s)",
                   value, u->name);
    return -1;
  }
  *si = converted;
  return 0;
}

void kiwi__params_set_fallbacks(kiwi_params *params) {
  for (int i = 0; i < KIWI__P_COUNT; ++i) {
    params->value[i] = kiwi__param_table[i].fallback;
  }
}

size_t kiwi_params_name_count(void) { return KIWI__P_COUNT; }

const char *kiwi_params_name(size_t index) {
  return index < KIWI__P_COUNT ? kiwi__param_table[index].name : NULL;
}

const char *kiwi_params_unit(size_t index) {
  return index < KIWI__P_COUNT ? kiwi__param_table[index].units[0].name : NULL;
}

const char *kiwi_params_description(size_t index) {
  return index < KIWI__P_COUNT ? kiwi__param_table[index].description : NULL;
}

int kiwi_params_required(size_t index) {
  return index < KIWI__P_COUNT ? kiwi__param_table[index].required : 0;
}
