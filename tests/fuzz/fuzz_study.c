/* Fuzz target: a study file, read as a sweep file and as an optimisation
 * study (the one study-file reader, [duty-NAME] points, varied and free
 * design keys with their ranges): no crash, and whatever loads holds only
 * what the readers promise: a duty that passes cb_duty_check, ranges within
 * their key's allowed range (lo <= hi, levels inside), a sweep whose design
 * count is defined. */
#include "fuzz.h"

#include "camboost/camboost.h"
#include "camboost/optimize.h"
#include "camboost/sweep.h"

static void check_range(const cb_param_range *r)
{
    cb_param_info info;
    if (cb_param_lookup(r->name, &info, NULL) != CB_OK || !(r->lo <= r->hi) ||
        r->lo < info.min || r->hi > info.max) {
        fprintf(stderr, "fuzz: range %s [%g, %g] outside its key's\n", r->name, r->lo, r->hi);
        abort();
    }
    for (int i = 0; i < r->nlevels; i++)
        if (!(r->level[i] >= r->lo && r->level[i] <= r->hi)) {
            fprintf(stderr, "fuzz: level %g of %s outside [%g, %g]\n", r->level[i], r->name,
                    r->lo, r->hi);
            abort();
        }
}

static void check_duty(const cb_duty *d)
{
    if (cb_duty_check(d, NULL) != CB_OK) {
        fprintf(stderr, "fuzz: a loaded duty fails cb_duty_check\n");
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static cb_sweep_settings s;
    static cb_optimize_settings o;
    const char *path = fuzz_file("study.ini", data, size);
    cb_error err;
    cb_sweep_settings_default(&s);
    if (cb_sweep_load(path, &s, &err) == CB_OK) {
        check_duty(&s.duty);
        for (int k = 0; k < s.nkeys; k++)
            check_range(&s.range[k]);
        (void)cb_sweep_count(&s, NULL);
    }
    cb_optimize_settings_default(&o);
    if (cb_optimize_load(path, &o, &err) == CB_OK) {
        check_duty(&o.duty);
        for (int k = 0; k < o.nfree; k++)
            check_range(&o.free[k]);
        for (int k = 0; k < o.nchoices; k++)
            check_range(&o.choice[k]);
    }
    return 0;
}
