/* camboost: umbrella header. */
#ifndef CAMBOOST_H
#define CAMBOOST_H

#include "camboost/export.h"

#include "camboost/abi.h"
#include "camboost/bearing.h"
#include "camboost/calc.h"
#include "camboost/calibrate.h"
#include "camboost/cam.h"
#include "camboost/compare.h"
#include "camboost/compress.h"
#include "camboost/datadir.h"
#include "camboost/design.h"
#include "camboost/diff.h"
#include "camboost/distributor.h"
#include "camboost/duty.h"
#include "camboost/sweep.h"
#include "camboost/fluid.h"
#include "camboost/forces.h"
#include "camboost/friction.h"
#include "camboost/hdf5.h"
#include "camboost/intensifier.h"
#include "camboost/leakage.h"
#include "camboost/model.h"
#include "camboost/optimize.h"
#include "camboost/params.h"
#include "camboost/point.h"
#include "camboost/report.h"
#include "camboost/ripple.h"
#include "camboost/simulate.h"
#include "camboost/sizing.h"
#include "camboost/status.h"
#include "camboost/study.h"
#include "camboost/units.h"
#include "camboost/version.h"

CB_BEGIN_DECLS

/* Switches GSL's abort-on-error handler off so that every failure comes
 * back as a status. Idempotent and thread-safe; the entry points that use
 * GSL call it themselves, calling it first is still good practice. */
void cb_library_init(void);

/* The library's version, CAMBOOST_VERSION_STRING of the build (compare with
 * the header's to detect a mismatch between header and shared library). */
const char *cb_version(void);

CB_END_DECLS

#endif
