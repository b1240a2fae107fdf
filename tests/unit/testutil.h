/* testutil.h - cmocka includes and small numerical helpers for unit tests. */
#ifndef DMF_TESTUTIL_H
#define DMF_TESTUTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>

/* assert |a - b| <= tol, printing the numbers when it fails. */
#define assert_close(a, b, tol)                                                      \
    do {                                                                             \
        double a_ = (a), b_ = (b), t_ = (tol);                                       \
        if (!(fabs(a_ - b_) <= t_)) {                                                \
            print_error("%s = %.17g, expected %s = %.17g within %g\n", #a, a_, #b, b_, t_); \
            fail();                                                                  \
        }                                                                            \
    } while (0)

/* Least-squares slope of log(err) against log(h). */
static inline double loglog_slope(const double *h, const double *err, int n)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < n; i++) {
        double x = log(h[i]), y = log(err[i]);
        sx += x; sy += y; sxx += x * x; sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* ---- helpers shared by the dymoflaps unit tests ---- */
#include <string.h>
#include "dmf/aero.h"
#include "dmf/param.h"
#include "dmf/sim.h"
#include "dmf/stepper.h"

/* Index of a stepper / aero model in its registry (what dmf_case stores). */
static inline int test_stepper_index(const char *name)
{
    for (int i = 0; dmf_steppers[i]; i++)
        if (strcmp(dmf_steppers[i]->name, name) == 0) return i;
    fail_msg("no stepper %s", name);
    return -1;
}

static inline int test_aero_index(const char *name)
{
    for (int i = 0; dmf_aero_models[i]; i++)
        if (strcmp(dmf_aero_models[i]->name, name) == 0) return i;
    fail_msg("no aero model %s", name);
    return -1;
}

/* Open a file of the source tree whether the test runs from the top of the
 * tree (tests/run_all.sh does) or from build/tests. */
static inline FILE *test_open_data(const char *relpath)
{
    static const char *const prefix[] = {"", "../", "../../", "../../../"};
    char path[512];
    for (size_t i = 0; i < sizeof prefix / sizeof prefix[0]; i++) {
        snprintf(path, sizeof path, "%s%s", prefix[i], relpath);
        FILE *f = fopen(path, "r");
        if (f) return f;
    }
    fail_msg("cannot open %s", relpath);
    return NULL;
}

/* Apply the `set NAME VALUE` lines of a dymoflaps script to a vehicle and a
 * case as they are (a case script after its vehicle's), through the
 * program's own parameter table.  Every line must be accepted. */
static inline void test_apply_script(const char *relpath, dmf_vehicle *v, dmf_case *c)
{
    FILE *f = test_open_data(relpath);
    char line[512], name[128], value[256], err[256];
    dmf_settings s;
    dmf_settings_defaults(&s);
    dmf_param_target t = {v, c, &s};
    int nset = 0;
    while (fgets(line, sizeof line, f)) {
        if (sscanf(line, "set %127s %255[^\n]", name, value) != 2) continue;
        const dmf_param *p = dmf_param_find(name);
        if (!p) fail_msg("%s: unknown parameter %s", relpath, name);
        if (dmf_param_set(p, t, value, err, sizeof err) != 0) fail_msg("%s: %s", relpath, err);
        nset++;
    }
    fclose(f);
    assert_true(nset > 0);
}

/* `set NAME VALUE` on v and c (default settings), failing the test with
 * the program's message when it is refused. */
static inline void test_set(dmf_vehicle *v, dmf_case *c, const char *name, const char *value)
{
    dmf_settings s;
    dmf_settings_defaults(&s);
    dmf_param_target t = {v, c, &s};
    const dmf_param *p = dmf_param_find(name);
    char why[1024] = "no such parameter";
    if (!p || dmf_param_set(p, t, value, why, sizeof why) != 0) fail_msg("set %s %s: %s", name, value, why);
}

/* The same on a vehicle and a case that start from their defaults (as
 * `vehicle new` / `case new` do). */
static inline void test_load_script(const char *relpath, dmf_vehicle *v, dmf_case *c)
{
    dmf_vehicle_defaults(v, "test");
    dmf_case_defaults(c, "test");
    test_apply_script(relpath, v, c);
}

/* Build a run, failing the test with the program's message if it cannot. */
static inline dmf_sim *test_sim(const dmf_vehicle *v, const dmf_case *c, long record_every)
{
    char err[256];
    dmf_sim *sim = dmf_sim_create(v, c, (dmf_recording){record_every, 0}, err, sizeof err);
    if (!sim) fail_msg("dmf_sim_create: %s", err);
    return sim;
}

/* Advance, failing the test unless every step was taken. */
static inline void test_advance(dmf_sim *sim, long nsteps)
{
    dmf_run_status st = dmf_sim_advance(sim, nsteps, NULL, 0, NULL);
    if (st != DMF_RUN_OK) fail_msg("dmf_sim_advance: status %d: %s", (int)st, sim->err);
}

/* Assert |a - b| <= rtol |b|. */
#define assert_rel(a, b, rtol)                                                          \
    do {                                                                                \
        double ra_ = (a), rb_ = (b), rt_ = (rtol);                                      \
        if (!(fabs(ra_ - rb_) <= rt_ * fabs(rb_))) {                                    \
            print_error("%s = %.17g, expected %s = %.17g within %g relative (is %.3g)\n", \
                        #a, ra_, #b, rb_, rt_, fabs(ra_ - rb_) / fabs(rb_));            \
            fail();                                                                     \
        }                                                                               \
    } while (0)

#endif
