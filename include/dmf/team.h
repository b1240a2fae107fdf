/* team.h - helper threads for the vortex kernel's calls (src/core/team.c):
 * a call hands a function to the helpers by one counter they watch and
 * waits for them by another, without system calls while they are awake. */
#ifndef DMF_TEAM_H
#define DMF_TEAM_H

/* The work of thread tid of nth (tid 0: the caller). */
typedef void (*dmf_team_fn)(void *arg, int tid, int nth);

typedef struct dmf_team dmf_team;

/* A team of up to nhelpers helper threads (fewer when the system gives
 * fewer; none: every call runs on the caller alone). */
dmf_team *dmf_team_new(int nhelpers);
void dmf_team_free(dmf_team *t);
/* Helpers the team has. */
int dmf_team_helpers(const dmf_team *t);
/* fn on nth threads, the caller and nth - 1 helpers (nth is cut to the
 * team's size), returning when all have finished. */
void dmf_team_run(dmf_team *t, int nth, dmf_team_fn fn, void *arg);
/* body(arg, i, tid) for every i of [0, n) on nth threads, the indices dealt
 * out in chunks of `chunk` as threads finish (OpenMP's schedule(dynamic)):
 * for loops whose iterations do not depend on one another. */
typedef void (*dmf_team_body)(void *arg, int i, int tid);
/* The first index of the next chunk of `chunk` that a thread takes from a
 * counter its team shares (0 at the start of the call): a loop inside a
 * dmf_team_fn that deals out its indices as threads finish. */
static inline int dmf_team_next_chunk(int *counter, int chunk)
{
    return chunk * __atomic_fetch_add(counter, 1, __ATOMIC_RELAXED);
}
void dmf_team_for(dmf_team *t, int nth, int n, int chunk, dmf_team_body body, void *arg);
/* Inside a dmf_team_fn: wait until *counter (counted up by the call's
 * threads with __atomic_add_fetch, release) reaches target, spinning,
 * then yielding the CPU. */
void dmf_team_wait_count(const int *counter, int target);

#endif
