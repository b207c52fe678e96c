/* camboost private: the bench comparison on a given number of threads (for
 * studies built on it, such as the calibration, which run it many times). */
#ifndef CAMBOOST_COMPARE_IMPL_H
#define CAMBOOST_COMPARE_IMPL_H

#include "camboost/compare.h"
#include "camboost/fields.h"

/* cb_compare_run on `threads` threads (<= 0: OpenMP's default). */
cb_status cb_compare_run_threads(const cb_model *m, const cb_bench *b, unsigned losses,
                                 int threads, cb_compare_tick tick, void *ctx,
                                 cb_compare *r, cb_error *err);

/* min / max / mean of the eq. 15 errors (cb_compare_stats): table 1's rows,
 * in compare's and the calibration's results. */
extern const cb_field_table cb_compare_stats_fields;

#endif
