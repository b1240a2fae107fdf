/* interp.c - the session, the tokenizer and the dispatcher that every
 * line goes through, at the prompt and in scripts alike. */
#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "cli.h"

int cli_error(dmf_session *S, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(S->err, sizeof S->err, fmt, ap);
    va_end(ap);
    return CMD_ERROR;
}

void session_init(dmf_session *S, const dmf_command *commands, int ncommands)
{
    memset(S, 0, sizeof *S);
    S->commands = commands;
    S->ncommands = ncommands;
    const char *db = getenv("DYMOFLAPS_DB");
    if (dmf_ws_init(&S->ws, db && *db ? db : "dymoflaps.db") != 0) {
        fputs("dymoflaps: out of memory\n", stderr);
        exit(1);
    }
    S->watch_every = 1;
    S->file = "-c";
}

void session_free(dmf_session *S) { dmf_ws_free(&S->ws); }

const dmf_command *session_command(const dmf_session *S, const char *name)
{
    for (int i = 0; i < S->ncommands; i++)
        if (strcmp(S->commands[i].name, name) == 0) return &S->commands[i];
    return NULL;
}

dmf_vehicle *cur_vehicle(dmf_session *S) { return dmf_ws_vehicle(&S->ws); }
dmf_case *cur_case(dmf_session *S) { return dmf_ws_case(&S->ws); }
dmf_param_target cur_target(dmf_session *S) { return dmf_ws_target(&S->ws); }
void session_changed(dmf_session *S) { dmf_ws_changed(&S->ws); }

/* The first use of a run in progress after edits says, once, that they wait. */
dmf_sim *ensure_sim(dmf_session *S)
{
    dmf_workspace *w = &S->ws;
    dmf_sim *sim = dmf_ws_sim(w, S->err, sizeof S->err);
    char what[768];
    if (sim && !w->edits_noted && dmf_ws_edits(w, what, sizeof what) > 0) {
        w->edits_noted = 1;
        fprintf(stderr, "note: %s changed since this run started: the edits wait for `reset` "
                "(until then `run` and `step` refuse; `run continue`, `step continue` go on "
                "without them)\n", what);
    }
    return sim;
}

dmf_store *session_store(dmf_session *S) { return dmf_ws_store(&S->ws, S->err, sizeof S->err); }

/* Split a line into words: blanks separate; "double quotes" group (with
 * \" and \\ inside), 'single quotes' group literally; '#' outside quotes
 * starts a comment.  Returns the count, or -1 with S->err set. */
static int tokenize(dmf_session *S, char *buf, char **argv)
{
    int argc = 0;
    char *p = buf;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') p++;
        if (!*p || *p == '#') break;
        if (argc == DMF_ARGS_MAX) return cli_error(S, "too many words (at most %d)", DMF_ARGS_MAX), -1;
        char *out = p;
        argv[argc++] = out;
        while (*p && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\n') {
            if (*p == '"' || *p == '\'') {
                const char *open = p;
                char q = *p++;
                while (*p && *p != q) {
                    if (q == '"' && *p == '\\' && (p[1] == '"' || p[1] == '\\')) p++;
                    *out++ = *p++;
                }
                if (*p != q)
                    return cli_error(S, "unterminated %s quote (opened at column %d)",
                                     q == '"' ? "double" : "single", (int)(open - buf) + 1), -1;
                p++;
            } else {
                *out++ = *p++;
            }
        }
        if (*p) p++;
        *out = '\0';
    }
    return argc;
}

/* One command: its words, checked against the command table, then run. */
static int exec_command(dmf_session *S, char *buf)
{
    char *argv[DMF_ARGS_MAX];
    int argc = tokenize(S, buf, argv);
    if (argc <= 0) return argc < 0 ? CMD_ERROR : CMD_OK;

    const dmf_command *c = session_command(S, argv[0]);
    if (!c) {
        dmf_suggestion near;
        char hint[200];
        suggest_start(&near, argv[0]);
        for (int i = 0; i < S->ncommands; i++) suggest_offer(&near, S->commands[i].name);
        return cli_error(S, "unknown command '%.40s'%s (`help` lists the commands)", argv[0],
                         suggest_text(&near, hint, sizeof hint));
    }
    int nargs = argc - 1;
    if (nargs < c->min_args || (c->max_args >= 0 && nargs > c->max_args))
        return cli_error(S, "%s: wrong number of arguments; usage: %s", c->name, c->usage);
    if (c->subs && nargs >= 1) {
        int ok = 0;
        for (int i = 0; c->subs[i]; i++) ok |= strcmp(c->subs[i], argv[1]) == 0;
        if (!ok) {
            char list[256] = "", hint[200];
            dmf_suggestion near;
            suggest_start(&near, argv[1]);
            for (int i = 0; c->subs[i]; i++) {
                strncat(list, " ", sizeof list - strlen(list) - 1);
                strncat(list, c->subs[i], sizeof list - strlen(list) - 1);
                suggest_offer(&near, c->subs[i]);
            }
            return cli_error(S, "%s: unknown sub-command '%.40s'%s (one of:%s)", c->name, argv[1],
                             suggest_text(&near, hint, sizeof hint), list);
        }
    }
    int rc = c->fn(S, argc, argv);
    int sig = S->ws.setup_signal; /* a set-up it needed was stopped */
    S->ws.setup_signal = 0;
    return sig ? session_stopped_by(S, sig) : rc;
}

int session_stopped_by(dmf_session *S, int sig)
{
    if (sig == SIGTERM || sig == SIGHUP) {
        fprintf(stderr, "%s; exiting\n", S->err);
        S->err[0] = '\0';
        S->exit_status = 128 + sig;
        return CMD_QUIT;
    }
    if (!S->interactive) S->exit_status = 128 + sig; /* a script: it stops here */
    return CMD_ERROR;
}

int session_exec_line(dmf_session *S, const char *line)
{
    size_t len = strlen(line);
    if (len > DMF_LINE_MAX)
        return cli_error(S, "line of %zu characters is too long (at most %d)", len, DMF_LINE_MAX);
    char buf[DMF_LINE_MAX + 1];
    memcpy(buf, line, len + 1);
    /* ';' outside quotes and before a comment separates commands, as in -c
     * text; the first one that fails stops the rest of the line. */
    char *start = buf, quote = 0;
    for (char *p = buf;; p++) {
        if (*p && quote) {
            if (*p == quote) quote = 0;
            else if (quote == '"' && *p == '\\' && p[1]) p++;
            continue;
        }
        if (*p == '"' || *p == '\'') { quote = *p; continue; }
        int word_start = p == start || p[-1] == ' ' || p[-1] == '\t';
        if (*p == '#' && word_start) *p = '\0'; /* a comment: the rest of the line */
        if (*p && *p != ';') continue;
        int last = *p == '\0';
        *p = '\0';
        int rc = exec_command(S, start);
        if (rc != CMD_OK || last) return rc;
        start = p + 1;
    }
}

void session_report(dmf_session *S)
{
    if (S->interactive && S->source_depth == 0) fprintf(stderr, "error: %s\n", S->err);
    else fprintf(stderr, "%s:%ld: %s\n", S->file, S->line, S->err);
}

/* The next line of f into buf (at most DMF_LINE_MAX characters, without
 * its newline): 1, or 0 at the end; -1 with S->err for a line too long (a
 * file like /dev/zero must not fill the memory) or one holding a NUL byte
 * (which would silently cut it). */
static int read_line(dmf_session *S, FILE *f, char *buf)
{
    enum { COUNT_AT_MOST = 1 << 20 }; /* how far a line too long is measured */
    size_t n = 0;
    int c, nul = 0;
    while ((c = getc(f)) != EOF && c != '\n') {
        if (n < DMF_LINE_MAX) buf[n] = (char)c;
        nul |= c == '\0';
        if (++n == COUNT_AT_MOST) break;
    }
    if (ferror(f)) return cli_error(S, "cannot read: %s", strerror(errno)), -1;
    if (c == EOF && n == 0) return 0;
    if (n >= COUNT_AT_MOST)
        return cli_error(S, "line of more than %d characters (is this a script?)", COUNT_AT_MOST), -1;
    if (n > DMF_LINE_MAX)
        return cli_error(S, "line of %zu characters is too long (at most %d)", n, DMF_LINE_MAX), -1;
    buf[n] = '\0';
    if (nul) return cli_error(S, "the line holds a NUL byte (is this a script?)"), -1;
    return 1;
}

/* Run every line of a stream; the first error stops it (the location is
 * reported once, by the innermost script).  Returns CMD_OK, CMD_ERROR or
 * CMD_QUIT. */
int session_run_stream(dmf_session *S, FILE *f, const char *name)
{
    const char *saved_file = S->file;
    long saved_line = S->line;
    static char line[DMF_LINE_MAX + 1]; /* one line at a time, also when sources nest */
    int rc = CMD_OK, got;
    S->file = name;
    S->line = 0;
    while (rc == CMD_OK) {
        S->line++;
        got = read_line(S, f, line);
        if (got == 0) break;
        rc = got < 0 ? CMD_ERROR : session_exec_line(S, line);
        if (rc == CMD_ERROR && S->err[0]) { /* else already reported by a nested source */
            session_report(S);
            S->err[0] = '\0';
        }
    }
    S->file = saved_file;
    S->line = saved_line;
    return rc;
}

/* The directories a script named by a relative path is looked for in when
 * it is not in the working directory: beside the script that sources it,
 * the installed data directory, and the build tree's data/ (so the shipped
 * vehicles are found by name before `make install`). */
static int script_dirs(const dmf_session *S, char dirs[][1024], int max)
{
    int n = 0;
    const char *slash = S->source_depth > 0 ? strrchr(S->file, '/') : NULL;
    if (slash && n < max) snprintf(dirs[n++], 1024, "%.*s", (int)(slash - S->file), S->file);
    char exe[1024];
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len > 0 && n < max) { /* installed: BIN/../share/dymoflaps beside the program */
        exe[len] = '\0';
        char *end = strrchr(exe, '/');
        if (end) {
            *end = '\0';
            snprintf(dirs[n], 1024, "%.900s/../share/dymoflaps", exe);
            if (access(dirs[n], F_OK) == 0) n++;
        }
    }
    if (n < max) snprintf(dirs[n++], 1024, "%s", DMF_DATADIR);
    if (n < max) snprintf(dirs[n++], 1024, "%s", DMF_BUILD_DATADIR);
    return n;
}

int session_find_script(dmf_session *S, const char *path, char *found, size_t n)
{
    snprintf(found, n, "%s", path);
    if (path[0] == '/' || access(path, F_OK) == 0) return 0;
    char dirs[4][1024];
    int ndirs = script_dirs(S, dirs, 4);
    const char *base = strrchr(path, '/');
    char searched[2048] = "";
    for (int i = 0; i < ndirs; i++) {
        /* beside a script: the path as written; in a data directory: its name */
        snprintf(found, n, "%s/%s", dirs[i], i == 0 && S->source_depth > 0 ? path : base ? base + 1 : path);
        if (access(found, F_OK) == 0) return 0;
        snprintf(searched + strlen(searched), sizeof searched - strlen(searched), "%s%s",
                 i == 0 ? "" : i == ndirs - 1 ? " or " : ", ", dirs[i]);
    }
    return cli_error(S, "cannot open '%s': not in the working directory, nor in %s", path, searched), -1;
}

int session_run_file(dmf_session *S, const char *path)
{
    if (S->source_depth >= 16)
        return cli_error(S, "source: nested too deep at '%s' (at most 16 levels)", path);
    char found[2048];
    if (session_find_script(S, path, found, sizeof found) != 0) return CMD_ERROR;
    FILE *f = fopen(found, "r");
    if (!f) return cli_error(S, "cannot open '%s': %s", found, strerror(errno));
    struct stat sb;
    if (fstat(fileno(f), &sb) == 0 && S_ISDIR(sb.st_mode)) {
        fclose(f);
        return cli_error(S, "'%s' is a directory, not a script", found);
    }
    S->source_depth++;
    int rc = session_run_stream(S, f, found);
    S->source_depth--;
    fclose(f);
    return rc;
}
