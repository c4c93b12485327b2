/*
 * z = R w for the step plans (discrete/step_plan.h), several w at once:
 * kiwi__plan_apply_multi, three of them side by side for the responses of
 * discrete/responses.c, one by one otherwise.
 */
#include <stddef.h>
#include <string.h>

#include "base/clones.h"
#include "discrete/step_kernel.h"
#include "discrete/step_plan.h"

/*
 * z_g = R w_g for three vectors w_g at once, with twelve rows (three row
 * blocks: the Kiwi model's nine states and three body velocities): each
 * column of R is loaded once for all three, and the nine sums stay in
 * registers, named one by one (an array of them, indexed in loops, is
 * kept on the stack). One sum per row block, column after column: not the
 * step's even and odd sums, so results agree with it to rounding.
 */
#if KIWI__VECTOR
KIWI__KERNEL void kiwi__columns_three(const double *restrict dense,
                                      size_t count, const double *w0,
                                      const double *w1, const double *w2,
                                      double *z0, double *z1, double *z2) {
  kiwi__v4 a0 = {0.0, 0.0, 0.0, 0.0}, a1 = a0, a2 = a0;
  kiwi__v4 b0 = a0, b1 = a0, b2 = a0, c0 = a0, c1 = a0, c2 = a0;
  for (size_t c = 0; c < count; ++c) {
    kiwi__v4 p0, p1, p2;
    memcpy(&p0, dense + 12 * c, sizeof p0);
    memcpy(&p1, dense + 12 * c + 4, sizeof p1);
    memcpy(&p2, dense + 12 * c + 8, sizeof p2);
    double x0 = w0[c], x1 = w1[c], x2 = w2[c];
    a0 += p0 * x0;
    a1 += p1 * x0;
    a2 += p2 * x0;
    b0 += p0 * x1;
    b1 += p1 * x1;
    b2 += p2 * x1;
    c0 += p0 * x2;
    c1 += p1 * x2;
    c2 += p2 * x2;
  }
  memcpy(z0, &a0, sizeof a0);
  memcpy(z0 + 4, &a1, sizeof a1);
  memcpy(z0 + 8, &a2, sizeof a2);
  memcpy(z1, &b0, sizeof b0);
  memcpy(z1 + 4, &b1, sizeof b1);
  memcpy(z1 + 8, &b2, sizeof b2);
  memcpy(z2, &c0, sizeof c0);
  memcpy(z2 + 4, &c1, sizeof c1);
  memcpy(z2 + 8, &c2, sizeof c2);
}
#endif

KIWI__CLONES
static void kiwi__plan_apply_multi_cloned(const kiwi__plan *pl,
                                          const double *const *w,
                                          double *const *z, size_t ins) {
#if KIWI__VECTOR
  if (pl->ld == 12 && ins == 3) {
    kiwi__columns_three(pl->dense, pl->dense_count, w[0], w[1], w[2], z[0],
                        z[1], z[2]);
    return;
  }
#endif
  for (size_t g = 0; g < ins; ++g) {
    kiwi__columns_all(pl->dense, pl->ld, w[g], pl->dense_count, z[g]);
  }
}

/* The clones' dispatcher stays local: GCC exports the resolver of a
 * non-static cloned function whatever its visibility. */
void kiwi__plan_apply_multi(const kiwi__plan *pl, const double *const *w,
                            double *const *z, size_t ins) {
  kiwi__plan_apply_multi_cloned(pl, w, z, ins);
}
