/*
 * The frequencies where a SISO loop's margins can lie (crossings.h): the
 * gain and phase crossings as imaginary-axis zeros of two para-Hermitian
 * systems, and the loop's lightly damped resonances.
 *
 * With L(s) = c (sI - A)^-1 b + d and L(-s) = d - c (sI + A)^-1 b:
 *   |L(jw)|^2 - 1 = Phi(jw),  Phi(s) = L(s) L(-s) - 1, the series of L(-s)
 *     and L(s): A_Phi = [A, -b c; 0, -A], B_Phi = [b d; b],
 *     C_Phi = [c, -d c], D_Phi = d^2 - 1;
 *   2j Im L(jw) = Psi(jw),    Psi(s) = L(s) - L(-s): A_Psi = diag(A, -A),
 *     B_Psi = [b; b], C_Psi = [c, c], D_Psi = 0.
 * Their invariant zeros (SLICOT AB08ND through kiwi_lti_zeros) on the
 * imaginary axis are the crossings. Rounding moves a simple zero off the
 * axis by about eps times its condition (a tangency by sqrt(eps)), so
 * every zero within a loose band of the axis is a hint: the scan checks
 * each with the exact response, so a hint too many costs a few
 * evaluations, a hint too few a margin.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/crossings.h"
#include "base/error.h"
#include "kiwi/analysis.h"

/* A zero s counts as on the imaginary axis when |Re s| <= this * |s|. */
#define KIWI__AXIS_BAND 1e-3
/* A pole or zero is a resonance to refine around below this damping. */
#define KIWI__LIGHT_DAMPING 0.1

typedef struct kiwi__hints {
  kiwi__hint *at;
  size_t count, capacity;
} kiwi__hints;

static int kiwi__hints_add(kiwi__hints *h, double w, double width) {
  if (!(w > 0.0) || !isfinite(w)) {
    return KIWI_OK;
  }
  if (h->count == h->capacity) {
    size_t grown = h->capacity ? 2 * h->capacity : 16;
    kiwi__hint *at = realloc(h->at, grown * sizeof(kiwi__hint));
    if (at == NULL) {
      return KIWI_ENOMEM;
    }
    h->at = at;
    h->capacity = grown;
  }
  h->at[h->count].w = w;
  h->at[h->count].width = width;
  ++h->count;
  return KIWI_OK;
}

/* The imaginary-axis zeros of the 2n-state SISO system (a, b, c, d),
 * row-major, as hints at their frequencies mapped by `map` (rad/s of the
 * equivalent to rad/s of the loop). Numerical failures drop the hints. */
static int kiwi__axis_zeros(kiwi__hints *h, size_t n2, const double *a,
                            const double *b, const double *c, double d,
                            double ts) {
  kiwi_lti *sys = NULL;
  double *zeros = malloc((2 * n2 + 2) * sizeof(double));
  if (zeros == NULL) {
    return KIWI_ENOMEM;
  }
  int status = kiwi_lti_create(&sys, n2, 1, 1, 0.0, a, b, c, &d, NULL);
  size_t count = 0;
  if (status == KIWI_OK) {
    status = kiwi_lti_zeros(sys, NULL, zeros, n2 + 1, &count, NULL, NULL);
  }
  kiwi_lti_free(sys);
  int added = KIWI_OK;
  for (size_t k = 0; status == KIWI_OK && added == KIWI_OK && k < count; ++k) {
    double re = zeros[2 * k], im = zeros[2 * k + 1];
    if (im > 0.0 && fabs(re) <= KIWI__AXIS_BAND * hypot(re, im)) {
      /* the discrete loop's frequency of the Tustin equivalent's im */
      double w = ts > 0.0 ? (2.0 / ts) * atan(im * ts / 2.0) : im;
      added = kiwi__hints_add(h, w, 0.0);
    }
  }
  free(zeros);
  return added; /* a failed zero computation only loses its hints */
}

/* The crossing hints of the continuous SISO loop `sys` (n states). */
static int kiwi__zero_hints(kiwi__hints *h, const kiwi_lti *sys, double ts) {
  size_t n = kiwi_lti_state_count(sys), n2 = 2 * n;
  if (n == 0 || n2 > KIWI_LTI_MAX_DIM) {
    return KIWI_OK;
  }
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C);
  double d = kiwi_lti_data(sys, KIWI_LTI_D)[0];
  double *a = calloc(n2 * n2 + 2 * n2, sizeof(double));
  if (a == NULL) {
    return KIWI_ENOMEM;
  }
  double *b = a + n2 * n2, *c = b + n2;
  /* Phi = L(s) L(-s) - 1 */
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      a[i * n2 + j] = A[i * n + j];
      a[i * n2 + n + j] = -B[i] * C[j];
      a[(n + i) * n2 + n + j] = -A[i * n + j];
    }
    b[i] = B[i] * d;
    b[n + i] = B[i];
    c[i] = C[i];
    c[n + i] = -d * C[i];
  }
  int status = kiwi__axis_zeros(h, n2, a, b, c, d * d - 1.0, ts);
  /* Psi = L(s) - L(-s) */
  memset(a, 0, n2 * n2 * sizeof(double));
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      a[i * n2 + j] = A[i * n + j];
      a[(n + i) * n2 + n + j] = -A[i * n + j];
    }
    b[n + i] = b[i] = B[i];
    c[n + i] = c[i] = C[i];
  }
  if (status == KIWI_OK) {
    status = kiwi__axis_zeros(h, n2, a, b, c, 0.0, ts);
  }
  free(a);
  return status;
}

/* Resonance hints of the `count` complex values (poles or zeros) of a
 * loop with sampling time ts (0: continuous). */
static int kiwi__resonances(kiwi__hints *h, const double *values, size_t count,
                            double ts) {
  int status = KIWI_OK;
  for (size_t k = 0; status == KIWI_OK && k < count; ++k) {
    double re = values[2 * k], im = values[2 * k + 1];
    if (ts > 0.0) { /* s = log(z) / T */
      double radius = hypot(re, im);
      if (!(radius > 0.0)) {
        continue;
      }
      double angle = atan2(im, re);
      re = log(radius) / ts;
      im = angle / ts;
    }
    double w = hypot(re, im);
    if (im > 0.0 && w > 0.0 && fabs(re) < KIWI__LIGHT_DAMPING * w) {
      status = kiwi__hints_add(h, w, fabs(re) / w);
    }
  }
  return status;
}

/* The loop's poles and zeros as resonance hints. */
static int kiwi__pole_zero_hints(kiwi__hints *h, const kiwi_lti *loop) {
  size_t n = kiwi_lti_state_count(loop);
  double *values = malloc((2 * n + 2) * sizeof(double));
  if (values == NULL) {
    return KIWI_ENOMEM;
  }
  double ts = kiwi_lti_ts(loop);
  int status = KIWI_OK;
  if (kiwi_lti_poles(loop, values, n, NULL) == KIWI_OK) {
    status = kiwi__resonances(h, values, n, ts);
  }
  size_t count = 0;
  if (status == KIWI_OK &&
      kiwi_lti_zeros(loop, NULL, values, n, &count, NULL, NULL) == KIWI_OK) {
    status = kiwi__resonances(h, values, count, ts);
  }
  free(values);
  return status;
}

/*
 * The continuous system whose response at s = j (2/T) tan(wT/2) is the
 * discrete SISO loop's at z = e^(jwT): z = (1 + sk)/(1 - sk), k = T/2,
 * with F = I + A gives
 *   Ac = F^-1 (A - I) / k,  Bc = F^-1 B,  Cc = (2/k) C F^-1,
 *   Dc = D - C F^-1 B.
 * KIWI_ESINGULAR when A has an eigenvalue at z = -1 (F singular).
 */
static int kiwi__bilinear(kiwi_lti **out, const kiwi_lti *loop) {
  size_t n = kiwi_lti_state_count(loop);
  double k = kiwi_lti_ts(loop) / 2.0;
  const double *A = kiwi_lti_data(loop, KIWI_LTI_A);
  const double *B = kiwi_lti_data(loop, KIWI_LTI_B);
  const double *C = kiwi_lti_data(loop, KIWI_LTI_C);
  double d = kiwi_lti_data(loop, KIWI_LTI_D)[0];
  size_t cols = n + 1; /* [A - I, B] */
  double *f = malloc((2 * n * n + n * cols + 2 * n + 1) * sizeof(double));
  lapack_int *pivots = malloc((n + 1) * sizeof(lapack_int));
  int status = f != NULL && pivots != NULL ? KIWI_OK : KIWI_ENOMEM;
  if (status == KIWI_OK) {
    double *ft = f + n * n, *rhs = ft + n * n, *c = rhs + n * cols;
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) {
        double eye = i == j ? 1.0 : 0.0;
        f[i * n + j] = A[i * n + j] + eye;
        ft[j * n + i] = A[i * n + j] + eye;
        rhs[i * cols + j] = A[i * n + j] - eye;
      }
      rhs[i * cols + n] = B[i];
      c[i] = C[i];
    }
    lapack_int fn = (lapack_int)n;
    if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, fn, (lapack_int)cols, f, fn, pivots,
                      rhs, (lapack_int)cols) != 0 ||
        LAPACKE_dgesv(LAPACK_ROW_MAJOR, fn, 1, ft, fn, pivots, c, 1) != 0) {
      status = KIWI_ESINGULAR;
    }
    /* rhs = F^-1 [A - I, B]; c = F^-T C' */
    double *ac = f, *bc = ft, dc = d;
    for (size_t i = 0; status == KIWI_OK && i < n; ++i) {
      for (size_t j = 0; j < n; ++j) {
        ac[i * n + j] = rhs[i * cols + j] / k;
      }
      bc[i] = rhs[i * cols + n];
      dc -= C[i] * bc[i];
      c[i] *= 2.0 / k;
    }
    if (status == KIWI_OK) {
      status = kiwi_lti_create(out, n, 1, 1, 0.0, ac, bc, c, &dc, NULL);
    }
  }
  free(f);
  free(pivots);
  return status;
}

int kiwi__crossing_hints(const kiwi_lti *loop, kiwi__hint **out, size_t *count,
                         const char *who, kiwi_error *err) {
  kiwi__hints h = {NULL, 0, 0};
  *out = NULL;
  *count = 0;
  double ts = kiwi_lti_ts(loop);
  int status = kiwi__pole_zero_hints(&h, loop);
  if (status == KIWI_OK && ts == 0.0) {
    status = kiwi__zero_hints(&h, loop, 0.0);
  } else if (status == KIWI_OK) {
    /* the Tustin equivalent; none for a pole at z = -1 */
    kiwi_lti *equivalent = NULL;
    int made = kiwi__bilinear(&equivalent, loop);
    if (made == KIWI_OK) {
      status = kiwi__zero_hints(&h, equivalent, ts);
    } else if (made == KIWI_ENOMEM) {
      status = made;
    }
    kiwi_lti_free(equivalent);
  }
  if (status != KIWI_OK) {
    free(h.at);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory for the crossings", who);
  }
  *out = h.at;
  *count = h.count;
  return KIWI_OK;
}
