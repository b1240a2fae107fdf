/* cli.h - the REPL's own state and the command table (internal to cli). */
#ifndef DMF_CLI_H
#define DMF_CLI_H

#include <signal.h>
#include <stdio.h>
#include "dmf/analysis.h"
#include "dmf/model.h"
#include "dmf/param.h"
#include "dmf/run.h"
#include "dmf/sim.h"
#include "dmf/store.h"
#include "dmf/vars.h"

#define DMF_LINE_MAX 4096
#define DMF_ARGS_MAX 64
/* Most variables one print or watch names (a comma list is one word: all
 * of them fit, some twice). */
#define DMF_VARLIST_MAX 256

/* Handler return contract (as SQLite's dot-commands): */
enum { CMD_OK = 0, CMD_ERROR = 1, CMD_QUIT = 2 };

typedef struct dmf_plot_state dmf_plot_state; /* cmd_plot.c */
typedef struct dmf_command dmf_command;       /* below */

/* The prompt's own state around the workspace (run.h) it drives. */
typedef struct {
    dmf_workspace ws;             /* vehicles, cases, settings, current run, database */
    int watch[DMF_VARLIST_MAX], nwatch;
    long watch_every;
    int watch_header_due;
    dmf_linsys excited_sys;       /* system of the last `excite`, for `compare` */
    int excited;
    dmf_plot_state *plot;         /* gnuplot process, last plot, live plot */
    const dmf_command *commands;  /* the command table (main.c hands it over, so that */
    int ncommands;                /* the interpreter and help need not name commands.c) */
    int exit_status;              /* 128 + the signal that ended a run; 1: a script run not stored */
    int interactive;              /* prompt and readline */
    int quiet;                    /* -q: no banner, no progress bar, no stored-run lines */
    const char *file;             /* where the current line comes from */
    long line;
    int source_depth;
    char err[1024];
} dmf_session;

typedef int (*dmf_cmd_fn)(dmf_session *S, int argc, char **argv);

/* What tab completion offers for an argument (shell.c collects each). */
typedef enum {
    COMP_NONE, COMP_COMMAND, COMP_SUB, COMP_VEHICLE, COMP_CASE, COMP_PARAM, COMP_VALUE, COMP_VAR,
    COMP_MODE, COMP_FILE,
    COMP_SAVED_VEHICLE, COMP_SAVED_CASE, COMP_RUN_ID, COMP_METRIC /* from the database */
} dmf_comp;

/* One rule of what completes after what: the words `after` describe those
 * before the word being completed (after the command name), `kind` and
 * the blank-separated `words` what is offered.  `after` is a list of words
 * that must end them ("to": right after a `to`; "" matches always), or
 * with a leading ^ that must be all of them ("^": the first argument;
 * "^export *": the word after `export` and one more); * is any one word.
 * A comma-separated list (plot uB,w) counts as one word.  A command's
 * rules are tried in order and the first that matches decides. */
typedef struct {
    const char *after;
    dmf_comp kind;
    const char *words;
} dmf_comp_rule;

struct dmf_command {
    const char *name;
    const char *const *subs;      /* sub-commands, NULL-terminated, or NULL */
    int min_args, max_args;       /* argument count after the name (-1: any) */
    dmf_cmd_fn fn;
    const char *usage;
    const char *summary;
    const char *details;          /* help COMMAND and the man page */
    const dmf_comp_rule *complete; /* what Tab completes, ended by after == NULL; or NULL */
};

extern const dmf_command dmf_commands[];
extern const int dmf_ncommands;

/* Report an error: fills S->err, returns CMD_ERROR. */
int cli_error(dmf_session *S, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Session life cycle and line execution (interp.c). */
void session_init(dmf_session *S, const dmf_command *commands, int ncommands);
const dmf_command *session_command(const dmf_session *S, const char *name); /* NULL: none */
void session_free(dmf_session *S);
int session_exec_line(dmf_session *S, const char *line);
int session_run_stream(dmf_session *S, FILE *f, const char *name);
/* A script by path: as given, else found beside the sourcing script or in
 * the data directories (see `help source`); a directory is refused. */
int session_run_file(dmf_session *S, const char *path);
/* Where a script named path is (into found), or -1 with S->err naming the
 * directories searched. */
int session_find_script(dmf_session *S, const char *path, char *found, size_t n);
void session_report(dmf_session *S);

/* Words (words.c): the words joined by blanks into buf, truncated to n;
 * the nearest names to a mistyped word, offered one by one, as the text
 * "; did you mean X, Y or Z?" (or "" when none is near). */
void join_words(char *buf, size_t n, int count, char **words);
#define DMF_SUGGEST_MAX 3
typedef struct {
    const char *word;
    const char *name[DMF_SUGGEST_MAX];
    int score[DMF_SUGGEST_MAX], n;
} dmf_suggestion;
void suggest_start(dmf_suggestion *s, const char *word);
void suggest_offer(dmf_suggestion *s, const char *name);
const char *suggest_text(const dmf_suggestion *s, char *buf, size_t n);

/* Helpers shared by the command files. */
dmf_vehicle *cur_vehicle(dmf_session *S);
dmf_case *cur_case(dmf_session *S);
dmf_param_target cur_target(dmf_session *S);
dmf_sim *ensure_sim(dmf_session *S);      /* NULL with S->err set; notes edits that wait */
void session_changed(dmf_session *S);     /* vehicle, case or settings edited */
dmf_store *session_store(dmf_session *S); /* NULL with S->err set */
/* The database if it is open or can be opened without creating a file:
 * NULL with err "" when there is none, NULL with err set when it failed. */
dmf_store *session_store_if_any(dmf_session *S, char *err, size_t n);

/* Command handlers. */
int cmd_vehicle(dmf_session *S, int argc, char **argv);
int cmd_case(dmf_session *S, int argc, char **argv);
int cmd_set(dmf_session *S, int argc, char **argv);
int cmd_show(dmf_session *S, int argc, char **argv);
int show_params(dmf_session *S, int argc, char **argv); /* cmd_objects.c: `show` of parameters */
int cmd_run(dmf_session *S, int argc, char **argv);
int cmd_step(dmf_session *S, int argc, char **argv);
int cmd_reset(dmf_session *S, int argc, char **argv);
int cmd_print(dmf_session *S, int argc, char **argv);
int cmd_watch(dmf_session *S, int argc, char **argv);
int cmd_modes(dmf_session *S, int argc, char **argv);
int cmd_excite(dmf_session *S, int argc, char **argv);
int cmd_compare(dmf_session *S, int argc, char **argv);
int cmd_trim(dmf_session *S, int argc, char **argv);   /* cmd_trim.c */
int cmd_help(dmf_session *S, int argc, char **argv);
int cmd_input(dmf_session *S, int argc, char **argv);

/* Store (cmd_store.c) and the advance that stores. */
int cmd_runs(dmf_session *S, int argc, char **argv);
int cmd_metrics(dmf_session *S, int argc, char **argv);
int cmd_rerun(dmf_session *S, int argc, char **argv);
int cmd_save(dmf_session *S, int argc, char **argv);
int cmd_load(dmf_session *S, int argc, char **argv);
int cmd_db(dmf_session *S, int argc, char **argv);
int run_show(dmf_session *S, const char *idword);
/* A run id word: a positive integer; -1 with S->err set otherwise. */
int parse_run_id(dmf_session *S, const char *word, int64_t *id); /* ID, last, last-N */
int is_run_ref(const char *word);                                  /* ID, last or last-N */
int compare_runs(dmf_session *S, int argc, char **argv);
/* Advance the current run with the prompt's sinks (watch, live plot,
 * progress) and report how it went. */
int session_advance(dmf_session *S, long nsteps);
/* Stored run id again from t = 0, stored as a new run (rerun ID). */
int session_rerun(dmf_session *S, int64_t id);
/* The aero model's set-up shows its progress on stderr (a terminal, not -q). */
void session_show_setup(dmf_session *S);
/* A command stopped by signal sig (its message in S->err): the code it
 * ends with.  SIGTERM and SIGHUP end the program (128 + the signal, the
 * message and "exiting" printed); Ctrl-C stops a script (exit status 130,
 * the error line names where) and leaves the prompt going. */
int session_stopped_by(dmf_session *S, int sig);

/* Sweeps (cmd_sweep.c; on a cluster, cmd_slurm.c). */
int cmd_sweep(dmf_session *S, int argc, char **argv);
int cmd_sweeps(dmf_session *S, int argc, char **argv);
/* The runs of sweep IDWORD, in point order (malloc'ed); -1 with S->err. */
int sweep_run_ids(dmf_session *S, const char *idword, int64_t **ids, int *n);
int sweep_compare(dmf_session *S, const char *idword);   /* compare sweep ID */
int sweep_rerun(dmf_session *S, const char *idword);     /* rerun sweep ID */
int cmd_rerun_runs(dmf_session *S, int argc, char **argv); /* rerun ID | rerun sweep ID */
/* sweep ... slurm DIR [submit]: task_words, the sweep's words for its tasks; set, the settings
 * with the command's slurm.* options. */
int sweep_slurm(dmf_session *S, const dmf_sweep_spec *spec, const dmf_sweep_record *rec, const char *task_words,
                const dmf_settings *set, const char *dir, int submit);
int sweep_status(dmf_session *S, int argc, char **argv); /* sweep status ID */

/* Plots (cmd_plot.c). */
int cmd_plot(dmf_session *S, int argc, char **argv);
int cmd_replot(dmf_session *S, int argc, char **argv);
void session_plot_free(dmf_session *S);
int session_live_sink(dmf_session *S, dmf_sink *sink);
void session_live_final(dmf_session *S);
/* Plot columns 1..nseries of rows (stride `width`) against column 0. */
int session_plot_table(dmf_session *S, const char *to, const char *xlabel, const char *ylabel,
                       const char *const *titles, int nseries, const double *rows, long nrows,
                       int width);

/* Analysis helpers for commands and completion. */
int session_modes(dmf_session *S, dmf_linsys sys, dmf_mode *modes);

/* Interactive shell (shell.c). */
int shell_run(dmf_session *S);

/* Man-page tables (help.c). */
int dump_man_table(const dmf_command *commands, int ncommands, const char *which);

#endif
