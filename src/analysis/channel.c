/*
 * One channel on its minimal realisation (see channel.h): structural paths,
 * the reduction, and what the analyses read off it.
 */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/channel.h"
#include "numeric/complex_value.h"
#include "numeric/dense.h"
#include "base/error.h"
#include "numeric/balance.h"
#include "numeric/slicot.h"
#include "numeric/staircase.h"

/* ---- structural paths ---------------------------------------------------- */

/* Breadth-first search from the states already at distance 0 or 1 in
 * `dist` (listed in queue[0 .. tail)), along the adjacency lists
 * (start[k] .. start[k + 1] in `next`). */
static void kiwi__bfs(size_t *dist, size_t *queue, size_t tail,
                      const size_t *start, const size_t *next) {
  for (size_t head = 0; head < tail; ++head) {
    size_t l = queue[head];
    for (size_t e = start[l]; e < start[l + 1]; ++e) {
      size_t k = next[e];
      if (dist[k] == KIWI__NO_PATH) {
        dist[k] = dist[l] + 1;
        queue[tail++] = k;
      }
    }
  }
}

int kiwi__paths_create(kiwi__paths *paths, const kiwi_lti *sys, const char *who,
                       kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C);
  size_t nonzeros = 0;
  for (size_t k = 0; k < n * n; ++k) {
    nonzeros += A[k] != 0.0;
  }
  paths->n = n;
  paths->m = m;
  paths->p = p;
  paths->from_input =
      malloc(((m + p) * n + 2 * nonzeros + 2 * (n + 1) + n) * sizeof(size_t));
  if (paths->from_input == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  paths->to_output = paths->from_input + m * n;
  /* adjacency: forward[l] lists k with A(k,l) != 0 (x_l drives x_k),
   * backward[l] lists k with A(l,k) != 0 (x_k drives x_l) */
  size_t *fstart = paths->to_output + p * n, *bstart = fstart + n + 1;
  size_t *fnext = bstart + n + 1, *bnext = fnext + nonzeros,
         *queue = bnext + nonzeros;
  fstart[0] = bstart[0] = 0;
  for (size_t l = 0, fe = 0, be = 0; l < n; ++l) {
    for (size_t k = 0; k < n; ++k) {
      if (A[k * n + l] != 0.0) {
        fnext[fe++] = k;
      }
      if (A[l * n + k] != 0.0) {
        bnext[be++] = k;
      }
    }
    fstart[l + 1] = fe;
    bstart[l + 1] = be;
  }
  /* from each input forward (u_j -> x_k is one step), from each output
   * backward (x_k -> y_i is none) */
  for (size_t s = 0; s < m + p; ++s) {
    int input = s < m;
    size_t *dist =
        input ? paths->from_input + s * n : paths->to_output + (s - m) * n;
    size_t start = input ? 1 : 0, tail = 0;
    for (size_t k = 0; k < n; ++k) {
      int edge = input ? B[k * m + s] != 0.0 : C[(s - m) * n + k] != 0.0;
      dist[k] = edge ? start : KIWI__NO_PATH;
      if (edge) {
        queue[tail++] = k;
      }
    }
    kiwi__bfs(dist, queue, tail, input ? fstart : bstart,
              input ? fnext : bnext);
  }
  return KIWI_OK;
}

void kiwi__paths_free(kiwi__paths *paths) {
  free(paths->from_input);
  paths->from_input = NULL;
  paths->to_output = NULL;
}

int kiwi__paths_connect(const kiwi__paths *paths, size_t i, size_t j) {
  const size_t *from = paths->from_input + j * paths->n,
               *to = paths->to_output + i * paths->n;
  for (size_t k = 0; k < paths->n; ++k) {
    if (from[k] != KIWI__NO_PATH && to[k] != KIWI__NO_PATH) {
      return 1;
    }
  }
  return 0;
}

size_t kiwi__paths_relative_degree(const kiwi__paths *paths,
                                   const kiwi_lti *sys, size_t i, size_t j) {
  if (kiwi_lti_data(sys, KIWI_LTI_D)[i * paths->m + j] != 0.0) {
    return 0;
  }
  const size_t *from = paths->from_input + j * paths->n,
               *to = paths->to_output + i * paths->n;
  size_t best = KIWI__NO_PATH;
  for (size_t k = 0; k < paths->n; ++k) {
    if (from[k] != KIWI__NO_PATH && to[k] != KIWI__NO_PATH &&
        from[k] + to[k] < best) {
      best = from[k] + to[k];
    }
  }
  return best;
}

/* ---- the minimal realisation --------------------------------------------- */

int kiwi__channel_create(kiwi__channel *ch, const kiwi_lti *sys,
                         const kiwi__paths *paths, size_t i, size_t j,
                         double tol, const char *who, kiwi_error *err) {
  size_t n = paths->n, m = paths->m;
  memset(ch, 0, sizeof *ch);
  ch->ts = kiwi_lti_ts(sys);
  ch->tol = tol;
  ch->d = kiwi_lti_data(sys, KIWI_LTI_D)[i * m + j];
  ch->relative_degree = kiwi__paths_relative_degree(paths, sys, i, j);
  const size_t *from = paths->from_input + j * n,
               *to = paths->to_output + i * n;
  size_t ns = 0;
  for (size_t k = 0; k < n; ++k) {
    ns += from[k] != KIWI__NO_PATH && to[k] != KIWI__NO_PATH;
  }
  if (ns == 0) {
    return KIWI_OK; /* the constant d */
  }
  ch->block = malloc((ns * ns + 3 * ns) * sizeof(double) + ns * sizeof(size_t));
  if (ch->block == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *a = ch->block, *b = a + ns * ns, *c = b + ns, *scale = c + ns;
  size_t *states = (size_t *)(scale + ns);
  for (size_t k = 0, at = 0; k < n; ++k) {
    if (from[k] != KIWI__NO_PATH && to[k] != KIWI__NO_PATH) {
      states[at++] = k;
    }
  }
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C);
  for (size_t r = 0; r < ns; ++r) {
    for (size_t q = 0; q < ns; ++q) {
      a[q * ns + r] = A[states[r] * n + states[q]];
    }
    b[r] = B[states[r] * m + j];
    c[r] = C[i * n + states[r]];
  }
  kiwi__fint info = kiwi__balance('A', ns, 1, 1, a, ns, b, ns, c, 1, scale);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC, "%s: balancing failed (info = %d)",
                      who, info);
  }
  ch->a_norm = kiwi__frobenius(a, ns, ns, ns);
  size_t order = 0;
  int status =
      kiwi__minimal_realisation(ns, 1, 1, a, b, c, tol, &order, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  /* pack the minimal part: a (leading dimension ns -> order), b, c */
  for (size_t q = 0; q < order; ++q) {
    memmove(a + q * order, a + q * ns, order * sizeof(double));
  }
  memmove(a + order * order, b, order * sizeof(double));
  memmove(a + order * order + order, c, order * sizeof(double));
  ch->order = order;
  ch->a = a;
  ch->b = a + order * order;
  ch->c = ch->b + order;
  return KIWI_OK;
}

void kiwi__channel_free(kiwi__channel *ch) {
  free(ch->block);
  ch->block = NULL;
}

/* ---- evaluation ---------------------------------------------------------- */

/*
 * The unit response r(sigma) = (c / |c|) (sigma I - A / alpha)^-1 (b / |b|)
 * at the complex point sigma, by a complex LU solve: with alpha the size
 * of A's spectrum every entry is of order one, so nothing overflows where
 * G itself, G(s) = d + (|b| |c| / alpha) r(s / alpha), is near the largest
 * double. KIWI_ESINGULAR when sigma is a pole to working precision.
 */
static int kiwi__unit_response(const kiwi__channel *ch, double alpha, double sr,
                               double si, double complex *r, const char *who,
                               kiwi_error *err) {
  size_t n = ch->order;
  double bn = kiwi__frobenius(ch->b, n, 1, n),
         cn = kiwi__frobenius(ch->c, 1, n, 1);
  lapack_complex_double *m =
      malloc((n * n + n) * sizeof(lapack_complex_double));
  lapack_int *pivots = malloc(n * sizeof(lapack_int));
  if (m == NULL || pivots == NULL) {
    free(m);
    free(pivots);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  lapack_complex_double *x = m + n * n;
  for (size_t q = 0; q < n; ++q) {
    for (size_t row = 0; row < n; ++row) {
      double v = -ch->a[q * n + row] / alpha;
      m[q * n + row] = lapack_make_complex_double(v + (row == q ? sr : 0.0),
                                                  row == q ? si : 0.0);
    }
    x[q] = lapack_make_complex_double(ch->b[q] / bn, 0.0);
  }
  lapack_int info = LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, m,
                                  (lapack_int)n, pivots, x, (lapack_int)n);
  int status = KIWI_OK;
  if (info > 0) {
    status = kiwi__fail(err, KIWI_ESINGULAR,
                        "%s: s = %g%+gi is a pole of the channel", who,
                        sr * alpha, si * alpha);
  } else if (info < 0) {
    status = kiwi__fail(err, KIWI_ENUMERIC, "%s: LAPACK zgesv info = %d", who,
                        (int)info);
  } else {
    *r = 0.0;
    for (size_t k = 0; k < n; ++k) {
      *r += ch->c[k] / cn * x[k];
    }
  }
  free(m);
  free(pivots);
  return status;
}

/* The size of a channel's dynamics: ||A||_F, or 1 for A = 0. */
static double kiwi__time_scale(const kiwi__channel *ch) {
  double alpha = kiwi__frobenius(ch->a, ch->order, ch->order, ch->order);
  return alpha > 0.0 ? alpha : 1.0;
}

/* Sets the `count` roots nearest to `at` (on the real axis) to exactly at. */
static void kiwi__snap_roots(double *roots, size_t n, size_t count, double at) {
  size_t done = 0;
  for (size_t k = 0; k < n; ++k) {
    done += roots[2 * k] == at && roots[2 * k + 1] == 0.0;
  }
  for (; done < count && done < n; ++done) {
    size_t best = n;
    double best_distance = (double)INFINITY;
    for (size_t k = 0; k < n; ++k) {
      double d = hypot(roots[2 * k] - at, roots[2 * k + 1]);
      if ((roots[2 * k] != at || roots[2 * k + 1] != 0.0) &&
          d < best_distance) {
        best_distance = d;
        best = k;
      }
    }
    if (best == n) {
      break;
    }
    roots[2 * best] = at;
    roots[2 * best + 1] = 0.0;
  }
  kiwi__sort_complex(roots, n);
}

/* A copy of the channel's minimal A (LAPACK overwrites its input), or NULL
 * without memory. */
static double *kiwi__copy_of_a(const kiwi__channel *ch) {
  size_t n = ch->order;
  double *copy = malloc(n * n * sizeof(double));
  if (copy != NULL) {
    memcpy(copy, ch->a, n * n * sizeof(double));
  }
  return copy;
}

/* Keeps the `keep` zeros of smallest magnitude (a structural bound on
 * their number rules the others out as noise of a vanishing Markov
 * parameter). */
static void kiwi__keep_smallest(double *zeros, size_t *nz, size_t keep) {
  while (*nz > keep) {
    size_t worst = 0;
    for (size_t k = 1; k < *nz; ++k) {
      if (hypot(zeros[2 * k], zeros[2 * k + 1]) >
          hypot(zeros[2 * worst], zeros[2 * worst + 1])) {
        worst = k;
      }
    }
    memmove(zeros + 2 * worst, zeros + 2 * worst + 2,
            2 * (*nz - worst - 1) * sizeof(double));
    --*nz;
  }
}

/* The channel's gain into *gain from its poles (n pairs) and zeros (nz
 * pairs), evaluated where every factor has one size (see inside);
 * KIWI_ENUMERIC for a gain beyond double precision. */
static int kiwi__channel_gain(const kiwi__channel *ch, const double *zeros,
                              size_t nz, const double *poles, double *gain,
                              const char *who, kiwi_error *err) {
  size_t n = ch->order;
  /* gain = G(s1) prod(s1 - p) / prod(s1 - z) at s1 = alpha sigma1, with
   * the unit response r at sigma1 = 2 i rho / alpha (rho the largest root,
   * so every factor has modulus between rho and 3 rho):
   *   gain = (|b| |c| / alpha) r R alpha^(np - nz) + d R alpha^(np - nz),
   * R = prod(sigma1 - p / alpha) / prod(sigma1 - z / alpha); the powers of
   * alpha and the norms are combined in logarithms, so that only a gain
   * that is itself beyond double precision overflows */
  double rho = 0.0;
  for (size_t k = 0; k < n; ++k) {
    rho = fmax(rho, hypot(poles[2 * k], poles[2 * k + 1]));
  }
  for (size_t k = 0; k < nz; ++k) {
    rho = fmax(rho, hypot(zeros[2 * k], zeros[2 * k + 1]));
  }
  double alpha = rho > 0.0 ? rho : kiwi__time_scale(ch);
  double complex r = 0.0, ratio = 1.0, sigma1 = kiwi__complex(0.0, 2.0);
  int status = kiwi__unit_response(ch, alpha, 0.0, 2.0, &r, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  for (size_t q = 0; q < n; ++q) {
    ratio *=
        sigma1 - kiwi__complex(poles[2 * q] / alpha, poles[2 * q + 1] / alpha);
    if (q < nz) {
      ratio /= sigma1 -
               kiwi__complex(zeros[2 * q] / alpha, zeros[2 * q + 1] / alpha);
    }
  }
  double excess = (double)n - (double)nz; /* the relative degree */
  double bn = kiwi__frobenius(ch->b, n, 1, n),
         cn = kiwi__frobenius(ch->c, 1, n, 1);
  double scale = exp(log(bn) + log(cn) + (excess - 1.0) * log(alpha));
  *gain =
      creal(r * ratio) * scale +
      (ch->d != 0.0 ? ch->d * creal(ratio) * exp(excess * log(alpha)) : 0.0);
  if (!isfinite(*gain) || (*gain == 0.0 && creal(r * ratio) != 0.0)) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: the gain of a channel is not representable in "
                      "double precision (roots up to %g, |b| %g, |c| %g)",
                      who, rho, bn, cn);
  }
  return KIWI_OK;
}

int kiwi__channel_zpk(const kiwi__channel *ch, double *zeros, size_t *nz,
                      double *poles, double *gain, size_t *zeros_at,
                      size_t *poles_at, const char *who, kiwi_error *err) {
  size_t n = ch->order;
  double s0 = ch->ts > 0.0 ? 1.0 : 0.0;
  *nz = 0;
  *gain = n == 0 ? ch->d : 0.0;
  if (zeros_at != NULL) {
    *zeros_at = 0;
  }
  if (poles_at != NULL) {
    *poles_at = 0;
  }
  if (n == 0) {
    return KIWI_OK;
  }
  double *copy = kiwi__copy_of_a(ch);
  if (copy == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  int status = kiwi__eigenvalues(copy, n, n, poles, who, err);
  size_t at_pole = 0, at_zero = 0;
  if (status == KIWI_OK) {
    memcpy(copy, ch->a, n * n * sizeof(double));
    status = kiwi__eigen_multiplicity(copy, n, s0,
                                      ch->tol * kiwi__frobenius(ch->a, n, n, n),
                                      &at_pole, who, err);
  }
  free(copy);
  if (status == KIWI_OK) {
    status = kiwi__zeros_scaled(n, 1, 1, ch->a, ch->b, ch->c, &ch->d, ch->tol,
                                1, zeros, nz, NULL, s0, &at_zero, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  size_t bound = ch->relative_degree <= n ? n - ch->relative_degree : 0;
  kiwi__keep_smallest(zeros, nz, bound);
  kiwi__snap_roots(poles, n, at_pole, s0);
  kiwi__snap_roots(zeros, *nz, at_zero < *nz ? at_zero : *nz, s0);
  status = kiwi__channel_gain(ch, zeros, *nz, poles, gain, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  if (zeros_at != NULL) {
    *zeros_at = at_zero;
  }
  if (poles_at != NULL) {
    *poles_at = at_pole;
  }
  return KIWI_OK;
}

int kiwi__channel_dc_gain(const kiwi__channel *ch, double *value, int *infinite,
                          const char *who, kiwi_error *err) {
  size_t n = ch->order;
  double s0 = ch->ts > 0.0 ? 1.0 : 0.0;
  *infinite = 0;
  *value = ch->d;
  if (n == 0) {
    return KIWI_OK;
  }
  double *copy = kiwi__copy_of_a(ch);
  if (copy == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  size_t at_pole = 0;
  int status = kiwi__eigen_multiplicity(
      copy, n, s0, ch->tol * kiwi__frobenius(ch->a, n, n, n), &at_pole, who,
      err);
  free(copy);
  if (status != KIWI_OK) {
    return status;
  }
  if (at_pole == 0) { /* d + (|b| |c| / alpha) r(s0 / alpha) */
    double alpha = kiwi__time_scale(ch);
    double complex r = 0.0;
    status = kiwi__unit_response(ch, alpha, s0 / alpha, 0.0, &r, who, err);
    double bn = kiwi__frobenius(ch->b, n, 1, n),
           cn = kiwi__frobenius(ch->c, 1, n, 1);
    *value = ch->d + bn * (cn / alpha) * creal(r);
    if (status == KIWI_OK && !isfinite(*value)) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: a DC gain overflows double precision", who);
    }
    return status;
  }
  /* the sign of G(s0 + e), e -> 0+: that of the gain and of every factor
   * (s0 - r) of a real root r other than the poles at s0 */
  double *roots = malloc(4 * n * sizeof(double));
  if (roots == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *zeros = roots, *poles = roots + 2 * n, gain = 0.0;
  size_t nz = 0;
  status =
      kiwi__channel_zpk(ch, zeros, &nz, poles, &gain, NULL, NULL, who, err);
  double sign = gain >= 0.0 ? 1.0 : -1.0;
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    if (poles[2 * k + 1] == 0.0 && poles[2 * k] != s0) {
      sign *= s0 - poles[2 * k] >= 0.0 ? 1.0 : -1.0;
    }
    if (k < nz && zeros[2 * k + 1] == 0.0) {
      sign *= s0 - zeros[2 * k] >= 0.0 ? 1.0 : -1.0;
    }
  }
  free(roots);
  if (status == KIWI_OK) {
    *value = sign * (double)INFINITY;
    *infinite = 1;
  }
  return status;
}
