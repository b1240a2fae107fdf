/* progress.h - a long computation's progress, and a way to cancel it.
 * The computation calls dmf_progress_report now and then (from one
 * thread); the caller's report function may show something, and returns
 * nonzero to cancel: the computation then stops at once and fails, saying
 * so.  A layer that must not print reports through this. */
#ifndef DMF_PROGRESS_H
#define DMF_PROGRESS_H

typedef struct {
    void *ctx;
    /* stage: what is being computed, a phrase ("influence matrix"); done:
     * the fraction of it done, 0 to 1.  Nonzero: cancel. */
    int (*report)(void *ctx, const char *stage, double done);
} dmf_progress;

/* 0 to go on (also without a report function), nonzero to cancel. */
static inline int dmf_progress_report(const dmf_progress *p, const char *stage, double done)
{
    return p && p->report ? p->report(p->ctx, stage, done) : 0;
}

#endif
