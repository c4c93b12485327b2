/*
 * The core's dead reckoning (kiwi/core.h). kiwi_run_odometry and
 * kiwi_run_path integrate with it, so that the robot's odometry and the
 * PC's are the same arithmetic.
 */
#include <math.h>

#include "kiwi/core.h"

#ifdef KIWI_CORE_SINGLE
#define KIWI__CORE_COS cosf
#define KIWI__CORE_SIN sinf
#else
#define KIWI__CORE_COS cos
#define KIWI__CORE_SIN sin
#endif

void kiwi_core_odometry_init(kiwi_core_odometry *o,
                             const kiwi_core_real *pose) {
  for (int i = 0; i < 3; ++i) {
    o->pose[i] = pose != NULL ? pose[i] : 0;
    o->previous[i] = 0;
  }
  o->started = 0;
}

void kiwi_core_odometry_step(kiwi_core_odometry *o,
                             const kiwi_core_real body[3], kiwi_core_real dt) {
  const kiwi_core_real half = (kiwi_core_real)0.5;
  if (o->started) {
    /* the heading first (trapezoid), then the body velocity turned at the
     * mean heading of the step */
    kiwi_core_real heading = o->pose[2];
    o->pose[2] += half * dt * (body[2] + o->previous[2]);
    kiwi_core_real mid = half * (heading + o->pose[2]),
                   vx = half * (body[0] + o->previous[0]),
                   vy = half * (body[1] + o->previous[1]);
    kiwi_core_real c = KIWI__CORE_COS(mid), s = KIWI__CORE_SIN(mid);
    o->pose[0] += dt * (c * vx - s * vy);
    o->pose[1] += dt * (s * vx + c * vy);
  }
  for (int i = 0; i < 3; ++i) {
    o->previous[i] = body[i];
  }
  o->started = 1;
}
