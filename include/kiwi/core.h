/**
 * @file
 * libkiwidrive's freestanding core: the parts that run on the robot's
 * microcontroller (docs/embedded.md). Kinematics and odometry, the
 * discrete state-space step, and a controller step with saturation and
 * anti-windup. It allocates nothing (the caller gives the memory, sized by
 * the *_memory functions), calls no LAPACK, SLICOT or SUNDIALS, uses no
 * stdio and keeps no state outside the caller's structs; it needs
 * <stddef.h> and, for kiwi_core_kinematics_kiwi only, sin and cos of
 * <math.h>. The same sources are compiled into libkiwidrive (whose
 * kinematics and paths call them) and, by the CMake project of src/core
 * (its toolchain file cortex-m4f.cmake), for a Cortex-M4F with Debian's
 * arm-none-eabi-gcc and newlib.
 *
 * Real numbers are kiwi_core_real: double, or float when the core is
 * compiled with KIWI_CORE_SINGLE defined (a firmware build for a
 * single-precision FPU; libkiwidrive itself is always double). Matrices
 * are row-major. Every function is reentrant: it touches only its
 * arguments. Statuses are the library's: KIWI_CORE_OK (0),
 * KIWI_CORE_EARG (-1, = KIWI_EARG) with *why (when why is not NULL) set to
 * a static text naming the function and the argument at fault.
 */
#ifndef KIWI_CORE_H
#define KIWI_CORE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** @cond KIWI_INTERNAL */
#if defined(__GNUC__)
#define KIWI_CORE_EXPORT __attribute__((visibility("default")))
#else
#define KIWI_CORE_EXPORT
#endif
/** @endcond */

#ifdef KIWI_CORE_SINGLE
typedef float kiwi_core_real; /**< a real number (single precision build) */
#else
typedef double kiwi_core_real; /**< a real number (double precision) */
#endif

/** Success (= KIWI_OK). */
#define KIWI_CORE_OK 0
/** An invalid argument (= KIWI_EARG); *why says which. */
#define KIWI_CORE_EARG (-1)

/** The most wheels the kinematics holds (as KIWI_RUN_MAX_MOTORS). */
#define KIWI_CORE_MAX_WHEELS 8

/** The wheel kinematics of a base: wheel speeds from the body velocity and
 * back, as two matrices. */
typedef struct kiwi_core_kinematics {
  size_t wheels; /**< N, 1 to KIWI_CORE_MAX_WHEELS */
  /** J (N x 3, row-major): wheel speeds w = J b (rad/s) from the body
   * velocity b = (xi', eta', omega) (m/s, m/s, rad/s) */
  kiwi_core_real to_wheels[KIWI_CORE_MAX_WHEELS * 3];
  /** T (3 x N, row-major): b = T w, J's inverse (N = 3) or least-squares
   * inverse (N > 3) */
  kiwi_core_real to_body[3 * KIWI_CORE_MAX_WHEELS];
} kiwi_core_kinematics;

/**
 * The Kiwi drive of the paper in closed form (docs/model.md section 2, as
 * kiwi_kinematics_jacobian and kiwi_kinematics_body compute it).
 * @param[out] k receives the kinematics (N = 3)
 * @param radius wheel radius r (m, > 0)
 * @param l distance of the wheels' contact points from the centre (m, > 0)
 * @param beta angle of wheels 1 and 3 from the xi axis (rad, 0 to pi / 2
 *        exclusive)
 * @param[out] why receives the reason of a failure (may be NULL)
 * @return KIWI_CORE_OK or KIWI_CORE_EARG
 */
KIWI_CORE_EXPORT int kiwi_core_kinematics_kiwi(kiwi_core_kinematics *k,
                                               double radius, double l,
                                               double beta, const char **why);

/**
 * Any base: J and T as computed on the host (kiwi_layout_jacobian and the
 * least squares of kiwi_layout_wheels_to_body, or kiwi_kinematics_* for a
 * Kiwi), copied in.
 * @param[out] k receives the kinematics
 * @param wheels N (1 to KIWI_CORE_MAX_WHEELS)
 * @param to_wheels J, N x 3 row-major (rad/s per m/s and per rad/s)
 * @param to_body T, 3 x N row-major (m/s and rad/s per rad/s)
 * @param[out] why receives the reason of a failure (may be NULL)
 * @return KIWI_CORE_OK or KIWI_CORE_EARG
 */
KIWI_CORE_EXPORT int kiwi_core_kinematics_set(kiwi_core_kinematics *k,
                                              size_t wheels,
                                              const kiwi_core_real *to_wheels,
                                              const kiwi_core_real *to_body,
                                              const char **why);

/**
 * w = J b.
 * @param k the kinematics
 * @param body b: xi', eta' (m/s), omega (rad/s)
 * @param[out] wheels receives k->wheels wheel speeds (rad/s)
 */
KIWI_CORE_EXPORT void kiwi_core_body_to_wheels(const kiwi_core_kinematics *k,
                                               const kiwi_core_real body[3],
                                               kiwi_core_real *wheels);

/**
 * b = T w.
 * @param k the kinematics
 * @param wheels k->wheels wheel speeds (rad/s)
 * @param[out] body receives xi', eta' (m/s), omega (rad/s)
 */
KIWI_CORE_EXPORT void kiwi_core_wheels_to_body(const kiwi_core_kinematics *k,
                                               const kiwi_core_real *wheels,
                                               kiwi_core_real body[3]);

/** Dead reckoning: the pose in the global frame from body velocities. */
typedef struct kiwi_core_odometry {
  kiwi_core_real pose[3];     /**< x, y (m), phi_z (rad) */
  kiwi_core_real previous[3]; /**< the body velocity of the last step */
  int started;                /**< 0 until the first velocity */
} kiwi_core_odometry;

/**
 * Starts at a pose.
 * @param[out] o the odometry
 * @param pose x, y (m), phi_z (rad); NULL: the origin
 */
KIWI_CORE_EXPORT void kiwi_core_odometry_init(kiwi_core_odometry *o,
                                              const kiwi_core_real *pose);

/**
 * One step of dt seconds ending at body velocity `body`: the heading by
 * the trapezoidal rule, then the mean body velocity of the step turned
 * at the mean heading (the integration of kiwi_run_odometry). The first
 * call only records the velocity.
 * @param o the odometry
 * @param body xi', eta' (m/s), omega (rad/s) at the end of the step
 * @param dt the step (s, >= 0)
 */
KIWI_CORE_EXPORT void kiwi_core_odometry_step(kiwi_core_odometry *o,
                                              const kiwi_core_real body[3],
                                              kiwi_core_real dt);

/** A discrete state-space system stepped in place: y = C x + D u, then
 * x <- A x + B u. The matrices are the caller's and must outlive it. */
typedef struct kiwi_core_lti {
  size_t n;                /**< states */
  size_t m;                /**< inputs */
  size_t p;                /**< outputs */
  const kiwi_core_real *a; /**< A, n x n row-major */
  const kiwi_core_real *b; /**< B, n x m row-major */
  const kiwi_core_real *c; /**< C, p x n row-major */
  const kiwi_core_real *d; /**< D, p x m row-major, or NULL (zero) */
  kiwi_core_real *x;       /**< the state, n values (in the memory given) */
  kiwi_core_real *next;    /**< scratch, n values (in the memory given) */
} kiwi_core_lti;

/**
 * The reals kiwi_core_lti_init needs of the caller for n states.
 * @param n states
 * @return 2 n (at least 1)
 */
KIWI_CORE_EXPORT size_t kiwi_core_lti_memory(size_t n);

/**
 * Sets up a system on the caller's matrices and memory, the state at zero.
 * @param[out] s the system
 * @param n states (0 allowed: a static gain)
 * @param m inputs (>= 1)
 * @param p outputs (>= 1)
 * @param a A (NULL only when n = 0)
 * @param b B (NULL only when n = 0)
 * @param c C (NULL only when n = 0)
 * @param d D (NULL: zero)
 * @param memory kiwi_core_lti_memory(n) reals, for the state and scratch
 * @param memory_size reals in memory
 * @param[out] why receives the reason of a failure (may be NULL)
 * @return KIWI_CORE_OK or KIWI_CORE_EARG
 */
KIWI_CORE_EXPORT int kiwi_core_lti_init(
    kiwi_core_lti *s, size_t n, size_t m, size_t p, const kiwi_core_real *a,
    const kiwi_core_real *b, const kiwi_core_real *c, const kiwi_core_real *d,
    kiwi_core_real *memory, size_t memory_size, const char **why);

/**
 * The state back to zero.
 * @param s the system
 */
KIWI_CORE_EXPORT void kiwi_core_lti_reset(kiwi_core_lti *s);

/**
 * One sample: y = C x + D u, then x <- A x + B u, each sum in the order
 * of the columns (the order of the code kiwi codegen writes, so that both
 * give the same bits). u and y must not overlap.
 * @param s the system
 * @param u m inputs
 * @param[out] y receives p outputs
 */
KIWI_CORE_EXPORT void kiwi_core_lti_step(kiwi_core_lti *s,
                                         const kiwi_core_real *u,
                                         kiwi_core_real *y);

/** A controller step with limits on its outputs and anti-windup in the
 * observer form of Astrom and Rundqwist (1989): v = C x + D e, u =
 * clamp(v, lower, upper), x <- A x + B e + W (u - v). While no output is
 * limited it is the plain law; when one is, W pulls the state towards the
 * one that would have produced u, so that the integrators do not wind up.
 * kiwi_lti_antiwindup computes a W on the host. */
typedef struct kiwi_core_law {
  kiwi_core_lti lti;           /**< the law: in e, out the limited u */
  const kiwi_core_real *lower; /**< p lower limits, or NULL (none) */
  const kiwi_core_real *upper; /**< p upper limits, or NULL (none) */
  const kiwi_core_real *w;     /**< W, n x p row-major, or NULL: the state
                                  is updated as if nothing were limited */
  kiwi_core_real *raw;         /**< scratch, p values (in the memory) */
  unsigned long saturated;     /**< steps in which an output was limited */
} kiwi_core_law;

/**
 * The reals kiwi_core_law_init needs of the caller.
 * @param n the law's states
 * @param p the law's outputs
 * @return kiwi_core_lti_memory(n) + p
 */
KIWI_CORE_EXPORT size_t kiwi_core_law_memory(size_t n, size_t p);

/**
 * Sets up a law, the state at zero. Arguments as kiwi_core_lti_init, and:
 * @param[out] law the law
 * @param n states
 * @param m inputs (references, then measurements)
 * @param p outputs (voltages, V)
 * @param a A
 * @param b B
 * @param c C
 * @param d D (NULL: zero)
 * @param lower p lower limits or NULL; each <= its upper limit
 * @param upper p upper limits or NULL
 * @param w anti-windup gain W (n x p) or NULL
 * @param memory kiwi_core_law_memory(n, p) reals
 * @param memory_size reals in memory
 * @param[out] why receives the reason of a failure (may be NULL)
 * @return KIWI_CORE_OK or KIWI_CORE_EARG
 */
KIWI_CORE_EXPORT int
kiwi_core_law_init(kiwi_core_law *law, size_t n, size_t m, size_t p,
                   const kiwi_core_real *a, const kiwi_core_real *b,
                   const kiwi_core_real *c, const kiwi_core_real *d,
                   const kiwi_core_real *lower, const kiwi_core_real *upper,
                   const kiwi_core_real *w, kiwi_core_real *memory,
                   size_t memory_size, const char **why);

/**
 * One sample of the law with its limits and anti-windup.
 * @param law the law
 * @param e m inputs
 * @param[out] u receives p limited outputs
 */
KIWI_CORE_EXPORT void kiwi_core_law_step(kiwi_core_law *law,
                                         const kiwi_core_real *e,
                                         kiwi_core_real *u);

#ifdef __cplusplus
}
#endif

#endif /* KIWI_CORE_H */
