/*
 * The Bode form of frequency-response points (numeric/bode_points.h), four
 * points at a time in vector registers: 10 log10(x^2 + y^2) and
 * atan2(y, x) in degrees, by the reductions below and short polynomials,
 * with no call into libm. A libm call per point cost about 18 ns, and the
 * two were 75 % of kiwi_lti_bode.
 *
 *   ln v: v = 2^e m with m in [sqrt(1/2), sqrt(2)); ln m = 2 atanh(t),
 *         t = (m - 1) / (m + 1), |t| <= 0.1716, by its series to t^23
 *         (the next term is below 1e-18 of the sum); e ln 2 in two parts.
 *   atan2: t = min(|x|, |y|) / max(|x|, |y|) in [0, 1]; c = round(8 t) / 8
 *         and atan t = atan c + atan u, u = (t - c) / (1 + t c), |u| <=
 *         1/16, by its series to u^15; then the octant.
 *
 * Both agree with libm to a few ulps (tests/test_frequency.c). Points with
 * a power outside [1e-300, 1e300] or a coordinate that is zero or not
 * finite take libm's log10 and atan2, one by one. The arithmetic is the
 * same in every clone (no fused multiply-add), so the bits are too.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "base/clones.h"
#include "numeric/bode_points.h"

static const double kiwi__atan_eighths[9] = {0.0,
                                             0.12435499454676144,
                                             0.24497866312686415,
                                             0.35877067027057222,
                                             0.46364760900080612,
                                             0.55859931534356244,
                                             0.64350110879328439,
                                             0.71882999962162451,
                                             0.78539816339744831};

static const double kiwi__pi = 3.14159265358979323846;
static const double kiwi__db_per_ln = 4.3429448190325182765; /* 10 / ln 10 */
static const double kiwi__deg_per_rad = 57.295779513082320877;

/* The one-point forms, libm's: the special cases, and compilers without
 * vector extensions. */
static void kiwi__bode_point(double x, double y, double *mag, double *deg) {
  double power = x * x + y * y;
  if (power > 1e-300 && power < 1e300) { /* no overflow or underflow */
    *mag = 10.0 * log10(power);
  } else {
    double magnitude = hypot(x, y);
    *mag = magnitude > 0.0 ? 20.0 * log10(magnitude) : -(double)INFINITY;
  }
  *deg = atan2(y, x) * (180.0 / kiwi__pi);
}

#if defined(__GNUC__)
/* the helpers below are always inlined: no vector crosses a call, so the
 * ABI note about passing AVX vectors without AVX does not apply */
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wpsabi"
#else
#pragma GCC diagnostic ignored "-Wpsabi"
#endif
typedef double kiwi__v4 __attribute__((vector_size(32)));
typedef int64_t kiwi__i4 __attribute__((vector_size(32)));

static inline __attribute__((always_inline)) kiwi__v4
kiwi__pick(kiwi__i4 mask, kiwi__v4 yes, kiwi__v4 no) {
  kiwi__i4 a, b;
  memcpy(&a, &yes, sizeof a);
  memcpy(&b, &no, sizeof b);
  a = (a & mask) | (b & ~mask);
  kiwi__v4 out;
  memcpy(&out, &a, sizeof out);
  return out;
}

/* ln v for positive, finite, normal v */
static inline __attribute__((always_inline)) kiwi__v4 kiwi__ln4(kiwi__v4 v) {
  kiwi__i4 bits;
  memcpy(&bits, &v, sizeof bits);
  /* the biased exponent as a double, exactly, by 2^52 + k - 2^52: AVX2
   * has no conversion between 64-bit integers and doubles */
  kiwi__i4 kbits = ((bits >> 52) & 0x7ff) | 0x4330000000000000LL;
  kiwi__v4 e;
  memcpy(&e, &kbits, sizeof e);
  e = e - (4503599627370496.0 + 1023.0);
  kiwi__i4 mbits = (bits & 0x000fffffffffffffLL) | 0x3ff0000000000000LL;
  kiwi__v4 m;
  memcpy(&m, &mbits, sizeof m);
  kiwi__i4 high = m > 1.4142135623730950488;
  m = kiwi__pick(high, m * 0.5, m);
  e = kiwi__pick(high, e + 1.0, e);
  kiwi__v4 t = (m - 1.0) / (m + 1.0), t2 = t * t;
  kiwi__v4 poly = t2 * (1.0 / 23.0) + 1.0 / 21.0;
  poly = poly * t2 + 1.0 / 19.0;
  poly = poly * t2 + 1.0 / 17.0;
  poly = poly * t2 + 1.0 / 15.0;
  poly = poly * t2 + 1.0 / 13.0;
  poly = poly * t2 + 1.0 / 11.0;
  poly = poly * t2 + 1.0 / 9.0;
  poly = poly * t2 + 1.0 / 7.0;
  poly = poly * t2 + 1.0 / 5.0;
  poly = poly * t2 + 1.0 / 3.0;
  kiwi__v4 ln_m = 2.0 * t + 2.0 * t * (t2 * poly);
  return e * 6.93147180369123816490e-01 +
         (e * 1.90821492927058770002e-10 + ln_m);
}

/* atan2(y, x) in radians, for x and y finite and not both zero */
static inline __attribute__((always_inline)) kiwi__v4
kiwi__atan2_4(kiwi__v4 y, kiwi__v4 x) {
  const kiwi__i4 sign = {INT64_MIN, INT64_MIN, INT64_MIN, INT64_MIN};
  kiwi__i4 xb, yb;
  memcpy(&xb, &x, sizeof xb);
  memcpy(&yb, &y, sizeof yb);
  kiwi__i4 axb = xb & ~sign, ayb = yb & ~sign;
  kiwi__v4 ax, ay;
  memcpy(&ax, &axb, sizeof ax);
  memcpy(&ay, &ayb, sizeof ay);
  kiwi__i4 swap = ay > ax;
  kiwi__v4 num = kiwi__pick(swap, ax, ay), den = kiwi__pick(swap, ay, ax);
  kiwi__v4 t = num / den; /* in [0, 1] */
  /* round(8 t) by adding 2^52: the integer lands in the low bits (a tie
   * may go either way; both neighbours keep |u| <= 1/16) */
  kiwi__v4 shifted = t * 8.0 + 4503599627370496.0;
  kiwi__i4 index;
  memcpy(&index, &shifted, sizeof index);
  index &= 0xf;
  kiwi__v4 c = (shifted - 4503599627370496.0) * 0.125;
  kiwi__v4 u = (t - c) / (1.0 + t * c), u2 = u * u;
  kiwi__v4 poly = u2 * (-1.0 / 15.0) + 1.0 / 13.0;
  poly = poly * u2 - 1.0 / 11.0;
  poly = poly * u2 + 1.0 / 9.0;
  poly = poly * u2 - 1.0 / 7.0;
  poly = poly * u2 + 1.0 / 5.0;
  poly = poly * u2 - 1.0 / 3.0;
  kiwi__v4 base = {kiwi__atan_eighths[index[0]], kiwi__atan_eighths[index[1]],
                   kiwi__atan_eighths[index[2]], kiwi__atan_eighths[index[3]]};
  kiwi__v4 a = base + (u + u * (u2 * poly)); /* in [0, pi/4] */
  a = kiwi__pick(swap, kiwi__pi / 2.0 - a, a);
  a = kiwi__pick(xb < 0, kiwi__pi - a, a); /* the sign bit: x = -0 too */
  kiwi__i4 ab;
  memcpy(&ab, &a, sizeof ab);
  ab |= yb & sign; /* the sign of y */
  memcpy(&a, &ab, sizeof a);
  return a;
}
#endif

KIWI__CLONES
static void kiwi__bode_points_cloned(const double *re, const double *im,
                                     size_t count, double *mag_db,
                                     double *phase_deg) {
  size_t k = 0;
#if defined(__GNUC__)
  for (; k + 4 <= count; k += 4) {
    kiwi__v4 x, y;
    memcpy(&x, re + k, sizeof x); /* read first: the output may alias */
    memcpy(&y, im + k, sizeof y);
    kiwi__v4 power = x * x + y * y;
    /* power in range (so both finite) and neither coordinate zero */
    kiwi__i4 good =
        (power >= 1e-300) & (power <= 1e300) & (x != 0.0) & (y != 0.0);
    if (good[0] & good[1] & good[2] & good[3]) {
      kiwi__v4 mag = kiwi__ln4(power) * kiwi__db_per_ln;
      kiwi__v4 deg = kiwi__atan2_4(y, x) * kiwi__deg_per_rad;
      memcpy(mag_db + k, &mag, sizeof mag);
      memcpy(phase_deg + k, &deg, sizeof deg);
      continue;
    }
    for (size_t q = 0; q < 4; ++q) {
      kiwi__bode_point(x[q], y[q], mag_db + k + q, phase_deg + k + q);
    }
  }
#endif
  for (; k < count; ++k) {
    double x = re[k], y = im[k];
    kiwi__bode_point(x, y, mag_db + k, phase_deg + k);
  }
}

/* The clones' dispatcher stays local: GCC exports the resolver of a
 * non-static cloned function whatever its visibility. */
void kiwi__bode_points(const double *re, const double *im, size_t count,
                       double *mag_db, double *phase_deg) {
  kiwi__bode_points_cloned(re, im, count, mag_db, phase_deg);
}
