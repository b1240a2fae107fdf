/* main.c - options, then scripts, -c commands, standard input or the prompt. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "cli.h"

static const char usage_text[] =
    "usage: dymoflaps [FILE...] [-c COMMANDS] [-i] [-q] [--db FILE] [--version] [--help]\n"
    "  FILE...       run the command scripts in order, then exit\n"
    "  -c COMMANDS   run COMMANDS (separated by ';' or newlines) after the files\n"
    "  -i            then the prompt (or standard input, when it is not a terminal)\n"
    "  -q            quiet: no banner, no progress bar, no stored-run lines\n"
    "  --db FILE     the database (default ./dymoflaps.db; :memory: for none on disk)\n"
    "  --version     print the version and exit\n"
    "  --help        print this and exit\n"
    "Without FILE or -c, commands come from the prompt when standard input is a\n"
    "terminal, else from standard input.  See dymoflaps(1).\n";

/* Run -c text: ';' outside quotes separates commands like a newline. */
static int run_commands(dmf_session *S, const char *text)
{
    size_t n = strlen(text);
    char *copy = malloc(n + 1);
    if (!copy) return CMD_ERROR;
    char quote = 0;
    for (size_t i = 0; i <= n; i++) {
        char c = text[i];
        if (!quote && (c == '"' || c == '\'')) quote = c;
        else if (quote && c == quote) quote = 0;
        copy[i] = (c == ';' && !quote) ? '\n' : c;
    }
    FILE *f = fmemopen(copy, n, "r");
    int rc = CMD_ERROR;
    if (f) {
        rc = session_run_stream(S, f, "-c");
        fclose(f);
    }
    free(copy);
    return rc;
}

int main(int argc, char **argv)
{
    const char *files[256];
    const char *commands[64];
    int nfiles = 0, ncommands = 0, interactive_after = 0, quiet = 0;
    const char *db = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(usage_text, stdout);
            return 0;
        } else if (strcmp(a, "--version") == 0) {
            printf("dymoflaps %s\n", DMF_VERSION);
            return 0;
        } else if (strcmp(a, "--man-table") == 0 && i + 1 < argc) {
            return dump_man_table(dmf_commands, dmf_ncommands, argv[++i]);
        } else if (strcmp(a, "-c") == 0) {
            if (i + 1 >= argc) {
                fputs("dymoflaps: -c needs COMMANDS\n", stderr);
                return 2;
            }
            if (ncommands == 64) {
                fputs("dymoflaps: at most 64 -c options\n", stderr);
                return 2;
            }
            commands[ncommands++] = argv[++i];
        } else if (strcmp(a, "--db") == 0) {
            if (i + 1 >= argc || !argv[i + 1][0]) {
                fputs("dymoflaps: --db needs FILE\n", stderr);
                return 2;
            }
            db = argv[++i];
        } else if (strcmp(a, "-q") == 0) {
            quiet = 1;
        } else if (strcmp(a, "-i") == 0) {
            interactive_after = 1;
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "dymoflaps: unknown option '%s'\n%s", a, usage_text);
            return 2;
        } else {
            if (nfiles == 256) {
                fputs("dymoflaps: at most 256 files\n", stderr);
                return 2;
            }
            files[nfiles++] = a;
        }
    }

    dmf_session S;
    session_init(&S, dmf_commands, dmf_ncommands);
    S.quiet = quiet;
    session_show_setup(&S);
    if (db) snprintf(S.ws.db_path, sizeof S.ws.db_path, "%s", db);
    /* A full file (ulimit -f) must be a write error, not a fatal signal. */
    signal(SIGXFSZ, SIG_IGN);
    signal(SIGPIPE, SIG_IGN); /* a dead gnuplot is an error message, not our death */
    int rc = CMD_OK;
    for (int i = 0; i < nfiles && rc == CMD_OK; i++) {
        rc = session_run_file(&S, files[i]);
        if (rc == CMD_ERROR && S.err[0]) {
            fprintf(stderr, "dymoflaps: %s\n", S.err);
            S.err[0] = '\0';
        }
    }
    for (int i = 0; i < ncommands && rc == CMD_OK; i++) rc = run_commands(&S, commands[i]);
    /* Then the prompt, or commands from standard input when it is not a
     * terminal (also after files and -c when -i asks for it). */
    if (rc == CMD_OK && (interactive_after || (nfiles == 0 && ncommands == 0))) {
        if (isatty(STDIN_FILENO)) {
            S.interactive = 1;
            rc = shell_run(&S);
        } else {
            rc = session_run_stream(&S, stdin, "<stdin>");
        }
    }
    /* What was printed must have arrived: a full disk or a closed pipe is
     * an error, not a silent success. */
    int out_failed = fflush(stdout) != 0 || ferror(stdout);
    if (out_failed) fprintf(stderr, "dymoflaps: cannot write the standard output: %s\n", strerror(errno));
    session_plot_free(&S);
    session_free(&S);
    if (S.exit_status) return S.exit_status;
    return rc == CMD_ERROR || out_failed ? 1 : 0;
}
