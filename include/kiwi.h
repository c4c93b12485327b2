/**
 * @file
 * libkiwidrive: models and simulates the drivetrain of a three-omni-wheel
 * ("Kiwi drive") mobile robot, after Raj & Czmerk.
 *
 * The umbrella header: includes every public header. Conventions used by
 * all of them:
 *   - every name starts with kiwi_ (functions, types) or KIWI_ (macros);
 *   - handles are opaque, created by a *_create function and released by the
 *     matching *_free, which accepts NULL;
 *   - fallible functions return a kiwi_status (KIWI_OK = 0, errors < 0) and
 *     take an optional kiwi_error * last, which receives the message;
 *   - matrices are row-major arrays of double with explicit sizes; outputs
 *     go into caller-owned buffers;
 *   - units are SI (m, rad, s, kg, V, A, ohm, H) unless a name says
 *     otherwise;
 *   - there is no global mutable state: distinct handles may be used from
 *     distinct threads freely.
 */
#ifndef KIWI_H
#define KIWI_H

#include "kiwi/analysis.h"
#include "kiwi/connect.h"
#include "kiwi/batch.h"
#include "kiwi/control_laws.h"
#include "kiwi/controller.h"
#include "kiwi/core.h"
#include "kiwi/design.h"
#include "kiwi/discrete_response.h"
#include "kiwi/export.h"
#include "kiwi/frequency.h"
#include "kiwi/grid.h"
#include "kiwi/kinematics.h"
#include "kiwi/layout.h"
#include "kiwi/lti.h"
#include "kiwi/margin.h"
#include "kiwi/matrix.h"
#include "kiwi/model.h"
#include "kiwi/norm.h"
#include "kiwi/params.h"
#include "kiwi/run.h"
#include "kiwi/sampling.h"
#include "kiwi/simulate.h"
#include "kiwi/extended.h"
#include "kiwi/live.h"
#include "kiwi/loop.h"
#include "kiwi/fleet.h"
#include "kiwi/fit.h"
#include "kiwi/subspace.h"
#include "kiwi/run_system.h"
#include "kiwi/sweep.h"
#include "kiwi/blas.h"
#include "kiwi/measurement.h"
#include "kiwi/status.h"
#include "kiwi/stepper.h"
#include "kiwi/transfer.h"
#include "kiwi/version.h"

#endif /* KIWI_H */
