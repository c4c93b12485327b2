/*
 * Frequency response (kiwi/frequency.h): the grid checks, the layout, and
 * the exact D of structurally empty pairs; each frequency is evaluated in
 * the modal form of analysis/modal_response.c where it is accurate, else
 * on the Schur form of analysis/response.c; and the Bode form derived.
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/channel.h"
#include "analysis/modal_response.h"
#include "analysis/response.h"
#include "analysis/analysis_common.h"
#include "numeric/bode_points.h"
#include "numeric/dense.h"
#include "base/buffer.h"
#include "base/constants.h"
#include "base/error.h"
#include "kiwi/frequency.h"
#include "numeric/slicot.h"

static int kiwi__check_grid(const double *w, size_t count, const char *who,
                            kiwi_error *err) {
  if (w == NULL || count == 0) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s", who,
                      w == NULL ? "w is NULL" : "no frequencies (count 0)");
  }
  for (size_t k = 0; k < count; ++k) {
    if (!isfinite(w[k]) || w[k] < 0.0) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: w[%zu] = %g: frequencies must be finite and >= 0 "
                        "rad/s",
                        who, k, w[k]);
    }
  }
  return KIWI_OK;
}

/* kiwi_lti_freqresp, with the function and buffers named as the caller's
 * caller knows them (kiwi_lti_bode's mag_db and phase_deg) */
/* The response at every frequency into re and im (p x m x count): by the
 * modal sum where it is accurate (the Kiwi models), else on the Schur form,
 * which also takes any point the modal sum finds on a pole, to decide. */
static int kiwi__freqresp_points(const kiwi_lti *sys, const double *w,
                                 size_t count, double *re, double *im,
                                 const char *who, kiwi_error *err) {
  size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys);
  const double *D = kiwi_lti_data(sys, KIWI_LTI_D);
  kiwi__modal md;
  kiwi__response r;
  int have_schur = 0, status = kiwi__modal_open(&md, sys, who, err);
  int modal = status == KIWI_OK;
  double *h = modal ? malloc((2 * p * m + 1) * sizeof(double)) : NULL;
  if (modal && h == NULL) { /* no room for the modal sum: the Schur form */
    kiwi__modal_close(&md);
    modal = 0;
  }
  if (status == KIWI__MODAL_UNFIT) { /* not accurate here: the Schur form */
    status = KIWI_OK;
  }
  double ts = kiwi_lti_ts(sys);
  for (size_t k = 0; status == KIWI_OK && k < count; ++k) {
    double sr = ts > 0.0 ? cos(w[k] * ts) : 0.0; /* s = jw, or z = e^(jwT) */
    double si = ts > 0.0 ? sin(w[k] * ts) : w[k];
    if (modal && kiwi__modal_at(&md, sr, si, h, h + p * m) == KIWI_OK) {
      for (size_t c = 0; c < p * m; ++c) {
        re[c * count + k] = h[c] + D[c];
        im[c * count + k] = h[p * m + c];
      }
      continue;
    }
    if (!have_schur) {
      status = kiwi__response_open(&r, sys, who, err);
      have_schur = status == KIWI_OK;
      if (status != KIWI_OK) {
        break;
      }
    }
    if (kiwi__response_at(&r, w[k]) != KIWI_OK) {
      status = kiwi__fail(err, KIWI_ESINGULAR,
                          "%s: w = %.17g rad/s is (numerically) a pole of the "
                          "system: the response is unbounded there",
                          who, w[k]);
      break;
    }
    for (size_t c = 0; c < p * m; ++c) {
      re[c * count + k] = r.re[c];
      im[c * count + k] = r.im[c];
    }
  }
  if (have_schur) {
    kiwi__response_close(&r);
  }
  if (modal) {
    kiwi__modal_close(&md);
  }
  free(h);
  return status;
}

static int kiwi__freqresp(const kiwi_lti *sys, const double *w, size_t count,
                          double *re, double *im, size_t capacity,
                          const char *re_name, const char *im_name,
                          const char *who, kiwi_error *err) {
  if (kiwi__need_system(sys, who, err) != KIWI_OK ||
      kiwi__check_grid(w, count, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys);
  int overflow = 0;
  size_t needed = kiwi__size_mul(p * m, count, &overflow);
  if (re == NULL && KIWI__IS_SIZE_QUERY(im, capacity)) {
    return kiwi__size_answer(needed, overflow, who, err);
  }
  int checked =
      kiwi__check_buffer(re, capacity, needed, re_name, "doubles", who, err);
  if (checked == KIWI_OK) {
    checked =
        kiwi__check_buffer(im, capacity, needed, im_name, "doubles", who, err);
  }
  if (checked != KIWI_OK) {
    return checked;
  }
  const double *D = kiwi_lti_data(sys, KIWI_LTI_D);
  if (kiwi_lti_state_count(sys) == 0) { /* a static gain */
    for (size_t c = 0; c < p * m; ++c) {
      for (size_t k = 0; k < count; ++k) {
        re[c * count + k] = D[c];
        im[c * count + k] = 0.0;
      }
    }
    return KIWI_OK;
  }
  int status = kiwi__freqresp_points(sys, w, count, re, im, who, err);
  /* a channel with no path from its input to its output is D exactly */
  kiwi__paths paths = {0, 0, 0, NULL, NULL};
  if (status == KIWI_OK) {
    status = kiwi__paths_create(&paths, sys, who, err);
  }
  for (size_t c = 0; status == KIWI_OK && c < p * m; ++c) {
    if (!kiwi__paths_connect(&paths, c / m, c % m)) {
      for (size_t k = 0; k < count; ++k) {
        re[c * count + k] = D[c];
        im[c * count + k] = 0.0;
      }
    }
  }
  kiwi__paths_free(&paths);
  return status;
}

int kiwi_lti_freqresp(const kiwi_lti *sys, const double *w, size_t count,
                      double *re, double *im, size_t capacity,
                      kiwi_error *err) {
  return kiwi__freqresp(sys, w, count, re, im, capacity, "re", "im",
                        "kiwi_lti_freqresp", err);
}

int kiwi_freqresp_bode(const double *re, const double *im, size_t pairs,
                       size_t count, double *mag_db, double *phase_deg,
                       size_t capacity, kiwi_error *err) {
  const char *who = "kiwi_freqresp_bode";
  int overflow = 0;
  size_t needed = kiwi__size_mul(pairs, count, &overflow);
  if (mag_db == NULL && KIWI__IS_SIZE_QUERY(phase_deg, capacity)) {
    return kiwi__size_answer(needed, overflow, who, err);
  }
  if (re == NULL || im == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      re == NULL ? "re" : "im");
  }
  int checked = kiwi__check_buffer(mag_db, capacity, needed, "mag_db",
                                   "doubles", who, err);
  if (checked == KIWI_OK) {
    checked = kiwi__check_buffer(phase_deg, capacity, needed, "phase_deg",
                                 "doubles", who, err);
  }
  if (checked != KIWI_OK) {
    return checked;
  }
  for (size_t c = 0; c < pairs; ++c) {
    /* the magnitudes and the raw phases, then the phases unwrapped */
    double *phase = phase_deg + c * count;
    kiwi__bode_points(re + c * count, im + c * count, count, mag_db + c * count,
                      phase);
    /* unwrapped = raw + offset, the offset moving by 360 degrees at each
     * wrap: no chain of additions from point to point, and no rounding
     * carried along it */
    double previous_raw = phase[0], offset = phase[0] == -180.0 ? 360.0 : 0.0;
    phase[0] += offset;
    for (size_t k = 1; k < count; ++k) {
      double raw = phase[k], step = raw - previous_raw;
      if (step >= 180.0 || step <= -180.0) { /* rare: a wrap to undo */
        offset -= 360.0 * round(step / 360.0);
      }
      phase[k] = raw + offset;
      previous_raw = raw;
    }
  }
  return KIWI_OK;
}

int kiwi_lti_bode(const kiwi_lti *sys, const double *w, size_t count,
                  double *mag_db, double *phase_deg, size_t capacity,
                  kiwi_error *err) {
  /* the response goes straight into the output arrays, then is converted in
   * place, pair by pair, point by point */
  int status = kiwi__freqresp(sys, w, count, mag_db, phase_deg, capacity,
                              "mag_db", "phase_deg", "kiwi_lti_bode", err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t pairs = kiwi_lti_output_count(sys) * kiwi_lti_input_count(sys);
  return kiwi_freqresp_bode(mag_db, phase_deg, pairs, count, mag_db, phase_deg,
                            capacity, err);
}
