/* store_internal.h - what store.c (writing) and store_query.c (reading)
 * share: the handle and the error helpers.  Not part of the API. */
#ifndef DMF_STORE_INTERNAL_H
#define DMF_STORE_INTERNAL_H

#include <sqlite3.h>
#include <stddef.h>
#include <sys/types.h>
#include "dmf/store.h"
#include "dmf/vars.h"

struct dmf_store {
    sqlite3 *db;
    char path[1024];
    /* The file opened and its -wal (dev, ino; has_*: known): a write first
     * checks that the name still leads to them, and that the -wal did not
     * shrink (only a truncation from outside does that while we are open).  gone: why not, once it
     * does not; every write fails with it from then on. */
    char file[1024];
    int has_file, has_wal;
    dev_t dev, wal_dev;
    ino_t ino, wal_ino;
    off_t wal_size;        /* the -wal's size after this connection's last write */
    char gone[2600];
    int stored[DMF_NVARS]; /* the variables with a column in sample_state; the view derives the others */
    dmf_run_writer me;     /* this process, the writer of the runs it begins */
};

/* One line "database PATH: WHAT: SQLite's message[: errno text]", WHAT
 * from a printf format; returns -1. */
int store_fail(dmf_store *st, char *err, size_t n, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* Prepare sql; -1 with "query failed" and SQLite's message. */
int store_prepare(dmf_store *st, const char *sql, sqlite3_stmt **s, char *err, size_t n);
/* 1 (with the message for the run, in why) when the writer w of a
 * 'running' run is a process of this host that no longer runs; 0 when it
 * runs, or may (another host's, or not known). */
int store_writer_gone(const dmf_store *st, const dmf_run_writer *w, char *why, size_t n);

/* A run's metrics (store_metrics.c), in the caller's transaction: the
 * final values only, or (all) every metric from the samples of sim's
 * trace; or every metric recomputed from the samples stored. */
int store_write_metrics(dmf_store *st, int64_t run, const dmf_sim *sim, int all, char *err, size_t n);
int store_recompute_metrics(dmf_store *st, int64_t run, char *err, size_t n);

#endif
