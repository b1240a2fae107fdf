/* store.h - runs, vehicles and cases in a SQLite database that people can
 * query with sqlite3 (schema: src/store/schema.sql, embedded, with the
 * migrations src/store/migrate_*.sql for older files).  Every
 * function returns 0, or -1 with one line in err naming the file and the
 * cause; a failed call leaves the database and the caller's data intact. */
#ifndef DMF_STORE_H
#define DMF_STORE_H

#include <stddef.h>
#include <stdint.h>
#include "dmf/metrics.h"
#include "dmf/model.h"
#include "dmf/sim.h"

#define DMF_SCHEMA_VERSION 11

typedef struct dmf_store dmf_store;

extern const char dmf_schema_sql[];      /* src/store/schema.sql: a new database */
extern const char dmf_migrate_1_2_sql[]; /* src/store/migrate_1_2.sql */
extern const char dmf_migrate_2_3_sql[]; /* src/store/migrate_2_3.sql */
extern const char dmf_migrate_3_4_sql[]; /* src/store/migrate_3_4.sql */
extern const char dmf_migrate_4_5_sql[]; /* src/store/migrate_4_5.sql */
extern const char dmf_migrate_5_6_sql[]; /* src/store/migrate_5_6.sql */
extern const char dmf_migrate_6_7_sql[]; /* src/store/migrate_6_7.sql */
extern const char dmf_migrate_7_8_sql[]; /* src/store/migrate_7_8.sql */
extern const char dmf_migrate_8_9_sql[]; /* src/store/migrate_8_9.sql */
extern const char dmf_migrate_9_10_sql[]; /* src/store/migrate_9_10.sql */
extern const char dmf_migrate_10_11_sql[]; /* src/store/migrate_10_11.sql */
extern const char dmf_sample_values_sql[]; /* src/store/sample_values.sql: the view samples */

/* Open (creating and migrating as needed) the database at path; ":memory:"
 * for a throw-away one.  A database from a newer program is refused.
 * Every 'running' run whose writer was a process of this host that is
 * gone is marked 'interrupted' (a read-only file is not written: its runs
 * read as interrupted).  Every write first checks that path still names
 * the file opened (and its -wal the WAL): once not, it fails, and every
 * write after it, with "database PATH was deleted or replaced ...". */
int dmf_store_open(dmf_store **out, const char *path, char *err, size_t errlen);
void dmf_store_close(dmf_store *st);
const char *dmf_store_path(const dmf_store *st);

#define DMF_STORE_LARGEST 3

typedef struct {
    int schema_version;
    long vehicles, cases, runs, samples;
    double bytes, free_bytes;           /* the file's size and its unused pages */
    int nlargest;                       /* the runs with the most samples, largest first */
    int64_t largest[DMF_STORE_LARGEST];
    long largest_samples[DMF_STORE_LARGEST];
} dmf_store_info;
int dmf_store_get_info(dmf_store *st, dmf_store_info *info, char *err, size_t errlen);
/* The file's size in bytes (pages in use and free; NAN if it cannot be read). */
double dmf_store_file_bytes(dmf_store *st);

int dmf_store_save_vehicle(dmf_store *st, const dmf_vehicle *v, char *err, size_t errlen);
int dmf_store_load_vehicle(dmf_store *st, const char *name, dmf_vehicle *v, char *err, size_t errlen);
int dmf_store_save_case(dmf_store *st, const dmf_case *c, char *err, size_t errlen);
int dmf_store_load_case(dmf_store *st, const char *name, dmf_case *c, char *err, size_t errlen);

/* A run: created when a simulation first advances (status 'running'), then
 * brought up to date after every advance: the trace samples not yet
 * written go in one transaction with the status, final state and metrics
 * (while 'running' only the final values; after, every metric of
 * metrics.h, from the whole trace: it holds the run's samples from t = 0).
 * The row records this process as its writer, and store_dt (s between
 * samples, NULL when settings->store_every > 0 rules): settings->store_dt,
 * or when that is auto (NaN) the interval auto chose, store_dt_auto (NaN:
 * not known, NULL). */
int dmf_store_run_begin(dmf_store *st, const dmf_sim *sim, const dmf_settings *settings,
                        double store_dt_auto, int64_t *run_id, char *err, size_t errlen);
int dmf_store_run_update(dmf_store *st, int64_t run_id, const dmf_sim *sim, size_t *written,
                         const char *status, const char *message, double wall_time,
                         char *err, size_t errlen);

/* A run whose samples could not be written (a full disk): only its row,
 * status 'error' with the reason, which needs far less room; a best effort. */
int dmf_store_run_failed(dmf_store *st, int64_t run_id, const char *message, char *err,
                         size_t errlen);

/* Rebuild the vehicle, case and settings a run started from, and its
 * final state (t, step count, U). */
typedef struct {
    dmf_vehicle vehicle;
    dmf_case cas;
    dmf_settings settings;
    double t;
    long steps;
    double U[DMF_NSTATE];
    char status[16];
    char stop_condition[256];   /* of its last `run until`, as given ("": none) */
} dmf_stored_run;
int dmf_store_load_run(dmf_store *st, int64_t run_id, dmf_stored_run *out, char *err,
                       size_t errlen);

/* Every metric of a run computed from its samples as stored (what the
 * table metrics holds for it, to round-off, with the reasons for NULL). */
int dmf_store_metrics_of(dmf_store *st, int64_t run_id, dmf_run_metrics *out, char *err, size_t errlen);

/* Delete a run with its rows (*samples, may be NULL: how many samples
 * went) and give its pages back to the file at once. */
int dmf_store_delete_run(dmf_store *st, int64_t run_id, long *samples, char *err, size_t errlen);
int dmf_store_vacuum(dmf_store *st, char *err, size_t errlen);

/* ---- reading runs back (src/store/store_query.c) ------------------------
 * Lists come in one malloc'ed array for the caller to free().  NULL in the
 * database reads as NAN (REAL), -1 (INTEGER) or "" (TEXT). */

/* The process that writes a run (pid and host -1 and "" when not known). */
typedef struct {
    int64_t pid, start;  /* start: clock ticks after boot (/proc/PID/stat field 22), against pid reuse */
    char host[256], boot[40];
} dmf_run_writer;

typedef struct {
    int64_t id;
    char case_name[DMF_NAME_MAX], vehicle_name[DMF_NAME_MAX];
    char stepper[32], aero[32], status[16], version[32];
    double dt, t_end, wall_time;                  /* s */
    int64_t steps, store_every;
    double store_dt;                              /* s; NAN: store_every ruled */
    dmf_run_writer writer;
    char message[1024];
    char started_at[32], finished_at[32];         /* UTC, ISO 8601 */
} dmf_run_record;

/* The runs, oldest first: of case_name (NULL or "": all), the last `last`
 * ones (<= 0: all); wall_time rounded to 0.1 ms.  A 'running' run whose
 * writer is gone (dmf_store_open) reads as 'interrupted', with why. */
int dmf_store_list_runs(dmf_store *st, const char *case_name, int64_t last, dmf_run_record **runs,
                        size_t *nruns, char *err, size_t errlen);
/* One run's record; an unknown id is an error naming it. */
int dmf_store_get_run(dmf_store *st, int64_t run_id, dmf_run_record *out, char *err, size_t errlen);
/* The ids of the last n runs, oldest first (*count may be less than n). */
int dmf_store_last_runs(dmf_store *st, int n, int64_t *ids, int *count, char *err, size_t errlen);

/* A stored value: a number, a text (choices, 'auto') or NULL. */
typedef enum { DMF_VALUE_NULL, DMF_VALUE_REAL, DMF_VALUE_TEXT } dmf_value_type;
typedef struct {
    dmf_value_type type;
    double real;
    char text[DMF_TEXT_MAX];
} dmf_store_value;

typedef struct {
    char name[64];
    double value;
    char unit[32];
} dmf_metric_row;

/* A parameter of a run's snapshot, in its shown unit.  scope is "" for a
 * metric of dmf_store_compare_metrics. */
typedef struct {
    char scope[16], name[64], unit[32];
    dmf_store_value value;
} dmf_param_row;

/* A run's metrics by name; its parameters as snapshotted (vehicle, then
 * session, then case; in table order within a scope). */
int dmf_store_run_metrics(dmf_store *st, int64_t run_id, dmf_metric_row **rows, size_t *nrows,
                          char *err, size_t errlen);
int dmf_store_run_params(dmf_store *st, int64_t run_id, dmf_param_row **rows, size_t *nrows,
                         char *err, size_t errlen);

/* compare: one row per parameter (scope, name) or metric (name) that any
 * of the runs has, with values[k] the value in runs[k] (NULL where it has
 * none) and differs 1 when the values are not all the same (bit for bit,
 * NULL and text included).  The values live in the same allocation as the
 * rows: free(rows) frees both. */
typedef struct {
    char scope[16], name[64], unit[32];
    dmf_store_value *values;
    int differs;
} dmf_compare_row;
int dmf_store_compare_params(dmf_store *st, const int64_t *runs, int nruns, dmf_compare_row **rows,
                             size_t *nrows, char *err, size_t errlen);
int dmf_store_compare_metrics(dmf_store *st, const int64_t *runs, int nruns, dmf_compare_row **rows,
                              size_t *nrows, char *err, size_t errlen);

/* Samples of a run for plots: rows of the variables vars[0..nvars-1] (their
 * sample columns), in step order, every k-th row so that at most max_rows
 * come back; *rows is malloc'ed, row-major. */
int dmf_store_samples(dmf_store *st, int64_t run_id, const char *const *vars, int nvars,
                      long max_rows, double **rows, long *nrows, char *err, size_t errlen);

/* For `plot runs`: out[0] the run's numeric parameter `param` (in its unit),
 * out[1 + k] its metric metrics[k]; NAN where missing. */
int dmf_store_run_values(dmf_store *st, int64_t run_id, const char *param,
                         const char *const *metrics, int nmetrics, double *out, char *err,
                         size_t errlen);

/* Write a run's samples as CSV with a header row "name[unit],..."; *rows
 * (may be NULL) receives how many samples were written. */
int dmf_store_export_csv(dmf_store *st, int64_t run_id, const char *path, long *rows, char *err,
                         size_t errlen);

/* Names, sorted, in one malloc'ed array: of the saved vehicles or cases
 * (with when they were saved, UTC), the run ids (as text), or the metric
 * names that any run has (saved_at ""). */
typedef enum { DMF_NAMES_VEHICLES, DMF_NAMES_CASES, DMF_NAMES_RUNS, DMF_NAMES_METRICS } dmf_store_names_of;
typedef struct {
    char name[DMF_NAME_MAX];
    char saved_at[32];
} dmf_store_name;
int dmf_store_names(dmf_store *st, dmf_store_names_of which, dmf_store_name **names, size_t *n,
                    char *err, size_t errlen);

/* ---- sweeps (schema.sql: sweeps, sweep_base, sweep_points, sweep_values) ----
 * A sweep is its base (the vehicle, case and settings every point starts
 * from) and its points, each the swept parameters' values; a point gets a
 * run when a worker runs it. */
#define DMF_SWEEP_MAX_PARAMS 8

/* One swept value: text as given ("0.02", "rk4", "10 kt"), value in the
 * parameter's unit (NAN for a choice, or when it was refused). */
typedef struct {
    char name[64], unit[32];
    char text[DMF_TEXT_MAX];
    double value;
} dmf_sweep_value;

typedef struct {
    long point;                   /* from 1 */
    int64_t run;                  /* 0: none */
    char status[16];              /* pending running complete interrupted diverged error killed stopped ground */
    char message[512];
    int nvalues;
    dmf_sweep_value values[DMF_SWEEP_MAX_PARAMS];
} dmf_sweep_point;

typedef struct {
    int64_t id;
    char uuid[40], name[DMF_NAME_MAX], command[1024];
    char vehicle_name[DMF_NAME_MAX], case_name[DMF_NAME_MAX];
    double run_time;              /* s; NAN: the case's tend */
    int trim;                     /* 1: each point is trimmed before its run (`sweep ... trim`) */
    long points;
    char status[16];              /* running complete interrupted */
    char started_at[32], finished_at[32];
    long complete, failed, missing; /* complete: finished (complete, stopped, ground); failed: diverged,
                                     * error; missing: the points `sweep resume` runs */
    char slurm_dir[1024], slurm_jobs[64]; /* "" unless run on Slurm */
    dmf_run_writer writer;        /* the process that runs its workers; a 'running' sweep whose */
} dmf_sweep_record;               /* writer is gone reads as 'interrupted' */

/* The modes of a trimmed flight (`modes trim`): table mode_sets and its
 * children (see schema.sql). */
#define DMF_MODE_VEC_N 12 /* x y z uB vB wB p q r phi theta psi */
typedef struct {
    const char *method;              /* jacobian, identified, floquet */
    double vT, alpha, gamma, theta;  /* m/s, rad */
    double period;                   /* s; NAN: not periodic */
    int runs;                        /* perturbation runs; 0: none */
    double window, fit_residual;     /* s, fraction; NAN: none */
} dmf_mode_set_record;

typedef struct {
    const char *name;
    double re, im, zeta, wn, period, t_half; /* period 0: a real root */
    double mu_re, mu_im;                      /* the Floquet multiplier; NAN: none */
    double vec_re[DMF_MODE_VEC_N], vec_im[DMF_MODE_VEC_N]; /* x y z: not stored */
} dmf_mode_row;

/* Store the n modes of rec, found for vehicle v, case c and settings s;
 * *id the new mode set's id. */
int dmf_store_save_modes(dmf_store *st, const dmf_mode_set_record *rec, const dmf_mode_row *modes,
                         int n, const dmf_vehicle *v, const dmf_case *c, const dmf_settings *s,
                         int64_t *id, char *err, size_t errlen);

/* A new sweep (rec: uuid ("" for a new one), name, command, vehicle and
 * case names, run_time, points) with its base and its points (points[k]
 * for k < rec->points, status 'pending' or already 'error'); *id its id.
 * A sweep of that uuid already there is an error. */
int dmf_store_sweep_create(dmf_store *st, const dmf_sweep_record *rec, const dmf_vehicle *v,
                           const dmf_case *c, const dmf_settings *s, const dmf_sweep_point *points,
                           int64_t *id, char *err, size_t errlen);
int dmf_store_sweep_status(dmf_store *st, int64_t id, const char *status, char *err, size_t errlen);
/* A point's outcome: its run (0: none), status and message (NULL: none).
 * With writer_pid > 0 and run 0, the run is the last one that process
 * began (a worker that was killed). */
int dmf_store_sweep_point_set(dmf_store *st, int64_t sweep, long point, int64_t run,
                              long writer_pid, const char *status, const char *message,
                              char *err, size_t errlen);
/* The sweeps (oldest first), one sweep, its points in order; the base. */
int dmf_store_list_sweeps(dmf_store *st, dmf_sweep_record **rows, size_t *nrows, char *err,
                          size_t errlen);
int dmf_store_get_sweep(dmf_store *st, int64_t id, dmf_sweep_record *out, char *err, size_t errlen);
int dmf_store_sweep_points(dmf_store *st, int64_t id, dmf_sweep_point **rows, size_t *nrows,
                           char *err, size_t errlen);
int dmf_store_sweep_base(dmf_store *st, int64_t id, dmf_vehicle *v, dmf_case *c, dmf_settings *s,
                         char *err, size_t errlen);
/* A sweep run on Slurm: its directory and job ids ("" while not submitted). */
int dmf_store_sweep_slurm(dmf_store *st, int64_t id, const char *dir, const char *jobs, char *err,
                          size_t errlen);
/* The id of the sweep of that uuid, 0 when there is none. */
int dmf_store_sweep_by_uuid(dmf_store *st, const char *uuid, int64_t *id, char *err, size_t errlen);
/* 1 when a point's status means `sweep resume` runs it again. */
int dmf_sweep_point_missing(const char *status);
/* 1 when its run went to its end or stopped where it should (complete,
 * stopped, ground): neither missing nor failed. */
int dmf_sweep_point_finished(const char *status);

/* Merge the runs (samples, state, parameters, metrics), saved vehicles and
 * cases, and sweeps of the database files paths[0..n-1] into st, in one
 * transaction: ids are remapped; a run or a sweep already there (by uuid)
 * is not copied again (a sweep's points fill in those missing); a saved
 * vehicle or case of a name already there is kept as it is.  A file of an
 * older schema is migrated first; a newer, a corrupt or a missing one
 * refuses the whole merge.  *runs_added, *sweeps_added (may be NULL). */
int dmf_store_merge(dmf_store *st, const char *const *paths, int npaths, long *runs_added,
                    long *sweeps_added, char *err, size_t errlen);

#endif
