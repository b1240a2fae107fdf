/* shell.c - the interactive prompt: GNU readline with persistent history
 * and tab completion of commands, sub-commands, parameters, values,
 * variables, object names, mode names and files. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <readline/history.h>
#include <readline/readline.h>
#include "cli.h"
#include "dmf/stepper.h"

static dmf_session *shell_session;

#define MAX_CANDIDATES 512
static const char *candidates[MAX_CANDIDATES];
static int ncandidates;
static char mode_names[DMF_MAX_MODES * 2][32];

static void add_candidate(const char *s)
{
    if (s && ncandidates < MAX_CANDIDATES) candidates[ncandidates++] = s;
}

static char *generator(const char *text, int state)
{
    static int next;
    static size_t len;
    if (state == 0) {
        next = 0;
        len = strlen(text);
    }
    while (next < ncandidates) {
        const char *c = candidates[next++];
        if (strncmp(c, text, len) == 0) return strdup(c);
    }
    return NULL;
}

static void collect(dmf_comp kind, const dmf_command *cmd, char **words, int nwords)
{
    dmf_session *S = shell_session;
    switch (kind) {
    case COMP_COMMAND:
        for (int i = 0; i < S->ncommands; i++) add_candidate(S->commands[i].name);
        break;
    case COMP_HELP:
        for (int i = 0; i < S->ncommands; i++) add_candidate(S->commands[i].name);
        add_candidate("parameters"); add_candidate("variables"); add_candidate("steppers");
        add_candidate("aero"); add_candidate("frames");
        break;
    case COMP_SUB:
        for (int i = 0; cmd->subs && cmd->subs[i]; i++) add_candidate(cmd->subs[i]);
        break;
    case COMP_VEHICLE:
        for (int i = 0; i < S->ws.nvehicles; i++) add_candidate(S->ws.vehicles[i].name);
        break;
    case COMP_CASE:
        for (int i = 0; i < S->ws.ncases; i++) add_candidate(S->ws.cases[i].name);
        break;
    case COMP_SHOW: {
        static const char *const topics[] = {"all", "vehicle", "case", "settings", "state",
                                             "quat", "rotation", "euler", "forces", "coeffs",
                                             "derivatives", NULL};
        for (int i = 0; topics[i]; i++) add_candidate(topics[i]);
        for (int i = 0; i < dmf_param_count(); i++) add_candidate(dmf_param_at(i)->name);
        break;
    }
    case COMP_PARAM:
        for (int i = 0; i < dmf_param_count(); i++) add_candidate(dmf_param_at(i)->name);
        break;
    case COMP_VALUE: {
        const dmf_param *p = nwords >= 2 ? dmf_param_find(words[1]) : NULL;
        if (p && p->type == DMF_P_CHOICE)
            for (int i = 0; p->choices[i]; i++) add_candidate(p->choices[i]);
        if (p && p->type == DMF_P_AUTO) add_candidate("auto");
        break;
    }
    case COMP_VAR:
        for (int i = 0; i < DMF_NVARS; i++) add_candidate(dmf_var_at(i)->name);
        if (cmd->fn == cmd_watch) { add_candidate("every"); add_candidate("off"); }
        break;
    case COMP_SYSTEM:
        add_candidate("long"); add_candidate("lat");
        if (cmd->fn == cmd_modes) add_candidate("full");
        break;
    case COMP_MODE: {
        int k = 0;
        for (int sys = DMF_LONG; sys <= DMF_LAT; sys++) {
            dmf_mode modes[DMF_MAX_MODES];
            int n = session_modes(S, (dmf_linsys)sys, modes);
            for (int i = 0; i < n && k < DMF_MAX_MODES * 2; i++, k++) {
                memcpy(mode_names[k], modes[i].name, sizeof mode_names[k]);
                add_candidate(mode_names[k]);
            }
        }
        break;
    }
    case COMP_COMPARE:
        add_candidate("linear");
        break;
    case COMP_RUN:
        add_candidate("continue");
        if (cmd->fn == cmd_run) add_candidate("show");
        break;
    case COMP_NONE:
    case COMP_FILE:
        break;
    }
}

static char **completer(const char *text, int start, int end)
{
    (void)end;
    char buf[DMF_LINE_MAX + 1];
    snprintf(buf, sizeof buf, "%.*s", start, rl_line_buffer);
    char *words[DMF_ARGS_MAX];
    int nwords = 0;
    for (char *tok = strtok(buf, " \t"); tok && nwords < DMF_ARGS_MAX; tok = strtok(NULL, " \t"))
        words[nwords++] = tok;
    ncandidates = 0;
    rl_attempted_completion_over = 1;
    if (nwords == 0) {
        collect(COMP_COMMAND, NULL, words, 0);
    } else {
        const dmf_command *cmd = session_command(shell_session, words[0]);
        if (!cmd) return NULL;
        dmf_comp kind = cmd->comp[nwords >= 3 ? 2 : nwords - 1];
        /* `vehicle copy FROM NAME`: only FROM is an existing name. */
        if (kind == COMP_FILE) {
            rl_attempted_completion_over = 0; /* readline's own file names */
            return NULL;
        }
        collect(kind, cmd, words, nwords);
    }
    return rl_completion_matches(text, generator);
}

static void on_sigint_at_prompt(int sig)
{
    (void)sig;
    /* Drop the line being edited and show a fresh prompt. */
    fputs("\n", stdout);
    rl_on_new_line();
    rl_replace_line("", 0);
    rl_redisplay();
}

static const char *history_path(char *buf, size_t n)
{
    const char *env = getenv("DYMOFLAPS_HISTORY");
    if (env) return env;
    const char *home = getenv("HOME");
    if (!home) return NULL;
    snprintf(buf, n, "%s/.dymoflaps_history", home);
    return buf;
}

/* What readline returns: one line typed, or a block of lines pasted at
 * once (bracketed paste keeps its newlines).  Each line goes into the
 * history and runs in turn; the first that fails stops the rest of the
 * block, and the error names its line when there were several. */
static int run_block(dmf_session *S, char *block, const char *hist)
{
    int nlines = 1;
    for (const char *p = block; *p; p++) nlines += *p == '\n' && p[1];
    char *next = block;
    for (int k = 1; next; k++) {
        char *line = next;
        next = strchr(line, '\n');
        if (next) *next++ = '\0';
        if (next && !*next) next = NULL; /* a trailing newline ends the block */
        S->line++;
        if (*line) {
            add_history(line);
            if (hist) append_history(1, hist);
        }
        int rc = session_exec_line(S, line);
        if (rc == CMD_ERROR && S->err[0]) {
            if (nlines > 1) {
                char why[sizeof S->err];
                snprintf(why, sizeof why, "%s", S->err);
                snprintf(S->err, sizeof S->err, "line %d of the pasted block: %.900s%s", k, why,
                         next ? " (the lines after it were not run)" : "");
            }
            session_report(S);
        }
        S->err[0] = '\0';
        if (rc != CMD_OK) return rc;
    }
    return CMD_OK;
}

int shell_run(dmf_session *S)
{
    shell_session = S;
    rl_readline_name = "dymoflaps";
    rl_attempted_completion_function = completer;
    rl_catch_signals = 0;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint_at_prompt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);

    char hbuf[4096];
    const char *hist = history_path(hbuf, sizeof hbuf);
    using_history();
    stifle_history(5000);
    if (hist && read_history(hist) != 0) write_history(hist); /* create it: append needs a file */
    if (!S->quiet)
        printf("dymoflaps %s: flight dynamics of flapping-wing MAVs. `help` lists the "
               "commands, Tab completes.\n", DMF_VERSION);
    S->file = "<stdin>";
    char *line;
    while ((line = readline("dymoflaps> ")) != NULL) {
        int rc = run_block(S, line, hist);
        free(line);
        if (rc == CMD_QUIT) break;
    }
    if (!line) putchar('\n');
    if (hist) history_truncate_file(hist, 5000);
    return CMD_OK;
}
