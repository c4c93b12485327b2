/*
 * The bound on the float loop's distance from the double one that the
 * test firmware checks (docs/embedded.md, "Float against double"), from a
 * first-order rounding-error analysis on the generated double matrices
 * (gen/ld.h, gen/pd.h) and the double loop of fw_main.c:
 *
 *   each computed sum of N products carries an error of at most
 *   (gamma_N + u) sum |a_j x_j|, gamma_N = N u / (1 - N u), u = 2^-24:
 *   gamma_N for the arithmetic, u for the coefficient rounded to float;
 *   these local errors, of the plant's state, the law's state, the
 *   measurements and the voltages, enter the closed loop as delta_k;
 *   the loop carries them by Phi (the loop without limits, the wheel
 *   angles left out: nothing reads them), so that, entrywise,
 *   |eps| <= G delta_max with G = sum_j |Phi^j|, the worst case over
 *   every sign of every rounding.
 *
 * While a voltage is clipped its error is zero and the law's state
 * follows A - W C (spectral radius 0 for the LQI's integrators), so the
 * unclipped loop is the worse case to first order. Prints the relative
 * bound (of the largest speed or current, and of the largest voltage: the
 * larger of the two) for -DFW_FLOAT_BOUND=.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ld.h"
#include "pd.h"

#define NP pd_STATES
#define NL ld_STATES
#define NY pd_OUTPUTS
#define NE ld_INPUTS
#define FIRST 3 /* the first state after the wheel angles */
#define NR (NP - FIRST + NL)

static double gamma_of(int terms) {
  const double u = ldexp(1.0, -24);
  return terms * u / (1.0 - terms * u) + u;
}

static void reference(long k, double r[3]) {
  static const double profile[4][3] = {
      {0.3, 0, 0}, {0, 0.3, 0}, {0, 0, 1.5}, {-0.2, -0.2, -0.8}};
  long quarter = (k % 10000) / 2500;
  for (int i = 0; i < 3; ++i) {
    r[i] = (double)(float)profile[quarter][i];
  }
}

/* G = sum_j |Phi^j| (entrywise) of the reduced loop: the worst-case gain
 * from a local error bounded by delta (entrywise) to the state error,
 * |eps| <= G delta. 0 when the loop does not settle. */
static double gain[NR][NR];

static int loop_gain(void) {
  static double phi[NR][NR], power[NR][NR], next[NR][NR];
  /* u = Cl z + Dl_y C x, x+ = A x + B u, z+ = Al z + Bl_y C x */
  for (int i = 0; i < NR; ++i) {
    for (int j = 0; j < NR; ++j) {
      int pi = i < NP - FIRST, pj = j < NP - FIRST;
      int a = pi ? i + FIRST : i - (NP - FIRST);
      int b = pj ? j + FIRST : j - (NP - FIRST);
      double s = 0.0;
      if (pi && pj) {
        s = pd_A[a][b];
        for (int k = 0; k < 3; ++k) {
          for (int q = 0; q < NY; ++q) {
            s += pd_B[a][k] * ld_D[k][3 + q] * pd_C[q][b];
          }
        }
      } else if (pi) {
        for (int k = 0; k < 3; ++k) {
          s += pd_B[a][k] * ld_C[k][b];
        }
      } else if (pj) {
        for (int q = 0; q < NY; ++q) {
          s += ld_B[a][3 + q] * pd_C[q][b];
        }
      } else {
        s = ld_A[a][b];
      }
      phi[i][j] = s;
      power[i][j] = i == j;
    }
  }
  for (long step = 0; step < 1000000; ++step) {
    double norm = 0.0, total = 0.0;
    for (int i = 0; i < NR; ++i) {
      for (int j = 0; j < NR; ++j) {
        gain[i][j] += fabs(power[i][j]);
        norm = fmax(norm, fabs(power[i][j]));
        total = fmax(total, gain[i][j]);
      }
    }
    if (norm < 1e-13 * total) {
      return 1;
    }
    for (int i = 0; i < NR; ++i) {
      for (int j = 0; j < NR; ++j) {
        double s = 0.0;
        for (int k = 0; k < NR; ++k) {
          s += phi[i][k] * power[k][j];
        }
        next[i][j] = s;
      }
    }
    memcpy(power, next, sizeof power);
  }
  return 0;
}

int main(void) {
  int settles = loop_gain();
  ld_state law;
  pd_state plant;
  ld_init(&law);
  pd_init(&plant);
  /* the largest local error of each reduced state, measurement and
   * voltage over the run, and the largest values */
  double delta[NR] = {0}, dy_max[NY] = {0}, du_max[3] = {0};
  double scale_y = 0, scale_u = 0;
  for (long k = 0; k < 10000; ++k) {
    double r[3], y[NY], e[NE], u[3], next[NY], dy[NY], du[3];
    reference(k, r);
    for (int i = 0; i < NY; ++i) {
      double s = 0.0, a = 0.0;
      for (int j = 0; j < NP; ++j) {
        s += pd_C[i][j] * plant.x[j];
        a += fabs(pd_C[i][j] * plant.x[j]);
      }
      y[i] = s;
      dy[i] = gamma_of(NP) * a;
      dy_max[i] = fmax(dy_max[i], dy[i]);
      scale_y = i >= 3 && i < 9 ? fmax(scale_y, fabs(s)) : scale_y;
    }
    memcpy(e, r, sizeof r);
    memcpy(e + 3, y, sizeof y);
    for (int i = 0; i < 3; ++i) { /* the voltages */
      double s = 0.0, a = 0.0;
      for (int j = 0; j < NL; ++j) {
        s += ld_C[i][j] * law.x[j];
        a += fabs(ld_C[i][j] * law.x[j]);
      }
      for (int j = 0; j < NE; ++j) {
        s += ld_D[i][j] * e[j];
        a += fabs(ld_D[i][j] * e[j]);
      }
      du[i] = gamma_of(NL + NE) * a;
      du_max[i] = fmax(du_max[i], du[i]);
      scale_u = fmax(scale_u, fabs(s));
    }
    for (int i = 0; i < NL; ++i) { /* the law's state, and y's error fed */
      double a = 0.0;
      for (int j = 0; j < NL; ++j) {
        a += fabs(ld_A[i][j] * law.x[j]);
      }
      for (int j = 0; j < NE; ++j) {
        a += fabs(ld_B[i][j] * e[j]);
      }
      for (int q = 0; q < NY; ++q) {
        a += fabs(ld_B[i][3 + q]) * dy[q] / gamma_of(NL + NE);
      }
      double d = gamma_of(NL + NE) * a;
      delta[NP - FIRST + i] = fmax(delta[NP - FIRST + i], d);
    }
    ld_step(&law, e, u);
    for (int i = FIRST; i < NP; ++i) { /* the plant's state, u's error fed */
      double a = 0.0, fed = 0.0;
      for (int j = 0; j < NP; ++j) {
        a += fabs(pd_A[i][j] * plant.x[j]);
      }
      for (int j = 0; j < 3; ++j) {
        a += fabs(pd_B[i][j] * u[j]);
        double dy_fed = 0.0; /* the measurements' error through Dl */
        for (int q = 0; q < NY; ++q) {
          dy_fed += fabs(ld_D[j][3 + q]) * dy[q];
        }
        fed += fabs(pd_B[i][j]) * (du[j] + dy_fed);
      }
      delta[i - FIRST] = fmax(delta[i - FIRST], gamma_of(NP + 3) * a + fed);
    }
    pd_step(&plant, u, next);
  }
  double eps[NR]; /* |state error| <= G delta */
  for (int i = 0; i < NR; ++i) {
    eps[i] = 0.0;
    for (int j = 0; j < NR; ++j) {
      eps[i] += gain[i][j] * delta[j];
    }
  }
  double bound_y = 0.0, bound_u = 0.0;
  for (int i = 3; i < 9; ++i) { /* y = C x */
    double b = dy_max[i];
    for (int j = FIRST; j < NP; ++j) {
      b += fabs(pd_C[i][j]) * eps[j - FIRST];
    }
    bound_y = fmax(bound_y, b / scale_y);
  }
  for (int k = 0; k < 3; ++k) { /* u = Cl z + Dl_y C x */
    double b = du_max[k];
    for (int j = FIRST; j < NP; ++j) {
      double s = 0.0;
      for (int q = 0; q < NY; ++q) {
        s += ld_D[k][3 + q] * pd_C[q][j];
      }
      b += fabs(s) * eps[j - FIRST];
    }
    for (int j = 0; j < NL; ++j) {
      b += fabs(ld_C[k][j]) * eps[NP - FIRST + j];
    }
    bound_u = fmax(bound_u, b / scale_u);
  }
  fprintf(stderr,
          "fw_bound: relative bound %.4g (speeds, currents) and %.4g "
          "(voltages)\n",
          bound_y, bound_u);
  printf("%.3e\n", fmax(bound_y, bound_u));
  return settles ? 0 : 1;
}
