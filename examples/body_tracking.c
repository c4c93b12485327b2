/*
 * Body-velocity tracking for the Festo Robotino 2 (params/robotino.csv)
 * through the sampled-data loop (kiwi/loop.h): each controller runs every
 * 1 ms against the continuous extended model, integrated by CVODE, with
 * the 24 V supply limit and Coulomb friction at every wheel; the wheel
 * speeds it measures are quantised as an encoder differenced every 1 ms
 * sees them. Three designs of kiwi_body_law (kiwi/control_laws.h):
 *
 *   PI   inverse kinematics and one PI per wheel, tuned on wheel 1 alone;
 *   LQI  LQR with integral action on the coupled speed model, measuring
 *        the (quantised) wheel speeds and the motor currents;
 *   LQG  the same gains on a Kalman estimate from the quantised wheel
 *        speeds alone (the encoders, nothing else).
 *
 * The reference, as a motion planner gives it (ramps of 0.3 s, linear
 * between its points), drives along xi at 0.5 m/s, then sideways along
 * eta at 0.3 m/s while turning at 1 rad/s, then stops. Prints each design's RMS
 * tracking error, peak voltage and electrical energy; with a file name argument
 * it also writes the runs as CSV (docs/figures/make.sh draws them).
 */
#include <kiwi.h>
#include <math.h>
#include <stdio.h>

enum { SAMPLES = 3001, DESIGNS = 3, P = 15, M = 3 };

static const double TS = 0.001; /* s */
/* an encoder of 2048 counts on the motor behind the 16:1 gear, differenced
 * every 1 ms: 2 pi / (2048 * 16) rad / 1 ms (rad/s) */
static const double QUANTUM =
    2.0 * 3.14159265358979323846 / (2048.0 * 16.0) / 0.001;
static const double FRICTION = 0.08; /* N m at the wheel: the motor's
                                        no-load current 0.1 A x kt x 16 */

/* The reference (v_xi, v_eta in m/s, omega in rad/s) at its times (s),
 * linear in between, 0 after the last. */
enum { POINTS = 6 };
static const double times[POINTS] = {0.0, 0.3, 1.0, 1.3, 2.0, 2.3};
static const double refs[3 * POINTS] = {0.0, 0.0, 0.0, 0.5, 0.0, 0.0,
                                        0.5, 0.0, 0.0, 0.0, 0.3, 1.0,
                                        0.0, 0.3, 1.0, 0.0, 0.0, 0.0};

/* The reference at t (s), as the loop reads the table. */
static void reference_at(double t, double r[3]) {
  size_t k = 0;
  while (k + 1 < POINTS && times[k + 1] <= t) {
    ++k;
  }
  double a = k + 1 < POINTS ? (t - times[k]) / (times[k + 1] - times[k]) : 0;
  for (int i = 0; i < 3; ++i) {
    r[i] = k + 1 < POINTS
               ? refs[3 * k + i] + a * (refs[3 * k + 3 + i] - refs[3 * k + i])
               : refs[3 * k + i];
  }
}

static int fail(const kiwi_error *err) {
  fprintf(stderr, "FAILED: %s\n", err->message);
  return 1;
}

typedef struct {
  double rms, peak, energy; /* m/s (omega as l omega), V, J */
} score;

/* RMS of the velocity error over the run (l omega in m/s for the turn),
 * the largest voltage the controller asked for, and the energy the motors
 * drew (sum of u i dt, u as the supply limits it). */
static score score_run(const double *y, const double *u, double l,
                       double supply) {
  score s = {0.0, 0.0, 0.0};
  for (size_t k = 0; k < SAMPLES; ++k) {
    double r[3];
    reference_at((double)k * TS, r);
    const double *yk = y + k * P;
    double ex = yk[KIWI_MODEL_OUTPUT_V_XI] - r[0];
    double ey = yk[KIWI_MODEL_OUTPUT_V_ETA] - r[1];
    double ew = l * (yk[KIWI_MODEL_OUTPUT_OMEGA] - r[2]);
    s.rms += ex * ex + ey * ey + ew * ew;
    for (int i = 0; i < M; ++i) {
      double applied = fmax(-supply, fmin(supply, u[k * M + i]));
      s.peak = fmax(s.peak, fabs(u[k * M + i]));
      s.energy += applied * yk[KIWI_MODEL_OUTPUT_I_1 + i] * TS;
    }
  }
  s.rms = sqrt(s.rms / SAMPLES);
  return s;
}

int main(int argc, char **argv) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *robot = NULL;
  double supply = 0.0; /* V: the file's V_supply, its batteries */
  if (kiwi_params_load(&robot, "params/robotino.csv", &err) != KIWI_OK ||
      kiwi_params_get(robot, "V_supply", &supply, &err) != KIWI_OK) {
    return fail(&err);
  }
  for (int i = 1; i <= 3; ++i) {
    char name[8];
    snprintf(name, sizeof name, "Tc_%d", i);
    if (kiwi_params_set(robot, name, FRICTION, &err) != KIWI_OK) {
      return fail(&err);
    }
  }
  double l = 0.0;
  if (kiwi_params_get(robot, "l", &l, &err) != KIWI_OK) {
    return fail(&err);
  }
  static double y[DESIGNS][SAMPLES * P], u[DESIGNS][SAMPLES * M];
  static const char *const names[DESIGNS] = {"PI", "LQI", "LQG"};
  const kiwi_body_design designs[DESIGNS] = {KIWI_BODY_PI, KIWI_BODY_LQI,
                                             KIWI_BODY_LQG};
  const size_t wheel_speeds[3] = {KIWI_MODEL_OUTPUT_DPHI_1,
                                  KIWI_MODEL_OUTPUT_DPHI_2,
                                  KIWI_MODEL_OUTPUT_DPHI_3};
  kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
  ext.saturation = 1;
  ext.friction = 1;
  kiwi_loop_options loop = KIWI_LOOP_OPTIONS_INIT;
  loop.quantum = QUANTUM;
  loop.quantised = wheel_speeds;
  loop.quantised_count = 3;
  kiwi_input reference =
      kiwi_input_table(KIWI_INPUT_LINEAR, times, refs, POINTS);
  score scores[DESIGNS];
  printf("Robotino 2 at 1 kHz, %.0f V limit, Coulomb friction %.2f N m per "
         "wheel,\nwheel speeds quantised to %.3f rad/s; reference: 0.5 m/s "
         "along xi, then\n0.3 m/s along eta turning at 1 rad/s, then stop "
         "(ramps of 0.3 s, 3 s)\n\n",
         supply, FRICTION, QUANTUM);
  for (int d = 0; d < DESIGNS; ++d) {
    kiwi_body_options options = KIWI_BODY_OPTIONS_INIT;
    options.design = designs[d];
    options.speed_noise = QUANTUM / sqrt(12.0); /* the rounding's spread */
    kiwi_lti *law = NULL;
    if (kiwi_body_law(&law, robot, TS, &options, &err) != KIWI_OK ||
        kiwi_loop_simulate(NULL, robot, &ext, law, 3, &reference, SAMPLES,
                           &loop, y[d], SAMPLES * P, u[d], SAMPLES * M,
                           &err) != KIWI_OK) {
      kiwi_lti_free(law);
      kiwi_params_free(robot);
      return fail(&err);
    }
    kiwi_lti_free(law);
    scores[d] = score_run(y[d], u[d], l, supply);
    printf("%-3s  RMS error %.5f m/s   peak command %5.1f V   energy %6.1f "
           "J\n",
           names[d], scores[d].rms, scores[d].peak, scores[d].energy);
  }
  int better = scores[1].rms < scores[0].rms && scores[2].rms < scores[0].rms;
  printf("\nthe model-based designs track better than the PI: %s "
         "(LQI %.0f %%, LQG %.0f %% of its error)\n",
         better ? "yes" : "no", 100.0 * scores[1].rms / scores[0].rms,
         100.0 * scores[2].rms / scores[0].rms);
  if (argc > 1) {
    FILE *csv = fopen(argv[1], "w");
    if (csv == NULL) {
      perror(argv[1]);
      kiwi_params_free(robot);
      return 1;
    }
    fputs("t,r_v_xi,r_v_eta,r_omega", csv);
    for (int d = 0; d < DESIGNS; ++d) {
      fprintf(csv, ",v_xi_%s,v_eta_%s,omega_%s,u_1_%s", names[d], names[d],
              names[d], names[d]);
    }
    fputc('\n', csv);
    for (size_t k = 0; k < SAMPLES; ++k) {
      double r[3];
      reference_at((double)k * TS, r);
      fprintf(csv, "%.4f,%.6g,%.6g,%.6g", (double)k * TS, r[0], r[1], r[2]);
      for (int d = 0; d < DESIGNS; ++d) {
        const double *yk = y[d] + k * P;
        fprintf(csv, ",%.6g,%.6g,%.6g,%.6g", yk[KIWI_MODEL_OUTPUT_V_XI],
                yk[KIWI_MODEL_OUTPUT_V_ETA], yk[KIWI_MODEL_OUTPUT_OMEGA],
                u[d][k * M]);
      }
      fputc('\n', csv);
    }
    fclose(csv);
  }
  kiwi_params_free(robot);
  return better ? 0 : 1;
}
