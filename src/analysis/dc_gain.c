/*
 * DC gain, channel by channel from each channel's minimal realisation
 * (channel.h): a channel with no structural path is D(i,j) exactly; one with
 * an eigenvalue at s = 0 (z = 1) of its minimal A, decided with the rank
 * tolerance, is infinite with the sign of G approaching from s -> 0+
 * (z -> 1+); otherwise D - C A^-1 B (D + C (I - A)^-1 B) by an LU solve.
 * Root products are never formed, so a multiple integrator split by
 * rounding cannot turn into a huge finite number.
 */
#include <math.h>
#include <stdlib.h>

#include "analysis/channel.h"
#include "analysis/analysis_common.h"
#include "numeric/dense.h"
#include "base/buffer.h"
#include "base/error.h"
#include "kiwi/analysis.h"

int kiwi_lti_dc_gain(const kiwi_lti *sys, const kiwi_analysis_options *options,
                     double *gain, size_t capacity, size_t *infinite,
                     kiwi_error *err) {
  const char *who = "kiwi_lti_dc_gain";
  kiwi_analysis_options opt;
  if (kiwi__need_system(sys, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  size_t p = kiwi_lti_output_count(sys), m = kiwi_lti_input_count(sys);
  int status = kiwi__resolve_options(options, &opt, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  if (KIWI__IS_SIZE_QUERY(gain, capacity)) {
    return kiwi__size_answer(p * m, 0, who, err);
  }
  status =
      kiwi__check_buffer(gain, capacity, p * m, "gain", "doubles", who, err);
  if (status != KIWI_OK) {
    return status;
  }
  kiwi__paths paths = {0, 0, 0, NULL, NULL};
  status = kiwi__paths_create(&paths, sys, who, err);
  size_t unbounded = 0;
  for (size_t c = 0; status == KIWI_OK && c < p * m; ++c) {
    kiwi__channel ch;
    status = kiwi__channel_create(&ch, sys, &paths, c / m, c % m, opt.rank_tol,
                                  who, err);
    int is_infinite = 0;
    if (status == KIWI_OK) {
      status = kiwi__channel_dc_gain(&ch, &gain[c], &is_infinite, who, err);
    }
    unbounded += (size_t)is_infinite;
    kiwi__channel_free(&ch);
  }
  kiwi__paths_free(&paths);
  if (status == KIWI_OK && infinite != NULL) {
    *infinite = unbounded;
  }
  return status;
}
