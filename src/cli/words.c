/* words.c - words of a command line: joining them again, and the names
 * nearest to a mistyped one ("did you mean"). */
#include <ctype.h>
#include <stdio.h>
#include <string.h>
#include "cli.h"

void join_words(char *buf, size_t n, int count, char **words)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int i = 0; i < count && len < n; i++)
        len += (size_t)snprintf(buf + len, n - len, "%s%s", i ? " " : "", words[i]);
}

/* Edit distance of a and b, ignoring case, a swap of neighbours counting
 * one (optimal string alignment); words longer than 63 count as far. */
static int distance(const char *a, const char *b)
{
    enum { MAX = 64 };
    size_t na = strlen(a), nb = strlen(b);
    if (na >= MAX || nb >= MAX) return MAX;
    int d[MAX][MAX];
    for (size_t i = 0; i <= na; i++) d[i][0] = (int)i;
    for (size_t j = 0; j <= nb; j++) d[0][j] = (int)j;
    for (size_t i = 1; i <= na; i++)
        for (size_t j = 1; j <= nb; j++) {
            int same = tolower((unsigned char)a[i - 1]) == tolower((unsigned char)b[j - 1]);
            int best = d[i - 1][j - 1] + !same;
            if (d[i - 1][j] + 1 < best) best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best) best = d[i][j - 1] + 1;
            if (i > 1 && j > 1 && tolower((unsigned char)a[i - 1]) == tolower((unsigned char)b[j - 2]) &&
                tolower((unsigned char)a[i - 2]) == tolower((unsigned char)b[j - 1]) &&
                d[i - 2][j - 2] + 1 < best)
                best = d[i - 2][j - 2] + 1;
            d[i][j] = best;
        }
    return d[na][nb];
}

static int contains(const char *name, const char *word)
{
    size_t n = strlen(word);
    for (const char *p = name; strlen(p) >= n; p++)
        if (strncasecmp(p, word, n) == 0) return 1;
    return 0;
}

void suggest_start(dmf_suggestion *s, const char *word)
{
    memset(s, 0, sizeof *s);
    s->word = word;
}

/* A name is near when its edit distance to the word, or that of its last
 * part (theta of init.theta), is at most 0 for a word of one or two
 * letters, 1 up to four, else 2; or when it contains the word (of 3
 * letters or more: a worse match than any of those).  The nearest DMF_SUGGEST_MAX are kept, the first offered first. */
void suggest_offer(dmf_suggestion *s, const char *name)
{
    size_t len = strlen(s->word);
    int limit = len <= 2 ? 0 : len <= 4 ? 1 : 2;
    const char *dot = strrchr(name, '.');
    int d = distance(s->word, name);
    if (dot && distance(s->word, dot + 1) < d) d = distance(s->word, dot + 1);
    if (d > limit) {
        if (len < 3 || !contains(name, s->word)) return;
        d = limit + 1;
    }
    int at = s->n < DMF_SUGGEST_MAX ? s->n++ : DMF_SUGGEST_MAX;
    while (at > 0 && s->score[at - 1] > d) {
        if (at < DMF_SUGGEST_MAX) {
            s->name[at] = s->name[at - 1];
            s->score[at] = s->score[at - 1];
        }
        at--;
    }
    if (at < DMF_SUGGEST_MAX) {
        s->name[at] = name;
        s->score[at] = d;
    }
}

const char *suggest_text(const dmf_suggestion *s, char *buf, size_t n)
{
    size_t len = 0;
    buf[0] = '\0';
    int shown = 0; /* the nearest, and those one edit further */
    while (shown < s->n && s->score[shown] <= s->score[0] + 1) shown++;
    for (int i = 0; i < shown && len < n; i++)
        len += (size_t)snprintf(buf + len, n - len, "%s%s%s", i == 0 ? "; did you mean " : "",
                                i == 0 ? "" : i == shown - 1 ? " or " : ", ", s->name[i]);
    if (s->n && len < n) snprintf(buf + len, n - len, "?");
    return buf;
}
