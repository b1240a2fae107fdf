/* team.c - helper threads for the kernel's calls (team.h).
 *
 * Why not an OpenMP parallel region: libgomp's releases the team through a
 * barrier whose last thread always makes a futex_wake system call, at the
 * fork and at the join, and on this virtual machine a region cost ~1.8 us
 * of the drone's ~32-us step (measured: 0.5-0.8 us until the threads
 * start, ~1 us from the last one's end to the caller's return).  Here the
 * caller bumps a generation counter the helpers spin on and waits on a
 * counter of finished helpers.  A helper that has spun SPIN_SECONDS
 * without work sleeps on the generation (a futex); the caller wakes the
 * sleepers only when there are any, so a run's calls, microseconds apart,
 * make no system call.  With more threads than the CPUs the process may
 * use, a spinning thread would keep a working one off its CPU: there the
 * helpers sleep at once and the caller yields while it waits. */
#define _GNU_SOURCE /* sched_getaffinity */
#include <limits.h>
#include <sched.h>
#include <pthread.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>
#include <linux/futex.h>
#include <sys/syscall.h>
#include "dmf/team.h"

#define SPIN_SECONDS 1e-3 /* 1 ms: a step's serial part is ~5 us, the tree code's build ~0.5 ms */
#define WAIT_PAUSES 1000  /* dmf_team_wait_count's pauses (some 10-100 us) before it yields */
#if defined(__x86_64__) || defined(__i386__)
#define CPU_RELAX() __builtin_ia32_pause()
#else
#define CPU_RELAX() __asm__ __volatile__("" ::: "memory")
#endif

struct helper {
    pthread_t thread;
    int tid;
    struct dmf_team *team;
};

struct dmf_team {
    int nhelpers;
    struct helper *helpers;
    /* the call: written by the caller before it bumps generation */
    dmf_team_fn fn;
    void *arg;
    int nth;
    int quit;
    int oversubscribed; /* more threads than CPUs */
    unsigned calls_done; /* the count done reaches when this call's helpers are */
    /* each on its own cache line: the helpers spin on the first */
    _Alignas(64) unsigned generation;
    _Alignas(64) unsigned done; /* helpers' finished calls, all of them */
    _Alignas(64) int sleepers;
};

static void futex(unsigned *word, int op, unsigned val)
{
    syscall(SYS_futex, word, op, val, NULL, NULL, 0);
}

static double seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The generation after seen: spun for (not when oversubscribed), then
 * slept for. */
static unsigned next_generation(dmf_team *t, unsigned seen)
{
    for (;;) {
        const double t0 = seconds();
        do {
            for (int i = 0; i < 64; i++) {
                unsigned g = __atomic_load_n(&t->generation, __ATOMIC_ACQUIRE);
                if (g != seen) return g;
                CPU_RELAX();
            }
        } while (!t->oversubscribed && seconds() - t0 < SPIN_SECONDS);
        /* the caller reads sleepers after it bumps generation: either it
         * sees this helper or the helper sees the new generation */
        __atomic_fetch_add(&t->sleepers, 1, __ATOMIC_SEQ_CST);
        if (__atomic_load_n(&t->generation, __ATOMIC_SEQ_CST) == seen)
            futex(&t->generation, FUTEX_WAIT_PRIVATE, seen);
        __atomic_fetch_sub(&t->sleepers, 1, __ATOMIC_SEQ_CST);
    }
}

static void *helper_main(void *p)
{
    struct helper *h = p;
    dmf_team *t = h->team;
    unsigned seen = 0;
    for (;;) {
        seen = next_generation(t, seen);
        if (t->quit) return NULL;
        if (h->tid < t->nth) t->fn(t->arg, h->tid, t->nth);
        __atomic_fetch_add(&t->done, 1, __ATOMIC_RELEASE);
    }
}

/* Make a call of the team's (quit or work) known to every helper. */
static void release(dmf_team *t)
{
    t->calls_done += (unsigned)t->nhelpers;
    __atomic_fetch_add(&t->generation, 1, __ATOMIC_SEQ_CST);
    if (__atomic_load_n(&t->sleepers, __ATOMIC_SEQ_CST) > 0)
        futex(&t->generation, FUTEX_WAKE_PRIVATE, INT_MAX);
}

dmf_team *dmf_team_new(int nhelpers)
{
    dmf_team *t = aligned_alloc(64, sizeof *t);
    if (!t) return NULL;
    *t = (dmf_team){0};
    cpu_set_t cpus;
    t->oversubscribed = sched_getaffinity(0, sizeof cpus, &cpus) == 0 && nhelpers + 1 > CPU_COUNT(&cpus);
    t->helpers = calloc(nhelpers > 0 ? (size_t)nhelpers : 1, sizeof *t->helpers);
    if (!t->helpers) { free(t); return NULL; }
    for (int i = 0; i < nhelpers; i++) {
        struct helper *h = &t->helpers[i];
        h->tid = i + 1;
        h->team = t;
        if (pthread_create(&h->thread, NULL, helper_main, h) != 0) break;
        t->nhelpers++;
    }
    return t;
}

void dmf_team_free(dmf_team *t)
{
    if (!t) return;
    t->quit = 1;
    release(t);
    for (int i = 0; i < t->nhelpers; i++) pthread_join(t->helpers[i].thread, NULL);
    free(t->helpers);
    free(t);
}

int dmf_team_helpers(const dmf_team *t) { return t ? t->nhelpers : 0; }

void dmf_team_run(dmf_team *t, int nth, dmf_team_fn fn, void *arg)
{
    if (nth > dmf_team_helpers(t) + 1) nth = dmf_team_helpers(t) + 1;
    if (nth <= 1) {
        fn(arg, 0, 1);
        return;
    }
    /* written only when they change (a step's calls repeat them): the
     * helpers then read them from their own caches */
    if (t->fn != fn) t->fn = fn;
    if (t->arg != arg) t->arg = arg;
    if (t->nth != nth) t->nth = nth;
    release(t);
    fn(arg, 0, nth);
    /* every helper, the idle ones too: the next call may rewrite fn */
    while (__atomic_load_n(&t->done, __ATOMIC_ACQUIRE) != t->calls_done) {
        if (t->oversubscribed) sched_yield();
        else CPU_RELAX();
    }
}

struct team_loop {
    dmf_team_body body;
    void *arg;
    int n, chunk;
    _Alignas(64) int next; /* the next chunk: off the line the threads read */
};

static void loop_thread(void *p, int tid, int nth)
{
    (void)nth;
    struct team_loop *L = p;
    for (int i0; (i0 = dmf_team_next_chunk(&L->next, L->chunk)) < L->n;)
        for (int i = i0; i < i0 + L->chunk && i < L->n; i++) L->body(L->arg, i, tid);
}

void dmf_team_for(dmf_team *t, int nth, int n, int chunk, dmf_team_body body, void *arg)
{
    struct team_loop L = {body, arg, n, chunk > 0 ? chunk : 1, 0};
    dmf_team_run(t, nth, loop_thread, &L);
}

void dmf_team_wait_count(const int *counter, int target)
{
    for (int spins = 0; __atomic_load_n(counter, __ATOMIC_ACQUIRE) < target; spins++)
        if (spins < WAIT_PAUSES) CPU_RELAX();
        else sched_yield(); /* the thread that counts is not running */
}
