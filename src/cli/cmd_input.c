/* cmd_input.c - `input`: the schedules of the inputs (input.NAME) and the
 * wind table (gust.table), and their list. */
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"

/* Set text parameter `name` of the current case (its check refuses what
 * it must), and note the change like `set`. */
static int set_text_param(dmf_session *S, const char *name, const char *text)
{
    if (dmf_param_set(dmf_param_find(name), cur_target(S), text, S->err, sizeof S->err) != 0) return CMD_ERROR;
    session_changed(S);
    return CMD_OK;
}

/* The numbers of a two-column file (blanks or commas between them; # to
 * the end of a line is a comment) as words into buf; *n the count. */
static int read_pairs(dmf_session *S, const char *path, char *buf, size_t bufn, char **words, int maxw, int *n)
{
    FILE *f = fopen(path, "r");
    if (!f) return cli_error(S, "%s: cannot read: %s", path, strerror(errno));
    char line[DMF_LINE_MAX];
    size_t used = 0;
    long lineno = 0;
    *n = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        char *hash = strchr(line, '#');
        if (hash) *hash = '\0';
        int on_line = 0;
        for (char *w = strtok(line, " \t,\r\n"); w; w = strtok(NULL, " \t,\r\n")) {
            size_t len = strlen(w) + 1;
            if (*n == maxw || used + len > bufn) {
                fclose(f);
                return cli_error(S, "%s: more than %d points; a table takes at most %d", path,
                                 DMF_TABLE_MAX, DMF_TABLE_MAX);
            }
            memcpy(buf + used, w, len);
            words[(*n)++] = buf + used;
            used += len;
            on_line++;
        }
        if (on_line != 0 && on_line != 2) {
            fclose(f);
            return cli_error(S, "%s:%ld: %d numbers; each line holds two (t or distance, and the value)",
                             path, lineno, on_line);
        }
    }
    fclose(f);
    if (*n == 0) return cli_error(S, "%s: no points", path);
    return CMD_OK;
}

static int input_list(dmf_session *S)
{
    const dmf_case *c = cur_case(S);
    dmf_param_target t = cur_target(S);
    printf("# %-12s %-14s %s\n", "input", "set value", "schedule (added to it)");
    for (int i = 0; i < DMF_NINPUTS; i++) {
        const dmf_input_info *in = dmf_input_at(i);
        char value[128]; /* the set value: de, thrust, ... or flap.* itself */
        dmf_param_format(dmf_param_find(in->name), t, value, sizeof value);
        printf("  %-12s %-14s %s\n", in->name, value, c->input[i]);
    }
    char model[64];
    dmf_param_format(dmf_param_find("gust.model"), t, model, sizeof model);
    printf("# gust.model %s", model);
    if (c->gust.model == DMF_GUST_TABLE) printf(" (gust.table %s)", c->gust.table);
    printf("\n");
    return CMD_OK;
}

int cmd_input(dmf_session *S, int argc, char **argv)
{
    if (strcmp(argv[1], "list") == 0) {
        if (argc != 2) return cli_error(S, "usage: input list");
        return input_list(S);
    }
    char words_buf[DMF_TEXT_MAX * 2], *words[2 * DMF_TABLE_MAX + 2];
    int nwords = 0;
    if (strcmp(argv[1], "gust") == 0) { /* input gust table FILE */
        if (argc != 4 || strcmp(argv[2], "table") != 0)
            return cli_error(S, "usage: input gust table FILE (pairs of distance flown, m, and wind, m/s)");
        if (read_pairs(S, argv[3], words_buf, sizeof words_buf, words + 1, DMF_COUNT(words) - 1, &nwords) != CMD_OK)
            return CMD_ERROR;
        words[0] = "table";
        dmf_schedule s;
        char text[DMF_TEXT_MAX], why[256];
        if (dmf_schedule_parse_words(-1, nwords + 1, words, &s, why, sizeof why) != 0)
            return cli_error(S, "%s: %s", argv[3], why);
        if (dmf_schedule_format(&s, text, sizeof text) != 0)
            return cli_error(S, "%s: too many points to store (%d bytes at most)", argv[3], DMF_TEXT_MAX - 1);
        if (set_text_param(S, "gust.table", text + strlen("table ")) != CMD_OK) return CMD_ERROR;
        return set_text_param(S, "gust.model", "table");
    }
    int input = dmf_input_find(argv[1]);
    if (input < 0) {
        dmf_suggestion sg;
        char more[128];
        suggest_start(&sg, argv[1]);
        for (int i = 0; i < DMF_NINPUTS; i++) suggest_offer(&sg, dmf_input_at(i)->name);
        return cli_error(S, "no input '%.40s'; one of: de da dr thrust flap.f flap.h0 flap.theta0 "
                         "flap.thetaM flap.phase, or gust table FILE, or list%s", argv[1],
                         suggest_text(&sg, more, sizeof more));
    }
    if (argc < 3) return cli_error(S, "usage: input %s off|step|ramp|doublet|3211|sine|table ...", argv[1]);
    if (strcmp(argv[2], "table") == 0) {
        if (argc != 4) return cli_error(S, "usage: input %s table FILE (two columns: t in s, value)", argv[1]);
        if (read_pairs(S, argv[3], words_buf, sizeof words_buf, words + 1, DMF_COUNT(words) - 1, &nwords) != CMD_OK)
            return CMD_ERROR;
        words[0] = "table";
        nwords++;
    } else {
        for (int i = 2; i < argc && nwords < DMF_COUNT(words); i++) words[nwords++] = argv[i];
    }
    dmf_schedule s;
    char text[DMF_TEXT_MAX], why[256];
    if (dmf_schedule_parse_words(input, nwords, words, &s, why, sizeof why) != 0)
        return cli_error(S, "input %s: %s", argv[1], why);
    if (dmf_schedule_format(&s, text, sizeof text) != 0)
        return cli_error(S, "input %s: too many points to store (%d bytes at most)", argv[1], DMF_TEXT_MAX - 1);
    char param[64];
    snprintf(param, sizeof param, "input.%s", argv[1]);
    return set_text_param(S, param, text);
}
