/*
 * kiwi_lti_place: SLICOT SB01BD assigns the eigenvalues of A + B F one
 * real value or conjugate pair at a time on the real Schur form (Varga);
 * K = -F. The placement is checked by the eigenvalues it gives.
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "design/design_internal.h"
#include "kiwi/analysis.h"
#include "numeric/dense.h"
#include "numeric/slicot.h"

/* KIWI_EARG unless the requested values are finite and every complex one
 * is followed by its conjugate; their largest modulus into *size. */
static int kiwi__check_requested(const double *poles, size_t count,
                                 int discrete, double *size, const char *who,
                                 kiwi_error *err) {
  *size = 0.0;
  for (size_t k = 0; k < count; ++k) {
    double re = poles[2 * k], im = poles[2 * k + 1];
    if (!isfinite(re) || !isfinite(im)) {
      return kiwi__fail(err, KIWI_EARG, "%s: pole %zu is not finite", who,
                        k + 1);
    }
    if (im != 0.0) {
      if (k + 1 >= count || poles[2 * k + 2] != re || poles[2 * k + 3] != -im) {
        return kiwi__fail(err, KIWI_EARG,
                          "%s: pole %zu (%g%+gi) is complex: its conjugate "
                          "must follow it",
                          who, k + 1, re, im);
      }
      ++k;
    }
    *size = fmax(*size, hypot(re, im));
  }
  (void)discrete;
  return KIWI_OK;
}

/* KIWI_EARG when a requested value appears more often than rank B allows
 * (a pole of multiplicity r needs r independent inputs). */
static int kiwi__check_multiplicity(const double *poles, size_t count,
                                    size_t rank, const char *who,
                                    kiwi_error *err) {
  for (size_t k = 0; k < count; ++k) {
    size_t same = 0;
    for (size_t l = 0; l < count; ++l) {
      same +=
          poles[2 * l] == poles[2 * k] && poles[2 * l + 1] == poles[2 * k + 1];
    }
    if (same > rank && rank > 1) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: the pole %g%+gi is requested %zu times, more "
                        "than rank B = %zu allows",
                        who, poles[2 * k], poles[2 * k + 1], same, rank);
    }
  }
  return KIWI_OK;
}

/* The scale against which a placed pole's error is judged: the larger of
 * the requested poles' size and ||A||_F (a deadbeat design's poles are
 * all 0, the system's are not). Not ||A - B K||: a placement that needs
 * gains of 1e19 would then excuse any error. */
static double kiwi__placement_scale(size_t n, const double *A, double size) {
  double sum = 0.0;
  for (size_t k = 0; k < n * n; ++k) {
    sum += A[k] * A[k];
  }
  return fmax(fmax(size, sqrt(sum)), DBL_MIN);
}

/*
 * Every requested pole met by its own computed one: each requested pole,
 * in turn, takes the nearest computed pole not yet taken (sorting both
 * and pairing by position mismatches poles that share a real part, as
 * -1+-1i and -1), within
 *   max(1e-6, 4 eps^(1/r)) scale,
 * r the number of requested poles within 1e-6 scale of it: a pole
 * requested r times is an r x r Jordan block of A - B K, whose
 * eigenvalues rounding moves by eps^(1/r) (a deadbeat double integrator's
 * two poles at 0 come out 8e-9 apart). A larger error means the
 * placement is ill-conditioned. `got` holds n computed poles.
 */
static int kiwi__check_placed(const double *want, const double *got, size_t n,
                              const double *A, double size, const char *who,
                              kiwi_error *err) {
  unsigned char *taken = calloc(n + 1, 1);
  if (taken == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  double scale = kiwi__placement_scale(n, A, size);
  double worst = 0.0, worst_tol = 1.0; /* the failure furthest off */
  for (size_t k = 0; k < n; ++k) {
    double re = want[2 * k], im = want[2 * k + 1];
    size_t best = n, r = 0;
    double distance = (double)INFINITY;
    for (size_t l = 0; l < n; ++l) {
      double d = hypot(got[2 * l] - re, got[2 * l + 1] - im);
      if (!taken[l] && d < distance) {
        distance = d;
        best = l;
      }
      r += hypot(want[2 * l] - re, want[2 * l + 1] - im) <= 1e-6 * scale;
    }
    if (best < n) {
      taken[best] = 1;
    }
    double tol = fmax(1e-6, 4.0 * pow(DBL_EPSILON, 1.0 / (double)r)) * scale;
    int fails = !(distance <= tol);
    if (fails && (worst == 0.0 || distance / tol > worst / worst_tol)) {
      worst = distance;
      worst_tol = tol;
    }
  }
  free(taken);
  if (worst > 0.0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: the placement is ill-conditioned: a pole is off "
                      "by %g (%g of the poles' and A's size %g, where %g "
                      "is expected)",
                      who, worst, worst / scale, scale, worst_tol / scale);
  }
  return KIWI_OK;
}

/* Why SB01BD placed only `placed` of the n poles, `unplaced` of the
 * modes found uncontrollable: the system's own controllable subspace
 * (kiwi_lti_structure) tells an uncontrollable mode from a request so
 * far from the system's scale (poles of 1e20 for a double integrator:
 * gains of 1e40) that rounding of the first placed poles hid the rest. */
static int kiwi__placement_failure(const kiwi_lti *sys, size_t placed,
                                   size_t unplaced, double size, int info,
                                   const char *who, kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys);
  kiwi_structure structure = KIWI_STRUCTURE_INIT;
  int known = kiwi_lti_structure(sys, NULL, &structure, NULL) == KIWI_OK;
  if (known && !structure.controllable) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: %zu of %zu poles placed: (A, B) has %zu "
                      "uncontrollable modes, which no feedback moves "
                      "(SLICOT SB01BD info = %d)",
                      who, placed, n, n - structure.ctrb_rank, info);
  }
  if (known && unplaced > 0) {
    const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
    double norm = 0.0;
    for (size_t k = 0; k < n * n; ++k) {
      norm = fmax(norm, fabs(A[k]));
    }
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: the requested poles are out of range: (A, B) is "
                      "controllable, but poles of size %g against A's "
                      "largest entry %g need gains that rounding cannot "
                      "carry (SLICOT SB01BD placed %zu of %zu and lost the "
                      "rest); request poles nearer the system's own scale",
                      who, size, norm, placed, n);
  }
  return kiwi__fail(err, KIWI_ENUMERIC,
                    "%s: %zu of %zu poles placed (SLICOT SB01BD info = %d)",
                    who, placed, n, info);
}

/* The numerical rank of B (n x m, column-major), from its singular values
 * (LAPACK dgesdd): those above 1e-10 of the largest. */
static int kiwi__input_rank(const double *b, size_t n, size_t m, size_t *rank,
                            const char *who, kiwi_error *err) {
  double *bs = malloc((n * m + n + m + 1) * sizeof(double));
  if (bs == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *sv = bs + n * m;
  memcpy(bs, b, n * m * sizeof(double));
  size_t k = n < m ? n : m;
  *rank = 0;
  if (LAPACKE_dgesdd(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)m, bs,
                     (lapack_int)(n > 1 ? n : 1), sv, NULL, 1, NULL, 1) == 0) {
    double largest = k > 0 ? sv[0] : 0.0;
    for (size_t l = 0; l < k; ++l) {
      *rank += sv[l] > 1e-10 * largest;
    }
  }
  free(bs);
  return KIWI_OK;
}

/* SLICOT SB01BD on the column-major a (n x n) and b (n x m), the wanted
 * poles in wr, wi: the feedback F (m x n, column-major) into f; z, dwork
 * (ldwork doubles) workspace. Every eigenvalue of A is moved (alpha below
 * all of them); a pole SB01BD could not place is a failure explained by
 * kiwi__placement_failure. */
static int kiwi__place_sb01bd(const kiwi_lti *sys, int discrete, double size,
                              double *a, double *b, double *wr, double *wi,
                              double *f, double *z, double *dwork,
                              size_t ldwork, const char *who, kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys);
  kiwi__fint fn = (kiwi__fint)n, fm = (kiwi__fint)m, np = fn;
  kiwi__fint ld = fn > 1 ? fn : 1, ldf = fm > 1 ? fm : 1;
  kiwi__fint nfp = 0, nap = 0, nup = 0, iwarn = 0, info = 0;
  kiwi__fint ldw = (kiwi__fint)ldwork;
  double alpha = discrete ? 0.0 : -DBL_MAX, tol = 0.0;
  sb01bd_(discrete ? "D" : "C", &fn, &fm, &np, &alpha, a, &ld, b, &ld, wr, wi,
          &nfp, &nap, &nup, f, &ldf, z, &ld, &tol, dwork, &ldw, &iwarn, &info,
          1);
  if (info != 0 || nup > 0 || nap != fn) {
    return kiwi__placement_failure(sys, (size_t)nap, (size_t)nup, size,
                                   (int)info, who, err);
  }
  return KIWI_OK;
}

int kiwi_lti_place(const kiwi_lti *sys, const double *poles, size_t count,
                   double *K, size_t k_capacity, double *placed,
                   size_t placed_capacity, kiwi_error *err) {
  const char *who = "kiwi_lti_place";
  KIWI__REQUIRE(sys, who, err);
  int slicot = kiwi__slicot_required("SB01BD", who, err);
  if (slicot != KIWI_OK) {
    return slicot;
  }
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys);
  if (KIWI__IS_SIZE_QUERY(K, k_capacity)) {
    return kiwi__size_answer(m * n, 0, who, err);
  }
  KIWI__REQUIRE(poles, who, err);
  if (count != n) {
    return kiwi__fail(err, KIWI_ECOUNT, "%s: %zu poles for %zu states", who,
                      count, n);
  }
  int discrete = kiwi_lti_ts(sys) > 0.0;
  double size = 0.0;
  int status =
      kiwi__check_design_outputs(m, n, n, K, k_capacity, "K", NULL, 0, "",
                                 placed, placed_capacity, who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_requested(poles, count, discrete, &size, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  size_t ldwork = 5 * m > 5 * n ? 5 * m : 5 * n;
  ldwork = ldwork > 2 * n + 4 * m ? ldwork : 2 * n + 4 * m;
  ldwork = 4 * ldwork + 64;
  size_t doubles = 2 * n * n + n * m + 2 * n + m * n + ldwork + 2 * n + 1;
  double *a = malloc(doubles * sizeof(double));
  if (a == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *b = a + n * n, *wr = b + n * m, *wi = wr + n, *f = wi + n;
  double *z = f + m * n, *dwork = z + n * n, *got = dwork + ldwork;
  kiwi__to_colmajor(A, n, n, a, n);
  kiwi__to_colmajor(B, n, m, b, n);
  /* rank B, for the multiplicity rule */
  size_t rank = 0;
  status = kiwi__input_rank(b, n, m, &rank, who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_multiplicity(poles, count, rank, who, err);
  }
  for (size_t k = 0; k < n; ++k) {
    wr[k] = poles[2 * k];
    wi[k] = poles[2 * k + 1];
  }
  if (status == KIWI_OK) {
    status = kiwi__place_sb01bd(sys, discrete, size, a, b, wr, wi, f, z, dwork,
                                ldwork, who, err);
  }
  if (status == KIWI_OK) { /* K = -F, row-major */
    for (size_t i = 0; i < m; ++i) {
      for (size_t j = 0; j < n; ++j) {
        K[i * n + j] = -f[j * m + i];
      }
    }
    status = kiwi__closed_loop_poles(n, m, A, B, K, got, who, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__check_placed(poles, got, n, A, size, who, err);
  }
  if (status == KIWI_OK && placed != NULL) {
    memcpy(placed, got, 2 * n * sizeof(double));
  }
  free(a);
  return status;
}
