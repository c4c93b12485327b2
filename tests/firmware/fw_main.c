/*
 * The test firmware (docs/embedded.md): the generated LQI law of the
 * Ethon, clipped to +-LIMIT V with anti-windup, drives the generated
 * discrete plant for FW_STEPS steps of a reference that turns every
 * quarter; the core's law on the same matrices runs beside the generated
 * one and must give the same bits; the core's kinematics and odometry turn
 * the plant's wheel speeds into a path. It prints a checksum of every
 * output and a sample every 1000 steps, as hexadecimal bits, so that the
 * host and the emulated Cortex-M4 can be compared byte for byte.
 *
 * Built twice: in double (pd.h, ld.h) and with KIWI_FW_SINGLE in float
 * (pf.h, lf.h, with the core in float), where it also runs the double
 * loop beside the float one and checks their distance against the bound
 * FW_FLOAT_BOUND (fw_bound.c), and runs the float loop for 10^6 steps to
 * show that it stays bounded. FW_R, FW_L, FW_BETA: the robot's geometry
 * (m, m, rad).
 */
#include <stdint.h>
#include <string.h>

#include "fw_io.h"
#include "kiwi/core.h"
#include "ld.h"
#include "pd.h"
#ifdef KIWI_FW_SINGLE
#include "lf.h"
#include "pf.h"
typedef float fw_real;
#define FW_LAW(name) lf_##name
#define FW_PLANT(name) pf_##name
#else
typedef double fw_real;
#define FW_LAW(name) ld_##name
#define FW_PLANT(name) pd_##name
#endif

#define FW_STEPS 10000
#define FW_OUTPUTS pd_OUTPUTS
#define FW_INPUTS ld_INPUTS

/* ---- text without stdio -------------------------------------------- */

static char *fw_put(char *at, const char *text) {
  while (*text != '\0') {
    *at++ = *text++;
  }
  *at = '\0';
  return at;
}

static char *fw_hex(char *at, uint64_t value, int digits) {
  static const char hex[] = "0123456789abcdef";
  for (int d = digits - 1; d >= 0; --d) {
    *at++ = hex[(value >> (4 * d)) & 0xFu];
  }
  *at = '\0';
  return at;
}

static char *fw_unsigned(char *at, unsigned long value) {
  char digits[24];
  int count = 0;
  do {
    digits[count++] = (char)('0' + value % 10);
    value /= 10;
  } while (value > 0);
  while (count > 0) {
    *at++ = digits[--count];
  }
  *at = '\0';
  return at;
}

/* value as -d.ddddde+XX: six digits, for errors, bounds and the pose (the
 * pose is compared with a tolerance: it goes through sin and cos, which
 * the host's and the target's C libraries round differently) */
static char *fw_scientific(char *at, double value) {
  int exponent = 0;
  if (value < 0.0) {
    *at++ = '-';
    value = -value;
  }
  if (value > 0.0) {
    while (value >= 10.0) {
      value /= 10.0;
      ++exponent;
    }
    while (value < 1.0) {
      value *= 10.0;
      --exponent;
    }
  }
  unsigned long mantissa = (unsigned long)(value * 100000.0 + 0.5);
  if (mantissa >= 1000000) { /* 9.999996 rounds up to 10.00000 */
    mantissa /= 10;
    ++exponent;
  }
  *at++ = (char)('0' + mantissa / 100000);
  *at++ = '.';
  for (unsigned long unit = 10000; unit > 0; unit /= 10) {
    *at++ = (char)('0' + mantissa / unit % 10);
  }
  at = fw_put(at, exponent < 0 ? "e-" : "e+");
  return fw_unsigned(at, (unsigned long)(exponent < 0 ? -exponent : exponent));
}

/* a real's bits: 16 hex digits for a double, 8 for a float */
static char *fw_bits(char *at, fw_real value) {
  if (sizeof value == 8) {
    uint64_t bits;
    memcpy(&bits, &value, 8);
    return fw_hex(at, bits, 16);
  }
  uint32_t bits;
  memcpy(&bits, &value, 4);
  return fw_hex(at, bits, 8);
}

/* FNV-1a over a real's bytes */
static uint64_t fw_hash(uint64_t hash, fw_real value) {
  unsigned char bytes[sizeof value];
  memcpy(bytes, &value, sizeof value);
  for (size_t i = 0; i < sizeof value; ++i) {
    hash = (hash ^ bytes[i]) * 0x100000001b3ull;
  }
  return hash;
}

/* ---- the run ------------------------------------------------------- */

/* The body-velocity reference at step k (m/s, m/s, rad/s): ahead, left,
 * a turn on the spot, then back and right while turning; each a quarter
 * of FW_STEPS. */
static void fw_reference(long k, fw_real r[3]) {
  long quarter = (k % FW_STEPS) / (FW_STEPS / 4);
  static const fw_real profile[4][3] = {
      {(fw_real)0.3, 0, 0},
      {0, (fw_real)0.3, 0},
      {0, 0, (fw_real)1.5},
      {(fw_real)-0.2, (fw_real)-0.2, (fw_real)-0.8}};
  for (int i = 0; i < 3; ++i) {
    r[i] = profile[quarter][i];
  }
}

/* One closed-loop step: the sensors read y = C x (the model has no
 * feedthrough, and NAME_step would give C x only together with the next
 * state, a sample too late for the law), the law makes u from [r; y],
 * the plant advances on u. */
static void fw_loop_step(FW_LAW(state) * law, FW_PLANT(state) * plant,
                         const fw_real r[3], fw_real y[FW_OUTPUTS],
                         fw_real u[3], fw_real e[FW_INPUTS]) {
  for (int i = 0; i < FW_OUTPUTS; ++i) {
    fw_real sum = 0;
    for (int j = 0; j < FW_PLANT(STATES); ++j) {
      sum += FW_PLANT(C)[i][j] * plant->x[j];
    }
    y[i] = sum;
  }
  for (int i = 0; i < 3; ++i) {
    e[i] = r[i];
  }
  for (int i = 0; i < FW_OUTPUTS; ++i) {
    e[3 + i] = y[i];
  }
  FW_LAW(step)(law, e, u);
  fw_real next[FW_OUTPUTS];
  FW_PLANT(step)(plant, u, next);
}

static int fw_failed;

static void fw_check(int ok, const char *what) {
  char line[160];
  char *at = fw_put(line, ok ? "ok: " : "FAILED: ");
  fw_put(at, what);
  fw_line(line);
  fw_failed |= !ok;
}

/* The instructions of one call of each part, over 1000 calls (the
 * target's figures for docs/embedded.md; 0 on the host, not printed). */
static void fw_instruction_counts(FW_LAW(state) * law, kiwi_core_law *core,
                                  FW_PLANT(state) * plant,
                                  const kiwi_core_kinematics *kinematics,
                                  kiwi_core_odometry *odometry,
                                  const fw_real *e, const fw_real *y) {
  enum { CALLS = 1000 };
  unsigned long counts[5];
  fw_real u[3], out[FW_OUTPUTS], body[3];
  unsigned long start = fw_instructions();
  for (int k = 0; k < CALLS; ++k) {
    FW_LAW(step)(law, e, u);
  }
  counts[0] = fw_instructions() - start;
  start = fw_instructions();
  for (int k = 0; k < CALLS; ++k) {
    kiwi_core_law_step(core, e, u);
  }
  counts[1] = fw_instructions() - start;
  start = fw_instructions();
  for (int k = 0; k < CALLS; ++k) {
    FW_PLANT(step)(plant, u, out);
  }
  counts[2] = fw_instructions() - start;
  start = fw_instructions();
  for (int k = 0; k < CALLS; ++k) {
    kiwi_core_wheels_to_body(kinematics, y + 3, body);
  }
  counts[3] = fw_instructions() - start;
  start = fw_instructions();
  for (int k = 0; k < CALLS; ++k) {
    kiwi_core_odometry_step(odometry, body, FW_LAW(TS));
  }
  counts[4] = fw_instructions() - start;
  static const char *const names[5] = {
      "generated law step (LQI, limits)", "kiwi_core_law_step",
      "generated plant step", "kiwi_core_wheels_to_body",
      "kiwi_core_odometry_step"};
  for (int i = 0; i < 5; ++i) {
    char line[160];
    char *at = fw_put(line, "# instructions per call, ");
    at = fw_put(at, names[i]);
    fw_unsigned(fw_put(at, ": "), counts[i] / CALLS);
    fw_target_line(line);
  }
}

/* The 10^4-step run: checksum, samples, the core law beside the
 * generated one, the odometry of the wheel speeds. */
static void fw_trajectory(void) {
  FW_LAW(state) law;
  FW_PLANT(state) plant;
  FW_LAW(init)(&law);
  FW_PLANT(init)(&plant);
  kiwi_core_law core;
  kiwi_core_real memory[2 * FW_LAW(STATES) + 3];
  const kiwi_core_real lower[3] = {-FW_LAW(LIMIT), -FW_LAW(LIMIT),
                                   -FW_LAW(LIMIT)},
                       upper[3] = {FW_LAW(LIMIT), FW_LAW(LIMIT), FW_LAW(LIMIT)};
  const char *why = "";
  int status = kiwi_core_law_init(
      &core, FW_LAW(STATES), FW_INPUTS, 3, &FW_LAW(A)[0][0], &FW_LAW(B)[0][0],
      &FW_LAW(C)[0][0], &FW_LAW(D)[0][0], lower, upper, &FW_LAW(W)[0][0],
      memory, sizeof memory / sizeof memory[0], &why);
  fw_check(status == KIWI_CORE_OK, why[0] ? why : "kiwi_core_law_init");
  kiwi_core_kinematics kinematics;
  status = kiwi_core_kinematics_kiwi(&kinematics, FW_R, FW_L, FW_BETA, &why);
  fw_check(status == KIWI_CORE_OK, why[0] ? why : "kiwi_core_kinematics_kiwi");
  kiwi_core_odometry odometry;
  kiwi_core_odometry_init(&odometry, 0);
  fw_real y[FW_OUTPUTS] = {0}, u[3], e[FW_INPUTS], r[3], core_u[3];
  uint64_t hash = 0xcbf29ce484222325ull;
  unsigned long mismatches = 0, start = fw_instructions();
  for (long k = 0; k < FW_STEPS; ++k) {
    fw_reference(k, r);
    fw_loop_step(&law, &plant, r, y, u, e);
    kiwi_core_law_step(&core, e, core_u);
    for (int i = 0; i < 3; ++i) {
      mismatches += memcmp(&core_u[i], &u[i], sizeof u[i]) != 0;
      hash = fw_hash(hash, u[i]);
    }
    for (int i = 0; i < FW_OUTPUTS; ++i) {
      hash = fw_hash(hash, y[i]);
    }
    fw_real body[3];
    kiwi_core_wheels_to_body(&kinematics, y + 3, body);
    kiwi_core_odometry_step(&odometry, body, FW_LAW(TS));
    if ((k + 1) % 1000 == 0) {
      char line[256];
      char *at = fw_unsigned(fw_put(line, "step "), (unsigned long)k + 1);
      for (int i = 0; i < 3; ++i) {
        at = fw_bits(fw_put(at, " "), u[i]);
      }
      for (int i = 3; i < 6; ++i) {
        at = fw_bits(fw_put(at, " "), y[i]);
      }
      fw_line(line);
      at = fw_unsigned(fw_put(line, "~pose "), (unsigned long)k + 1);
      for (int i = 0; i < 3; ++i) {
        at = fw_scientific(fw_put(at, " "), (double)odometry.pose[i]);
      }
      fw_line(line);
    }
  }
  unsigned long spent = fw_instructions() - start;
  char line[160];
  fw_hex(fw_put(line, "checksum "), hash, 16);
  fw_line(line);
  fw_check(mismatches == 0, "the core's law gives the generated law's bits");
  fw_check(core.saturated > 0, "the voltages were clipped at the limit");
  fw_unsigned(fw_put(line, "# instructions per closed-loop step (generated "
                           "law, core law, plant, kinematics, odometry): "),
              spent / FW_STEPS);
  fw_target_line(line);
  fw_instruction_counts(&law, &core, &plant, &kinematics, &odometry, e, y);
}

#ifdef KIWI_FW_SINGLE
/* |a| for the error */
static double fw_abs(double a) { return a < 0.0 ? -a : a; }

/* The float loop beside the double one for FW_STEPS steps: the largest
 * difference of the voltages and of the speeds and currents (outputs 3 to
 * 8), relative to the largest value of each, against the bound. */
static void fw_float_against_double(void) {
  lf_state lawf;
  pf_state plantf;
  ld_state lawd;
  pd_state plantd;
  lf_init(&lawf);
  pf_init(&plantf);
  ld_init(&lawd);
  pd_init(&plantd);
  float yf[FW_OUTPUTS] = {0}, uf[3], ef[FW_INPUTS], rf[3];
  double yd[FW_OUTPUTS] = {0}, ud[3], ed[FW_INPUTS];
  double worst_u = 0, scale_u = 0, worst_y = 0, scale_y = 0;
  for (long k = 0; k < FW_STEPS; ++k) {
    fw_reference(k, rf);
    fw_loop_step(&lawf, &plantf, rf, yf, uf, ef);
    for (int i = 0; i < 3; ++i) {
      ed[i] = (double)rf[i];
    }
    for (int i = 0; i < FW_OUTPUTS; ++i) { /* y = C x, as fw_loop_step */
      double sum = 0;
      for (int j = 0; j < pd_STATES; ++j) {
        sum += pd_C[i][j] * plantd.x[j];
      }
      yd[i] = sum;
      ed[3 + i] = yd[i];
    }
    ld_step(&lawd, ed, ud);
    double next[FW_OUTPUTS];
    pd_step(&plantd, ud, next);
    for (int i = 0; i < 3; ++i) {
      double d = fw_abs((double)uf[i] - ud[i]);
      worst_u = d > worst_u ? d : worst_u;
      scale_u = fw_abs(ud[i]) > scale_u ? fw_abs(ud[i]) : scale_u;
    }
    for (int i = 3; i < 9; ++i) {
      double d = fw_abs((double)yf[i] - yd[i]);
      worst_y = d > worst_y ? d : worst_y;
      scale_y = fw_abs(yd[i]) > scale_y ? fw_abs(yd[i]) : scale_y;
    }
  }
  double error_u = worst_u / scale_u, error_y = worst_y / scale_y;
  char line[200];
  char *at =
      fw_scientific(fw_put(line, "float against double: voltages "), error_u);
  at = fw_scientific(fw_put(at, ", speeds and currents "), error_y);
  at = fw_scientific(fw_put(at, " of their largest; bound "), FW_FLOAT_BOUND);
  fw_line(line);
  fw_check(error_u <= FW_FLOAT_BOUND && error_y <= FW_FLOAT_BOUND,
           "float stays within the bound of the error analysis");
}

/* 10^6 float steps of the repeating reference: the speeds and currents
 * of the last period stay within those of the second (the first starts
 * from rest, every later one from the end of the one before; the loop
 * neither drifts nor grows), and nothing is NaN. */
static void fw_float_long_run(void) {
  lf_state law;
  pf_state plant;
  lf_init(&law);
  pf_init(&plant);
  float y[FW_OUTPUTS] = {0}, u[3], e[FW_INPUTS], r[3];
  float first = 0, last = 0;
  const long steps = 1000000;
  int finite = 1;
  for (long k = 0; k < steps; ++k) {
    fw_reference(k, r);
    fw_loop_step(&law, &plant, r, y, u, e);
    float peak = 0;
    for (int i = 3; i < 9; ++i) {
      float a = y[i] < 0 ? -y[i] : y[i];
      peak = a > peak ? a : peak;
      finite &= y[i] == y[i];
    }
    if (k >= FW_STEPS && k < 2 * FW_STEPS) {
      first = peak > first ? peak : first;
    } else if (k >= steps - FW_STEPS) {
      last = peak > last ? peak : last;
    }
  }
  char line[200];
  char *at = fw_scientific(
      fw_put(line, "float, 10^6 steps: largest speed or current, second "
                   "period "),
      (double)first);
  at = fw_scientific(fw_put(at, ", last period "), (double)last);
  fw_line(line);
  fw_check(finite && last <= first * 1.0001f,
           "the float loop stays bounded over 10^6 steps");
}
#endif

int main(void) {
#ifdef KIWI_FW_SINGLE
  fw_line("kiwi firmware test: float");
#else
  fw_line("kiwi firmware test: double");
#endif
  fw_trajectory();
#ifdef KIWI_FW_SINGLE
  fw_float_against_double();
  fw_float_long_run();
#endif
  char line[120];
  fw_unsigned(fw_put(line, "# stack used, bytes: "), fw_stack_used());
  fw_target_line(line);
  fw_line(fw_failed ? "result: FAILED" : "result: passed");
  return fw_failed;
}
