/*
 * Wheel-speed control on the real-time step (kiwi_stepper, 1 kHz, the
 * zero-order-hold model of the Ethon), two ways:
 *
 *   A. one PI controller per wheel, each tuned on its own wheel as if the
 *      wheels were independent (the common practice the paper calls not
 *      the best): the integral time cancels the mechanical time constant,
 *      u_i = kp_i (e_i + I_i / tau);
 *   B. a controller designed on the full model: a PI law asks for wheel
 *      accelerations a = 2 w0 e + w0^2 I, and the model turns them into
 *      voltages through the full, coupled inertia Mt (Mt = diag(kt) A6^-1,
 *      with A6 = Mt^-1 diag(kt) the current-to-acceleration block of A),
 *      u = R/kt (Mt a + B w) + ke/n w: the cross effect of one wheel on the
 *      others is cancelled instead of fought by the other loops.
 *
 * Both follow the same wheel-speed references (drive along xi, turn, drive
 * along eta) with the same closed-loop speed; the program prints the RMS
 * and the worst tracking error of each.
 */
#include <kiwi.h>
#include <math.h>
#include <stdio.h>

enum { N = 9, M = 3, P = 12, STEPS = 1500 };

/* Inverse of a 3 x 3 row-major matrix by cofactors (fine at 3 x 3). */
static int invert3(const double a[9], double inv[9]) {
  double c[9] = {a[4] * a[8] - a[5] * a[7], a[5] * a[6] - a[3] * a[8],
                 a[3] * a[7] - a[4] * a[6], a[2] * a[7] - a[1] * a[8],
                 a[0] * a[8] - a[2] * a[6], a[1] * a[6] - a[0] * a[7],
                 a[1] * a[5] - a[2] * a[4], a[2] * a[3] - a[0] * a[5],
                 a[0] * a[4] - a[1] * a[3]};
  double det = a[0] * c[0] + a[1] * c[1] + a[2] * c[2];
  if (fabs(det) < 1e-300) {
    return -1;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      inv[3 * i + j] = c[3 * j + i] / det;
    }
  }
  return 0;
}

typedef struct plant {
  double R[3], kt[3], ke[3], damping[3], n; /* ohm, N*m/A, V*s/rad, ... */
  double Mt[9];                             /* kg*m^2, coupled inertia */
  double tau[3], gain[3]; /* s, rad/s per V: each wheel on its own */
} plant;

/* The wheel-speed reference (rad/s) at step k of 1 ms. */
static void reference(const kiwi_params *robot, int k, double w[3]) {
  double body[3] = {0, 0, 0};
  if (k < 500) {
    body[0] = 0.005; /* m/s along xi */
  } else if (k < 1000) {
    body[2] = 0.02; /* rad/s */
  } else {
    body[1] = 0.005; /* m/s along eta */
  }
  kiwi_kinematics_body_to_wheels(robot, body, w, NULL);
}

/* Runs one controller; returns the RMS tracking error, *worst the peak. */
static double run(kiwi_stepper *stepper, const kiwi_params *robot,
                  const plant *pl, int full_model, double *worst) {
  kiwi_stepper_reset(stepper, NULL);
  const double ts = 1e-3, w0 = 4.0 / pl->tau[0]; /* 1/s, both designs */
  double integral[3] = {0, 0, 0}, sum = 0.0, y[P];
  *worst = 0.0;
  for (int k = 0; k < STEPS; ++k) {
    double ref[3], e[3], u[3];
    reference(robot, k, ref);
    const double *x = kiwi_stepper_state(stepper);
    const double *w = x + 3; /* wheel speeds, rad/s */
    for (int i = 0; i < 3; ++i) {
      e[i] = ref[i] - w[i];
      integral[i] += ts * e[i];
      sum += e[i] * e[i];
      *worst = fmax(*worst, fabs(e[i]));
    }
    if (!full_model) {
      for (int i = 0; i < 3; ++i) {
        double kp = pl->tau[i] * w0 / pl->gain[i];
        u[i] = kp * (e[i] + integral[i] / pl->tau[i]);
      }
    } else {
      double a[3];
      for (int i = 0; i < 3; ++i) {
        a[i] = 2.0 * w0 * e[i] + w0 * w0 * integral[i];
      }
      for (int i = 0; i < 3; ++i) {
        double torque = pl->damping[i] * w[i];
        for (int j = 0; j < 3; ++j) {
          torque += pl->Mt[3 * i + j] * a[j];
        }
        u[i] = pl->R[i] / pl->kt[i] * torque + pl->ke[i] / pl->n * w[i];
      }
    }
    kiwi_stepper_step(stepper, u, y);
  }
  return sqrt(sum / (3.0 * STEPS));
}

static int setup(const kiwi_params *robot, const kiwi_lti *model, plant *pl) {
  const char *names[4] = {"R_", "kt_", "ke_", "B_"};
  double *targets[4] = {pl->R, pl->kt, pl->ke, pl->damping};
  for (int q = 0; q < 4; ++q) {
    for (int i = 0; i < 3; ++i) {
      char name[8];
      snprintf(name, sizeof name, "%s%d", names[q], i + 1);
      kiwi_params_get(robot, name, &targets[q][i], NULL);
    }
  }
  double n1, n2;
  kiwi_params_get(robot, "n_1", &n1, NULL);
  kiwi_params_get(robot, "n_2", &n2, NULL);
  pl->n = n1 * n2;
  const double *A = kiwi_lti_data(model, KIWI_LTI_A);
  double A6[9], A6inv[9];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      A6[3 * i + j] = A[N * (3 + i) + 6 + j];
    }
  }
  if (invert3(A6, A6inv) != 0) {
    return -1;
  }
  for (int i = 0; i < 9; ++i) {
    pl->Mt[i] = pl->kt[i / 3] * A6inv[i];
  }
  /* each wheel alone: the steady gain kt / (R B + kt ke / n) and the time
   * constant of its inertia Mt_ii against the total damping */
  for (int i = 0; i < 3; ++i) {
    double loss = pl->R[i] * pl->damping[i] + pl->kt[i] * pl->ke[i] / pl->n;
    pl->gain[i] = pl->kt[i] / loss;
    pl->tau[i] = pl->Mt[4 * i] * pl->R[i] / loss;
  }
  return 0;
}

int main(void) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *robot = NULL;
  kiwi_lti *model = NULL, *sampled = NULL;
  kiwi_stepper *stepper = NULL;
  int status = kiwi_params_create_ethon(&robot, &err);
  if (status == KIWI_OK) {
    status = kiwi_model_create(&model, robot, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_c2d(&sampled, model, 1e-3, NULL, &err);
  }
  if (status == KIWI_OK) {
    status = kiwi_stepper_create(&stepper, sampled, &err);
  }
  plant pl;
  if (status == KIWI_OK && setup(robot, model, &pl) != 0) {
    status = KIWI_ENUMERIC;
  }
  if (status != KIWI_OK) {
    fprintf(stderr, "speed_control: %s\n", err.message);
    return 1;
  }
  printf("wheel time constant %.1f ms, closed loop %.1f ms\n", 1e3 * pl.tau[0],
         1e3 * pl.tau[0] / 4.0);
  double worst_a, worst_b;
  double rms_a = run(stepper, robot, &pl, 0, &worst_a);
  double rms_b = run(stepper, robot, &pl, 1, &worst_b);
  printf("A. PI per wheel:      RMS error %.3e rad/s, worst %.3e rad/s\n",
         rms_a, worst_a);
  printf("B. full-model design: RMS error %.3e rad/s, worst %.3e rad/s\n",
         rms_b, worst_b);
  printf("the full-model controller tracks better: %s\n",
         rms_b < rms_a ? "yes" : "no");
  kiwi_stepper_free(stepper);
  kiwi_lti_free(sampled);
  kiwi_model_free(model);
  kiwi_params_free(robot);
  return 0;
}
