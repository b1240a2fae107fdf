/* interp.c - the session, the tokenizer and the dispatcher that every
 * line goes through, at the prompt and in scripts alike. */
#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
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

dmf_sim *ensure_sim(dmf_session *S)
{
    int edits_wait;
    dmf_sim *sim = dmf_ws_sim(&S->ws, &edits_wait, S->err, sizeof S->err);
    if (edits_wait)
        fprintf(stderr, "note: parameters changed since this run started; `reset` applies them\n");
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

int session_exec_line(dmf_session *S, const char *line)
{
    size_t len = strlen(line);
    if (len > DMF_LINE_MAX)
        return cli_error(S, "line of %zu characters is too long (at most %d)", len, DMF_LINE_MAX);
    char buf[DMF_LINE_MAX + 1];
    memcpy(buf, line, len + 1);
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
            char list[256] = "";
            for (int i = 0; c->subs[i]; i++) {
                strncat(list, " ", sizeof list - strlen(list) - 1);
                strncat(list, c->subs[i], sizeof list - strlen(list) - 1);
            }
            return cli_error(S, "%s: unknown sub-command '%.40s'; one of:%s", c->name, argv[1], list);
        }
    }
    return c->fn(S, argc, argv);
}

void session_report(dmf_session *S)
{
    if (S->interactive && S->source_depth == 0) fprintf(stderr, "error: %s\n", S->err);
    else fprintf(stderr, "%s:%ld: %s\n", S->file, S->line, S->err);
}

/* Run every line of a stream; the first error stops it (the location is
 * reported once, by the innermost script).  Returns CMD_OK, CMD_ERROR or
 * CMD_QUIT. */
int session_run_stream(dmf_session *S, FILE *f, const char *name)
{
    const char *saved_file = S->file;
    long saved_line = S->line;
    char *line = NULL;
    size_t cap = 0;
    ssize_t n;
    int rc = CMD_OK;
    S->file = name;
    S->line = 0;
    while ((n = getline(&line, &cap, f)) >= 0) {
        S->line++;
        if (n > 0 && line[n - 1] == '\n') line[--n] = '\0';
        rc = session_exec_line(S, line);
        if (rc == CMD_ERROR) {
            if (!S->err[0]) break; /* already reported by a nested source */
            session_report(S);
            S->err[0] = '\0';
            break;
        }
        if (rc == CMD_QUIT) break;
    }
    free(line);
    S->file = saved_file;
    S->line = saved_line;
    return rc;
}

int session_run_file(dmf_session *S, const char *path)
{
    if (S->source_depth >= 16)
        return cli_error(S, "source: nested too deep at '%s' (at most 16 levels)", path);
    FILE *f = fopen(path, "r");
    if (!f) return cli_error(S, "cannot open '%s': %s", path, strerror(errno));
    S->source_depth++;
    int rc = session_run_stream(S, f, path);
    S->source_depth--;
    fclose(f);
    return rc;
}
