/* store_internal.h - what store.c (writing) and store_query.c (reading)
 * share: the handle and the error helpers.  Not part of the API. */
#ifndef DMF_STORE_INTERNAL_H
#define DMF_STORE_INTERNAL_H

#include <sqlite3.h>
#include <stddef.h>
#include "dmf/store.h"

struct dmf_store {
    sqlite3 *db;
    char path[1024];
};

/* One line "database PATH: WHAT: SQLite's message[: errno text]", WHAT
 * from a printf format; returns -1. */
int store_fail(dmf_store *st, char *err, size_t n, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* Prepare sql; -1 with "query failed" and SQLite's message. */
int store_prepare(dmf_store *st, const char *sql, sqlite3_stmt **s, char *err, size_t n);

#endif
