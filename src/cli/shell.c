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

/* The names one Tab offers: copies, since those from the database and the
 * mode names live no longer than the query that found them. */
static char **candidates;
static size_t ncandidates, candidates_cap;

static void clear_candidates(void)
{
    for (size_t i = 0; i < ncandidates; i++) free(candidates[i]);
    ncandidates = 0;
}

static void add_candidate(const char *s)
{
    if (ncandidates == candidates_cap) {
        size_t cap = candidates_cap ? 2 * candidates_cap : 256;
        char **c = realloc(candidates, cap * sizeof *c);
        if (!c) return; /* out of memory: fewer names offered */
        candidates = c;
        candidates_cap = cap;
    }
    if ((candidates[ncandidates] = strdup(s))) ncandidates++;
}

static void add_words(const char *words)
{
    char buf[256], *save;
    snprintf(buf, sizeof buf, "%s", words);
    for (char *w = strtok_r(buf, " ", &save); w; w = strtok_r(NULL, " ", &save)) add_candidate(w);
}

static char *generator(const char *text, int state)
{
    static size_t next, len;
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

/* Names from the database, when one is open or can be opened without
 * creating a file; none, and no error, otherwise. */
static void add_stored(dmf_session *S, dmf_store_names_of which)
{
    char err[1024];
    dmf_store *st = session_store_if_any(S, err, sizeof err);
    dmf_store_name *names;
    size_t n;
    if (!st || dmf_store_names(st, which, &names, &n, err, sizeof err) != 0) return;
    for (size_t i = 0; i < n; i++) add_candidate(names[i].name);
    free(names);
}

/* The names of one kind; words[0] is the command, words[1..nwords-1] the
 * arguments before the one completed. */
static void collect(dmf_comp kind, const dmf_command *cmd, char **words, int nwords)
{
    dmf_session *S = shell_session;
    switch (kind) {
    case COMP_COMMAND:
        for (int i = 0; i < S->ncommands; i++) add_candidate(S->commands[i].name);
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
        break;
    case COMP_MODE:
        for (int sys = DMF_LONG; sys <= DMF_LAT; sys++) {
            dmf_mode modes[DMF_MAX_MODES];
            int n = session_modes(S, (dmf_linsys)sys, modes);
            for (int i = 0; i < n; i++) add_candidate(modes[i].name);
        }
        add_candidate("trim"); /* excite trim MODE: the modes of `modes trim` */
        break;
    case COMP_SAVED_VEHICLE: add_stored(S, DMF_NAMES_VEHICLES); break;
    case COMP_SAVED_CASE: add_stored(S, DMF_NAMES_CASES); break;
    case COMP_RUN_ID: add_stored(S, DMF_NAMES_RUNS); break;
    case COMP_METRIC: add_stored(S, DMF_NAMES_METRICS); break;
    case COMP_NONE:
    case COMP_FILE: /* readline's own */
        break;
    }
}

/* Does a rule's `after` (see dmf_comp_rule) describe the arguments before
 * the one completed? */
static int rule_matches(const char *after, char **args, int nargs)
{
    int anchored = after[0] == '^';
    char buf[256], *save, *tok[DMF_ARGS_MAX];
    int ntok = 0;
    snprintf(buf, sizeof buf, "%s", after + anchored);
    for (char *t = strtok_r(buf, " ", &save); t && ntok < DMF_ARGS_MAX; t = strtok_r(NULL, " ", &save))
        tok[ntok++] = t;
    if (anchored ? nargs != ntok : nargs < ntok) return 0;
    for (int i = 0; i < ntok; i++)
        if (strcmp(tok[i], "*") != 0 && strcmp(tok[i], args[nargs - ntok + i]) != 0) return 0;
    return 1;
}

static const dmf_comp_rule *rule_for(const dmf_command *cmd, char **args, int nargs)
{
    for (const dmf_comp_rule *r = cmd->complete; r && r->after; r++)
        if (rule_matches(r->after, args, nargs)) return r;
    return NULL;
}

/* Where the command under the cursor starts: after the last ';' outside
 * quotes, as session_exec_line splits a line. */
static int command_start(const char *line, int end)
{
    int from = 0;
    char quote = 0;
    for (int i = 0; i < end; i++) {
        if (quote) {
            if (line[i] == quote) quote = 0;
            else if (quote == '"' && line[i] == '\\' && i + 1 < end) i++;
        } else if (line[i] == '"' || line[i] == '\'') {
            quote = line[i];
        } else if (line[i] == ';') {
            from = i + 1;
        }
    }
    return from;
}

/* The words before the one completed, a comma-separated list (`uB, w,q`)
 * counting as one word; a list that goes on (`plot uB,w`) is the word
 * being completed, not one before it. */
static int words_before(char *buf, char **words)
{
    int n = 0;
    char *save, *last = NULL; /* the last token: where a list ends */
    for (char *tok = strtok_r(buf, " \t", &save); tok && n < DMF_ARGS_MAX; tok = strtok_r(NULL, " \t", &save)) {
        int goes_on = n > 1 && (last[strlen(last) - 1] == ',' || tok[0] == ',');
        if (!goes_on) words[n++] = tok;
        last = tok;
    }
    if (n > 1 && last[strlen(last) - 1] == ',') n--;
    return n;
}

static char **completer(const char *text, int start, int end)
{
    (void)end;
    int from = command_start(rl_line_buffer, start);
    char buf[DMF_LINE_MAX + 1];
    snprintf(buf, sizeof buf, "%.*s", start - from, rl_line_buffer + from);
    char *words[DMF_ARGS_MAX];
    int nwords = words_before(buf, words);
    clear_candidates();
    rl_attempted_completion_over = 1;
    if (nwords == 0) {
        collect(COMP_COMMAND, NULL, words, 0);
    } else {
        const dmf_command *cmd = session_command(shell_session, words[0]);
        const dmf_comp_rule *rule = cmd ? rule_for(cmd, words + 1, nwords - 1) : NULL;
        if (!rule) return NULL;
        if (rule->kind == COMP_FILE) {
            rl_attempted_completion_over = 0; /* readline's own file names */
            return NULL;
        }
        collect(rule->kind, cmd, words, nwords);
        if (rule->words) add_words(rule->words);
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
    /* A comma ends a word too: `plot uB,w<Tab>` completes w. */
    static char word_breaks[] = " \t\n\"\\'`@$><=;|&{(,";
    rl_completer_word_break_characters = word_breaks;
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
    clear_candidates();
    free(candidates);
    return CMD_OK;
}
